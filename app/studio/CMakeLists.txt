# Blendmetric Studio: the animator's desktop app (GLFW + Dear ImGui) on the one renderer.
#
# Dear ImGui's OpenGL3 backend is compiled from the libimgui-dev package's own source with
# its "custom loader" switch, so it calls GL through the same function pointers as the
# renderer (gl_functions.h); the prebuilt copy in libimgui.a loads libGL itself, which
# would not reach an OSMesa context (headless screenshots and tests).
set(IMGUI_BACKEND_DIR /usr/share/doc/libimgui-dev/examples/backends)
if(NOT EXISTS ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "libimgui-dev's ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp is missing "
                      "(packaging/install-deps.sh installs libimgui-dev)")
endif()
add_library(blendmetric_imgui_gl STATIC ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
target_compile_definitions(blendmetric_imgui_gl PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(blendmetric_imgui_gl PRIVATE -include ${PROJECT_SOURCE_DIR}/app/render/include/blendmetric/render/gl_functions.h -w)
target_include_directories(blendmetric_imgui_gl PRIVATE ${PROJECT_SOURCE_DIR}/app/render/include)
target_include_directories(blendmetric_imgui_gl PUBLIC /usr/include/imgui/backends)
target_link_libraries(blendmetric_imgui_gl PUBLIC PkgConfig::IMGUI)

file(GLOB STUDIO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(blendmetric_studio STATIC ${STUDIO_SOURCES})
add_library(blendmetric::studio ALIAS blendmetric_studio)
target_include_directories(blendmetric_studio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(blendmetric_studio PUBLIC blendmetric_render blendmetric_imgui_gl PkgConfig::IMGUI glfw
                      PRIVATE nlohmann_json::nlohmann_json)

add_executable(blendmetric-studio main.cpp)
target_link_libraries(blendmetric-studio PRIVATE blendmetric_studio CLI11::CLI11)
install(TARGETS blendmetric-studio RUNTIME DESTINATION bin)
