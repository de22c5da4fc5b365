# The installed package: `cmake --install` puts the crushband program, the libraries, their
# headers and crushbandConfig.cmake under the prefix; `find_package(crushband)` then gives
# crushband::shared_material, crushband::io, ... as in this build.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# A library of the package: public headers in <dir>/include, installed as crushband::<name>.
function(crushband_package_library name)
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  # libcrushband_io.a rather than libio.a in a shared lib/.
  set_target_properties(${name} PROPERTIES OUTPUT_NAME crushband_${name})
  if(CRUSHBAND_ARCH_FLAGS)
    # Eigen aligns fixed-size types by the SIMD width, so code that shares them with these
    # libraries must be built for the same instruction set.
    target_compile_options(${name} INTERFACE $<INSTALL_INTERFACE:${CRUSHBAND_ARCH_FLAGS}>)
  endif()
  install(TARGETS ${name} EXPORT crushbandTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()

# The targets file and the config that finds what the libraries link (after all libraries).
function(crushband_install_package)
  set(config_dir ${CMAKE_INSTALL_LIBDIR}/cmake/crushband)
  set(CRUSHBAND_DEAL_II_DIR ${deal.II_DIR})  # for the config: the deal.II this build linked
  install(EXPORT crushbandTargets NAMESPACE crushband:: DESTINATION ${config_dir})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/crushbandConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/crushbandConfig.cmake
                                INSTALL_DESTINATION ${config_dir})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/crushbandConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/crushbandConfig.cmake ${PROJECT_BINARY_DIR}/crushbandConfigVersion.cmake
          DESTINATION ${config_dir})
endfunction()
