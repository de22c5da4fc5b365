add_executable(crushband crushband.cpp)
target_link_libraries(crushband PRIVATE verification fem_reference CLI11::CLI11)
target_compile_definitions(crushband PRIVATE CRUSHBAND_VERSION="${PROJECT_VERSION}")
