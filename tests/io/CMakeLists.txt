# io tests: the same GoogleTest executable on 1 and 2 ranks (uneven and empty ranks on 2), plus
# checkpoints written on 1 and 2 ranks and read back on 2 and 1 (io.xrank.*).
shaker_gtest(test_io
  SOURCES test_h5file.cpp test_series.cpp test_checkpoint.cpp test_signals.cpp test_xrank.cpp test_xdmf.cpp
  LIBS shaker_io)
add_mpi_test(NAME io.unit NP 1 COMMAND test_io --gtest_filter=-CrossRank.*:ToolsSample.* LABELS unit regression TIMEOUT 120)
add_mpi_test(NAME io.mpi NP 2 COMMAND test_io --gtest_filter=-CrossRank.*:ToolsSample.* LABELS unit regression TIMEOUT 180)

set(_xrank_dir ${CMAKE_CURRENT_BINARY_DIR}/xrank)
foreach(np 1 2)
  add_mpi_test(NAME io.xrank.write${np} NP ${np} COMMAND test_io --gtest_filter=CrossRank.Write
               LABELS regression TIMEOUT 60)
  add_mpi_test(NAME io.xrank.read${np} NP ${np} COMMAND test_io --gtest_filter=CrossRank.Read
               LABELS regression TIMEOUT 60)
  set_property(TEST io.xrank.write${np} io.xrank.read${np} APPEND PROPERTY ENVIRONMENT
               SHAKER_IO_XRANK_DIR=${_xrank_dir})
  set_tests_properties(io.xrank.write${np} PROPERTIES FIXTURES_SETUP io_xrank)
  set_tests_properties(io.xrank.read${np} PROPERTIES FIXTURES_REQUIRED io_xrank)
endforeach()
add_test(NAME io.xrank.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${_xrank_dir})
set_tests_properties(io.xrank.clean PROPERTIES FIXTURES_SETUP io_xrank_clean LABELS regression)
set_tests_properties(io.xrank.write1 io.xrank.write2 PROPERTIES FIXTURES_REQUIRED io_xrank_clean)

# The Python tools (tools/shakerio.py, tools/inspect_h5.py) and the XDMF sidecar, on a sample written
# on 2 ranks by ToolsSample.Write.
set(_sample_dir ${CMAKE_CURRENT_BINARY_DIR}/tools_sample)
add_test(NAME io.sample.clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${_sample_dir})
set_tests_properties(io.sample.clean PROPERTIES FIXTURES_SETUP io_sample_clean LABELS unit)
add_mpi_test(NAME io.sample NP 2 COMMAND test_io --gtest_filter=ToolsSample.Write LABELS unit TIMEOUT 60)
set_property(TEST io.sample APPEND PROPERTY ENVIRONMENT SHAKER_IO_SAMPLE_DIR=${_sample_dir})
set_tests_properties(io.sample PROPERTIES FIXTURES_SETUP io_sample FIXTURES_REQUIRED io_sample_clean)
add_test(NAME io.python COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/check_tools.py ${_sample_dir}
                                ${PROJECT_SOURCE_DIR}/tools)
set_tests_properties(io.python PROPERTIES FIXTURES_REQUIRED io_sample LABELS unit)
# jobs/common.sh's same_options: a scan re-run into a directory of runs made with other options is refused.
add_test(NAME io.job_options COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_job_options.py)
set_tests_properties(io.job_options PROPERTIES LABELS unit)
# jobs/common.sh's launch: SIGTERM to a job script stops an MD (1 rank) and a continuum (2 ranks) run with a
# checkpoint at its next cycle, and the same command resumes (end to end through the models' mains).
add_test(NAME io.job_signal COMMAND ${SHAKER_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_job_signal.py)
set_tests_properties(io.job_signal PROPERTIES LABELS regression TIMEOUT 600 PROCESSORS 2
                     ENVIRONMENT "SHAKER_BUILD=${PROJECT_BINARY_DIR}")
