#!/usr/bin/env python3
"""The Python client (clients/python) against docs/openapi.json and a real `atelier serve`:

  1. coverage: the client's OPERATIONS table and docs/openapi.json name the same operations,
     query parameters, body properties and media types (both ways), and the client's typed
     documents (ModelList, ...) the same properties as the spec's schemas;
  2. every client method against a server with uploads on (renders as PNG, WebP and JPEG, GET
     and POST giving the same image, 304 revalidation, sheets, turntables, uploads multipart and
     raw then rendered, errors with their status, code and field) and one with --token;
  3. every exchange on the way is checked against the spec: the request's parameters and JSON
     body against what the operation declares, the answer's status, media type and JSON body
     against the response the spec declares for it. Objects are read strictly: a property the
     server sends that the schema does not list is a mismatch (the spec must tell all).

  client_test.py ATELIER_BINARY SOURCE_DIR OUT_DIR
Imports the client from SOURCE_DIR/clients/python/src (no pip); writes only under OUT_DIR.
Exits non-zero with a one-line reason on the first check that fails.
"""
import json
import os
import re
import shutil
import subprocess
import sys
import threading
import time
import traceback

BINARY, SOURCE, OUT = sys.argv[1], sys.argv[2], sys.argv[3]
sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.join(SOURCE, "clients/python/src"))
import atelier_client  # noqa: E402
from atelier_client import OPERATIONS, Atelier, AtelierError  # noqa: E402

TOKEN = "s3cret-token"
# docs/openapi.json's info.description: any route may also answer these, as the Error schema.
ANY_ROUTE = {"400", "401", "404", "405", "408", "413", "431", "503"}
PNG, JPEG = b"\x89PNG\r\n\x1a\n", b"\xff\xd8\xff"


class Failure(Exception):
    """A failed check: main prints it as the one line and exits 1 (also from a thread)."""


def fail(message):
    raise Failure(message)


def check(condition, message):
    if not condition:
        fail(message)


# --- a JSON Schema subset (OpenAPI 3.0's), enough for docs/openapi.json ----------------------
ANNOTATIONS = {"description", "default", "title", "example", "format", "readOnly", "writeOnly"}


class Schemas:
    """Validates values against docs/openapi.json's schemas. strict: an object's properties are
    closed unless it says additionalProperties (what the server sends must all be documented).
    A keyword it does not know is an error, so nothing is skipped silently."""

    def __init__(self, spec, strict=True):
        self.spec, self.strict = spec, strict

    def resolve(self, schema):
        while "$ref" in schema:
            node = self.spec
            for part in schema["$ref"].lstrip("#/").split("/"):
                node = node[part]
            schema = node
        return schema

    def errors(self, value, schema, at="$"):
        schema = self.resolve(schema)
        unknown = set(schema) - ANNOTATIONS - {
            "type", "properties", "required", "additionalProperties", "items", "enum", "oneOf",
            "anyOf", "allOf", "nullable", "minimum", "maximum", "exclusiveMinimum",
            "exclusiveMaximum", "minItems", "maxItems", "minLength", "maxLength"}
        if unknown:
            return [f"{at}: the test's validator does not know {sorted(unknown)}"]
        if value is None and schema.get("nullable"):
            return []
        for key in ("allOf", "anyOf", "oneOf"):
            if key in schema:
                results = [self.errors(value, s, at) for s in schema[key]]
                passed = sum(1 for r in results if not r)
                if key == "allOf" and passed < len(results):
                    return [e for r in results for e in r]
                if (key == "anyOf" and passed == 0) or (key == "oneOf" and passed != 1):
                    return [f"{at}: matches {passed} of {key} " + " | ".join(r[0] for r in results if r)]
        out = []
        kind = schema.get("type")
        if kind and not self.is_type(value, kind):
            return [f"{at}: expected {kind}, got {type(value).__name__} {json.dumps(value)[:60]}"]
        if "enum" in schema and value not in schema["enum"]:
            out.append(f"{at}: {json.dumps(value)} is not one of {schema['enum']}")
        if isinstance(value, (int, float)) and not isinstance(value, bool):
            lo, hi = schema.get("minimum"), schema.get("maximum")
            if lo is not None and (value < lo or (schema.get("exclusiveMinimum") and value == lo)):
                out.append(f"{at}: {value} is below the minimum {lo}")
            if hi is not None and (value > hi or (schema.get("exclusiveMaximum") and value == hi)):
                out.append(f"{at}: {value} is above the maximum {hi}")
        if isinstance(value, str):
            if len(value) < schema.get("minLength", 0) or len(value) > schema.get("maxLength", 1e18):
                out.append(f"{at}: length {len(value)} outside the schema's")
        if isinstance(value, list):
            if len(value) < schema.get("minItems", 0) or len(value) > schema.get("maxItems", 1e18):
                out.append(f"{at}: {len(value)} items, outside the schema's minItems/maxItems")
            if "items" in schema:
                for i, item in enumerate(value):
                    out += self.errors(item, schema["items"], f"{at}[{i}]")
        if isinstance(value, dict):
            props = schema.get("properties", {})
            for name in schema.get("required", []):
                if name not in value:
                    out.append(f"{at}: missing required property '{name}'")
            extra = schema.get("additionalProperties", not (self.strict and "properties" in schema))
            for name, item in value.items():
                if name in props:
                    out += self.errors(item, props[name], f"{at}.{name}")
                elif extra is False:
                    out.append(f"{at}: property '{name}' is not in the schema")
                elif isinstance(extra, dict):
                    out += self.errors(item, extra, f"{at}.{name}")
        return out

    @staticmethod
    def is_type(value, kind):
        if kind == "integer":  # 3.0 is an integer too (as for ajv)
            return (isinstance(value, int) or (isinstance(value, float) and value.is_integer())) \
                and not isinstance(value, bool)
        return {"object": isinstance(value, dict), "array": isinstance(value, list),
                "string": isinstance(value, str), "boolean": isinstance(value, bool),
                "number": isinstance(value, (int, float)) and not isinstance(value, bool)}[kind]


# --- 1. the client's table against the spec, both ways --------------------------------------
def body_names(schemas, schema, prefix=""):
    """A body schema's property names, sub-objects' dotted (camera.azimuth); free-form objects
    (params) by their own name."""
    schema = schemas.resolve(schema)
    names = set()
    for name, sub in schema.get("properties", {}).items():
        sub = schemas.resolve(sub)
        if sub.get("type") == "object" and sub.get("properties"):
            names |= body_names(schemas, sub, f"{prefix}{name}.")
        else:
            names.add(prefix + name)
    return names


ONLY_CLIENT = "sent by the client but not in the spec"
ONLY_SPEC = "in the spec but the client cannot send it"


def check_coverage(spec):
    schemas = Schemas(spec)
    documented = {(m.upper(), p): op for p, item in spec["paths"].items() for m, op in item.items()}
    table = {(op.method, op.path): op for op in OPERATIONS}
    check(len(table) == len(OPERATIONS), "the client's table names an operation twice")
    for key in documented.keys() - table.keys():
        fail(f"coverage: {key[0]} {key[1]} is in docs/openapi.json but no client method sends it")
    for key in table.keys() - documented.keys():
        fail(f"coverage: the client sends {key[0]} {key[1]}, which docs/openapi.json does not have")
    for key, op in table.items():
        route = f"{op.method} {op.path}"
        check(callable(getattr(Atelier, op.name, None)), f"coverage: {route}: no method Atelier.{op.name}")
        declared = documented[key]
        query = {p["name"] for p in declared.get("parameters", []) if p["in"] == "query"}
        for name in set(op.query) ^ query:
            side = ONLY_CLIENT if name in op.query else ONLY_SPEC
            fail(f"coverage: {route}: query parameter '{name}' is {side}")
        path = {p["name"] for p in declared.get("parameters", []) if p["in"] == "path"}
        check(path == set(re.findall(r"{(\w+)}", op.path)), f"coverage: {route}: path parameters {path}")
        content = declared.get("requestBody", {}).get("content", {})
        for media in set(op.content) ^ set(content):
            fail(f"coverage: {route}: request media type {media} is in only one of the client and the spec")
        spec_body = set()
        for media in content.values():
            spec_body |= body_names(schemas, media.get("schema", {}))
        for name in set(op.body) ^ spec_body:
            side = ONLY_CLIENT if name in op.body else ONLY_SPEC
            fail(f"coverage: {route}: body property '{name}' is {side}")
    # The client's typed documents name what the spec's schemas name.
    for typed in (atelier_client.ModelSummary, atelier_client.ModelList,
                  atelier_client.ModelDescription, atelier_client.Styles):
        schema = spec["components"]["schemas"].get(typed.__name__)
        check(schema is not None, f"coverage: docs/openapi.json has no schema {typed.__name__}")
        fields = set(typed.__annotations__)
        check(fields == set(schema["properties"]),
              f"coverage: {typed.__name__}: {sorted(fields ^ set(schema['properties']))} "
              "in only one of the client and the spec")
        check(set(typed.__required_keys__) == set(schema.get("required", [])),
              f"coverage: {typed.__name__}: required properties differ from the spec's")
    return len(table)


# --- 3. every exchange against the spec -----------------------------------------------------
class CheckedAtelier(Atelier):
    """The client, each of whose exchanges is checked against docs/openapi.json on the way."""
    seen = set()      # (operation name, HTTP method) exercised
    exchanges = 0
    statuses = set()  # "METHOD path-template status"
    lenient = False   # while a deliberately bad value is sent: only its names must be the spec's

    def __init__(self, spec, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.spec, self.strict = spec, Schemas(spec)
        self.routes = [(re.compile("^" + re.sub(r"{\w+}", "(.+)", p) + "$"), p) for p in spec["paths"]]
        self.routes.sort(key=lambda r: "{" in r[1])  # literal paths before templates

    def _send(self, method, target, body, headers):
        path, _, query = target.partition("?")
        template = next((p for rx, p in self.routes if rx.match(path)), None)
        check(template is not None, f"{method} {path}: no such path in docs/openapi.json")
        op = self.spec["paths"][template].get(method.lower())
        check(op is not None, f"{method} {template}: not in docs/openapi.json")
        route = f"{method} {template}"
        self.check_request(route, op, query, body, headers)
        status, got, data = super()._send(method, target, body, headers)
        self.check_response(route, op, status, got, data)
        name = next(o.name for o in OPERATIONS if (o.method, o.path) == (method, template))
        CheckedAtelier.seen.add((name, method))
        CheckedAtelier.exchanges += 1
        CheckedAtelier.statuses.add(f"{route} {status}")
        return status, got, data

    def check_request(self, route, op, query, body, headers):
        from urllib.parse import parse_qsl
        declared = {p["name"] for p in op.get("parameters", []) if p["in"] == "query"}
        for name, _ in parse_qsl(query, keep_blank_values=True):
            check(("p.NAME" if name.startswith("p.") else name) in declared,
                  f"{route}: the client sent query parameter '{name}', which the spec does not declare")
        if body is None:
            return
        media = headers.get("Content-Type", "").split(";")[0]
        content = op.get("requestBody", {}).get("content", {})
        check(media in content, f"{route}: the client sent a {media} body, which the spec does not declare")
        schema = content[media].get("schema", {})
        if media == "application/json":
            errors = self.strict.errors(json.loads(body), schema)
            if CheckedAtelier.lenient:
                errors = [e for e in errors if "is not in the schema" in e]
            if errors:
                fail(f"{route}: request body against the spec: {errors[0]}")
        elif media == "multipart/form-data":
            for name in set(re.findall(rb'Content-Disposition: form-data; name="([^"]+)"', body)):
                check(name.decode() in self.strict.resolve(schema).get("properties", {}),
                      f"{route}: multipart field '{name.decode()}' is not in the spec")

    def check_response(self, route, op, status, headers, data):
        where = f"{route} answered {status}"
        declared = op["responses"].get(str(status))
        if declared is None and str(status) in ANY_ROUTE:
            declared = self.spec["components"]["responses"]["Error"]
        check(declared is not None, f"{where}, a status docs/openapi.json does not declare for it")
        declared = self.strict.resolve(declared)
        content = declared.get("content", {})
        media = headers.get("content-type", "").split(";")[0].strip()
        if not data:
            check(status == 304 or not content, f"{where} with no body; the spec declares {list(content)}")
            return
        check(media in content,
              f"{where} with {media or 'no content type'}; the spec declares {list(content) or 'no body'}")
        schema = content[media].get("schema")
        if media == "application/json":
            try:
                doc = json.loads(data)
            except ValueError as e:
                fail(f"{where}: not JSON: {e}")
            check(schema is not None, f"{where}: the spec declares JSON without a schema")
            errors = self.strict.errors(doc, schema)
            if errors:
                fail(f"{where}: the body does not match the spec: {errors[0]}")
        if status >= 400:  # every error: no-store, no ETag (info.description)
            check(headers.get("cache-control") == "no-store" and "etag" not in headers,
                  f"{where}: an error with Cache-Control {headers.get('cache-control')!r}, "
                  f"ETag {headers.get('etag')!r}")


# --- the servers ----------------------------------------------------------------------------
class Server:
    def __init__(self, name, models, data, *flags):
        self.log = open(os.path.join(OUT, f"{name}.log"), "w")
        args = [BINARY, "serve", "--port", "0", "--models", models, "--data-dir", data,
                "--instance", name, "--workers", "2", "--drain-delay", "0", *flags]
        env = {k: v for k, v in os.environ.items() if not k.startswith("ATELIER_")}  # flags only
        self.proc = subprocess.Popen(args, stdout=subprocess.PIPE, stderr=self.log, text=True, env=env)
        self.name, self.url = name, None

    def wait(self, client_for):
        """Reads the port from the first line, then waits for ready through the client itself
        (a 503 not-ready document on the way is checked against the spec like any answer)."""
        line = self.proc.stdout.readline()
        m = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        check(m is not None, f"{self.name} did not start: {line!r} (see {self.log.name})")
        self.url = f"http://127.0.0.1:{m.group(1)}"
        client = client_for(self.url)
        deadline, states = time.monotonic() + 60, []
        while time.monotonic() < deadline:
            state = client.ready()
            states.append(state.get("reason", "ready"))
            if state["ready"]:
                return states
            time.sleep(0.05)
        fail(f"{self.name} not ready after 60 s: {states[-1]}")

    def stop(self):
        """SIGTERM; what went wrong in stopping, or None."""
        if self.proc.poll() is not None:
            return f"{self.name} had exited {self.proc.returncode} (see {self.log.name})"
        self.proc.terminate()
        try:
            code = self.proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            return f"{self.name} did not exit within 20 s of SIGTERM"
        self.log.close()
        return None if code == 0 else f"{self.name} exited {code} after SIGTERM (see {self.log.name})"


def expect_error(what, call, status, code=None, field=None):
    CheckedAtelier.lenient = True
    try:
        call()
    except AtelierError as e:
        check(e.status == status and (code is None or e.code == code) and (field is None or e.field == field),
              f"{what}: got {e.status} {e.code} field {e.field}, expected {status} {code} field {field}")
        check(bool(e.message), f"{what}: the error has no message")
        return e
    finally:
        CheckedAtelier.lenient = False
    fail(f"{what}: no error, expected {status} {code}")


def expect_value_error(what, call):
    try:
        call()
    except ValueError:
        return
    fail(f"{what}: the client sent it instead of refusing it")


def png_size(image):
    check(image[:8] == PNG, f"not a PNG: {bytes(image[:8])!r} ({image.content_type})")
    return int.from_bytes(image[16:20], "big"), int.from_bytes(image[20:24], "big")


def is_webp(image):
    return image[:4] == b"RIFF" and image[8:12] == b"WEBP"


def exercise(c, source):
    """Every client method against the server with uploads on."""
    check(c.live()["status"] == "live", "live")
    health = c.health()
    check(health["ready"] and health["limits"]["uploads"], f"health: {health['status']}")
    styles = c.styles()
    names = {s["name"] for s in styles["styles"]}
    check({"phong", "cel", "pbr"} <= names, f"styles: {sorted(names)}")
    listed = {m["id"] for m in c.models()["models"]}
    check({"gear.obj", "knot.obj", "crate.gltf"} <= listed, f"models: {sorted(listed)}")
    described = c.model("gear.obj")
    check(described["triangles"] > 0 and described["format"] == "obj",
          f"model gear.obj: {described['triangles']} triangles, format {described['format']}")
    check(c.model("crate.gltf")["textures"]["found"] == 1, "crate.gltf: its texture not found")
    doc = c.openapi()
    check(doc["openapi"] == c.spec["openapi"] and set(doc["paths"]) == set(c.spec["paths"]),
          "GET /api/v1/openapi.json names other paths than docs/openapi.json")
    check("atelier_http_requests_total" in c.metrics(), "metrics: no request counter")

    # Renders: the three formats, the size asked for, GET and POST the same job, 304.
    png = c.render("gear.obj", style="cel", width=96, height=64)
    check(png_size(png) == (96, 64) and png.content_type == "image/png" and png.etag,
          f"render png: {png_size(png)} {png.content_type} ETag {png.etag}")
    for method in ("GET", "POST"):  # a pass instead of the beauty: 16-bit grey depth
        depth = c.render("knot.obj", width=48, height=32, pass_="depth", method=method)
        check(png_size(depth) == (48, 32) and bytes(depth)[24] == 16 and bytes(depth)[25] == 0,
              f"{method} render pass_=depth: not a 16-bit grey PNG")
    webp = c.render("knot.obj", width=64, height=64, format="webp", method="GET")
    check(is_webp(webp) and webp.content_type == "image/webp", f"render webp: {bytes(webp[:12])!r}")
    jpeg = c.render("knot.obj", width=64, height=64, format="jpeg", quality=80)
    check(jpeg[:3] == JPEG and jpeg.endswith(b"\xff\xd9") and jpeg.content_type == "image/jpeg",
          f"render jpeg: {bytes(jpeg[:4])!r}")
    job = dict(style="cel", width=80, height=60, background="#336699", samples=2, seed=3,
               camera={"azimuth": 45, "elevation": 10, "distance": 1.2, "fov": 40, "ortho": False,
                       "fit": "sphere", "margin": 0.1},
               light={"azimuth": -20, "elevation": 30, "intensity": 1.2, "ambient": 0.2},
               params={"line_width": 3, "bands": [0.3, 0.6, 1.0]})
    posted, got = c.render("gear.obj", **job), c.render("gear.obj", method="GET", **job)
    check(png_size(posted) == (80, 60) and posted.etag == got.etag and bytes(posted) == bytes(got),
          f"the same job by POST and GET: ETags {posted.etag} and {got.etag}")
    for method in ("GET", "POST"):
        again = c.render("gear.obj", method=method, if_none_match=posted.etag, **job)
        check(again.not_modified and len(again) == 0, f"{method} with If-None-Match: {again.status}")
    for camera in ({"view": "iso"}, {"orbit": "30deg 75deg 105%"}):
        view = c.render("gear.obj", width=48, height=48, camera=camera, method="GET")
        check(png_size(view) == (48, 48), f"camera {camera}")
    eyed = c.render("gear.obj", width=48, height=48,
                    camera={"eye": [3, 2, 3], "target": [0, 0, 0], "up": [0, 1, 0],
                            "absolute_distance": False})
    check(png_size(eyed) == (48, 48), "render with eye/target/up")

    # Sheets and turntables, both methods.
    for method in ("GET", "POST"):
        sheet = c.sheet("gear.obj", styles=["phong", "cel", "gooch"], columns=3, width=40, height=40,
                        method=method)
        w, h = png_size(sheet)
        check(w >= 120 and h >= 40, f"{method} sheet of 3 columns of 40x40: {w}x{h}")
        spin = c.turntable("gear.obj", frames=4, fps=8, width=40, height=40, method=method)
        # The ANIM chunk follows VP8X and the ICCP profile (588 bytes): look past them.
        check(is_webp(spin) and b"ANIM" in bytes(spin[:1024]) and spin.etag,
              f"{method} turntable: not an animated WebP: {bytes(spin[:40])!r}")
    lossy = c.turntable("knot.obj", frames=3, width=32, height=32, format="webp", quality=60)
    check(is_webp(lossy), "lossy turntable")

    # Uploads: a glTF with its companions (multipart), an OBJ raw, one of two picked by main.
    s = lambda f: os.path.join(source, "samples", f)
    crate = c.upload(s("crate.gltf"), s("crate.bin"), s("crate.png"))
    check(crate["id"].startswith("uploads/") and crate["textures"]["found"] == 1,
          f"upload glTF: {crate['id']}")
    check(png_size(c.render(crate["id"], width=50, height=40, style="pbr")) == (50, 40),
          "render the uploaded glTF")
    with open(s("gear.obj"), "rb") as f:
        raw = c.upload(("my gear.obj", f.read() + b"\n# client test\n"), raw=True)
    check(raw["name"] == "my gear.obj", f"raw upload: {raw['name']}")
    check(c.model(raw["id"])["id"] == raw["id"], f"describe {raw['id']}")
    check(png_size(c.render(raw["id"], width=40, height=40, method="GET")) == (40, 40),
          "render the raw upload")
    picked = c.upload(s("gear.obj"), s("knot.obj"), main="knot.obj")
    check(picked["name"] == "knot.obj", f"upload with main: {picked['name']}")
    check(raw["id"] in {m["id"] for m in c.models()["models"]}, "the upload is not listed")

    # Errors: the API's status, code and field (None: not checked).
    gear = "gear.obj"
    for status, code, field, what, call in [
            (404, "not_found", "model", "unknown model", lambda: c.render("nope.obj")),
            (404, "not_found", "model", "unknown model, GET", lambda: c.render("nope.obj", method="GET")),
            (404, "not_found", None, "describe an unknown model", lambda: c.model("nope.obj")),
            (404, "not_found", "style", "unknown style", lambda: c.render(gear, style="nope")),
            (400, "invalid_argument", "width", "width 0", lambda: c.render(gear, width=0)),
            (400, "invalid_argument", "width", "width 0, GET", lambda: c.render(gear, width=0, method="GET")),
            (400, None, "format", "format gif", lambda: c.render(gear, format="gif", method="GET")),
            (400, "invalid_argument", None, "view", lambda: c.render(gear, camera={"view": "sideways"})),
            (400, "invalid_argument", "columns", "sheet columns", lambda: c.sheet(gear, columns=99)),
            (404, "not_found", "styles", "sheet styles", lambda: c.sheet(gear, styles=["no"], method="GET")),
            (400, "invalid_argument", "frames", "turntable frames", lambda: c.turntable(gear, frames=1)),
            (400, "invalid_argument", "frames", "turntable frames, GET",
             lambda: c.turntable(gear, frames=1, method="GET")),
            (400, "invalid_argument", "format", "turntable png", lambda: c.turntable(gear, format="png")),
            (413, "limit_exceeded", "width", "too large", lambda: c.render(gear, width=4097, height=8)),
            (422, "invalid_model", None, "upload not a model", lambda: c.upload(("bad.obj", b"garbage\n"))),
            (400, "invalid_argument", "file", "upload empty", lambda: c.upload(("empty.obj", b""))),
    ]:
        expect_error(what, call, status, code, field)
    expect_value_error("a misspelt camera key", lambda: c.render("gear.obj", camera={"azimut": 3}))
    expect_value_error("eye by GET", lambda: c.render("gear.obj", camera={"eye": [1, 1, 1]}, method="GET"))
    expect_value_error("an unknown method", lambda: c.render("gear.obj", method="PUT"))

    # Streams: concurrent renders of one X-Atelier-Stream; those still queued when a newer one
    # arrives are answered 409 superseded (three rounds, since it depends on timing).
    for attempt in range(3):
        answers = []

        def one(seed):
            try:
                answers.append(c.render("knot.obj", width=480, height=480, samples=8,
                                        seed=1000 * attempt + seed, stream="client-test").status)
            except AtelierError as e:
                answers.append((e.status, e.code))
            except Failure as e:  # a mismatch with the spec, seen on this thread
                answers.append(("failure", str(e)))

        threads = [threading.Thread(target=one, args=(i,)) for i in range(8)]
        for t in threads:
            t.start()
            time.sleep(0.005)
        for t in threads:
            t.join()
        for a in answers:
            if isinstance(a, tuple) and a[0] == "failure":
                fail(a[1])
        check(all(a in (200, (409, "superseded")) for a in answers), f"stream renders: {answers}")
        if (409, "superseded") in answers:
            return answers.count((409, "superseded"))
    fail(f"stream: 3 rounds of 8 renders of one stream, none superseded: {answers}")


def exercise_token(spec, url):
    """The server with --token (and uploads off)."""
    c = CheckedAtelier(spec, url, token=TOKEN)
    check(png_size(c.render("gear.obj", width=32, height=32)) == (32, 32), "token: render")
    check(not c.models()["uploads"], "token server: uploads are on")
    expect_error("upload, uploads off", lambda: c.upload(("x.obj", b"v 0 0 0\n")), 403, "uploads_disabled")
    for token in (None, "wrong"):
        other = CheckedAtelier(spec, url, token=token)
        e = expect_error(f"token {token}", lambda: other.models(), 401, "unauthorized")
        check(e.headers.get("www-authenticate") == "Bearer", "401 without WWW-Authenticate: Bearer")
        expect_error(f"token {token}, render", lambda: other.render("gear.obj"), 401, "unauthorized")


def main():
    os.makedirs(OUT, exist_ok=True)
    with open(os.path.join(SOURCE, "docs/openapi.json")) as f:
        spec = json.load(f)
    check(os.path.realpath(atelier_client.__file__).startswith(os.path.realpath(SOURCE)),
          f"imported atelier_client from {atelier_client.__file__}, not SOURCE_DIR")
    operations = check_coverage(spec)
    print(f"coverage         the client's {operations} operations = docs/openapi.json's, "
          "parameters and body properties both ways", flush=True)

    work = os.path.join(OUT, "work")
    shutil.rmtree(work, ignore_errors=True)
    models = os.path.join(work, "models")
    os.makedirs(models)
    for f in ("gear.obj", "knot.obj", "crate.gltf", "crate.bin", "crate.png"):
        shutil.copy(os.path.join(SOURCE, "samples", f), models)
    start = time.monotonic()
    servers = [Server("open", models, os.path.join(work, "data-open"), "--allow-upload"),
               Server("token", models, os.path.join(work, "data-token"), "--token", TOKEN)]
    try:
        states = servers[0].wait(lambda url: CheckedAtelier(spec, url))
        servers[1].wait(lambda url: CheckedAtelier(spec, url, token=TOKEN))
        print(f"servers          ready after {time.monotonic() - start:.1f} s (readiness seen: "
              f"{sorted(set(states))})", flush=True)
        superseded = exercise(CheckedAtelier(spec, servers[0].url), SOURCE)
        exercise_token(spec, servers[1].url)
    finally:
        stopped = [s.stop() for s in servers]
    for problem in stopped:
        check(problem is None, problem)
    missing = {(o.name, o.method) for o in OPERATIONS} - CheckedAtelier.seen
    check(not missing, f"client methods never exercised: {sorted(missing)}")
    print(f"client           every operation exercised; {superseded} stream render(s) "
          "superseded (409)", flush=True)
    print(f"spec             {CheckedAtelier.exchanges} exchanges ({len(CheckedAtelier.statuses)} "
          "route/status pairs) matched docs/openapi.json", flush=True)
    with open(os.path.join(OUT, "statuses.txt"), "w") as f:
        f.write("\n".join(sorted(CheckedAtelier.statuses)) + "\n")
    print(f"client_test: passed in {time.monotonic() - start:.1f} s", flush=True)


if __name__ == "__main__":
    try:
        main()
    except Failure as e:
        print(f"FAIL: {e}", flush=True)
        sys.exit(1)
    except Exception as e:  # a server gone, a key missing: the trace, then the one line
        traceback.print_exc()
        print(f"FAIL: {type(e).__name__}: {e}", flush=True)
        sys.exit(1)
