shaker_gtest(test_core SOURCES test_parameters.cpp test_exact_sum.cpp LIBS shaker_core)
add_mpi_test(NAME core.unit NP 1 COMMAND test_core LABELS unit)
