file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(blendmetric_benchmarks ${BENCH_SOURCES} ${PROJECT_SOURCE_DIR}/tests/support/analytic_meshes.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/test_rigs.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/simulated_triplets.cpp
               ${PROJECT_SOURCE_DIR}/tests/support/triplet_lists.cpp)
target_include_directories(blendmetric_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(blendmetric_benchmarks PRIVATE blendmetric::core blendmetric_studio benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(blendmetric_benchmarks PRIVATE BLENDMETRIC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
