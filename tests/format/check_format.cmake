# The tree's one .clang-format as a check (CTest `formatting`): fails, naming the files,
# when a tracked C++ file differs from what clang-format makes of it. Skipped (with a
# message) where clang-format or git is missing.
# Run: cmake -DROOT=<source tree> -DCLANG_FORMAT=<clang-format> -P check_format.cmake
cmake_minimum_required(VERSION 3.25)
find_program(GIT git)
if(NOT CLANG_FORMAT OR NOT GIT OR NOT EXISTS ${ROOT}/.git)
  message(STATUS "formatting: skipped (no clang-format, git or checkout)")
  return()
endif()
execute_process(COMMAND ${GIT} ls-files "*.cpp" "*.h" WORKING_DIRECTORY ${ROOT}
                OUTPUT_VARIABLE files OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REPLACE "\n" ";" files "${files}")
set(bad "")
foreach(f ${files})
  execute_process(COMMAND ${CLANG_FORMAT} --dry-run --Werror ${f} WORKING_DIRECTORY ${ROOT}
                  RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
  if(NOT rc EQUAL 0)
    string(APPEND bad "\n  ${f}")
  endif()
endforeach()
if(bad)
  message(FATAL_ERROR "formatting: not as .clang-format makes them (clang-format -i FILE):${bad}")
endif()
message(STATUS "formatting: every tracked C++ file as .clang-format makes it")
