add_library(shared_material
  src/tensor.cpp
  src/parameters.cpp
  src/presets.cpp
  src/damage.cpp
  src/cam_clay.cpp
  src/material_point.cpp
  src/damage_driver.cpp
  src/energy.cpp
  src/bifurcation.cpp)
add_library(crushband::shared_material ALIAS shared_material)
crushband_package_library(shared_material)
target_link_libraries(shared_material PUBLIC Eigen3::Eigen)
