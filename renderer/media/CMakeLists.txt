# Images out: PNG (libpng), WebP and animated WebP (libwebp), JPEG (libjpeg-turbo), and video
# files (MP4/H.264, GIF) through FFmpeg's libraries in a module loaded on the first video, so
# that without FFmpeg installed everything else still runs (src/video_loader.cpp).
add_library(atelier_media STATIC
  src/png_codec.cpp
  src/image_format.cpp
  src/animated_webp.cpp
  src/video_loader.cpp
  src/environment_decode.cpp
  src/colour_profile.cpp)
target_include_directories(atelier_media PUBLIC include PRIVATE src)
target_link_libraries(atelier_media PUBLIC atelier_core
  PRIVATE PNG::PNG JPEG::JPEG PkgConfig::STB PkgConfig::WEBP PkgConfig::WEBPMUX PkgConfig::LCMS2 ${CMAKE_DL_LIBS})
add_dependencies(atelier_media atelier_video_ffmpeg)

# Built beside atelier-bin, where the loader looks first. Only FFmpeg and the core's error type.
add_library(atelier_video_ffmpeg MODULE src/ffmpeg_video.cpp ${PROJECT_SOURCE_DIR}/renderer/core/src/error.cpp)
target_include_directories(atelier_video_ffmpeg PRIVATE include src ${PROJECT_SOURCE_DIR}/renderer/core/include)
target_link_libraries(atelier_video_ffmpeg PRIVATE PkgConfig::FFMPEG)
if(NOT ATELIER_SANITIZE AND NOT ATELIER_TSAN)  # the sanitizers' runtimes are the executable's
  target_link_options(atelier_video_ffmpeg PRIVATE -Wl,--no-undefined)
endif()
set_target_properties(atelier_video_ffmpeg PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/cli
                                                      CXX_VISIBILITY_PRESET hidden)
