# The FEM reference (docs/model.md §5): deal.II gradient-damage solver using shared_material.
# Linked to deal.II's imported targets directly (not DEAL_II_SETUP_TARGET, which would impose
# its -std=c++17 -g -O2 on our C++20 Release flags).
add_library(fem_reference
  src/gradient_damage.cpp
  src/run.cpp
  src/checkpoint.cpp
  src/umfpack_factorisation.cpp
  src/petsc_factorisation.cpp)
add_library(crushband::fem_reference ALIAS fem_reference)
crushband_package_library(fem_reference)
target_include_directories(fem_reference SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
target_compile_definitions(fem_reference PRIVATE BOOST_NO_AUTO_PTR $<IF:$<CONFIG:Debug>,DEBUG,NDEBUG>)
target_link_libraries(fem_reference PUBLIC scene io shared_material PRIVATE ${crushband_deal_ii})
