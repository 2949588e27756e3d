#!/usr/bin/env bash
# Extra packages for `make bench` only (not needed to build, test or run): wrk for the server
# load test, python3 for bench/report.py, f3d and xvfb (f3d 1.3.1 needs X) for the peer
# comparisons; blender is optional and compared when present (apt-get install blender).
set -euo pipefail
missing=()
for p in wrk curl python3 bc f3d xvfb; do dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p"); done
[ ${#missing[@]} -eq 0 ] && exit 0
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
echo "install-bench-deps: installing ${missing[*]}"
$SUDO apt-get update -q && DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
