cmake_minimum_required(VERSION 3.25)
project(crushband VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE)
  message(FATAL_ERROR "Set CMAKE_BUILD_TYPE (use a preset: cmake --preset release). "
                      "Debian's deal.II is a DebugRelease install and needs it to pick a library.")
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# Off by default so that a plain Release build runs on any x86-64; the release preset turns it on.
option(CRUSHBAND_NATIVE "Release builds for this machine's CPU (-march=native)" OFF)

# Aggregates with default member initialisers are filled in part on purpose (plot series, settings).
add_compile_options(-Wall -Wextra -Wpedantic -Wno-missing-field-initializers)
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  add_compile_options(-O3)
  if(CRUSHBAND_NATIVE)
    set(CRUSHBAND_ARCH_FLAGS -march=native)  # also required of programs using the package
    add_compile_options(${CRUSHBAND_ARCH_FLAGS})
  endif()
  # GCC 12 reports false maybe-uninitialized warnings inside Eigen's AVX-512 intrinsics.
  add_compile_options(-Wno-maybe-uninitialized)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(tomlplusplus REQUIRED)
find_package(CLI11 REQUIRED)
find_package(OpenMP REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
# One HDF5 in the program: the OpenMPI build that Debian's deal.II links.
set(HDF5_PREFER_PARALLEL ON)
find_package(HDF5 REQUIRED COMPONENTS C)
if(NOT HDF5_IS_PARALLEL)
  message(FATAL_ERROR "Found a serial HDF5 (${HDF5_C_INCLUDE_DIRS}); install libhdf5-openmpi-dev")
endif()
find_package(MPI REQUIRED COMPONENTS C)
find_package(deal.II 9.4 REQUIRED HINTS /usr/share/cmake/deal.II)
include(${DEAL_II_TARGET_CONFIG})  # the imported targets deal.ii / deal.ii.g with their dependencies
# The deal.II of this build type, chosen here rather than by $<CONFIG>, so that the installed
# package links a program to the deal.II the FEM library was compiled against, whatever its own type.
if(CMAKE_BUILD_TYPE STREQUAL "Debug")
  set(crushband_deal_ii ${DEAL_II_TARGET_DEBUG})
else()
  set(crushband_deal_ii ${DEAL_II_TARGET_RELEASE})
endif()

include(cmake/package.cmake)
add_subdirectory(version)

add_subdirectory(shared_material)
add_subdirectory(io)
add_subdirectory(scene)
add_subdirectory(sph)
add_subdirectory(fem_reference)
add_subdirectory(verification)
add_subdirectory(apps)
crushband_install_package()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
