// What each thread does during the start: `node tests/trace-start.mjs DIR` serves DIR (a copy of
// `dist/`, as `cargo xtask serve` does: the `.br` beside a file where there is one), loads it once
// as a first visit with a Chrome trace running, and prints for the span from the HTML's parse to
// the first frame (`physcamTimings.firstFrame` after it) the busiest trace events of the page's main thread,
// of V8's worker threads and of the GPU process's main thread, by name: count and summed duration
// (nested events are each counted, so rows overlap). It is how V8's lazy compilation on the main
// thread (`wasm.CompileLazy`, each wasm function on its first call) and its optimising tier on the
// workers (`wasm.TopTierCompilation`, competing for the two cores) were found; last, how long each
// process's main thread was busy (how a renderer of Chromium's own was found). BACKEND=webgl2|webgpu
// (default webgl2), QUERY added to the URL, FROM / TO ms to print a part of the span, TOP rows per
// thread (default 12), TRACE=FILE keeps the trace (open it in https://ui.perfetto.dev). Tracing adds
// to each event's time: compare counts, and times only between traces. Not a test.
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { launch } from './helpers.mjs';
import { copyArgument, serveCopy } from './serve-copy.mjs';

const dir = copyArgument(process.argv[2], 'usage: node tests/trace-start.mjs DIR');
const server = await serveCopy(dir);

const backend = process.env.BACKEND || 'webgl2';
const tracePath = process.env.TRACE || path.join(os.tmpdir(), `physcam-trace-${process.pid}.json`);
const browser = await launch(backend);
// One load first, so that the browser's own start (its GPU process) is not in the traced one.
let timings;
for (const traced of [false, true]) {
  const context = await browser.newContext({ viewport: { width: 1200, height: 760 } });
  const page = await context.newPage();
  await page.bringToFront();
  if (traced) {
    await browser.startTracing(page, {
      path: tracePath,
      categories: ['devtools.timeline', 'toplevel', 'v8', 'v8.wasm', 'v8.execute', 'blink', 'loading', 'gpu', 'disabled-by-default-devtools.timeline'],
    });
  }
  const query = new URLSearchParams(process.env.QUERY || '');
  if (backend === 'webgl2') query.set('backend', 'webgl2');
  await page.goto(`http://127.0.0.1:${server.address().port}/?${query}`);
  await page.waitForFunction(() => window.physcamTimings?.firstFrame, null, { timeout: 60000 });
  timings = await page.evaluate(() => ({ ...window.physcamTimings }));
  if (traced) await browser.stopTracing();
  await context.close();
}
await browser.close();
server.close();

const trace = JSON.parse(fs.readFileSync(tracePath, 'utf8'));
const events = Array.isArray(trace) ? trace : trace.traceEvents;
const threads = new Map();
for (const e of events) if (e.ph === 'M' && e.name === 'thread_name') threads.set(`${e.pid}:${e.tid}`, e.args.name);
const threadOf = (e) => threads.get(`${e.pid}:${e.tid}`) || '?';
const processes = new Map();
for (const e of events) if (e.ph === 'M' && e.name === 'process_name') processes.set(e.pid, e.args.name);
// The span starts at the document's first parse (the trace has no navigation mark of its own).
const parses = events.filter((e) => e.name === 'ParseHTML');
const t0 = Math.min(...parses.map((e) => e.ts));
// The page's renderer: the one that parsed its document. Another renderer (a browser page of
// Chromium's own, as the omnibox popup each new window started was) is not the page's thread,
// and is listed below with the time it kept a core busy.
const pagePid = parses.find((e) => e.ts === t0).pid;
// performance.now() counts from navigation, a few ms before the parse: the span ends that much
// after the first frame.
const end = timings.firstFrame;
const from = Number(process.env.FROM || 0);
const to = Number(process.env.TO || end);
const TOP = Number(process.env.TOP || 12);
console.log(`${backend}${process.env.QUERY ? ` ${process.env.QUERY}` : ''}: wasmReady ${timings.wasmReady.toFixed(0)} ms, started ${timings.started.toFixed(0)} ms, `
  + `first frame ${timings.firstFrame.toFixed(0)} ms (navigation → mark); events ${from.toFixed(0)}–${to.toFixed(0)} ms after the HTML's parse began`);
const pageThread = (name) => (e) => e.pid === pagePid && threadOf(e) === name;
for (const [label, wanted] of [['the page\'s main thread', pageThread('CrRendererMain')], ['V8\'s and the page\'s workers', pageThread('ThreadPoolForegroundWorker')], ['the GPU process\'s main thread', (e) => threadOf(e) === 'CrGpuMain']]) {
  const byName = new Map();
  for (const e of events) {
    if (e.ph !== 'X' || e.dur === undefined || !wanted(e)) continue;
    const t = (e.ts - t0) / 1000;
    if (t < from || t > to) continue;
    const row = byName.get(e.name) || { n: 0, ms: 0 };
    row.n += 1;
    row.ms += e.dur / 1000;
    byName.set(e.name, row);
  }
  console.log(`\n${label}:`);
  for (const [name, { n, ms }] of [...byName].sort((a, b) => b[1].ms - a[1].ms).slice(0, TOP)) {
    console.log(`${ms.toFixed(1).padStart(9)} ms ${String(n).padStart(6)}×  ${name}`);
  }
}
// Each process's main thread, busy in the span (the union of its events: a task, and the
// microtasks run after it, which are not inside the task's event): what else shared the cores.
const tasks = new Map();
for (const e of events) {
  if (e.ph !== 'X' || e.dur === undefined || !/^Cr\w*Main$/.test(threadOf(e))) continue;
  const t = (e.ts - t0) / 1000;
  if (t < from || t > to) continue;
  const key = `${processes.get(e.pid) || '?'}${e.pid === pagePid ? ' (the page)' : ''} ${e.pid}`;
  if (!tasks.has(key)) tasks.set(key, []);
  tasks.get(key).push([t, Math.min(to, t + e.dur / 1000)]);
}
const busy = [...tasks].map(([key, spans]) => {
  let ms = 0;
  let until = -Infinity;
  for (const [a, b] of spans.sort((x, y) => x[0] - y[0])) {
    if (b > until) { ms += b - Math.max(a, until); until = b; }
  }
  return [key, ms];
});
console.log(`\neach process's main thread, busy in the ${(to - from).toFixed(0)} ms:`);
for (const [key, ms] of busy.sort((a, b) => b[1] - a[1])) console.log(`${ms.toFixed(1).padStart(9)} ms  ${key}`);
if (!process.env.TRACE) fs.rmSync(tracePath);
