# The renderer's four libraries, each in its own folder with its own include root
# (include/atelier/<module>/): a target sees only the headers of what it links, so GL-free
# code cannot include a GL header, and nothing but atelier_import sees Assimp's.
#   core/   atelier_core    jobs, styles' parameters, scenes as data, colours: no GL, no I/O libraries
#   import/ atelier_import  model files into Scenes (Assimp, texture decoding, confinement)
#   media/  atelier_media   images out: PNG, WebP, JPEG, animated WebP, video (FFmpeg module)
#   gl/     atelier_gl      the EGL context, GPU resources, passes and the styles' GL halves
add_subdirectory(core)
add_subdirectory(import)
add_subdirectory(media)
add_subdirectory(gl)
