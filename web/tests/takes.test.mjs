// Takes in the browser, on WebGPU and on WebGL2: fly with the keyboard while recording, replay and
// compare state() with the take's path, scrub, re-record orientation only, export a .glb the
// Khronos validator accepts, verify the browser's take with native camsim, keep takes in
// IndexedDB, open ?take=URL, and refuse a damaged take file without changing anything.
import { describe, test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { fileURLToPath } from 'node:url';
import validator from 'gltf-validator';
import { launch, open, state, frames, holdSim, saveArtifact, onOneBackend } from './helpers.mjs';

const ROOT = fileURLToPath(new URL('../../', import.meta.url));

/** Records a take while flying: forward, then a turn. */
async function recordFlight(page) {
  await page.evaluate(() => window.physcam.record.start());
  await frames(page, 2);
  await holdSim(page, 'KeyW', 0.8);
  await holdSim(page, 'ArrowLeft', 0.5);
  await frames(page, 10);
  return page.evaluate(() => window.physcam.record.stop());
}

/** `camsim verify` on a take, natively, in this test run. */
function camsimVerify(take) {
  const dir = mkdtempSync(join(tmpdir(), 'physcam-take-'));
  const file = join(dir, 'take.json');
  writeFileSync(file, JSON.stringify(take));
  return spawnSync('cargo', ['run', '-q', '-p', 'camsim', '--', 'verify', file], { cwd: ROOT, encoding: 'utf8' });
}

const samePosition = (s, sample) => s.position.every((x, i) => x === sample[1 + i]);

for (const backend of ['webgl2', 'webgpu']) {
  describe(`takes on ${backend}`, () => {
    let browser;
    before(async () => { browser = await launch(backend); });
    after(async () => { await browser?.close(); });
    afterEach(async () => { for (const c of browser.contexts()) await c.close().catch(() => {}); });

    test('record with the keyboard, replay on the path, scrub, keep, verify in camsim', onOneBackend(backend), async () => {
      const page = await open(browser, backend);
      const take = await recordFlight(page);
      assert.equal(take.take, 1);
      assert.ok(take.drives.length >= 2, `the keys are in the drives (${take.drives.length})`);
      const samples = take.path.samples;
      assert.ok(samples.length > 30, `${samples.length} samples`);
      const end = samples.at(-1);
      assert.ok(Math.hypot(end[1] - samples[0][1], end[2] - samples[0][2], end[3] - samples[0][3]) > 0.1, 'the path moves');

      // Replay: play it to the end; the camera ends on the path's last sample exactly.
      const done = await page.evaluate((t) => window.physcam.replay(t, { speed: 4 }), take);
      assert.ok(done.paused && done.t === done.duration, JSON.stringify(done));
      assert.ok(samePosition(await state(page), end), 'the replay ends on the last sample, to the bit');
      // Scrub: every state() on the way equals its sample.
      for (const i of [Math.floor(samples.length / 2), 3, samples.length - 2, 0]) {
        await page.evaluate((t) => window.physcam.seek(t), samples[i][0]);
        const s = await state(page);
        assert.ok(samePosition(s, samples[i]), `sample ${i}: ${s.position} vs ${samples[i].slice(1, 4)}`);
        assert.deepEqual(s.orientation, samples[i].slice(4, 8));
      }
      // Live input is ignored while the take is on the timeline.
      const before = (await state(page)).position;
      await page.keyboard.down('KeyW');
      await frames(page, 20);
      await page.keyboard.up('KeyW');
      assert.deepEqual((await state(page)).position, before);
      saveArtifact(`${backend}-take-timeline.png`, await page.screenshot());
      await page.keyboard.press('Escape');
      await frames(page, 3);
      assert.equal((await page.evaluate(() => window.physcam.playback())).active, false, 'Esc takes it off the timeline');

      // Kept in the browser.
      const kept = await page.evaluate(() => window.physcam.takes());
      assert.ok(kept.some((k) => k.name === take.name && Math.abs(k.duration - done.duration) < 1e-9), JSON.stringify(kept));

      // The browser's (wasm) take verifies in native camsim, to the bit.
      const verified = camsimVerify(take);
      assert.equal(verified.status, 0, `camsim verify: ${verified.stderr}`);
      assert.match(verified.stdout, /^ok: \d+ samples/);
      assert.deepEqual(page.errors, []);
    });

    test('a seek breaks the plotted line and the trail: no spike, no straight line across', onOneBackend(backend), async () => {
      const page = await open(browser, backend);
      const take = await recordFlight(page);
      // Play at 1× to just past the push (moving fast), then seek back to the start (at rest)
      // and play on from there.
      await page.evaluate((t) => { window.physcam.replay(t, { speed: 1 }); }, take);
      await page.waitForFunction(() => window.physcam.playback().t > 0.9, null, { timeout: 60000 });
      const samples = take.path.samples;
      const trailBefore = (await page.evaluate(() => window.physcam.cameras()))[0].trailRuns;
      await page.evaluate((t) => window.physcam.seek(t), samples[2][0]);
      await frames(page, 5);
      const plot = await page.evaluate(() => window.physcam.plot());
      assert.equal(plot.quantity, 'speed (m/s)');
      const runs = plot.lines[0].runs.filter((r) => r.length);
      // The newest run starts at the seek, at rest (the take's third sample), and the one before
      // it ends in the flight: the line breaks there. (Runs are not counted: older ones leave
      // the plot's 10 s window sooner where frames are slow.)
      assert.ok(runs.length >= 2, `the seek starts a new run (${runs.length} runs)`);
      const [before, after] = [runs[runs.length - 2], runs[runs.length - 1]];
      assert.ok(after[0][1] < 0.05, `the new run starts at the seek, at rest (${after[0][1]} m/s)`);
      assert.ok(before.at(-1)[1] > after[0][1] + 0.1 && before.at(-1)[0] <= after[0][0], `the run before ends in the flight (${before.at(-1)})`);
      assert.ok((await page.evaluate(() => window.physcam.cameras()))[0].trailRuns > trailBefore, 'and a new trail run');
      // Within a run the speed changes no faster than the flight could change it: the take's own
      // top acceleration (from its path's speeds) over the time between two plotted samples, with
      // a margin. The seek's jump, from full speed to rest in no time, would break that.
      const speeds = samples.slice(1).map((q, i) => [q[0], Math.hypot(q[1] - samples[i][1], q[2] - samples[i][2], q[3] - samples[i][3]) / (q[0] - samples[i][0])]);
      const accel = Math.max(...speeds.slice(1).map(([t, v], i) => Math.abs(v - speeds[i][1]) / (t - speeds[i][0])));
      const values = runs.flat().map(([, v]) => v);
      assert.ok(Math.max(...values) > 0.2, `the plot shows the flight (${Math.max(...values)} m/s)`);
      for (const r of runs) {
        for (let i = 1; i < r.length; i++) {
          const [dt, dv] = [r[i][0] - r[i - 1][0], Math.abs(r[i][1] - r[i - 1][1])];
          assert.ok(dv <= 1.5 * accel * dt + 0.05, `a step of ${dv} m/s in ${dt} s within a run (the take accelerates at most ${accel} m/s²)`);
        }
      }
      assert.deepEqual(page.errors, []);
    });

    test('re-record orientation only: positions stay to the bit; export a valid glb', onOneBackend(backend), async () => {
      const page = await open(browser, backend);
      const take = await recordFlight(page);
      await page.keyboard.down('ArrowUp');
      const redone = await page.evaluate((t) => window.physcam.rerecord(t, { channels: ['orientation'] }), take);
      await page.keyboard.up('ArrowUp');
      assert.equal(redone.layers.length, 1);
      assert.deepEqual(redone.layers[0].channels, ['yaw', 'pitch', 'roll']);
      const a = take.path.samples;
      const b = redone.path.samples;
      assert.equal(a.length, b.length);
      assert.ok(a.every((s, i) => s.slice(0, 4).every((x, j) => x === b[i][j])), 'time and position of every sample unchanged');
      assert.ok(b.some((s, i) => s[4] !== a[i][4]), 'the orientation is the new pass');
      const verified = camsimVerify(redone);
      assert.equal(verified.status, 0, `camsim verify of the re-recorded take: ${verified.stderr}`);

      const glb = await page.evaluate((t) => Array.from(window.physcam.exportTake(t, 'glb')), redone);
      const report = await validator.validateBytes(new Uint8Array(glb));
      assert.equal(report.issues.numErrors, 0, JSON.stringify(report.issues.messages.slice(0, 5)));
      assert.equal(report.info.animationCount, 1);
      const csv = await page.evaluate((t) => window.physcam.exportTake(t, 'csv'), redone);
      assert.equal(csv.split('\n')[0], 't,px,py,pz,qw,qx,qy,qz');
      assert.equal(csv.trim().split('\n').length, b.length + 1);
      assert.deepEqual(page.errors, []);
    });

    test('?take=URL opens ready to play; a damaged take is refused and changes nothing', onOneBackend(backend), async () => {
      const first = await open(browser, backend);
      const take = await recordFlight(first);
      await first.context().close();

      const context = await browser.newContext({ viewport: { width: 1200, height: 760 } });
      await context.route('**/lecture/take.json', (route) => route.fulfill({ body: JSON.stringify(take), contentType: 'application/json' }));
      const page = await open(browser, backend, { context, query: 'take=/lecture/take.json' });
      await page.waitForFunction(() => window.physcam.playback().active, null, { timeout: 30000 });
      const p = await page.evaluate(() => window.physcam.playback());
      assert.ok(p.paused && p.t === 0 && p.duration > 1, JSON.stringify(p));
      assert.ok(samePosition(await state(page), take.path.samples[0]), 'at the take\'s first sample');

      // A damaged file, dropped onto the page: a message, and the take and camera stay.
      const before = await state(page);
      const text = JSON.stringify(take);
      await page.evaluate((bad) => {
        const dt = new DataTransfer();
        dt.items.add(new File([bad], 'damaged-take.json', { type: 'application/json' }));
        window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
      }, text.replace('"take":1', '"take":1,"extra":true'));
      await page.waitForFunction(() => window.physcam.messages().some((m) => m.text.includes('damaged-take.json')), null, { timeout: 10000 });
      const m = (await page.evaluate(() => window.physcam.messages())).find((x) => x.text.includes('damaged-take.json'));
      assert.match(m.text, /This take cannot be opened: `extra` is not a take key/);
      assert.deepEqual((await state(page)).position, before.position);
      assert.equal((await page.evaluate(() => window.physcam.playback())).take, take.name);
      // Through the API: the same refusal, thrown.
      const thrown = await page.evaluate(async (bad) => { try { await window.physcam.replay(bad); return 'no error'; } catch (e) { return e.message; } }, text.slice(0, 200));
      assert.match(thrown, /This take cannot be opened: This is not a take: it is not valid JSON/);
      assert.deepEqual(page.errors, []);
    });
  });
}

// Every take that ends is kept once, however it ended (the backend does not matter: one is run).
describe('every finished take is kept, once', () => {
  let browser;
  before(async () => { browser = await launch('webgl2'); });
  after(async () => { await browser?.close(); });

  test('a take ended by a parameter change, by a comparison, by play and by stop: each in the list once', async () => {
    const page = await open(browser, 'webgl2');
    const takeNames = async () => (await page.evaluate(() => window.physcam.takes())).map((k) => k.name).sort();
    const recordFor = async (seconds) => {
      await page.evaluate(() => window.physcam.record.start());
      await frames(page, 2);
      await holdSim(page, 'KeyW', seconds);
    };
    // Ended by a parameter change (a take has one parameter set).
    await recordFor(0.3);
    await page.evaluate(() => window.physcam.setParams({ version: 1, mass: 2 }));
    await frames(page, 4);
    // Ended by a comparison.
    await recordFor(0.3);
    await page.evaluate(() => window.physcam.compare(['velocity-control', 'tripod']));
    // Ended by playing (the take just finished plays).
    await recordFor(0.3);
    await page.evaluate(() => window.physcam.replay(window.physcam.take(), { speed: 4 }));
    await page.evaluate(() => window.physcam.stop());
    // Ended by hand.
    await recordFor(0.3);
    const last = await page.evaluate(() => window.physcam.record.stop());
    for (let i = 0; i < 20 && (await takeNames()).length < 4; i++) await frames(page, 5);
    assert.deepEqual(await takeNames(), ['take 1', 'take 2', 'take 3', 'take 4'], 'each take once');
    assert.equal(last.name, 'take 4');
    const texts = (await page.evaluate(() => window.physcam.messages())).map((m) => m.text);
    assert.ok(texts.some((t) => t.startsWith('The take ended where the parameters changed')), texts.join(' | '));
    assert.deepEqual(page.errors, []);
  });
});
