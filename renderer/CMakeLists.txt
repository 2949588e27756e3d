file(GLOB ATELIER_SHADER_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/shaders/*)
set(ATELIER_SHADERS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_shaders.cpp)
atelier_embed_files(${ATELIER_SHADERS_CPP} atelier::shaders ${ATELIER_SHADER_FILES})
file(GLOB ATELIER_PRESET_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/styles/*.json)
set(ATELIER_PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_presets.cpp)
atelier_embed_files(${ATELIER_PRESETS_CPP} atelier::presets ${ATELIER_PRESET_FILES})

# Pure logic (no GL, no EGL): jobs and their JSON, the style catalogue and parameter
# validation, camera, import, PNG. Unit tests, the sanitizer build and the HTTP side use
# only this.
add_library(atelier_core STATIC
  src/error.cpp
  src/camera.cpp
  src/render_job.cpp
  src/png_codec.cpp
  src/image_format.cpp
  src/animation.cpp
  src/texture_paths.cpp
  src/texture_decode.cpp
  src/scene_import.cpp
  src/confined_io.cpp
  src/import_reasons.cpp
  src/material_libraries.cpp
  src/sphere_scene.cpp
  src/allocation_budget.cpp
  src/style_params.cpp
  src/bands.cpp
  src/procedural.cpp
  src/sheet.cpp
  src/scene_json.cpp
  src/scene_blob.cpp
  src/premultiplied.cpp
  src/srgb.cpp
  src/style_schema.cpp
  src/style_catalogue.cpp
  src/job_json.cpp
  src/styles/phong_info.cpp
  src/styles/cel_info.cpp
  src/styles/pencil_info.cpp
  src/styles/watercolor_info.cpp
  src/styles/gooch_info.cpp
  ${ATELIER_PRESETS_CPP})
target_include_directories(atelier_core PUBLIC include PRIVATE src)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
target_link_libraries(atelier_core PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE assimp::assimp PNG::PNG PkgConfig::STB JPEG::JPEG PkgConfig::WEBP PkgConfig::WEBPMUX)

# GL: EGL context, GPU resources, passes, readback.
add_library(atelier_renderer STATIC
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
  ${ATELIER_SHADERS_CPP})
target_include_directories(atelier_renderer PUBLIC include PRIVATE src)
target_link_libraries(atelier_renderer PUBLIC atelier_core nlohmann_json::nlohmann_json PRIVATE GLEW::GLEW OpenGL::OpenGL OpenGL::EGL)

# Video files (MP4/H.264, GIF) through FFmpeg's libraries, in a module that atelier_video (the
# CLI's) loads on the first video: without FFmpeg installed everything else still runs
# (src/video_loader.cpp). Built beside atelier-bin, where the loader looks first.
add_library(atelier_video_ffmpeg MODULE src/video.cpp src/error.cpp)
target_include_directories(atelier_video_ffmpeg PRIVATE include)
target_link_libraries(atelier_video_ffmpeg PRIVATE PkgConfig::FFMPEG)
if(NOT ATELIER_SANITIZE)  # the sanitizers' runtimes are the executable's
  target_link_options(atelier_video_ffmpeg PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(atelier_video_ffmpeg PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/cli
                                                      CXX_VISIBILITY_PRESET hidden)
add_library(atelier_video STATIC src/video_loader.cpp)
target_include_directories(atelier_video PUBLIC include)
target_link_libraries(atelier_video PUBLIC atelier_core PRIVATE ${CMAKE_DL_LIBS})
add_dependencies(atelier_video atelier_video_ffmpeg)
