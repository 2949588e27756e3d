#!/usr/bin/env python3
"""Offline checks of deploy/ and docker/ (no cluster, no container engine here):

- every manifest under deploy/k8s parses, and every overlay builds with `kubectl kustomize`
  where kubectl is installed (said so when it is not);
- every flag in a container's args is a flag of that `atelier` subcommand (its --help), and
  every ATELIER_* variable a manifest or the Dockerfile sets is one the binary reads;
- a real `atelier serve` started with the Deployment's environment answers every probe path
  on the named port, and its /metrics has the HPA's and the Prometheus adapter's metric;
- the termination arithmetic holds: preStop sleep = ATELIER_DRAIN_DELAY, grace period longer
  than preStop + drain + ATELIER_GRACE, ATELIER_GRACE covering ATELIER_TIMEOUT_MS; the
  Service's and PDB's selectors match the pod template; HAProxy accepts its configuration.

  manifests_test.py ATELIER_BINARY SOURCE_DIR
"""
import glob
import http.client
import os
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time

import yaml

BINARY, SOURCE = sys.argv[1], sys.argv[2]
failures = []


def check(ok, message):
    if not ok:
        failures.append(message)
        print(f"FAIL: {message}", flush=True)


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


def containers(doc):
    spec = doc.get("spec", {})
    template = spec.get("template", spec.get("jobTemplate", {}).get("spec", {}).get("template", {}))
    return template.get("spec", {}).get("containers", []), template


def env_of(container):
    return {e["name"]: e.get("value") for e in container.get("env", [])}


def main():
    k8s = os.path.join(SOURCE, "deploy/k8s")
    docs = {}
    for path in sorted(glob.glob(os.path.join(k8s, "**", "*.yaml"), recursive=True)):
        try:
            with open(path) as f:
                docs[os.path.relpath(path, k8s)] = [d for d in yaml.safe_load_all(f) if d]
        except yaml.YAMLError as e:
            check(False, f"{path} does not parse: {e}")
    print(f"parsed {len(docs)} manifests under deploy/k8s", flush=True)

    known_env = env_names_read()
    helps = {}
    deployment = None
    for name, items in docs.items():
        for doc in items:
            if not isinstance(doc, dict) or doc.get("kind") not in ("Deployment", "Job"):
                continue
            if doc["kind"] == "Deployment" and name.startswith("base/"):
                deployment = doc
            for c in containers(doc)[0]:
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
    check(deployment is not None, "no Deployment in deploy/k8s/base")

    with open(os.path.join(SOURCE, "docker/Dockerfile")) as f:
        dockerfile = f.read()
    for var in re.findall(r"\b(ATELIER_[A-Z_]+)=", dockerfile):
        check(var in known_env, f"docker/Dockerfile: {var} is not read by atelier")
    exposed = re.search(r"^EXPOSE (\d+)", dockerfile, re.M)
    port_env = re.search(r"ATELIER_PORT=(\d+)", dockerfile)
    check(exposed and port_env and exposed.group(1) == port_env.group(1),
          "docker/Dockerfile: EXPOSE is not ATELIER_PORT")

    # The Deployment's arithmetic and selectors.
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
    labels = template["metadata"]["labels"]
    for name in ("base/service.yaml", "base/pdb.yaml"):
        doc = docs[name][0]
        sel = doc["spec"]["selector"]
        sel = sel.get("matchLabels", sel)
        check(all(labels.get(k) == v for k, v in sel.items()), f"{name}: selector {sel} misses the pods")
    svc = docs["base/service.yaml"][0]
    check(all(p["targetPort"] in ports for p in svc["spec"]["ports"]), "Service targetPort is no container port")

    # A real server with the Deployment's environment: every probe answers, the metrics exist.
    probes = [c[p]["httpGet"] for p in ("startupProbe", "readinessProbe", "livenessProbe")]
    hpa = docs["base/hpa.yaml"][0]
    hpa_metrics = [m["pods"]["metric"]["name"] for m in hpa["spec"]["metrics"] if m["type"] == "Pods"]
    with open(os.path.join(k8s, "prometheus-adapter/rules.yaml")) as f:
        rules = yaml.safe_load(f)["rules"]
    adapter_metrics = [re.match(r"\s*([a-z_]+)", r["seriesQuery"].strip("'")).group(1) for r in rules]
    work = tempfile.mkdtemp()
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    run_env = {k: v for k, v in env.items() if v is not None}
    # A Secret the Deployment reads (the token) is given a value: the probes must still answer
    # without one, as kubelet sends none.
    secrets = [e["name"] for e in c.get("env", []) if "secretKeyRef" in e.get("valueFrom", {})]
    for name in secrets:
        run_env[name] = "manifest-test-secret"
    run_env.update(ATELIER_HOST="127.0.0.1", ATELIER_PORT=str(port), ATELIER_MODELS=os.path.join(SOURCE, "samples"),
                   ATELIER_DATA_DIR=os.path.join(work, "data"), ATELIER_INSTANCE="manifest-test",
                   XDG_CACHE_HOME=os.path.join(work, "cache"), ATELIER_QUIET="true")
    server = subprocess.Popen([BINARY] + c["args"], env=dict(os.environ, **run_env),
                              stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    try:
        def get(path):
            conn = http.client.HTTPConnection("127.0.0.1", port, timeout=10)
            try:
                conn.request("GET", path)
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
                break
            time.sleep(0.2)
        if server.poll() is None:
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
    finally:
        server.kill()
        server.wait()
        shutil.rmtree(work, ignore_errors=True)

    env_lb = dict(os.environ, ATELIER_LB_BIND="127.0.0.1:1", ATELIER_LB_STATS="127.0.0.1:2",
                  ATELIER_1="127.0.0.1:3", ATELIER_2="127.0.0.1:4", ATELIER_3="127.0.0.1:5")
    lb = subprocess.run(["haproxy", "-c", "-f", os.path.join(SOURCE, "deploy/haproxy/haproxy.cfg")],
                        env=env_lb, capture_output=True, text=True)
    check(lb.returncode == 0, f"haproxy -c: {lb.stdout}{lb.stderr}")

    kubectl = shutil.which("kubectl")
    if kubectl:
        for overlay in ("overlays/cpu", "overlays/gpu", "batch"):
            r = subprocess.run([kubectl, "kustomize", os.path.join(k8s, overlay)], capture_output=True, text=True)
            check(r.returncode == 0, f"kubectl kustomize {overlay}: {r.stderr.strip()}")
            if r.returncode == 0:
                kinds = sorted(d["kind"] for d in yaml.safe_load_all(r.stdout) if d)
                print(f"kubectl kustomize {overlay}: {', '.join(kinds)}", flush=True)
    else:
        print("kubectl kustomize: skipped, kubectl is not installed here", flush=True)

    if failures:
        sys.exit(1)
    print("deploy: every check passed", flush=True)


if __name__ == "__main__":
    main()
