add_library(verification
  src/material_point_driver.cpp
  src/band_width.cpp
  src/band_angles.cpp
  src/particle_order.cpp
  src/paper_suite.cpp
  src/scorecard.cpp
  src/compare.cpp
  src/kernel_moments.cpp
  src/laplacian.cpp
  src/stability.cpp
  src/studies.cpp
  src/suites.cpp
  src/study_suites.cpp
  src/study_jobs.cpp
  src/paper.cpp)
add_library(crushband::verification ALIAS verification)
crushband_package_library(verification)
target_link_libraries(verification PUBLIC sph fem_reference scene io shared_material PRIVATE Boost::headers)
