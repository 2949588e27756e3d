// Atelier web client: picks a model and a style, builds parameter controls from the published
// schema, orbits the camera with small previews while dragging, compares styles side by side,
// and shows the exact request as curl and JSON. No build step; talks only to this server.
'use strict';

const $ = (id) => document.getElementById(id);
const kDefaultCamera = { azimuth: 30, elevation: 20, distance: 1 };  // the view a page opens with
const state = {
  schema: null,          // GET /api/v1/styles
  params: {},            // current values of the selected style's parameters
  camera: { ...kDefaultCamera },
  generation: 0,         // increases with every request; older responses are dropped
  // X-Atelier-Stream: the server drops this page's older renders still queued (behind a proxy
  // that keeps an aborted request going, the abort alone would not reach it).
  stream: `view-${Math.random().toString(36).slice(2, 10)}`,
  controller: null,      // AbortController of the request in flight
  inFlight: null,        // { preview } of the request in flight, or null
  pending: null,         // { preview } of the newest wish while one is in flight
  previewScale: 0.35,    // of the output size; follows how long previews take
  objectUrl: null,
  settleTimer: null,
  limits: { max_side: 4096, max_pixels: 16 << 20, max_samples: 8 },  // GET /api/v1/health's
  models: [],            // GET /api/v1/models
  modelInfo: new Map(),  // id -> GET /api/v1/models/{id}
};

function styleInfo(name) {
  const s = state.schema.styles.find((x) => x.name === name);
  if (s) return { style: s, preset: null };
  const p = state.schema.presets.find((x) => x.name === name);
  return p ? { style: state.schema.styles.find((x) => x.name === p.style), preset: p } : null;
}

function defaultsFor(name) {
  const { style, preset } = styleInfo(name);
  const values = {};
  for (const p of style.params) values[p.name] = p.default;
  if (preset) Object.assign(values, preset.params);
  return values;
}

// `overrides`: values to start from instead of the defaults (a shared link's p.NAME).
function buildParamControls(overrides = {}) {
  const name = $('style').value;
  const { style, preset } = styleInfo(name);
  $('style-description').textContent = (preset ? preset.description : style.description) || '';
  state.params = { ...defaultsFor(name), ...overrides };
  const box = $('params');
  box.replaceChildren();
  const groups = groupedControls(box, style.params);
  for (const p of style.params) {
    const row = document.createElement('div');
    row.className = 'param';
    const id = 'param-' + p.name;
    const label = document.createElement('label');
    label.htmlFor = id;
    label.textContent = p.name.replaceAll('_', ' ') + (p.unit ? ` (${p.unit})` : '');
    label.title = p.description;
    row.append(label);
    const value = document.createElement('div');
    value.className = 'value';
    const current = state.params[p.name];
    const set = (v) => { state.params[p.name] = v; updateActiveControls(style.params); scheduleRender(false); };
    if (p.type === 'number' || p.type === 'integer') {
      const range = document.createElement('input');
      range.type = 'range';
      range.min = p.min; range.max = p.max;
      range.step = p.type === 'integer' ? 1 : (p.max - p.min) / 200;
      range.value = current;
      range.setAttribute('aria-label', p.name);
      const num = document.createElement('input');
      num.type = 'number'; num.className = 'num'; num.id = id;
      num.step = p.type === 'integer' ? 1 : 'any';
      num.value = current;
      // Dragging a slider previews as it goes, like dragging the view.
      range.addEventListener('input', () => { num.value = range.value; state.params[p.name] = Number(range.value); scheduleRender(true); });
      // The number box accepts anything: the server's validation message is what users see.
      num.addEventListener('change', () => { range.value = num.value; set(num.value === '' ? num.value : Number(num.value)); });
      value.append(range, num);
    } else if (p.type === 'boolean') {
      const box = document.createElement('input');
      box.type = 'checkbox'; box.id = id; box.checked = !!current;
      box.addEventListener('change', () => set(box.checked));
      value.append(box);
    } else if (p.type === 'color') {
      const c = document.createElement('input');
      c.type = 'color'; c.id = id; c.value = current;
      c.addEventListener('input', () => { state.params[p.name] = c.value; scheduleRender(true); });
      value.append(c);
    } else if (p.type === 'enum') {
      const sel = document.createElement('select');
      sel.id = id;
      for (const choice of p.choices) sel.append(new Option(choice, choice, false, choice === current));
      sel.addEventListener('change', () => set(sel.value));
      value.append(sel);
    } else {  // number_list
      const t = document.createElement('input');
      t.type = 'text'; t.id = id; t.value = current.join(', ');
      t.addEventListener('change', () => {
        const items = t.value.split(',').map((x) => x.trim()).filter((x) => x !== '');
        set(items.every((x) => !Number.isNaN(Number(x))) ? items.map(Number) : t.value);
      });
      value.append(t);
    }
    row.append(value);
    // The description is visible, and tied to the control for screen readers.
    const help = document.createElement('p');
    help.className = 'help';
    help.id = `help-${p.name}`;
    help.textContent = p.description;
    row.append(help);
    // When the parameter has no effect with the others' current choices (the schema's
    // active_when), the row is greyed and says what would make it count.
    const note = document.createElement('p');
    note.className = 'inactive-note';
    note.id = `inactive-${p.name}`;
    note.hidden = true;
    row.append(note);
    for (const control of value.querySelectorAll('input, select')) control.setAttribute('aria-describedby', help.id);
    groups(p).append(row);
  }
  // Each group's folded settings come after its basic ones.
  for (const more of box.querySelectorAll('fieldset.group > details')) more.parentElement.append(more);
  updateActiveControls(style.params);
}

// Greys out each parameter whose active_when no alternative of satisfies now (a value still
// goes to the server, which accepts it; it just changes nothing), with a note that says when
// it would count: "No effect unless line mode is color".
function updateActiveControls(params) {
  const words = (name) => name.replaceAll('_', ' ');
  for (const p of params) {
    if (!p.active_when) continue;
    const active = p.active_when.some((alt) => Object.entries(alt).every(([k, values]) => values.includes(state.params[k])));
    const note = document.getElementById(`inactive-${p.name}`);
    if (!note) continue;
    const row = note.closest('.param');
    row.classList.toggle('inactive', !active);
    note.hidden = active;
    // Screen readers hear the note with the description while it applies.
    for (const control of row.querySelectorAll('.value input, .value select'))
      control.setAttribute('aria-describedby', active ? `help-${p.name}` : `help-${p.name} ${note.id}`);
    note.textContent = active ? '' : 'No effect unless ' + p.active_when.map((alt) => Object.entries(alt)
      .map(([k, values]) => `${words(k)} is ${values.length > 1 ? values.slice(0, -1).join(', ') + ' or ' + values.at(-1) : values[0]}`)
      .join(' and ')).join(', or ');
  }
}

// One fieldset per group (in the schema's order), the advanced parameters folded in a
// "More" inside it. Returns where a parameter's row goes.
function groupedControls(box, params) {
  const places = new Map();
  for (const p of params) {
    const group = p.group || 'Parameters';
    if (!places.has(group)) {
      const set = document.createElement('fieldset');
      set.className = 'group';
      const legend = document.createElement('legend');
      legend.textContent = group;
      set.append(legend);
      const more = document.createElement('details');
      const summary = document.createElement('summary');
      more.append(summary);
      box.append(set);
      places.set(group, { set, more, summary, count: 0 });
    }
    const place = places.get(group);
    if (p.advanced && !place.count++) place.set.append(place.more);
    place.summary.textContent = `More ${group.toLowerCase()} settings (${place.count})`;
  }
  return (p) => {
    const place = places.get(p.group || 'Parameters');
    return p.advanced ? place.more : place.set;
  };
}

// The output size: in "fit" mode the image box fills the stage (4:3, within the window's
// height) and the image is rendered at the box's size times the device pixel ratio, so it is
// sharp on a phone and fills a desktop; both within the server's limits.
function outputSize() {
  if ($('size-mode').value !== 'fit') return { width: Number($('width').value), height: Number($('height').value) };
  const v = $('viewport');
  const stageWidth = v.parentElement.clientWidth - 2 * parseFloat(getComputedStyle(v.parentElement).paddingLeft || 0);
  // On a phone the stage is pinned at the top (style.css): the picture gets its height, less
  // the status line, wherever the page is scrolled. Elsewhere the window below the box.
  const stage = v.parentElement, pinned = getComputedStyle(stage).position === 'sticky';
  const room = pinned ? parseFloat(getComputedStyle(stage).maxHeight) - 56
    : window.innerHeight - Math.max(0, v.getBoundingClientRect().top + window.scrollY) - 110;
  const boxWidth = Math.max(120, Math.min(stageWidth, Math.max(160, room) * 4 / 3));
  const boxHeight = Math.round(boxWidth * 3 / 4);
  const dpr = window.devicePixelRatio || 1;
  let width = Math.round(boxWidth * dpr), height = Math.round(boxHeight * dpr);
  const { max_side: side, max_pixels: pixels } = state.limits;
  const scale = Math.min(1, side / width, side / height, Math.sqrt(pixels / (width * height)));
  width = Math.max(16, Math.floor(width * scale));
  height = Math.max(16, Math.floor(height * scale));
  $('width').value = width;
  $('height').value = height;
  return { width, height, boxWidth: Math.round(boxWidth), boxHeight };
}

function job(preview) {
  const { width, height } = outputSize();
  const scale = preview ? state.previewScale : 1;
  const { style, preset } = styleInfo($('style').value);
  // Only parameters that differ from the style/preset defaults are sent: short, readable jobs.
  const defaults = defaultsFor($('style').value), params = {};
  for (const [k, v] of Object.entries(state.params))
    if (JSON.stringify(v) !== JSON.stringify(defaults[k])) params[k] = v;
  const j = {
    model: $('model').value,
    style: preset ? preset.name : style.name,
    // Orbiting keeps the bounding-sphere framing: the box fit would zoom with every turn.
    // Angles to 0.001 degree and the distance to 4 decimals: the job and the link (viewQuery)
    // carry the same short numbers, so a link reproduces the image byte for byte.
    camera: {
      ...state.camera,
      azimuth: Number(state.camera.azimuth.toFixed(3)), elevation: Number(state.camera.elevation.toFixed(3)),
      distance: Number(state.camera.distance.toFixed(4)),
      fit: 'sphere', fov: Number($('fov').value), ortho: $('ortho').checked,
    },
    light: {
      azimuth: Number($('light_azimuth').value), elevation: Number($('light_elevation').value),
      intensity: Number($('light_intensity').value), ambient: Number($('ambient').value),
    },
    // A full image is sent as asked (the server names a size it refuses); previews keep 16 px.
    width: preview ? Math.max(16, Math.round(width * scale)) : width,
    height: preview ? Math.max(16, Math.round(height * scale)) : height,
    background: $('transparent').checked ? 'transparent' : $('background').value,
    samples: preview ? 1 : Number($('samples').value),
    seed: Number($('seed').value),
  };
  if (Object.keys(params).length) j.params = params;
  return j;
}

// The names of the GET query for each field of a job document (docs/openapi.json; the server's
// kQueryFields): the camera's by their own names, the light's prefixed, each style parameter
// as p.NAME; a turntable's frames, fps and quality.
const kTopQuery = ['model', 'style', 'width', 'height', 'background', 'samples', 'seed', 'environment', 'up_axis',
  'frames', 'fps', 'quality'];
const kCameraQuery = ['azimuth', 'elevation', 'distance', 'fov', 'ortho', 'fit', 'margin', 'view', 'orbit'];
const kLightQuery = { azimuth: 'light_azimuth', elevation: 'light_elevation', intensity: 'light_intensity', ambient: 'ambient' };
// The longest URL sent as a GET: 8 KiB, what common proxies and CDNs take, and with this
// page's other headers well inside the server's --max-head-kb (16). Only text typed into a
// list parameter can make a longer one (the server's message then names it, by POST).
const kMaxGetUrl = 8192;

// A job document (as POST /api/v1/render and /api/v1/turntable take it) as the query of the
// GET of the same route, or null where the query cannot say it: a number JSON would send as
// null, a field the query has no name for. Defaults stay out where the job leaves them out (parameters equal
// to the style's, ortho false), so a job is one URL: the browser, a CDN and a load balancer
// hashing ?model= all see the same one for the same image.
function jobQuery(j) {
  const q = new URLSearchParams();
  const text = (v) => (typeof v === 'string' ? v : typeof v === 'boolean' ? String(v)
    : typeof v === 'number' && Number.isFinite(v) ? String(v) : null);
  const put = (name, v) => { const t = text(v); if (t !== null) q.set(name, t); return t !== null; };
  for (const [k, v] of Object.entries(j)) {
    if (k === 'camera') {
      for (const [ck, cv] of Object.entries(v))
        if (!(kCameraQuery.includes(ck) && (cv === false && ck === 'ortho' || put(ck, cv)))) return null;
    } else if (k === 'light') {
      for (const [lk, lv] of Object.entries(v)) if (!(kLightQuery[lk] && put(kLightQuery[lk], lv))) return null;
    } else if (k === 'params') {
      for (const [pk, pv] of Object.entries(v)) {
        // A list as "0.2,0.5"; the empty list as "" (the server reads p.NAME= as []).
        const list = Array.isArray(pv) && pv.every((x) => typeof x === 'number' && Number.isFinite(x));
        if (!(list ? put(`p.${pk}`, pv.join(',')) : put(`p.${pk}`, pv))) return null;
      }
    } else if (!(kTopQuery.includes(k) && put(k, v))) {
      return null;
    }
  }
  return q;
}

// How a job goes to `route`: a GET with the whole job in the query (cacheable by its URL: the
// server sends ETag and Cache-Control), or the POST of the same document where the query
// cannot carry it or would be too long (see jobQuery and kMaxGetUrl).
function requestOf(route, j) {
  const q = jobQuery(j);
  const url = q && `${route}?${q}`;
  if (url && url.length <= kMaxGetUrl) return { method: 'GET', url };
  return { method: 'POST', url: route, body: JSON.stringify(j) };
}

// fetch() of a job; `init` adds the signal and headers. No Referer: it would repeat the
// page's own query (the view) in every request's head.
function fetchJob(route, j, init = {}) {
  const r = requestOf(route, j);
  const headers = { ...init.headers, ...(r.body ? { 'Content-Type': 'application/json' } : {}) };
  return fetch(r.url, { ...init, method: r.method, headers, body: r.body, referrerPolicy: 'no-referrer' });
}

function showRequest(j) {
  $('json').textContent = JSON.stringify(j, null, 2);
  const r = requestOf('/api/v1/render', j);
  $('curl').textContent = r.body
    ? `curl -s -X POST ${location.origin}${r.url} -H 'Content-Type: application/json' -d '${r.body.replaceAll("'", "'\\''")}' -o atelier.png`
    : `curl -s '${location.origin}${r.url}' -o atelier.png`;
}

async function errorMessage(response) {
  try {
    const e = (await response.json()).error;
    return e.field ? `${e.message}` : e.message;
  } catch {
    return `HTTP ${response.status}`;
  }
}

// The view as the query of GET /api/v1/render (the same names: model, style, azimuth,
// elevation, distance, width, height, background, samples, seed, p.NAME for each parameter
// that differs from its default): kept in the address bar, so a reload or a shared link
// shows the same view.
function viewQuery() {
  const j = job(false);
  const q = new URLSearchParams({ model: j.model, style: j.style });
  for (const k of ['azimuth', 'elevation', 'distance']) q.set(k, String(j.camera[k]));
  // A fitted size is the viewer's screen, not part of the view: a link opens fitted to the
  // screen that opens it. A custom size is kept.
  const sizes = $('size-mode').value === 'fit' ? [] : ['width', 'height'];
  for (const k of [...sizes, 'background', 'samples', 'seed']) q.set(k, String(j[k]));
  q.set('fov', String(j.camera.fov));
  if (j.camera.ortho) q.set('ortho', 'true');
  for (const k of ['azimuth', 'elevation', 'intensity']) q.set(`light_${k}`, String(j.light[k]));
  q.set('ambient', String(j.light.ambient));
  for (const [k, v] of Object.entries(j.params || {})) q.set(`p.${k}`, Array.isArray(v) ? v.join(',') : String(v));
  return q;
}

// Sets the controls from a query like viewQuery's; unknown models, styles and values are
// left at their defaults (the server would name them; a stale link should still open).
function applyQuery(q) {
  if ([...$('model').options].some((o) => o.value === q.get('model'))) $('model').value = q.get('model');
  if (q.get('style') && styleInfo(q.get('style'))) $('style').value = q.get('style');
  for (const k of ['azimuth', 'elevation', 'distance']) {
    const v = Number(q.get(k));
    if (q.has(k) && Number.isFinite(v)) state.camera[k] = v;
  }
  for (const k of ['width', 'height', 'seed', 'fov', 'light_azimuth', 'light_elevation', 'light_intensity', 'ambient'])
    if (q.has(k) && Number.isFinite(Number(q.get(k)))) $(k).value = q.get(k);
  if (q.has('width') || q.has('height')) $('size-mode').value = 'custom';
  $('ortho').checked = q.get('ortho') === 'true' || q.get('ortho') === '1';
  if ([...$('samples').options].some((o) => o.value === q.get('samples'))) $('samples').value = q.get('samples');
  const background = q.get('background') || '';
  $('transparent').checked = background === 'transparent';
  if (/^#[0-9a-f]{6}$/i.test(background)) $('background').value = background;
  const overrides = {};
  for (const p of styleInfo($('style').value).style.params) {
    const raw = q.get(`p.${p.name}`);
    if (raw === null) continue;
    overrides[p.name] = p.type === 'number' || p.type === 'integer' ? Number(raw)
      : p.type === 'boolean' ? raw === 'true' || raw === '1'
      : p.type === 'number_list' ? (raw.trim() === '' ? [] : raw.split(',').map(Number)) : raw;
  }
  buildParamControls(overrides);
}

// Pacing: at most one request in flight. While it runs, only the newest wish waits (a preview
// while dragging, or the full image once the motion stops); the views in between are never
// sent, so a heavy model still shows previews during a drag. The full image does not wait for
// a preview: it aborts it (the server then drops it from its queue).
function render(preview) {
  if (state.inFlight) {
    const fullOverPreview = state.inFlight.preview && !preview;
    if (!fullOverPreview) {
      const waitingFull = state.pending && !state.pending.preview;
      if (!(preview && waitingFull)) state.pending = { preview };  // a preview never replaces it
      return;
    }
    state.controller.abort();
  }
  send(preview);
}

// Previews take what the last ones took into account: smaller when slow (a heavy model keeps
// moving), larger when fast, between 15% and 50% of the output size.
function adaptPreview(ms) {
  if (ms > 180) state.previewScale = Math.max(0.15, state.previewScale * 0.8);
  else if (ms < 70) state.previewScale = Math.min(0.5, state.previewScale * 1.15);
}

// The image box takes the output's size and aspect (CSS scales previews into it).
function sizeViewport() {
  const fit = outputSize();
  const w = fit.boxWidth || Number($('width').value), h = fit.boxHeight || Number($('height').value);
  if (!(w > 0 && h > 0)) return;
  $('viewport').style.setProperty('--box-width', `${w}px`);
  $('viewport').style.setProperty('--box-aspect', `${w} / ${h}`);
}

async function send(preview) {
  sizeViewport();
  const generation = ++state.generation;
  const controller = new AbortController();
  state.controller = controller;
  state.inFlight = { preview };
  const sent = performance.now();
  const j = job(preview);
  if (!preview) {
    showRequest(j);
    history.replaceState(null, '', `?${viewQuery()}`);
  }
  $('spinner').hidden = false;
  try {
    const response = await fetchJob('/api/v1/render', j, {
      headers: { 'X-Atelier-Stream': state.stream },
      signal: controller.signal,
    });
    if (generation !== state.generation) return;  // a newer request owns the view
    state.retryDelay = 0;
    if (!response.ok) {
      $('error').textContent = await errorMessage(response);
      $('error').hidden = false;
      // The image of another model must not stay under the error as if it were this one's.
      if ($('render').dataset.model !== j.model) {
        $('render').removeAttribute('src');
        delete $('render').dataset.model;
        $('timing').textContent = '';
        state.shownCamera = null;
      }
      showReadout(state.shownCamera);
      return;
    }
    const blob = await response.blob();
    if (generation !== state.generation) return;
    if (state.objectUrl) URL.revokeObjectURL(state.objectUrl);
    state.objectUrl = URL.createObjectURL(blob);
    $('render').src = state.objectUrl;
    $('render').dataset.style = j.style;
    $('render').dataset.model = j.model;
    state.shownCamera = { ...j.camera };
    $('render').dataset.generation = String(generation);
    if (!preview) showReadout(j.camera);  // what the image on screen shows
    if (!preview) {  // the download is always the full image, never a preview
      if (state.downloadUrl) URL.revokeObjectURL(state.downloadUrl);
      state.downloadUrl = URL.createObjectURL(blob);
      $('download').href = state.downloadUrl;
      $('download').download = `${downloadStem(j.model, j.style)}.png`;
      $('download').removeAttribute('aria-disabled');
      renderCompare();  // the side by side follows the model, view and parameters
    }
    $('error').hidden = true;
    const timing = response.headers.get('Server-Timing') || '';
    const total = [...timing.matchAll(/dur=([0-9.]+)/g)].reduce((a, m) => a + Number(m[1]), 0);
    const used = Number(response.headers.get('X-Atelier-Samples') || j.samples);
    const elapsed = performance.now() - sent;
    // The server's cache says so; the browser's (or a CDN's) keeps the headers of the render
    // it stored, but answers sooner than that render took.
    const cached = ['hit', 'revalidated'].includes(response.headers.get('X-Atelier-Cache')) || (total > 0 && elapsed < total);
    $('timing').textContent = `${preview ? 'preview' : `${j.width}x${j.height}`} ` +
      (cached ? `from the cache in ${elapsed.toFixed(0)} ms` : `in ${total.toFixed(0)} ms`) +
      (!preview && used < j.samples ? ` (${used} of ${j.samples} samples: the server's memory budget)` : '');
  } catch (e) {
    if (e.name !== 'AbortError' && generation === state.generation) {
      // No answer at all (the server restarting, the network gone): say so in words, keep
      // trying with growing pauses, and keep the readout on the image still shown.
      state.retryDelay = Math.min(10000, (state.retryDelay || 500) * 2);
      $('error').textContent = `The server is not answering; retrying in ${Math.round(state.retryDelay / 1000)} s.`;
      $('error').hidden = false;
      showReadout(state.shownCamera);
      clearTimeout(state.retryTimer);
      state.retryTimer = setTimeout(() => { if (generation === state.generation) render(preview); }, state.retryDelay);
    }
  } finally {
    if (generation === state.generation) $('spinner').hidden = true;
    if (state.controller === controller) {
      state.inFlight = null;
      if (preview) adaptPreview(performance.now() - sent);
      const next = state.pending;
      state.pending = null;
      if (next) send(next.preview);
    }
  }
}

// Small previews while something changes continuously; the full image once it settles.
function scheduleRender(continuous) {
  updateCameraReadout();
  clearTimeout(state.settleTimer);
  if (continuous) render(true);
  // Discrete changes (a key, a typed value) render at once; a motion settles for 250 ms.
  state.settleTimer = setTimeout(() => render(false), continuous ? 250 : 0);
}

// A download's file name without its extension: the model's name and the style, "knot-cel".
function downloadStem(model, style) {
  return `${modelName(model).replace(/\.[^.]*$/, '').replace(/[^a-z0-9]+/gi, '-')}-${style}`;
}

// The readout of the image on screen (after a failed render, not of the view asked for);
// none when no image is shown.
function showReadout(camera) {
  if (!camera) { $('camera-readout').textContent = ''; return; }
  $('camera-readout').textContent = `azimuth ${camera.azimuth.toFixed(0)}°, elevation ${camera.elevation.toFixed(0)}°, distance ${camera.distance.toFixed(2)}`;
}

// The readout of the view being asked for (live while dragging).
function updateCameraReadout() {
  showReadout(state.camera);
}

// The CLI's named views (README: front 0/0, back 180/0, left -90/0, right 90/0, top and bottom
// +-89 here, where the orbit stops; iso 45/35.26) at the framing distance; reset is the view a
// page opens with.
const kNamedViews = {
  front: [0, 0], back: [180, 0], left: [-90, 0], right: [90, 0], top: [0, 89], bottom: [0, -89], iso: [45, 35.26],
  reset: [kDefaultCamera.azimuth, kDefaultCamera.elevation],
};

function showNamedView(name) {
  const [azimuth, elevation] = kNamedViews[name];
  Object.assign(state.camera, { azimuth, elevation, distance: name === 'reset' ? kDefaultCamera.distance : 1 });
  scheduleRender(false);
}

function orbit(dAzimuth, dElevation) {
  const c = state.camera;
  c.azimuth = ((c.azimuth + dAzimuth) % 360 + 540) % 360 - 180;
  c.elevation = Math.max(-89, Math.min(89, c.elevation + dElevation));
}

function zoom(factor) {
  state.camera.distance = Math.max(0.2, Math.min(5, state.camera.distance * factor));
}

function setupViewport() {
  const v = $('viewport');
  const hideHint = () => { $('hint').hidden = true; };
  for (const type of ['pointerdown', 'wheel', 'keydown']) v.addEventListener(type, hideHint, { once: true, passive: true });
  const pointers = new Map();
  let pinch = 0;
  v.addEventListener('pointerdown', (e) => {
    v.setPointerCapture(e.pointerId);
    pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    v.classList.add('dragging');
    v.focus();
  });
  v.addEventListener('pointermove', (e) => {
    const last = pointers.get(e.pointerId);
    if (!last) return;
    if (pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      const before = Math.hypot(a.x - b.x, a.y - b.y);
      pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
      const [c, d] = [...pointers.values()];
      const after = Math.hypot(c.x - d.x, c.y - d.y);
      if (pinch && before > 0) zoom(before / after);
      pinch = after;
    } else {
      orbit(-(e.clientX - last.x) * 0.5, (e.clientY - last.y) * 0.5);
      pointers.set(e.pointerId, { x: e.clientX, y: e.clientY });
    }
    scheduleRender(true);
  });
  const end = (e) => {
    pointers.delete(e.pointerId);
    pinch = 0;
    if (!pointers.size) v.classList.remove('dragging');
  };
  v.addEventListener('pointerup', end);
  v.addEventListener('pointercancel', end);
  v.addEventListener('wheel', (e) => {
    e.preventDefault();
    zoom(e.deltaY > 0 ? 1.1 : 1 / 1.1);
    scheduleRender(true);
  }, { passive: false });
  v.addEventListener('keydown', (e) => {
    const step = e.shiftKey ? 15 : 5;
    const keys = { ArrowLeft: () => orbit(-step, 0), ArrowRight: () => orbit(step, 0), ArrowUp: () => orbit(0, step),
                   ArrowDown: () => orbit(0, -step), '+': () => zoom(1 / 1.1), '=': () => zoom(1 / 1.1), '-': () => zoom(1.1) };
    if (keys[e.key]) {
      e.preventDefault();
      keys[e.key]();
      // Paced like a drag: previews while keys come, the full image once they stop (four
      // presses once sent four full renders, and a held key queued them).
      scheduleRender(true);
    }
  });
}

// Side by side: every chosen style of the current model, view, light, size and background;
// the current style's tile carries its changed parameters. While open it follows each new
// full image (one request per tile in flight, the older dropped by the server), marks the
// current style and closes with its button or Escape.
function compareNames() {
  return [...document.querySelectorAll('#compare-styles input:checked')].map((x) => x.value);
}

function openCompare() {
  $('compare-box').hidden = false;
  renderCompare();
  // Its top at the top of the window: the tiles fill in below (with 'nearest' the empty box
  // was scrolled to and the tiles then grew below the fold).
  $('compare-box').scrollIntoView({ block: 'start' });
}

function closeCompare() {
  $('compare-box').hidden = true;
  $('compare-grid').replaceChildren();
  for (const c of state.compareControllers || []) c.abort();
  state.compareControllers = [];
}

function compareTile(name) {
  const grid = $('compare-grid');
  let fig = grid.querySelector(`figure[data-style="${CSS.escape(name)}"]`);
  if (fig) return fig;
  fig = document.createElement('figure');
  fig.tabIndex = 0;
  fig.dataset.style = name;
  // Titled as the style picker names it ("Comic (bold ink, two bands)"), not by its id.
  const { style, preset } = styleInfo(name) || {};
  const title = (preset || style || {}).title || name;
  const img = document.createElement('img');
  img.alt = `${title} render`;
  const cap = document.createElement('figcaption');
  cap.textContent = title;
  fig.dataset.title = title;
  fig.append(img, cap);
  const choose = () => {
    $('style').value = name;
    buildParamControls();
    render(false);
  };
  fig.addEventListener('click', choose);
  fig.addEventListener('keydown', (e) => { if (e.key === 'Enter') choose(); });
  grid.append(fig);
  return fig;
}

async function renderCompare() {
  if ($('compare-box').hidden) return;
  const names = compareNames();
  for (const fig of [...$('compare-grid').children]) if (!names.includes(fig.dataset.style)) fig.remove();
  for (const c of state.compareControllers || []) c.abort();
  state.compareControllers = [];
  const current = $('style').value;
  const base = job(false);
  // Tiles of about 260 CSS pixels, sharp at this screen's pixel ratio, in the image's aspect.
  const tile = Math.round(Math.min(260 * (window.devicePixelRatio || 1), base.width));
  const height = Math.max(16, Math.round((tile * base.height) / base.width));
  // The tiles take their size before their images arrive, so the box can be scrolled to.
  $('compare-grid').style.setProperty('--tile-aspect', `${tile} / ${height}`);
  await Promise.all(names.map(async (name) => {
    const fig = compareTile(name);
    fig.setAttribute('aria-current', String(name === current));
    const body = { ...base, style: name, width: tile, height, samples: Math.min(base.samples, 2) };
    if (name !== current) delete body.params;  // another style: its own defaults
    const controller = new AbortController();
    state.compareControllers.push(controller);
    try {
      const r = await fetchJob('/api/v1/render', body, {
        signal: controller.signal, headers: { 'X-Atelier-Stream': `${state.stream}-${name}` },
      });
      const img = fig.querySelector('img'), cap = fig.querySelector('figcaption');
      if (r.ok) {
        if (img.src.startsWith('blob:')) URL.revokeObjectURL(img.src);
        img.src = URL.createObjectURL(await r.blob());
        img.dataset.azimuth = String(base.camera.azimuth);
        img.dataset.model = base.model;
        cap.textContent = fig.dataset.title;
      } else if (r.status !== 409) {
        cap.textContent = `${fig.dataset.title}: ${await errorMessage(r)}`;
      }
    } catch (e) {
      if (e.name !== 'AbortError') fig.querySelector('figcaption').textContent = `${fig.dataset.title}: ${e.message}`;
    }
  }));
}

// One turn of the current view as an animated WebP (24 frames at half size, 12 per second,
// lossy at quality 80: a preview, an eighth of the lossless size for the sample crate):
// the server renders the frames on its queue and answers with the animation.
async function turntable() {
  const fig = $('turntable'), img = $('turntable-image'), cap = $('turntable-caption');
  fig.hidden = false;
  fig.scrollIntoView({ block: 'nearest' });
  cap.textContent = 'Rendering 24 frames...';
  const model = $('model').value;
  state.turntableModel = model;
  const body = job(false);
  body.width = Math.round(body.width / 2);
  body.height = Math.round(body.height / 2);
  body.samples = 1;
  const started = performance.now();
  const r = await fetchJob('/api/v1/turntable', { ...body, frames: 24, fps: 12, quality: 80 });
  if (!r.ok) {
    img.removeAttribute('src');
    cap.textContent = `Turntable: ${await errorMessage(r)}`;
    return;
  }
  const blob = await r.blob();
  if (state.turntableModel !== model || fig.hidden) return;  // closed, or another model since
  if (img.src.startsWith('blob:')) URL.revokeObjectURL(img.src);
  img.src = URL.createObjectURL(blob);
  const link = $('turntable-download');
  link.href = img.src;
  link.download = `${downloadStem(model, body.style)}-turntable.webp`;
  link.removeAttribute('aria-disabled');
  cap.textContent = `24 frames, ${(blob.size / 1024).toFixed(0)} KB, ${((performance.now() - started) / 1000).toFixed(1)} s`;
  fig.scrollIntoView({ block: 'nearest' });
}

// Hides the turntable and lets its animation go (its close button, and a change of model:
// the turn of the previous model must not stay on screen).
function closeTurntable() {
  const fig = $('turntable'), img = $('turntable-image'), link = $('turntable-download');
  fig.hidden = true;
  state.turntableModel = null;
  if (img.src.startsWith('blob:')) URL.revokeObjectURL(img.src);
  img.removeAttribute('src');
  link.removeAttribute('href');
  link.setAttribute('aria-disabled', 'true');
}

// Uploads a model with its files (or a .zip of them) in one request; the server says what is
// wrong with it in words meant for people, shown as they are.
function upload(files) {
  files = [...files];
  if (!files.length) return;
  const bar = $('upload-progress');
  bar.hidden = false;
  bar.value = 0;
  const form = new FormData();
  for (const f of files) form.append('file', f, f.name);
  const xhr = new XMLHttpRequest();
  xhr.open('POST', '/api/v1/models');
  xhr.upload.onprogress = (e) => { if (e.lengthComputable) bar.value = (100 * e.loaded) / e.total; };
  xhr.onload = async () => {
    bar.hidden = true;
    if (xhr.status === 201) {
      const model = JSON.parse(xhr.responseText);
      state.modelInfo.set(model.id, model);
      closeTurntable();
      await loadModels(model.id);
      showModelInfo();
      render(false);
    } else {
      let message = `The upload failed (HTTP ${xhr.status}).`;
      try { message = JSON.parse(xhr.responseText).error.message; } catch {}
      // The server's message often starts with the file it is about: say the name once.
      const names = files.map((f) => f.name);
      const about = names.find((n) => message.startsWith(`${n}: `));
      showError(`Upload of ${names.join(', ')}: ${about ? message.slice(about.length + 2) : message}`);
    }
  };
  xhr.onerror = () => { bar.hidden = true; showError('The upload did not reach the server.'); };
  xhr.send(form);
}

function showError(message) {
  $('error').textContent = message;
  $('error').hidden = false;
}

function modelName(id) {
  const m = state.models.find((x) => x.id === id);
  return m ? m.name : id;
}

// Format, size, materials, textures found and missing, and the importer's warnings of the
// selected model (GET /api/v1/models/{id}, once per model).
async function showModelInfo() {
  const id = $('model').value;
  const box = $('model-info');
  let info = state.modelInfo.get(id);
  if (!info) {
    const r = await fetch(`/api/v1/models/${id.split('/').map(encodeURIComponent).join('/')}`);
    if ($('model').value !== id) return;
    if (!r.ok) {
      box.replaceChildren();
      return;
    }
    info = await r.json();
    state.modelInfo.set(id, info);
  }
  const facts = [
    ['Format', `${(info.format || '?').toUpperCase()}, ${(info.bytes / 1024).toFixed(info.bytes < 10240 ? 1 : 0)} KB`],
    ['Triangles', Number(info.triangles).toLocaleString('en') + (info.skipped_primitives > 0
      ? ` (${Number(info.skipped_primitives).toLocaleString('en')} points, lines or degenerate faces skipped)` : '')],
    ['Meshes', `${info.meshes}${info.instances > info.meshes ? ` (${info.instances} placed)` : ''}`],
    ['Materials', String(info.materials.length)],
    ['Textures', `${info.textures.found} found, ${info.textures.missing} missing`],
  ];
  const missing = info.textures.list.filter((t) => !t.found).map((t) => t.reference);
  box.replaceChildren();
  const add = (term, value, warn) => {
    const dt = document.createElement('dt');
    dt.textContent = term;
    const dd = document.createElement('dd');
    dd.textContent = value;
    if (warn) dd.className = 'warn';
    box.append(dt, dd);
  };
  if (info.bounds) {
    // The extent in the model's own units (what `atelier info` calls bounds).
    const size = info.bounds.max.map((v, i) => v - info.bounds.min[i]);
    facts.push(['Size', size.map((v) => Number(v.toPrecision(4)).toLocaleString('en')).join(' × ') + ' units']);
  }
  const clips = info.animations || [];
  const clipCount = clips.length + (info.unlisted_animations || 0);
  facts.push(['Animations', clipCount === 0 ? 'none' : `${clipCount} ${clipCount === 1 ? 'clip' : 'clips'} (shown in the rest pose): ` +
    clips.slice(0, 6).map((c) => `${c.name || '(unnamed)'} ${Number(c.duration_s.toFixed(2))} s`).join(', ') +
    (clipCount > 6 ? `, and ${clipCount - 6} more` : '')]);
  if (info.skins && info.skins.meshes > 0)
    facts.push(['Skins', `${info.skins.meshes} ${info.skins.meshes === 1 ? 'mesh' : 'meshes'}, ${info.skins.joints} joints`]);
  if (info.morph_targets > 0) facts.push(['Morph targets', String(info.morph_targets)]);
  for (const [t, v] of facts) add(t, v);
  // Each material: its maps, alpha mode and whether it is unlit (what the styles will use).
  for (const m of info.materials.slice(0, 12)) {
    const traits = [m.alpha_mode !== 'opaque' ? m.alpha_mode : '', m.unlit ? 'unlit' : '',
      m.double_sided === false ? 'single-sided' : ''].filter(Boolean);
    const maps = (m.maps || []).map((k) => k.replace('_', ' '));
    add(m.name || '(unnamed)', [maps.length ? maps.join(', ') : 'no maps', ...traits].join('; '));
  }
  if (info.materials.length > 12) add('', `and ${info.materials.length - 12} more materials`);
  if (missing.length) add('Missing', missing.join(', '), true);
  for (const w of info.warnings || []) add('Warning', w, true);
}

async function loadModels(select) {
  const models = await (await fetch('/api/v1/models')).json();
  state.models = models.models;
  const sel = $('model');
  const shipped = document.createElement('optgroup');
  shipped.label = 'Models';
  const uploaded = document.createElement('optgroup');
  uploaded.label = 'Uploaded';
  for (const m of models.models) {
    // Two uploads of one name differ by content: the short hash tells them apart.
    const twin = models.models.filter((x) => x.name === m.name).length > 1;
    const label = m.uploaded && twin ? `${m.name} (${m.id.slice(8, 14)})` : m.name;
    (m.uploaded ? uploaded : shipped).append(new Option(label, m.id));
  }
  sel.replaceChildren(...[shipped, uploaded].filter((g) => g.children.length));
  if (select) sel.value = select;
  $('upload-box').hidden = !models.uploads;
}

async function copy(text, button) {
  try {
    await navigator.clipboard.writeText(text);
    button.textContent = 'Copied';
  } catch {
    button.textContent = 'Select the text below';
    $('curl').closest('details').open = true;
  }
  const labels = { 'copy-curl': 'Copy curl', 'copy-json': 'Copy JSON', 'copy-link': 'Copy link' };
  setTimeout(() => { button.textContent = labels[button.id]; }, 1500);
}

// The server's own limits: the size inputs' bounds, the samples offered, and a line saying them.
function applyLimits(limits) {
  if (limits) state.limits = limits;
  const l = state.limits;
  for (const id of ['width', 'height']) $(id).max = l.max_side;
  for (const o of [...$('samples').options]) o.disabled = Number(o.value) > l.max_samples;
  $('limits').textContent = `This server renders up to ${l.max_side} px a side and ` +
    `${(l.max_pixels / 1e6).toFixed(1)} million pixels, with at most ${l.max_samples} samples` +
    (l.uploads ? `; uploads up to ${l.max_upload_mb} MB.` : '.');
}

// Files dropped on the image are uploaded together (a model with its .bin, .mtl, textures).
function setupDrop() {
  const v = $('viewport');
  const accepts = (e) => !$('upload-box').hidden && [...(e.dataTransfer?.types || [])].includes('Files');
  v.addEventListener('dragover', (e) => {
    if (!accepts(e)) return;
    e.preventDefault();
    e.dataTransfer.dropEffect = 'copy';
    v.classList.add('dropping');
  });
  v.addEventListener('dragleave', () => v.classList.remove('dropping'));
  v.addEventListener('drop', (e) => {
    v.classList.remove('dropping');
    if (!accepts(e)) return;
    e.preventDefault();
    upload(e.dataTransfer.files);
  });
}

async function main() {
  const [health, schema] = await Promise.all([fetch('/api/v1/health').then((r) => r.json()), fetch('/api/v1/styles').then((r) => r.json())]);
  state.schema = schema;
  $('gl-info').textContent = `${health.gl.renderer} · ${health.workers} worker(s)`;
  applyLimits(health.limits);
  await loadModels();
  const styleSel = $('style');
  const styles = document.createElement('optgroup');
  styles.label = 'Styles';
  for (const s of schema.styles) styles.append(new Option(s.title || s.name, s.name));
  const presets = document.createElement('optgroup');
  presets.label = 'Presets';
  for (const p of schema.presets) presets.append(new Option(p.title || p.name, p.name));
  styleSel.append(styles, presets);
  styleSel.value = schema.styles.some((s) => s.name === 'cel') ? 'cel' : schema.styles[0].name;
  for (const item of [...schema.styles, ...schema.presets]) {
    const label = document.createElement('label');
    const box = document.createElement('input');
    box.type = 'checkbox';
    box.value = item.name;
    box.checked = schema.styles.some((s) => s.name === item.name);
    box.addEventListener('change', renderCompare);
    label.append(box, ' ' + (item.title || item.name));
    $('compare-styles').append(label);
  }
  buildParamControls();
  applyQuery(new URLSearchParams(location.search));  // a reload or a shared link
  setupViewport();
  setupDrop();
  styleSel.addEventListener('change', () => { buildParamControls(); render(false); });
  $('model').addEventListener('change', () => { closeTurntable(); showModelInfo(); render(false); });
  // Typing a width or height chooses a custom size; "fit" follows the window.
  for (const id of ['width', 'height']) $(id).addEventListener('input', () => { $('size-mode').value = 'custom'; });
  for (const id of ['size-mode', 'width', 'height', 'background', 'transparent', 'samples', 'seed', 'light_azimuth',
    'light_elevation', 'light_intensity', 'ambient', 'fov', 'ortho']) $(id).addEventListener('change', () => render(false));
  let resized = null;
  window.addEventListener('resize', () => {
    clearTimeout(resized);
    if ($('size-mode').value === 'fit') resized = setTimeout(() => render(false), 300);
  });
  $('reset').addEventListener('click', () => { buildParamControls(); render(false); });
  $('compare').addEventListener('click', openCompare);
  $('compare-close').addEventListener('click', closeCompare);
  document.addEventListener('keydown', (e) => { if (e.key === 'Escape' && !$('compare-box').hidden) closeCompare(); });
  $('spin').addEventListener('click', turntable);
  $('turntable-close').addEventListener('click', closeTurntable);
  for (const b of document.querySelectorAll('#views button')) b.addEventListener('click', () => showNamedView(b.dataset.view));
  $('upload').addEventListener('change', (e) => { upload(e.target.files); e.target.value = ''; });
  $('copy-curl').addEventListener('click', (e) => copy($('curl').textContent, e.target));
  $('copy-json').addEventListener('click', (e) => copy($('json').textContent, e.target));
  $('copy-link').addEventListener('click', (e) => copy(location.href, e.target));
  const syncBackground = () => { $('background').disabled = $('transparent').checked; };
  $('transparent').addEventListener('change', syncBackground);
  syncBackground();
  updateCameraReadout();
  showModelInfo();
  // A small preview first (the full image of a heavy model takes seconds on a CPU server),
  // then the full image as soon as the preview is in.
  send(true);
  state.pending = { preview: false };
}

main().catch((e) => {
  $('error').textContent = `Cannot reach the server: ${e.message}`;
  $('error').hidden = false;
});
