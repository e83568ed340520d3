// What every part of the page shares: the wasm module's exports once loaded, whether the app has
// drawn its first frame (`ready`), and the fatal overlay.

/** The viewer's wasm exports (`pkg/` or `pkg-webgl2/`), set once by `main`. */
export let wasm = null;
export function setWasm(exports) { wasm = exports; }

export const $ = (id) => document.getElementById(id);

export const nextFrame = () => new Promise((r) => requestAnimationFrame(() => r()));
export async function frames(n) { for (let i = 0; i < n; i++) await nextFrame(); }

let resolveReady;
let rejectReady;
/** Whether the first frame with a scene has been drawn: every API member but `ready` waits for it. */
export let isReady = false;
/** `physcam.ready`: resolves with `{backend}` at the first frame, rejects if the page cannot start. */
export const ready = new Promise((res, rej) => { resolveReady = res; rejectReady = rej; });
ready.catch(() => {}); // a page that never awaits it still shows the overlay
export function markReady(backend) { isReady = true; resolveReady({ backend }); }
export function failReady(error) { if (rejectReady) rejectReady(error); }

// A lost GPU (context or device) is said once, and stays said: a panic that may follow inside the
// renderer does not replace the reason.
let gpuLost = false;
export function markGpuLost() { gpuLost = true; }

export function showFatal(title, detail) {
  if (gpuLost) return;
  $('loading').style.display = 'none';
  failReady(new Error(`${title}: ${detail || ''}`));
  $('fatal_title').textContent = title;
  $('fatal_detail').textContent = detail || '';
  $('fatal').style.display = 'block';
  window.physcamFatal = { title, detail };
}
