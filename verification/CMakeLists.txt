add_library(verification
  src/material_point_driver.cpp
  src/band_width.cpp
  src/compare.cpp)
add_library(crushband::verification ALIAS verification)
target_include_directories(verification PUBLIC include)
target_link_libraries(verification PUBLIC sph fem_reference scene shared_material)
