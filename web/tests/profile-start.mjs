// Where the page's start goes, by function: `node tests/profile-start.mjs DIR` serves DIR (a copy of
// `dist/` built with `PHYSCAM_KEEP_NAMES=1 cargo xtask dist`, so the wasm functions have names),
// loads it N times in headless Chromium with V8's sampling profiler on the main thread, and prints
// for the samples from navigation to the first frame (`physcamTimings.firstFrame`) the functions
// by self time and by inclusive time, summed over the loads. BACKEND=webgl2|webgpu (default
// webgl2), N loads (default 3), QUERY added to the URL (e.g. `scene=/measure/knot.glb`, with the
// models `cargo xtask measure` writes to `dist/measure/`), TOP / TOPI rows of each list, UNDER=name
// also sums the time under the first function whose name contains `name` by the function it calls
// (e.g. UNDER=Renderer::new), TIMELINE=1 prints the first load in 25 ms steps by the start's main
// stages, ABOVE=name sums the time under it by what calls it (ABOVE_DEPTH=k: by its k nearest
// callers; WIDTH: characters of a name shown). The profiler slows wasm by about a third: compare
// loads profiled alike. Not a test.
import { launch } from './helpers.mjs';
import { copyArgument, serveCopy } from './serve-copy.mjs';

const dir = copyArgument(process.argv[2], 'usage: node tests/profile-start.mjs DIR (built with PHYSCAM_KEEP_NAMES=1)');
// The files themselves: a names build is not precompressed alike, and the profile is the page's.
const server = await serveCopy(dir, { brotli: false });

const backend = process.env.BACKEND || 'webgl2';
const UNDER = process.env.UNDER;
const ABOVE = process.env.ABOVE;
// The start's stages the timeline names (the outermost one on a sample's stack).
const STAGES = ['api_load_scene', 'create_surface', 'request_adapter', 'Renderer::new', 'ViewerApp::new', 'ViewerApp as eframe::epi::App>::ui', 'paint_and_update', 'instantiate'];
// Frames of glue that say nothing about where the time goes.
const GLUE = /closure|shim|vtable|call_once|invoke|dyn|Box<F|maybe_catch/;
const self = new Map();
const inclusive = new Map();
const under = new Map();
const above = new Map();
const timeline = [];
const add = (m, k, v) => m.set(k, (m.get(k) || 0) + v);

const browser = await launch(backend);
for (let run = 0; run < Number(process.env.N || 3); run++) {
  const context = await browser.newContext({ viewport: { width: 1200, height: 760 } });
  const page = await context.newPage();
  await page.bringToFront();
  const cdp = await context.newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
  await cdp.send('Profiler.start');
  const query = new URLSearchParams(process.env.QUERY || '');
  if (backend === 'webgl2') query.set('backend', 'webgl2');
  await page.goto(`http://127.0.0.1:${server.address().port}/?${query}`);
  await page.waitForFunction(() => window.physcamTimings?.firstFrame, null, { timeout: 60000 });
  const marks = await page.evaluate(() => ({ ...window.physcamTimings }));
  const { profile } = await cdp.send('Profiler.stop');
  await context.close();
  console.log(`load ${run + 1}: ${Object.entries(marks).map(([k, v]) => `${k} ${typeof v === 'number' ? v.toFixed(0) : v}`).join(', ')}`);
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const parent = new Map();
  for (const n of profile.nodes) for (const c of n.children || []) parent.set(c, n.id);
  // The profile starts just before the navigation: samples up to the first frame's mark.
  const end = profile.startTime + marks.firstFrame * 1000;
  let t = profile.startTime;
  for (let i = 0; i < profile.samples.length; i++) {
    t += profile.timeDeltas[i];
    if (t > end) break;
    const ms = (profile.timeDeltas[i + 1] ?? 0) / 1000;
    const leaf = byId.get(profile.samples[i]);
    const stack = [];
    for (let id = leaf.id; id !== undefined; id = parent.get(id)) stack.push(byId.get(id).callFrame.functionName || '(anonymous)');
    add(self, `${stack[0]} ${leaf.callFrame.url.split('/').pop()}`, ms);
    for (const name of new Set(stack)) add(inclusive, name, ms);
    if (UNDER) {
      const at = stack.findIndex((f) => f.includes(UNDER));
      if (at >= 0) add(under, stack.slice(0, at).reverse().find((f) => !GLUE.test(f)) || '(itself)', ms);
    }
    if (ABOVE) {
      const at = stack.findIndex((f) => f.includes(ABOVE));
      if (at >= 0) add(above, stack.slice(at + 1).filter((f) => !GLUE.test(f)).slice(0, Number(process.env.ABOVE_DEPTH || 1)).join(' < ') || '(root)', ms);
    }
    if (process.env.TIMELINE && run === 0) {
      const stage = [...stack].reverse().map((f) => STAGES.find((s) => f.includes(s))).find(Boolean);
      const step = Math.floor((t - profile.startTime) / 25000);
      timeline[step] ??= new Map();
      add(timeline[step], stage || (stack[0].startsWith('(') ? stack[0] : 'other'), ms);
    }
  }
}
await browser.close();
server.close();

const top = (m, k) => [...m.entries()].sort((a, b) => b[1] - a[1]).slice(0, k).map(([n, v]) => `${v.toFixed(1).padStart(8)} ms  ${n.slice(0, Number(process.env.WIDTH || 150))}`).join('\n');
if (process.env.TIMELINE) {
  console.log('\nthe first load, 25 ms a line:');
  for (const [step, m] of timeline.entries()) if (m) console.log(`${String(step * 25).padStart(5)} ms  ${[...m.entries()].sort((a, b) => b[1] - a[1]).slice(0, 3).map(([k, v]) => `${k} ${v.toFixed(0)}`).join(', ')}`);
}
if (ABOVE) console.log(`\nabove ${ABOVE}, by what calls it:\n${top(above, 30)}`);
if (UNDER) console.log(`\nunder ${UNDER}, by what it calls:\n${top(under, 30)}`);
console.log(`\nself time:\n${top(self, Number(process.env.TOP || 40))}`);
console.log(`\ninclusive time (glue frames left out):\n${top(new Map([...inclusive].filter(([k]) => !GLUE.test(k))), Number(process.env.TOPI || 80))}`);
