#!/usr/bin/env python3
"""Offline checks of deploy/ and docker/ (no cluster, no container engine here):

- every manifest under deploy/k8s parses, and every overlay and the batch build with
  `kubectl kustomize` where kubectl is installed (said so when it is not);
- every flag in an atelier container's args is a flag of that `atelier` subcommand (its
  --help), and every ATELIER_* variable a manifest or the Dockerfile gives atelier is one the
  binary reads;
- a real `atelier serve` started with the Deployment's environment answers every probe path on
  the named port, its /metrics has the HPA's and the Prometheus adapter's metric, and during a
  burst that fills its queue (429s) readiness still answers 200 in time;
- the termination arithmetic holds: preStop sleep = ATELIER_DRAIN_DELAY, grace period longer
  than preStop + drain + ATELIER_GRACE, ATELIER_GRACE covering ATELIER_TIMEOUT_MS; HAProxy's
  checks take an instance out within ATELIER_DRAIN_DELAY; the server keeps an idle connection
  longer than HAProxy's pool does; the balancer's grace period covers its soft stop;
- in every rendered build: the balancer's ConfigMap is deploy/haproxy/haproxy.cfg byte for
  byte and `haproxy -c` accepts it with the balancer's environment (the in-cluster DNS branch);
  its DNS name, SRV port name and slots agree with the headless Service and the HPA; selectors
  (Services, PDBs, spread, anti-affinity, network policies, PodMonitors) match the pods they
  mean and no other app's; PVCs and their access modes; no service-account token; ephemeral
  storage; images by digest; the Job's deadline, TTL, and one shard count; readiness that a
  burst cannot fail;
- every rendered object against the Kubernetes API schemas (tests/browser/k8s_schema_valid.mjs,
  offline), and broken copies of them (a misspelt field, a string replica count) rejected.

  manifests_test.py ATELIER_BINARY SOURCE_DIR [OUT_DIR]
OUT_DIR (default: the build folder's test-output/deploy) gets the rendered builds and the
objects given to the schema check; nothing is written in the source tree.
"""
import copy
import glob
import http.client
import json
import os
import re
import shutil
import socket
import subprocess
import sys
import threading
import time

import yaml

BINARY, SOURCE = sys.argv[1], sys.argv[2]
OUT = sys.argv[3] if len(sys.argv) > 3 else os.path.join(
    os.path.dirname(os.path.dirname(os.path.abspath(BINARY))), "test-output", "deploy")
K8S = os.path.join(SOURCE, "deploy/k8s")
HAPROXY_CFG = os.path.join(SOURCE, "deploy/haproxy/haproxy.cfg")
BUILDS = ("overlays/cpu", "overlays/gpu", "batch")
DIGEST = re.compile(r"^[a-z0-9.-]+(:\d+)?(/[a-z0-9._-]+)+@sha256:[0-9a-f]{64}$")
failures = []


def check(ok, message):
    if not ok:
        failures.append(message)
        print(f"FAIL: {message}", flush=True)
    return ok


def helptext(sub):
    return subprocess.run([BINARY, sub, "--help"], capture_output=True, text=True).stdout


def env_names_read():
    """ATELIER_* names the binary reads: serve's (Env:...) and every getenv in the sources."""
    names = set(re.findall(r"Env:(ATELIER_[A-Z_]+)", helptext("serve")))
    for path in glob.glob(os.path.join(SOURCE, "**", "*.c*"), recursive=True):
        if "/build" in path or "node_modules" in path:
            continue
        with open(path, errors="replace") as f:
            names |= set(re.findall(r'getenv\("(ATELIER_[A-Z_]+)"\)', f.read()))
    return names


def pod_template(doc):
    spec = doc.get("spec", {})
    return spec.get("template", spec.get("jobTemplate", {}).get("spec", {}).get("template", {}))


def containers(doc):
    template = pod_template(doc)
    return template.get("spec", {}).get("containers", []), template


def env_of(container):
    return {e["name"]: e.get("value") for e in container.get("env", [])}


def is_atelier(container):
    return re.match(r"^([^/]+/)*atelier([:@]|$)", container.get("image", "")) is not None


def selects(selector, labels):
    """A label selector (matchLabels or a bare map, as a Service has) that picks these labels."""
    if not selector:
        return False
    match = selector.get("matchLabels", selector if "matchExpressions" not in selector else {})
    return bool(match) and all(labels.get(k) == v for k, v in match.items())


def seconds(text):
    m = re.fullmatch(r"(\d+)(ms|s|m)?", text)
    return int(m.group(1)) * {"ms": 0.001, "s": 1, "m": 60, None: 0.001}[m.group(2)]


def haproxy_settings(cfg):
    """The few settings of haproxy.cfg that other files must agree with."""
    out = {}
    out["templates"] = re.findall(r"^\s*server-template\s+\S+\s+(\d+)\s+\"_([a-z0-9-]+)\._tcp\.\$\{(\w+)\}\"", cfg, re.M)
    default = re.search(r"^\s*default-server\s+(.*)$", cfg, re.M).group(1).split()
    out["inter"] = seconds(default[default.index("inter") + 1])
    out["fall"] = int(default[default.index("fall") + 1])
    out["hard_stop_after"] = seconds(re.search(r"^\s*hard-stop-after\s+(\S+)", cfg, re.M).group(1))
    out["timeout_server"] = seconds(re.search(r"^\s*timeout server\s+(\S+)", cfg, re.M).group(1))
    out["monitor_uri"] = re.search(r"^\s*monitor-uri\s+(\S+)", cfg, re.M).group(1)
    out["env"] = set(re.findall(r"\$\{(\w+)\}", cfg)) | set(re.findall(r"defined\((\w+)\)", cfg))
    sections = re.split(r"^(?=\S)", cfg, flags=re.M)
    out["frontend"] = next((s for s in sections if s.startswith("frontend") and "ATELIER_LB_BIND" in s), "")
    out["defaults"] = next((s for s in sections if s.startswith("defaults")), "")
    return out


def kustomize(kubectl, build):
    r = subprocess.run([kubectl, "kustomize", os.path.join(K8S, build)], capture_output=True, text=True)
    if not check(r.returncode == 0, f"kubectl kustomize {build}: {r.stderr.strip()}"):
        return []
    with open(os.path.join(OUT, build.replace("/", "-") + ".yaml"), "w") as f:
        f.write(r.stdout)
    return [d for d in yaml.safe_load_all(r.stdout) if d]


def find(objects, kind, name=None):
    return [o for o in objects if o["kind"] == kind and (name is None or o["metadata"]["name"] == name)]


def check_static(docs, known_env):
    """The source manifests: flags, variables, the Deployment's arithmetic, Dockerfile."""
    helps = {}
    for name, items in docs.items():
        for doc in items:
            if not isinstance(doc, dict) or doc.get("kind") not in ("Deployment", "Job"):
                continue
            for c in containers(doc)[0]:
                if not is_atelier(c):
                    continue
                args = c.get("args", [])
                if args and not args[0].startswith("-"):
                    sub = args[0]
                    helps.setdefault(sub, helptext(sub))
                    for a in args[1:]:
                        flag = a.split("=")[0]
                        if flag.startswith("-"):
                            check(re.search(rf"(^|[\s,]){re.escape(flag)}\b", helps[sub], re.M) is not None,
                                  f"{name}: '{flag}' is not a flag of `atelier {sub}`")
                for var in env_of(c):
                    if var.startswith("ATELIER_"):
                        check(var in known_env, f"{name}: {var} is not read by atelier")

    with open(os.path.join(SOURCE, "docker/Dockerfile")) as f:
        dockerfile = f.read()
    for var in re.findall(r"\b(ATELIER_[A-Z_]+)=", dockerfile):
        check(var in known_env, f"docker/Dockerfile: {var} is not read by atelier")
    exposed = re.search(r"^EXPOSE (\d+)", dockerfile, re.M)
    port_env = re.search(r"ATELIER_PORT=(\d+)", dockerfile)
    check(exposed and port_env and exposed.group(1) == port_env.group(1),
          "docker/Dockerfile: EXPOSE is not ATELIER_PORT")

    deployment = docs["base/deployment.yaml"][0]
    [c], template = containers(deployment)
    env = env_of(c)
    ports = {p["name"]: p["containerPort"] for p in c["ports"]}
    check(str(ports.get("http")) == env.get("ATELIER_PORT"), "containerPort http is not ATELIER_PORT")
    sleep = c["lifecycle"]["preStop"]["exec"]["command"]
    check(sleep[0] == "sleep" and sleep[1] == env.get("ATELIER_DRAIN_DELAY"),
          f"preStop {sleep} does not match ATELIER_DRAIN_DELAY={env.get('ATELIER_DRAIN_DELAY')}")
    drain, grace = int(env["ATELIER_DRAIN_DELAY"]), int(env["ATELIER_GRACE"])
    period = template["spec"]["terminationGracePeriodSeconds"]
    check(period > int(sleep[1]) + drain + grace,
          f"terminationGracePeriodSeconds {period} <= preStop + drain + grace")
    check(grace * 1000 >= int(env["ATELIER_TIMEOUT_MS"]), "ATELIER_GRACE shorter than the longest render")
    # The pods' labels as the base's `labels:` (includeTemplates) completes them.
    labels = dict(template["metadata"]["labels"])
    for entry in docs["base/kustomization.yaml"][0].get("labels", []):
        if entry.get("includeTemplates"):
            labels.update(entry["pairs"])
    for name in ("base/service.yaml", "base/pdb.yaml"):
        sel = docs[name][0]["spec"]["selector"]
        check(selects(sel, labels), f"{name}: selector {sel} misses the pods")
    svc = docs["base/service.yaml"][0]
    check(all(p["targetPort"] in ports for p in svc["spec"]["ports"]), "Service targetPort is no container port")
    return deployment


class Burst:
    """Renders of distinct seeds from many threads at once, to fill the queue."""

    def __init__(self, port, headers, threads=24):
        self.port, self.headers, self.statuses, self.lock = port, headers, [], threading.Lock()
        self.threads = [threading.Thread(target=self.one, args=(i,)) for i in range(threads)]

    def one(self, i):
        try:
            conn = http.client.HTTPConnection("127.0.0.1", self.port, timeout=60)
            conn.request("GET", f"/api/v1/render?model=knot.obj&style=pencil&width=512&height=512&seed={1000 + i}",
                         headers=self.headers)
            status = conn.getresponse().status
            conn.close()
        except OSError as e:
            status = f"{type(e).__name__}"
        with self.lock:
            self.statuses.append(status)

    def run(self):
        for t in self.threads:
            t.start()

    def done(self):
        return all(not t.is_alive() for t in self.threads)


def check_server(deployment, hpa_metrics, adapter_metrics):
    """A real server with the Deployment's environment: probes, metrics, readiness in a burst."""
    [c], template = containers(deployment)
    env = env_of(c)
    ports = {p["name"]: p["containerPort"] for p in c["ports"]}
    probes = [c[p]["httpGet"] for p in ("startupProbe", "readinessProbe", "livenessProbe")]
    readiness = c["readinessProbe"]
    work = os.path.join(OUT, "server")
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    run_env = {k: v for k, v in env.items() if v is not None}
    # A Secret the Deployment reads (the token) is given a value: the probes must still answer
    # without one, as kubelet sends none.
    secrets = [e["name"] for e in c.get("env", []) if "secretKeyRef" in e.get("valueFrom", {})]
    for name in secrets:
        run_env[name] = "manifest-test-secret"
    # ATELIER_QUEUE 1 (the Deployment keeps the default 64) so that a small burst fills it.
    run_env.update(ATELIER_HOST="127.0.0.1", ATELIER_PORT=str(port), ATELIER_MODELS=os.path.join(SOURCE, "samples"),
                   ATELIER_DATA_DIR=os.path.join(work, "data"), ATELIER_INSTANCE="manifest-test",
                   XDG_CACHE_HOME=os.path.join(work, "cache"), ATELIER_QUIET="true", ATELIER_QUEUE="1")
    server = subprocess.Popen([BINARY] + c["args"], env=dict(os.environ, **run_env),
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        def get(path, headers=None, timeout=10):
            conn = http.client.HTTPConnection("127.0.0.1", port, timeout=timeout)
            try:
                conn.request("GET", path, headers=headers or {})
                r = conn.getresponse()
                return r.status, r.read().decode(errors="replace")
            finally:
                conn.close()
        deadline = time.monotonic() + 60
        while time.monotonic() < deadline:
            try:
                if get(probes[0]["path"])[0] == 200:
                    break
            except OSError:
                pass
            if server.poll() is not None:
                check(False, f"atelier serve with the Deployment's environment exited: {server.stderr.read()}")
                return
            time.sleep(0.2)
        for p in probes:
            check(p["port"] in ports, f"probe port {p['port']} is not a container port")
            check(get(p["path"])[0] == 200, f"probe {p['path']} does not answer 200")
        if "ATELIER_TOKEN" in secrets:
            check(get("/api/v1/health")[0] == 401, "the token is not in force for the detailed health")
        status, metrics = get("/metrics")
        check(status == 200, f"/metrics answers {status} to a scraper without the token")
        for m in hpa_metrics + adapter_metrics:
            check(re.search(rf"^{m} ", metrics, re.M) is not None, f"/metrics has no {m}")
        print(f"serve with the Deployment's environment: probes {[p['path'] for p in probes]} answer 200; "
              f"/metrics has {sorted(set(hpa_metrics + adapter_metrics))}", flush=True)

        # A burst: the queue full (429s), readiness must still say ready, within the probe's
        # timeout, every time kubelet would ask.
        burst = Burst(port, {"Authorization": "Bearer manifest-test-secret"} if "ATELIER_TOKEN" in secrets else {})
        burst.run()
        answers = []
        while not burst.done():
            start = time.monotonic()
            try:
                status = get(readiness["httpGet"]["path"], timeout=readiness["timeoutSeconds"])[0]
            except OSError as e:
                status = type(e).__name__
            answers.append((status, time.monotonic() - start))
            time.sleep(0.1)
        rejected = sum(1 for s in burst.statuses if s == 429)
        check(rejected > 0, f"the burst never filled the queue (statuses {sorted(map(str, burst.statuses))})")
        bad = [a for a in answers if a[0] != 200]
        check(not bad and answers, f"readiness during a burst with a full queue: {len(bad)} of {len(answers)} "
                                   f"probes did not answer 200 ({bad[:3]})")
        slowest = max((a[1] for a in answers), default=0)
        print(f"a burst of {len(burst.statuses)} renders, {rejected} answered 429 (queue full): readiness "
              f"answered 200 to {len(answers) - len(bad)} of {len(answers)} probes, the slowest in "
              f"{slowest * 1000:.0f} ms (timeoutSeconds {readiness['timeoutSeconds']})", flush=True)
    finally:
        server.kill()
        server.wait()


def check_haproxy_cfg(deployment):
    """haproxy -c as the fleet test runs it; HAProxy's checks against the drain delay."""
    env_lb = dict(os.environ, ATELIER_LB_BIND="127.0.0.1:1", ATELIER_LB_STATS="127.0.0.1:2",
                  ATELIER_LB_SERVICE="atelier-headless.fleet.test", ATELIER_LB_NAMESERVER="127.0.0.1:3")
    lb = subprocess.run(["haproxy", "-c", "-f", HAPROXY_CFG], env=env_lb, capture_output=True, text=True)
    check(lb.returncode == 0, f"haproxy -c (the fleet test's environment): {lb.stdout}{lb.stderr}")
    with open(HAPROXY_CFG) as f:
        cfg = haproxy_settings(f.read())
    drain = int(env_of(containers(deployment)[0][0])["ATELIER_DRAIN_DELAY"])
    # A draining instance answers 503 at once: out after `fall` checks `inter` apart, plus one
    # interval for the phase of the first.
    out_after = (cfg["fall"] + 1) * cfg["inter"]
    check(out_after <= drain, f"HAProxy takes a draining instance out after up to {out_after} s "
                              f"(fall {cfg['fall']} x inter {cfg['inter']} s + one), not within "
                              f"ATELIER_DRAIN_DELAY {drain} s")
    # HAProxy closes half of its idle server connections every pool-purge-delay (5 s): the
    # server must keep an idle one open longer than 4096 of them (its --max-connections) last.
    keep_alive = int(env_of(containers(deployment)[0][0]).get("ATELIER_KEEP_ALIVE") or 5)
    check(keep_alive >= 5 * 12, f"ATELIER_KEEP_ALIVE {keep_alive} s: the server may close an idle connection "
                                "as HAProxy reuses it (want >= 12 x pool-purge-delay 5 s)")
    check(cfg["hard_stop_after"] >= cfg["timeout_server"],
          f"hard-stop-after {cfg['hard_stop_after']} s cuts requests that timeout server allows ({cfg['timeout_server']} s)")
    for directive in ("option httplog", "option forwardfor", "http-request capture req.fhdr(x-request-id)"):
        check(re.search(rf"^\s+{re.escape(directive)}", cfg["frontend"] + cfg["defaults"], re.M),
              f"haproxy.cfg: the public frontend has no `{directive}` (nor its defaults)")
    return cfg


def check_build(build, objects, cfg, service_objects):
    """The rendered objects of one build."""
    pods = {}  # (kind, name) -> (template, containers)
    for o in objects:
        if o["kind"] in ("Deployment", "Job"):
            cs, template = containers(o)
            pods[(o["kind"], o["metadata"]["name"])] = (template, cs)

    for (kind, name), (template, cs) in pods.items():
        spec = template["spec"]
        where = f"{build}: {kind} {name}"
        check(spec.get("automountServiceAccountToken") is False, f"{where}: the service-account token is mounted")
        empty_dirs = [v for v in spec.get("volumes", []) if "emptyDir" in v]
        for v in empty_dirs:
            check("sizeLimit" in v["emptyDir"], f"{where}: emptyDir {v['name']} has no sizeLimit")
        for c in cs:
            res = c.get("resources", {})
            req = res.get("requests", {}).get("ephemeral-storage")
            lim = res.get("limits", {}).get("ephemeral-storage")
            if check(req and lim, f"{where}: container {c['name']} has no ephemeral-storage request and limit"):
                check(quantity(req) <= quantity(lim), f"{where}: ephemeral-storage request {req} above its limit {lim}")
                dirs = sum(quantity(v["emptyDir"].get("sizeLimit", "0")) for v in empty_dirs)
                check(quantity(lim) > dirs, f"{where}: ephemeral-storage limit {lim} leaves nothing beside "
                                            f"the emptyDirs' {dirs} bytes (logs, writable layer)")
            image = c.get("image", "")
            check(DIGEST.match(image) is not None, f"{where}: image {image!r} is not pinned by digest")
        for v in spec.get("volumes", []):
            claim = v.get("persistentVolumeClaim", {}).get("claimName")
            if claim:
                check(find(objects + service_objects, "PersistentVolumeClaim", claim),
                      f"{where}: claim {claim} is not shipped")

    modes = {"atelier-models": ["ReadOnlyMany"], "atelier-data": ["ReadWriteMany"], "atelier-thumbnails": ["ReadWriteMany"]}
    for pvc in find(objects, "PersistentVolumeClaim"):
        want = modes.get(pvc["metadata"]["name"])
        check(want and pvc["spec"]["accessModes"] == want,
              f"{build}: PVC {pvc['metadata']['name']} access modes {pvc['spec']['accessModes']}, want {want}")

    for job in find(objects, "Job"):
        spec = job["spec"]
        where = f"{build}: Job {job['metadata']['name']}"
        check(spec.get("activeDeadlineSeconds", 0) > 0, f"{where}: no activeDeadlineSeconds")
        check(spec.get("ttlSecondsAfterFinished", 0) > 0, f"{where}: no ttlSecondsAfterFinished")
        check(spec.get("completionMode") == "Indexed", f"{where}: not an Indexed Job")
        [c] = containers(job)[0]
        args = c["args"]
        shard_count = args[args.index("--shard-count") + 1] if "--shard-count" in args else None
        count = env_of(c).get(shard_count[2:-1]) if shard_count and shard_count.startswith("$(") else shard_count
        check(spec["completions"] == spec.get("parallelism") and str(spec["completions"]) == count,
              f"{where}: completions {spec['completions']}, parallelism {spec.get('parallelism')}, "
              f"--shard-count {shard_count} = {count}: not one value")
        check("--shard-index" in args and args[args.index("--shard-index") + 1] == "$(JOB_COMPLETION_INDEX)",
              f"{where}: --shard-index is not the completion index")

    server = next(((t, cs) for (k, n), (t, cs) in pods.items() if k == "Deployment" and n == "atelier"), None)
    balancer = next(((t, cs) for (k, n), (t, cs) in pods.items() if k == "Deployment" and n == "atelier-balancer"), None)
    if build == "batch":
        return
    if not check(server and balancer, f"{build}: the server and balancer Deployments are not both there"):
        return
    s_labels, b_labels = server[0]["metadata"]["labels"], balancer[0]["metadata"]["labels"]
    s_container = next(c for c in server[1] if is_atelier(c))
    s_ports = {p["name"]: p["containerPort"] for p in s_container["ports"]}
    [b_container] = balancer[1]
    b_ports = {p["name"]: p["containerPort"] for p in b_container["ports"]}

    # Readiness that a burst cannot fail (the server answers a full queue with 429s, not unready).
    r = s_container["readinessProbe"]
    check(r.get("failureThreshold", 3) >= 3 and r.get("timeoutSeconds", 1) >= 2 and
          r.get("failureThreshold", 3) * r.get("periodSeconds", 10) >= 10,
          f"{build}: readiness probe {r}: one slow answer or a short burst would take pods out "
          "(want failureThreshold >= 3, timeoutSeconds >= 2, at least 10 s of failures)")

    # Spread and anti-affinity across nodes, with selectors that match the pods.
    for what, (template, _), labels in (("server", server, s_labels), ("balancer", balancer, b_labels)):
        spec = template["spec"]
        terms = spec.get("affinity", {}).get("podAntiAffinity", {})
        terms = [t.get("podAffinityTerm", t) for t in terms.get("preferredDuringSchedulingIgnoredDuringExecution", []) +
                 terms.get("requiredDuringSchedulingIgnoredDuringExecution", [])]
        check(any(t["topologyKey"] == "kubernetes.io/hostname" and selects(t["labelSelector"], labels) for t in terms),
              f"{build}: the {what} pods have no podAntiAffinity across nodes that selects them")
        if what == "server":
            spread = spec.get("topologySpreadConstraints", [])
            check(any(t["topologyKey"] == "kubernetes.io/hostname" and selects(t["labelSelector"], labels) for t in spread),
                  f"{build}: the server pods have no topologySpreadConstraints across nodes that selects them")

    # The balancer: its config is the tested file, its DNS name the headless Service's.
    cms = [o for o in find(objects, "ConfigMap") if "haproxy.cfg" in o.get("data", {})]
    mount = next((m for m in b_container.get("volumeMounts", [])), None)
    config_volume = next((v for v in balancer[0]["spec"]["volumes"] if mount and v["name"] == mount["name"]), {})
    cm = next((c for c in cms if c["metadata"]["name"] == config_volume.get("configMap", {}).get("name")), None)
    with open(HAPROXY_CFG) as f:
        tested = f.read()
    if check(cm, f"{build}: the balancer mounts no ConfigMap with haproxy.cfg"):
        check(cm["data"]["haproxy.cfg"] == tested,
              f"{build}: the balancer's haproxy.cfg differs from deploy/haproxy/haproxy.cfg (the file the fleet test runs)")
        command = b_container.get("command", [])
        cfg_path = command[command.index("-f") + 1] if "-f" in command else ""
        check(cfg_path == os.path.join(mount["mountPath"], "haproxy.cfg"),
              f"{build}: haproxy -f {cfg_path!r} is not the mounted ConfigMap")
        b_env = env_of(b_container)
        values = {"POD_NAMESPACE": "default"}
        for k, v in b_env.items():
            if v is not None:
                values[k] = re.sub(r"\$\((\w+)\)", lambda m: values.get(m.group(1), m.group(0)), v)
        check(cfg["env"] - set(values) == {"ATELIER_LB_NAMESERVER"},
              f"{build}: haproxy.cfg reads {sorted(cfg['env'] - set(values))}, the balancer sets "
              f"{sorted(k for k in values if k.startswith('ATELIER_'))}")
        shipped = os.path.join(OUT, f"{build.replace('/', '-')}-haproxy.cfg")
        with open(shipped, "w") as f:
            f.write(cm["data"]["haproxy.cfg"])
        env_lb = {k: v for k, v in os.environ.items() if not k.startswith("ATELIER_")}
        env_lb.update({k: v for k, v in values.items() if k.startswith("ATELIER_")})
        lb = subprocess.run(["haproxy", "-c", "-f", shipped], env=env_lb, capture_output=True, text=True)
        check(lb.returncode == 0, f"{build}: haproxy -c of the ConfigMap's haproxy.cfg with the balancer's "
                                  f"environment: {lb.stdout}{lb.stderr}")
        for var, port_name in (("ATELIER_LB_BIND", "http"), ("ATELIER_LB_STATS", "stats")):
            check(values.get(var, "").rpartition(":")[2] == str(b_ports.get(port_name)),
                  f"{build}: {var}={values.get(var)} is not the balancer's {port_name} port {b_ports.get(port_name)}")
        for count, srv_port, var in sorted(set(cfg["templates"])):
            name = values.get(var, "")
            headless = [o for o in find(objects, "Service")
                        if name == f"{o['metadata']['name']}.default.svc.cluster.local"]
            if check(headless, f"{build}: {var}={name} is no Service's name in the namespace"):
                spec = headless[0]["spec"]
                check(spec.get("clusterIP") == "None", f"{build}: {var} names a Service that is not headless")
                check(selects(spec["selector"], s_labels), f"{build}: the headless Service misses the server pods")
                check(any(p.get("name") == srv_port and p.get("protocol", "TCP") == "TCP" and
                          (p.get("targetPort") in s_ports or p.get("targetPort") in s_ports.values())
                          for p in spec["ports"]),
                      f"{build}: the headless Service has no TCP port named {srv_port} (the SRV name _{srv_port}._tcp) "
                      "to the server's port")
            hpa = find(objects, "HorizontalPodAutoscaler", "atelier")
            surge = int(find(objects, "Deployment", "atelier")[0]["spec"]["strategy"]["rollingUpdate"]["maxSurge"])
            if hpa:
                most = hpa[0]["spec"]["maxReplicas"] + surge
                check(int(count) >= most, f"{build}: server-template has {count} slots, the HPA and surge can make {most} pods")
        probe_paths = {b_container[p]["httpGet"]["path"] for p in ("readinessProbe", "livenessProbe") if p in b_container}
        check(probe_paths == {cfg["monitor_uri"]}, f"{build}: the balancer's probes {probe_paths} are not monitor-uri {cfg['monitor_uri']}")
        stop = b_container["lifecycle"]["preStop"]["exec"]["command"]
        sleep = re.search(r"sleep (\d+)", " ".join(stop))
        grace = balancer[0]["spec"].get("terminationGracePeriodSeconds", 30)
        check("kill -USR1 1" in " ".join(stop) and sleep and grace > int(sleep.group(1)) + cfg["hard_stop_after"],
              f"{build}: the balancer's preStop {stop} and grace {grace} s do not let a soft stop "
              f"(hard-stop-after {cfg['hard_stop_after']} s) finish")

    public = find(objects, "Service", "atelier")
    check(public and selects(public[0]["spec"]["selector"], b_labels) and
          all(p["targetPort"] in b_ports for p in public[0]["spec"]["ports"]),
          f"{build}: the Service atelier does not lead to the balancer's port")
    for pdb in find(objects, "PodDisruptionBudget"):
        check(selects(pdb["spec"]["selector"], s_labels) or selects(pdb["spec"]["selector"], b_labels),
              f"{build}: PDB {pdb['metadata']['name']} selects no pods of ours")

    # Network policies: the server pods only from the balancer and the scraper, nothing out.
    ours = (s_labels, b_labels)
    policies = find(objects, "NetworkPolicy")
    server_policy = [p for p in policies if selects(p["spec"]["podSelector"], s_labels)]
    if check(len(server_policy) == 1, f"{build}: {len(server_policy)} NetworkPolicies select the server pods"):
        spec = server_policy[0]["spec"]
        check(sorted(spec.get("policyTypes", [])) == ["Egress", "Ingress"] and spec.get("egress", None) == [],
              f"{build}: the server pods' policy does not deny all egress")
        peers = [peer for rule in spec.get("ingress", []) for peer in rule.get("from", [])]
        check(all(rule.get("from") for rule in spec.get("ingress", [])),
              f"{build}: the server pods' policy has an ingress rule from anywhere")
        from_balancer = [p for p in peers if "namespaceSelector" not in p and selects(p.get("podSelector"), b_labels)]
        scrapers = [p for p in peers if "namespaceSelector" in p]
        check(from_balancer and len(from_balancer) + len(scrapers) == len(peers),
              f"{build}: the server pods take connections from {peers}, not the balancer and the scraper only")
        ports = [p["port"] for rule in spec.get("ingress", []) for p in rule.get("ports", [])]
        check(ports and all(p in s_ports or p in s_ports.values() for p in ports),
              f"{build}: the server pods' policy opens {ports}, not only the server's port")
    for policy in policies:
        for direction, key in (("ingress", "from"), ("egress", "to")):
            for rule in policy["spec"].get(direction, []):
                for peer in rule.get(key, []):
                    # Another namespace's pods (Prometheus, kube-dns) never carry our labels: a
                    # transformer that wrote them into these selectors would match nothing.
                    if "namespaceSelector" in peer:
                        check(not any(selects(peer.get("podSelector"), l) for l in ours) and
                              peer.get("podSelector", {}).get("matchLabels", {}).get("app.kubernetes.io/name") != "atelier",
                              f"{build}: NetworkPolicy {policy['metadata']['name']} selects other namespaces' pods "
                              f"by our labels: {peer}")
    balancer_policy = [p for p in policies if selects(p["spec"]["podSelector"], b_labels)]
    if check(len(balancer_policy) == 1, f"{build}: {len(balancer_policy)} NetworkPolicies select the balancer pods"):
        egress = balancer_policy[0]["spec"].get("egress", [])
        to_server = [r for r in egress if any(selects(p.get("podSelector"), s_labels) for p in r.get("to", []))]
        check(to_server and all(p["port"] in s_ports.values() or p["port"] in s_ports for r in to_server for p in r["ports"]),
              f"{build}: the balancer may not reach the server's port")
        dns = [r for r in egress if any(p.get("podSelector", {}).get("matchLabels") == {"k8s-app": "kube-dns"}
                                        for p in r.get("to", []))]
        check(dns and {(p["port"], p.get("protocol", "TCP")) for r in dns for p in r["ports"]} >= {(53, "UDP"), (53, "TCP")},
              f"{build}: the balancer may not ask the cluster DNS (kube-dns, 53 UDP and TCP)")

    # PodMonitors beside the annotations, on ports and paths that exist.
    monitors = find(objects, "PodMonitor")
    for what, labels, ports, template in (("server", s_labels, s_ports, server[0]), ("balancer", b_labels, b_ports, balancer[0])):
        mine = [m for m in monitors if selects(m["spec"]["selector"], labels)]
        annotations = template["metadata"].get("annotations", {})
        if check(mine, f"{build}: no PodMonitor selects the {what} pods"):
            for e in mine[0]["spec"]["podMetricsEndpoints"]:
                check(e["port"] in ports and e.get("path") == annotations.get("prometheus.io/path") and
                      str(ports[e["port"]]) == annotations.get("prometheus.io/port"),
                      f"{build}: the {what} PodMonitor scrapes {e}, the annotations say {annotations}")


def quantity(text):
    m = re.fullmatch(r"(\d+)(Ki|Mi|Gi|Ti|k|M|G|T)?", str(text))
    if not m:
        return float("inf")
    return int(m.group(1)) * {None: 1, "k": 10**3, "M": 10**6, "G": 10**9, "T": 10**12,
                              "Ki": 2**10, "Mi": 2**20, "Gi": 2**30, "Ti": 2**40}[m.group(2)]


def check_schemas(rendered):
    """Every rendered object against the API's schemas; broken copies must be rejected."""
    script = os.path.join(SOURCE, "tests/browser/k8s_schema_valid.mjs")
    modules = os.path.join(SOURCE, "tests/browser/node_modules/kubernetes-models")
    node = shutil.which("node")
    if not check(node and os.path.isdir(modules), "the schema check needs node and tests/browser's npm packages "
                                                  "(make browser-deps, which make test runs)"):
        return

    def validate(name, objects):
        path = os.path.join(OUT, f"schema-{name}.json")
        with open(path, "w") as f:
            json.dump(objects, f)
        r = subprocess.run([node, script, path], capture_output=True, text=True)
        return r.returncode, r.stdout + r.stderr

    objects = [{"source": build, "object": o} for build, objs in rendered.items() for o in objs]
    code, out = validate("rendered", objects)
    check(code == 0, f"schema check of the rendered objects:\n{out}")
    print(f"schema check: {out.strip().splitlines()[-1]} ({', '.join(sorted({o['object']['kind'] for o in objects}))})", flush=True)

    # The check itself must reject what the API server would: broken copies of objects it
    # has just passed.
    passed = set(re.findall(r"^(.*): valid ", out, re.M))

    def good(kind):
        return next((o["object"] for o in objects if o["object"]["kind"] == kind and
                     f"{o['source']}: {kind}/{o['object']['metadata']['name']}" in passed), None)
    deployment, monitor = good("Deployment"), good("PodMonitor")
    if not check(deployment, "the schema check passed no Deployment to break"):
        return
    broken = []
    d = copy.deepcopy(deployment)
    d["spec"]["template"]["spec"]["containers"][0]["imagee"] = d["spec"]["template"]["spec"]["containers"][0].pop("image")
    broken.append((d, ".spec.template.spec.containers[0].imagee: no such field"))
    d = copy.deepcopy(deployment)
    d["spec"]["replicas"] = "3"
    broken.append((d, "/spec/replicas must be integer"))
    if monitor:
        d = copy.deepcopy(monitor)
        d["spec"]["podMetricsEndpoints"][0]["intervall"] = "15s"
        broken.append((d, ".spec.podMetricsEndpoints[0].intervall: no such field"))
    for obj, expected in broken:
        code, out = validate("broken", [{"source": "a broken copy", "object": obj}])
        check(code == 1 and expected in out, f"the schema check accepted a broken copy (want `{expected}`):\n{out}")
    print(f"schema check: {len(broken)} broken copies rejected ({'; '.join(e for _, e in broken)})", flush=True)


def main():
    os.makedirs(OUT, exist_ok=True)
    docs = {}
    for path in sorted(glob.glob(os.path.join(K8S, "**", "*.yaml"), recursive=True)):
        try:
            with open(path) as f:
                docs[os.path.relpath(path, K8S)] = [d for d in yaml.safe_load_all(f) if d]
        except yaml.YAMLError as e:
            check(False, f"{path} does not parse: {e}")
    print(f"parsed {len(docs)} manifests under deploy/k8s", flush=True)

    deployment = check_static(docs, env_names_read())
    hpa = docs["base/hpa.yaml"][0]
    hpa_metrics = [m["pods"]["metric"]["name"] for m in hpa["spec"]["metrics"] if m["type"] == "Pods"]
    with open(os.path.join(K8S, "prometheus-adapter/rules.yaml")) as f:
        rules = yaml.safe_load(f)["rules"]
    adapter_metrics = [re.match(r"\s*([a-z_]+)", r["seriesQuery"].strip("'")).group(1) for r in rules]
    check_server(deployment, hpa_metrics, adapter_metrics)
    cfg = check_haproxy_cfg(deployment)

    kubectl = shutil.which("kubectl")
    if kubectl:
        rendered = {build: kustomize(kubectl, build) for build in BUILDS}
        for build, objects in rendered.items():
            check_build(build, objects, cfg, rendered["overlays/cpu"])
            print(f"kubectl kustomize {build}: {', '.join(sorted(o['kind'] for o in objects))}", flush=True)
        placeholders = sorted({c["image"] for objs in rendered.values() for o in objs if o["kind"] in ("Deployment", "Job")
                               for c in containers(o)[0] if c.get("image", "").endswith("@sha256:" + "0" * 64)})
        if placeholders:
            print(f"note: images still at the placeholder digest (set at release): {', '.join(placeholders)}", flush=True)
        check_schemas(rendered)
    else:
        print("kubectl kustomize and the rendered-object checks: skipped, kubectl is not installed here", flush=True)

    if failures:
        print(f"deploy: {len(failures)} checks failed", flush=True)
        sys.exit(1)
    print("deploy: every check passed", flush=True)


if __name__ == "__main__":
    main()
