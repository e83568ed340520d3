// Shared helpers for the browser tests: launching Debian's Chromium for each backend, opening the
// viewer, reading PNG screenshots, quaternion maths.
//
// A page here draws in software, a few frames a second when pages share the two cores, and may draw
// none for a second: so a test holds an input for simulated time (`holdSim`, `waitSim`), paces a
// gesture by the page's frames (`frames`), and waits (with a limit) for what another page or the
// server sends, never reads it once; wall-clock waits only bound how long it waits.
import { chromium } from 'playwright-core';
import { inflateSync, deflateSync } from 'node:zlib';
import { mkdirSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import os from 'node:os';
import path from 'node:path';

export const BASE = process.env.PHYSCAM_URL || 'http://127.0.0.1:8080/';
export const ARTIFACTS = new URL('../artifacts/', import.meta.url);

// Without the last: each new context (a window) starts Chromium's own omnibox popup page, a renderer
// of its own that keeps a core busy through the page's start — a cost no visitor's first visit
// has, which on two cores slowed every first-visit load (docs/performance.md).
const BASE_FLAGS = ['--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--disable-features=PreloadTopChromeWebUI,WebUIOmniboxPopup'];
// WebGPU that actually draws in headless Chromium needs SwiftShader for both ANGLE and Vulkan.
const WEBGPU_FLAGS = ['--enable-unsafe-webgpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
  '--enable-features=Vulkan', '--use-vulkan=swiftshader'];

/** WebGL2 through ANGLE on SwiftShader: the page then composites on the (software) GPU, as it does
 *  on a GPU, instead of reading each WebGL frame back on its main thread. */
export const ANGLE_SWIFTSHADER = ['--use-angle=swiftshader', '--enable-unsafe-swiftshader'];

const flags = (backend, extra) => [...(backend === 'webgpu' ? [...BASE_FLAGS, ...WEBGPU_FLAGS] : BASE_FLAGS), ...extra];

export async function launch(backend, extra = []) {
  return chromium.launch({
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: flags(backend, extra),
  });
}

/** A browser of its own with a new profile on disk, as a visitor's: unlike `launch`'s contexts
 *  (off the record, in one browser), it keeps V8's compiled code and the GPU's compiled shaders
 *  between its pages, and starts with neither. Closing the context removes the profile. */
export async function launchProfile(backend, options = {}) {
  const dir = mkdtempSync(path.join(os.tmpdir(), 'physcam-profile-'));
  const context = await chromium.launchPersistentContext(dir, {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    args: flags(backend, []),
    ...options,
  });
  const close = context.close.bind(context);
  // After the browser has exited (its last writes done); a profile left behind is only disk.
  context.close = async (...args) => {
    await close(...args);
    try { rmSync(dir, { recursive: true, force: true, maxRetries: 5 }); } catch (_) { /* a temporary folder */ }
  };
  return context;
}

/** How long after a first visit's page is closed a repeat visit begins (`measure open`,
 *  `visit-stages.mjs`): the browser lets go of that page (its GPU device, its wasm's memory)
 *  meanwhile, which a visitor who comes back does not wait for. Opened at once, the repeat visit's
 *  page began a few hundred ms late in three loads of five on WebGPU (its requests at 215–367 ms
 *  from the navigation instead of 40–100). */
export const AWAY_MS = 1500;

/** Starts the backend's GPU side in the browser: a WebGPU device, or a WebGL2 context that has
 *  drawn. On a document of the same site (one of the page's scripts shown as text, under a URL of
 *  its own), so that nothing of physcam's or the peer's is cached or compiled by it. `base`: the
 *  site's address (`cargo xtask serve`'s by default). */
export async function warmUp(context, backend, base = BASE) {
  const page = await context.newPage();
  await page.goto(`${base}gltf-decode.js?warm-up`);
  const ok = await page.evaluate(async (webgpu) => {
    if (webgpu) return !!(await (await navigator.gpu?.requestAdapter())?.requestDevice());
    const gl = document.createElement('canvas').getContext('webgl2');
    gl?.clear(gl.COLOR_BUFFER_BIT);
    gl?.finish();
    return !!gl;
  }, backend === 'webgpu');
  if (!ok) throw new Error(`the browser gave the warm-up page no ${backend}`);
  await page.close();
}

/** Tests whose subject is the same Rust or JS code on either backend (the physics, documents,
 *  messages, input mapping, file decoding) run on this one; what draws, uploads or starts runs on
 *  both. (Each page here is drawn in software: a test run twice costs minutes.) */
export const ONE_BACKEND = 'webgl2';
export const onOneBackend = (backend, options = {}) => (backend === ONE_BACKEND ? options : { ...options, skip: `the same on either backend: runs on ${ONE_BACKEND}` });

export function url(backend, { query = '', hash = '' } = {}) {
  const q = new URLSearchParams(query);
  if (backend === 'webgl2') q.set('backend', 'webgl2');
  const qs = q.toString();
  return `${BASE}${qs ? `?${qs}` : ''}${hash}`;
}

/** Opens the viewer in a fresh context (fresh localStorage) and waits for `physcam.ready`. */
export async function open(browser, backend, { query, hash, init, context, focusAt = { x: 760, y: 300 } } = {}) {
  const ctx = context || await browser.newContext({ viewport: { width: 1200, height: 760 } });
  const page = await ctx.newPage();
  // Only the front page gets animation frames reliably in headless Chromium.
  await page.bringToFront();
  const errors = [];
  page.on('pageerror', (e) => errors.push(e.message));
  if (init) await page.addInitScript(init);
  await page.goto(url(backend, { query, hash }));
  const ready = await page.evaluate(() => Promise.race([
    window.physcam.ready,
    new Promise((_, reject) => setTimeout(() => reject(new Error('physcam.ready timed out')), 90000)),
  ]));
  page.errors = errors;
  page.readyInfo = ready;
  if (focusAt) await focusCanvas(page, focusAt);
  return page;
}

/** Clicks the canvas at `at` (in its own pixels) for keyboard focus. A plain mouse click: Playwright's
 *  `click` first waits for the element to be stable over animation frames, which took seconds of
 *  the software GPU's slow first frames on every page opened. */
export async function focusCanvas(page, at = { x: 760, y: 300 }) {
  const box = await page.evaluate(() => { const r = document.getElementById('physcam_canvas').getBoundingClientRect(); return { x: r.x, y: r.y }; });
  await page.mouse.click(box.x + at.x, box.y + at.y);
}

export const state = (page) => page.evaluate(() => window.physcam.state());
export const frames = (page, n = 2) => page.evaluate(async (n) => {
  for (let i = 0; i < n; i++) await new Promise((r) => requestAnimationFrame(r));
}, n);

/** Animation frames' times: `n` of them, or as many as come in `ms` (a software GPU draws a few a
 *  second, so a count alone would bound nothing). */
export const frameTimes = (page, n, ms) => page.evaluate(async ([n, ms]) => {
  const t0 = performance.now();
  const t = [];
  while (t.length < n && performance.now() - t0 < ms) t.push(await new Promise((r) => requestAnimationFrame(r)));
  return t;
}, [n, ms]);

export async function preset(page, name, edit = (p) => p) {
  await page.evaluate(({ name, edit }) => {
    const p = window.physcam.presets().find((x) => x.name === name).params;
    window.physcam.setParams(new Function('p', `return (${edit})(p)`)(p));
  }, { name, edit: edit.toString() });
  await frames(page, 3);
  await page.evaluate(() => window.physcam.resetCamera());
  await frames(page, 3);
}

/** Waits until the simulation has advanced `seconds` (frames are clamped on a loaded machine, so
 *  wall time can run ahead of simulated time). */
export async function waitSim(page, seconds) {
  const t0 = (await page.evaluate(() => window.physcam.state())).t;
  await page.waitForFunction((t) => window.physcam.state().t >= t, t0 + seconds, { timeout: 60000 });
}

/** Holds `key` for `seconds` of simulated time. */
export async function holdSim(page, key, seconds) {
  await page.keyboard.down(key);
  await waitSim(page, seconds);
  await page.keyboard.up(key);
  await frames(page, 2);
}

/** Holds `key` for `ms` of the page's simulated time. (Not wall time: a page drawing in software
 *  on a busy machine can miss every frame of a short wall-clock hold and then see the key go down
 *  and up in one frame.) */
export const hold = (page, key, ms) => holdSim(page, key, ms / 1000);

/** Multi-touch through CDP: `touch('touchStart' | 'touchMove' | 'touchEnd', [[x, y], …])`, one
 *  point per finger (its index is its id). */
export async function touchscreen(page) {
  const cdp = await page.context().newCDPSession(page);
  return (type, points) => cdp.send('Input.dispatchTouchEvent', { type, touchPoints: points.map(([x, y], id) => ({ x, y, id })) });
}

export function rotate([w, x, y, z], v) {
  // v' = q v q*
  const [vx, vy, vz] = v;
  const tx = 2 * (y * vz - z * vy);
  const ty = 2 * (z * vx - x * vz);
  const tz = 2 * (x * vy - y * vx);
  return [vx + w * tx + (y * tz - z * ty), vy + w * ty + (z * tx - x * tz), vz + w * tz + (x * ty - y * tx)];
}
export const forward = (s) => rotate(s.orientation, [0, 0, -1]);
export const sub = (a, b) => a.map((v, i) => v - b[i]);
export const dot = (a, b) => a.reduce((s, v, i) => s + v * b[i], 0);
export const norm = (a) => Math.sqrt(dot(a, a));

/** Decodes an 8-bit RGB or RGBA PNG (what Chromium writes) to {width, height, rgba}. */
export function decodePng(buf) {
  let pos = 8;
  let width = 0; let height = 0; let colorType = 0;
  const idat = [];
  while (pos < buf.length) {
    const len = buf.readUInt32BE(pos);
    const type = buf.toString('ascii', pos + 4, pos + 8);
    const data = buf.subarray(pos + 8, pos + 8 + len);
    if (type === 'IHDR') { width = data.readUInt32BE(0); height = data.readUInt32BE(4); colorType = data[9]; }
    if (type === 'IDAT') idat.push(data);
    pos += 12 + len;
  }
  const channels = colorType === 6 ? 4 : 3;
  const raw = inflateSync(Buffer.concat(idat));
  const stride = width * channels;
  const out = Buffer.alloc(width * height * 4);
  const prev = Buffer.alloc(stride);
  const cur = Buffer.alloc(stride);
  for (let y = 0; y < height; y++) {
    const f = raw[y * (stride + 1)];
    raw.copy(cur, 0, y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let i = 0; i < stride; i++) {
      const a = i >= channels ? cur[i - channels] : 0;
      const b = prev[i];
      const c = i >= channels ? prev[i - channels] : 0;
      let v = cur[i];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c; const pa = Math.abs(p - a); const pb = Math.abs(p - b); const pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      cur[i] = v & 255;
    }
    for (let x = 0; x < width; x++) {
      for (let k = 0; k < 3; k++) out[(y * width + x) * 4 + k] = cur[x * channels + k];
      out[(y * width + x) * 4 + 3] = channels === 4 ? cur[x * channels + 3] : 255;
    }
    cur.copy(prev);
  }
  return { width, height, rgba: out };
}

/** Distinct colours and luminance spread in a rectangle of a decoded image. */
export function regionStats(img, x0, y0, x1, y1) {
  const colors = new Set();
  let sum = 0; let sum2 = 0; let n = 0;
  for (let y = y0; y < y1; y += 2) {
    for (let x = x0; x < x1; x += 2) {
      const i = (y * img.width + x) * 4;
      const [r, g, b] = [img.rgba[i], img.rgba[i + 1], img.rgba[i + 2]];
      colors.add((r << 16) | (g << 8) | b);
      const l = 0.2126 * r + 0.7152 * g + 0.0722 * b;
      sum += l; sum2 += l * l; n++;
    }
  }
  const mean = sum / n;
  return { colors: colors.size, mean, sd: Math.sqrt(Math.max(0, sum2 / n - mean * mean)) };
}

export function saveArtifact(name, buffer) {
  mkdirSync(ARTIFACTS, { recursive: true });
  writeFileSync(new URL(name, ARTIFACTS), buffer);
}

/** Encodes {width, height, rgba} as an 8-bit RGBA PNG (for composed artifacts). */
export function encodePng({ width, height, rgba }) {
  const crcTable = Array.from({ length: 256 }, (_, n) => {
    let c = n;
    for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
    return c >>> 0;
  });
  const crc = (buf) => { let c = 0xffffffff; for (const b of buf) c = crcTable[(c ^ b) & 255] ^ (c >>> 8); return (c ^ 0xffffffff) >>> 0; };
  const chunk = (type, data) => {
    const out = Buffer.alloc(12 + data.length);
    out.writeUInt32BE(data.length, 0);
    out.write(type, 4, 'ascii');
    data.copy(out, 8);
    out.writeUInt32BE(crc(out.subarray(4, 8 + data.length)), 8 + data.length);
    return out;
  };
  const ihdr = Buffer.alloc(13);
  ihdr.writeUInt32BE(width, 0); ihdr.writeUInt32BE(height, 4); ihdr[8] = 8; ihdr[9] = 6;
  const raw = Buffer.alloc((width * 4 + 1) * height);
  for (let y = 0; y < height; y++) Buffer.from(rgba.buffer, rgba.byteOffset + y * width * 4, width * 4).copy(raw, y * (width * 4 + 1) + 1);
  return Buffer.concat([Buffer.from([137, 80, 78, 71, 13, 10, 26, 10]), chunk('IHDR', ihdr), chunk('IDAT', deflateSync(raw)), chunk('IEND', Buffer.alloc(0))]);
}

/** Images side by side, top-aligned, on white. */
export function sideBySide(images, gap = 8) {
  const width = images.reduce((w, i) => w + i.width, 0) + gap * (images.length - 1);
  const height = Math.max(...images.map((i) => i.height));
  const rgba = Buffer.alloc(width * height * 4, 255);
  let x0 = 0;
  for (const img of images) {
    for (let y = 0; y < img.height; y++) img.rgba.copy(rgba, (y * width + x0) * 4, y * img.width * 4, (y + 1) * img.width * 4);
    x0 += img.width + gap;
  }
  return { width, height, rgba };
}

/**
 * A `.glb` of one flat-ish grid mesh with about `triangles` triangles (positions, normals, u32
 * indices), `size` m across: a big model made in the test instead of stored.
 */
export function gridGlb(triangles, size = 40) {
  const n = Math.ceil(Math.sqrt(triangles / 2)); // n × n quads
  const verts = (n + 1) * (n + 1);
  const pos = new Float32Array(verts * 3);
  const nor = new Float32Array(verts * 3);
  for (let j = 0, k = 0; j <= n; j++) {
    for (let i = 0; i <= n; i++, k++) {
      const x = (i / n - 0.5) * size;
      const z = (j / n - 0.5) * size;
      pos.set([x, 0.6 * Math.sin(x * 0.7) * Math.cos(z * 0.5), z], k * 3);
      nor.set([0, 1, 0], k * 3);
    }
  }
  const idx = new Uint32Array(n * n * 6);
  for (let j = 0, t = 0; j < n; j++) {
    for (let i = 0; i < n; i++, t += 6) {
      const a = j * (n + 1) + i;
      idx.set([a, a + n + 1, a + 1, a + 1, a + n + 1, a + n + 2], t);
    }
  }
  const bin = Buffer.concat([Buffer.from(pos.buffer), Buffer.from(nor.buffer), Buffer.from(idx.buffer)]);
  const json = {
    asset: { version: '2.0' },
    scene: 0, scenes: [{ nodes: [0] }], nodes: [{ mesh: 0 }],
    meshes: [{ primitives: [{ attributes: { POSITION: 0, NORMAL: 1 }, indices: 2 }] }],
    accessors: [
      { bufferView: 0, componentType: 5126, count: verts, type: 'VEC3', min: [-size / 2, -0.6, -size / 2], max: [size / 2, 0.6, size / 2] },
      { bufferView: 1, componentType: 5126, count: verts, type: 'VEC3' },
      { bufferView: 2, componentType: 5125, count: idx.length, type: 'SCALAR' },
    ],
    bufferViews: [
      { buffer: 0, byteOffset: 0, byteLength: pos.byteLength },
      { buffer: 0, byteOffset: pos.byteLength, byteLength: nor.byteLength },
      { buffer: 0, byteOffset: pos.byteLength * 2, byteLength: idx.byteLength },
    ],
    buffers: [{ byteLength: bin.length }],
  };
  let text = Buffer.from(JSON.stringify(json));
  text = Buffer.concat([text, Buffer.alloc((4 - (text.length % 4)) % 4, 0x20)]);
  const header = Buffer.alloc(12);
  header.writeUInt32LE(0x46546c67, 0); header.writeUInt32LE(2, 4); header.writeUInt32LE(12 + 8 + text.length + 8 + bin.length, 8);
  const chunk = (len, type) => { const b = Buffer.alloc(8); b.writeUInt32LE(len, 0); b.writeUInt32LE(type, 4); return b; };
  return { glb: Buffer.concat([header, chunk(text.length, 0x4e4f534a), text, chunk(bin.length, 0x004e4942), bin]), triangles: n * n * 2 };
}
