// The scene the page opens with, `?scene=`: fetched at once, in parallel with the wasm (by
// index.html as it is parsed), and parsed as soon as the wasm is ready (`loadSceneEarly`); the
// app's request for it (as it starts) joins that load instead of fetching again, and its first
// frame shows the scene.
import { absoluteUrl, fileName, loadScene, readBody } from './scenes.js';

const prefetched = new Map();
/** The prefetched URLs whose bytes are in. */
const arrived = new Set();
/** `?scene=`'s prefetch, kept for a second build's instance (`forgetEarlyScene`). */
let opening = null;
export function prefetchScene(src) {
  const url = absoluteUrl(src);
  if (!url) return; // said by the load
  const load = { serial: 0, abort: new AbortController(), name: fileName(url) };
  // index.html asked for it as it was parsed, and reads it as it arrives (`physcamEarly.scene`).
  const asked = window.physcamEarly?.scene?.url === url ? window.physcamEarly.scene : null;
  if (asked) window.physcamEarly.scene = null; // its bytes are held here only as long as needed
  const response = (asked ? asked.response : fetch(url, { signal: load.abort.signal })).then(async (r) => {
    const bytes = r.ok ? await (asked ? asked.bytes : readBody(r, load)) : null;
    arrived.add(url);
    return { response: r, bytes };
  });
  response.catch(() => {}); // reported when the app asks for it
  prefetched.set(url, response);
  opening = { url, response };
}

/** Whether `?scene=`'s bytes are in (or its fetch answered with an error). */
export const sceneBytesIn = (src) => arrived.has(absoluteUrl(src));
/** Resolves once `?scene=`'s bytes are in (or its fetch failed). */
export const sceneBytesArrive = (src) => (prefetched.get(absoluteUrl(src)) || Promise.resolve()).then(() => {}, () => {});

/** How long the page waits for `?scene=`'s bytes before it starts the app anyway, ms (a big file on
 *  a slow network: the loading screen shows its download, and the app's own wait for it runs). */
const OPENING_WAIT_MS = 1000;

/** `?scene=`'s load, begun by `main` as soon as the wasm is ready, before the app starts: its parse
 *  runs before the app's first frame rather than after it. The app's request for that URL
 *  (`loadSceneUrl`) joins it instead of loading again. Resolves once the file's bytes are in (or
 *  its fetch failed), or after `OPENING_WAIT_MS`: the page starts the app then. Started
 *  at once, the app drew frames with no scene while the bytes came, and those frames took the main
 *  thread from reading the response's body (in one load of three the bytes came a few hundred ms
 *  after the wasm was ready, though the server had sent them before). */
let early = null;
export function loadSceneEarly(src) {
  const url = absoluteUrl(src);
  // The app asked for it first (it started before this ran): its own request loads it. Or it is
  // loading already.
  if (window.physcamTimings.sceneRequested !== undefined || early?.url === url) return Promise.resolve();
  const fetched = prefetched.get(url);
  const promise = loadScene(src, undefined, { opening: true });
  promise.catch(() => {}); // said by the app (the load reports its errors to it)
  early = { url, promise };
  if (!fetched) return Promise.resolve();
  // Settled after the load's own wait on the same bytes: a .glb is parsed by then (in that
  // microtask); what the load still fetches or decodes (a .gltf's files, images, compressed
  // meshes, a big file's parse in the worker) goes on while the app starts.
  const bytesIn = fetched.then(() => {}, () => {});
  return Promise.race([bytesIn, new Promise((r) => setTimeout(r, OPENING_WAIT_MS))]);
}

/** Forgets the early load: it went to a build the page then gave up (WebGPU without an adapter).
 *  The next build's load takes the same bytes, unless they went to a worker (fetched again then). */
export function forgetEarlyScene() {
  early = null;
  if (!opening) return;
  const { url, response } = opening;
  prefetched.set(url, response.then(async (got) => {
    if (!got.bytes || got.bytes.byteLength) return got;
    return { response: await fetch(url), bytes: null };
  }));
}

/** Lets go of `?scene=`'s bytes once the app has started (its build is chosen then). */
export function releaseOpeningBytes() { opening = null; }

/** The app's request for a scene URL: the early load of the same URL if there is one, else a load. */
export function loadSceneUrl(src) {
  window.physcamTimings.sceneRequested ??= performance.now();
  const joined = early?.url === absoluteUrl(src) ? early.promise : null;
  early = null; // joined once: a later request for the same URL loads it again
  return joined || loadScene(src);
}

/** The prefetched response and bytes of `url`, once: a later load of the same URL fetches again. */
export function takePrefetched(url) {
  const fetched = prefetched.get(url);
  prefetched.delete(url);
  return fetched;
}
