# Runs npm ci and build.mjs; a failure (no network, no registry) is reported and leaves
# no page, so the rest of the build and the tests go on (the browser tests then skip).
file(REMOVE_RECURSE ${OUT})
execute_process(COMMAND ${NPM} ci --no-audit --no-fund --prefer-offline
                WORKING_DIRECTORY ${SRC} RESULT_VARIABLE npm_rc OUTPUT_QUIET ERROR_VARIABLE npm_err)
if(NOT npm_rc EQUAL 0)
  message(WARNING "npm ci failed in ${SRC} (offline?): the web experiment is not built.\n${npm_err}")
  file(WRITE ${STAMP} "npm ci failed\n")
  return()
endif()
execute_process(COMMAND ${NODE} ${SRC}/build.mjs ${OUT} RESULT_VARIABLE node_rc)
if(NOT node_rc EQUAL 0)
  message(FATAL_ERROR "build.mjs failed")
endif()
file(WRITE ${STAMP} "built\n")
