# Imports in sandboxed worker processes (rlimits, Landlock, seccomp) and the worker itself.
add_library(atelier_importers STATIC
  src/sandbox.cpp
  src/import_protocol.cpp
  src/import_worker.cpp
  src/importer_pool.cpp)
target_include_directories(atelier_importers PUBLIC include PRIVATE src)
target_link_libraries(atelier_importers PUBLIC atelier_core atelier_import nlohmann_json::nlohmann_json
  Threads::Threads PRIVATE PkgConfig::SECCOMP)
