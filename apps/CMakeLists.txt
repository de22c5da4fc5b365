add_executable(crushband crushband.cpp)
target_link_libraries(crushband PRIVATE verification fem_reference version CLI11::CLI11)
install(TARGETS crushband RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
