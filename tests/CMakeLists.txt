# One test binary for the whole suite (fewer links on a 2-core machine); the sources
# mirror core/src and app/.
file(GLOB_RECURSE TEST_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/core/*.cpp ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
set(LOAD_TEST_SUPPORT ${CMAKE_CURRENT_SOURCE_DIR}/support/cli_runner.cpp ${CMAKE_CURRENT_SOURCE_DIR}/support/study_fixture.cpp)
add_executable(blendmetric_tests ${TEST_SOURCES})
pkg_check_modules(TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_include_directories(blendmetric_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(blendmetric_tests PRIVATE blendmetric::core blendmetric_render blendmetric_studio blendmetric::server
                      PkgConfig::STB GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json PkgConfig::TEST_HTTPLIB)
target_compile_definitions(blendmetric_tests PRIVATE
  BLENDMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BLENDMETRIC_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  BLENDMETRIC_CLI="$<TARGET_FILE:blendmetric>"
  BLENDMETRIC_STUDIO="$<TARGET_FILE:blendmetric-studio>")
add_dependencies(blendmetric_tests blendmetric blendmetric-studio)
if(TARGET web)
  add_dependencies(blendmetric_tests web)
endif()
include(GoogleTest)
# LeakSanitizer reads its suppressions (Mesa's and GLFW's process-lifetime allocations)
# in every test, and in the executables the tests start.
set(LSAN_ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
gtest_discover_tests(blendmetric_tests DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${LSAN_ENV}")

# The browser test of the web experiment (tests/web): chromium + playwright-core. It
# skips itself, with a message, when chromium, playwright-core or the page is missing.
if(BLENDMETRIC_NODE)
  add_test(NAME web_browser_hit COMMAND ${BLENDMETRIC_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_hit.test.mjs)
  set_tests_properties(web_browser_hit PROPERTIES TIMEOUT 300 RESOURCE_LOCK chromium
    ENVIRONMENT "BLENDMETRIC_CLI=$<TARGET_FILE:blendmetric>;BLENDMETRIC_WEB_DIR=${BLENDMETRIC_WEB_BUILD_DIR};${LSAN_ENV}")
  # The participant pages at phone (portrait, landscape) and desktop sizes: refusals,
  # double taps, tabs, timeouts, a server down; bounded to about 3 minutes on 2 cores.
  add_test(NAME web_participant_pages COMMAND ${BLENDMETRIC_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web/participant_pages.test.mjs)
  set_tests_properties(web_participant_pages PROPERTIES TIMEOUT 300 RESOURCE_LOCK chromium
    ENVIRONMENT "BLENDMETRIC_CLI=$<TARGET_FILE:blendmetric>;BLENDMETRIC_WEB_DIR=${BLENDMETRIC_WEB_BUILD_DIR};${LSAN_ENV}")
else()
  message(STATUS "Node.js not found: the browser tests of the web experiment are not run")
endif()

# Load and crash test of the experiment server (a program, bounded): 50 participants,
# 3,000 answers, the server killed with SIGKILL halfway and restarted. The full-size
# runs (200 participants, 20,000 answers, paced and unpaced) are in the README.
add_executable(blendmetric_load_test ${CMAKE_CURRENT_SOURCE_DIR}/load/load_test.cpp ${LOAD_TEST_SUPPORT})
target_include_directories(blendmetric_load_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(blendmetric_load_test PRIVATE blendmetric::core blendmetric::server GTest::gtest nlohmann_json::nlohmann_json
                      PkgConfig::TEST_HTTPLIB)
target_compile_definitions(blendmetric_load_test PRIVATE BLENDMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           BLENDMETRIC_CLI="$<TARGET_FILE:blendmetric>")
add_dependencies(blendmetric_load_test blendmetric)
add_test(NAME server_load_and_kill COMMAND blendmetric_load_test --workers 50 --answers 3000 --kill-at 0.5)
set_tests_properties(server_load_and_kill PROPERTIES TIMEOUT 600 ENVIRONMENT "${LSAN_ENV}")

# The install tree and the .deb (packaging/check-package.sh); the sanitizer build skips
# it, its binaries are not what ships.
if(NOT BLENDMETRIC_SANITIZE)
  add_test(NAME Packaging.InstallAndDebianPackage
           COMMAND ${PROJECT_SOURCE_DIR}/packaging/check-package.sh ${CMAKE_BINARY_DIR})
  set_tests_properties(Packaging.InstallAndDebianPackage PROPERTIES ENVIRONMENT "${LSAN_ENV}")
endif()

# The layering as a check: no include crosses a layer (tests/layering/check_layering.cmake),
# and the check itself fails on a fixture tree with two crossings.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.cmake)
add_test(NAME layering_check_fails_on_a_crossing COMMAND ${CMAKE_COMMAND}
         -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/crossing
         -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.cmake)
set_tests_properties(layering_check_fails_on_a_crossing PROPERTIES PASS_REGULAR_EXPRESSION
  "core/src/bad.cpp: #include \"render/camera.h\" \\(core must not include render\\).*app/render/uses_cli.cpp")
