# Model files into Scenes through Assimp: texture references and decoding, the import's read
# root (ConfinedIOSystem), its memory budget. The only library that links Assimp.
add_library(atelier_import STATIC
  src/scene_import.cpp
  src/animation_import.cpp
  src/normal_generation.cpp
  src/material_import.cpp
  src/gltf_extensions.cpp
  src/confined_io.cpp
  src/source_log.cpp
  src/import_reasons.cpp
  src/material_libraries.cpp
  src/texture_paths.cpp
  src/texture_decode.cpp
  src/allocation_budget.cpp)
target_include_directories(atelier_import PUBLIC include PRIVATE src)
target_link_libraries(atelier_import PUBLIC atelier_core PRIVATE assimp::assimp PkgConfig::STB)

# The replaced global operator new/delete that make ImportOptions::maxMemoryBytes hold
# (allocation_hooks.cpp): a whole-process choice, so an executable opts in by linking this.
add_library(atelier_allocation_hooks OBJECT src/allocation_hooks.cpp)
target_include_directories(atelier_allocation_hooks PRIVATE src)
target_link_libraries(atelier_allocation_hooks PRIVATE atelier_core)
add_library(atelier::allocation_hooks ALIAS atelier_allocation_hooks)
