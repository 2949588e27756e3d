#!/usr/bin/env bash
# Extra packages for `make bench` only (not needed to build, test or run): wrk for the server
# load test, python3 for bench/report.py; the peers f3d (with xvfb, it needs X) and blender are
# optional and compared when present (install them with: apt-get install f3d xvfb blender).
set -euo pipefail
missing=()
for p in wrk curl python3 bc; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
[ ${#missing[@]} -eq 0 ] && exit 0
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
echo "install-bench-deps: installing ${missing[*]}"
$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
