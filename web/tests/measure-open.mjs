// `cargo xtask measure open`: how fast a page opens, first visit and repeat visit, on both
// backends, for the default scene, the project's 120 k-triangle model (one mesh) and a CAD-like
// one (340 nodes, meshes and materials), physcam interleaved with the three.js peer (GLTFLoader +
// OrbitControls). Times are taken in the page: navigation → the first frame that shows the whole
// model (physcam: `physcamTimings.firstFrame` once that frame showed the model; the peer: after its
// first render()). A first visit is a browser with a new profile (nothing cached or compiled), in
// which a page of the same site has started the backend's GPU side first, as in a browser that is
// already running (without it, each first visit also paid for the browser's GPU set-up, on WebGPU
// 55 or 150+ ms by how the GPU process started); a repeat visit opens the page again in it after a
// short session (the HTTP cache, V8's compiled JavaScript and the GPU's compiled shaders warm; V8
// does not keep physcam's compiled wasm: docs/performance.md, "What the start does"). Not a
// test: a table.
import { launchProfile, url, warmUp, AWAY_MS, BASE } from './helpers.mjs';

const RUNS = Number(process.env.OPEN_RUNS || 7);
// The table's time is bounded (a slow hour here makes every load 1.5–2× longer): each row takes
// rounds until it has RUNS or another round (as long as its rounds so far) would pass its share of
// OPEN_BUDGET_S, and at least three.
const BUDGET_MS = Number(process.env.OPEN_BUDGET_S || 240) * 1000;
const LEAST_RUNS = Math.min(3, RUNS);
// OPEN_ONLY=cad (a part of a model's name) measures that model only.
const ALL_MODELS = [
  { name: 'default scene', query: '' },
  { name: 'knot, 120 k triangles, 1 mesh', query: 'scene=/measure/knot.glb', file: '/measure/knot.glb' },
  { name: 'CAD-like, 118 k triangles, 340 meshes', query: 'scene=/measure/cad.glb', file: '/measure/cad.glb' },
];
const MODELS = ALL_MODELS.filter((m) => !process.env.OPEN_ONLY || m.name.includes(process.env.OPEN_ONLY));

// Navigation → the first frame with the model, in one page.
async function physcam(page, backend, model) {
  await page.goto(url(backend, { query: model.query }), { timeout: 120000 });
  await page.evaluate(() => window.physcam.ready);
  return page.evaluate(async (wantModel) => {
    // The model is shown once the scene is no longer the default one (or at once for the default).
    for (;;) {
      const t = window.physcamTimings;
      const s = window.physcam.stats();
      if (t?.firstFrame !== undefined && (!wantModel || (s.triangles > 0 && t.firstFrameTriangles === s.triangles))) return t.firstFrame;
      if (wantModel && t?.firstFrame !== undefined && t.firstFrameTriangles !== s.triangles && s.triangles > 0 && s.uploading === null) {
        throw new Error(`the first frame showed ${t.firstFrameTriangles} triangles, the model has ${s.triangles}`);
      }
      await new Promise((r) => requestAnimationFrame(r));
    }
  }, !!model.file);
}

async function peer(page, model) {
  await page.goto(`${BASE}peer/three-viewer.html?scene=${model.file}`, { timeout: 120000 });
  await page.waitForFunction(() => window.peer && (window.peer.firstFrame !== undefined || window.peer.error), null, { timeout: 120000 });
  const p = await page.evaluate(() => window.peer);
  if (p.error) throw new Error(`the three.js peer failed: ${p.error}`);
  return p.firstFrame;
}

/** How long the first visit stays open before the repeat visit: a visitor's session, in which V8
 *  writes the page's compiled JavaScript to its cache (a session of 5 s gave the same times). */
const SESSION_MS = 1000;

// A first visit and a repeat visit in a browser of their own with a new profile: [first, repeat]
// ms. The first visit finds nothing of the page's compiled (no wasm or JS code cache, no GPU
// shader cache, no HTTP cache), the repeat visit what the first left, as a visitor who comes back
// does.
async function visits(backend, open) {
  const context = await launchProfile(backend, { viewport: { width: 1280, height: 800 } });
  await warmUp(context, backend);
  const out = [];
  for (let i = 0; i < 2; i++) {
    const page = await context.newPage();
    await page.bringToFront();
    out.push(await open(page));
    if (i === 0) await page.waitForTimeout(SESSION_MS);
    await page.close();
    if (i === 0) await new Promise((r) => setTimeout(r, AWAY_MS));
  }
  await context.close();
  return out;
}

const stats = (v) => {
  const s = [...v].sort((a, b) => a - b);
  return `${s[s.length >> 1].toFixed(0)} (${s[0].toFixed(0)}–${s.at(-1).toFixed(0)})`;
};
const median = (v) => [...v].sort((a, b) => a - b)[v.length >> 1];

const rows = [];
for (const backend of ['webgpu', 'webgl2']) {
  for (const model of MODELS) {
    const ours = { first: [], repeat: [] };
    const theirs = { first: [], repeat: [] };
    const started = performance.now();
    const share = BUDGET_MS / (2 * MODELS.length);
    const fits = (i) => { const spent = performance.now() - started; return spent + spent / i <= share; };
    for (let i = 0; i < RUNS && (i < LEAST_RUNS || fits(i)); i++) {
      const [a, b] = await visits(backend, (page) => physcam(page, backend, model));
      ours.first.push(a);
      ours.repeat.push(b);
      if (model.file) {
        const [c, d] = await visits(backend, (page) => peer(page, model));
        theirs.first.push(c);
        theirs.repeat.push(d);
      }
    }
    for (const visit of ['first', 'repeat']) {
      const ratio = model.file ? `×${(median(ours[visit]) / median(theirs[visit])).toFixed(2)}` : '—';
      rows.push(`| ${backend} | ${model.name} | ${visit} | ${stats(ours[visit])} | ${model.file ? stats(theirs[visit]) : '—'} | ${ratio} | ${ours[visit].length} |`);
    }
    console.log(rows.slice(-2).join('\n'));
  }
}
console.log(`\nnavigation → first frame with the whole model, ms, median (range) of up to ${RUNS} interleaved loads each (as many as ${(BUDGET_MS / 1000).toFixed(0)} s allowed)\n`);
console.log('| backend | model | visit | physcam | three.js | physcam ÷ three.js | loads |');
console.log('|---|---|---|---|---|---|---|');
console.log(rows.join('\n'));
