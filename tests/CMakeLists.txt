include(GoogleTest)
function(crushband_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

crushband_test(shared_material_tests
  shared_material/damage_test.cpp
  shared_material/cam_clay_test.cpp
  shared_material/tangent_test.cpp
  shared_material/bifurcation_test.cpp
  shared_material/crushing_test.cpp
  shared_material/extremes_test.cpp)
target_link_libraries(shared_material_tests PRIVATE shared_material Boost::headers)
