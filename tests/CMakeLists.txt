include(GoogleTest)
function(crushband_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest_main)
  # One thread per test: ctest runs two at once on two cores, and OpenMP oversubscribed spins.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT OMP_NUM_THREADS=1)
endfunction()

# An end-to-end script run as `bash SCRIPT crushband cases/`, with its label and timeout in seconds
# (further arguments: test properties, e.g. SKIP_RETURN_CODE 77).
function(crushband_scene_script name script label timeout)
  add_test(NAME ${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/${script} $<TARGET_FILE:crushband> ${PROJECT_SOURCE_DIR}/cases)
  set_tests_properties(${name} PROPERTIES LABELS ${label} TIMEOUT ${timeout} ${ARGN})
endfunction()

crushband_test(shared_material_tests
  shared_material/damage_test.cpp
  shared_material/cam_clay_test.cpp
  shared_material/tangent_test.cpp
  shared_material/bifurcation_test.cpp
  shared_material/crushing_test.cpp
  shared_material/extremes_test.cpp
  shared_material/objectivity_test.cpp
  shared_material/driver_test.cpp
  shared_material/driver_derivatives_test.cpp
  shared_material/energy_test.cpp)
target_link_libraries(shared_material_tests PRIVATE shared_material Boost::headers)

crushband_test(io_tests io/gnuplot_test.cpp io/run_summary_test.cpp)
target_link_libraries(io_tests PRIVATE io)

crushband_test(scene_tests scene/input_validation_test.cpp scene/scene_test.cpp)
target_compile_definitions(scene_tests PRIVATE CRUSHBAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(scene_tests PRIVATE scene)

crushband_test(verification_tests verification/material_point_driver_test.cpp verification/band_width_test.cpp
  verification/compare_test.cpp verification/kernel_moments_test.cpp verification/laplacian_test.cpp
  verification/stability_test.cpp verification/studies_test.cpp verification/paper_test.cpp
  verification/sph_point_test.cpp verification/band_angles_test.cpp verification/scorecard_test.cpp
  verification/particle_order_test.cpp)
target_compile_definitions(verification_tests PRIVATE CRUSHBAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(verification_tests PRIVATE verification)

# The two fast suites end to end, as a user runs them (each prints its figures); the values of
# their tables are checked by verify_tables.py.
add_test(NAME e2e.verify_kernel_laplacian
         COMMAND bash -c "set -e; $<TARGET_FILE:crushband> verify kernel --out verify_e2e; $<TARGET_FILE:crushband> verify laplacian --out verify_e2e; test -s verify_e2e/kernel/lattice_moments.png; test -s verify_e2e/laplacian/laplacian.png; python3 ${CMAKE_CURRENT_SOURCE_DIR}/e2e/verify_tables.py verify_e2e")
set_tests_properties(e2e.verify_kernel_laplacian PROPERTIES LABELS e2e TIMEOUT 120)

add_test(NAME e2e.point_cases
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/point_cases.sh $<TARGET_FILE:crushband>
                 ${PROJECT_SOURCE_DIR}/cases/point)
set_tests_properties(e2e.point_cases PROPERTIES LABELS e2e TIMEOUT 300)

add_test(NAME e2e.install
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/install.sh ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/install ${CMAKE_CXX_COMPILER} ${PROJECT_VERSION})
set_tests_properties(e2e.install PROPERTIES LABELS e2e TIMEOUT 120)

crushband_test(sph_tests sph/kernel_test.cpp sph/neighbour_search_test.cpp sph/specimen_test.cpp sph/nonlocal_test.cpp
  sph/solver_test.cpp sph/patch_test.cpp sph/phases_test.cpp
  sph/platen_boundary_test.cpp sph/plate_test.cpp)
target_compile_definitions(sph_tests PRIVATE CRUSHBAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(sph_tests PRIVATE sph Boost::headers)

crushband_scene_script(e2e.sph_scenes sph_scenes.sh e2e 600)
crushband_scene_script(e2e.crushing_snapshots crushing_snapshots.sh e2e 120)

crushband_test(fem_tests fem/fem_test.cpp fem/dynamics_test.cpp)
target_link_libraries(fem_tests PRIVATE fem_reference)
target_compile_definitions(fem_tests PRIVATE CRUSHBAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The FEM's private linear solvers (UMFPACK, MUMPS, GMRES + BoomerAMG), tested on a deal.II pattern
# (so with deal.II's headers).
crushband_test(fem_factorisation_tests fem/tangent_factorisation_test.cpp)
target_include_directories(fem_factorisation_tests SYSTEM PRIVATE ${DEAL_II_INCLUDE_DIRS})
target_include_directories(fem_factorisation_tests PRIVATE ${PROJECT_SOURCE_DIR}/fem_reference/src)
target_compile_definitions(fem_factorisation_tests PRIVATE BOOST_NO_AUTO_PTR $<IF:$<CONFIG:Debug>,DEBUG,NDEBUG>)
target_link_libraries(fem_factorisation_tests PRIVATE fem_reference ${crushband_deal_ii})

crushband_scene_script(long.default_scene default_scene_long.sh long 3600)
crushband_scene_script(long.fem_scenes fem_scenes_long.sh long 43200)

crushband_scene_script(e2e.fem_run fem_run.sh e2e 300)

crushband_scene_script(e2e.run_integrity run_integrity.sh e2e 300)

crushband_scene_script(e2e.fem_resume fem_resume.sh e2e 300)
# The FEM on 2 MPI processes (mpirun) against 1, and checkpoints across the two.
crushband_scene_script(e2e.fem_processes fem_processes.sh e2e 300)

crushband_scene_script(e2e.study_jobs study_jobs.sh e2e 120)
crushband_scene_script(e2e.paper_quick paper_quick.sh e2e 300)
# The outputs in other clients: meshio reads the SPH and FEM series; ParaView (not in CI) draws
# the damage map with its default reader, and the test skips where ParaView is missing.
crushband_scene_script(e2e.client_outputs client_outputs.sh e2e 300)
crushband_scene_script(long.paraview_render paraview_render_long.sh long 600 SKIP_RETURN_CODE 77)
# ParaView's default reader on the pvtu series of 2 processes against the VTU series of 1.
crushband_scene_script(long.paraview_fem_series paraview_fem_series_long.sh long 300 SKIP_RETURN_CODE 77)

add_test(NAME e2e.standalone COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/e2e/standalone.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(e2e.standalone PROPERTIES LABELS e2e TIMEOUT 60)
