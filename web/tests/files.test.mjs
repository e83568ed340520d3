// Real-world glTF files in the browser, on WebGPU and on WebGL2: compressed and quantized copies of
// the default scene and a fixture, made in this run by npm gltfpack and glTF-Transform (the tools
// people export with), load with the plain file's triangle count and bounds; the Khronos validator
// finds no errors in them; the decoders are fetched only for files that need them; refusals say
// the reason first and keep the old scene.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';
import { launch, open, frames, saveArtifact } from './helpers.mjs';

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

    test('gltfpack and glTF-Transform output (meshopt, Draco, quantized) loads like the plain file', async () => {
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
      for (const e of ['KHR_draco_mesh_compression', 'EXT_meshopt_compression', 'KHR_mesh_quantization']) assert.ok(seen.has(e), `a file used ${e}`);
      // Each decoder was fetched once however many files used it.
      assert.equal(page.requested.filter((p) => p.endsWith('draco_decoder.wasm')).length, 1);
      assert.equal(page.requested.filter((p) => p.endsWith('meshopt_decoder.module.js')).length, 1);
      assert.deepEqual(page.errors, []);
      await page.context().close();
    });

    test('compressed files that cannot be read are refused with the reason first; the old scene stays', async () => {
      const page = await openWithFiles();
      // The decoder cannot be fetched: said, and the default scene stays.
      await page.route('**/decoders/draco_decoder.wasm', (route) => route.fulfill({ status: 404 }));
      const before = (await page.evaluate(() => window.physcam.stats())).triangles;
      let r = await loadScene(page, '/generated/default-gt-draco.glb');
      assert.match(r.error, /^default-gt-draco\.glb: the file uses KHR_draco_mesh_compression, and its decoder could not be loaded \(the server answered 404/);
      // Cut short: how many bytes arrived, of how many.
      const meshopt = generated.files.get('default-gltfpack-meshopt.glb');
      r = await page.evaluate(async (bytes) => {
        try { return await window.physcam.loadScene(new Uint8Array(bytes).buffer, 'cut.glb'); } catch (e) { return { error: e.message }; }
      }, Array.from(meshopt.subarray(0, 20000)));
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
      r = await page.evaluate(async (bytes) => {
        try { return await window.physcam.loadScene(new Uint8Array(bytes).buffer, 'ktx2.glb'); } catch (e) { return { error: e.message }; }
      }, Array.from(Buffer.concat([head, text, bin])));
      assert.match(r.error, /^ktx2\.glb: the file uses KHR_texture_basisu, which physcam does not read \(KTX2/);
      await frames(page, 3);
      assert.equal((await page.evaluate(() => window.physcam.stats())).triangles, before, 'the old scene stays');
      assert.deepEqual(page.errors, []);
      await page.context().close();
    });
  });
}
