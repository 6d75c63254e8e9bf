# blendmetric::core — geometry, rigs, features, experiment, learning. No OpenGL or UI.
file(GLOB_RECURSE CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)

# Shipped presets and metrics are embedded so an installed binary needs no data path.
file(GLOB EMBEDDED_ASSETS CONFIGURE_DEPENDS
     ${PROJECT_SOURCE_DIR}/assets/presets/*.json ${PROJECT_SOURCE_DIR}/assets/metrics/*.json
     ${PROJECT_SOURCE_DIR}/assets/metrics/*.txt)
set(EMBED_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_assets.cpp)
# A CMake list cannot pass through a custom command's argument: join with '|'.
string(REPLACE ";" "|" EMBEDDED_ASSET_ARG "${EMBEDDED_ASSETS}")
add_custom_command(
  OUTPUT ${EMBED_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${EMBED_CPP} -DROOT=${PROJECT_SOURCE_DIR}/assets
          "-DFILES=${EMBEDDED_ASSET_ARG}" -DINCLUDE=blendmetric/io/embedded_assets.h
          -DNAMESPACE=blendmetric -DFUNCTION=embedded_assets -P ${PROJECT_SOURCE_DIR}/core/embed_assets.cmake
  DEPENDS ${EMBEDDED_ASSETS} ${PROJECT_SOURCE_DIR}/core/embed_assets.cmake
  COMMENT "Embedding assets"
  VERBATIM)

add_library(blendmetric_core ${CORE_SOURCES} ${EMBED_CPP})
add_library(blendmetric::core ALIAS blendmetric_core)
target_include_directories(blendmetric_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(blendmetric_core
  PUBLIC Eigen3::Eigen
  PRIVATE OpenMeshCore Ceres::ceres nlohmann_json::nlohmann_json)
target_compile_definitions(blendmetric_core PUBLIC BLENDMETRIC_VERSION="${PROJECT_VERSION}")

# OpenMesh's property containers trip GCC 12's -Wmaybe-uninitialized inside libstdc++
# when sanitizers are on (a false positive in the package's headers, not our code).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(src/geometry/mesh_io.cpp PROPERTIES COMPILE_OPTIONS -Wno-maybe-uninitialized)
endif()
