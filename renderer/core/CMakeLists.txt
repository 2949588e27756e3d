# Pure logic (no GL, no EGL, no Assimp, no codecs): render jobs and their JSON, the style
# catalogue and parameter validation, the camera, scenes as data and their blob format, contact
# sheets' layout. Unit tests, the sanitizer build and every other library build on this.
file(GLOB ATELIER_PRESET_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/styles/*.json)
set(ATELIER_PRESETS_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_presets.cpp)
atelier_embed_files(${ATELIER_PRESETS_CPP} atelier::presets ${ATELIER_PRESET_FILES})

add_library(atelier_core STATIC
  src/error.cpp
  src/camera.cpp
  src/colour.cpp
  src/render_job.cpp
  src/job_json.cpp
  src/style_params.cpp
  src/style_schema.cpp
  src/style_catalogue.cpp
  src/styles/phong_info.cpp
  src/styles/cel_info.cpp
  src/styles/pencil_info.cpp
  src/styles/watercolor_info.cpp
  src/styles/gooch_info.cpp
  src/styles/pbr_info.cpp
  src/bands.cpp
  src/procedural.cpp
  src/srgb.cpp
  src/premultiplied.cpp
  src/scene.cpp
  src/animation_summary.cpp
  src/sphere_scene.cpp
  src/scene_json.cpp
  src/scene_blob.cpp
  src/sheet.cpp
  src/resident_memory.cpp
  src/turntable.cpp
  src/environment.cpp
  src/environment_sampling.cpp
  src/environment_irradiance.cpp
  src/environment_prefilter.cpp
  src/studio_environment.cpp
  src/brdf_lut.cpp
  src/hdr_scan.cpp
  src/sha256.cpp
  src/source_files.cpp
  src/up_axis.cpp
  src/image_fit.cpp
  src/utc_time.cpp
  src/log_event.cpp
  src/gl_info.cpp
  src/render_passes.cpp
  src/pass_images.cpp
  ${ATELIER_PRESETS_CPP})
target_include_directories(atelier_core PUBLIC include PRIVATE src)
target_link_libraries(atelier_core PUBLIC glm::glm nlohmann_json::nlohmann_json PRIVATE PkgConfig::STB OpenSSL::Crypto)
