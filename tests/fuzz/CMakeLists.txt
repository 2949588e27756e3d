# Fuzz targets of the request path. With ATELIER_FUZZ (clang): libFuzzer executables, run by
# `make fuzz`. Always: a replay executable per target that `make test` runs over the seed
# corpus and every input that ever crashed (corpus/<target>, crashes/<target>).
set(ATELIER_FUZZ_TARGETS query_job json_job style_params multipart request scene_blob texture_decode
  environment_decode
  texture_paths scene_import upload_zip)
# Their replay runs each input's Assimp part in a sandboxed child (isolate.hpp): Debian's
# Assimp is not instrumented and may crash, which must not end the replay.
set(ATELIER_FUZZ_ISOLATED scene_import)
foreach(target ${ATELIER_FUZZ_TARGETS})
  if(ATELIER_FUZZ)
    add_executable(fuzz_${target} fuzz_${target}.cpp)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  else()
    set(replay replay_main.cpp)
    if(target IN_LIST ATELIER_FUZZ_ISOLATED)
      set(replay replay_isolated_main.cpp)
    endif()
    add_executable(fuzz_${target} fuzz_${target}.cpp ${replay})
    add_test(NAME fuzz.replay.${target}
      COMMAND fuzz_${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target} ${CMAKE_CURRENT_SOURCE_DIR}/crashes/${target})
    set_tests_properties(fuzz.replay.${target} PROPERTIES TIMEOUT 300)
  endif()
  target_link_libraries(fuzz_${target} PRIVATE atelier_api atelier_import atelier_media)
  target_compile_definitions(fuzz_${target} PRIVATE ATELIER_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_include_directories(fuzz_${target} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support
    ${PROJECT_SOURCE_DIR}/renderer/import/src ${PROJECT_SOURCE_DIR}/server/http/src
    ${PROJECT_SOURCE_DIR}/server/api/src)
endforeach()

# The Assimp fuzz target bounds the import heap as atelier-bin does (a corrupt element count
# fails with bad_alloc instead of exhausting the fuzzer's memory).
target_link_libraries(fuzz_scene_import PRIVATE atelier::allocation_hooks)
