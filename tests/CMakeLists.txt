# One test binary per library, each linking only what it tests (libigl's per-module
# tests): a test that reached across a layer would not link. The sources mirror
# core/src and app/; tests/support holds the fixtures they share (core only).
include(GoogleTest)
pkg_check_modules(TEST_HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
# LeakSanitizer reads its suppressions (Mesa's and GLFW's process-lifetime allocations)
# in every test, and in the executables the tests start.
set(LSAN_ENV "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")

file(GLOB SUPPORT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp)
add_library(blendmetric_test_support STATIC ${SUPPORT_SOURCES})
target_include_directories(blendmetric_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(blendmetric_test_support PUBLIC blendmetric::core GTest::gtest)
target_compile_definitions(blendmetric_test_support PUBLIC
  BLENDMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  BLENDMETRIC_TEST_OUTPUT_DIR="${CMAKE_CURRENT_BINARY_DIR}"
  BLENDMETRIC_CLI="$<TARGET_FILE:blendmetric>"
  BLENDMETRIC_STUDIO="$<TARGET_FILE:blendmetric-studio>")

# blendmetric_add_tests(<name> <folder under tests/> <libraries...>): a GoogleTest binary
# of the folder's *_test.cpp files, linked with the support fixtures and the libraries.
function(blendmetric_add_tests name folder)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE blendmetric_test_support ${ARGN} GTest::gtest GTest::gtest_main)
  # The CLI and the Studio are run as programs by some tests (never linked).
  add_dependencies(${name} blendmetric blendmetric-studio)
  if(TARGET web)
    add_dependencies(${name} web)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "${LSAN_ENV}")
endfunction()

blendmetric_add_tests(blendmetric_core_tests core nlohmann_json::nlohmann_json)
blendmetric_add_tests(blendmetric_render_tests app/render blendmetric::render)
blendmetric_add_tests(blendmetric_server_tests app/server blendmetric::server nlohmann_json::nlohmann_json
                      PkgConfig::TEST_HTTPLIB)
blendmetric_add_tests(blendmetric_cli_tests app/cli blendmetric::server nlohmann_json::nlohmann_json PkgConfig::STB)
blendmetric_add_tests(blendmetric_studio_tests app/studio blendmetric::studio)

# The browser test of the web experiment (tests/web): chromium + playwright-core. It
# skips itself, with a message, when chromium, playwright-core or the page is missing.
if(BLENDMETRIC_NODE)
  add_test(NAME web_browser_hit COMMAND ${BLENDMETRIC_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web/browser_hit.test.mjs)
  set_tests_properties(web_browser_hit PROPERTIES TIMEOUT 300 RESOURCE_LOCK chromium
    ENVIRONMENT "BLENDMETRIC_CLI=$<TARGET_FILE:blendmetric>;BLENDMETRIC_WEB_DIR=${BLENDMETRIC_WEB_BUILD_DIR};${LSAN_ENV}")
  # The participant pages at phone (portrait, landscape) and desktop sizes: refusals,
  # double taps, tabs, timeouts, a server down; bounded to about 3 minutes on 2 cores.
  add_test(NAME web_participant_pages COMMAND ${BLENDMETRIC_NODE} --test ${CMAKE_CURRENT_SOURCE_DIR}/web/participant_pages.test.mjs)
  set_tests_properties(web_participant_pages PROPERTIES TIMEOUT 420 RESOURCE_LOCK chromium
    ENVIRONMENT "BLENDMETRIC_CLI=$<TARGET_FILE:blendmetric>;BLENDMETRIC_WEB_DIR=${BLENDMETRIC_WEB_BUILD_DIR};${LSAN_ENV}")
else()
  message(STATUS "Node.js not found: the browser tests of the web experiment are not run")
endif()

# Load and crash test of the experiment server (a program, bounded): 50 participants,
# 3,000 answers, the server killed with SIGKILL halfway and restarted. The full-size
# runs (200 participants, 20,000 answers, paced and unpaced) are in the README.
add_executable(blendmetric_load_test ${CMAKE_CURRENT_SOURCE_DIR}/load/load_test.cpp)
target_link_libraries(blendmetric_load_test PRIVATE blendmetric_test_support blendmetric::server nlohmann_json::nlohmann_json
                      PkgConfig::TEST_HTTPLIB)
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
# and the check itself fails on a fixture tree with three crossings.
add_test(NAME layering COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.cmake)
add_test(NAME layering_check_fails_on_a_crossing COMMAND ${CMAKE_COMMAND}
         -DROOT=${CMAKE_CURRENT_SOURCE_DIR}/layering/crossing
         -P ${CMAKE_CURRENT_SOURCE_DIR}/layering/check_layering.cmake)
set_tests_properties(layering_check_fails_on_a_crossing PROPERTIES PASS_REGULAR_EXPRESSION
  "core/src/bad.cpp: #include \"render/camera.h\" \\(core must not include render\\).*app/render/uses_cli.cpp.*app/server/uses_studio.cpp: #include \"blendmetric/studio/studio_app.h\" \\(server must not include studio\\)")

# One .clang-format for the tree, as a check (skips itself without clang-format or git).
find_program(BLENDMETRIC_CLANG_FORMAT NAMES clang-format-14 clang-format)
add_test(NAME formatting COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR}
         -DCLANG_FORMAT=${BLENDMETRIC_CLANG_FORMAT} -P ${CMAKE_CURRENT_SOURCE_DIR}/format/check_format.cmake)
