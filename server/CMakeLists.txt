find_package(OpenSSL REQUIRED)
find_package(Boost 1.81 REQUIRED)
find_package(Threads REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(SECCOMP REQUIRED IMPORTED_TARGET libseccomp)

file(GLOB ATELIER_WEB_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/*.html ${PROJECT_SOURCE_DIR}/web/*.js ${PROJECT_SOURCE_DIR}/web/*.css)
set(ATELIER_WEB_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_web.cpp)
atelier_embed_files(${ATELIER_WEB_CPP} atelier::server::web ${ATELIER_WEB_FILES} ${PROJECT_SOURCE_DIR}/docs/openapi.json)

# HTTP/1.1 transport and request parsing over Boost.Beast: no GL, no renderer (fuzzed alone).
add_library(atelier_http STATIC
  http/utf8.cpp
  http/message.cpp
  http/target.cpp
  http/multipart.cpp
  http/router.cpp
  http/error_response.cpp
  http/beast_request.cpp
  http/exchange.cpp
  http/http_server.cpp)
target_include_directories(atelier_http PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atelier_http PUBLIC Boost::headers Threads::Threads nlohmann_json::nlohmann_json PRIVATE atelier_core)
target_compile_definitions(atelier_http PUBLIC BOOST_ASIO_NO_DEPRECATED)

# Imports in sandboxed worker processes (rlimits, Landlock, seccomp) and the worker itself.
add_library(atelier_import STATIC
  import/sandbox.cpp
  import/import_protocol.cpp
  import/import_worker.cpp
  import/importer_pool.cpp)
target_include_directories(atelier_import PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atelier_import PUBLIC atelier_core nlohmann_json::nlohmann_json PRIVATE PkgConfig::SECCOMP)

# The HTTP API: routes, job parsing, caches, models, metrics. GL-free: it renders through a
# RenderService (tests and fuzzers link this alone).
add_library(atelier_api STATIC
  api_server.cpp
  memory_budget.cpp
  turntable_handler.cpp
  info_routes.cpp
  model_routes.cpp
  render_routes.cpp
  render_handler.cpp
  render_costs.cpp
  job_request.cpp
  json_response.cpp
  deadline_timer.cpp
  model_store.cpp
  upload_bundle.cpp
  metrics.cpp
  sha256.cpp
  ${ATELIER_WEB_CPP})
target_include_directories(atelier_api PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atelier_api PUBLIC atelier_core atelier_http atelier_import PRIVATE OpenSSL::Crypto PkgConfig::LIBARCHIVE)

# The service `atelier serve` runs: the API with GL render workers. Depends on the renderer,
# never the reverse.
add_library(atelier_server STATIC render_pool.cpp)
target_link_libraries(atelier_server PUBLIC atelier_api atelier_renderer)
