// Prints the viewer's performance figures for both backends (not a test: numbers for the notes).
// Navigation → first rendered frame with the scene (physcam.ready), and the median CPU time of the
// app's frame (input, physics, panel, publishing) over 120 frames on the default scene (the app's
// window: short enough for a software GPU's ~4 frames a second).
import { launch, url, frameTimes as frames } from './helpers.mjs';

const medianInterval = (t) => { const d = t.slice(1).map((v, i) => v - t[i]).sort((a, b) => a - b); return d[d.length >> 1] ?? NaN; };

for (const backend of ['webgl2', 'webgpu']) {
  const browser = await launch(backend);
  const firsts = [];
  let frame = null;
  let download = null;
  const RUNS = Number(process.env.MEASURE_RUNS || 5);
  for (let run = 0; run < RUNS; run++) {
    const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
    const t0 = Date.now();
    await page.goto(url(backend));
    const ready = await page.evaluate(() => window.physcam.ready.then(() => performance.now()));
    firsts.push({ wall: Date.now() - t0, nav: ready });
    if (run === RUNS - 1) {
      // What went over the wire (the server sends the precompressed .br where the browser takes it).
      download = await page.evaluate(() => performance.getEntriesByType('resource').concat(performance.getEntriesByType('navigation'))
        .reduce((acc, e) => ({ transfer: acc.transfer + (e.transferSize || 0), body: acc.body + (e.decodedBodySize || 0),
          wasm: e.name.endsWith('.wasm') ? e.transferSize : acc.wasm }), { transfer: 0, body: 0, wasm: 0 }));
      await frames(page, 130, 8000);
      frame = await page.evaluate(() => window.physcam.stats());
      // Frame intervals seen by the page over 60 frames or 4 s (display pacing, for context).
      frame.intervalMs = medianInterval(await frames(page, 61, 4000));
    }
    if (run === RUNS - 1) {
      // CPU per frame with 1 and with 4 views side by side (and the overview) on the default scene.
      const median = async () => {
        await frames(page, 130, 8000);
        return (await page.evaluate(() => window.physcam.stats())).frameMs;
      };
      frame.views1 = await median();
      await page.evaluate(() => window.physcam.compare(['acceleration-control', 'velocity-control', 'walkthrough', 'hand-held']));
      frame.views4 = await median();
      await page.evaluate(() => window.physcam.setOverview('top-down'));
      frame.views4overview = await median();
    }
    await page.close();
  }
  const nav = firsts.map((f) => f.nav).sort((a, b) => a - b);
  console.log(`${backend}: navigation → first frame ${nav.map((v) => v.toFixed(0)).join(', ')} ms (median ${nav[nav.length >> 1].toFixed(0)} ms); `
    + `median CPU per frame ${frame.frameMs.toFixed(3)} ms over ${frame.frameSamples} frames; frame interval ${frame.intervalMs.toFixed(1)} ms; ${frame.triangles} triangles; `
    + `downloaded ${(download.transfer / 1e6).toFixed(2)} MB (wasm ${(download.wasm / 1e6).toFixed(2)} MB) for ${(download.body / 1e6).toFixed(2)} MB of files; `
    + `CPU per frame, 1 view ${frame.views1.toFixed(3)} ms, 4 views ${frame.views4.toFixed(3)} ms (×${(frame.views4 / frame.views1).toFixed(2)}), 4 views + overview ${frame.views4overview.toFixed(3)} ms`);
  await browser.close();
}
