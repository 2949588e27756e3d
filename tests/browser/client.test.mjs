// Browser tests of the web client: a real `atelier serve` on a loopback port, Debian's
// chromium driven by playwright-core. Screenshots go to OUTPUT_DIR.
//
//   node client.test.mjs ATELIER_BINARY MODELS_DIR OUTPUT_DIR
//
// The page is the client embedded in the binary. ATELIER_TEST_WEB_DIR=DIR (the source tree's
// web/, say) serves DIR's index.html, app.js and style.css instead, through a small proxy in
// front of the server (not page.route, which turns the browser's HTTP cache off): for trying
// a client change without rebuilding the binary.
import { spawn, execFile } from 'node:child_process';
import { mkdirSync, readFileSync, rmSync } from 'node:fs';
import { createServer, request as httpRequest, Agent } from 'node:http';
import { dirname, extname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import assert from 'node:assert/strict';
import { chromium } from 'playwright-core';

const [binary, modelsDir, outputDir] = process.argv.slice(2);
if (!binary || !modelsDir || !outputDir) {
  console.error('usage: node client.test.mjs ATELIER_BINARY MODELS_DIR OUTPUT_DIR');
  process.exit(2);
}
mkdirSync(outputDir, { recursive: true });

function startServer() {
  return new Promise((resolve, reject) => {
    const data = join(outputDir, 'data');
    rmSync(data, { recursive: true, force: true });
    const child = spawn(binary, ['serve', '--port', '0', '--drain-delay', '0', '--models', modelsDir, '-q', '--allow-upload', '--data-dir', data],
      { stdio: ['ignore', 'pipe', 'inherit'] });
    let out = '';
    const timer = setTimeout(() => reject(new Error('server did not start: ' + out)), 60000);
    child.stdout.on('data', (d) => {
      out += d;
      const m = out.match(/http:\/\/127\.0\.0\.1:(\d+)\//);
      if (m) {
        clearTimeout(timer);
        resolve({ child, url: `http://127.0.0.1:${m[1]}` });
      }
    });
    child.on('exit', (code) => reject(new Error(`server exited with ${code}: ${out}`)));
  });
}

// Serves webDir's static files and passes everything else to the server (aborts included).
function startWebProxy(webDir, upstream) {
  const target = new URL(upstream);
  const agent = new Agent({ keepAlive: true });
  const types = { '.html': 'text/html; charset=utf-8', '.js': 'text/javascript; charset=utf-8', '.css': 'text/css; charset=utf-8' };
  const proxy = createServer((req, res) => {
    const path = new URL(req.url, upstream).pathname;
    if (req.method === 'GET' && ['/', '/index.html', '/app.js', '/style.css'].includes(path)) {
      const name = path === '/' ? 'index.html' : path.slice(1);
      res.writeHead(200, { 'Content-Type': types[extname(name)], 'Cache-Control': 'no-cache' });
      res.end(readFileSync(join(webDir, name)));
      return;
    }
    const up = httpRequest({ host: target.hostname, port: target.port, method: req.method, path: req.url, headers: req.headers, agent },
      (answer) => { res.writeHead(answer.statusCode, answer.headers); answer.pipe(res); });
    up.on('error', () => res.destroy());
    res.on('close', () => { if (!res.writableFinished) up.destroy(); });
    req.pipe(up);
  });
  return new Promise((resolve) => proxy.listen(0, '127.0.0.1', () => resolve({ proxy, url: `http://127.0.0.1:${proxy.address().port}` })));
}

const results = [];
async function test(name, fn) {
  const start = Date.now();
  try {
    await fn();
    results.push({ name, ok: true });
    console.log(`ok    ${name} (${Date.now() - start} ms)`);
  } catch (e) {
    results.push({ name, ok: false });
    console.log(`FAIL  ${name}: ${e.stack || e}`);
  }
}

const pathOf = (r) => new URL(r.url()).pathname;

// The job of a render or turntable request: its POST body, or its GET query read back into a
// job document (numbers as numbers, p.NAME typed by the published schema).
function jobOf(request) {
  if (request.method() === 'POST') return JSON.parse(request.postData());
  return jobFromQuery(new URL(request.url()).searchParams);
}

const paramTypes = new Map();  // style or preset name -> Map(parameter -> type), from GET /api/v1/styles
function jobFromQuery(query) {
  const job = {}, camera = {}, light = {}, params = {};
  for (const [k, v] of query) {
    if (k.startsWith('p.')) params[k.slice(2)] = v;
    else if (['azimuth', 'elevation', 'distance', 'fov', 'margin'].includes(k)) camera[k] = Number(v);
    else if (k === 'ortho') camera.ortho = v === 'true' || v === '1';
    else if (['fit', 'view', 'orbit'].includes(k)) camera[k] = v;
    else if (k.startsWith('light_')) light[k.slice('light_'.length)] = Number(v);
    else if (k === 'ambient') light.ambient = Number(v);
    else if (['width', 'height', 'samples', 'seed', 'frames', 'fps', 'quality'].includes(k)) job[k] = Number(v);
    else job[k] = v;
  }
  if (Object.keys(camera).length) job.camera = camera;
  if (Object.keys(light).length) job.light = light;
  if (Object.keys(params).length) {
    const types = paramTypes.get(job.style) || new Map();
    job.params = {};
    for (const [k, v] of Object.entries(params)) {
      const type = types.get(k);
      job.params[k] = type === 'number' || type === 'integer' ? Number(v)
        : type === 'boolean' ? v === 'true' || v === '1'
        : type === 'number_list' ? (v === '' ? [] : v.split(',').map(Number)) : v;
    }
  }
  return job;
}

// Waits for the next full-size render request (samples > 1 or not a preview) and its response.
async function nextRender(page, trigger, predicate = () => true) {
  const response = page.waitForResponse((r) => {
    if (pathOf(r) !== '/api/v1/render') return false;
    // The view's own stream ("view-<id>"); compare tiles are on "view-<id>-<style>".
    if (!/^view-[a-z0-9]+$/.test(r.request().headers()['x-atelier-stream'] || '')) return false;
    const body = jobOf(r.request());
    return body.samples !== 1 && predicate(body);
  }, { timeout: 60000 });
  await trigger();
  const r = await response;
  return { job: jobOf(r.request()), response: r };
}

// The server's count of the render requests it answered (GET /metrics).
async function serverRenders() {
  const text = await (await fetch(serverUrl + '/metrics')).text();
  return [...text.matchAll(/^atelier_http_requests_total\{route="\/api\/v1\/render",[^}]*\} (\d+)/gm)]
    .reduce((a, m) => a + Number(m[1]), 0);
}

// Decodes the displayed image in the page and reports colour statistics.
async function imageStats(page) {
  await page.waitForFunction(() => document.getElementById('render').complete && document.getElementById('render').naturalWidth > 0);
  return page.evaluate(() => {
    const img = document.getElementById('render');
    const c = document.createElement('canvas');
    c.width = img.naturalWidth;
    c.height = img.naturalHeight;
    const g = c.getContext('2d');
    g.drawImage(img, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    let maxChroma = 0, dark = 255, distinct = new Set();
    for (let i = 0; i < d.length; i += 4) {
      maxChroma = Math.max(maxChroma, Math.max(d[i], d[i + 1], d[i + 2]) - Math.min(d[i], d[i + 1], d[i + 2]));
      dark = Math.min(dark, d[i]);
      if (distinct.size < 5000) distinct.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
    }
    return { width: c.width, height: c.height, maxChroma, dark, colours: distinct.size };
  });
}

const { child: server, url: serverUrl } = await startServer();
const webDir = process.env.ATELIER_TEST_WEB_DIR;
const web = webDir ? await startWebProxy(webDir, serverUrl) : null;
if (web) console.log(`      the page's files come from ${webDir}`);
const url = web ? web.url : serverUrl;
{
  const schema = await (await fetch(serverUrl + '/api/v1/styles')).json();
  for (const s of schema.styles) paramTypes.set(s.name, new Map(s.params.map((p) => [p.name, p.type])));
  for (const p of schema.presets) paramTypes.set(p.name, paramTypes.get(p.style));
}
const browser = await chromium.launch({
  executablePath: '/usr/bin/chromium',
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],
});
// Every render, sheet and turntable request a page of these tests makes, however it was made.
const renderRequests = [];
async function newContext(options) {
  const ctx = await browser.newContext(options);
  ctx.on('request', (r) => {
    if (['/api/v1/render', '/api/v1/sheet', '/api/v1/turntable'].includes(pathOf(r)))
      renderRequests.push({ method: r.method(), url: r.url(), stream: r.headers()['x-atelier-stream'] });
  });
  return ctx;
}
const context = await newContext({ viewport: { width: 1280, height: 900 } });
const page = await context.newPage();
const consoleErrors = [];
page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
page.on('pageerror', (e) => consoleErrors.push(e.message));

try {
  await test('the page is the client in web/ (a stale binary would test an older one)', async () => {
    const source = webDir || join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'web');
    for (const name of ['app.js', 'index.html', 'style.css']) {
      const served = Buffer.from(await (await fetch(`${url}/${name}`)).arrayBuffer());
      assert.ok(served.equals(readFileSync(join(source, name))),
        `the server's ${name} is not ${join(source, name)}: rebuild, or set ATELIER_TEST_WEB_DIR to test the source's`);
    }
  });

  let first;
  await test('page loads, lists styles and models, renders, no console errors', async () => {
    const early = [];
    const onRequest = (r) => { if (pathOf(r) === '/api/v1/render') early.push(jobOf(r)); };
    page.on('request', onRequest);
    first = await nextRender(page, () => page.goto(url + '/'));
    page.off('request', onRequest);
    assert.equal(first.response.status(), 200);
    // The first thing on screen is a small preview, then the full image (not an empty box).
    assert.ok(early.length >= 2 && early[0].samples === 1 && early[0].width < first.job.width,
      `the first request was not a preview: ${JSON.stringify(early.map((j) => [j.width, j.samples]))}`);
    // How to move the camera, until the first move.
    assert.ok(await page.isVisible('#hint'), 'no hint on first load');
    assert.match(await page.textContent('#hint'), /drag to orbit/i);
    const styles = await page.$$eval('#style option', (o) => o.map((x) => x.value));
    const schema = await (await fetch(url + '/api/v1/styles')).json();
    for (const s of [...schema.styles, ...schema.presets]) assert.ok(styles.includes(s.name), `style ${s.name} missing`);
    const models = await page.$$eval('#model option', (o) => o.map((x) => x.value));
    for (const m of ['knot.obj', 'gear.obj', 'crate.gltf']) assert.ok(models.includes(m), `model ${m} missing`);
    const controls = await page.$$eval('#params .param', (p) => p.length);
    assert.equal(controls, schema.styles.find((s) => s.name === 'cel').params.length);
    await page.waitForFunction(() => document.getElementById('render').naturalWidth > 0);
    assert.deepEqual(consoleErrors, []);
    await page.screenshot({ path: join(outputDir, 'desktop.png') });
  });

  await test('choosing a style renders in that style (request and decoded image)', async () => {
    const { job, response } = await nextRender(page, () => page.selectOption('#style', 'pencil'), (b) => b.style === 'pencil');
    assert.equal(response.status(), 200);
    assert.equal(response.headers()['content-type'], 'image/png');
    await page.waitForFunction(() => document.getElementById('render').dataset.style === 'pencil');
    const stats = await imageStats(page);
    assert.equal(stats.width, job.width);
    assert.ok(stats.maxChroma <= 2, `pencil image is not greyscale (chroma ${stats.maxChroma})`);
    assert.ok(stats.dark > 20 && stats.dark < 160, `pencil darkest value ${stats.dark}`);
    const cel = await nextRender(page, () => page.selectOption('#style', 'gooch'), (b) => b.style === 'gooch');
    assert.equal(cel.response.status(), 200);
    await page.waitForFunction(() => document.getElementById('render').dataset.style === 'gooch');
    assert.ok((await imageStats(page)).maxChroma > 60, 'gooch image has no warm/cool colour');
  });

  await test('dragging orbits the camera; previews while dragging, full size after', async () => {
    const before = JSON.parse(await page.textContent('#json')).camera;
    const box = await page.locator('#viewport').boundingBox();
    const previews = [];
    const listener = (r) => { if (pathOf(r) === '/api/v1/render') previews.push(jobOf(r)); };
    page.on('request', listener);
    const sizes = [];
    const measure = async () => { const b = await page.locator('#viewport').boundingBox(); sizes.push([b.width, b.height]); };
    await measure();
    const { job } = await nextRender(page, async () => {
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      await page.mouse.down();
      for (let i = 1; i <= 8; ++i) {
        await page.mouse.move(box.x + box.width / 2 + i * 15, box.y + box.height / 2 + i * 4);
        await page.waitForTimeout(40);  // previews arrive and are shown
        await measure();
      }
      await page.mouse.up();
    });
    await measure();
    // A steady box: previews are scaled into it, nothing below moves.
    for (const [w, h] of sizes) assert.ok(Math.abs(w - sizes[0][0]) <= 1 && Math.abs(h - sizes[0][1]) <= 1,
      `the image box changed size during the drag: ${JSON.stringify(sizes)}`);
    page.off('request', listener);
    assert.notEqual(job.camera.azimuth, before.azimuth, 'azimuth unchanged by dragging');
    assert.notEqual(job.camera.elevation, before.elevation, 'elevation unchanged by dragging');
    const small = previews.filter((p) => p.samples === 1);
    assert.ok(small.length >= 1, 'no preview requests while dragging');
    assert.ok(small[0].width < job.width, 'previews are not smaller than the final image');
  });

  await test('a fast drag sends at most one preview at a time and skips the views in between', async () => {
    const box = await page.locator('#viewport').boundingBox();
    const open = new Set();  // the requests this drag sent, until they end
    let most = 0, sent = 0;
    const isRender = (r) => pathOf(r) === '/api/v1/render';
    const started = (r) => { if (isRender(r)) { ++sent; open.add(r); most = Math.max(most, open.size); } };
    const ended = (r) => { open.delete(r); };
    page.on('request', started);
    page.on('requestfinished', ended);
    page.on('requestfailed', ended);
    // A heavy style, so that renders take longer than the moves: the pacing is what skips.
    const style = await page.inputValue('#style');
    await nextRender(page, () => page.selectOption('#style', 'watercolor'), (b) => b.style === 'watercolor');
    const moves = 40;
    await nextRender(page, async () => {
      await page.mouse.move(box.x + 40, box.y + box.height / 2);
      await page.mouse.down();
      for (let i = 1; i <= moves; ++i) await page.mouse.move(box.x + 40 + i * 8, box.y + box.height / 2);
      await page.mouse.up();
    });
    for (const [event, f] of [['request', started], ['requestfinished', ended], ['requestfailed', ended]]) page.off(event, f);
    // The final image may start while an aborted preview is still being torn down: two.
    assert.ok(most <= 2, `${most} render requests were in flight at once`);
    assert.ok(sent < moves, `${sent} requests for ${moves} moves: the views in between were sent`);
    console.log(`      ${moves} moves: ${sent} render requests, at most ${most} in flight`);
    await nextRender(page, () => page.selectOption('#style', style), (b) => b.style === style);
  });

  await test('keyboard and wheel change the camera', async () => {
    await page.focus('#viewport');
    assert.equal(await page.isVisible('#hint'), false, 'the hint stayed after the first drag');
    const before = JSON.parse(await page.textContent('#json')).camera;
    const { job } = await nextRender(page, () => page.keyboard.press('ArrowRight'));
    assert.equal(job.camera.azimuth, before.azimuth + 5);
    const box = await page.locator('#viewport').boundingBox();
    await page.mouse.move(box.x + 20, box.y + 20);
    const zoomed = await nextRender(page, () => page.mouse.wheel(0, 200));
    assert.ok(zoomed.job.camera.distance > job.camera.distance, 'wheel did not zoom out');
  });

  await test('controls that do nothing with the current choices are greyed and say why', async () => {
    await nextRender(page, () => page.selectOption('#style', 'cel'), (b) => b.style === 'cel');
    const row = (name) => page.locator(`#param-${name}`).locator('xpath=ancestor::div[contains(@class,"param")][1]');
    const state = async (name) => ({ inactive: (await row(name).getAttribute('class')).includes('inactive'),
      note: (await page.textContent(`#inactive-${name}`)).trim() });
    // Cel's defaults: G-buffer outlines drawn in a darker shade, so line_color does nothing.
    assert.deepEqual(await state('line_color'), { inactive: true,
      note: 'No effect unless outline is facing, or line mode is color and outline is band, depth or gbuffer' });
    assert.deepEqual(await state('line_darken'), { inactive: false, note: '' });
    assert.match(await page.getAttribute('#param-line_color', 'aria-describedby'), /inactive-line_color/);
    await nextRender(page, () => page.selectOption('#param-line_mode', 'color'), (b) => b.params && b.params.line_mode === 'color');
    assert.deepEqual(await state('line_color'), { inactive: false, note: '' });
    assert.equal((await state('line_darken')).inactive, true);
    // No outline: the line controls are all greyed.
    await nextRender(page, () => page.selectOption('#param-outline', 'none'), (b) => b.params && b.params.outline === 'none');
    for (const name of ['line_width', 'line_color', 'edge_threshold']) assert.equal((await state(name)).inactive, true, name);
    await page.locator('#param-outline').scrollIntoViewIfNeeded();
    await page.screenshot({ path: join(outputDir, 'inactive-controls.png') });
    await nextRender(page, () => page.selectOption('#style', 'phong'), (b) => b.style === 'phong');
  });

  await test('a server that does not answer: said in words, retried, the readout kept on the image shown', async () => {
    const ctx = await newContext({ viewport: { width: 1280, height: 900 } });
    const p = await ctx.newPage();
    await nextRender(p, () => p.goto(url + '/?model=knot.obj&azimuth=10'));
    const shown = await p.textContent('#camera-readout');
    let refuse = true;
    await p.route('**/api/v1/render?*', (route) => (refuse ? route.abort('connectionrefused') : route.continue()));
    await p.focus('#viewport');
    await p.keyboard.press('ArrowRight');
    await p.waitForSelector('#error:not([hidden])');
    assert.match(await p.textContent('#error'), /^The server is not answering; retrying in \d+ s\.$/);
    await p.waitForTimeout(600);  // the full image's attempt failed too
    assert.equal(await p.textContent('#camera-readout'), shown, 'the readout shows a view the image does not');
    refuse = false;
    const back = await nextRender(p, async () => {});
    assert.equal(back.job.camera.azimuth, 15);
    await p.waitForSelector('#error', { state: 'hidden' });
    assert.match(await p.textContent('#camera-readout'), /^azimuth 15°/);
    // A model the server cannot read: its error, and not the previous model's image under it.
    await p.route('**/api/v1/render?*', (route) => (new URL(route.request().url()).searchParams.get('model') === 'gear.obj'
      ? route.fulfill({ status: 422, contentType: 'application/json',
        body: JSON.stringify({ error: { code: 'invalid_model', message: 'gear.obj: the file could not be read as OBJ' } }) })
      : route.continue()));
    await p.selectOption('#model', 'gear.obj');
    await p.waitForFunction(() => /could not be read/.test(document.getElementById('error').textContent));
    await p.waitForTimeout(300);
    assert.equal(await p.getAttribute('#render', 'src'), null, "the previous model's image stayed under the error");
    assert.equal(await p.textContent('#timing'), '');
    assert.equal(await p.textContent('#camera-readout'), '');
    await ctx.close();
  });

  await test('keys are paced like a drag: previews while they come, one full image when they stop', async () => {
    await page.focus('#viewport');
    await page.waitForSelector('#spinner[hidden]', { state: 'attached' });
    const seen = [];
    const onRequest = (r) => {
      if (pathOf(r) === '/api/v1/render' && /^view-[a-z0-9]+$/.test(r.headers()['x-atelier-stream'] || ''))
        seen.push(jobOf(r));
    };
    page.on('request', onRequest);
    const before = JSON.parse(await page.textContent('#json')).camera.azimuth;
    const last = nextRender(page, async () => {
      for (let i = 0; i < 4; ++i) { await page.keyboard.press('ArrowRight'); await page.waitForTimeout(40); }
    }, (b) => b.camera.azimuth === ((before + 20 + 540) % 360) - 180);
    await last;
    await page.waitForTimeout(400);
    page.off('request', onRequest);
    const full = seen.filter((j) => j.samples !== 1).length, previews = seen.length - full;
    assert.equal(full, 1, `${full} full renders for four key presses (previews: ${previews})`);
    assert.ok(previews >= 1, 'no preview while the keys came');
  });

  await test('named views and a reset view', async () => {
    const front = await nextRender(page, () => page.click('#views button[data-view="front"]'));
    assert.deepEqual([front.job.camera.azimuth, front.job.camera.elevation, front.job.camera.distance], [0, 0, 1]);
    const iso = await nextRender(page, () => page.click('#views button[data-view="iso"]'));
    assert.deepEqual([iso.job.camera.azimuth, iso.job.camera.elevation], [45, 35.26]);
    const top = await nextRender(page, () => page.click('#views button[data-view="top"]'));
    assert.equal(top.job.camera.elevation, 89);
    await page.focus('#viewport');
    await nextRender(page, () => page.keyboard.press('ArrowLeft'));
    const reset = await nextRender(page, () => page.click('#views button[data-view="reset"]'));
    assert.deepEqual([reset.job.camera.azimuth, reset.job.camera.elevation, reset.job.camera.distance], [30, 20, 1]);
  });

  await test('a view seen before is shown from the browser cache: the same URL, nothing reaches the server', async () => {
    await page.focus('#viewport');
    const a = await nextRender(page, () => page.keyboard.press('ArrowRight'));
    assert.equal(a.response.request().method(), 'GET');
    assert.match(a.response.headers()['cache-control'] || '', /max-age=[1-9]/);
    assert.ok(a.response.headers().etag, 'no ETag on the GET render');
    await nextRender(page, () => page.keyboard.press('ArrowLeft'));
    await page.waitForSelector('#spinner[hidden]', { state: 'attached' });
    await page.evaluate(() => performance.clearResourceTimings());
    // The server's count once nothing is in flight (it counts a request as it answers it).
    let before = -1;
    for (let now = await serverRenders(); now !== before; now = await serverRenders()) {
      before = now;
      await page.waitForTimeout(200);
    }
    const again = await nextRender(page, () => page.keyboard.press('ArrowRight'));
    assert.equal(again.response.url(), a.response.url(), 'the same view is not the same URL');
    assert.equal(again.response.status(), 200);
    // Served by the HTTP cache: no bytes over the network (a 304 would count its headers).
    const entry = await page.waitForFunction((u) => {
      const e = performance.getEntriesByName(u).at(-1);
      return e && e.responseEnd > 0 && { transferSize: e.transferSize, deliveryType: e.deliveryType };
    }, again.response.url());
    const { transferSize, deliveryType } = await entry.jsonValue();
    assert.equal(transferSize, 0, `the repeated view was fetched (${transferSize} bytes, delivery "${deliveryType}")`);
    await page.waitForTimeout(300);
    assert.equal(await serverRenders(), before, 'the repeated view reached the server');
    await page.waitForFunction(() => document.getElementById('render').complete && document.getElementById('render').naturalWidth > 0);
  });

  await test('GET renders are the images POST gives for the same job: parameters of every kind in the query', async () => {
    await nextRender(page, () => page.selectOption('#style', 'cel'), (b) => b.style === 'cel');
    await nextRender(page, async () => { await page.fill('#param-bands', '0.2, 0.6, 1'); await page.dispatchEvent('#param-bands', 'change'); },
      (b) => b.params && String(b.params.bands) === '0.2,0.6,1');
    await nextRender(page, async () => { await page.fill('#param-line_width', '3.5'); await page.dispatchEvent('#param-line_width', 'change'); },
      (b) => b.params && b.params.line_width === 3.5);
    await nextRender(page, () => page.selectOption('#param-outline', 'none'), (b) => b.params && b.params.outline === 'none');
    const { response } = await nextRender(page, async () => { await page.fill('#param-shade_color', '#aa2200'); },
      (b) => b.params && b.params.shade_color === '#aa2200');
    assert.equal(response.status(), 200);
    await page.waitForSelector('#spinner[hidden]', { state: 'attached' });
    const get = response.request();
    assert.equal(get.method(), 'GET');
    const query = new URL(get.url()).searchParams;
    assert.equal(query.get('p.bands'), '0.2,0.6,1');
    assert.equal(query.get('p.line_width'), '3.5');
    assert.equal(query.get('p.outline'), 'none');
    assert.equal(query.get('p.shade_color'), '#aa2200');
    assert.equal(query.get('fit'), 'sphere');
    for (const k of ['model', 'style', 'width', 'height', 'azimuth', 'elevation', 'distance', 'fov', 'light_azimuth',
      'light_elevation', 'light_intensity', 'ambient', 'background', 'samples', 'seed'])
      assert.ok(query.has(k), `${k} is not in the query: ${get.url()}`);
    // The image shown, byte for byte, is what POST answers for the job the query says.
    const shown = Buffer.from(await page.evaluate(async () => [...new Uint8Array(await (await fetch(document.getElementById('download').href)).arrayBuffer())]));
    const post = await fetch(serverUrl + '/api/v1/render', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(jobOf(get)) });
    assert.equal(post.status, 200);
    assert.ok(Buffer.from(await post.arrayBuffer()).equals(shown), 'the POST render of the same job differs from the GET one shown');
    assert.equal(post.headers.get('etag'), response.headers().etag, 'GET and POST are not the same job to the server');
    // The JSON shown is that job; the curl is the GET.
    assert.deepEqual(JSON.parse(await page.textContent('#json')).params, jobOf(get).params);
    await nextRender(page, () => page.click('#reset'), (b) => !b.params);
  });

  await test('stale responses never overwrite newer ones', async () => {
    // Three style switches in a row: the image must end in the last one.
    const last = nextRender(page, async () => {
      await page.selectOption('#style', 'watercolor');
      await page.selectOption('#style', 'cel-thesis-2');
      await page.selectOption('#style', 'phong');
    }, (b) => b.style === 'phong');
    await last;
    await page.waitForTimeout(1500);  // let any older response arrive
    assert.equal(await page.getAttribute('#render', 'data-style'), 'phong');
  });

  await test('an invalid parameter shows the server message, not a broken image', async () => {
    await nextRender(page, () => page.selectOption('#style', 'cel'), (b) => b.style === 'cel');
    const { response } = await nextRender(page, async () => {
      await page.fill('#param-line_width', '99');
      await page.dispatchEvent('#param-line_width', 'change');
    }, (b) => b.params && b.params.line_width === 99);
    assert.equal(response.status(), 400);
    await page.waitForSelector('#error:not([hidden])');
    const message = await page.textContent('#error');
    assert.match(message, /line_width/);
    assert.match(message, /\[0, 24\]/);
    assert.ok(await page.evaluate(() => document.getElementById('render').naturalWidth > 0), 'the previous image was lost');
    await page.screenshot({ path: join(outputDir, 'error.png') });
    await nextRender(page, () => page.click('#reset'));
    await page.waitForSelector('#error[hidden]', { state: 'attached' });
  });

  await test('the copied curl command reproduces the same PNG bytes', async () => {
    const { response } = await nextRender(page, async () => {
      await page.fill('#seed', '7');
      await page.dispatchEvent('#seed', 'change');
    });
    assert.equal(response.status(), 200);
    await page.waitForFunction(() => JSON.parse(document.getElementById('json').textContent).seed === 7);
    await page.waitForSelector('#spinner[hidden]', { state: 'attached' });
    // The bytes the page holds (the blob behind the image and the download link).
    const shown = Buffer.from(await page.evaluate(async () => {
      const blob = await (await fetch(document.getElementById('download').href)).blob();
      return [...new Uint8Array(await blob.arrayBuffer())];
    }));
    const curl = await page.textContent('#curl');
    assert.match(curl, /^curl -s 'http:\/\/127\.0\.0\.1:\d+\/api\/v1\/render\?model=/);
    const file = join(outputDir, 'curl.png');
    rmSync(file, { force: true });
    // Not execFileSync: with ATELIER_TEST_WEB_DIR the proxy that answers it runs in this process.
    await new Promise((resolve, reject) => execFile('bash', ['-c', curl.replace('-o atelier.png', `-o ${file}`)],
      { timeout: 60000 }, (e) => (e ? reject(e) : resolve())));
    assert.ok(readFileSync(file).equals(shown), `curl output (${readFileSync(file).length} bytes) differs from the image in the page (${shown.length} bytes): ${curl}`);
    const json = JSON.parse(await page.textContent('#json'));
    assert.equal(json.seed, 7);
  });

  await test('compare mode shows one labelled image per chosen style; clicking picks it', async () => {
    const chosen = await page.$$eval('#compare-styles input:checked', (x) => x.map((i) => i.value));
    await page.click('#compare');
    await page.waitForFunction((n) => {
      const imgs = [...document.querySelectorAll('#compare-grid img')];
      return imgs.length === n && imgs.every((i) => i.complete && i.naturalWidth > 0);
    }, chosen.length, { timeout: 120000 });
    const labels = await page.$$eval('#compare-grid figcaption', (c) => c.map((x) => x.textContent));
    // Each tile carries the title the style picker shows, not the style's id.
    const schema = await (await fetch(url + '/api/v1/styles')).json();
    const titleOf = (n) => [...schema.styles, ...schema.presets].find((s) => s.name === n).title;
    assert.deepEqual(labels, chosen.map(titleOf));
    // The side by side is on screen, not below the fold: all of it, or (taller than the
    // window) from its top.
    const r = await page.$eval('#compare-box', (e) => { const b = e.getBoundingClientRect(); return { top: b.top, bottom: b.bottom, h: innerHeight }; });
    assert.ok(r.top >= 0 && (r.bottom <= r.h + 1 || r.top < 200), `the side by side is not in view: ${JSON.stringify(r)}`);
    // The window scrolled to the tiles: the controls stay beside them (the README's picture).
    await page.$eval('#compare-box', (e) => e.scrollIntoView({ block: 'end' }));
    await page.screenshot({ path: join(outputDir, 'compare.png') });
    await page.evaluate(() => window.scrollTo(0, 0));
    const { job } = await nextRender(page, () => page.click('#compare-grid figure[data-style="watercolor"]'), (b) => b.style === 'watercolor');
    assert.equal(await page.inputValue('#style'), 'watercolor');
    assert.equal(job.style, 'watercolor');
    await page.click('#compare-close');  // the tests after this one see only the view's renders
  });

  await test('the turntable button shows an animated WebP of the current view', async () => {
    const request = page.waitForRequest((r) => pathOf(r) === '/api/v1/turntable');
    await page.click('#spin');
    const sent = jobOf(await request);
    assert.equal(sent.frames, 24);
    assert.equal(sent.model, await page.inputValue('#model'));
    await page.waitForFunction(() => {
      const i = document.querySelector('#turntable-image');
      return i.complete && i.naturalWidth > 0 && i.src.startsWith('blob:');
    }, null, { timeout: 120000 });
    const width = await page.$eval('#turntable-image', (i) => i.naturalWidth);
    assert.equal(width, Math.round(Number(await page.inputValue('#width')) / 2));
    assert.match(await page.textContent('#turntable-caption'), /^24 frames, \d+ KB/);
    // A GET with the whole job in the query, the same animation POST answers for that job.
    assert.equal(new URL((await request).url()).searchParams.get('frames'), '24');
    const shown = Buffer.from(await page.evaluate(async () => [...new Uint8Array(await (await fetch(document.getElementById('turntable-image').src)).arrayBuffer())]));
    const post = await fetch(serverUrl + '/api/v1/turntable', { method: 'POST', headers: { 'Content-Type': 'application/json' }, body: JSON.stringify(sent) });
    assert.equal(post.status, 200);
    assert.ok(Buffer.from(await post.arrayBuffer()).equals(shown), 'the POST turntable of the same job differs from the GET one shown');
    // On screen, with a download of the animation and a close button.
    const box = await page.$eval('#turntable', (f) => { const r = f.getBoundingClientRect(); return { top: r.top, bottom: r.bottom, height: innerHeight }; });
    assert.ok(box.top < box.height && box.bottom > 0, `the turntable is off screen: ${JSON.stringify(box)}`);
    assert.equal(await page.getAttribute('#turntable-download', 'href'), await page.getAttribute('#turntable-image', 'src'));
    assert.match(await page.getAttribute('#turntable-download', 'download'), /-turntable\.webp$/);
    await page.$eval('#turntable', (f) => f.scrollIntoView());
    await page.screenshot({ path: join(outputDir, 'turntable.png') });
    await page.click('#turntable-close');
    assert.equal(await page.isVisible('#turntable'), false);
    // Another model: the previous model's turn does not stay on screen.
    await page.click('#spin');
    await page.waitForFunction(() => document.getElementById('turntable-image').src.startsWith('blob:'), null, { timeout: 120000 });
    const current = await page.inputValue('#model');
    const next = (await page.$$eval('#model option', (o) => o.map((x) => x.value))).find((m) => m !== current && !m.startsWith('uploads/'));
    await nextRender(page, () => page.selectOption('#model', next), (b) => b.model === next);
    assert.equal(await page.isVisible('#turntable'), false, 'the turntable of the previous model stayed');
    await nextRender(page, () => page.selectOption('#model', current), (b) => b.model === current);
  });

  await test('transparent background shows the checkerboard; download link is the PNG', async () => {
    const { job } = await nextRender(page, () => page.check('#transparent'));
    assert.equal(job.background, 'transparent');
    const href = await page.getAttribute('#download', 'href');
    assert.match(href, /^blob:/);
    assert.match(await page.getAttribute('#download', 'download'), /\.png$/);
  });

  await test('the view lives in the URL: a shared link opens it, changes update it, reload keeps it', async () => {
    const linked = await context.newPage();
    const query = '?model=gear.obj&style=pencil&azimuth=60&elevation=10&distance=1.2&width=320&height=240' +
      '&light_azimuth=20&ambient=0.3&fov=50&ortho=true&p.stroke_scale=1.5';
    const { job } = await nextRender(linked, () => linked.goto(url + '/' + query));
    assert.equal(job.model, 'gear.obj');
    assert.equal(job.style, 'pencil');
    assert.equal(job.camera.azimuth, 60);
    assert.equal(job.camera.elevation, 10);
    assert.equal(job.camera.distance, 1.2);
    assert.equal(job.width, 320);
    assert.deepEqual(job.params, { stroke_scale: 1.5 });
    assert.equal(job.light.azimuth, 20);
    assert.equal(job.light.ambient, 0.3);
    assert.equal(job.camera.fov, 50);
    assert.equal(job.camera.ortho, true);
    assert.equal(await linked.inputValue('#param-stroke_scale'), '1.5');
    // Each control's description is on the page and names it for screen readers.
    const described = await linked.getAttribute('#param-stroke_scale', 'aria-describedby');
    assert.match(await linked.textContent(`#${described}`), /spacing/i);
    // A change is in the address bar (with the API's names), and a reload shows it again.
    await nextRender(linked, () => linked.selectOption('#style', 'cel'), (b) => b.style === 'cel');
    const search = new URLSearchParams(new URL(linked.url()).search);
    assert.equal(search.get('style'), 'cel');
    assert.equal(search.get('model'), 'gear.obj');
    assert.equal(search.get('p.stroke_scale'), null, 'a parameter of the old style stayed in the link');
    const again = await nextRender(linked, () => linked.reload());
    assert.equal(again.job.style, 'cel');
    assert.equal(again.job.camera.azimuth, 60);
    // The server renders the link's query as a GET with the same result (same names).
    const get = await linked.request.get(`${url}/api/v1/render${new URL(linked.url()).search}`);
    assert.equal(get.status(), 200);
    // A link keeps every digit the render used: a distance of 0.909 reopens as 0.909 (it once
    // came back as 0.91, another image), and the reopened page renders the same job.
    const precise = await nextRender(linked, () => linked.goto(url + '/?model=gear.obj&azimuth=12.125&distance=0.909'));
    assert.equal(precise.job.camera.distance, 0.909);
    const kept = new URLSearchParams(new URL(linked.url()).search);
    assert.equal(kept.get('distance'), '0.909', 'the link rounded the distance');
    assert.equal(kept.get('azimuth'), '12.125', 'the link rounded the azimuth');
    const reopened = await nextRender(linked, () => linked.goto(linked.url()));
    assert.deepEqual(reopened.job.camera, precise.job.camera);
    await linked.close();
  });

  await test('download is the shown full image; sizes are not silently changed; dark mode', async () => {
    await nextRender(page, async () => { await page.fill('#seed', '7'); await page.dispatchEvent('#seed', 'change'); });
    const same = await page.evaluate(async () => {
      const bytes = async (u) => new Uint8Array(await (await fetch(u)).arrayBuffer());
      const [a, b] = await Promise.all([bytes(document.getElementById('download').href), bytes(document.getElementById('render').src)]);
      return a.length > 0 && a.length === b.length && a.every((x, i) => x === b[i]);
    });
    assert.ok(same, 'the download is not the image shown');
    // Width 5 is sent as 5 (it used to become 16), and a width the server refuses shows its
    // message naming the width.
    const five = await nextRender(page, async () => { await page.fill('#width', '5'); await page.dispatchEvent('#width', 'change'); });
    assert.equal(five.job.width, 5);
    const failed = page.waitForResponse((r) => pathOf(r) === '/api/v1/render' && r.status() === 400);
    await page.fill('#width', '0');
    await page.dispatchEvent('#width', 'change');
    const r = await failed;
    assert.equal(jobOf(r.request()).width, 0);
    await page.waitForSelector('#error:not([hidden])');
    assert.match(await page.textContent('#error'), /width must be/);
    await nextRender(page, async () => { await page.fill('#width', '640'); await page.dispatchEvent('#width', 'change'); });
    await page.emulateMedia({ colorScheme: 'dark' });
    const bg = await page.evaluate(() => getComputedStyle(document.body).backgroundColor);
    const [rr, gg, bb] = bg.match(/[0-9]+/g).map(Number);
    assert.ok(rr + gg + bb < 3 * 60, `dark mode background is ${bg}`);
    await page.screenshot({ path: join(outputDir, 'dark.png') });
    await page.emulateMedia({ colorScheme: 'light' });
  });

  await test('the render size is the image box times the device pixel ratio, within the server limits', async () => {
    for (const { viewport, deviceScaleFactor } of [{ viewport: { width: 1400, height: 900 }, deviceScaleFactor: 1 },
      { viewport: { width: 390, height: 844 }, deviceScaleFactor: 3 }]) {
      const ctx = await newContext({ viewport, deviceScaleFactor });
      const p = await ctx.newPage();
      const { job } = await nextRender(p, () => p.goto(url + '/'));
      const box = await p.locator('#viewport').boundingBox();
      // The border is 1 CSS pixel each side; rounding gives at most a pixel or two more.
      assert.ok(Math.abs(job.width - (box.width - 2) * deviceScaleFactor) <= 2 * deviceScaleFactor + 2,
        `${viewport.width}px at ${deviceScaleFactor}x: rendered ${job.width} wide for a ${box.width}px box`);
      assert.ok(Math.abs(job.height - (box.height - 2) * deviceScaleFactor) <= 2 * deviceScaleFactor + 2,
        `rendered ${job.height} high for a ${box.height}px box`);
      const limits = (await (await fetch(url + '/api/v1/health')).json()).limits;
      assert.ok(job.width <= limits.max_side && job.width * job.height <= limits.max_pixels);
      if (viewport.width > 1000) assert.ok(box.width > 800, `the box does not fill the desktop (${box.width}px)`);
      // A typed width is a custom size, kept as typed and in the link.
      const custom = await nextRender(p, async () => { await p.fill('#width', '300'); await p.dispatchEvent('#width', 'change'); });
      assert.equal(custom.job.width, 300);
      assert.equal(await p.inputValue('#size-mode'), 'custom');
      assert.equal(new URL(p.url()).searchParams.get('width'), '300');
      await ctx.close();
    }
  });

  await test('parameters come in groups with the advanced ones folded; limits are the server\'s', async () => {
    await nextRender(page, () => page.selectOption('#style', 'cel'), (b) => b.style === 'cel');
    const legends = await page.$$eval('#params fieldset legend', (l) => l.map((x) => x.textContent));
    const schema = await (await fetch(url + '/api/v1/styles')).json();
    const cel = schema.styles.find((s) => s.name === 'cel');
    assert.deepEqual(legends, [...new Set(cel.params.map((p) => p.group))]);
    const advanced = cel.params.find((p) => p.advanced);
    const basic = cel.params.find((p) => !p.advanced);
    assert.ok(!(await page.isVisible(`#param-${advanced.name}`)), `${advanced.name} is not folded away`);
    assert.ok(await page.isVisible(`#param-${basic.name}`), `${basic.name} is hidden`);
    const more = page.locator(`#params fieldset:has(#param-${advanced.name}) summary`);
    await more.click();
    assert.ok(await page.isVisible(`#param-${advanced.name}`), 'opening "More" does not show it');
    const presets = await page.$$eval('#style optgroup[label="Presets"] option', (o) => o.map((x) => x.textContent));
    assert.deepEqual(presets, schema.presets.map((p) => p.title));
    const limits = (await (await fetch(url + '/api/v1/health')).json()).limits;
    assert.match(await page.textContent('#limits'), new RegExp(`up to ${limits.max_side} px a side`));
    assert.match(await page.textContent('#limits'), new RegExp(`at most ${limits.max_samples} samples`));
    assert.equal(await page.getAttribute('#width', 'max'), String(limits.max_side));
  });

  await test('a model panel: format, triangles, materials, textures found and missing', async () => {
    await nextRender(page, () => page.selectOption('#model', 'knot.obj'), (b) => b.model === 'knot.obj');
    await page.waitForFunction(() => /OBJ/.test(document.getElementById('model-info').textContent));
    const facts = await page.$$eval('#model-info dt, #model-info dd', (x) => x.map((e) => e.textContent));
    const info = await (await fetch(url + '/api/v1/models/knot.obj')).json();
    assert.equal(facts[facts.indexOf('Triangles') + 1], info.triangles.toLocaleString('en'));
    assert.ok(facts.includes('Materials') && facts.includes('Textures'), JSON.stringify(facts));
    // What `atelier info` reports is on the panel too: the size (bounds) and the animations.
    const extent = info.bounds.max.map((v, i) => Number((v - info.bounds.min[i]).toPrecision(4)).toLocaleString('en'));
    assert.equal(facts[facts.indexOf('Size') + 1], `${extent.join(' × ')} units`);
    assert.equal(facts[facts.indexOf('Animations') + 1], 'none');
    // An animated file (Assimp's simple_skin, uploaded): its clip, skin and joints.
    await nextRender(page, () => page.setInputFiles('#upload', ['/usr/share/assimp/models/glTF2/simple_skin/simple_skin.gltf']),
      (b) => b.model.endsWith('/simple_skin.gltf'));
    await page.waitForFunction(() => /Skins/.test(document.getElementById('model-info').textContent));
    const skin = await page.$$eval('#model-info dt, #model-info dd', (x) => x.map((e) => e.textContent));
    assert.equal(skin[skin.indexOf('Animations') + 1], '1 clip (shown in the rest pose): (unnamed) 5.5 s');
    assert.equal(skin[skin.indexOf('Skins') + 1], '1 mesh, 2 joints');
  });

  await test('uploads: several files at once, a dropped file, readable names, errors for people', async () => {
    const box = '/usr/share/assimp/models/glTF2/BoxTextured-glTF';
    const uploaded = nextRender(page, () => page.setInputFiles('#upload',
      ['BoxTextured.gltf', 'BoxTextured0.bin', 'CesiumLogoFlat.png'].map((f) => join(box, f))), (b) => b.model.startsWith('uploads/'));
    const { job, response } = await uploaded;
    assert.equal(response.status(), 200);
    assert.match(job.model, /^uploads\/[0-9a-f]{32}\/BoxTextured\.gltf$/);
    assert.equal(await page.$eval('#model', (s) => s.selectedOptions[0].textContent), 'BoxTextured.gltf');
    assert.ok((await page.$$eval('#model optgroup[label="Uploaded"] option', (o) => o.length)) >= 1);
    await page.waitForFunction(() => /1 found, 0 missing/.test(document.getElementById('model-info').textContent));
    // A glTF without its .bin: the message names the missing file, no server path or internals.
    await page.setInputFiles('#upload', [join(box, 'BoxTextured.gltf')]);
    await page.waitForSelector('#error:not([hidden])');
    const message = await page.textContent('#error');
    assert.match(message, /BoxTextured0\.bin/);
    assert.equal(message.split('BoxTextured.gltf').length - 1, 1, `the file's name twice: ${message}`);
    for (const internal of ['uploads/', 'referenced file', 'importer', '/tmp', outputDir]) assert.ok(!message.includes(internal), `"${internal}" in: ${message}`);
    // Dropped on the image: an OBJ without its .mtl renders, and the panel says the .mtl is missing.
    const obj = readFileSync('/usr/share/assimp/models/OBJ/spider.obj').toString('base64');
    const transfer = await page.evaluateHandle((b64) => {
      const t = new DataTransfer();
      t.items.add(new File([Uint8Array.from(atob(b64), (c) => c.charCodeAt(0))], 'spider.obj'));
      return t;
    }, obj);
    await page.dispatchEvent('#viewport', 'dragover', { dataTransfer: transfer });
    const dropped = await nextRender(page, () => page.dispatchEvent('#viewport', 'drop', { dataTransfer: transfer }),
      (b) => b.model.endsWith('/spider.obj'));
    assert.equal(dropped.response.status(), 200);
    await page.waitForFunction(() => /spider\.mtl/.test(document.getElementById('model-info').textContent));
    await page.screenshot({ path: join(outputDir, 'upload.png') });
  });

  await test('compare follows the camera and the current parameters, marks the current style, closes', async () => {
    await nextRender(page, () => page.selectOption('#model', 'knot.obj'), (b) => b.model === 'knot.obj');
    await nextRender(page, () => page.selectOption('#style', 'cel'), (b) => b.style === 'cel');
    const tiles = () => page.$$eval('#compare-grid figure', (f) => f.map((x) => ({ style: x.dataset.style, current: x.getAttribute('aria-current'),
      azimuth: x.querySelector('img').dataset.azimuth, model: x.querySelector('img').dataset.model })));
    await page.click('#compare');
    await page.waitForFunction(() => [...document.querySelectorAll('#compare-grid img')].every((i) => i.dataset.model === 'knot.obj'));
    const before = await tiles();
    assert.deepEqual(before.filter((t) => t.current === 'true').map((t) => t.style), ['cel']);
    // Orbit: every tile is rendered again from the new view.
    const sent = [];
    const listen = (r) => { if (pathOf(r) === '/api/v1/render') sent.push(jobOf(r)); };
    page.on('request', listen);
    await page.focus('#viewport');
    await nextRender(page, () => page.keyboard.press('ArrowRight'));
    const azimuth = JSON.parse(await page.textContent('#json')).camera.azimuth;
    await page.waitForFunction((a) => [...document.querySelectorAll('#compare-grid img')].every((i) => Number(i.dataset.azimuth) === a), azimuth);
    // A changed parameter reaches the current style's tile only.
    await nextRender(page, async () => { await page.fill('#param-line_width', '6'); await page.dispatchEvent('#param-line_width', 'change'); });
    await page.waitForFunction(() => true);
    await page.waitForTimeout(300);
    page.off('request', listen);
    const tilesSent = sent.filter((b) => b.width <= 300 && b.samples !== 1);
    assert.ok(tilesSent.some((b) => b.style === 'cel' && b.params && b.params.line_width === 6), 'the cel tile lacks the changed parameter');
    assert.ok(tilesSent.filter((b) => b.style !== 'cel').every((b) => !b.params), 'another style got cel\'s parameters');
    // The controls stay beside the image when the page scrolls down to the tiles.
    await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
    const aside = await page.evaluate(() => { const r = document.getElementById('controls').getBoundingClientRect(); return { top: r.top, bottom: r.bottom }; });
    assert.ok(aside.top >= -1 && aside.top < 50, `the controls scrolled away (top ${aside.top})`);
    await page.screenshot({ path: join(outputDir, 'compare-follows.png') });
    await page.click('#compare-close');
    assert.ok(await page.isHidden('#compare-box'));
    await page.evaluate(() => window.scrollTo(0, 0));
  });

  await test('phone width: no horizontal scrolling, controls usable', async () => {
    const phone = await context.newPage();
    await phone.setViewportSize({ width: 390, height: 844 });
    await nextRender(phone, () => phone.goto(url + '/'));
    const overflow = await phone.evaluate(() => document.documentElement.scrollWidth - window.innerWidth);
    assert.ok(overflow <= 1, `page is ${overflow}px wider than the phone`);
    // Tuning with the image in view: a control far down the page, scrolled to, is on screen
    // below the pinned picture, and the whole picture is on screen too.
    for (const control of ['#param-band_feather', '#param-line_width', '#seed']) {
      await phone.$eval(control, (e) => e.scrollIntoView({ block: 'nearest' }));
      const [img, c, h] = await phone.evaluate((sel) => [document.getElementById('viewport').getBoundingClientRect().toJSON(),
        document.querySelector(sel).getBoundingClientRect().toJSON(), innerHeight], control);
      assert.ok(img.top >= -1 && img.bottom <= h + 1, `${control}: the picture is off screen (${img.top}..${img.bottom} of ${h})`);
      assert.ok(c.top >= img.bottom && c.bottom <= h + 1, `${control} is under the picture or off screen (${c.top}..${c.bottom})`);
    }
    await nextRender(phone, async () => {
      await phone.fill('#param-band_feather', '0.2');
      await phone.dispatchEvent('#param-band_feather', 'change');
    }, (b) => b.params && b.params.band_feather === 0.2);
    await phone.screenshot({ path: join(outputDir, 'phone-tuning.png') });
    await phone.screenshot({ path: join(outputDir, 'phone.png'), fullPage: true });
    await phone.close();
  });

  await test('the longest query the client makes fits the server\'s request head (--max-head-kb 16)', async () => {
    const p = await context.newPage();
    await nextRender(p, () => p.goto(url + '/?model=knot.obj&width=64&height=48'));
    const sent = await p.evaluate(async () => {
      const long = Number('-2.2250738585072014e-308');  // a double as long as JavaScript prints one
      const model = `uploads/${'f'.repeat(32)}/${'\u00e9'.repeat(489)}.gltf`;  // a model id's 1024 bytes
      const worst = (name) => {
        const params = {};
        for (const q of styleInfo(name).style.params) {
          params[q.name] = { number: long, integer: long, number_list: Array(q.max_items).fill(long), boolean: false,
            color: '#ffffff', enum: (q.choices || []).reduce((a, c) => (c.length > a.length ? c : a), '') }[q.type];
          if (params[q.name] === undefined) throw new Error(`no longest value for a ${q.type}`);
        }
        return { model, style: name, camera: { azimuth: long, elevation: long, distance: long, fit: 'sphere', fov: long, ortho: true },
          light: { azimuth: long, elevation: long, intensity: long, ambient: long },
          width: long, height: long, background: 'transparent', samples: 8, seed: long, params };
      };
      const names = [...state.schema.styles, ...state.schema.presets].map((x) => x.name);
      const longest = (route, extra) => names.map((n) => ({ ...worst(n), ...extra }))
        .reduce((a, j) => (requestOf(route, j).url.length > requestOf(route, a).url.length ? j : a));
      const out = [];
      for (const [route, extra] of [['/api/v1/render', {}], ['/api/v1/turntable', { frames: 360, fps: 60, quality: 100 }]]) {
        const j = longest(route, extra);
        const r = requestOf(route, j);
        const answer = await fetchJob(route, j, { headers: { 'X-Atelier-Stream': state.stream } });
        out.push({ route, method: r.method, length: r.url.length, bytes: new TextEncoder().encode(j.model).length,
          status: answer.status, field: (await answer.json()).error.field });
      }
      // What the check would see beyond the limit: the server's 431.
      const tooLong = await fetch(`/api/v1/render?model=${'x'.repeat(17 << 10)}`, { headers: { 'X-Atelier-Stream': state.stream } });
      out.push({ route: 'too long', status: tooLong.status });
      // An empty list is p.NAME= (the server reads it as []); a URL over 8 KiB goes by POST.
      out.push({ route: 'empty list', method: requestOf('/api/v1/render', { ...job(false), params: { band_edges: [] } }).method });
      out.push({ route: 'typed text', method: requestOf('/api/v1/render', { ...job(false), params: { bands: '1,'.repeat(5000) } }).method });
      return out;
    });
    await p.close();
    console.log(`      the longest GETs: ${sent.slice(0, 2).map((x) => `${x.route} ${x.length} characters`).join(', ')}`);
    for (const x of sent.slice(0, 2)) {
      assert.equal(x.bytes, 1024);
      assert.equal(x.method, 'GET', `${x.route}: the longest job goes by ${x.method}`);
      // The whole head was read and the query parsed as a job: the route's own 400 or 404
      // names a field of it (no value is in range, and the model does not exist).
      assert.ok([400, 404].includes(x.status) && x.field && !/header/.test(x.field), `${x.route}: ${JSON.stringify(x)}`);
    }
    assert.equal(sent[2].status, 431);
    assert.deepEqual(sent.slice(3).map((x) => x.method), ['GET', 'POST']);
  });

  await test('an empty list (p.band_edges=) renders by GET, and as the same job', async () => {
    const ctx = await browser.newContext({ viewport: { width: 1000, height: 800 } });  // not in renderRequests
    const p = await ctx.newPage();
    const { job, response } = await nextRender(p, () => p.goto(url + '/?model=knot.obj&style=cel&width=160&height=120&p.bands=0.6&p.band_edges='));
    assert.equal(response.request().method(), 'GET');
    assert.match(response.url(), /[?&]p\.band_edges=(&|$)/);
    assert.deepEqual(job.params, { bands: [0.6], band_edges: [] });
    assert.equal(response.status(), 200);
    assert.doesNotMatch(await p.textContent('#curl'), /-X POST/);
    await ctx.close();
  });

  await test('every render, sheet and turntable request of the pages was a GET with the job in its query', async () => {
    const count = (re) => renderRequests.filter((r) => re.test(new URL(r.url).pathname)).length;
    assert.ok(count(/\/render$/) > 20 && count(/\/turntable$/) >= 1, `only ${renderRequests.length} requests seen`);
    assert.ok(renderRequests.some((r) => /^view-[a-z0-9]+-./.test(r.stream || '')), 'no compare tile seen');
    const short = (list) => list.slice(0, 5).map((r) => `${r.method} ${r.url.slice(0, 160)}`);
    const posted = renderRequests.filter((r) => r.method !== 'GET' || !new URL(r.url).searchParams.get('model'));
    assert.deepEqual(short(posted), [], `${posted.length} of ${renderRequests.length} were not a GET with ?model=`);
    // The view's and the tiles' renders name their stream (the server drops superseded ones).
    const unnamed = renderRequests.filter((r) => new URL(r.url).pathname === '/api/v1/render' && !/^view-/.test(r.stream || ''));
    assert.deepEqual(short(unnamed), [], 'renders without their X-Atelier-Stream');
  });

  await test('no console errors during the whole session', async () => {
    // The deliberate invalid parameter and width (400) and the glTF uploaded without its .bin (422).
    const real = consoleErrors.filter((e) => !/status of (400|422)/.test(e));
    assert.deepEqual(real, []);
  });
} finally {
  await browser.close();
  if (web) web.proxy.closeAllConnections(), web.proxy.close();
  server.kill('SIGTERM');
}

const failed = results.filter((r) => !r.ok);
console.log(`${results.length - failed.length}/${results.length} browser tests passed; screenshots in ${outputDir}`);
process.exit(failed.length ? 1 : 0);
