#!/usr/bin/env python3
"""The fleet on loopback: three `atelier serve` instances over one models folder and one data
folder, Debian's HAProxy in front with deploy/haproxy/haproxy.cfg as it is (the file the
Kubernetes balancer's ConfigMap holds), finding the instances as it does in the cluster: SRV
and A records of a headless Service, here from a DNS responder on loopback
(tests/fleet/dns_responder.py) that publishes the instances as the endpoints controller would.
Scenarios:

  1. affinity: every request for one model, GET or POST (?model=), is served by one instance
     (X-Atelier-Instance); 50 models spread over the three within 1.3x of even, and under
     load (hash-balance-factor) the requests too; the request id a client sends, or the one
     HAProxy makes, is the server's and in HAProxy's log; the server logs the client that
     X-Forwarded-For names (it trusts the balancer's address);
  2. failover: kill -9 of an instance during a load run (16 connections, GET and POST renders
     mixed): no failed request, those in flight at that moment retried on another instance
     (counted and reported); its models move to the others, the
     others' stay; restarted at its address (a container restarted in its pod), it gets its
     own models back;
  3. rolling restart: SIGTERM each instance in turn during load (its record withdrawn; it
     reports not-ready for --drain-delay while serving, then closes), restart it, publish it,
     wait for HAProxy to have it up: zero failed requests;
  4. an upload through the balancer is renderable through the balancer at once, and the same
     file uploaded to two instances at the same moment gives one model;
  5. scale out and in by DNS alone: a fourth instance published is found and checked up, only
     models that move to it move; withdrawn, it leaves and every model is back where it was;
  6. a burst of 300 renders at once, past every queue: 429s for the requests beyond them, and
     no instance unready (its /ready) or down in HAProxy at any moment.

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

sys.dont_write_bytecode = True  # no __pycache__ in the source tree (make test checks it is untouched)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from dns_responder import DnsResponder  # noqa: E402

BINARY, SOURCE, OUT = sys.argv[1], sys.argv[2], sys.argv[3]
MODELS = [f"m{i:02}.obj" for i in range(50)]
# The Deployment's value: more than HAProxy's fall 3 x inter 1s, so it stops sending before the
# instance closes (deploy.manifests checks the same of the manifests).
DRAIN_DELAY = 5
SERVICE = "atelier-headless.fleet.test"
SPREAD_LIMIT = 1.3  # the most models on one instance, as a multiple of an even share
# The Deployment's ATELIER_KEEP_ALIVE: idle connections outlive HAProxy's pool of them.
KEEP_ALIVE = "60"


def fail(message):
    print(f"FAIL: {message}", flush=True)
    sys.exit(1)


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def get(port, path, timeout=30, headers=None):
    """(status, headers, body) of one GET on a fresh connection."""
    c = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
    try:
        c.request("GET", path, headers=headers or {})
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
        # The balancer connects from 127.0.0.1: trusted, so its X-Forwarded-For names the client.
        args = [BINARY, "serve", "--port", str(self.port), "--models", self.models,
                "--data-dir", self.data, "--allow-upload", "--instance", self.name,
                "--drain-delay", str(DRAIN_DELAY), "--grace", "10", "--trusted-proxy", "127.0.0.1",
                "--keep-alive", KEEP_ALIVE]
        self.log = os.path.join(OUT, f"{self.name}.log")  # its request log, restarts appended
        with open(self.log, "a") as log:
            self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=log, text=True)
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
    """HAProxy with the shipped config; the instances only through DNS, as in the cluster."""

    def __init__(self, dns):
        self.port, self.stats, self.dns = free_port(), free_port(), dns
        env = dict(os.environ, ATELIER_LB_BIND=f"127.0.0.1:{self.port}",
                   ATELIER_LB_STATS=f"127.0.0.1:{self.stats}", ATELIER_LB_SERVICE=SERVICE,
                   ATELIER_LB_NAMESERVER=f"127.0.0.1:{dns.port}")
        self.log_path = os.path.join(OUT, "haproxy.log")
        self.log = open(self.log_path, "w")
        self.proc = subprocess.Popen(["haproxy", "-f", os.path.join(SOURCE, "deploy/haproxy/haproxy.cfg"), "-db"],
                                     env=env, stdout=self.log, stderr=subprocess.STDOUT)

    def up(self, backend="by_model"):
        """Names of the instances HAProxy's checks have UP in a backend; its slots (atelier1..N)
        hold whatever DNS gave them, so they are named by the address in the slot."""
        status, _, body = get(self.stats, "/stats;csv")
        if status != 200:
            return set()
        lines = body.decode().splitlines()
        header = lines[0].lstrip("# ").split(",")
        status_at, addr_at = header.index("status"), header.index("addr")
        by_port = {str(port): name for name, (_, port) in self.dns.endpoints.items()}
        up = set()
        for row in (l.split(",") for l in lines[1:] if l.startswith(backend + ",")):
            if row[1] in ("FRONTEND", "BACKEND") or not row[status_at].startswith("UP"):
                continue
            up.add(by_port.get(row[addr_at].rpartition(":")[2], f"unknown {row[addr_at]}"))
        return up

    def all_up(self, names):
        return all(self.up(b) == set(names) for b in ("by_model", "least_connections"))


class Load:
    """CONNECTIONS keep-alive clients sending renders (cache misses) of random models until
    stopped: every third one a POST (the job as JSON, ?model= for the balancer's hash), the
    others GETs, as the web client's and pipelines' requests mix."""

    def __init__(self, port, connections=16):
        self.port, self.records, self.lock = port, [], threading.Lock()
        self.stopping, self.in_flight = False, [False] * connections
        self.threads = [threading.Thread(target=self.run, args=(i,)) for i in range(connections)]

    def run(self, i):
        rnd = random.Random(i)
        conn = None
        while not self.stopping:
            model = rnd.choice(MODELS)
            seed = rnd.randrange(10**9)  # every one a render
            post = rnd.randrange(3) == 0
            path = (f"/api/v1/render?model={model}" if post else
                    f"/api/v1/render?model={model}&style=phong&width=64&height=64&seed={seed}")
            start = time.monotonic()
            self.in_flight[i] = True
            try:
                if conn is None:
                    conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
                if post:
                    body = json.dumps({"model": model, "style": "phong", "width": 64, "height": 64, "seed": seed})
                    conn.request("POST", path, body, {"Content-Type": "application/json"})
                else:
                    conn.request("GET", path)
                r = conn.getresponse()
                body = r.read()
                rec = (start, time.monotonic(), r.status, r.getheader("X-Atelier-Instance"), model,
                       "" if r.status == 200 else body[:200].decode(errors="replace"), post)
                if r.getheader("Connection", "").lower() == "close":
                    conn.close()
                    conn = None
            except (OSError, http.client.HTTPException) as e:
                rec = (start, time.monotonic(), 0, None, model, f"{type(e).__name__}: {e}", post)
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


class Client:
    """One keep-alive connection, as a browser's: HAProxy has ended a request before it reads the
    next. (With a fresh connection each, the last may still count as in flight on its instance,
    and hash-balance-factor then sends the next request to the following instance.)"""

    def __init__(self, port):
        self.conn = http.client.HTTPConnection("127.0.0.1", port, timeout=60)

    def request(self, method, path, body=None, headers=None):
        for attempt in (1, 2):
            try:
                self.conn.request(method, path, body=body, headers=headers or {})
                r = self.conn.getresponse()
                return r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
            except (OSError, http.client.HTTPException):
                self.conn.close()  # closed while idle (timeout http-keep-alive): open again
                if attempt == 2:
                    raise

    def post(self, path, doc):
        return self.request("POST", path, json.dumps(doc), {"Content-Type": "application/json"})

    def close(self):
        self.conn.close()


def owners(balancer_port):
    """model -> the set of instances that served it, over 3 requests each."""
    seen = {}
    client = Client(balancer_port)
    for model in MODELS:
        for seed in range(3):
            status, headers, _ = client.request("GET", f"/api/v1/render?model={model}&style=phong&width=48&height=48&seed={seed}")
            if status != 200:
                fail(f"affinity: {model} answered {status}")
            seen.setdefault(model, set()).add(headers.get("x-atelier-instance"))
    client.close()
    return seen


def log_lines(balancer, needle, seconds=5):
    """HAProxy's log lines holding needle (a line is written when its request ends)."""
    deadline = time.monotonic() + seconds
    while True:
        balancer.log.flush()
        with open(balancer.log_path, errors="replace") as f:
            lines = [l for l in f if needle in l]
        if lines or time.monotonic() > deadline:
            return lines
        time.sleep(0.1)


def main():
    os.makedirs(OUT, exist_ok=True)
    for name in ("a1", "a2", "a3", "a4"):  # the instances append to theirs across restarts
        if os.path.exists(os.path.join(OUT, f"{name}.log")):
            os.remove(os.path.join(OUT, f"{name}.log"))
    work = os.path.join(OUT, "work")
    shutil.rmtree(work, ignore_errors=True)
    models, data = os.path.join(work, "models"), os.path.join(work, "data")
    os.makedirs(models)
    os.makedirs(data)
    for m in MODELS:  # distinct model ids, one cheap mesh
        shutil.copy(os.path.join(SOURCE, "samples/gear.obj"), os.path.join(models, m))
    instances = [Instance(f"a{i}", models, data) for i in (1, 2, 3)]
    dns = DnsResponder(SERVICE)
    lb = None
    results = []

    def publish(*names):
        """The endpoints DNS lists: the ready pods' records, as the endpoints controller keeps them."""
        dns.set({i.name: ("127.0.0.1", i.port) for i in instances if i.name in names})

    try:
        for inst in instances:
            inst.start()
        publish("a1", "a2", "a3")
        lb = Balancer(dns)
        wait_for("HAProxy to find all three in DNS and check them up", lambda: lb.all_up({"a1", "a2", "a3"}))
        if dns.asked(33) == 0:
            fail("HAProxy found the instances without asking DNS for SRV records")

        # 1. Affinity.
        seen = owners(lb.port)
        split = [m for m, s in seen.items() if len(s) != 1]
        if split:
            fail(f"affinity: {split[0]} was served by {sorted(seen[split[0]])}")
        spread = {next(iter(s)) for s in seen.values()}
        counts = {n: sum(1 for s in seen.values() if n in s) for n in ("a1", "a2", "a3")}
        if spread != {"a1", "a2", "a3"}:
            fail(f"affinity: {len(MODELS)} models landed on {sorted(spread)} only")
        even = len(MODELS) / len(instances)
        skew = round(max(counts.values()) / even, 2)
        if skew > SPREAD_LIMIT:
            fail(f"affinity: models per instance {counts}: the busiest has {skew}x an even share, over {SPREAD_LIMIT}x")
        # POST renders and turntables name the model in the query too: the same instance.
        client = Client(lb.port)
        for model in MODELS[:12]:
            owner = next(iter(seen[model]))
            for route, body in (("render", {"model": model, "style": "phong", "width": 48, "height": 48, "seed": 7}),
                                ("turntable", {"model": model, "frames": 2, "width": 32, "height": 32,
                                               "format": "webp"})):
                status, headers, answer = client.post(f"/api/v1/{route}?model={model}", body)
                if status != 200:
                    fail(f"affinity: POST /api/v1/{route}?model={model} answered {status}: {answer[:200]!r}")
                if headers.get("x-atelier-instance") != owner:
                    fail(f"affinity: POST /api/v1/{route}?model={model} went to {headers.get('x-atelier-instance')}, "
                         f"its GETs to {owner}")
        # A POST without ?model= still renders (no affinity: least connections).
        status, _, answer = client.post("/api/v1/render", {"model": MODELS[0], "width": 32, "height": 32})
        if status != 200:
            fail(f"affinity: POST /api/v1/render without ?model= answered {status}: {answer[:200]!r}")
        # Request ids: the client's is kept end to end, a missing or unusable one is made by
        # HAProxy; either way the server returns it and HAProxy's log line holds it.
        for sent in ("fleet-test-request-1", None, "not an id!"):
            status, headers, _ = client.request("GET", f"/api/v1/render?model={MODELS[1]}&width=32&height=32",
                                                headers={"X-Request-Id": sent} if sent else None)
            rid = headers.get("x-request-id", "")
            if status != 200 or not rid or (sent == "fleet-test-request-1") != (rid == sent):
                fail(f"request id: sent {sent!r}, got {status} with X-Request-Id {rid!r}")
            if not re.fullmatch(r"[A-Za-z0-9._:-]{1,128}", rid):
                fail(f"request id: {rid!r} is not one the server accepts")
            lines = log_lines(lb, "{" + rid + "}")
            if len(lines) != 1 or "by_model/atelier" not in lines[0] or '"GET /api/v1/render?' not in lines[0]:
                fail(f"request id: HAProxy's log has {len(lines)} httplog lines with {{{rid}}}: {lines[:2]}")
        client.close()
        # X-Forwarded-For: a client on 127.0.0.2 is named so in the server's log, not as the
        # balancer (127.0.0.1) that connected.
        c = http.client.HTTPConnection("127.0.0.1", lb.port, timeout=30, source_address=("127.0.0.2", 0))
        c.request("GET", f"/api/v1/render?model={MODELS[2]}&width=32&height=32",
                  headers={"X-Request-Id": "fleet-test-forwarded-for"})
        r = c.getresponse()
        r.read()
        c.close()
        served_by = next(i for i in instances if i.name == r.getheader("X-Atelier-Instance"))
        deadline = time.monotonic() + 5
        while True:
            with open(served_by.log, errors="replace") as f:
                logged = [json.loads(l) for l in f if '"fleet-test-forwarded-for"' in l]
            if logged or time.monotonic() > deadline:
                break
            time.sleep(0.1)
        if r.status != 200 or [e.get("client") for e in logged] != ["127.0.0.2"]:
            fail(f"X-Forwarded-For: {served_by.name} logged the request from 127.0.0.2 as {logged}")
        # Under load (16 connections, random models): hash-balance-factor bounds each instance's
        # requests in flight to 1.5x the average; what it costs is affinity.
        with Load(lb.port) as load:
            time.sleep(3)
        served = {n: sum(1 for r in load.records if r[3] == n) for n in ("a1", "a2", "a3")}
        load_skew = round(max(served.values()) / (len(load.records) / 3), 2)
        off_owner = sum(1 for r in load.records if r[2] == 200 and r[3] not in seen[r[4]])
        if any(r[2] != 200 for r in load.records) or load_skew > SPREAD_LIMIT:
            fail(f"affinity under load: requests per instance {served} ({load_skew}x even), "
                 f"{sum(r[2] != 200 for r in load.records)} failed")
        results.append({"scenario": "affinity", "models_per_instance": counts, "max_over_even": skew,
                        "load_requests_per_instance": served, "load_max_over_even": load_skew,
                        "load_off_owner": off_owner, "load_requests": len(load.records)})
        print(f"affinity         {len(MODELS)} models x 3 requests: each on one instance; models per instance {counts} "
              f"(the busiest {skew}x even); POST renders and turntables by ?model= on the same instance; "
              f"request ids logged end to end; the client named to the server by X-Forwarded-For", flush=True)
        print(f"                 under load {len(load.records)} requests: per instance {served} (the busiest {load_skew}x even); "
              f"{off_owner} served off their model's instance (hash-balance-factor)", flush=True)

        # 2. Failover: kill -9 the instance with the most models, mid-load.
        victim = max(instances, key=lambda i: counts[i.name])
        with Load(lb.port) as load:
            time.sleep(2)
            busy = load.busy()
            killed_at = time.monotonic()
            victim.proc.kill()
            victim.proc.wait()
            # Its record stays, as a container restarted in its pod keeps its endpoint until
            # readiness has failed 3 x 5 s: HAProxy's own checks take it out.
            time.sleep(4)
        records = load.records
        failed = [r for r in records if r[2] != 200]
        row = summary("failover", records, {"killed": victim.name, "in_flight_at_kill": busy,
                                            "posts": sum(1 for r in records if r[6])})
        results.append(row)
        # Every request in flight at the kill, GET or POST, is retried on another instance.
        if failed:
            fail(f"failover: {len(failed)} failed requests ({busy} were in flight at the kill)")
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
        victim.start()  # the same address, as a container restarted in its pod
        wait_for(f"{victim.name} back up in HAProxy", lambda: lb.all_up({"a1", "a2", "a3"}))
        back = owners(lb.port)
        if back != seen:
            fail(f"failover: after the restart {sum(back[m] != seen[m] for m in MODELS)} models are not "
                 "where they were before the kill")
        print(f"                 restarted, {victim.name} has its {len(dead_models)} models back", flush=True)

        # 3. Rolling restart.
        with Load(lb.port) as load:
            time.sleep(1)
            for inst in instances:
                publish(*(i.name for i in instances if i is not inst))  # terminating: not ready
                code = inst.stop(signal.SIGTERM)
                if code != 0:
                    fail(f"rolling restart: {inst.name} exited {code} after SIGTERM")
                inst.start()
                publish("a1", "a2", "a3")
                wait_for(f"{inst.name} back up in HAProxy", lambda: lb.all_up({"a1", "a2", "a3"}))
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

        # 5. Scale out and in by DNS alone (the HPA adding a pod, then removing it).
        before = owners(lb.port)
        extra = Instance("a4", models, data)
        instances.append(extra)
        extra.start()
        publish("a1", "a2", "a3", "a4")
        wait_for("HAProxy to find a4 in DNS and check it up", lambda: lb.all_up({"a1", "a2", "a3", "a4"}))
        after = owners(lb.port)
        to_new = [m for m in MODELS if after[m] == {"a4"}]
        between_old = [m for m in MODELS if after[m] != before[m] and after[m] != {"a4"}]
        if not to_new or between_old:
            fail(f"scale out: {len(to_new)} models moved to a4, {len(between_old)} between the others")
        publish("a1", "a2", "a3")
        # Withdrawn: gone after `hold obsolete` (10 s) and the next resolution.
        wait_for("HAProxy to drop a4 once DNS no longer lists it", lambda: lb.all_up({"a1", "a2", "a3"}), seconds=40)
        if owners(lb.port) != before:
            fail("scale in: the models are not back on the instances they had before a4")
        extra.proc.kill()
        extra.proc.wait()
        results.append({"scenario": "scale out and in", "models_moved_to_new": len(to_new),
                        "moved_between_others": 0})
        print(f"scale out/in     a4 published in DNS: found, {len(to_new)} of {len(MODELS)} models moved to it and "
              f"none between the others; withdrawn: every model back", flush=True)
        # 6. A burst past every queue: a full queue is a 429 for the request, never an unready
        # instance (a burst would otherwise take the whole fleet out of the balancer at once).
        codes, states, stop, lock = [], [], threading.Event(), threading.Lock()

        def poll():
            while not stop.is_set():
                ready = [get(i.port, "/api/v1/health/ready")[0] for i in instances if i.name != "a4"]
                states.append((lb.all_up({"a1", "a2", "a3"}), ready))
                time.sleep(0.1)

        def one(n):
            model = MODELS[n % len(MODELS)]
            status, _, _ = Client(lb.port).request(
                "GET", f"/api/v1/render?model={model}&style=cel&width=384&height=384&seed={n}")
            with lock:
                codes.append(status)

        poller = threading.Thread(target=poll)
        poller.start()
        burst = [threading.Thread(target=one, args=(n,)) for n in range(300)]
        for t in burst:
            t.start()
        for t in burst:
            t.join()
        time.sleep(0.5)
        stop.set()
        poller.join()
        if len(codes) != len(burst):
            fail(f"burst: {len(burst) - len(codes)} of the {len(burst)} requests got no answer at all")
        refused = codes.count(429)
        others = sorted({c for c in codes if c not in (200, 429)})
        unready = [st for st in states if not st[0] or any(r != 200 for r in st[1])]
        results.append({"scenario": "burst", "requests": len(codes), "ok": codes.count(200),
                        "refused_429": refused, "probes": len(states), "unready": len(unready)})
        print(f"burst            {len(codes)} renders at once: {codes.count(200)} served, {refused} refused 429 "
              f"(queues full); {len(states)} probes of HAProxy and /ready: {len(unready)} unready", flush=True)
        if not refused:
            fail("burst: no 429, so no queue was full and the burst tested nothing")
        if others:
            fail(f"burst: answers other than 200 and 429: {others}")
        if unready:
            fail(f"burst: an instance went unready or down in HAProxy on a full queue: {unready[:3]}")
    finally:
        for inst in instances:
            if inst.proc and inst.proc.poll() is None:
                inst.proc.kill()
        if lb:
            lb.proc.terminate()
            lb.proc.wait()
        dns.close()
        with open(os.path.join(OUT, "fleet.json"), "w") as f:
            json.dump(results, f, indent=2)
    print("fleet: all six scenarios passed", flush=True)


if __name__ == "__main__":
    main()
