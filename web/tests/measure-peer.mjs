// Prints physcam next to the three.js peer (web/peer/, built by `cargo xtask measure`) on the same
// ~120 k-triangle model opened with `?scene=`, the same browser and flags, five interleaved loads
// each: navigation → the first frame showing the model, the median CPU time per frame, and the
// median interval between frames (on a software GPU mostly the time it takes to draw one).
// Not a test: figures and their ratios for the notes.
import { launch, url, BASE, frameTimes as frames } from './helpers.mjs';

const MODEL = '/measure/knot.glb';
const RUNS = Number(process.env.PEER_RUNS || 5);
const median = (v) => { const s = [...v].sort((a, b) => a - b); return s[s.length >> 1]; };
// The median interval between 40 animation frames (or those of 4 s), in the page.
const interval = async (page) => {
  const t = await frames(page, 41, 4000);
  const d = t.slice(1).map((x, i) => x - t[i]).sort((a, b) => a - b);
  return d[d.length >> 1] ?? NaN;
};

async function physcam(browser, backend) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(url(backend, { query: `scene=${MODEL}` }), { timeout: 120000 });
  await page.evaluate(() => window.physcam.ready);
  const triangles = 120000 + 12; // the knot (2000 × 30 × 2) and the plinth (12)
  // The time the first frame with a scene was submitted (as the peer's: after its first render()),
  // once that scene is the model: the model is what the first frame shows.
  const shown = await page.evaluate(async (n) => {
    while (window.physcam.stats().triangles !== n) await new Promise((r) => requestAnimationFrame(r));
    const t = window.physcamTimings;
    if (t.firstFrameTriangles !== n) throw new Error(`the first frame showed ${t.firstFrameTriangles} triangles, not the model`);
    return t.firstFrame;
  }, triangles);
  await frames(page, 130, 8000);
  const frameMs = (await page.evaluate(() => window.physcam.stats())).frameMs;
  const intervalMs = await interval(page);
  await page.close();
  return { shown, frameMs, intervalMs };
}

async function peer(browser) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(`${BASE}peer/three-viewer.html?scene=${MODEL}`, { timeout: 120000 });
  await page.waitForFunction(() => window.peer && (window.peer.frameMs !== undefined || window.peer.error), null, { timeout: 120000 });
  const p = await page.evaluate(() => window.peer);
  const intervalMs = p.error ? 0 : await interval(page);
  await page.close();
  if (p.error) throw new Error(`the three.js peer failed: ${p.error}`);
  return { shown: p.firstFrame, frameMs: p.frameMs, intervalMs, triangles: p.triangles };
}

for (const backend of ['webgl2', 'webgpu']) {
  const browser = await launch(backend);
  const ours = [];
  const theirs = [];
  for (let i = 0; i < RUNS; i++) {
    ours.push(await physcam(browser, backend));
    theirs.push(await peer(browser));
  }
  await browser.close();
  const summary = (rs) => ({ shown: median(rs.map((r) => r.shown)), frame: median(rs.map((r) => r.frameMs)), interval: median(rs.map((r) => r.intervalMs)) });
  const [a, b] = [summary(ours), summary(theirs)];
  console.log(`${backend} (three.js on WebGL in both runs), ${theirs[0].triangles} triangles via ?scene=: `
    + `navigation → model shown: physcam ${a.shown.toFixed(0)} ms, three.js ${b.shown.toFixed(0)} ms (physcam/three.js ×${(a.shown / b.shown).toFixed(2)}); `
    + `CPU per frame: physcam ${a.frame.toFixed(3)} ms, three.js ${b.frame.toFixed(3)} ms (×${(a.frame / b.frame).toFixed(2)}); `
    + `frame interval: physcam ${a.interval.toFixed(1)} ms, three.js ${b.interval.toFixed(1)} ms (×${(a.interval / b.interval).toFixed(2)}); `
    + `runs: physcam ${ours.map((r) => r.shown.toFixed(0)).join(', ')}; three.js ${theirs.map((r) => r.shown.toFixed(0)).join(', ')} ms`);
}
