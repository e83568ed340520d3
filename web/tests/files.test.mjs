// Real-world glTF files in the browser, on WebGPU and on WebGL2: compressed and quantized copies of
// the default scene and a fixture, made in this run by npm gltfpack and glTF-Transform (the tools
// people export with), load with the plain file's triangle count and bounds; the Khronos validator
// finds no errors in them; the decoders are fetched only for files that need them; refusals say
// the reason first and keep the old scene; the materials scene looks as three.js draws it; images
// (WebP too) are decoded by the browser, exactly.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';
import { launch, open, frames, saveArtifact, decodePng, encodePng, sideBySide, rotate, BASE, onOneBackend } from './helpers.mjs';

const WEB = fileURLToPath(new URL('../', import.meta.url));
const BIN = join(WEB, 'node_modules/.bin');
const SOURCES = { default: join(WEB, 'assets/default.glb'), terrain: join(WEB, 'tests/fixtures/terrain.glb') };

/** name → bytes of every generated file (a .gltf's .bin beside it), and what each one uses. */
function makeFiles() {
  const dir = mkdtempSync(join(tmpdir(), 'physcam-files-'));
  const made = [];
  for (const [source, input] of Object.entries(SOURCES)) {
    const run = (tool, args, name) => {
      execFileSync(join(BIN, tool), args(join(dir, name)), { stdio: 'pipe' });
      made.push({ source, name });
    };
    run('gltfpack', (out) => ['-i', input, '-o', out], `${source}-gltfpack-quantized.glb`);
    run('gltfpack', (out) => ['-i', input, '-o', out, '-cc'], `${source}-gltfpack-meshopt.glb`);
    run('gltf-transform', (out) => ['quantize', input, out], `${source}-gt-quantized.glb`);
    run('gltf-transform', (out) => ['meshopt', input, out], `${source}-gt-meshopt.glb`);
    run('gltf-transform', (out) => ['draco', input, out], `${source}-gt-draco.glb`);
    run('gltf-transform', (out) => ['draco', input, out], `${source}-gt-draco.gltf`); // + .bin (+ images)
    run('gltf-transform', (out) => ['webp', input, out], `${source}-gt-webp.glb`); // EXT_texture_webp, required
  }
  const files = new Map(readdirSync(dir).map((f) => [f, readFileSync(join(dir, f))]));
  for (const [source, input] of Object.entries(SOURCES)) files.set(`${source}-plain.glb`, readFileSync(input));
  return { made, files };
}

function extensionsUsed(bytes, name) {
  const json = name.endsWith('.glb') ? bytes.subarray(20, 20 + bytes.readUInt32LE(12)) : bytes;
  return JSON.parse(json.toString('utf8')).extensionsUsed || [];
}

const loadScene = (page, u) => page.evaluate(async (u) => {
  try { return await window.physcam.loadScene(u); } catch (e) { return { error: e.message }; }
}, u);
/** Loads `bytes` as a file called `name` (as a dropped file arrives). */
const loadBytes = (page, bytes, name) => page.evaluate(async ({ bytes, name }) => {
  try { return await window.physcam.loadScene(new Uint8Array(bytes).buffer, name); } catch (e) { return { error: e.message }; }
}, { bytes: Array.from(bytes), name });

for (const backend of ['webgl2', 'webgpu']) {
  describe(`real-world files on ${backend}`, () => {
    let browser;
    let generated;
    before(async () => {
      browser = await launch(backend);
      generated = makeFiles();
    });
    after(async () => { await browser?.close(); });

    async function openWithFiles(options) {
      const page = await open(browser, backend, options);
      page.requested = [];
      page.on('request', (r) => page.requested.push(new URL(r.url()).pathname));
      await page.route('**/generated/*', (route) => {
        const body = generated.files.get(decodeURIComponent(new URL(route.request().url()).pathname.split('/').pop()));
        return body ? route.fulfill({ body, contentType: 'application/octet-stream' }) : route.fulfill({ status: 404 });
      });
      return page;
    }

    test('gltfpack and glTF-Transform output (meshopt, Draco, quantized) loads like the plain file', onOneBackend(backend), async () => {
      const page = await openWithFiles();
      assert.ok(!page.requested.some((p) => p.includes('decoders/') || p.endsWith('gltf-decode.js')), 'nothing decoder-related before a compressed file');
      const plain = {};
      for (const [source] of Object.entries(SOURCES)) {
        plain[source] = await loadScene(page, `/generated/${source}-plain.glb`);
        assert.ok(plain[source].triangles > 0, JSON.stringify(plain[source]));
      }
      assert.ok(!page.requested.some((p) => p.includes('decoders/')), 'plain files load no decoder');
      const seen = new Set();
      for (const { source, name } of generated.made) {
        const bytes = generated.files.get(name);
        const used = extensionsUsed(bytes, name);
        used.forEach((e) => seen.add(e));
        // The Khronos validator on what the tools wrote (the .gltf with its .bin beside it).
        const report = await validator.validateBytes(new Uint8Array(bytes), {
          uri: name,
          externalResourceFunction: (uri) => Promise.resolve(new Uint8Array(generated.files.get(decodeURIComponent(uri)))),
        });
        assert.equal(report.issues.numErrors, 0, `${name}: ${JSON.stringify(report.issues.messages.slice(0, 3))}`);

        const before = page.requested.length;
        const r = await loadScene(page, `/generated/${name}`);
        assert.ok(!r.error, `${name}: ${r.error}`);
        // Every image decoded (by the browser: PNG, JPEG, WebP; external ones of the .gltf too).
        assert.deepEqual(r.warnings.filter((w) => w.includes('skipped')), [], name);
        const want = plain[source];
        assert.equal(r.triangles, want.triangles, `${name} (${used.join(', ')}) triangles`);
        // Quantized positions are off by up to half a step: 2^-14 of the extent with the tools'
        // default 14 bits (gltfpack) / 16 bits (glTF-Transform), so 1e-3 of the diagonal is loose.
        const diag = Math.hypot(...want.bounds.max.map((x, i) => x - want.bounds.min[i]));
        for (const k of ['min', 'max']) {
          r.bounds[k].forEach((x, i) => assert.ok(Math.abs(x - want.bounds[k][i]) <= 1e-3 * diag,
            `${name}: bounds.${k}[${i}] ${x} vs ${want.bounds[k][i]}`));
        }
        const fetched = page.requested.slice(before);
        const compressed = used.some((e) => e.includes('compression'));
        assert.equal(fetched.some((p) => p.endsWith('gltf-decode.js') || p.includes('decoders/')) && !compressed, false,
          `${name}: a file without mesh compression fetched a decoder`);
        if (name === 'default-gltfpack-meshopt.glb') {
          await frames(page, 4);
          saveArtifact(`files-meshopt-default-${backend}.png`, await page.screenshot());
        }
      }
      for (const e of ['KHR_draco_mesh_compression', 'EXT_meshopt_compression', 'KHR_mesh_quantization', 'EXT_texture_webp']) assert.ok(seen.has(e), `a file used ${e}`);
      // KHR_meshopt_compression (the ratified name, same JSON): gltfpack's file renamed.
      const ext = Buffer.from(generated.files.get('default-gltfpack-meshopt.glb'));
      const jsonEnd = 20 + ext.readUInt32LE(12);
      ext.write(ext.toString('latin1', 20, jsonEnd).replaceAll('EXT_meshopt_compression', 'KHR_meshopt_compression'), 20, 'latin1');
      const khr = await loadBytes(page, ext, 'khr.glb');
      assert.equal(khr.triangles, plain.default.triangles, khr.error);
      // Each decoder was fetched once however many files used it.
      assert.equal(page.requested.filter((p) => p.endsWith('draco_decoder.wasm')).length, 1);
      assert.equal(page.requested.filter((p) => p.endsWith('meshopt_decoder.module.js')).length, 1);
      assert.deepEqual(page.errors, []);
      await page.context().close();
    });

    test('images are decoded by the browser, exactly: WebP from glTF-Transform draws its texture, transparent pixels keep their colour', async () => {
      const page = await openWithFiles();
      // The default scene's ground is a white material times the grass texture: drawn untextured it
      // would be grey-white, with it green. The WebP copy (lossy) looks as the PNG one does.
      const ground = async (name) => {
        const loaded = await loadScene(page, `/generated/${name}`);
        assert.ok(!loaded.error && loaded.warnings.length === 0, `${name}: ${loaded.error || loaded.warnings}`);
        await page.evaluate(() => window.physcam.goToViewpoint('gallery doorway'));
        await frames(page, 3);
        await page.waitForFunction(() => {
          const s = window.physcam.state();
          return Math.hypot(...s.velocity) < 1e-3 && Math.hypot(...s.angularVelocity) < 1e-3;
        }, null, { timeout: 30000 });
        await frames(page, 3);
        const [x, y, w, h] = (await page.evaluate(() => window.physcam.panes()))[0].rect;
        const shot = await page.screenshot({ clip: { x, y, width: w, height: h } });
        const img = decodePng(shot);
        // Ground: low in the view, at its right, where no overlay is drawn (the mount diagram is bottom
        // left, the messages beside it up to 190 px from the right edge, the frame time below).
        let [r, g, b, n] = [0, 0, 0, 0];
        for (let yy = Math.floor(img.height * 0.72); yy < img.height * 0.9; yy += 2) {
          for (let xx = Math.floor(img.width * 0.8); xx < img.width * 0.97; xx += 2) {
            const i = (yy * img.width + xx) * 4;
            r += img.rgba[i]; g += img.rgba[i + 1]; b += img.rgba[i + 2]; n++;
          }
        }
        return { shot, mean: [r / n, g / n, b / n] };
      };
      const png = await ground('default-plain.glb');
      const webp = await ground('default-gt-webp.glb');
      // Over 4 MB (its binary chunk padded), the same file goes to the scene worker, which decodes
      // its images there with the same decoders.
      const small = generated.files.get('default-gt-webp.glb');
      const pad = 5 << 20;
      const big = Buffer.concat([small, Buffer.alloc(pad)]);
      const binAt = 20 + small.readUInt32LE(12);
      big.writeUInt32LE(big.length, 8);
      big.writeUInt32LE(small.readUInt32LE(binAt) + pad, binAt);
      generated.files.set('default-gt-webp-big.glb', big);
      await page.evaluate(() => { window.physcamSceneProgressLog = []; });
      const inWorker = await ground('default-gt-webp-big.glb');
      saveArtifact(`files-webp-ground-worker-${backend}.png`, inWorker.shot);
      const stages = await page.evaluate(() => window.physcamSceneProgressLog);
      assert.ok(stages.includes('decoding images') && stages.includes('reading meshes'), `worker stages: ${stages}`);
      inWorker.mean.forEach((c, i) => assert.ok(Math.abs(c - webp.mean[i]) < 3, `worker's ground ${inWorker.mean} vs ${webp.mean}`));
      saveArtifact(`files-webp-ground-${backend}.png`, encodePng(sideBySide([decodePng(png.shot), decodePng(webp.shot)])));
      assert.ok(webp.mean[1] > webp.mean[0] + 10 && webp.mean[1] > webp.mean[2] + 10, `green ground: ${webp.mean}`);
      webp.mean.forEach((c, i) => assert.ok(Math.abs(c - png.mean[i]) < 6, `WebP ground ${webp.mean} vs PNG ${png.mean}`));
      assert.ok(page.requested.some((p) => p.endsWith('image-decode.js')), 'the decoder module was fetched for images');

      // Exact pixels: an RGBA PNG whose transparent and faint pixels have colours (a 2D canvas would
      // premultiply them away), an opaque one, a broken one, and one whose bytes were missing.
      const faint = Uint8Array.from([10, 200, 30, 0, 250, 5, 60, 3, 1, 2, 3, 128, 255, 255, 255, 255]);
      const opaque = Uint8Array.from([9, 99, 199, 255, 200, 100, 0, 255, 1, 2, 3, 255, 4, 5, 6, 255]);
      const images = [faint, opaque].map((rgba) => Array.from(encodePng({ width: 2, height: 2, rgba })));
      const out = await page.evaluate(async (images) => {
        const { decodeImages } = await import('/image-decode.js');
        const d = await decodeImages([
          ...images.map((b) => ({ mime: 'image/png', bytes: new Uint8Array(b) })),
          { mime: 'image/jpeg', bytes: new Uint8Array([1, 2, 3]) },
          'image 3 `tex.png` is an external file',
        ]);
        return { sizes: d.sizes, pixels: d.pixels.map((p) => Array.from(p)), errors: d.errors };
      }, images);
      assert.deepEqual(out.sizes, [2, 2, 2, 2, 0, 0, 0, 0]);
      assert.deepEqual(out.pixels[0], Array.from(faint), 'transparent pixels keep their colour');
      assert.deepEqual(out.pixels[1], Array.from(opaque));
      assert.equal(out.errors[0], '');
      assert.match(out.errors[2], /^the browser cannot decode it as image\/jpeg/);
      assert.equal(out.errors[3], 'image 3 `tex.png` is an external file');
      assert.deepEqual(page.errors, []);
      await page.context().close();
    });

    test('PBR materials look as three.js draws them under the same light (side-by-side artifact)', async () => {
      const page = await openWithFiles();
      const fixture = readFileSync(join(WEB, 'tests/fixtures/materials.glb'));
      generated.files.set('materials.glb', fixture);
      const report = await validator.validateBytes(new Uint8Array(fixture));
      assert.equal(report.issues.numErrors, 0, JSON.stringify(report.issues.messages.slice(0, 3)));
      const r = await loadScene(page, '/generated/materials.glb');
      assert.ok(!r.error, r.error);
      await page.evaluate(() => window.physcam.goToViewpoint('materials'));
      await frames(page, 8);
      await page.waitForTimeout(4500); // the "loaded" message fades
      const s = await page.evaluate(() => window.physcam.state());
      const pane = (await page.evaluate(() => window.physcam.panes()))[0];
      const [x, y, w, h] = pane.rect;
      // What physcam draws over its view (the mount diagram, the HUD, the label): no object is
      // compared where one of them is.
      const overlays = [pane.mount, pane.hud, pane.label].filter(Boolean).map(([ox, oy, ow, oh]) => [ox - x, oy - y, ow, oh]);
      const covered = ([px, py], half) => overlays.some(([ox, oy, ow, oh]) => px + half >= ox && px - half <= ox + ow && py + half >= oy && py - half <= oy + oh);
      const ours = decodePng(await page.screenshot({ clip: { x, y, width: w, height: h } }));
      // three.js: GLTFLoader + MeshStandardMaterial, physcam's sky as environment and its sun.
      const ctx = await browser.newContext({ viewport: { width: w, height: h } });
      const peer = await ctx.newPage();
      await peer.route('**/generated/*', (route) => route.fulfill({ body: fixture, contentType: 'model/gltf-binary' }));
      const query = new URLSearchParams({ scene: '/generated/materials.glb', eye: s.position.join(','), q: s.orientation.join(','), fov: '1' });
      await peer.goto(`${BASE}peer/three-look.html?${query}`);
      await peer.waitForFunction(() => window.peer.ready || window.peer.error, null, { timeout: 60000 });
      assert.equal(await peer.evaluate(() => window.peer.error), undefined);
      const theirs = decodePng(await peer.screenshot());
      await ctx.close();
      saveArtifact(`materials-physcam-vs-threejs-${backend}.png`, encodePng(sideBySide([ours, theirs])));
      // Compare mean colours where each object is (projected through the camera, as both draw it).
      const f = h / 2 / Math.tan(0.5);
      const conj = [s.orientation[0], -s.orientation[1], -s.orientation[2], -s.orientation[3]];
      const pixel = (p) => {
        const c = rotate(conj, p.map((v, i) => v - s.position[i]));
        return [Math.round(w / 2 + f * c[0] / -c[2]), Math.round(h / 2 - f * c[1] / -c[2])];
      };
      const mean = (img, [px, py], half) => {
        const sum = [0, 0, 0]; let n = 0;
        for (let yy = py - half; yy <= py + half; yy++) for (let xx = px - half; xx <= px + half; xx++) {
          const i = (yy * img.width + xx) * 4;
          for (let k = 0; k < 3; k++) sum[k] += img.rgba[i + k];
          n++;
        }
        return sum.map((v) => v / n);
      };
      const places = [];
      for (const [row, yc] of [['gold', 2.3], ['red', 1.35]]) {
        [0.05, 0.25, 0.5, 0.75, 1].forEach((rough, k) => places.push([`${row} roughness ${rough}`, [-2 + k, yc, 0], 6]));
      }
      places.push(['bumpy box', [-2.5, 0.35, 0.95], 10], ['glow panel', [-1.25, 0.45, 0.6], 10], ['glass box', [1.25, 0.35, 0.95], 8],
        ['tiled panel', [2.5, 0.45, 0.6], 12], ['floor', [0, 0, 3], 8], ['sky', [0, 12, -20], 6]);
      const rows = [];
      let worst = 0;
      for (const [name, p, half] of places) {
        if (covered(pixel(p), half)) { rows.push(`${name}: under an overlay in physcam's view, not compared`); continue; }
        const a = mean(ours, pixel(p), half);
        const b = mean(theirs, pixel(p), half);
        const d = Math.max(...a.map((v, i) => Math.abs(v - b[i])));
        worst = Math.max(worst, d);
        rows.push(`${name}: physcam ${a.map(Math.round)} three.js ${b.map(Math.round)} (Δ ${d.toFixed(0)})`);
      }
      console.log(`materials, ${backend}, mean sRGB per object:\n  ${rows.join('\n  ')}`);
      // Same light, same maps: each object's mean colour within 8 % of three.js's (measured: 5 %, the
      // roughest gold, where PMREM's blur and the analytic sky lobe differ most).
      assert.ok(worst <= 0.08 * 255, rows.join('\n'));
      assert.ok(rows.filter((r) => r.includes('Δ')).length >= 13, `most objects compared:\n${rows.join('\n')}`);
      assert.deepEqual(page.errors, []);
      await page.context().close();
    });

    test('compressed files that cannot be read are refused with the reason first; the old scene stays', onOneBackend(backend), async () => {
      const page = await openWithFiles();
      // The decoder cannot be fetched: said, and the default scene stays.
      await page.route('**/decoders/draco_decoder.wasm', (route) => route.fulfill({ status: 404 }));
      const before = (await page.evaluate(() => window.physcam.stats())).triangles;
      let r = await loadScene(page, '/generated/default-gt-draco.glb');
      assert.match(r.error, /^default-gt-draco\.glb: the file uses KHR_draco_mesh_compression, and its decoder could not be loaded \(the server answered 404/);
      // Damaged Draco data (the decoder now loads): the mesh that does not decode is named.
      await page.unroute('**/decoders/draco_decoder.wasm');
      const draco = Buffer.from(generated.files.get('default-gt-draco.glb'));
      const binStart = 20 + draco.readUInt32LE(12) + 8;
      for (let i = binStart + 64; i < Math.min(draco.length, binStart + 4096); i++) draco[i] ^= 0x5a;
      r = await loadBytes(page, draco, 'damaged.glb');
      assert.match(r.error ?? 'loaded', /^damaged\.glb: mesh \d+ primitive \d+: /);
      // Cut short: how many bytes arrived, of how many.
      const meshopt = generated.files.get('default-gltfpack-meshopt.glb');
      r = await loadBytes(page, meshopt.subarray(0, 20000), 'cut.glb');
      assert.match(r.error, /^cut\.glb: malformed binary glTF \(\.glb\): the file ends after 20000 of \d+ bytes/);
      // KTX2 textures: declined in one sentence.
      const plain = readFileSync(SOURCES.default);
      const jsonLength = plain.readUInt32LE(12);
      const json = JSON.parse(plain.subarray(20, 20 + jsonLength).toString());
      json.extensionsUsed = ['KHR_texture_basisu'];
      json.extensionsRequired = ['KHR_texture_basisu'];
      const text = Buffer.from(JSON.stringify(json).padEnd(Math.ceil(JSON.stringify(json).length / 4) * 4, ' '));
      const bin = plain.subarray(20 + jsonLength);
      const head = Buffer.alloc(20);
      head.write('glTF', 0); head.writeUInt32LE(2, 4); head.writeUInt32LE(20 + text.length + bin.length, 8);
      head.writeUInt32LE(text.length, 12); head.write('JSON', 16);
      r = await loadBytes(page, Buffer.concat([head, text, bin]), 'ktx2.glb');
      assert.match(r.error, /^ktx2\.glb: the file uses KHR_texture_basisu, which physcam does not read \(KTX2/);
      await frames(page, 3);
      assert.equal((await page.evaluate(() => window.physcam.stats())).triangles, before, 'the old scene stays');
      assert.deepEqual(page.errors, []);
      await page.context().close();
    });
  });
}

// A .gltf whose data file the server does not have: the message says which file, where and what the
// server answered (not advice to load it from its URL, which the user did). One backend: the page's
// fetch is the same on both.
describe('a .gltf whose .bin or texture is missing', () => {
  let browser;
  before(async () => { browser = await launch('webgl2'); });
  after(async () => { await browser?.close(); });

  test('names the file and the server\'s answer, and keeps the scene shown', async () => {
    const page = await open(browser, 'webgl2');
    const gltf = {
      asset: { version: '2.0' },
      buffers: [{ uri: 'missing-geometry.bin', byteLength: 36 }],
      bufferViews: [{ buffer: 0, byteLength: 36 }],
      accessors: [{ bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] }],
      meshes: [{ primitives: [{ attributes: { POSITION: 0 } }] }],
      nodes: [{ mesh: 0 }],
      scenes: [{ nodes: [0] }],
    };
    await page.route('**/virtual/missing.gltf', (route) => route.fulfill({ status: 200, contentType: 'model/gltf+json', body: JSON.stringify(gltf) }));
    await page.route('**/virtual/missing-geometry.bin', (route) => route.fulfill({ status: 404, body: 'not here' }));
    const before = await page.evaluate(() => window.physcam.stats().triangles);
    const error = await page.evaluate(() => window.physcam.loadScene('virtual/missing.gltf').then(() => null, (e) => e.message));
    assert.ok(error, 'the load is refused');
    assert.match(error, /^missing\.gltf: its data file missing-geometry\.bin could not be fetched from http:\/\/[^ ]+\/virtual\/missing-geometry\.bin: the server answered 404/, error);
    assert.doesNotMatch(error, /load the scene from its URL/);
    await frames(page, 3);
    const texts = (await page.evaluate(() => window.physcam.messages())).map((m) => m.text);
    assert.ok(texts.some((t) => t.startsWith('scene not loaded: missing.gltf: its data file missing-geometry.bin could not be fetched') && t.includes('404')), texts.join(' | '));
    assert.equal(await page.evaluate(() => window.physcam.stats().triangles), before, 'the scene shown stays');
    assert.deepEqual(page.errors, []);
  });

  test('a missing texture: the scene loads untextured and the warning names the file and the answer', async () => {
    const page = await open(browser, 'webgl2');
    // One triangle (positions, then texture coordinates) in a data URI; its texture a file that is not there.
    const data = Buffer.alloc(60);
    [0, 0, 0, 1, 0, 0, 0, 1, 0].forEach((v, i) => data.writeFloatLE(v, 4 * i));
    [0, 0, 1, 0, 0, 1].forEach((v, i) => data.writeFloatLE(v, 36 + 4 * i));
    const gltf = {
      asset: { version: '2.0' },
      buffers: [{ uri: `data:application/octet-stream;base64,${data.toString('base64')}`, byteLength: 60 }],
      bufferViews: [{ buffer: 0, byteLength: 36 }, { buffer: 0, byteOffset: 36, byteLength: 24 }],
      accessors: [
        { bufferView: 0, componentType: 5126, count: 3, type: 'VEC3', min: [0, 0, 0], max: [1, 1, 0] },
        { bufferView: 1, componentType: 5126, count: 3, type: 'VEC2' },
      ],
      images: [{ uri: 'missing-texture.png' }],
      textures: [{ source: 0 }],
      materials: [{ pbrMetallicRoughness: { baseColorTexture: { index: 0 } } }],
      meshes: [{ primitives: [{ attributes: { POSITION: 0, TEXCOORD_0: 1 }, material: 0 }] }],
      nodes: [{ mesh: 0 }],
      scenes: [{ nodes: [0] }],
    };
    await page.route('**/virtual/untextured.gltf', (route) => route.fulfill({ status: 200, contentType: 'model/gltf+json', body: JSON.stringify(gltf) }));
    await page.route('**/virtual/missing-texture.png', (route) => route.fulfill({ status: 404, body: 'not here' }));
    const info = await page.evaluate(() => window.physcam.loadScene('virtual/untextured.gltf'));
    assert.equal(info.triangles, 1, 'the geometry loads');
    const warning = info.warnings.find((w) => w.includes('missing-texture.png'));
    assert.ok(warning, info.warnings.join(' | '));
    assert.match(warning, /missing-texture\.png could not be fetched from http:\/\/[^ ]+\/virtual\/missing-texture\.png: the server answered 404/, warning);
    assert.doesNotMatch(warning, /load the scene from its URL/);
    assert.deepEqual(page.errors, []);
  });
});
