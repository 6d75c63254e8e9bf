# The web experiment: `npm ci` (versions pinned by package-lock.json) and build.mjs copy
# our sources and the jsPsych bundles into ${CMAKE_BINARY_DIR}/web, which `study
# create` copies into each study folder. Without Node.js/npm, or offline, the page is
# not built: the build says so, `study create` asks for --web-dir and the browser
# tests skip.
find_program(BLENDMETRIC_NODE node)
find_program(BLENDMETRIC_NPM npm)
set(BLENDMETRIC_WEB_BUILD_DIR ${CMAKE_BINARY_DIR}/web CACHE INTERNAL "The built web page")
if(BLENDMETRIC_NODE AND BLENDMETRIC_NPM)
  file(GLOB WEB_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
  add_custom_command(
    OUTPUT ${CMAKE_BINARY_DIR}/web.stamp
    COMMAND ${CMAKE_COMMAND} -DNPM=${BLENDMETRIC_NPM} -DNODE=${BLENDMETRIC_NODE}
            -DSRC=${CMAKE_CURRENT_SOURCE_DIR} -DOUT=${BLENDMETRIC_WEB_BUILD_DIR}
            -DSTAMP=${CMAKE_BINARY_DIR}/web.stamp -P ${CMAKE_CURRENT_SOURCE_DIR}/build_web.cmake
    DEPENDS ${WEB_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
            ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs ${CMAKE_CURRENT_SOURCE_DIR}/build_web.cmake
    COMMENT "Building the web experiment (npm ci, build.mjs)"
    VERBATIM)
  add_custom_target(web ALL DEPENDS ${CMAKE_BINARY_DIR}/web.stamp)
  install(DIRECTORY ${BLENDMETRIC_WEB_BUILD_DIR}/ DESTINATION share/blendmetric/web OPTIONAL)
else()
  message(STATUS "Node.js/npm not found: the web experiment is not built (study create will need --web-dir)")
endif()
