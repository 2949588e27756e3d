find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_package(OpenSSL REQUIRED)

file(GLOB ATELIER_WEB_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/web/*.html ${PROJECT_SOURCE_DIR}/web/*.js ${PROJECT_SOURCE_DIR}/web/*.css)
set(ATELIER_WEB_CPP ${CMAKE_CURRENT_BINARY_DIR}/embedded_web.cpp)
atelier_embed_files(${ATELIER_WEB_CPP} atelier::server::web ${ATELIER_WEB_FILES} ${PROJECT_SOURCE_DIR}/docs/openapi.json)

# The HTTP service. Depends on the renderer, never the reverse.
add_library(atelier_server STATIC
  api_server.cpp
  model_store.cpp
  render_pool.cpp
  metrics.cpp
  sha256.cpp
  ${ATELIER_WEB_CPP})
target_include_directories(atelier_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atelier_server PUBLIC atelier_renderer PRIVATE PkgConfig::HTTPLIB OpenSSL::Crypto assimp::assimp)
