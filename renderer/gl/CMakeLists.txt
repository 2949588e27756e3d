# GL: the EGL context, GPU resources, passes, readback, and each style's GL half (its
# programs and passes; the GL-free half, its parameters, is in core/src/styles/). Shaders are
# embedded from shaders/.
file(GLOB ATELIER_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*)
set(ATELIER_SHADERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
atelier_embed_files(${ATELIER_SHADERS_CPP} atelier::shaders ${ATELIER_SHADER_FILES})

add_library(atelier_gl STATIC
  src/gl_context.cpp
  src/gl_resources.cpp
  src/gpu_scene.cpp
  src/render_target.cpp
  src/readback.cpp
  src/renderer.cpp
  src/procedural_textures.cpp
  src/outline_pass.cpp
  src/band_uniforms.cpp
  src/style_registry.cpp
  src/styles/phong_style.cpp
  src/styles/cel_style.cpp
  src/styles/pencil_style.cpp
  src/styles/watercolor_style.cpp
  src/styles/gooch_style.cpp
  src/styles/pbr_style.cpp
  src/environment_textures.cpp
  ${ATELIER_SHADERS_CPP})
target_include_directories(atelier_gl PUBLIC include PRIVATE src)
target_link_libraries(atelier_gl PUBLIC atelier_core PRIVATE GLEW::GLEW OpenGL::OpenGL OpenGL::EGL)
