// The page around the wasm viewer: loading and error overlays, window.physcam (the automation
// API), file pickers and drag-and-drop, and the WebHID shim for 3D mice. Parsing and physics are
// all in Rust; this file only moves bytes and events.
// The wasm module's exports: `pkg/` (WebGPU only, smaller) where WebGPU has an adapter, else
// `pkg-webgl2/` (WebGL2 too). Chosen in `main`, before either is fetched.
import { attach, cancelSceneLoad, loadScene, loadSceneEarly, loadSceneUrl, prefetchScene } from './scenes.js';
import { bufferInfo, capPixelRatio, keepBufferSized } from './screen.js';
import { attachMotion, disableMotion, enableMotion, motionStatus } from './motion.js';

// Before the wasm reads it: eframe's points-per-pixel is the ratio the page draws at.
capPixelRatio();

let wasm;

const $ = (id) => document.getElementById(id);

// A lost GPU (context or device) is said once, and stays said: a panic that may follow inside the
// renderer does not replace the reason.
let gpuLost = false;

function showFatal(title, detail) {
  if (gpuLost) return;
  $('loading').style.display = 'none';
  if (rejectReady) rejectReady(new Error(`${title}: ${detail || ''}`));
  $('fatal_title').textContent = title;
  $('fatal_detail').textContent = detail || '';
  $('fatal').style.display = 'block';
  window.physcamFatal = { title, detail };
}

const nextFrame = () => new Promise((r) => requestAnimationFrame(() => r()));
async function frames(n) { for (let i = 0; i < n; i++) await nextFrame(); }

function pickFile(kind) {
  const input = document.createElement('input');
  input.type = 'file';
  input.accept = kind === 'scene' ? '.glb,.gltf,model/gltf-binary,model/gltf+json' : '.json,application/json';
  input.onchange = async () => {
    const file = input.files && input.files[0];
    if (!file) return;
    await openFile(file, kind);
  };
  input.click();
}

async function openFile(file, kind) {
  const lower = file.name.toLowerCase();
  if (kind === 'take' || kind === 'params' || kind === 'lesson' || lower.endsWith('.json')) {
    const text = await file.text();
    // A take names its version under "take", a lesson under "lesson"; anything else JSON is a
    // parameter document.
    let isTake = kind === 'take';
    let isLesson = kind === 'lesson';
    if (!isTake && !isLesson) {
      try {
        const doc = JSON.parse(text);
        isTake = Object.hasOwn(doc, 'take');
        isLesson = Object.hasOwn(doc, 'lesson');
      } catch (_) { /* the importer says why */ }
    }
    if (isLesson) {
      try { wasm.api_lesson(text, 0, undefined); } catch (e) { wasm.api_lesson_error(`${file.name}: ${e.message}`); }
    } else if (isTake) {
      try { wasm.api_open_take(text, false, 1, false); } catch (e) { wasm.api_take_error(`${file.name}: ${e.message}`); }
    } else {
      wasm.api_import_params(text);
    }
  } else {
    try { await loadScene(await file.arrayBuffer(), file.name); } catch (e) { console.warn(e.message); }
  }
}

// Capture phase: handle drops before eframe's canvas handler sees them.
window.addEventListener('dragover', (e) => { e.preventDefault(); }, { capture: true });
window.addEventListener('drop', (e) => {
  e.preventDefault();
  e.stopPropagation();
  const file = e.dataTransfer && e.dataTransfer.files && e.dataTransfer.files[0];
  if (file) openFile(file, 'scene');
}, { capture: true });

// Ctrl+R records a take: keep the browser from reloading (the app still sees the key). Ctrl +/−
// scale physcam's UI, not the browser's page; PageUp/PageDown step a lesson, not scroll.
window.addEventListener('keydown', (e) => {
  if (e.ctrlKey && !e.shiftKey && !e.altKey && (e.key === 'r' || e.key === 'R')) e.preventDefault();
  if ((e.ctrlKey || e.metaKey) && ['+', '=', '-', '_'].includes(e.key)) {
    // physcam's UI scale in quarter steps, 1–2.5× (not the browser's page zoom, not egui's).
    e.preventDefault();
    e.stopPropagation();
    if (isReady) {
      const up = e.key === '+' || e.key === '=';
      const next = Math.min(2.5, Math.max(1, wasm.api_ui_scale() + (up ? 0.25 : -0.25)));
      wasm.api_set_ui_scale(next);
    }
  }
  if (e.key === 'PageUp' || e.key === 'PageDown') e.preventDefault();
}, { capture: true });

function fullscreen() {
  const el = document.documentElement;
  if (el.requestFullscreen && !document.fullscreenElement) el.requestFullscreen().catch(() => {});
}

function copyText(text) {
  if (navigator.clipboard) navigator.clipboard.writeText(text).catch(() => {});
}

function downloadBytes(name, mime, bytes) { download(name, mime, bytes); }

function download(name, mime, text) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type: mime }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

// ---- takes kept in the browser (IndexedDB) ----------------------------------------------
// One object store, `takes`: {id, name, duration, layers, created, doc} with the document as text
// (parsing it again would lose nothing, but text is what download and the app read).
let takeDb = null;
function openTakeDb() {
  if (takeDb) return takeDb;
  takeDb = new Promise((resolve, reject) => {
    const request = indexedDB.open('physcam', 1);
    request.onupgradeneeded = () => request.result.createObjectStore('takes', { keyPath: 'id' });
    request.onsuccess = () => resolve(request.result);
    request.onerror = () => reject(request.error);
  });
  return takeDb;
}

async function takeTx(mode, work) {
  const db = await openTakeDb();
  return new Promise((resolve, reject) => {
    const tx = db.transaction('takes', mode);
    const result = work(tx.objectStore('takes'));
    tx.oncomplete = () => resolve(result && 'result' in result ? result.result : undefined);
    tx.onerror = () => reject(tx.error);
  });
}

async function listTakes() {
  const all = (await takeTx('readonly', (store) => store.getAll())) || [];
  all.sort((a, b) => b.created - a.created);
  return all.map(({ id, name, duration, layers, created }) => ({ id, name, duration, layers, created }));
}

async function publishTakes() {
  try { wasm.api_take_list(JSON.stringify(await listTakes())); } catch (e) { console.warn(`takes list: ${e.message}`); }
}

async function getTake(id) {
  const entry = await takeTx('readonly', (store) => store.get(id));
  if (!entry) throw new Error(`there is no kept take with id ${id}`);
  return entry;
}

async function putTake(doc) {
  const summary = JSON.parse(wasm.api_take_summary(doc)); // throws for a bad take
  const id = `${Date.now().toString(36)}-${Math.random().toString(36).slice(2, 8)}`;
  await takeTx('readwrite', (store) => store.put({ id, ...summary, created: Date.now(), doc }));
  await publishTakes();
  return id;
}

async function takeStore(op, id, arg) {
  try {
    if (op === 'put') {
      await putTake(arg);
    } else if (op === 'delete') {
      await takeTx('readwrite', (store) => store.delete(id));
    } else if (op === 'rename') {
      const entry = await getTake(id);
      const doc = JSON.parse(entry.doc);
      doc.name = arg;
      entry.name = arg;
      entry.doc = JSON.stringify(doc);
      await takeTx('readwrite', (store) => store.put(entry));
    } else if (op === 'open') {
      wasm.api_open_take((await getTake(id)).doc, false, 1, false);
    } else if (op === 'download') {
      const entry = await getTake(id);
      download(`physcam-${entry.name.replace(/[^\w-]/g, '_') || 'take'}.json`, 'application/json', entry.doc);
    }
  } catch (e) {
    wasm.api_take_error(`The kept takes could not be changed: ${e.message}`);
  }
  if (op !== 'put') await publishTakes();
}

// ---- WebHID: 3D mice ----------------------------------------------------------------------
const HID_FILTERS = [0x046d, 0x256f].map((vendorId) => ({ vendorId, usagePage: 0x01, usage: 0x08 }));
const hidDevices = new Map(); // id -> HIDDevice
let nextHidId = 1;

function hidStatus() {
  if (!('hid' in navigator)) return 'WebHID is not available in this browser: use a desktop Chrome, Edge or Opera. A 3D mouse that shows up as a gamepad still works.';
  if (!window.isSecureContext) return 'WebHID needs a secure page (https or localhost).';
  return 'ok';
}

// Field size and range of the axes, from the report descriptor when it says.
function descriptorFormat(device) {
  for (const c of device.collections || []) {
    for (const report of c.inputReports || []) {
      for (const item of report.items || []) {
        if ((item.usages || []).some((u) => (u & 0xffff) >= 0x30 && (u & 0xffff) <= 0x35) && item.reportSize) {
          return { bits: item.reportSize, max: Math.max(item.logicalMaximum || 0, -(item.logicalMinimum || 0)) };
        }
      }
    }
  }
  return { bits: 0, max: 0 };
}

// Each top-level collection's usage and the input report ids declared in it (children included):
// the app feeds the camera only from the multi-axis collection's reports.
function collectionsOf(device) {
  const ids = (c) => [...(c.inputReports || []).map((r) => r.reportId), ...(c.children || []).flatMap(ids)];
  return (device.collections || []).map((c) => ({ usagePage: c.usagePage, usage: c.usage, reportIds: ids(c) }));
}

async function openDevice(device) {
  for (const d of hidDevices.values()) if (d === device) return;
  try {
    if (!device.opened) await device.open();
  } catch (e) {
    wasm.hid_message(`Could not open ${device.productName || 'the 3D mouse'}: ${e.message}`);
    return;
  }
  const id = nextHidId++;
  hidDevices.set(id, device);
  device.addEventListener('inputreport', (ev) => {
    const d = ev.data;
    wasm.hid_report(id, ev.reportId, new Uint8Array(d.buffer, d.byteOffset, d.byteLength), ev.timeStamp);
  });
  const f = descriptorFormat(device);
  wasm.hid_connected(id, device.vendorId, device.productId, device.productName || '', f.bits, f.max, JSON.stringify(collectionsOf(device)));
}

async function hidRequest() {
  if (hidStatus() !== 'ok') { wasm.hid_message(hidStatus()); return; }
  try {
    const devices = await navigator.hid.requestDevice({ filters: HID_FILTERS });
    for (const d of devices) await openDevice(d);
  } catch (e) {
    wasm.hid_message(`Connecting the 3D mouse failed: ${e.message}`);
  }
}

function hidSetup() {
  if (hidStatus() !== 'ok') return;
  navigator.hid.addEventListener('connect', (e) => openDevice(e.device));
  navigator.hid.addEventListener('disconnect', (e) => {
    for (const [id, d] of hidDevices) {
      if (d === e.device) { hidDevices.delete(id); wasm.hid_disconnected(id); }
    }
  });
  navigator.hid.getDevices().then((devices) => devices.forEach(openDevice)).catch(() => {});
}

// Called by the app while it builds its first frame with the scene; a microtask runs once the
// frame (built and painted in the same animation-frame callback) is done.
let onFirstFrame = () => {};
function firstFrame(backend) { queueMicrotask(() => onFirstFrame(backend)); }

window.physcamPage = {
  showFatal, firstFrame, pickFile, loadSceneUrl: (url) => loadSceneUrl(url).catch((e) => console.warn(e.message)), hidStatus, hidRequest,
  copyText, download, downloadBytes, takeStore, fullscreen,
  // The panel's motion controls (the reason of a refusal is shown over the view by motion.js).
  enableMotion: () => { enableMotion().catch(() => {}); }, disableMotion, motionStatus: () => JSON.stringify(motionStatus()),
};

// ---- window.physcam -----------------------------------------------------------------------
// Every member but `ready` reads or drives the running app, so each refuses clearly until the
// first frame (instead of failing inside the half-initialised wasm module).
let resolveReady;
let rejectReady;
let isReady = false;
const ready = new Promise((res, rej) => { resolveReady = res; rejectReady = rej; });
const api = {
  state: () => JSON.parse(wasm.api_state()),
  params: () => JSON.parse(wasm.api_params()),
  setParams: (doc) => { wasm.api_set_params(typeof doc === 'string' ? doc : JSON.stringify(doc)); },
  loadScene,
  cancelSceneLoad,
  // Memory now: the wasm heap (it grows, never shrinks; freed scenes are reused), the JS heap
  // (Chromium only), and what the shown scene takes in the heap and on the GPU.
  memory: () => {
    const s = JSON.parse(wasm.api_stats());
    return { wasmBytes: wasm.api_memory_bytes(), jsHeapBytes: performance.memory?.usedJSHeapSize ?? null, sceneBytes: s.sceneBytes, gpuBytes: s.gpuBytes };
  },
  shareUrl: () => wasm.api_share_url(),
  stats: () => JSON.parse(wasm.api_stats()),
  presets: () => JSON.parse(wasm.api_presets()),
  messages: () => JSON.parse(wasm.api_messages()),
  connect3dMouse: () => hidRequest(),
  resetCamera: () => wasm.api_reset_camera(),
  record: {
    start: () => wasm.api_record_start(),
    // Resolves with the take (a parsed document) once the app has finished it.
    stop: async () => {
      const before = JSON.parse(wasm.api_playback()).takeSerial;
      wasm.api_record_stop();
      for (let i = 0; i < 600; i++) {
        await nextFrame();
        if (JSON.parse(wasm.api_playback()).takeSerial !== before) return JSON.parse(wasm.api_take());
      }
      throw new Error('record.stop(): no take arrived (was a take being recorded?)');
    },
  },
  playback: () => JSON.parse(wasm.api_playback()),
  take: () => { const t = wasm.api_take(); return t ? JSON.parse(t) : null; },
  // Plays `take` (a document or its text); resolves when it reaches its end or leaves the timeline.
  replay: async (take, { speed = 1, loop = false } = {}) => {
    wasm.api_open_take(typeof take === 'string' ? take : JSON.stringify(take), true, speed, loop);
    await frames(2);
    for (;;) {
      const p = JSON.parse(wasm.api_playback());
      if (!p.active || (p.paused && p.t >= p.duration)) return p;
      await nextFrame();
    }
  },
  seek: async (t) => { wasm.api_seek(t); await frames(2); return JSON.parse(wasm.api_playback()); },
  stop: async () => { wasm.api_stop_playback(); await frames(2); },
  // Re-records `channels` of `take` (null: the current one) under the live input; resolves with
  // the new take when the pass ends (its end, Esc or stop()).
  rerecord: async (take, { channels = ['orientation'] } = {}) => {
    const before = JSON.parse(wasm.api_playback()).takeSerial;
    const list = Array.isArray(channels) ? channels.join(',') : String(channels);
    wasm.api_rerecord(take ? (typeof take === 'string' ? take : JSON.stringify(take)) : '', list);
    await frames(2);
    for (;;) {
      const p = JSON.parse(wasm.api_playback());
      if (!p.rerecording && p.takeSerial !== before) return JSON.parse(wasm.api_take());
      if (!p.rerecording && !p.active) throw new Error('rerecord(): the re-recording did not start (see messages())');
      await nextFrame();
    }
  },
  exportTake: (take, format = 'json') => wasm.api_export_take(typeof take === 'string' ? take : JSON.stringify(take), format),
  takes: () => listTakes(),
  // The classroom: every camera, a comparison, lessons, viewpoints, the overview, the UI scale.
  cameras: () => JSON.parse(wasm.api_cameras()),
  panes: () => JSON.parse(wasm.api_panes()),
  // Where the panel and its button are (CSS px; `panel` null while hidden), and the canvas's
  // pixel ratio and sizes.
  layout: () => ({ ...JSON.parse(wasm.api_layout() || '{}'), ...bufferInfo($('physcam_canvas')) }),
  compare: async (docs) => {
    wasm.api_compare(JSON.stringify(docs)); // throws for a bad list; nothing changes
    await frames(2);
    return JSON.parse(wasm.api_cameras());
  },
  lesson: async (doc = 'builtin', { step = 0, source } = {}) => {
    wasm.api_lesson(typeof doc === 'string' ? doc : JSON.stringify(doc), step, source);
    await frames(2);
    return JSON.parse(wasm.api_lesson_state());
  },
  lessonStep: async (i) => { wasm.api_lesson_step(i); await frames(2); return JSON.parse(wasm.api_lesson_state()); },
  lessonState: () => JSON.parse(wasm.api_lesson_state()),
  builtinLesson: () => JSON.parse(wasm.api_builtin_lesson()),
  viewpoints: () => JSON.parse(wasm.api_viewpoints()),
  goToViewpoint: async (name) => { wasm.api_go_to_viewpoint(name); await frames(2); },
  setOverview: async (kind) => { wasm.api_set_overview(kind); await frames(2); },
  setUiScale: async (x) => { wasm.api_set_ui_scale(x); await frames(3); return wasm.api_ui_scale(); },
  uiScale: () => wasm.api_ui_scale(),
  // The phone's motion as a source: status, attitudes (degrees), the torque it applies (N·m).
  motion: () => ({ ...motionStatus(), ...JSON.parse(wasm.api_motion()) }),
  enableMotion: async () => { await enableMotion(); await frames(2); return api.motion(); },
  disableMotion: async () => { disableMotion(); await frames(2); return api.motion(); },
  recentreMotion: () => wasm.motion_recentre(),
  keepTake: (take) => putTake(typeof take === 'string' ? take : JSON.stringify(take)),
  __panicForTest: () => wasm.api_test_panic(),
};
window.physcam = { ready };
const guard = (name, member) => (...args) => {
  if (!isReady) throw new Error(`physcam is not ready yet: await physcam.ready before calling physcam.${name}()`);
  return member(...args);
};
for (const [name, member] of Object.entries(api)) {
  if (typeof member === 'function') {
    window.physcam[name] = guard(name, member);
  } else {
    window.physcam[name] = Object.fromEntries(Object.entries(member).map(([k, f]) => [k, guard(`${name}.${k}`, f)]));
  }
}

// `?take=URL`: fetched once the app is ready, opened ready to play.
async function openTakeUrl(src) {
  const url = new URL(src, location.href).href;
  const name = decodeURIComponent(url.split('/').pop() || url);
  try {
    const response = await fetch(url);
    if (!response.ok) throw new Error(`the server answered ${response.status} ${response.statusText}`);
    wasm.api_open_take(await response.text(), false, 1, false);
  } catch (e) {
    const cors = new URL(url).origin !== location.origin && e instanceof TypeError;
    wasm.api_take_error(cors
      ? `${name}: the server at ${new URL(url).host} does not allow this page to read the take (CORS), or cannot be reached`
      : `${name}: ${e.message}`);
  }
}

// `?lesson=URL` (or a share link's `#…&lesson=URL&step=N`): fetched once the app is ready and
// opened at that step; `builtin` is the built-in lesson.
async function openLessonUrl(src, step) {
  if (src === 'builtin') {
    try { wasm.api_lesson('builtin', step, 'builtin'); } catch (e) { console.warn(e.message); }
    return;
  }
  const url = new URL(src, location.href).href;
  const name = decodeURIComponent(url.split('/').pop() || url);
  try {
    const response = await fetch(url);
    if (!response.ok) throw new Error(`the server answered ${response.status} ${response.statusText}`);
    const text = await response.text();
    try { wasm.api_lesson(text, step, src); } catch (e) { wasm.api_lesson_error(`${name}: ${e.message}`); }
  } catch (e) {
    const cors = new URL(url).origin !== location.origin && e instanceof TypeError;
    wasm.api_lesson_error(cors
      ? `${name}: the server at ${new URL(url).host} does not allow this page to read the lesson (CORS), or cannot be reached`
      : `${name}: the lesson could not be fetched: ${e.message}`);
  }
}

// ---- a lost GPU ---------------------------------------------------------------------------
// eframe cannot rebuild its surface and GPU resources after a loss, so the page says what happened,
// keeps what the autosave holds (parameters, gains, scene) and offers a reload.
function gpuWasLost(what) {
  showFatal('physcam lost its graphics device', `${what} Your parameters, gains and scene are saved: reload to continue.`);
  gpuLost = true;
  window.physcamGpuLost = what;
}

function watchGpu(canvas) {
  canvas.addEventListener('webglcontextlost', (e) => {
    e.preventDefault(); // lets the browser restore the context, and says the page handles it
    gpuWasLost('The WebGL context was lost (a GPU reset, a driver update or too many open tabs).');
  });
  if (navigator.gpu && typeof GPUAdapter !== 'undefined') {
    const request = GPUAdapter.prototype.requestDevice;
    GPUAdapter.prototype.requestDevice = async function (...args) {
      const device = await request.apply(this, args);
      window.physcamGpuDevice = device; // for tests that simulate a loss
      device.lost.then((info) => {
        if (!unloading) gpuWasLost(`The WebGPU device was lost (${info.reason || 'unknown'}: ${info.message || 'no message'}).`);
      });
      return device;
    };
  }
}
let unloading = false;
window.addEventListener('pagehide', () => { unloading = true; });

let webgl2 = null;
function webgl2Available() {
  webgl2 ??= !!document.createElement('canvas').getContext('webgl2');
  return webgl2;
}

async function main() {
  const query = new URLSearchParams(location.search);
  // Read before the app replaces the fragment with its own (which carries no lesson).
  const startHash = new URLSearchParams(location.hash.replace(/^#/, ''));
  const sceneUrl = query.get('scene');
  if (sceneUrl) prefetchScene(sceneUrl);
  const forceWebgl2 = query.get('backend') === 'webgl2';
  window.physcamTimings = {};
  const hasWebgpu = !!navigator.gpu && !forceWebgl2;
  // The build's bytes and glue are on their way before anything else here: index.html asked for
  // them as it was parsed (`physcamEarly`), else they are asked for now.
  const fetchBuild = (pkg) => {
    const early = window.physcamEarly?.pkg === pkg ? window.physcamEarly.wasm : null;
    const glue = import(`./${pkg}/physcam_viewer.js`);
    glue.catch(() => {}); // awaited below
    return { pkg, wasm: early || fetch(new URL(`./${pkg}/physcam_viewer_bg.wasm`, import.meta.url)), glue };
  };
  let build = fetchBuild(hasWebgpu ? 'pkg' : 'pkg-webgl2');
  onFirstFrame = (backend) => {
    window.physcamTimings.firstFrame = performance.now();
    window.physcamTimings.firstFrameTriangles = JSON.parse(wasm.api_stats()).triangles;
    $('loading').style.display = 'none';
    isReady = true;
    publishTakes();
    const takeUrl = new URLSearchParams(location.search).get('take');
    if (takeUrl) openTakeUrl(takeUrl);
    const hash = startHash;
    const lessonUrl = new URLSearchParams(location.search).get('lesson') || hash.get('lesson');
    const step = Math.max(0, (parseInt(hash.get('step') || new URLSearchParams(location.search).get('step') || '1', 10) || 1) - 1);
    if (lessonUrl) openLessonUrl(lessonUrl, step);
    resolveReady({ backend });
  };
  watchGpu($('physcam_canvas'));
  try {
    // A browser whose WebGPU has no adapter takes the WebGL2 build instead.
    const adapter = hasWebgpu ? await (window.physcamEarly?.adapter || navigator.gpu.requestAdapter().catch(() => null)) : null;
    if (hasWebgpu && !adapter) build = fetchBuild('pkg-webgl2');
    const { pkg } = build;
    window.physcamTimings.build = pkg;
    wasm = await build.glue;
    // Compiled here rather than by the glue, so that the scene worker is handed the compiled module
    // (a second download and compile of the wasm cost it 0.2–0.5 s here; #13).
    const response = await build.wasm;
    if (!response.ok) throw new Error(`the viewer's wasm could not be fetched: the server answered ${response.status} ${response.statusText}`);
    const compiled = response.headers.get('Content-Type')?.startsWith('application/wasm')
      ? await WebAssembly.compileStreaming(response)
      : await WebAssembly.compile(await response.arrayBuffer()); // a host that does not say it is wasm
    await wasm.default({ module_or_path: compiled });
    attach(wasm, pkg, compiled);
    attachMotion(wasm);
    window.physcamTimings.wasmReady = performance.now();
    hidSetup();
    // `?scene=` is parsed now, while the app starts (its device is set up by the browser's GPU
    // process meanwhile); the app's request for it joins this load, and its first frame shows it.
    if (sceneUrl) loadSceneEarly(sceneUrl);
    // `?scene=` goes to the app, which fetches exactly one scene (this one before the link's).
    await wasm.start('physcam_canvas', !adapter, sceneUrl || undefined);
    keepBufferSized($('physcam_canvas'));
    window.physcamTimings.started = performance.now();
  } catch (e) {
    const msg = (e && e.message) || String(e);
    // Asked only now: creating a WebGL2 context to see whether there is one costs 30–300 ms here
    // (the GPU process sets up ANGLE), and the renderer's own context is the answer where it works.
    if (!hasWebgpu && !webgl2Available()) {
      showFatal('physcam needs WebGPU or WebGL2', 'This browser offers neither. Try a current Chrome, Edge, Firefox or Safari, and check that hardware acceleration is on.');
      rejectReady(new Error('no WebGPU or WebGL2'));
      return;
    }
    if (!forceWebgl2 && webgl2Available()) {
      // WebGPU present but unusable (no adapter): retry on WebGL2.
      query.set('backend', 'webgl2');
      location.replace(`${location.pathname}?${query}${location.hash}`);
      return;
    }
    showFatal('physcam could not start its renderer', msg);
    rejectReady(e);
    return;
  }
}

main();
