"""The Atelier client: one method per operation of docs/openapi.json, standard library only.

OPERATIONS is the client's contract: every request goes through it, a name it does not list
is refused (ValueError) before anything is sent, and tests/python/client_test.py compares it
with docs/openapi.json both ways, so the client and the spec cannot drift apart.
"""
from __future__ import annotations

import http.client
import json
import mimetypes
import os
import uuid
from dataclasses import dataclass
from typing import (Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, TypedDict,
                    Union, cast)
from urllib.parse import quote, urlencode, urlsplit

__all__ = ["Atelier", "AtelierError", "Image", "Operation", "OPERATIONS", "ModelSummary",
           "ModelList", "ModelDescription", "Styles", "FileLike"]

# The job document (POST bodies) as dotted names: camera.* and light.* are its two sub-objects.
CAMERA_KEYS = ("azimuth", "elevation", "distance", "absolute_distance", "fov", "ortho", "eye",
               "target", "up", "fit", "margin", "view", "orbit")
LIGHT_KEYS = ("azimuth", "elevation", "intensity", "ambient")
JOB_FIELDS = ("model", "style", "params", "width", "height", "background", "samples", "seed",
              "environment", "up_axis", "format", "quality",
              *(f"camera.{k}" for k in CAMERA_KEYS), *(f"light.{k}" for k in LIGHT_KEYS))

# GET renders: each query parameter and its place in the job document ("p.NAME": params.NAME).
# eye, target, up and absolute_distance have no query form (POST only).
QUERY_OF = {
    "model": "model", "style": "style", "width": "width", "height": "height",
    "camera.azimuth": "azimuth", "camera.elevation": "elevation", "camera.distance": "distance",
    "camera.fov": "fov", "camera.ortho": "ortho", "background": "background",
    "samples": "samples", "seed": "seed", "light.azimuth": "light_azimuth",
    "light.elevation": "light_elevation", "light.intensity": "light_intensity",
    "light.ambient": "ambient", "camera.fit": "fit", "camera.margin": "margin",
    "camera.view": "view", "camera.orbit": "orbit", "environment": "environment",
    "up_axis": "up_axis", "pass": "pass",
    "format": "format", "quality": "quality",
    "styles": "styles", "columns": "columns", "frames": "frames", "fps": "fps",
}
RENDER_QUERY = tuple(v for k, v in QUERY_OF.items()
                     if k not in ("styles", "columns", "frames", "fps", "pass")) + ("p.NAME",)


@dataclass(frozen=True)
class Operation:
    """One operation of the API as the client sends it: what docs/openapi.json must declare."""
    name: str                          # the Atelier method that sends it
    method: str                        # HTTP method
    path: str                          # as spelled in docs/openapi.json
    query: Tuple[str, ...] = ()        # query parameters it may send ("p.NAME": any p.*)
    body: Tuple[str, ...] = ()         # body properties it may send (dotted for sub-objects)
    content: Tuple[str, ...] = ()      # request body media types


OPERATIONS: Tuple[Operation, ...] = (
    Operation("health", "GET", "/api/v1/health"),
    Operation("live", "GET", "/api/v1/health/live"),
    Operation("ready", "GET", "/api/v1/health/ready"),
    Operation("styles", "GET", "/api/v1/styles"),
    Operation("models", "GET", "/api/v1/models"),
    Operation("model", "GET", "/api/v1/models/{id}"),
    Operation("upload", "POST", "/api/v1/models", query=("filename", "main"), body=("file", "main"),
              content=("multipart/form-data", "application/octet-stream")),
    # Stills alone take pass= (one pass instead of the beauty: render_passes in the server).
    Operation("render", "GET", "/api/v1/render", query=RENDER_QUERY + ("pass",)),
    Operation("render", "POST", "/api/v1/render", query=("model",), body=JOB_FIELDS + ("pass",),
              content=("application/json",)),
    Operation("sheet", "GET", "/api/v1/sheet", query=RENDER_QUERY + ("styles", "columns")),
    Operation("sheet", "POST", "/api/v1/sheet", query=("model",), body=JOB_FIELDS + ("styles", "columns"),
              content=("application/json",)),
    Operation("turntable", "GET", "/api/v1/turntable", query=RENDER_QUERY + ("frames", "fps")),
    Operation("turntable", "POST", "/api/v1/turntable", query=("model",), body=JOB_FIELDS + ("frames", "fps"),
              content=("application/json",)),
    Operation("openapi", "GET", "/api/v1/openapi.json"),
    Operation("metrics", "GET", "/metrics"),
)
_OPS = {(op.name, op.method): op for op in OPERATIONS}


class ModelSummary(TypedDict):
    """One entry of GET /api/v1/models (schema ModelSummary)."""
    id: str
    name: str
    uploaded: bool
    format: str
    bytes: int


class ModelList(TypedDict):
    """GET /api/v1/models (schema ModelList)."""
    models: List[ModelSummary]
    uploads: bool


class _ModelDescriptionRequired(TypedDict):
    id: str
    name: str
    format: str
    bytes: int
    meshes: int
    instances: int
    triangles: int
    skipped_primitives: int
    materials: List[Dict[str, Any]]
    textures: Dict[str, Any]
    bounds: Dict[str, Any]
    warnings: List[str]


class ModelDescription(_ModelDescriptionRequired, total=False):
    """GET /api/v1/models/{id} and an upload's answer (schema ModelDescription); files and
    content_key from servers that send them, and the animation summary (animations: the clips
    the file holds, each {name, duration_s, channels, morph_channels, keys}; skins: {meshes,
    joints}; morph_targets) from servers that list it."""
    files: List[Dict[str, Any]]
    content_key: str
    animations: List[Dict[str, Any]]
    unlisted_animations: int
    skins: Dict[str, int]
    morph_targets: int


class Styles(TypedDict):
    """GET /api/v1/styles (schema Styles): every style with its parameters, every preset."""
    version: int
    styles: List[Dict[str, Any]]
    presets: List[Dict[str, Any]]


class AtelierError(Exception):
    """An answer other than success: the API's {"error": {code, message, field, detail}}.

    code is None when the body was not the API's error document (a proxy's page, say)."""

    def __init__(self, status: int, code: Optional[str], message: str, field: Optional[str] = None,
                 detail: Optional[str] = None, headers: Optional[Mapping[str, str]] = None,
                 body: Any = None) -> None:
        super().__init__(f"{status} {code or 'error'}: {message}")
        self.status, self.code, self.message = status, code, message
        self.field, self.detail = field, detail
        self.headers: Mapping[str, str] = dict(headers or {})
        self.body = body  # the parsed JSON, or the raw bytes

    @property
    def retry_after(self) -> Optional[float]:
        """Seconds the server asks to wait (429, 503 overloaded), else None."""
        value = self.headers.get("retry-after")
        try:
            return float(value) if value is not None else None
        except ValueError:
            return None


class Image(bytes):
    """An image answer: the encoded bytes themselves, with what came with them.

    status is 304 (and the bytes empty) when if_none_match matched the ETag."""
    content_type: str
    etag: Optional[str]
    status: int
    headers: Mapping[str, str]

    def __new__(cls, data: bytes, status: int, headers: Mapping[str, str]) -> "Image":
        image = super().__new__(cls, data)
        image.status, image.headers = status, dict(headers)
        image.content_type = image.headers.get("content-type", "")
        image.etag = image.headers.get("etag")
        return image

    @property
    def not_modified(self) -> bool:
        """Whether the server answered 304 (the copy named by if_none_match is current)."""
        return self.status == 304


FileLike = Union[str, "os.PathLike[str]", Tuple[str, bytes]]  # a path, or (filename, bytes)
Response = Tuple[int, Dict[str, str], bytes]  # status, headers (lower-case names), body


class Atelier:
    """A client of one Atelier server (`atelier serve`).

    url: the server's base URL (a path prefix is kept); token: its --token, sent as a Bearer
    token; timeout: seconds per request (socket operations). Each call opens its own
    connection, so one client may be shared between threads."""

    def __init__(self, url: str, token: Optional[str] = None, timeout: float = 60.0) -> None:
        parts = urlsplit(url)
        if parts.scheme not in ("http", "https") or not parts.hostname:
            raise ValueError(f"not an http(s) URL: {url!r}")
        self.url, self.token, self.timeout = url, token, timeout
        self._https = parts.scheme == "https"
        self._host, self._port = parts.hostname, parts.port
        self._prefix = parts.path.rstrip("/")

    # --- information -----------------------------------------------------------------------
    def health(self) -> Dict[str, Any]:
        """The detailed health document (schema Health). Raises AtelierError (503: shutting
        down)."""
        return cast(Dict[str, Any], self._json("health", "GET"))

    def live(self) -> Dict[str, Any]:
        """Liveness: {"status": "live", "instance"}. Raises AtelierError."""
        return cast(Dict[str, Any], self._json("live", "GET"))

    def ready(self) -> Dict[str, Any]:
        """Readiness: {"ready": true, "instance"} or, when the server answers 503 not ready,
        {"ready": false, "reason", "instance"} (returned, not raised). Raises AtelierError for
        any other answer (401, 503 shutting_down)."""
        try:
            return cast(Dict[str, Any], self._json("ready", "GET"))
        except AtelierError as e:
            if e.status == 503 and isinstance(e.body, dict) and e.body.get("ready") is False:
                return cast(Dict[str, Any], e.body)
            raise

    def styles(self) -> Styles:
        """Every style and preset with its parameter schema. Raises AtelierError."""
        return cast(Styles, self._json("styles", "GET"))

    def models(self) -> ModelList:
        """{"models": [ModelSummary...], "uploads": whether uploads are on}. Raises
        AtelierError."""
        return cast(ModelList, self._json("models", "GET"))

    def model(self, id: str) -> ModelDescription:
        """One model described (imports it if need be). Raises AtelierError (404 unknown, 422
        cannot be imported, 504)."""
        path = "/api/v1/models/" + quote(id, safe="/")  # ids of uploads hold slashes
        return cast(ModelDescription, self._json("model", "GET", path=path))

    def openapi(self) -> Dict[str, Any]:
        """The server's own OpenAPI document. Raises AtelierError."""
        return cast(Dict[str, Any], self._json("openapi", "GET"))

    def metrics(self) -> str:
        """Prometheus metrics, text format 0.0.4. Raises AtelierError."""
        return self._call("metrics", "GET")[2].decode()

    # --- uploads ---------------------------------------------------------------------------
    def upload(self, *files: FileLike, main: Optional[str] = None,
               raw: bool = False) -> ModelDescription:
        """Upload a model with its companions (an OBJ's .mtl and textures, a glTF's .bin and
        images; a .zip of them is unpacked by the server). Each file is a path or a
        (filename, bytes) pair; main names the model when there are several. raw=True sends
        one file as the body with ?filename= instead of multipart/form-data.

        Returns the stored model's description (its id is what render takes). Raises
        AtelierError (403 uploads off, 400, 413, 422 not a model, 507 disk full)."""
        if not files:
            raise ValueError("upload needs at least one file")
        named = [_read(f) for f in files]
        if raw:
            if len(named) != 1:
                raise ValueError("raw=True uploads exactly one file")
            query = [("filename", named[0][0])] + ([("main", main)] if main else [])
            body, content_type, names = named[0][1], "application/octet-stream", []
        else:
            fields: List[Field] = [("file", n, b) for n, b in named]
            if main:
                fields.append(("main", None, main.encode()))
            query, names = [], [f[0] for f in fields]
            body, content_type = _multipart(fields)
        return cast(ModelDescription, self._json("upload", "POST", query=query, body=body,
                                                 content_type=content_type, body_names=names))

    # --- images ----------------------------------------------------------------------------
    def render(self, model: str, *, style: Optional[str] = None, width: Optional[int] = None,
               height: Optional[int] = None, camera: Optional[Mapping[str, Any]] = None,
               light: Optional[Mapping[str, Any]] = None,
               params: Optional[Mapping[str, Any]] = None,
               background: Optional[str] = None, samples: Optional[int] = None,
               seed: Optional[int] = None, environment: Optional[str] = None,
               up_axis: Optional[str] = None, pass_: Optional[str] = None,
               format: Optional[str] = None, quality: Optional[int] = None, method: str = "POST",
               if_none_match: Optional[str] = None, stream: Optional[str] = None) -> Image:
        """Render one image of model.

        camera and light take the job document's keys (camera: azimuth, elevation, distance,
        absolute_distance, fov, ortho, eye, target, up, fit, margin, view, orbit; light:
        azimuth, elevation, intensity, ambient); params a style's parameters (GET
        /api/v1/styles). method="GET" sends query parameters (a cacheable URL; no eye, target,
        up or absolute_distance). format: png, webp or jpeg (default PNG). if_none_match: an
        ETag from before (a 304 gives an empty Image with not_modified). stream: an
        X-Atelier-Stream name (a newer request of the stream supersedes this one: 409).
        up_axis: the model's axis that points up (y, -y, z, -z, x, -x; default y).
        pass_: one pass instead of the beauty, as a PNG (depth 16-bit, normal, mask, id,
        material; the API's "pass").

        Returns the Image (bytes with content_type, etag, headers). Raises AtelierError
        (400 with field, 404 unknown model or style, 409, 413, 422, 429, 503, 504) and
        ValueError for a name the API does not have."""
        job = _job(model, style, width, height, camera, light, params, background, samples, seed,
                   environment, format, quality, up_axis=up_axis, **{"pass": pass_})
        return self._image("render", method, job, if_none_match, stream)

    def sheet(self, model: str, *, styles: Optional[Sequence[str]] = None,
              columns: Optional[int] = None, style: Optional[str] = None,
              width: Optional[int] = None, height: Optional[int] = None,
              camera: Optional[Mapping[str, Any]] = None, light: Optional[Mapping[str, Any]] = None,
              params: Optional[Mapping[str, Any]] = None, background: Optional[str] = None,
              samples: Optional[int] = None, seed: Optional[int] = None,
              environment: Optional[str] = None, up_axis: Optional[str] = None,
              format: Optional[str] = None,
              quality: Optional[int] = None, method: str = "POST",
              if_none_match: Optional[str] = None, stream: Optional[str] = None) -> Image:
        """The same view in several styles (default: every style), labelled, in one image;
        width and height are each cell's, columns the cells per row (0: as square as fits).
        Otherwise as render. Returns the Image. Raises AtelierError and ValueError."""
        job = _job(model, style, width, height, camera, light, params, background, samples, seed,
                   environment, format, quality, up_axis=up_axis, columns=columns,
                   styles=list(styles) if styles is not None else None)
        return self._image("sheet", method, job, if_none_match, stream)

    def turntable(self, model: str, *, frames: Optional[int] = None, fps: Optional[float] = None,
                  style: Optional[str] = None, width: Optional[int] = None,
                  height: Optional[int] = None, camera: Optional[Mapping[str, Any]] = None,
                  light: Optional[Mapping[str, Any]] = None,
                  params: Optional[Mapping[str, Any]] = None, background: Optional[str] = None,
                  samples: Optional[int] = None, seed: Optional[int] = None,
                  environment: Optional[str] = None, up_axis: Optional[str] = None,
                  format: Optional[str] = None,
                  quality: Optional[int] = None, method: str = "POST",
                  if_none_match: Optional[str] = None) -> Image:
        """One turn of the model about its up axis as an animated WebP (format: webp only;
        quality 0-100 lossy, default lossless), frames in the turn (default 24) at fps
        (default 12). Otherwise as render. Returns the Image. Raises AtelierError (also 429
        when too many turntables are being gathered) and ValueError."""
        job = _job(model, style, width, height, camera, light, params, background, samples, seed,
                   environment, format, quality, up_axis=up_axis, frames=frames, fps=fps)
        return self._image("turntable", method, job, if_none_match, None)

    # --- plumbing --------------------------------------------------------------------------
    def _image(self, name: str, method: str, job: Dict[str, Any], if_none_match: Optional[str],
               stream: Optional[str]) -> Image:
        headers = {}
        if if_none_match:
            headers["If-None-Match"] = if_none_match
        if stream:
            headers["X-Atelier-Stream"] = stream
        # A misspelt name is told as such (a GET would only say it has no query form).
        _check(_OPS[(name, "POST")], (), _dotted(job), None)
        method = method.upper()
        if method == "GET":
            status, h, body = self._call(name, "GET", query=_query(job), headers=headers)
        elif method == "POST":
            # The model in the query too: a balancer hashes POSTs by ?model= as it does GETs.
            status, h, body = self._call(name, "POST", query=(("model", job["model"]),),
                                         body=json.dumps(job).encode(),
                                         content_type="application/json", headers=headers,
                                         body_names=_dotted(job))
        else:
            raise ValueError(f"method must be GET or POST, not {method!r}")
        return Image(body, status, h)

    def _json(self, name: str, method: str, **kwargs: Any) -> Any:
        return json.loads(self._call(name, method, **kwargs)[2])

    def _call(self, name: str, method: str, path: Optional[str] = None,
              query: Sequence[Tuple[str, str]] = (), body: Optional[bytes] = None,
              content_type: Optional[str] = None, headers: Optional[Dict[str, str]] = None,
              body_names: Iterable[str] = ()) -> Response:
        """Sends one operation of OPERATIONS; refuses names it does not declare (ValueError)."""
        op = _OPS[(name, method)]
        _check(op, query, body_names, content_type)
        target = self._prefix + (path or op.path) + ("?" + urlencode(query) if query else "")
        sent = dict(headers or {})
        if self.token:
            sent["Authorization"] = f"Bearer {self.token}"
        if content_type:
            sent["Content-Type"] = content_type
        status, got, data = self._send(method, target, body, sent)
        if 200 <= status < 300 or status == 304:
            return status, got, data
        raise _error(status, got, data)

    def _send(self, method: str, target: str, body: Optional[bytes],
              headers: Dict[str, str]) -> Response:
        """One HTTP exchange on a fresh connection (tests override it to watch the traffic)."""
        cls = http.client.HTTPSConnection if self._https else http.client.HTTPConnection
        conn = cls(self._host, self._port, timeout=self.timeout)
        try:
            conn.request(method, target, body=body, headers=headers)
            r = conn.getresponse()
            return r.status, {k.lower(): v for k, v in r.getheaders()}, r.read()
        finally:
            conn.close()


def _check(op: Operation, query: Sequence[Tuple[str, str]], body_names: Iterable[str],
           content_type: Optional[str]) -> None:
    """ValueError unless op declares every query parameter, body field and media type sent."""
    for key, _ in query:
        if ("p.NAME" if key.startswith("p.") else key) not in op.query:
            raise ValueError(f"{op.method} {op.path} has no query parameter {key!r}")
    for key in body_names:
        if key not in op.body:
            raise ValueError(f"{op.method} {op.path} has no body field {key!r}")
    if content_type and content_type.split(";")[0] not in op.content:
        raise ValueError(f"{op.method} {op.path} takes no {content_type} body")


def _job(model: str, style: Optional[str], width: Optional[int], height: Optional[int],
         camera: Optional[Mapping[str, Any]], light: Optional[Mapping[str, Any]],
         params: Optional[Mapping[str, Any]], background: Optional[str], samples: Optional[int],
         seed: Optional[int], environment: Optional[str], format: Optional[str],
         quality: Optional[int], **extra: Any) -> Dict[str, Any]:
    """The job document, without the arguments left out (the server's defaults apply)."""
    job: Dict[str, Any] = {"model": model, "style": style, "width": width, "height": height,
                           "camera": dict(camera) if camera else None,
                           "light": dict(light) if light else None,
                           "params": dict(params) if params else None, "background": background,
                           "samples": samples, "seed": seed, "environment": environment,
                           "format": format, "quality": quality, **extra}
    return {k: v for k, v in job.items() if v is not None}


def _dotted(job: Mapping[str, Any]) -> List[str]:
    """The job's names as OPERATIONS spells them: camera.azimuth, light.ambient, params."""
    names = []
    for key, value in job.items():
        if key in ("camera", "light"):
            names += [f"{key}.{sub}" for sub in value]
        else:
            names.append(key)
    return names


def _text(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (list, tuple)):
        return ",".join(_text(v) for v in value)
    return str(value)


def _query(job: Mapping[str, Any]) -> List[Tuple[str, str]]:
    """The job as GET query parameters (ValueError for what only a POST body can say)."""
    out = []
    for name in _dotted(job):
        if name == "params":
            out += [(f"p.{k}", _text(v)) for k, v in job["params"].items()]
            continue
        top, _, sub = name.partition(".")
        if name not in QUERY_OF:
            raise ValueError(f"{name} has no query form: use method='POST'")
        out.append((QUERY_OF[name], _text(job[top][sub] if sub else job[top])))
    return out


def _read(f: FileLike) -> Tuple[str, bytes]:
    if isinstance(f, tuple):
        return f[0], bytes(f[1])
    with open(f, "rb") as fh:
        return os.path.basename(os.fspath(f)), fh.read()


Field = Tuple[str, Optional[str], bytes]  # name, filename (None: a plain field), content


def _multipart(fields: Sequence[Field]) -> Tuple[bytes, str]:
    """A multipart/form-data body (RFC 7578) and its Content-Type."""
    boundary = "atelier-" + uuid.uuid4().hex
    out = bytearray()
    for name, filename, data in fields:
        out += f"--{boundary}\r\n".encode()
        if filename is None:
            out += f'Content-Disposition: form-data; name="{name}"\r\n\r\n'.encode()
        else:
            quoted = filename.replace("\\", "\\\\").replace('"', '\\"')
            kind = mimetypes.guess_type(filename)[0] or "application/octet-stream"
            out += (f'Content-Disposition: form-data; name="{name}"; filename="{quoted}"\r\n'
                    f"Content-Type: {kind}\r\n\r\n").encode()
        out += data + b"\r\n"
    out += f"--{boundary}--\r\n".encode()
    return bytes(out), f"multipart/form-data; boundary={boundary}"


def _error(status: int, headers: Dict[str, str], data: bytes) -> AtelierError:
    """The exception for an unsuccessful answer, from the API's error document when it is one."""
    try:
        doc = json.loads(data)
    except ValueError:
        return AtelierError(status, None, data[:200].decode(errors="replace") or f"HTTP {status}",
                            headers=headers, body=data)
    err = doc.get("error") if isinstance(doc, dict) else None
    if not isinstance(err, dict):  # e.g. a not-ready readiness document
        return AtelierError(status, None, f"HTTP {status}", headers=headers, body=doc)
    return AtelierError(status, err.get("code"), err.get("message", ""), err.get("field"),
                        err.get("detail"), headers, doc)
