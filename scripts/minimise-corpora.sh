#!/usr/bin/env bash
# Minimises the libFuzzer seed corpora in tests/fuzz/corpus/<target>/ to a set of inputs that
# covers the same coverage as the whole corpus (by default the same libFuzzer features: edges
# and their hit-count buckets; see MERGE below).
#
# Why: `make fuzz` writes every input that added coverage at the moment it was found, so the
# corpora grow with inputs later subsumed by others (thousands of small files, most of the
# repository's tracked files). `make test` replays every one of them; a minimised corpus keeps
# the same coverage for the replay and as seeds for `make fuzz`, with far fewer files.
#
# Which inputs are kept: MERGE=set-cover (the default) runs libFuzzer's -merge=1 with
# -set_cover_merge=1: the same merge, but the kept set is chosen by the greedy set-cover
# algorithm instead of "smallest input first that adds anything", so it keeps exactly the same
# features (edges and their hit-count buckets) with ~40% fewer inputs than plain -merge=1.
# MERGE=greedy is plain -merge=1 (same features, more inputs). MERGE=edges is -merge=1 with
# -use_counters=0: the same edges, but hit-count buckets no longer count as coverage, so it
# keeps far fewer inputs (~1/4) and loses the loop-count variety the fuzzer mutates from.
#
# How, per target: the hand-named seeds (any file whose name is not a 40-hex-digit SHA-1, e.g.
# crate.png, declares-16385x2.png, gltf-glTF2_BoxTextured-..., seed-0) are copied first into a
# fresh folder, then `fuzz_<target> -merge=1 <fresh folder> <the other inputs>` adds only
# those inputs of tests/fuzz/corpus/<target> that add features beyond them (libFuzzer names
# them by the SHA-1 of their bytes). The named seeds are pinned on purpose: libFuzzer's merge
# orders the candidates by size (smallest first), not by the order they are listed in, so it
# would otherwise drop them for smaller anonymous inputs; they explain themselves, tests read
# some of them by name (tests/unit/texture_paths_test.cpp) and
# tests/fuzz/make_scene_import_seeds.py writes the scene_import ones. The corpus folder's files
# are then replaced by the merged set.
# tests/fuzz/crashes/ is never read or written.
#
# Merge runs in libFuzzer's crash-resistant mode (a child process per pass and a control file):
# when an input crashes the child (Debian's Assimp is not instrumented and crashes on some
# models), the parent restarts it after that input. -timeout/-rss_limit_mb bound each input
# as `make fuzz` does.
#
# Usage: scripts/minimise-corpora.sh [fuzz-build-dir] [target...]
#   fuzz-build-dir: a libFuzzer build (default build-fuzz), made as `make fuzz` makes it:
#     CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo \
#       -DATELIER_SANITIZE=ON -DATELIER_FUZZ=ON
#     cmake --build build-fuzz --target fuzz_<target>...
#   target...: a subset of the targets (default: all ten).
#   MERGE=set-cover|greedy|edges in the environment: see above (default set-cover).
# Afterwards, check with the replay: build/tests/fuzz/fuzz_<t> tests/fuzz/corpus/<t> tests/fuzz/crashes/<t>
set -euo pipefail

cd "$(dirname "$0")/.."
build=${1:-build-fuzz}
shift || true
targets=(query_job json_job style_params multipart request scene_blob texture_decode
  texture_paths scene_import upload_zip)
if [ $# -gt 0 ]; then targets=("$@"); fi

# "<files> <bytes>" of the regular files directly in $1.
count() { find "$1" -maxdepth 1 -type f -printf '%s\n' | awk '{n++; b+=$1} END {printf "%d %d\n", n, b}'; }
is_sha1() { [[ $1 =~ ^[0-9a-f]{40}$ ]]; }

for t in "${targets[@]}"; do
  bin=$build/tests/fuzz/fuzz_$t
  [ -x "$bin" ] || { echo "minimise-corpora: no $bin (build it with --target fuzz_$t)" >&2; exit 1; }
  [ -d "tests/fuzz/corpus/$t" ] || { echo "minimise-corpora: no tests/fuzz/corpus/$t" >&2; exit 1; }
done

case ${MERGE:-set-cover} in
  set-cover) merge_flags=(-merge=1 -set_cover_merge=1) ;;
  greedy) merge_flags=(-merge=1) ;;
  edges) merge_flags=(-merge=1 -use_counters=0) ;;
  *) echo "minimise-corpora: MERGE must be set-cover, greedy or edges" >&2; exit 1 ;;
esac
echo "minimise-corpora: ${merge_flags[*]}"

summary=()
for t in "${targets[@]}"; do
  bin=$build/tests/fuzz/fuzz_$t
  corpus=tests/fuzz/corpus/$t
  work=$(mktemp -d -p "${TMPDIR:-/tmp}" "minimise-$t.XXXXXX")
  merged=$work/merged
  mkdir "$merged"
  read -r files_before bytes_before < <(count "$corpus")

  # Named seeds go to $merged as they are; the other inputs, less any with the same bytes as a
  # named seed, are the candidates. (Passing the named seeds again as candidates would let
  # their second run's few nondeterministic features, e.g. one-time initialisation, add a copy
  # of a seed under its SHA-1 name.)
  candidates=$work/candidates
  mkdir "$candidates"
  declare -A named_sums=()
  named=0
  for f in "$corpus"/*; do
    [ -f "$f" ] || continue
    name=$(basename "$f")
    if ! is_sha1 "$name"; then
      cp -p "$f" "$merged/$name"
      named=$((named + 1))
      named_sums[$(sha1sum < "$f" | cut -c1-40)]=1
    fi
  done
  for f in "$corpus"/*; do
    [ -f "$f" ] || continue
    name=$(basename "$f")
    is_sha1 "$name" || continue
    [ -z "${named_sums[$(sha1sum < "$f" | cut -c1-40)]:-}" ] || continue
    cp -p "$f" "$candidates/$name"
  done

  echo "fuzz_$t: merging $files_before files ($bytes_before bytes; $named named seeds pinned," \
    "$(find "$candidates" -type f | wc -l) candidates)"
  # detect_leaks=0 as in `make fuzz`: a leak report would end a merge pass like a crash.
  if ! ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0} "$bin" "${merge_flags[@]}" -timeout=10 -rss_limit_mb=4096 -artifact_prefix="$work/" \
      -merge_control_file="$work/control" "$merged" "$candidates" > "$work/merge.log" 2>&1; then
    tail -40 "$work/merge.log"
    echo "minimise-corpora: the merge of $t failed; corpus left as it was (log: $work/merge.log)" >&2
    exit 1
  fi
  if ! grep -q '^MERGE-OUTER: .* new files with' "$work/merge.log"; then
    tail -40 "$work/merge.log"
    echo "minimise-corpora: the merge of $t did not report its result; corpus left as it was" >&2
    exit 1
  fi
  grep '^MERGE-OUTER: .* new files with' "$work/merge.log" | tail -1
  restarts=$(grep -c '^MERGE-OUTER: attempt' "$work/merge.log" || true)
  if [ "$restarts" -gt 1 ]; then
    echo "  ($restarts merge passes: the inner process died $((restarts - 1)) time(s) and was restarted)"
  fi
  [ -n "$(ls -A "$merged")" ] || { echo "minimise-corpora: empty merge for $t" >&2; exit 1; }

  find "$corpus" -maxdepth 1 -type f -delete
  cp -p "$merged"/* "$corpus"/
  read -r files_after bytes_after < <(count "$corpus")
  summary+=("$(printf '%-15s %6d -> %5d files %9d -> %8d bytes' "$t" "$files_before" "$files_after" \
    "$bytes_before" "$bytes_after")")
  rm -rf "$work"
done

echo
echo "target          files before -> after   bytes before -> after"
printf '%s\n' "${summary[@]}"
