# blendmetric_render — the one OpenGL renderer: context backends (OSMesa offscreen, GLFW
# window), the mesh drawing, images. Shared by the CLI and the Studio; core stays GL-free.
file(GLOB SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*.vert ${PROJECT_SOURCE_DIR}/shaders/*.frag)
set(SHADERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
string(REPLACE ";" "|" SHADER_ARG "${SHADER_FILES}")
add_custom_command(
  OUTPUT ${SHADERS_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUT=${SHADERS_CPP} -DROOT=${PROJECT_SOURCE_DIR}/shaders "-DFILES=${SHADER_ARG}"
          -DINCLUDE=blendmetric/render/embedded_shaders.h -DNAMESPACE=blendmetric::render -DFUNCTION=embedded_shaders
          -P ${PROJECT_SOURCE_DIR}/core/embed_assets.cmake
  DEPENDS ${SHADER_FILES} ${PROJECT_SOURCE_DIR}/core/embed_assets.cmake
  COMMENT "Embedding shaders"
  VERBATIM)

file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(blendmetric_render STATIC ${RENDER_SOURCES} ${SHADERS_CPP})
add_library(blendmetric::render ALIAS blendmetric_render)
target_include_directories(blendmetric_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# No libGL: every GL function is loaded from the current backend (gl_functions.h), and
# GLFW opens the system's libGL itself.
target_link_libraries(blendmetric_render PUBLIC blendmetric::core glm::glm PRIVATE PkgConfig::OSMESA glfw PkgConfig::STB)
