# One test binary for the whole suite (fewer links on a 2-core machine); the sources
# mirror core/src and app/.
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_executable(blendmetric_tests ${TEST_SOURCES})
target_include_directories(blendmetric_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(blendmetric_tests PRIVATE blendmetric::core blendmetric_render blendmetric_studio PkgConfig::STB GTest::gtest GTest::gtest_main
                      nlohmann_json::nlohmann_json)
target_compile_definitions(blendmetric_tests PRIVATE
  BLENDMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BLENDMETRIC_CLI="$<TARGET_FILE:blendmetric>"
  BLENDMETRIC_STUDIO="$<TARGET_FILE:blendmetric-studio>")
add_dependencies(blendmetric_tests blendmetric blendmetric-studio)
include(GoogleTest)
gtest_discover_tests(blendmetric_tests DISCOVERY_TIMEOUT 60
  PROPERTIES ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

# The install tree and the .deb (packaging/check-package.sh); the sanitizer build skips
# it, its binaries are not what ships.
if(NOT BLENDMETRIC_SANITIZE)
  add_test(NAME Packaging.InstallAndDebianPackage
           COMMAND ${PROJECT_SOURCE_DIR}/packaging/check-package.sh ${CMAKE_BINARY_DIR})
endif()
