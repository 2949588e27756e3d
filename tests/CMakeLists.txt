find_package(GTest REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)
include(GoogleTest)

set(ATELIER_TEST_OUTPUT ${PROJECT_BINARY_DIR}/test-output)
set(ATELIER_TEST_DEFINES
  ATELIER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  ATELIER_TEST_OUTPUT="${ATELIER_TEST_OUTPUT}"
  ATELIER_BINARY="$<TARGET_FILE:atelier>")

find_package(PkgConfig REQUIRED)
add_library(atelier_test_support STATIC support/image_compare.cpp support/test_paths.cpp support/run_process.cpp
  support/server_process.cpp support/raw_http.cpp support/zip_archive.cpp support/gltf_writer.cpp
  support/slow_import.cpp)
target_include_directories(atelier_test_support PUBLIC support)
target_compile_definitions(atelier_test_support PUBLIC ${ATELIER_TEST_DEFINES})
target_link_libraries(atelier_test_support PUBLIC atelier_core atelier_media GTest::gtest PRIVATE PkgConfig::LIBARCHIVE)

# White-box tests see a library's private headers (its src/) only where named here.
set(ATELIER_IMPORT_SRC ${PROJECT_SOURCE_DIR}/renderer/import/src)
set(ATELIER_GL_SRC ${PROJECT_SOURCE_DIR}/renderer/gl/src)
set(ATELIER_HTTP_SRC ${PROJECT_SOURCE_DIR}/server/http/src)
set(ATELIER_API_SRC ${PROJECT_SOURCE_DIR}/server/api/src)
set(ATELIER_IMPORTERS_SRC ${PROJECT_SOURCE_DIR}/engine/importers/src)

# Pure logic: no GL context, safe under the sanitizers.
add_executable(atelier_unit_tests
  unit/camera_test.cpp
  unit/render_job_test.cpp
  unit/png_test.cpp
  unit/texture_paths_test.cpp
  unit/scene_import_test.cpp
  unit/gltf_extensions_test.cpp
  unit/readback_test.cpp
  unit/styles_test.cpp
  unit/scene_blob_test.cpp
  unit/content_key_test.cpp
  unit/passes_test.cpp
  unit/image_format_test.cpp
  unit/turntable_test.cpp
  unit/environment_test.cpp)
target_include_directories(atelier_unit_tests PRIVATE ${ATELIER_IMPORT_SRC})
target_link_libraries(atelier_unit_tests PRIVATE atelier_core atelier_import atelier_media atelier_test_support GTest::gtest_main PkgConfig::WEBP PkgConfig::WEBPDEMUX PkgConfig::LCMS2 JPEG::JPEG)
gtest_discover_tests(atelier_unit_tests TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60)

# The engine's policy as logic (queue, frame memory, GPU copies): threads of its own, no GL. Its
# own executable so that make test-tsan builds and runs it without the rest of the unit tests.
add_executable(atelier_engine_tests engine/memory_budget_test.cpp engine/render_queue_test.cpp
  engine/frame_reservation_test.cpp engine/scene_residency_test.cpp)
target_link_libraries(atelier_engine_tests PRIVATE atelier_service GTest::gtest_main)
gtest_discover_tests(atelier_engine_tests TEST_PREFIX "engine." DISCOVERY_TIMEOUT 60)

# The import heap budget with the replaced operator new it needs: its own executable, since
# linking atelier::allocation_hooks is a whole-process choice (it hides new/delete mismatches
# from ASan), which the other unit tests do not make.
add_executable(atelier_budget_tests unit/allocation_budget_test.cpp)
target_include_directories(atelier_budget_tests PRIVATE ${ATELIER_IMPORT_SRC})
target_link_libraries(atelier_budget_tests PRIVATE atelier_import atelier_test_support atelier::allocation_hooks GTest::gtest_main)
gtest_discover_tests(atelier_budget_tests TEST_PREFIX "unit." DISCOVERY_TIMEOUT 60)

# The HTTP side without sockets or GL (a render service that answers at once).
add_executable(atelier_server_tests server/server_test.cpp
  server/upload_bundle_test.cpp server/sandbox_escapes_test.cpp server/environment_request_test.cpp)
target_include_directories(atelier_server_tests PRIVATE ${ATELIER_API_SRC} ${ATELIER_HTTP_SRC})
target_link_libraries(atelier_server_tests PRIVATE atelier_api atelier_import atelier_test_support PkgConfig::WEBPDEMUX GTest::gtest_main)
gtest_discover_tests(atelier_server_tests TEST_PREFIX "server." DISCOVERY_TIMEOUT 60)

# Offscreen renders on llvmpipe (or a GPU): golden images and image properties.
add_executable(atelier_gl_tests
  gl/gl_test_environment.cpp
  gl/golden_test.cpp
  gl/render_properties_test.cpp
  gl/style_properties_test.cpp gl/pencil_tone_test.cpp gl/watercolor_test.cpp
  gl/white_model_test.cpp
  gl/line_ends_test.cpp gl/gl_resources_test.cpp
  gl/material_suite.cpp gl/material_suite_test.cpp gl/material_alpha_test.cpp gl/material_uv_test.cpp
  gl/pbr_test.cpp gl/passes_test.cpp)
target_include_directories(atelier_gl_tests PRIVATE ${ATELIER_GL_SRC})
target_link_libraries(atelier_gl_tests PRIVATE atelier_gl atelier_import atelier_test_support GTest::gtest)
gtest_discover_tests(atelier_gl_tests TEST_PREFIX "gl." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The atelier executable as users run it: exit codes, messages, output files.
add_executable(atelier_cli_tests cli/cli_test.cpp cli/batch_test.cpp cli/turntable_test.cpp)
target_link_libraries(atelier_cli_tests PRIVATE atelier_test_support nlohmann_json::nlohmann_json PkgConfig::WEBPDEMUX PkgConfig::FFMPEG GTest::gtest_main)
add_dependencies(atelier_cli_tests atelier)
gtest_discover_tests(atelier_cli_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# The HTTP API against a real `atelier serve` on a loopback port.
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(atelier_http_tests http/http_test.cpp http/hostile_test.cpp http/deadline_test.cpp
  http/import_isolation_test.cpp http/memory_test.cpp http/drain_test.cpp http/upload_test.cpp
  http/upload_paths_test.cpp http/memory_bounds_test.cpp http/protocol_test.cpp
  http/content_key_test.cpp)
target_link_libraries(atelier_http_tests PRIVATE atelier_test_support PkgConfig::HTTPLIB nlohmann_json::nlohmann_json GTest::gtest_main)
# Tests that measure what they get under load: one at a time, never beside another's load.
add_executable(atelier_overload_tests http/overload_test.cpp)
target_link_libraries(atelier_overload_tests PRIVATE atelier_test_support nlohmann_json::nlohmann_json GTest::gtest_main)
add_dependencies(atelier_http_tests atelier)
gtest_discover_tests(atelier_http_tests TEST_PREFIX "http." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
gtest_discover_tests(atelier_overload_tests TEST_PREFIX "http." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# Fuzz targets (libFuzzer with ATELIER_FUZZ) and their corpus replays.
add_subdirectory(fuzz)

# The web client in Debian's chromium (playwright-core from tests/browser/node_modules).
find_program(NODE node REQUIRED)
add_test(NAME browser.client
  COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/client.test.mjs $<TARGET_FILE:atelier> ${PROJECT_SOURCE_DIR}/samples ${ATELIER_TEST_OUTPUT}/browser)
set_tests_properties(browser.client PROPERTIES TIMEOUT 600)
# docs/openapi.json against the OpenAPI schema with a real validator (tests/browser's npm deps).
add_test(NAME docs.openapi_valid
  COMMAND ${NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser/openapi_valid.mjs ${PROJECT_SOURCE_DIR}/docs/openapi.json)

# Three servers behind Debian's HAProxy with deploy/haproxy/haproxy.cfg: affinity, failover on
# kill -9, a rolling restart with no failed request, uploads shared through one data folder.
find_program(PYTHON3 python3 REQUIRED)
# The Python client (clients/python, imported from the source tree, no pip) against a real
# `atelier serve` with and without --token: every operation of docs/openapi.json covered both
# ways, and every answer it gets matching the schema the spec declares for its status.
add_test(NAME clients.python
  COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/python/client_test.py $<TARGET_FILE:atelier> ${PROJECT_SOURCE_DIR} ${ATELIER_TEST_OUTPUT}/python-client)
set_tests_properties(clients.python PROPERTIES TIMEOUT 180)
# /metrics parsed by Prometheus's own client library (Debian's python3-prometheus-client) and
# held to its naming conventions and to the series an operator alerts on.
add_test(NAME metrics.exposition
  COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/metrics/exposition_test.py $<TARGET_FILE:atelier> ${PROJECT_SOURCE_DIR})
set_tests_properties(metrics.exposition PROPERTIES TIMEOUT 120)
find_program(HAPROXY haproxy PATHS /usr/sbin REQUIRED)
add_test(NAME fleet.load_balancer
  COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/fleet/fleet_test.py $<TARGET_FILE:atelier> ${PROJECT_SOURCE_DIR} ${ATELIER_TEST_OUTPUT}/fleet)
set_tests_properties(fleet.load_balancer PROPERTIES TIMEOUT 300 ENVIRONMENT "PATH=/usr/sbin:/usr/bin:/bin")

# deploy/ and docker/ checked offline: manifests parse and build (kubectl kustomize where
# installed), their flags, variables, ports and probe paths exist in the binary.
add_test(NAME deploy.manifests
  COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/deploy/manifests_test.py $<TARGET_FILE:atelier> ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.manifests PROPERTIES TIMEOUT 120 ENVIRONMENT "PATH=/usr/sbin:/usr/bin:/bin")

# Every file of Debian's assimp-testmodels: renders or fails cleanly, never crashes or hangs.
add_executable(atelier_corpus_sweep corpus/corpus_sweep.cpp)
target_link_libraries(atelier_corpus_sweep PRIVATE atelier_test_support)
add_dependencies(atelier_corpus_sweep atelier)
add_test(NAME corpus.assimp_testmodels
  COMMAND atelier_corpus_sweep /usr/share/assimp/models ${ATELIER_TEST_OUTPUT}/corpus)
set_tests_properties(corpus.assimp_testmodels PROPERTIES TIMEOUT 1200)
