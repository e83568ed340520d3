// What the wasm alone costs the start: `node tests/measure-compile.mjs NAME=DIR …` serves each copy
// of `dist/` (brotli, never cached, as measure-ab.mjs does) and times, in a fresh browser context
// each time, `WebAssembly.compileStreaming(fetch(…))` of its WebGL2 and WebGPU builds on an empty
// page of the same origin, interleaved (N rounds, default 11); prints medians and ranges. With V8's
// lazy compilation this is the download, brotli's decoding and the module's validation: what a
// smaller binary saves before the first frame, without the noise of a whole load. Not a test.
import fs from 'node:fs';
import path from 'node:path';
import { launch } from './helpers.mjs';
import { serveCopy } from './serve-copy.mjs';

const variants = process.argv.slice(2).map((a) => a.split('='));
if (!variants.length || variants.some((v) => v.length !== 2 || !fs.existsSync(path.join(v[1], 'index.html')))) {
  console.error('measure-compile needs one or more NAME=DIR arguments, each DIR a copy of dist/ with its index.html. '
    + 'Usage: node tests/measure-compile.mjs before=/tmp/before after=../dist');
  process.exit(2);
}
const runs = Number(process.env.N || 11);
const builds = ['pkg-webgl2', 'pkg'];
const servers = await Promise.all(variants.map(([, dir]) => serveCopy(dir)));
const browser = await launch('webgl2');
const times = variants.map(() => builds.map(() => []));
for (let round = 0; round < runs; round++) {
  for (const [v, server] of servers.entries()) {
    for (const [b, build] of builds.entries()) {
      const context = await browser.newContext();
      const page = await context.newPage();
      // A page of the copy's origin that runs nothing: the glue's text, shown as text.
      await page.goto(`http://127.0.0.1:${server.address().port}/pkg/physcam_viewer.js`);
      times[v][b].push(await page.evaluate(async (url) => {
        const t0 = performance.now();
        await WebAssembly.compileStreaming(fetch(url));
        return performance.now() - t0;
      }, `/${build}/physcam_viewer_bg.wasm`));
      await context.close();
    }
  }
}
await browser.close();
for (const s of servers) s.close();

const median = (xs) => [...xs].sort((a, b) => a - b)[xs.length >> 1];
for (const [v, [name, dir]] of variants.entries()) {
  for (const [b, build] of builds.entries()) {
    const bytes = fs.statSync(path.join(dir, build, 'physcam_viewer_bg.wasm')).size;
    const xs = times[v][b];
    console.log(`${name} ${build}: ${(bytes / 1e6).toFixed(2)} MB, compileStreaming ${median(xs).toFixed(0)} ms `
      + `(${Math.min(...xs).toFixed(0)}–${Math.max(...xs).toFixed(0)}, ${xs.length} loads)`);
  }
}
