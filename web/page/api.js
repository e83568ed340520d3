// window.physcam, the page's automation API (its types: physcam.d.ts). Every member but `ready`
// reads or drives the running app, so each refuses clearly until the first frame (instead of
// failing inside the half-initialised wasm module).
import { cancelSceneLoad, loadScene } from '../scenes.js';
import { bufferInfo } from '../screen.js';
import { disableMotion, enableMotion, motionStatus } from '../motion.js';
import { hidRequest } from './hid.js';
import { listTakes, putTake } from './kept-takes.js';
import { joinRoom, leaveRoom, openRoom } from './room.js';
import { $, frames, isReady, nextFrame, ready, wasm } from './status.js';

const api = {
  state: () => wasm.api_state(),
  params: () => wasm.api_params(),
  setParams: (doc) => { wasm.api_set_params(typeof doc === 'string' ? doc : JSON.stringify(doc)); },
  loadScene,
  cancelSceneLoad,
  // Memory now: the wasm heap (it grows, never shrinks; freed scenes are reused), the JS heap
  // (Chromium only), and what the shown scene takes in the heap and on the GPU.
  memory: () => {
    const s = wasm.api_stats();
    return { wasmBytes: wasm.api_memory_bytes(), jsHeapBytes: performance.memory?.usedJSHeapSize ?? null, sceneBytes: s.sceneBytes, gpuBytes: s.gpuBytes };
  },
  shareUrl: () => wasm.api_share_url(),
  stats: () => wasm.api_stats(),
  presets: () => wasm.api_presets(),
  messages: () => wasm.api_messages(),
  connect3dMouse: () => hidRequest(),
  resetCamera: () => wasm.api_reset_camera(),
  resetCameras: async () => { wasm.api_reset_cameras(); await frames(2); return wasm.api_cameras(); },
  record: {
    start: () => wasm.api_record_start(),
    // Resolves with the take (a parsed document) once the app has finished it.
    stop: async () => {
      const before = wasm.api_playback().takeSerial;
      wasm.api_record_stop();
      for (let i = 0; i < 600; i++) {
        await nextFrame();
        if (wasm.api_playback().takeSerial !== before) return JSON.parse(wasm.api_take());
      }
      throw new Error('record.stop(): no take arrived (was a take being recorded?)');
    },
  },
  playback: () => wasm.api_playback(),
  take: () => { const t = wasm.api_take(); return t ? JSON.parse(t) : null; },
  // Plays `take` (a document or its text); resolves when it reaches its end or leaves the timeline.
  replay: async (take, { speed = 1, loop = false } = {}) => {
    wasm.api_open_take(typeof take === 'string' ? take : JSON.stringify(take), true, speed, loop);
    await frames(2);
    for (;;) {
      const p = wasm.api_playback();
      if (!p.active || (p.paused && p.t >= p.duration)) return p;
      await nextFrame();
    }
  },
  seek: async (t) => { wasm.api_seek(t); await frames(2); return wasm.api_playback(); },
  stop: async () => { wasm.api_stop_playback(); await frames(2); },
  // Re-records `channels` of `take` (null: the current one) under the live input; resolves with
  // the new take when the pass ends (its end, Esc or stop()).
  rerecord: async (take, { channels = ['orientation'] } = {}) => {
    const before = wasm.api_playback().takeSerial;
    const list = Array.isArray(channels) ? channels.join(',') : String(channels);
    wasm.api_rerecord(take ? (typeof take === 'string' ? take : JSON.stringify(take)) : '', list);
    await frames(2);
    for (;;) {
      const p = wasm.api_playback();
      if (!p.rerecording && p.takeSerial !== before) return JSON.parse(wasm.api_take());
      if (!p.rerecording && !p.active) throw new Error('rerecord(): the re-recording did not start (see messages())');
      await nextFrame();
    }
  },
  exportTake: (take, format = 'json') => wasm.api_export_take(typeof take === 'string' ? take : JSON.stringify(take), format),
  takes: () => listTakes(),
  // The classroom: every camera, a comparison, lessons, viewpoints, the overview, the UI scale.
  cameras: () => wasm.api_cameras(),
  panes: () => wasm.api_panes(),
  plot: () => wasm.api_plot(),
  // Where the panel and its button are (CSS px; `panel` null while hidden), and the canvas's
  // pixel ratio and sizes.
  layout: () => ({ ...wasm.api_layout(), ...bufferInfo($('physcam_canvas')) }),
  compare: async (docs) => {
    wasm.api_compare(JSON.stringify(docs)); // throws for a bad list; nothing changes
    await frames(2);
    return wasm.api_cameras();
  },
  lesson: async (doc = 'builtin', { step = 0, source } = {}) => {
    wasm.api_lesson(typeof doc === 'string' ? doc : JSON.stringify(doc), step, source);
    await frames(2);
    return wasm.api_lesson_state();
  },
  lessonStep: async (i) => { wasm.api_lesson_step(i); await frames(2); return wasm.api_lesson_state(); },
  lessonState: () => wasm.api_lesson_state(),
  closeLesson: async () => { wasm.api_close_lesson(); await frames(2); return wasm.api_cameras(); },
  builtinLesson: () => wasm.api_builtin_lesson(),
  viewpoints: () => wasm.api_viewpoints(),
  goToViewpoint: async (name) => { wasm.api_go_to_viewpoint(name); await frames(2); },
  setOverview: async (kind) => { wasm.api_set_overview(kind); await frames(2); },
  setUiScale: async (x) => { wasm.api_set_ui_scale(x); await frames(3); return wasm.api_ui_scale(); },
  uiScale: () => wasm.api_ui_scale(),
  // The phone's motion as a source: status, attitudes (degrees), the torque it applies (N·m).
  motion: () => ({ ...motionStatus(), ...wasm.api_motion() }),
  enableMotion: async () => { await enableMotion(); await frames(2); return api.motion(); },
  disableMotion: async () => { disableMotion(); await frames(2); return api.motion(); },
  recentreMotion: () => wasm.motion_recentre(),
  keepTake: (take) => putTake(typeof take === 'string' ? take : JSON.stringify(take)),
  // Rooms: the class follows the lecturer, flies on its own, and a phone drives.
  openRoom: (options) => openRoom(options),
  joinRoom: (code, options) => joinRoom(code, options),
  leaveRoom: () => leaveRoom(),
  room: () => wasm.api_room(),
  follow: async (on = true) => { wasm.api_follow(Boolean(on)); await frames(2); return wasm.api_room(); },
  allowPhone: async (id) => { wasm.api_allow_phone(id); await frames(2); return wasm.api_room(); },
  classCameras: () => wasm.api_class_cameras(),
  __panicForTest: () => wasm.api_test_panic(),
};
/** Puts `window.physcam` on the page: `ready` now, every other member guarded until it resolves. */
export function installApi() {
  window.physcam = { ready };
  for (const [name, member] of Object.entries(api)) {
    if (typeof member === 'function') {
      window.physcam[name] = guard(name, member);
    } else {
      window.physcam[name] = Object.fromEntries(Object.entries(member).map(([k, f]) => [k, guard(`${name}.${k}`, f)]));
    }
  }
}

const guard = (name, member) => (...args) => {
  if (!isReady) throw new Error(`physcam is not ready yet: await physcam.ready before calling physcam.${name}()`);
  return member(...args);
};
