# shaker_io: parallel HDF5 files, provenance, results series, checkpoints, signal handling, XDMF.
add_library(shaker_io
  h5file.cpp
  provenance.cpp
  series.cpp
  checkpoint.cpp
  signals.cpp
  xdmf.cpp
  md_snapshot.cpp)
target_include_directories(shaker_io PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(shaker_io
  PUBLIC shaker_core PkgConfig::HDF5 MPI::MPI_CXX
  PRIVATE shaker_warnings)
