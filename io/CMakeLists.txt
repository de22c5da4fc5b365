add_library(io
  src/csv.cpp
  src/gnuplot.cpp
  src/hdf5.cpp
  src/interrupt.cpp
  src/particle_snapshots.cpp
  src/run_folder.cpp
  src/run_summary.cpp
  src/text_file.cpp)
add_library(crushband::io ALIAS io)
crushband_package_library(io)
# HDF5 stays private: only io/ knows file formats. Its headers include mpi.h.
target_link_libraries(io PRIVATE HDF5::HDF5 MPI::MPI_C)
target_link_libraries(io PRIVATE nlohmann_json::nlohmann_json)
