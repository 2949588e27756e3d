#!/usr/bin/env python3
"""The fleet on loopback: three `atelier serve` instances over one models folder and one data
folder, Debian's HAProxy in front with deploy/haproxy/haproxy.cfg as it is, and four scenarios:

  1. affinity: every request for one model is served by one instance (X-Atelier-Instance), and
     24 models spread over all three;
  2. failover: kill -9 of an instance during a load run (16 connections): no failed GET beyond
     those in flight at that moment (counted and reported); its models move to the others;
  3. rolling restart: SIGTERM each instance in turn during load (it reports not-ready for
     --drain-delay while serving, then closes), restart it, wait for ready: zero failed requests;
  4. an upload through the balancer is renderable through the balancer at once, and the same
     file uploaded to two instances at the same moment gives one model.

Prints each scenario's requests, failures and p50/p99 and writes them to OUT/fleet.json.
  fleet_test.py ATELIER_BINARY SOURCE_DIR OUT_DIR
Exits non-zero with a one-line reason on the first check that fails.
"""
import http.client
import json
import os
import random
import re
import shutil
import signal
import socket
import subprocess
import sys
import threading
import time

BINARY, SOURCE, OUT = sys.argv[1], sys.argv[2], sys.argv[3]
MODELS = [f"m{i:02}.obj" for i in range(24)]
DRAIN_DELAY = 2  # > HAProxy's fall 2 x inter 500ms: it stops sending before the instance closes


def fail(message):
    print(f"FAIL: {message}", flush=True)
    sys.exit(1)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def get(port, path, timeout=30):
    """(status, headers, body) of one GET on a fresh connection."""
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        c.request("GET", path)
        r = c.getresponse()
        return r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
    finally:
        c.close()


def wait_for(what, predicate, seconds=60):
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        try:
            if predicate():
                return
        except OSError:
            pass
        time.sleep(0.1)
    fail(f"timed out after {seconds} s waiting for {what}")


class Instance:
    def __init__(self, name, models, data):
        self.name, self.models, self.data, self.port, self.proc = name, models, data, 0, None

    def start(self):
        args = [BINARY, "serve", "--port", str(self.port), "--models", self.models,
                "--data-dir", self.data, "--allow-upload", "--instance", self.name,
                "--drain-delay", str(DRAIN_DELAY), "--grace", "10", "--quiet"]
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        line = self.proc.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        if not m:
            fail(f"{self.name} did not start: {line!r}")
        self.port = int(m.group(1))
        wait_for(f"{self.name} ready", lambda: get(self.port, "/api/v1/health/ready")[0] == 200)

    def stop(self, sig):
        self.proc.send_signal(sig)
        return self.proc.wait(timeout=30)


class Balancer:
    def __init__(self, instances):
        self.port, self.stats = free_port(), free_port()
        env = dict(os.environ, ATELIER_LB_BIND=f"127.0.0.1:{self.port}",
                   ATELIER_LB_STATS=f"127.0.0.1:{self.stats}")
        for i, inst in enumerate(instances, 1):
            env[f"ATELIER_{i}"] = f"127.0.0.1:{inst.port}"
        self.log = open(os.path.join(OUT, "haproxy.log"), "w")
        self.proc = subprocess.Popen(["haproxy", "-f", os.path.join(SOURCE, "deploy/haproxy/haproxy.cfg"), "-db"],
                                     env=env, stdout=self.log, stderr=subprocess.STDOUT)

    def up(self):
        """Instance names HAProxy's checks have marked UP (the by_model backend)."""
        status, _, body = get(self.stats, "/stats;csv")
        if status != 200:
            return set()
        rows = [l.split(",") for l in body.decode().splitlines() if l.startswith("by_model,")]
        return {r[1] for r in rows if r[1] not in ("FRONTEND", "BACKEND") and r[17].startswith("UP")}


class Load:
    """CONNECTIONS keep-alive clients sending GET renders (cache misses) of random models until stopped."""

    def __init__(self, port, connections=16):
        self.port, self.records, self.lock = port, [], threading.Lock()
        self.stopping, self.in_flight = False, [False] * connections
        self.threads = [threading.Thread(target=self.run, args=(i,)) for i in range(connections)]

    def run(self, i):
        rnd = random.Random(i)
        conn = None
        while not self.stopping:
            model = rnd.choice(MODELS)
            path = f"/api/v1/render?model={model}&style=phong&width=64&height=64&seed={rnd.randrange(10**9)}"  # every one a render
            start = time.monotonic()
            self.in_flight[i] = True
            try:
                if conn is None:
                    conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
                conn.request("GET", path)
                r = conn.getresponse()
                body = r.read()
                rec = (start, time.monotonic(), r.status, r.getheader("X-Atelier-Instance"), model,
                       "" if r.status == 200 else body[:200].decode(errors="replace"))
                if r.getheader("Connection", "").lower() == "close":
                    conn.close()
                    conn = None
            except (OSError, http.client.HTTPException) as e:
                rec = (start, time.monotonic(), 0, None, model, f"{type(e).__name__}: {e}")
                if conn:
                    conn.close()
                conn = None
            self.in_flight[i] = False
            with self.lock:
                self.records.append(rec)

    def __enter__(self):
        for t in self.threads:
            t.start()
        return self

    def __exit__(self, *exc):
        self.stopping = True
        for t in self.threads:
            t.join()

    def busy(self):
        return sum(self.in_flight)


def summary(name, records, extra=None):
    ms = sorted((end - start) * 1000 for start, end, *_ in records)
    failed = [r for r in records if r[2] != 200]
    pct = lambda p: ms[min(len(ms) - 1, int(p * len(ms)))] if ms else 0
    row = {"scenario": name, "requests": len(records), "failed": len(failed),
           "p50_ms": round(pct(0.50), 1), "p99_ms": round(pct(0.99), 1)}
    row.update(extra or {})
    print(f"{name:16} {row['requests']:6} requests, {row['failed']} failed, p50 {row['p50_ms']} ms, "
          f"p99 {row['p99_ms']} ms {json.dumps(extra) if extra else ''}", flush=True)
    for r in failed[:5]:
        print(f"  failed: status {r[2]} {r[4]}: {r[5]}", flush=True)
    return row


def owners(balancer_port):
    """model -> the set of instances that served it, over 3 requests each."""
    seen = {}
    for model in MODELS:
        for seed in range(3):
            status, headers, _ = get(balancer_port, f"/api/v1/render?model={model}&style=phong&width=48&height=48&seed={seed}")
            if status != 200:
                fail(f"affinity: {model} answered {status}")
            seen.setdefault(model, set()).add(headers.get("x-atelier-instance"))
    return seen


def main():
    os.makedirs(OUT, exist_ok=True)
    work = os.path.join(OUT, "work")
    shutil.rmtree(work, ignore_errors=True)
    models, data = os.path.join(work, "models"), os.path.join(work, "data")
    os.makedirs(models)
    os.makedirs(data)
    for m in MODELS:  # 24 distinct model ids, one cheap mesh
        shutil.copy(os.path.join(SOURCE, "samples/gear.obj"), os.path.join(models, m))
    instances = [Instance(f"a{i}", models, data) for i in (1, 2, 3)]
    lb = None
    results = []
    try:
        for inst in instances:
            inst.start()
        lb = Balancer(instances)
        wait_for("HAProxy to mark all three up", lambda: lb.up() == {"a1", "a2", "a3"})

        # 1. Affinity.
        seen = owners(lb.port)
        split = [m for m, s in seen.items() if len(s) != 1]
        if split:
            fail(f"affinity: {split[0]} was served by {sorted(seen[split[0]])}")
        spread = {next(iter(s)) for s in seen.values()}
        counts = {n: sum(1 for s in seen.values() if n in s) for n in ("a1", "a2", "a3")}
        if spread != {"a1", "a2", "a3"}:
            fail(f"affinity: 24 models landed on {sorted(spread)} only")
        results.append({"scenario": "affinity", "models_per_instance": counts})
        print(f"affinity         24 models x 3 requests: each on one instance; models per instance {counts}", flush=True)

        # 2. Failover: kill -9 the instance with the most models, mid-load.
        victim = max(instances, key=lambda i: counts[i.name])
        with Load(lb.port) as load:
            time.sleep(2)
            busy = load.busy()
            killed_at = time.monotonic()
            victim.proc.kill()
            victim.proc.wait()
            time.sleep(4)
        records = load.records
        failed = [r for r in records if r[2] != 200]
        row = summary("failover", records, {"killed": victim.name, "in_flight_at_kill": busy})
        results.append(row)
        if len(failed) > busy:
            fail(f"failover: {len(failed)} failed requests, more than the {busy} in flight at the kill")
        late = [r for r in records if r[0] > killed_at + 1.5 and r[3] == victim.name]
        if late:
            fail(f"failover: {victim.name} still named after its death")
        moved = owners(lb.port)
        dead_models = [m for m, s in seen.items() if victim.name in s]
        if any(victim.name in moved[m] for m in dead_models):
            fail("failover: a model of the dead instance was still routed to it")
        still = [m for m, s in seen.items() if victim.name not in s and moved[m] != s]
        results[-1]["models_moved"] = len(dead_models)
        results[-1]["other_models_moved"] = len(still)
        print(f"                 the dead instance's {len(dead_models)} models moved to the others; "
              f"{len(still)} of the other models moved", flush=True)
        victim.start()  # the same port: HAProxy's checks bring it back
        wait_for(f"{victim.name} back up in HAProxy", lambda: lb.up() == {"a1", "a2", "a3"})

        # 3. Rolling restart.
        with Load(lb.port) as load:
            time.sleep(1)
            for inst in instances:
                code = inst.stop(signal.SIGTERM)
                if code != 0:
                    fail(f"rolling restart: {inst.name} exited {code} after SIGTERM")
                inst.start()
                wait_for(f"{inst.name} back up in HAProxy", lambda: inst.name in lb.up())
            time.sleep(1)
        row = summary("rolling restart", load.records)
        results.append(row)
        if row["failed"] != 0:
            fail(f"rolling restart: {row['failed']} failed requests")

        # 4. Uploads: through the balancer, rendered through it at once; the same bytes to two
        # instances at one moment.
        body = open(os.path.join(SOURCE, "samples/knot.obj"), "rb").read() + b"\n# fleet test\n"
        c = http.client.HTTPConnection("127.0.0.1", lb.port, timeout=60)
        c.request("POST", "/api/v1/models?filename=knot.obj", body=body)
        r = c.getresponse()
        doc = json.loads(r.read())
        uploaded_by = r.getheader("X-Atelier-Instance")
        c.close()
        if r.status != 201:
            fail(f"upload through the balancer answered {r.status}: {doc}")
        status, headers, _ = get(lb.port, f"/api/v1/render?model={doc['id']}&width=64&height=64")
        if status != 200:
            fail(f"the upload {doc['id']} was not renderable through the balancer: {status}")
        for inst in instances:
            if get(inst.port, f"/api/v1/render?model={doc['id']}&width=32&height=32")[0] != 200:
                fail(f"the upload was not renderable on {inst.name} directly")
        same = b"# the same bytes, twice at once\n" + body
        answers = []

        def post(port):
            cc = http.client.HTTPConnection("127.0.0.1", port, timeout=60)
            cc.request("POST", "/api/v1/models?filename=twice.obj", body=same)
            rr = cc.getresponse()
            answers.append((rr.status, json.loads(rr.read()).get("id")))
            cc.close()

        posts = [threading.Thread(target=post, args=(i.port,)) for i in instances[:2]]
        for t in posts:
            t.start()
        for t in posts:
            t.join()
        if [a[0] for a in answers] != [201, 201] or answers[0][1] != answers[1][1]:
            fail(f"the same upload to two instances at once: {answers}")
        leftovers = [f for _, _, files in os.walk(os.path.join(data, "uploads")) for f in files if f.startswith(".")]
        if leftovers:
            fail(f"uploads left temporary files: {leftovers}")
        results.append({"scenario": "upload", "uploaded_by": uploaded_by,
                        "rendered_by": headers.get("x-atelier-instance")})
        print(f"upload           stored by {uploaded_by}, rendered through the balancer by "
              f"{headers.get('x-atelier-instance')}; the same file to a1 and a2 at once: one id", flush=True)
    finally:
        for inst in instances:
            if inst.proc and inst.proc.poll() is None:
                inst.proc.kill()
        if lb:
            lb.proc.terminate()
            lb.proc.wait()
        with open(os.path.join(OUT, "fleet.json"), "w") as f:
            json.dump(results, f, indent=2)
    print("fleet: all four scenarios passed", flush=True)


if __name__ == "__main__":
    main()
