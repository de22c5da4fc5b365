# The SPH solver (MODEL.md §3–4). Kernel and neighbour search so far; header-only until the
# solver sources land.
add_library(sph INTERFACE)
add_library(crushband::sph ALIAS sph)
target_include_directories(sph INTERFACE include)
target_link_libraries(sph INTERFACE scene shared_material Eigen3::Eigen OpenMP::OpenMP_CXX)
