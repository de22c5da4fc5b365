add_library(scene
  src/input.cpp
  src/material_input.cpp
  src/point_case.cpp
  src/csv.cpp
  src/gnuplot.cpp
  src/hdf5.cpp
  src/interrupt.cpp
  src/particle_snapshots.cpp
  src/pvd.cpp
  src/scene.cpp)
add_library(crushband::scene ALIAS scene)
target_include_directories(scene PUBLIC include)
# HDF5 stays private: only scene/ knows file formats. Its headers include mpi.h.
target_link_libraries(scene PUBLIC shared_material tomlplusplus::tomlplusplus
                            PRIVATE HDF5::HDF5 MPI::MPI_C)
