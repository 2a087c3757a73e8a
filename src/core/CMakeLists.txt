add_library(shaker_core
  app.cpp
  exact_sum.cpp
  log.cpp
  memory.cpp
  parameters.cpp
  run_control.cpp
  scene.cpp
  ${SHAKER_VERSION_CPP})
add_dependencies(shaker_core shaker_version_stamp)
set_source_files_properties(${SHAKER_VERSION_CPP} PROPERTIES GENERATED TRUE)
target_include_directories(shaker_core PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shaker_core
  PUBLIC PkgConfig::PETSC MPI::MPI_CXX shaker_random123
  PRIVATE shaker_warnings)
