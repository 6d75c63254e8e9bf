file(GLOB CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(blendmetric ${CLI_SOURCES})
target_link_libraries(blendmetric PRIVATE blendmetric::core blendmetric_render CLI11::CLI11 nlohmann_json::nlohmann_json)
install(TARGETS blendmetric RUNTIME DESTINATION bin)
