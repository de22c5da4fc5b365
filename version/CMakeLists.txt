# crushband::version(): the project version and the git commit, refreshed at every build (a value
# taken at configure time would go stale with the next commit).
find_package(Git QUIET)
set(version_source ${CMAKE_CURRENT_BINARY_DIR}/version.cpp)
add_custom_target(version_source
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
                           -DTEMPLATE=${CMAKE_CURRENT_SOURCE_DIR}/version.cpp.in
                           -DOUTPUT=${version_source}
                           -DCRUSHBAND_VERSION=${PROJECT_VERSION}
                           -DGIT_EXECUTABLE=${GIT_EXECUTABLE}
                           -P ${CMAKE_CURRENT_SOURCE_DIR}/write_version.cmake
  BYPRODUCTS ${version_source}
  COMMENT "Recording the git commit"
  VERBATIM)
add_library(version ${version_source})
add_dependencies(version version_source)
add_library(crushband::version ALIAS version)
crushband_package_library(version)
