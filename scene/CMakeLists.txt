add_library(scene
  src/input.cpp
  src/material_input.cpp
  src/point_case.cpp
  src/scene.cpp)
add_library(crushband::scene ALIAS scene)
target_include_directories(scene PUBLIC include)
target_link_libraries(scene PUBLIC shared_material tomlplusplus::tomlplusplus)
