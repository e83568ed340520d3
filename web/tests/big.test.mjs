// Big models stay fluid (#13 item 4), on WebGPU and on WebGL2: a 1.2 M-triangle glTF made in the
// test is parsed in the scene worker while the view keeps drawing, goes up to the GPU a few parts
// per frame behind a progress bar, and its memory is reused when it is replaced; a new load cancels
// the one in progress, and the progress bar's Cancel keeps the shown scene.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, open, frames, saveArtifact, gridGlb, ANGLE_SWIFTSHADER, onOneBackend } from './helpers.mjs';

const { glb, triangles } = gridGlb(1.2e6);
const SMALL = '/fixtures/terrain.glb';

async function page(browser, backend) {
  const p = await open(browser, backend);
  await p.route('**/generated/big.glb', (r) => r.fulfill({ body: glb, contentType: 'model/gltf-binary', headers: { 'content-length': String(glb.length) } }));
  // A server that takes 8 s to answer.
  await p.route('**/generated/slow.glb', async (r) => {
    await new Promise((done) => setTimeout(done, 8000));
    await r.fulfill({ body: glb, contentType: 'model/gltf-binary' }).catch(() => {}); // the page may have given up
  });
  return p;
}

/** Waits until the app has shown a message naming bad.glb (it reads its commands each frame). */
const badSaid = (p) => p.waitForFunction(() => window.physcam.messages().some((m) => m.text.includes('bad.glb')), null, { timeout: 20000 });

/**
 * Starts loading the big model; resolves once the page's progress says `stage`, after pressing the
 * bar's Cancel then if `cancel` (in the page, at once: a software GPU's slow frames would let the
 * stage pass before a click from outside arrives).
 */
async function startBig(p, stage, { cancel = false } = {}) {
  const pressed = await p.evaluate(async ({ stage, cancel }) => {
    window.bigLoad = window.physcam.loadScene('/generated/big.glb').then((info) => ({ info }), (e) => ({ error: e.message }));
    for (let i = 0; i < 12000 && !window.physcamSceneProgress?.text.startsWith(stage); i++) await new Promise((r) => setTimeout(r, 10));
    const button = document.querySelector('#scene_progress button');
    if (cancel && button) button.click();
    return !!button;
  }, { stage, cancel });
  assert.ok(pressed, `the progress bar shows with its Cancel at "${stage}"`);
}

for (const backend of ['webgl2', 'webgpu']) {
  describe(`big models on ${backend}`, () => {
    let browser;
    // WebGL2 through ANGLE on SwiftShader, as WebGPU runs: with the base flags the page composites in
    // software and reads each WebGL frame back on the main thread (~180 ms a frame here, long tasks
    // even with nothing loading), which would hide what this test looks for; a browser on a GPU
    // composites there and blocks nothing.
    before(async () => { browser = await launch(backend, backend === 'webgl2' ? ANGLE_SWIFTSHADER : []); });
    after(async () => { await browser?.close(); });

    // A failing step must not leave its page drawing beside the next test's (background pages get
    // no animation frames, and a wait for frames would never end): each test closes its pages.
    test(`a ${(triangles / 1e6).toFixed(1)} M-triangle model loads in the worker with progress while the view draws, and its memory is reused`, { timeout: 300000 }, async (t) => {
      const p = await page(browser, backend);
      t.after(() => p.close().catch(() => {}));
      // What the worker fetches (Playwright reports a dedicated worker's requests on its page): its
      // script and the glue, not the wasm, whose compiled module the page hands it.
      const fetched = [];
      p.on('request', (r) => fetched.push(new URL(r.url()).pathname));
      // Samples taken while the load runs: the app's frame count, the progress stages, and the bar.
      await p.evaluate(() => {
        window.bigRun = (async () => {
        const samples = [];
        let on = true;
        (async () => {
          while (on) {
            samples.push({ t: performance.now(), stage: window.physcamSceneProgress?.text ?? null, bar: !!document.getElementById('scene_progress') });
            await new Promise((r) => setTimeout(r, 25));
          }
        })();
        const before = window.physcam.memory();
        const f0 = window.physcam.stats().frames;
        const t0 = performance.now();
        const info = await window.physcam.loadScene('/generated/big.glb');
        const ms = performance.now() - t0;
        const s = window.physcam.stats();
        on = false;
        return { info, ms, before, after: window.physcam.memory(), samples, frames: s.frames - f0, recent: s.recentFramesMs };
        })();
      });
      const run = await p.evaluate(() => Promise.race([window.bigRun, new Promise((_, no) => setTimeout(() => no(new Error('the load did not finish in 180 s')), 180000))]));
      await saveArtifact(`big-model-${backend}.png`, await p.screenshot());
      assert.equal(run.info.triangles, triangles);
      const stats = await p.evaluate(() => window.physcam.stats());
      assert.equal(stats.triangles, triangles);
      assert.equal(stats.uploading, null);
      assert.equal(await p.$('#scene_progress'), null, 'the progress bar is gone once the model shows');
      // Each stage was shown in turn, in the bar.
      const stages = await p.evaluate(() => window.physcamSceneProgressLog);
      for (const s of ['downloading', 'reading meshes', 'uploading to the GPU']) {
        assert.ok(stages.some((t) => t.includes(s)), `stage "${s}" shown (saw ${[...new Set(stages)].join(' | ')})`);
      }
      assert.ok(run.samples.some((s) => s.bar));
      const build = backend === 'webgpu' ? '/pkg/' : '/pkg-webgl2/';
      assert.ok(fetched.includes('/scene-worker.js') && fetched.includes(`${build}physcam_viewer.js`), `the worker and its glue: ${fetched.join(', ')}`);
      assert.ok(!fetched.some((f) => f.endsWith('_bg.wasm')), `no second download of the wasm: ${fetched.join(', ')}`);
      // The main thread stayed free while the worker started and read the file: its 25 ms timer kept
      // firing through those stages (a read on the main thread would hold every timer for its whole
      // length, so at most one sample would see the stage). How long the gaps were depends on the
      // machine: it is printed below and measured by `cargo xtask measure`, not asserted.
      const inWorker = (s) => s.stage === 'starting the reader' || s.stage === 'reading meshes';
      const gaps = run.samples.slice(1).flatMap((s, i) => (inWorker(run.samples[i]) ? [s.t - run.samples[i].t] : []));
      const reading = run.samples.filter(inWorker).length;
      assert.ok(reading >= 2, `the main thread's timer fired ${reading} times while the worker started and read the meshes`);
      assert.ok(run.frames >= 2, `frames drawn while the model loaded: ${run.frames}`);
      // Uploaded in parts of at most 2^17 triangles: ⌈T / 2^17⌉ of them.
      const parts = stages.filter((t) => t.includes('uploading')).map((t) => Number(t.match(/of (\d+) parts/)[1]));
      assert.equal(parts[0], Math.ceil(triangles / 2 ** 17));
      // Memory: the heap holds the mesh as uploaded (32 bytes per vertex: position, normal, uv; 4 per
      // index); each part repeats the vertices on its border, so a little more than the file's.
      const n = Math.sqrt(triangles / 2);
      const least = (n + 1) ** 2 * 32 + triangles * 3 * 4;
      assert.ok(run.after.sceneBytes >= least && run.after.sceneBytes < least * 1.05, `${run.after.sceneBytes} vs ${least}`);
      // On the GPU: the same bytes and its one material's uniform (256 bytes; no textures), except
      // that a chunk of at most 2^16 vertices holds its indices as 16-bit. A full part's 2^16 quads
      // have more corners than that (32-bit, as in the heap); the last part has T mod 2^17
      // triangles on far fewer vertices: 2 bytes an index instead of 4 (a buffer's size a
      // multiple of 4).
      const last = 3 * (triangles % 2 ** 17);
      const narrowed = last * 4 - Math.ceil((last * 2) / 4) * 4;
      assert.equal(run.after.gpuBytes, run.after.sceneBytes + 256 - narrowed, 'the mesh\'s bytes on the GPU and one material uniform');
      // Replaced by itself three times. While one scene replaces another, two copies live in the heap
      // (the new scene, read from the worker's buffer straight out of JS a part at a time, and the old
      // one until the new is up), so after any number of loads it needs about base + 2 × sceneBytes and
      // what fragmentation adds (here up to ~1.6 × more: 7 → 81 → 113 → 117 → 117 MB on WebGL2); if
      // replaced scenes were not freed, four loads would need base + 4 × sceneBytes at the least.
      const again = await p.evaluate(async () => {
        const m = [];
        for (let i = 0; i < 3; i++) { await window.physcam.loadScene('/generated/big.glb'); m.push(window.physcam.memory()); }
        return m;
      });
      const limit = run.before.wasmBytes + 4 * run.after.sceneBytes;
      assert.ok(again.at(-1).wasmBytes < limit, `wasm heap ${again.map((m) => m.wasmBytes)} vs ${limit}`);
      // Replaced by a small scene: what the scene holds (heap and GPU) goes down with it.
      await p.evaluate((u) => window.physcam.loadScene(u), SMALL);
      const small = await p.evaluate(() => ({ ...window.physcam.memory(), triangles: window.physcam.stats().triangles }));
      assert.ok(small.sceneBytes < run.after.sceneBytes / 50 && small.gpuBytes < run.after.gpuBytes / 50, JSON.stringify(small));
      // Its few vertices share one chunk, whose indices the GPU holds as 16-bit: 2 bytes each
      // instead of the heap's 4 (an even count here, so no padding), beside its one material's
      // uniform.
      assert.equal(small.gpuBytes, small.sceneBytes - 2 * 3 * small.triangles + 256, `16-bit indices on the GPU: ${JSON.stringify(small)}`);
      const longest = Math.max(...run.recent.slice(-Math.min(run.frames, run.recent.length)));
      console.log(`# ${backend}: ${triangles} triangles (${(glb.length / 1e6).toFixed(1)} MB) shown ${run.ms.toFixed(0)} ms after loadScene, `
        + `${run.frames} frames meanwhile, longest app frame ${longest.toFixed(1)} ms, main thread's longest gap while the worker read (${(gaps.reduce((a, b) => a + b, 0) / 1e3).toFixed(1)} s) ${Math.max(...gaps).toFixed(0)} ms; wasm heap ${(run.before.wasmBytes / 1e6).toFixed(0)} → `
        + `${(run.after.wasmBytes / 1e6).toFixed(0)} → ${again.map((m) => (m.wasmBytes / 1e6).toFixed(0)).join(' → ')} MB (replaced three times), JS heap `
        + `${(run.after.jsHeapBytes / 1e6).toFixed(0)} MB; scene ${(run.after.sceneBytes / 1e6).toFixed(1)} MB, GPU ${(run.after.gpuBytes / 1e6).toFixed(1)} MB; `
        + `after a small scene: scene ${(small.sceneBytes / 1e6).toFixed(2)} MB, GPU ${(small.gpuBytes / 1e6).toFixed(2)} MB`);
      assert.deepEqual(p.errors, []);
      await p.close();
    });

    test('a big file the worker cannot read is refused with the reason, and a missing ?scene= falls back to the default scene', onOneBackend(backend, { timeout: 300000 }), async (t) => {
      const p = await page(browser, backend);
      t.after(() => p.close().catch(() => {}));
      const before = (await p.evaluate(() => window.physcam.stats())).triangles;
      // 6 MB that claims to be a .glb but whose JSON chunk is not JSON: read in the worker.
      const bad = Buffer.alloc(6 << 20, 0x20);
      bad.writeUInt32LE(0x46546c67, 0); bad.writeUInt32LE(2, 4); bad.writeUInt32LE(bad.length, 8);
      bad.writeUInt32LE(bad.length - 20, 12); bad.writeUInt32LE(0x4e4f534a, 16); bad.write('{"asset": oops', 20);
      await p.route('**/generated/bad.glb', (r) => r.fulfill({ body: bad, contentType: 'model/gltf-binary' }));
      const res = await p.evaluate(() => window.physcam.loadScene('/generated/bad.glb').then(() => ({}), (e) => ({ error: e.message })));
      assert.match(res.error, /^bad\.glb: malformed binary glTF \(\.glb\): /);
      await badSaid(p);
      const after = await p.evaluate(() => ({ stats: window.physcam.stats(), messages: window.physcam.messages().map((m) => m.text) }));
      assert.equal(after.stats.triangles, before, 'the old scene stays');
      assert.ok(after.messages.some((m) => m.startsWith('scene not loaded: bad.glb: malformed binary glTF')), after.messages.join('\n'));
      assert.deepEqual(p.errors, []);
      await p.close();
      // ?scene= that is not there: the reason, then the default scene (not an empty page).
      const ctx = await browser.newContext({ viewport: { width: 1200, height: 760 } });
      t.after(() => ctx.close().catch(() => {}));
      await ctx.route('**/generated/missing.glb', (r) => r.fulfill({ status: 404, body: 'no' }));
      const q = await open(browser, backend, { query: 'scene=/generated/missing.glb', context: ctx });
      // (On a busy machine the default scene may come first, after the app's 4 s wait: then the
      // message says it stays.)
      await q.waitForFunction(() => window.physcam.messages().some((m) => m.text.includes('missing.glb')), null, { timeout: 20000 });
      const shown = await q.evaluate(() => ({ stats: window.physcam.stats(), messages: window.physcam.messages().map((m) => m.text) }));
      assert.equal(shown.stats.triangles, before, 'the default scene');
      assert.ok(shown.messages.some((m) => /^scene not loaded: missing\.glb: the server answered 404 .*\((showing the default scene|the previous scene stays)\)$/.test(m)), shown.messages.join('\n'));
      await ctx.close();
    });

    test('a new load cancels the one in progress, and Cancel keeps the scene shown', onOneBackend(backend, { timeout: 300000 }), async (t) => {
      const p = await page(browser, backend);
      t.after(() => p.close().catch(() => {}));
      const small = await p.evaluate((u) => window.physcam.loadScene(u), SMALL);
      // 1. Another scene opened while the worker reads the big one: the small one shows, the big
      //    one never does, and its promise says why.
      await startBig(p, 'reading meshes');
      await p.evaluate((u) => window.physcam.loadScene(u), SMALL);
      const big = await p.evaluate(() => window.bigLoad);
      assert.match(big.error, /^big\.glb: loading was cancelled: another scene was opened/);
      await frames(p, 6);
      assert.equal((await p.evaluate(() => window.physcam.stats())).triangles, small.triangles);
      // 2. A server slow to answer: the bar shows after a moment, over the scene still flying
      //    (the artifact), and its Cancel gives up the request.
      await p.evaluate(() => {
        window.bigLoad = window.physcam.loadScene('/generated/slow.glb').then((info) => ({ info }), (e) => ({ error: e.message }));
      });
      await p.waitForFunction(() => window.physcamSceneProgress?.text === 'waiting for the server', null, { timeout: 6000, polling: 20 });
      await saveArtifact(`big-model-progress-${backend}.png`, await p.screenshot());
      await p.click('#scene_progress button');
      assert.match((await p.evaluate(() => window.bigLoad)).error, /^slow\.glb: loading was cancelled$/);
      assert.equal(await p.$('#scene_progress'), null);
      // 3. Cancel while the worker reads it.
      await startBig(p, 'reading meshes', { cancel: true });
      assert.match((await p.evaluate(() => window.bigLoad)).error, /^big\.glb: loading was cancelled$/);
      // 4. Cancel while its parts go up to the GPU: the upload stops, the small scene stays.
      await startBig(p, 'uploading to the GPU', { cancel: true });
      assert.match((await p.evaluate(() => window.bigLoad)).error, /^big\.glb: loading was cancelled$/);
      await frames(p, 6);
      const stats = await p.evaluate(() => window.physcam.stats());
      assert.equal(stats.triangles, small.triangles);
      assert.equal(stats.uploading, null);
      assert.equal(await p.$('#scene_progress'), null);
      // Said as information, not as an error: the user asked for it.
      const messages = await p.evaluate(() => window.physcam.messages());
      const said = messages.filter((m) => m.text.startsWith('scene not loaded: big.glb: loading was cancelled'));
      assert.ok(said.length >= 3 && said.every((m) => m.level === 'info'), JSON.stringify(messages));
      assert.deepEqual(p.errors, []);
      await p.close();
    });
  });
}
