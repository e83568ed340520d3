// Files in and out: the file pickers, drag-and-drop onto the page, downloads, the clipboard, and
// the keys the browser would otherwise take (Ctrl+R, Ctrl +/−, PageUp/PageDown).
import { loadScene } from '../scenes.js';
import { isReady, wasm } from './status.js';

export function pickFile(kind) {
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

export async function openFile(file, kind) {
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

export function fullscreen() {
  const el = document.documentElement;
  if (el.requestFullscreen && !document.fullscreenElement) el.requestFullscreen().catch(() => {});
}

export function copyText(text) {
  if (navigator.clipboard) navigator.clipboard.writeText(text).catch(() => {});
}

export function downloadBytes(name, mime, bytes) { download(name, mime, bytes); }

export function download(name, mime, text) {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type: mime }));
  a.download = name;
  a.click();
  setTimeout(() => URL.revokeObjectURL(a.href), 10000);
}

