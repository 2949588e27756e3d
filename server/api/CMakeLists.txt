# The HTTP API: routes, job parsing, caches, models and uploads, metrics, the web client's
# files. GL-free: it renders through a RenderService (tests and fuzzers give their own).
file(GLOB ATELIER_WEB_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/*.html ${PROJECT_SOURCE_DIR}/web/*.js ${PROJECT_SOURCE_DIR}/web/*.css)
set(ATELIER_WEB_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_web.cpp)
atelier_embed_files(${ATELIER_WEB_CPP} atelier::server::web ${ATELIER_WEB_FILES} ${PROJECT_SOURCE_DIR}/docs/openapi.json)

add_library(atelier_api STATIC
  src/api_server.cpp
  src/info_routes.cpp
  src/model_routes.cpp
  src/render_routes.cpp
  src/render_handler.cpp
  src/turntable_handler.cpp
  src/job_request.cpp
  src/json_response.cpp
  src/deadline_timer.cpp
  src/model_store.cpp
  src/environment_store.cpp
  src/folder_paths.cpp
  src/upload_bundle.cpp
  src/metrics.cpp
  src/process_metrics.cpp
  ${ATELIER_WEB_CPP})
target_include_directories(atelier_api PUBLIC include PRIVATE src)
target_link_libraries(atelier_api PUBLIC atelier_core atelier_http atelier_service atelier_importers
  PRIVATE atelier_media atelier_import PkgConfig::LIBARCHIVE)
