add_library(scene
  src/input.cpp
  src/material_input.cpp
  src/point_case.cpp
  src/scene.cpp)
add_library(crushband::scene ALIAS scene)
crushband_package_library(scene)
target_link_libraries(scene PUBLIC shared_material tomlplusplus::tomlplusplus)
