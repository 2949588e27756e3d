cmake_minimum_required(VERSION 3.25)
project(atelier VERSION 0.1.0 LANGUAGES C CXX)

option(ATELIER_BUILD_TESTS "Build the test suite" ON)
option(ATELIER_BUILD_BENCH "Build the benchmarks" OFF)
option(ATELIER_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ATELIER_TSAN "Build with ThreadSanitizer (make test-tsan)" OFF)
option(ATELIER_FUZZ "Build the libFuzzer targets (clang; see make fuzz)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()
# Line tables (-g1) rather than full debug info: backtraces and sanitizer reports keep files and
# lines, and a Beast-heavy file compiles in ~35% less time (make test builds the tree three
# times). CMake's default is replaced only where it is still the default (a -D wins).
foreach(lang C CXX)
  if(CMAKE_${lang}_FLAGS_RELWITHDEBINFO STREQUAL "-O2 -g -DNDEBUG")
    set(CMAKE_${lang}_FLAGS_RELWITHDEBINFO "-O2 -g1 -DNDEBUG" CACHE STRING "${lang} flags of RelWithDebInfo" FORCE)
  endif()
endforeach()

# ccache where installed (scripts/install-deps.sh installs it): make test builds twice (RelWithDebInfo,
# ASan), and every rebuild after a branch switch or a clean is mostly cache hits.
find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

add_compile_options(-Wall -Wextra)
if(ATELIER_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(ATELIER_TSAN)
  # -Wno-tsan: Boost.Asio's headers use std::atomic_thread_fence, which TSan does not model; GCC
  # says so at every use (an error with CI's -Werror). Our code uses no fences.
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer -Wno-tsan)
  add_link_options(-fsanitize=thread)
endif()
if(ATELIER_FUZZ)
  # Coverage for libFuzzer in every library; the fuzz executables add -fsanitize=fuzzer.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Headless GL through GLVND: libOpenGL + libEGL, never libGL/GLX (see docs/ARCHITECTURE.md).
set(OpenGL_GL_PREFERENCE GLVND)
find_package(OpenGL REQUIRED COMPONENTS OpenGL EGL)
find_package(GLEW REQUIRED)
find_package(glm CONFIG REQUIRED)
find_package(assimp CONFIG REQUIRED)
find_package(PNG REQUIRED)
find_package(OpenSSL REQUIRED)  # SHA-256: content keys of models, ETags, uploads
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
pkg_check_modules(WEBP REQUIRED IMPORTED_TARGET libwebp)
pkg_check_modules(WEBPMUX REQUIRED IMPORTED_TARGET libwebpmux)
# Little CMS makes the sRGB ICC profile that WebP and JPEG files carry.
pkg_check_modules(LCMS2 REQUIRED IMPORTED_TARGET lcms2)
pkg_check_modules(WEBPDEMUX REQUIRED IMPORTED_TARGET libwebpdemux)
pkg_check_modules(LIBARCHIVE REQUIRED IMPORTED_TARGET libarchive)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavcodec libavformat libavfilter libswscale libavutil)
find_package(JPEG REQUIRED)
find_package(nlohmann_json 3.11 CONFIG REQUIRED)

include(cmake/EmbedShaders.cmake)

add_subdirectory(renderer)
add_subdirectory(engine)
add_subdirectory(server)
add_subdirectory(cli)

if(ATELIER_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(ATELIER_BUILD_TESTS AND EXISTS ${PROJECT_SOURCE_DIR}/tests/CMakeLists.txt)
  enable_testing()
  add_subdirectory(tests)
endif()
