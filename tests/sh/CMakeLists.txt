# Tests of the Swift-Hohenberg model (docs/sh.md lists what each one checks and why).
shaker_gtest(test_sh_fft SOURCES test_fft.cpp LIBS shaker_sh)
add_mpi_test(NAME sh.fft NP 1 COMMAND test_sh_fft LABELS unit)
add_mpi_test(NAME sh.fft.np2 NP 2 COMMAND test_sh_fft LABELS unit regression)
shaker_gtest(test_sh_deterministic SOURCES test_deterministic.cpp LIBS shaker_sh)
add_mpi_test(NAME sh.deterministic NP 1 COMMAND test_sh_deterministic LABELS unit verification)
shaker_gtest(test_sh_noise SOURCES test_noise.cpp LIBS shaker_sh)
add_mpi_test(NAME sh.noise NP 1 COMMAND test_sh_noise LABELS unit verification)
shaker_gtest(test_sh_ranks SOURCES test_ranks.cpp LIBS shaker_sh)
add_mpi_test(NAME sh.ranks.np2 NP 2 COMMAND test_sh_ranks LABELS regression)
shaker_gtest(test_sh_run SOURCES test_run.cpp LIBS shaker_sh)
add_mpi_test(NAME sh.run NP 1 COMMAND test_sh_run LABELS regression)
add_mpi_test(NAME sh.run.np2 NP 2 COMMAND test_sh_run LABELS regression)

# The executable itself: an unknown option and a bad value are errors naming the option; a real SIGTERM.
add_mpi_test(NAME sh.cli.unknown_option NP 1 COMMAND shaker-sh -sh_bogus 1 -output cli-unknown LABELS unit)
set_tests_properties(sh.cli.unknown_option PROPERTIES PASS_REGULAR_EXPRESSION "unknown option: -sh_bogus")
add_mpi_test(NAME sh.cli.bad_value NP 1 COMMAND shaker-sh -sh_dt -1 -output cli-bad LABELS unit)
set_tests_properties(sh.cli.bad_value PROPERTIES PASS_REGULAR_EXPRESSION "option -sh_dt = '-1': outside the valid range")
add_mpi_test(NAME sh.cli.bad_noise_generator NP 1 COMMAND shaker-sh -sh_noise_generator mt19937 -output cli-gen LABELS unit)
set_tests_properties(sh.cli.bad_noise_generator PROPERTIES PASS_REGULAR_EXPRESSION
                     "option -sh_noise_generator = 'mt19937': expected one of")
add_test(NAME sh.sigterm_restart
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/sigterm_restart.sh $<TARGET_FILE:shaker-sh> ${CMAKE_CURRENT_BINARY_DIR}/scratch/sigterm)
set_tests_properties(sh.sigterm_restart PROPERTIES LABELS regression ENVIRONMENT "${SHAKER_MPI_ENV}" TIMEOUT 120)
shaker_gtest(test_sh_fit SOURCES test_fit.cpp LIBS shaker_sh)
add_mpi_test(NAME sh.fit.np2 NP 2 COMMAND test_sh_fit --gtest_filter=ShFit.* LABELS verification TIMEOUT 300)
shaker_gtest(test_sh_validation SOURCES test_validation.cpp LIBS shaker_sh)
add_mpi_test(NAME sh.validation.pmax_onset NP 2 COMMAND test_sh_validation LABELS validation TIMEOUT 1800)
if(SHAKER_VALIDATION)
  add_mpi_test(NAME sh.validation.fit_paper NP 2 COMMAND test_sh_fit --gtest_filter=ShFitValidation.* LABELS validation
               TIMEOUT 3600)
  set_tests_properties(sh.validation.fit_paper PROPERTIES ENVIRONMENT "${SHAKER_MPI_ENV};SHAKER_SH_FIT_PAPER=1")
endif()
add_test(NAME sh.fit_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/fit_cli.sh $<TARGET_FILE:shaker-fit>
                                 ${CMAKE_CURRENT_BINARY_DIR}/scratch/fit_cli)
set_tests_properties(sh.fit_cli PROPERTIES LABELS unit ENVIRONMENT "${SHAKER_MPI_ENV}" TIMEOUT 120)
