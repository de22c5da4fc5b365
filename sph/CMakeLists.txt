# The SPH solver (docs/model.md §3–4): kernel, neighbour search, specimen, operators, solver and runs.
add_library(sph
  src/specimen.cpp
  src/solver.cpp
  src/checkpoint.cpp
  src/run.cpp)
add_library(crushband::sph ALIAS sph)
crushband_package_library(sph)
target_link_libraries(sph PUBLIC scene io shared_material Eigen3::Eigen OpenMP::OpenMP_CXX)
