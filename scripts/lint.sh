#!/usr/bin/env bash
# The tree's static checks: clang-format (every tracked C/C++ file), the include graph
# (scripts/check-includes.py: layers, no cycles), and clang-tidy with .clang-tidy's checks.
#   scripts/lint.sh BUILD            everything (make lint; CI)
#   scripts/lint.sh BUILD --changed  clang-tidy only on what changed since the merge base with
#                                    main, committed or not (make test)
# BUILD is a configured build folder (its compile_commands.json). Exits non-zero on a finding.
set -euo pipefail
build=${1:?usage: scripts/lint.sh BUILD [--changed]}
mode=${2:-all}
cd "$(git rev-parse --show-toplevel)"
jobs=$(nproc)

sources() { git ls-files '*.cpp' '*.hpp' '*.c' | grep -v '^tests/fuzz/corpus/\|^tests/fuzz/crashes/'; }

echo "lint: clang-format on $(sources | wc -l) files"
sources | xargs clang-format --dry-run --Werror

python3 scripts/check-includes.py

if [ "$mode" = --changed ]; then
  base=$(git merge-base HEAD main 2>/dev/null || git rev-parse HEAD)
  # A changed header counts as its library's sources that include it by name.
  changed=$( { git diff --name-only "$base" -- '*.cpp'; git ls-files --others --exclude-standard -- '*.cpp'; } | sort -u)
  for h in $( { git diff --name-only "$base" -- '*.hpp'; git ls-files --others --exclude-standard -- '*.hpp'; } | sort -u); do
    changed+=$'\n'$(git grep -l "include \"\(atelier/[a-z_]*/\)\?$(basename "$h")\"" -- '*.cpp' || true)
  done
  tidy=$(printf '%s\n' $changed | sort -u | grep -v '^tests/fuzz/\|^bench/' | while read -r f; do [ -f "$f" ] && echo "$f"; done || true)
else
  tidy=$(git ls-files '*.cpp' | grep -v '^tests/fuzz/\|^bench/')
fi
# bench/ needs the benchmark build; the fuzz targets' own files are libFuzzer entry points.
count=$(printf '%s\n' $tidy | grep -c . || true)
echo "lint: clang-tidy on $count files ($mode)"
[ "$count" -gt 0 ] || exit 0
# -Wno-error: CI builds with -Werror, which would make clang's own warnings (not gcc's, which the
# build keeps clean) fatal here; .clang-tidy's checks are errors either way.
printf '%s\n' $tidy | xargs -P "$jobs" -n 4 clang-tidy -p "$build" --quiet --extra-arg=-Wno-error
