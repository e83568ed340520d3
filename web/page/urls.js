import { wasm } from './status.js';

// `?take=URL`: fetched once the app is ready, opened ready to play.
export async function openTakeUrl(src) {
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
export async function openLessonUrl(src, step) {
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
