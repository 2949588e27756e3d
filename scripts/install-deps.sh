#!/usr/bin/env bash
# The single list of Debian 12 packages Atelier needs to build, test and run (and fuzz).
# Installs only what is missing (one apt-get update), as root or through sudo,
# and prints what it installs. The Makefile, the Dockerfile and CI all call it.
set -euo pipefail

# What the built `atelier` needs to run (the container image's runtime stage, `make
# test-image`): the shared libraries of the -dev packages below, nothing to build or test with.
RUNTIME_PACKAGES=(
  # headless OpenGL: GLVND's EGL/OpenGL/GL, Mesa's EGL and llvmpipe, GLEW
  libegl1 libopengl0 libgl1 libegl-mesa0 libgl1-mesa-dri libglew2.2
  # scene import, PNG/WebP/JPEG
  libassimp5 libpng16-16 libwebp7 libwebpmux3 libjpeg62-turbo
  # the sRGB ICC profile in WebP and JPEG files
  liblcms2-2
  # the importer sandbox; SHA-256 for upload ids; .zip uploads
  libseccomp2 libssl3 libarchive13
)
# MP4 and GIF turntables: FFmpeg's libraries, loaded by libatelier_video_ffmpeg.so only when a
# video is asked for. With their codecs they are ~230 MB, so the slim image leaves them out.
VIDEO_RUNTIME_PACKAGES=(libavcodec59 libavformat59 libavfilter8 libswscale6 libavutil57)

PACKAGES=(
  "${RUNTIME_PACKAGES[@]}" "${VIDEO_RUNTIME_PACKAGES[@]}"
  # toolchain; ccache makes the second build of make test (and every rebuild) mostly cache hits
  build-essential cmake pkg-config ccache
  # make lint and make test's changed-files check: clang-tidy and clang-format (LLVM 14)
  clang-tidy clang-format
  # headless OpenGL: EGL + libOpenGL (GLVND), Mesa's llvmpipe, GLEW for entry points
  libegl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri libglew-dev
  # maths, scene import, image encode/decode, CLI parsing, JSON
  libglm-dev libassimp-dev libpng-dev libstb-dev libcli11-dev nlohmann-json3-dev
  # still formats beside PNG: WebP (lossless and lossy), JPEG
  libwebp-dev libjpeg62-turbo-dev
  # Little CMS: the sRGB ICC profile that WebP and JPEG outputs carry
  liblcms2-dev
  # turntables as video: FFmpeg's libraries (H.264 through libx264, GIF with a palette)
  libavcodec-dev libavformat-dev libavfilter-dev libswscale-dev libavutil-dev
  # HTTP: the server on Boost.Beast/Asio (headers); cpp-httplib is the tests' client
  libboost1.81-dev libcpp-httplib-dev
  # the importer sandbox: a syscall allow-list
  libseccomp-dev
  # .zip uploads (a model with its .bin, .mtl and textures): libarchive's zip reader
  libarchive-dev
  # tests and benchmarks; the fleet test puts Debian's HAProxy in front of three servers
  libgtest-dev libgmock-dev libbenchmark-dev haproxy python3 python3-yaml
  # /metrics parsed by Prometheus's own client library's parser (tests/metrics)
  python3-prometheus-client
  # real-world model corpus for the corpus test
  assimp-testmodels
  # browser tests: Debian's Chromium, driven by npm's playwright-core
  chromium
)
# `install-deps.sh runtime [video]` installs only RUNTIME_PACKAGES (the image's runtime stage),
# with VIDEO_RUNTIME_PACKAGES when `video` follows; `install-deps.sh image` adds debootstrap
# for `make test-image`.
# `install-deps.sh fuzz` adds clang and its libFuzzer runtime for `make fuzz` (make test replays
# the fuzz corpora with g++ and needs neither).
if [ "${1:-}" = "fuzz" ]; then PACKAGES+=(clang libclang-rt-14-dev); fi
if [ "${1:-}" = "image" ]; then PACKAGES+=(debootstrap); fi
if [ "${1:-}" = "runtime" ]; then
  PACKAGES=("${RUNTIME_PACKAGES[@]}")
  if [ "${2:-}" = "video" ]; then PACKAGES+=("${VIDEO_RUNTIME_PACKAGES[@]}"); fi
else
  # Node.js and npm run the browser tests; machines of this kind may already have them from
  # another source, so Debian's are added only when there are none.
  command -v node >/dev/null 2>&1 || PACKAGES+=(nodejs)
  command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then
    SUDO="sudo"
  else
    echo "install-deps: need root or sudo to install: ${missing[*]}" >&2
    exit 1
  fi
fi

echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
