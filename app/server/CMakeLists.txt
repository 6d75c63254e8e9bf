# The experiment server: request parsing, the SQLite store, the assignment policy (no
# HTTP), the HTTP routes over it and the export of the collected answers. Linked by the
# CLI (`serve`, `study export`) and the tests.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(SQLite3 REQUIRED)
find_package(Threads REQUIRED)
file(GLOB SERVER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(blendmetric_server STATIC ${SERVER_SOURCES})
add_library(blendmetric::server ALIAS blendmetric_server)
target_include_directories(blendmetric_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(blendmetric_server
  PUBLIC blendmetric::core
  PRIVATE PkgConfig::HTTPLIB SQLite::SQLite3 Threads::Threads nlohmann_json::nlohmann_json)
