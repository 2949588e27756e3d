#!/usr/bin/env bash
# `make test-image`: the container image's runtime stage, tested without a container engine.
# Builds a fresh Debian 12 root with debootstrap from the configured Debian mirror, with the
# same dpkg exclusions as the debian:12-slim image (no docs, man pages or locales), installs
# only the runtime packages into it (scripts/install-deps.sh runtime [video], the Dockerfile's
# list), copies the built binaries in as docker/Dockerfile does, and inside it (chroot, as an
# unprivileged user) renders a sample, writes a turntable, and starts `serve`, which must answer
# liveness, readiness and a render. Prints the sizes of the root and of the package set.
#   scripts/test-image.sh [BUILD_DIR]     WITH_VIDEO=1: FFmpeg's libraries too (MP4/GIF)
#   IMAGE_ROOT (default BUILD_DIR/image-root), DEBIAN_MIRROR (default: this machine's)
# Everything it writes is under IMAGE_ROOT and IMAGE_ROOT.logs (its logs and the size): the
# build folder is only read, so a root elsewhere leaves it as it was.
set -euo pipefail
build=$(realpath "${1:-build}")
root=$(realpath -m "${IMAGE_ROOT:-$build/image-root}")
logs="$root.logs"
video=${WITH_VIDEO:-0}
here=$(cd "$(dirname "$0")/.." && pwd)
mirror=${DEBIAN_MIRROR:-$(awk '/^URIs:/ {print $2; exit}' /etc/apt/sources.list.d/debian.sources 2>/dev/null || true)}
mirror=${mirror:-http://deb.debian.org/debian}
[ "$(id -u)" -eq 0 ] || { echo "test-image: needs root (debootstrap, chroot, mount)" >&2; exit 1; }
for f in atelier atelier-bin libatelier_video_ffmpeg.so; do
  [ -e "$build/cli/$f" ] || { echo "test-image: $build/cli/$f is missing: run make build first" >&2; exit 1; }
done

server=
cleanup() {
  [ -n "$server" ] && kill "$server" 2>/dev/null && wait "$server" 2>/dev/null
  for m in dev proc; do mountpoint -q "$root/$m" && umount -l "$root/$m"; done
  return 0
}
trap cleanup EXIT
mb() { du -xsm "$1" | cut -f1; }

cleanup
rm -rf "$root" "$logs"
mkdir -p "$root/etc/dpkg/dpkg.cfg.d" "$logs"
# debian:12-slim's exclusions (its /etc/dpkg/dpkg.cfg.d/docker), in place before any package.
cat > "$root/etc/dpkg/dpkg.cfg.d/slim" <<'EOF'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/groff/*
path-exclude /usr/share/info/*
path-exclude /usr/share/lintian/*
path-exclude /usr/share/linda/*
path-exclude /usr/share/locale/*
EOF
echo "test-image: debootstrap bookworm from $mirror into $root"
debootstrap --variant=minbase bookworm "$root" "$mirror" > "$logs/test-image.log" 2>&1 ||
  { tail -20 "$logs/test-image.log"; exit 1; }
if [ -f /etc/apt/sources.list.d/debian.sources ]; then  # the same suites as this machine
  cp /etc/apt/sources.list.d/debian.sources "$root/etc/apt/sources.list.d/"
  rm -f "$root/etc/apt/sources.list"
fi
chroot "$root" apt-get clean
rm -rf "$root"/var/lib/apt/lists/*
# debootstrap unpacks its first packages without dpkg's exclusions: remove what they cover, as
# the slim image's build does.
for d in doc man groff info lintian linda locale; do
  [ -d "$root/usr/share/$d" ] && find "$root/usr/share/$d" -mindepth 1 \( -type f -o -type l \) ! -name copyright -delete
done
base_mb=$(mb "$root")

cp "$here/scripts/install-deps.sh" "$root/tmp/install-deps.sh"
mode=(runtime)
[ "$video" = 1 ] && mode+=(video)
chroot "$root" /bin/bash /tmp/install-deps.sh "${mode[@]}" >> "$logs/test-image.log" 2>&1 ||
  { tail -20 "$logs/test-image.log"; exit 1; }
chroot "$root" apt-get clean
rm -rf "$root"/var/lib/apt/lists/* "$root/tmp/install-deps.sh"
# What docker/Dockerfile copies from its build stage: the binaries without their debug info
# (83 -> 3 MB; symbols stay for backtraces).
install -D -m 0755 "$build/cli/atelier" "$root/usr/local/bin/atelier"
objcopy --strip-debug "$build/cli/atelier-bin" "$root/usr/local/bin/atelier-bin"
mkdir -p "$root/usr/local/lib/atelier"
objcopy --strip-debug "$build/cli/libatelier_video_ffmpeg.so" "$root/usr/local/lib/atelier/libatelier_video_ffmpeg.so"
mkdir -p "$root/models"
cp "$here"/samples/* "$root/models/"
total_mb=$(mb "$root")
packages_mb=$((total_mb - base_mb))
binary_mb=$(du -cm "$root"/usr/local/bin/atelier* "$root"/usr/local/lib/atelier/* | tail -1 | cut -f1)
packages_mb=$((packages_mb - binary_mb))

mount -t proc proc "$root/proc"
mount --bind /dev "$root/dev"
as_user=(chroot --userspec=65534:65534 "$root")  # nobody, as the image's USER is not root
"${as_user[@]}" /usr/local/bin/atelier render /models/knot.obj -o /tmp/knot.png --size 256x256 --style cel -q
[ "$(head -c 8 "$root/tmp/knot.png" | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] ||
  { echo "test-image: the render in the root is not a PNG" >&2; exit 1; }
"${as_user[@]}" /usr/local/bin/atelier turntable /models/knot.obj -o /tmp/spin.webp --frames 4 --size 64x64 -q
if [ "$video" = 1 ]; then
  "${as_user[@]}" /usr/local/bin/atelier turntable /models/knot.obj -o /tmp/spin.mp4 --frames 4 --size 64x64 -q
else  # no FFmpeg: a clear error, nothing written
  if "${as_user[@]}" /usr/local/bin/atelier turntable /models/knot.obj -o /tmp/spin.mp4 --frames 4 \
       --size 64x64 -q 2> "$root/tmp/video.err"; then
    echo "test-image: an MP4 was written without FFmpeg's libraries" >&2; exit 1
  fi
  grep -q "need FFmpeg's libraries" "$root/tmp/video.err" && [ ! -e "$root/tmp/spin.mp4" ] ||
    { echo "test-image: unclear error for MP4 without FFmpeg: $(cat "$root/tmp/video.err")" >&2; exit 1; }
fi

port=$((20000 + RANDOM % 20000))
"${as_user[@]}" /usr/local/bin/atelier serve --models /models --data-dir /tmp/atelier-data \
  --host 127.0.0.1 --port "$port" --quiet > "$logs/serve.log" 2>&1 &
server=$!
ok=
for _ in $(seq 200); do
  curl -sf "http://127.0.0.1:$port/api/v1/health/ready" > /dev/null && { ok=1; break; }
  sleep 0.1
done
[ -n "$ok" ] || { echo "test-image: serve in the root never became ready" >&2; cat "$logs/serve.log"; exit 1; }
curl -sf "http://127.0.0.1:$port/api/v1/health/live" | grep -q '"live"'
type=$(curl -sf -o /dev/null -w '%{content_type}' "http://127.0.0.1:$port/api/v1/render?model=knot.obj&style=pencil&width=128&height=96")
[ "$type" = image/png ] || { echo "test-image: render through serve gave '$type'" >&2; exit 1; }

printf "test-image: passed (render, turntable%s, serve: live, ready, render) in a Debian 12 root\n" \
  "$([ "$video" = 1 ] && echo ", MP4" || echo "; MP4 refused clearly without FFmpeg")"
printf "  root %d MB = base system %d MB + runtime packages %d MB (%s) + atelier %d MB; packages:\n" \
  "$total_mb" "$base_mb" "$packages_mb" "${mode[*]}" "$binary_mb"
chroot "$root" dpkg-query -W -f '${Installed-Size} ${Package}\n' | sort -rn | head -8 |
  awk '{printf "    %-16s %5.0f MB\n", $2, $1 / 1024}'
echo "$total_mb" > "$logs/size-mb"
