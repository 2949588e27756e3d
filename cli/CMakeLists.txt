find_package(nlohmann_json 3.11 CONFIG REQUIRED)
# atelier-bin is the program; `atelier` (launcher.c) starts it with huge pages for malloc.
# The batch's plan (globs, templates, shards, hashes): pure, unit-tested without GL.
add_library(atelier_batch_plan STATIC batch/batch_plan.cpp)
target_include_directories(atelier_batch_plan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atelier_batch_plan PUBLIC atelier_core atelier_media nlohmann_json::nlohmann_json)

add_executable(atelier-bin main.cpp render_command.cpp info_command.cpp styles_command.cpp
                           serve_command.cpp batch_command.cpp batch/batch_runner.cpp batch/batch_reporter.cpp
                           batch/batch_outputs.cpp batch/batch_config.cpp batch/batch_watch.cpp
                           job_flags.cpp turntable_command.cpp)
# The import heap bound (ImportOptions::maxMemoryBytes) holds in this executable: it links the
# replaced operator new (renderer/import/src/allocation_hooks.cpp).
target_link_libraries(atelier-bin PRIVATE atelier_api atelier_pool atelier_gl atelier_media atelier_import
                                          atelier_importers atelier_batch_plan atelier::allocation_hooks
                                          CLI11::CLI11 nlohmann_json::nlohmann_json)

add_executable(atelier launcher.c)
# Static and without the project's sanitizer flags: it must start in about a millisecond.
set_property(TARGET atelier PROPERTY COMPILE_OPTIONS -Wall -Wextra)
set_property(TARGET atelier PROPERTY LINK_OPTIONS -static)
set_target_properties(atelier PROPERTIES LINKER_LANGUAGE C)
add_dependencies(atelier atelier-bin)
