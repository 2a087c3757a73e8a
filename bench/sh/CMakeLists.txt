# SH benchmarks (figures in docs/benchmarks.md, section "sh").
add_executable(bench_sh_step bench_sh_step.cpp)
target_link_libraries(bench_sh_step PRIVATE shaker_sh shaker_fftw shaker_warnings)
add_executable(bench_sh_noise bench_sh_noise.cpp)
target_link_libraries(bench_sh_noise PRIVATE shaker_sh shaker_warnings)
