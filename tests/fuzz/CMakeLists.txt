# Coverage-guided fuzzing (libFuzzer, clang) of the parsers for untrusted input, under
# AddressSanitizer and UndefinedBehaviorSanitizer. Built by the `fuzz` preset only; each
# target is a CTest test that runs for a bounded time from its corpus in corpus/<name>
# (new inputs it finds go to the build folder, never into the source tree).
set(BLENDMETRIC_FUZZ_SECONDS 20 CACHE STRING "Seconds each fuzz target runs under CTest")
function(blendmetric_fuzzer name corpus)
  add_executable(blendmetric_fuzz_${name} ${name}_fuzzer.cpp)
  target_link_libraries(blendmetric_fuzz_${name} PRIVATE blendmetric::core ${ARGN})
  target_compile_options(blendmetric_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(blendmetric_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${name})
  file(MAKE_DIRECTORY ${found})
  add_test(NAME fuzz_${name}
           COMMAND blendmetric_fuzz_${name} -max_total_time=${BLENDMETRIC_FUZZ_SECONDS} -timeout=10
                   -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 ${found}
                   ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus})
  set_tests_properties(fuzz_${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()
blendmetric_fuzzer(obj obj)
blendmetric_fuzzer(csv csv)
blendmetric_fuzzer(json json)
blendmetric_fuzzer(rig_json rig_json)
blendmetric_fuzzer(request request blendmetric::server)
blendmetric_fuzzer(gltf gltf)
