# Continuum model: Jenkins-Richman granular hydrodynamics on PETSc DMDA/TS (docs/continuum.md).
add_library(shaker_continuum
  boundary.cpp
  field_writer.cpp
  grain_state.cpp
  initial_condition.cpp
  observables.cpp
  options.cpp
  positivity.cpp
  restitution_law.cpp
  rhs.cpp
  ring_buffer.cpp
  rhs_reference.cpp
  simulation.cpp
  solver.cpp
  time_step.cpp)
target_include_directories(shaker_continuum PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shaker_continuum
  PUBLIC shaker_core shaker_io shaker_pattern PkgConfig::PETSC MPI::MPI_CXX
  PRIVATE shaker_warnings)

add_executable(shaker-continuum main.cpp)
target_link_libraries(shaker-continuum PRIVATE shaker_continuum shaker_warnings)
# The RHS loops vectorise only without errno (sqrt) and with FP-exception flags not modelled (selects
# evaluate both arms); neither changes a value: the results equal the reference kernel bit for bit.
set_source_files_properties(rhs.cpp time_step.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno;-fno-trapping-math")
