configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/generated/buckle_version.h @ONLY)
file(GLOB _cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_executable(buckle ${_cli_sources})
target_include_directories(buckle PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(buckle PRIVATE buckle_optimize buckle_runner buckle_parallel buckle_io
                                     CLI11::CLI11 nlohmann_json::nlohmann_json buckle_warnings)
