#!/usr/bin/env python3
"""/metrics as Prometheus reads it: parsed by the official client library's parser
(Debian's python3-prometheus-client), then held to Prometheus's naming conventions and to what
an SRE needs from this server:

- every family has HELP and TYPE; names are valid; counters end in _total and gauges do not;
  units in the names (_seconds, _bytes); no series twice;
- histograms: le ascending, buckets cumulative, +Inf equal to _count, a finite bucket past
  the 30 s deadline;
- the series an operator alerts on exist with their labels and move as they should: request
  durations by route template and status class, busy workers and renders in flight, queue-wait
  and import durations, context restarts and import failures as counters, the model cache's
  hits and misses, readiness and its reason, build info, and the standard process_* series.

  exposition_test.py ATELIER_BINARY SOURCE_DIR
"""
import re
import subprocess
import sys
import time
import urllib.error
import urllib.request

try:
    from prometheus_client.parser import text_string_to_metric_families
except ImportError:  # a Python of its own (pyenv) beside Debian's packages
    sys.path.append("/usr/lib/python3/dist-packages")
    from prometheus_client.parser import text_string_to_metric_families

BINARY, SOURCE = sys.argv[1], sys.argv[2]
failures = []
quiet = False  # while a deliberately broken exposition is checked


def check(ok, message):
    if not ok:
        failures.append(message)
        if not quiet:
            print(f"FAIL: {message}", flush=True)


def get(port, path):
    try:
        with urllib.request.urlopen(f"http://127.0.0.1:{port}{path}", timeout=60) as r:
            return r.status, r.read()
    except urllib.error.HTTPError as e:
        return e.code, e.read()


def families(text):
    """name -> (type, samples), by the client library's parser; HELP/TYPE checked by hand."""
    out = {}
    for f in text_string_to_metric_families(text):
        check(f.name not in out, f"family {f.name} appears twice")
        out[f.name] = f
    helped = set(re.findall(r"^# HELP (\S+) ", text, re.M))
    typed = dict(re.findall(r"^# TYPE (\S+) (\S+)$", text, re.M))
    for line in text.splitlines():
        if not line or line.startswith("#"):
            continue
        name = re.match(r"[a-zA-Z_:][a-zA-Z0-9_:]*", line).group(0)
        base = re.sub(r"_(bucket|sum|count)$", "", name) if name not in typed else name
        check(base in typed, f"{name}: no # TYPE line")
        check(base in helped, f"{name}: no # HELP line")
    return out, typed


def conventions(fams, typed):
    seen = set()
    for name, kind in typed.items():
        check(re.fullmatch(r"[a-zA-Z_:][a-zA-Z0-9_:]*", name) is not None, f"{name}: invalid name")
        if kind == "counter":
            check(name.endswith("_total"), f"counter {name} does not end in _total")
        else:
            check(not name.endswith("_total"), f"{kind} {name} ends in _total")
        if kind == "histogram":
            check(name.endswith("_seconds") or name.endswith("_bytes"), f"histogram {name} has no unit")
    for f in fams.values():
        for s in f.samples:
            key = (s.name, tuple(sorted(s.labels.items())))
            check(key not in seen, f"series {key} twice")
            seen.add(key)
        if f.type != "histogram":
            continue
        series = {}
        for s in f.samples:
            rest = tuple(sorted((k, v) for k, v in s.labels.items() if k != "le"))
            series.setdefault(rest, {"buckets": [], "count": None})
            if s.name.endswith("_bucket"):
                series[rest]["buckets"].append((float(s.labels["le"]), s.value))
            elif s.name.endswith("_count"):
                series[rest]["count"] = s.value
        for labels, h in series.items():
            les = [le for le, _ in h["buckets"]]
            check(les == sorted(les), f"{f.name}{labels}: le not ascending")
            values = [v for _, v in h["buckets"]]
            check(values == sorted(values), f"{f.name}{labels}: buckets not cumulative")
            check(les and les[-1] == float("inf") and values[-1] == h["count"],
                  f"{f.name}{labels}: +Inf bucket is not the count")
            check(any(30 <= le < float("inf") for le in les),
                  f"{f.name}{labels}: no finite bucket reaches the 30 s deadline")


def value(fams, name, sample=None, **labels):
    # The parser names a counter's family without its _total; its samples keep it.
    f = fams.get(name) or (fams.get(name[:-len("_total")]) if name.endswith("_total") else None)
    if f is None:
        return None
    for s in f.samples:
        if (sample or name) == s.name and all(s.labels.get(k) == v for k, v in labels.items()):
            return s.value
    return None


def main():
    server = subprocess.Popen([BINARY, "serve", "--port", "0", "--models", f"{SOURCE}/samples",
                               "--no-warmup", "--drain-delay", "0", "-q"],
                              stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        line = server.stdout.readline()
        port = int(re.search(r":(\d+)/", line).group(1))
        started = time.time()
        before, _ = families(get(port, "/metrics")[1].decode())
        check(value(before, "atelier_model_cache_misses_total") == 0, "misses before any render")
        for path in ["/api/v1/render?model=knot.obj&width=48&height=32",   # import + render
                     "/api/v1/render?model=knot.obj&width=48&height=32",   # response cache hit
                     "/api/v1/render?model=knot.obj&width=40&height=32",   # model cache hit
                     "/api/v1/render?model=nope.obj", "/api/v1/models/knot.obj"]:
            get(port, path)
        text = get(port, "/metrics")[1].decode()
        fams, typed = families(text)
        conventions(fams, typed)
        render = "/api/v1/render"
        check(value(fams, "atelier_http_request_duration_seconds", "atelier_http_request_duration_seconds_count",
                    route=render, status_class="2xx") == 3, "3 renders answered 2xx, by route template")
        check(value(fams, "atelier_http_request_duration_seconds", "atelier_http_request_duration_seconds_count",
                    route=render, status_class="4xx") == 1, "1 render answered 4xx")
        check(value(fams, "atelier_model_cache_misses_total") == 1, "one import: one model cache miss")
        check((value(fams, "atelier_model_cache_hits_total") or 0) >= 2, "later lookups are hits")
        check(value(fams, "atelier_import_duration_seconds", "atelier_import_duration_seconds_count") == 1,
              "one import timed")
        check(value(fams, "atelier_queue_wait_seconds", "atelier_queue_wait_seconds_count") == 2,
              "two renders went through the queue (the third was a response cache hit)")
        check(value(fams, "atelier_response_cache_hits_total") == 1, "one response cache hit")
        for name in ["atelier_render_workers_busy", "atelier_renders_in_flight", "atelier_render_workers",
                     "atelier_context_restarts_total", "atelier_import_crashes_total",
                     "atelier_import_timeouts_total", "atelier_queue_depth"]:
            check(value(fams, name) is not None, f"no {name}")
        check(value(fams, "atelier_render_workers_busy") == 0, "no worker busy once answered")
        check(value(fams, "atelier_ready") == 1, "ready")
        check(value(fams, "atelier_not_ready", reason="warming_up") == 0, "not_ready{warming_up} 0")
        check(value(fams, "atelier_build_info", "atelier_build_info") == 1 and
              {"version", "gl_renderer", "gl_vendor"} <= set(fams["atelier_build_info"].samples[0].labels),
              "atelier_build_info{version,gl_renderer,gl_vendor} 1")
        for name in ["process_cpu_seconds_total", "process_resident_memory_bytes",
                     "process_virtual_memory_bytes", "process_open_fds", "process_max_fds",
                     "process_start_time_seconds"]:
            check(value(fams, name) is not None, f"no {name}")
        start = value(fams, "process_start_time_seconds") or 0
        check(abs(start - started) < 30, f"process_start_time_seconds {start} is not about now ({started})")
        check((value(fams, "process_open_fds") or 0) > 3, "open fds counted")
        # A wrong exposition must fail here: the checks are not vacuous.
        broken = text.replace("# TYPE atelier_model_cache_hits_total counter",
                              "# TYPE atelier_model_cache_hits_total gauge")
        global quiet
        before_failures, quiet = len(failures), True
        conventions(*families(broken))
        caught = len(failures) > before_failures
        del failures[before_failures:]
        quiet = False
        check(caught, "a gauge named _total was not caught")
    finally:
        server.terminate()
        server.wait(30)
    if failures:
        print(f"{len(failures)} check(s) failed", flush=True)
        sys.exit(1)
    print(f"metrics: {len(fams)} families pass the parser and the conventions", flush=True)


main()
