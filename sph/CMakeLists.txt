# The SPH solver (MODEL.md §3–4): kernel, neighbour search and specimen generation so far.
add_library(sph
  src/specimen.cpp)
add_library(crushband::sph ALIAS sph)
target_include_directories(sph PUBLIC include)
target_link_libraries(sph PUBLIC scene shared_material Eigen3::Eigen OpenMP::OpenMP_CXX)
