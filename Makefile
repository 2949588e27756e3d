# Thin wrapper over CMake/CTest: the README's commands.
BUILD ?= build
ASAN_BUILD ?= build-asan
TSAN_BUILD ?= build-tsan
FUZZ_BUILD ?= build-fuzz
FUZZ_SECONDS ?= 60
FUZZ_TARGETS := query_job json_job style_params multipart request scene_blob texture_decode environment_decode texture_paths scene_import upload_zip
JOBS ?= $(shell nproc)
CMAKE_FLAGS ?=
# CI (CI=true) builds warning-free or not at all (-Wall -Wextra as errors, both builds).
ifeq ($(CI),true)
WERROR := -DCMAKE_COMPILE_WARNING_AS_ERROR=ON
endif

.PHONY: all deps configure build browser-deps test check-clean lint lint-changed test-fleet test-image test-sanitize test-tsan demo serve bench clean format fuzz soak

all: build

deps:
	@scripts/install-deps.sh

configure: deps
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo $(WERROR) $(CMAKE_FLAGS) > $(BUILD).configure.log || (cat $(BUILD).configure.log; exit 1)

build: configure
	@cmake --build $(BUILD) -j$(JOBS)

# playwright-core for the browser tests, exactly as package-lock.json pins it.
browser-deps:
	@cd tests/browser && { [ -d node_modules/playwright-core ] && [ node_modules/.package-lock.json -nt package-lock.json ] || npm ci --no-audit --no-fund; }

# The whole suite: the static checks on what changed (lint-changed), unit, engine, server, GL,
# CLI, HTTP, browser, corpus and fuzz-replay tests, then the non-GL tests and the fuzz corpora
# under ASan+UBSan, the threaded ones under TSan, then a check that the tree is untouched.
test: build browser-deps
	@git status --porcelain > $(BUILD)/git-status.before 2> /dev/null || true
	@$(MAKE) --no-print-directory lint-changed
	cd $(BUILD) && ctest --output-on-failure -j$(JOBS)
	@$(MAKE) --no-print-directory test-sanitize
	@$(MAKE) --no-print-directory test-tsan
	@$(MAKE) --no-print-directory check-clean

# clang-format over the tree, the include graph's layers and cycles, clang-tidy (.clang-tidy)
# over every source (lint) or over what changed since the merge base with main (lint-changed,
# part of make test). CI runs both.
lint: configure
	@scripts/lint.sh $(BUILD)
lint-changed: configure
	@scripts/lint.sh $(BUILD) --changed

# Tests never write into the source tree: `git status` is what it was before `make test`.
check-clean:
	@if git rev-parse --git-dir > /dev/null 2>&1 && [ -f $(BUILD)/git-status.before ] && \
	    ! git status --porcelain | cmp -s - $(BUILD)/git-status.before; then \
	  echo "make test changed the source tree:"; git status --porcelain | diff $(BUILD)/git-status.before -; exit 1; \
	fi

# The fleet alone (also part of make test): three servers behind HAProxy on loopback.
test-fleet: build
	cd $(BUILD) && ctest -R '^fleet\.' --output-on-failure

# The runtime image's packages tested for real without a container engine: a fresh Debian 12
# root (debootstrap from the configured mirror, chroot; needs root), only the runtime packages,
# the built binaries; render, turntable and serve inside it. WITH_VIDEO=1 adds FFmpeg.
test-image: build
	@scripts/install-deps.sh image
	scripts/test-image.sh $(BUILD)

test-sanitize: deps
	@# -O0 -g1: line tables for the reports, less to compile than -g. Not -O1: with ASan's
	@# instrumentation, GCC 12 then warns maybe-uninitialized inside Boost.Beast's parser
	@# (an error under CI's -Werror), a false positive in code that is not ours.
	@cmake -S . -B $(ASAN_BUILD) -DCMAKE_BUILD_TYPE=None -DCMAKE_C_FLAGS="-O0 -g1" -DCMAKE_CXX_FLAGS="-O0 -g1" -DATELIER_SANITIZE=ON $(WERROR) > $(ASAN_BUILD).configure.log || (cat $(ASAN_BUILD).configure.log; exit 1)
	@cmake --build $(ASAN_BUILD) -j$(JOBS) --target atelier_unit_tests atelier_engine_tests atelier_server_tests $(addprefix fuzz_,$(FUZZ_TARGETS))
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 $(ASAN_BUILD)/tests/atelier_unit_tests --gtest_brief=1
	ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 $(ASAN_BUILD)/tests/atelier_engine_tests --gtest_brief=1
	ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 $(ASAN_BUILD)/tests/atelier_server_tests --gtest_brief=1
	@for t in $(FUZZ_TARGETS); do \
	  ASAN_OPTIONS=detect_leaks=0 UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1 \
	    $(ASAN_BUILD)/tests/fuzz/fuzz_$$t tests/fuzz/corpus/$$t tests/fuzz/crashes/$$t || exit 1; \
	done

# ThreadSanitizer over the code with threads of its own: the engine tests (queue, frame memory),
# the server tests, and a TSan `atelier serve` under the HTTP tests of concurrency (its six
# pools: I/O, handlers, import waits, render workers, encoders, importers), driven by the main
# build's test binary (the client needs no TSan). Left out: tests that assert timings (TSan
# runs the server several times slower) and the one that signals the importer (TSan's runtime
# in the child turns the signal into an exit status, so the answer names no signal). Suppressions: tests/tsan.supp says why each is there.
TSAN_HTTP_TESTS ?= HttpServer.ConcurrentMixedRequestsAllGetTheirImage:HttpServer.SigtermDuringLoadDrainsAndExitsZero:Deadlines.RendersOfClientsThatLeftAreDroppedFromTheQueue:Deadlines.ATurntableWhoseClientLeftIsA499NotA504:ImportIsolation.HangingImportsDelayNeitherCachedRendersNorOtherAnswers:SlowReaders.ShareOneCachedImageStayLiveAndAreCutWhenTheyTakeNothing:Fleet.SigtermReportsNotReadyWhileServingThenExitsZero
TSAN_ENV = TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1 suppressions=$(CURDIR)/tests/tsan.supp"
test-tsan: build
	@# -O1 -g1: line tables for the reports at a fraction of RelWithDebInfo's compile time.
	@cmake -S . -B $(TSAN_BUILD) -DCMAKE_BUILD_TYPE=None -DCMAKE_C_FLAGS="-O1 -g1" -DCMAKE_CXX_FLAGS="-O1 -g1" -DATELIER_TSAN=ON $(WERROR) > $(TSAN_BUILD).configure.log || (cat $(TSAN_BUILD).configure.log; exit 1)
	@cmake --build $(TSAN_BUILD) -j$(JOBS) --target atelier_engine_tests atelier_server_tests atelier
	$(TSAN_ENV) $(TSAN_BUILD)/tests/atelier_engine_tests --gtest_brief=1
	$(TSAN_ENV) $(TSAN_BUILD)/tests/atelier_server_tests --gtest_brief=1
	$(TSAN_ENV) ATELIER_TEST_BINARY=$(CURDIR)/$(TSAN_BUILD)/cli/atelier $(BUILD)/tests/atelier_http_tests --gtest_brief=1 --gtest_filter='$(TSAN_HTTP_TESTS)'

# libFuzzer (clang, ASan + UBSan) on each target for FUZZ_SECONDS (default 60). Its finds go to
# build-fuzz/corpus/<target>; merged into tests/fuzz/corpus, `scripts/minimise-corpora.sh`
# keeps what covers the same (docs/RELIABILITY.md has the sizes). A crash is
# saved under tests/fuzz/crashes/<target>/: commit it, and make test replays it. scene_import
# runs Debian's Assimp, which crashes every minute or two: it goes on past crashes (-fork) and
# keeps them in build-fuzz/artifacts/scene_import/ to be triaged into
# tests/fuzz/crashes/scene_import/ (KNOWN_ASSIMP_CRASHES says which are Assimp's own).
fuzz:
	@scripts/install-deps.sh fuzz
	@CC=clang CXX=clang++ cmake -S . -B $(FUZZ_BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DATELIER_SANITIZE=ON -DATELIER_FUZZ=ON > $(FUZZ_BUILD).configure.log || (cat $(FUZZ_BUILD).configure.log; exit 1)
	@cmake --build $(FUZZ_BUILD) -j$(JOBS) --target $(addprefix fuzz_,$(FUZZ_TARGETS))
	@for t in $(FUZZ_TARGETS); do \
	  mkdir -p $(FUZZ_BUILD)/corpus/$$t; \
	  flags=""; prefix=tests/fuzz/crashes/$$t/; \
	  if [ $$t = scene_import ]; then \
	    flags="-fork=$(JOBS) -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1"; \
	    prefix=$(FUZZ_BUILD)/artifacts/$$t/; mkdir -p $$prefix; \
	  fi; \
	  echo "fuzz_$$t: $(FUZZ_SECONDS) s"; \
	  ASAN_OPTIONS=detect_leaks=0 $(FUZZ_BUILD)/tests/fuzz/fuzz_$$t -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=4096 \
	    $$flags -artifact_prefix=$$prefix $(FUZZ_BUILD)/corpus/$$t tests/fuzz/corpus/$$t > $(FUZZ_BUILD)/fuzz_$$t.log 2>&1 \
	    || { tail -40 $(FUZZ_BUILD)/fuzz_$$t.log; exit 1; }; \
	  grep -E '^(#[0-9]+\s+DONE|Done)' $(FUZZ_BUILD)/fuzz_$$t.log | tail -1; \
	  if [ $$t = scene_import ]; then \
	    echo "  $$(ls $$prefix | wc -l) Assimp crashes/hangs kept in $$prefix (triage: tests/fuzz/crashes/scene_import/README)"; \
	  fi; \
	done

# The long hostile-client run: 500 slow + 1000 idle connections, 200 readers that never read and
# 1000 bodies that never arrive, for 30 s (make test runs 100 + 300 + 50 + 100 for 4 s);
# prints the latency and memory figures of docs/RELIABILITY.md.
soak: build
	ATELIER_SOAK_SLOW=500 ATELIER_SOAK_IDLE=1000 ATELIER_SOAK_READERS=200 ATELIER_SOAK_BODIES=1000 ATELIER_SOAK_SECONDS=30 $(BUILD)/tests/atelier_http_tests --gtest_filter='HostileServer.SlowAndIdleClientsCannotStarveIt'

# Benchmarks (not part of make test): the in-process renderer per style x model x size, the
# server under load, its memory, and the peers when installed. Tables in build/bench/*.txt;
# docs/PERFORMANCE.md holds the figures with the machine they came from.
# Benchmarks (not part of `make test`): every figure of docs/PERFORMANCE.md from one run, the
# tables in $(BUILD)/bench/report.md. Peers (f3d, Blender) are compared when installed.
bench: deps
	@scripts/install-bench-deps.sh
	@cmake -S . -B $(BUILD) -DCMAKE_BUILD_TYPE=RelWithDebInfo -DATELIER_BUILD_BENCH=ON $(CMAKE_FLAGS) > $(BUILD).configure.log || (cat $(BUILD).configure.log; exit 1)
	@cmake --build $(BUILD) -j$(JOBS)
	@mkdir -p $(BUILD)/bench && rm -f $(BUILD)/bench/results.kv
	$(BUILD)/bench/atelier_render_bench --benchmark_out=$(BUILD)/bench/render.json --benchmark_out_format=json | tee $(BUILD)/bench/render.txt
	KV=$(BUILD)/bench/results.kv MODELS=/usr/share/assimp/models/OBJ ATELIER_QUERY="model=WusonOBJ.obj&style=cel&width=512&height=512" DURATION=10 \
	  bench/server_load.sh $(BUILD) 1 4 16 64 | tee $(BUILD)/bench/server.txt
	KV=$(BUILD)/bench/results.kv RSS_NAME=nocache SERVER_ARGS="--response-cache-mb 0" bench/server_rss.sh $(BUILD) | tee $(BUILD)/bench/rss.txt
	KV=$(BUILD)/bench/results.kv RSS_NAME=default bench/server_rss.sh $(BUILD) | tee -a $(BUILD)/bench/rss.txt
	KV=$(BUILD)/bench/results.kv bench/peers.sh $(BUILD) | tee $(BUILD)/bench/peers.txt
	KV=$(BUILD)/bench/results.kv bench/batch_catalogue.sh $(BUILD) | tee $(BUILD)/bench/catalogue.txt
	KV=$(BUILD)/bench/results.kv bench/passes_cost.sh $(BUILD) | tee $(BUILD)/bench/passes.txt
	KV=$(BUILD)/bench/results.kv bench/batch_rss_curve.sh $(BUILD) | tee $(BUILD)/bench/batch_rss.txt
	KV=$(BUILD)/bench/results.kv bench/turntable.sh $(BUILD) | tee $(BUILD)/bench/turntable.txt
	bench/report.py $(BUILD)/bench

# Renders the bundled samples into build/samples/ (a first look without the server).
demo: build
	@mkdir -p $(BUILD)/samples
	@for m in knot.obj gear.obj crate.gltf; do \
	  $(BUILD)/cli/atelier render samples/$$m -o $(BUILD)/samples/$$m.png --size 800x600 && echo "$(BUILD)/samples/$$m.png"; \
	done

format:
	@clang-format -i $$(git ls-files '*.cpp' '*.hpp')

clean:
	rm -rf $(BUILD) $(ASAN_BUILD) $(TSAN_BUILD) $(BUILD).configure.log $(ASAN_BUILD).configure.log $(TSAN_BUILD).configure.log

# The product's main job: the server on the bundled samples at http://127.0.0.1:8080/.
serve: build
	@echo "Atelier: http://127.0.0.1:$${ATELIER_PORT:-8080}/  (Ctrl-C stops)"
	@$(BUILD)/cli/atelier serve --models samples --port $${ATELIER_PORT:-8080}
