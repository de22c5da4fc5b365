# A program outside the crushband tree, built against the installed package (tests/e2e/install.sh).
cmake_minimum_required(VERSION 3.25)
project(crushband_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(crushband REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE crushband::shared_material crushband::io crushband::version)

# The link interface of every library names targets (deal.ii, HDF5::HDF5, ...) the package's config
# must have found; a name it missed would pass as -l<name>, so it stops the configure here.
foreach(library shared_material io scene sph fem_reference verification version)
  set_property(TARGET crushband::${library} PROPERTY LINK_LIBRARIES_ONLY_TARGETS ON)
endforeach()
# Generated but never built (ld takes over a minute on deal.II's dependencies): the check above
# then covers every library.
add_executable(consumer_of_everything EXCLUDE_FROM_ALL main.cpp)
target_link_libraries(consumer_of_everything PRIVATE crushband::verification crushband::version)
