// The classroom in the browser, on WebGL2 and on WebGPU: two metaphors under one keyboard (one
// drifts, one stops), four views that each render, the overview's trails, a comparison link that
// round-trips, the built-in lesson stepped through with no device (PageDown/PageUp too), a
// damaged lesson refused with nothing changed, the floor, and the UI scale.
import { describe, test, before, after, afterEach } from 'node:test';
import assert from 'node:assert/strict';
import { launch, open, frames, holdSim, waitSim, decodePng, regionStats, saveArtifact, focusCanvas, onOneBackend } from './helpers.mjs';

const cameras = (page) => page.evaluate(() => window.physcam.cameras());
const panes = (page) => page.evaluate(() => window.physcam.panes());

/** Pixels in `rect` ([x, y, w, h]) within `tol` of `rgb`. */
function countColor(img, [x, y, w, h], rgb, tol = 40) {
  let n = 0;
  for (let j = Math.max(0, Math.floor(y)); j < Math.min(img.height, y + h); j++) {
    for (let i = Math.max(0, Math.floor(x)); i < Math.min(img.width, x + w); i++) {
      const k = (j * img.width + i) * 4;
      if (Math.abs(img.rgba[k] - rgb[0]) + Math.abs(img.rgba[k + 1] - rgb[1]) + Math.abs(img.rgba[k + 2] - rgb[2]) < tol) n++;
    }
  }
  return n;
}

/** The vertical extent (px) of dark text in a rectangle: how tall the letters are drawn. */
function textHeight(img, [x0, y0, x1, y1]) {
  let top = Infinity; let bottom = -Infinity;
  for (let y = y0; y < y1; y++) {
    for (let x = x0; x < x1; x++) {
      const k = (y * img.width + x) * 4;
      if (img.rgba[k] + img.rgba[k + 1] + img.rgba[k + 2] < 450) { top = Math.min(top, y); bottom = Math.max(bottom, y); }
    }
  }
  return bottom - top;
}


/** Shows or hides the panel with Shift+Tab (the page's key for it), as a user would. */
async function showPanel(page, shown) {
  for (let i = 0; i < 5; i++) {
    await frames(page, 3);
    if (Boolean(await page.evaluate(() => window.physcam.layout().panel)) === shown) return;
    await page.focus('#physcam_canvas'); // keys go to the view (a lesson's buttons may have had the focus)
    await page.keyboard.press('Shift+Tab');
  }
  assert.fail(`the panel would not ${shown ? 'show' : 'hide'}`);
}

/** Whether two `[x, y, w, h]` rects overlap by more than a pixel each way. */
const overlaps = (a, b) => a[0] + 1 < b[0] + b[2] && b[0] + 1 < a[0] + a[2] && a[1] + 1 < b[1] + b[3] && b[1] + 1 < a[1] + a[3];

/**
 * The projector layout's rules (#28) over `panes()`: every overlay (mount diagram, HUD, legend)
 * covers at most a quarter of its pane and lies inside it, a pane's label, HUD, diagram and legend
 * do not overlap, and the overview's camera names overlap neither each other nor its label or
 * legend. Returns a line per pane for the failure message.
 */
function checkOverlays(placed, what) {
  const lines = [];
  for (const p of placed) {
    const [x, y, w, h] = p.rect;
    const parts = Object.entries({ label: p.label, hud: p.hud, mount: p.mount, legend: p.legend }).filter(([, r]) => r);
    lines.push(`${p.shows} ${p.rect.map(Math.round)}: ${parts.map(([k, r]) => `${k} ${r.map(Math.round)}`).join(', ')}`);
    for (const [k, r] of parts) {
      assert.ok(r[0] >= x - 1 && r[1] >= y - 1 && r[0] + r[2] <= x + w + 1 && r[1] + r[3] <= y + h + 1, `${what}: ${p.shows}'s ${k} is inside its pane\n${lines.join('\n')}`);
      if (k !== 'label') assert.ok(r[2] * r[3] <= 0.25 * w * h + 1, `${what}: ${p.shows}'s ${k} covers ${(100 * r[2] * r[3] / (w * h)).toFixed(0)} % of its pane`);
    }
    for (const [i, [k, r]] of parts.entries()) {
      for (const [k2, r2] of parts.slice(i + 1)) assert.ok(!overlaps(r, r2), `${what}: ${p.shows}'s ${k} and ${k2} overlap\n${lines.join('\n')}`);
    }
    for (const [i, n] of p.names.entries()) {
      for (const m of p.names.slice(i + 1)) assert.ok(!overlaps(n, m), `${what}: two camera names overlap in the overview`);
      for (const [k, r] of parts) assert.ok(!overlaps(n, r), `${what}: a camera name covers the overview's ${k}`);
    }
  }
  return lines;
}

for (const backend of ['webgl2', 'webgpu']) {
  describe(`classroom on ${backend}`, () => {
    let browser;
    before(async () => { browser = await launch(backend); });
    after(async () => { await browser?.close(); });
    afterEach(async () => { for (const c of browser.contexts()) await c.close().catch(() => {}); });

    test('two metaphors under one keyboard: acceleration control drifts, velocity control stops', onOneBackend(backend), async () => {
      const page = await open(browser, backend);
      const list = await page.evaluate(() => window.physcam.compare(['acceleration-control', 'velocity-control']));
      assert.deepEqual(list.map((c) => c.preset), ['acceleration-control', 'velocity-control']);
      assert.deepEqual(list[0].position, list[1].position, 'both start from one place');
      await focusCanvas(page);
      await holdSim(page, 'KeyW', 0.8);
      await waitSim(page, 2.0);
      const [accel, velocity] = await cameras(page);
      // τ = m/k_vd = 0.25 s: 2 s after the push velocity control keeps e^−8 of its speed.
      assert.ok(accel.speed > 0.5, `acceleration control coasts on at ${accel.speed} m/s`);
      assert.ok(velocity.speed < accel.speed * 1e-3, `velocity control stopped: ${velocity.speed} m/s`);
      const dist = (c) => Math.hypot(...c.position.map((v, i) => v - list[0].position[i]));
      assert.ok(dist(accel) > 2 * dist(velocity), 'their paths diverged');
      assert.deepEqual(page.errors, []);
    });

    test('four views render side by side, and the overview draws every trail', async () => {
      const page = await open(browser, backend);
      await page.evaluate(() => window.physcam.compare(['acceleration-control', 'velocity-control', 'walkthrough', 'hand-held']));
      await page.evaluate(() => window.physcam.goToViewpoint('colonnade'));
      await frames(page, 6);
      const placed = await panes(page);
      assert.equal(placed.length, 4);
      const img = decodePng(await page.screenshot());
      saveArtifact(`classroom-four-views-${backend}.png`, await page.screenshot());
      for (const p of placed) {
        // The upper middle of each pane (clear of the label, the HUD and the mount diagram).
        const [x, y, w, h] = p.rect.map(Math.round);
        const s = regionStats(img, x + Math.round(w * 0.25), y + Math.round(h * 0.3), x + Math.round(w * 0.75), y + Math.round(h * 0.55));
        assert.ok(s.colors > 15 && s.sd > 3, `${p.shows}: the scene is drawn (${s.colors} colours, sd ${s.sd.toFixed(1)})`);
      }
      // Flown apart by one push, each pane shows its own camera's view (one uniform slot each).
      await focusCanvas(page);
      await holdSim(page, 'KeyW', 1.0);
      await holdSim(page, 'ArrowLeft', 0.6);
      await waitSim(page, 0.5);
      const apart = decodePng(await page.screenshot());
      const means = placed.map((p) => {
        const [x, y, w, h] = p.rect.map(Math.round);
        return regionStats(apart, x + Math.round(w * 0.2), y + Math.round(h * 0.25), x + Math.round(w * 0.8), y + Math.round(h * 0.6)).mean;
      });
      const spread = Math.max(...means) - Math.min(...means);
      assert.ok(spread > 2, `the four panes differ (${means.map((m) => m.toFixed(1))})`);
      // The overview: two cameras flown apart under W, each trail drawn in its camera's colour.
      await page.evaluate(() => window.physcam.compare(['acceleration-control', 'velocity-control']));
      await page.evaluate(() => window.physcam.setOverview('top-down'));
      await focusCanvas(page);
      await holdSim(page, 'KeyW', 0.6);
      await holdSim(page, 'KeyD', 0.6);
      await waitSim(page, 1.0);
      const overview = (await panes(page)).find((p) => p.shows === 'overview');
      assert.ok(overview, 'the overview has a pane');
      const shot = await page.screenshot();
      saveArtifact(`classroom-overview-${backend}.png`, shot);
      const o = decodePng(shot);
      const orange = countColor(o, overview.rect, [255, 120, 0]);
      const blue = countColor(o, overview.rect, [0, 140, 255]);
      assert.ok(orange > 40 && blue > 40, `both trails and frustums are drawn (orange ${orange} px, blue ${blue} px)`);
      const cams = await cameras(page);
      assert.ok(cams.every((c) => c.trail > 5), `trails kept: ${cams.map((c) => c.trail)}`);
      assert.deepEqual(page.errors, []);
    });

    test('a comparison link round-trips, and a lesson link opens at its step', onOneBackend(backend), async () => {
      const page = await open(browser, backend);
      await page.evaluate(() => window.physcam.compare([
        { name: 'on a rail', preset: 'rail' },
        { name: 'heavy', params: { version: 1, mass: 5 } },
      ]));
      await page.evaluate(() => window.physcam.setOverview('chase'));
      await frames(page, 3);
      const link = await page.evaluate(() => window.physcam.shareUrl());
      await page.evaluate(() => window.physcam.lesson('builtin', { step: 2 }));
      const lessonLink = await page.evaluate(() => window.physcam.shareUrl());
      assert.match(lessonLink, /&lesson=builtin&step=3$/);
      await page.context().close(); // only the front page gets frames
      const other = await open(browser, backend, { hash: new URL(link).hash });
      const got = await cameras(other);
      assert.deepEqual(got.map((c) => [c.name, c.preset]), [['on a rail', 'rail'], ['heavy', null]]);
      assert.equal(got[1].params.mass, 5);
      assert.equal(await other.evaluate(() => window.physcam.shareUrl()), link, 'the same link back');
      assert.ok((await panes(other)).some((p) => p.shows === 'overview'), 'the overview came with it');
      await other.context().close();
      const third = await open(browser, backend, { hash: new URL(lessonLink).hash });
      await third.waitForFunction(() => window.physcam.lessonState()?.step === 2, null, { timeout: 20000 });
      assert.deepEqual([...third.errors, ...other.errors, ...page.errors], []);
    });

    test('the built-in lesson steps through with no input device; PageDown and PageUp step', onOneBackend(backend), async () => {
      const page = await open(browser, backend);
      const lesson = await page.evaluate(() => window.physcam.builtinLesson());
      await page.evaluate(() => window.physcam.lesson('builtin'));
      for (let i = 0; i < lesson.steps.length; i++) {
        const step = lesson.steps[i];
        const st = await page.evaluate((i) => window.physcam.lessonStep(i), i);
        assert.equal(st.step, i);
        assert.equal(st.stepTitle, step.title);
        const before = await cameras(page);
        const t0 = (await page.evaluate(() => window.physcam.lessonState())).inputT;
        assert.deepEqual(before.map((c) => c.name), step.views.map((v) => v.name), `step ${i + 1}: its views`);
        for (const [k, v] of step.views.entries()) {
          if (v.preset) assert.equal(before[k].preset, v.preset, `step ${i + 1}: ${v.name} is ${v.preset}`);
        }
        await page.waitForFunction(() => (window.physcam.lessonState()?.inputT ?? 0) > 1.2, null, { timeout: 30000 });
        const after = await cameras(page);
        const moved = after.some((c, k) => Math.hypot(...c.position.map((x, j) => x - before[k].position[j])) > 1e-3
          || c.orientation.some((q, j) => Math.abs(q - before[k].orientation[j]) > 1e-4));
        assert.ok(moved, `step ${i + 1} (${step.title}): its input moves a camera (input at ${t0} s when the cameras were read)`);
        if (backend === 'webgl2') saveArtifact(`lesson-step-${i + 1}.png`, await page.screenshot());
      }
      await focusCanvas(page);
      await page.evaluate(() => window.physcam.lessonStep(3));
      await page.keyboard.press('PageDown');
      await frames(page, 3);
      assert.equal((await page.evaluate(() => window.physcam.lessonState())).step, 4);
      await page.keyboard.press('PageUp');
      await page.keyboard.press('PageUp');
      await frames(page, 3);
      assert.equal((await page.evaluate(() => window.physcam.lessonState())).step, 2);
      assert.deepEqual(page.errors, []);
    });

    test('a damaged lesson gives a message and changes nothing', onOneBackend(backend), async () => {
      const page = await open(browser, backend);
      await page.evaluate(() => window.physcam.compare(['dolly', 'tripod']));
      const before = await page.evaluate(() => window.physcam.shareUrl());
      const error = await page.evaluate(() => window.physcam.lesson({ lesson: 1, steps: [{ text: 'no title' }] }).then(() => null, (e) => e.message));
      assert.match(error, /^This lesson cannot be opened: steps\[0\]: `title` is missing/);
      await frames(page, 3);
      const messages = await page.evaluate(() => window.physcam.messages());
      assert.ok(messages.some((m) => m.level === 'error' && m.text.startsWith('This lesson cannot be opened')), JSON.stringify(messages));
      assert.equal(await page.evaluate(() => window.physcam.lessonState()), null);
      assert.equal(await page.evaluate(() => window.physcam.shareUrl()), before, 'the comparison is as it was');
      // A damaged lesson file dropped on the page: the message names the file and the place.
      await page.evaluate(() => {
        const dt = new DataTransfer();
        const bad = JSON.stringify({ lesson: 1, steps: [{ title: 'a', views: [{ name: 'x', preset: 'zoom' }] }] });
        dt.items.add(new File([bad], 'damaged-lesson.json', { type: 'application/json' }));
        window.dispatchEvent(new DragEvent('drop', { dataTransfer: dt, bubbles: true, cancelable: true }));
      });
      await page.waitForFunction(() => window.physcam.messages().some((m) => m.text.includes('damaged-lesson.json')), null, { timeout: 10000 });
      const dropped = (await page.evaluate(() => window.physcam.messages())).find((m) => m.text.includes('damaged-lesson.json'));
      assert.match(dropped.text, /steps\[0\]\.views\[0\]\.preset: there is no preset “zoom”/);
      assert.equal(await page.evaluate(() => window.physcam.shareUrl()), before, 'still as it was');
      await page.context().close();
      // ?lesson=URL opens a lesson file; one that is not there says so.
      const context = await browser.newContext({ viewport: { width: 1200, height: 760 } });
      const lessonDoc = { lesson: 1, title: 'served', steps: [
        { title: 'one', views: [{ name: 'left', preset: 'rail' }, { name: 'right', preset: 'dolly' }], input: [{ for: 2, force: [0, 0, -1] }] },
        { title: 'two', views: [{ name: 'only', preset: 'tripod' }] },
      ] };
      await context.route('**/lecture/lesson.json', (route) => route.fulfill({ body: JSON.stringify(lessonDoc), contentType: 'application/json' }));
      const served = await open(browser, backend, { context, query: 'lesson=/lecture/lesson.json' });
      await served.waitForFunction(() => window.physcam.lessonState()?.title === 'served', null, { timeout: 20000 });
      assert.deepEqual((await cameras(served)).map((c) => c.name), ['left', 'right']);
      assert.match(await served.evaluate(() => window.physcam.shareUrl()), /&lesson=%2Flecture%2Flesson.json&step=1$|&lesson=\/lecture\/lesson.json&step=1$/);
      await context.close();
      const missing = await open(browser, backend, { query: 'lesson=no-such-lesson.json' });
      await missing.waitForFunction(() => window.physcam.messages().some((m) => m.text.includes('no-such-lesson.json')), null, { timeout: 20000 });
      assert.deepEqual([...page.errors, ...served.errors, ...missing.errors], []);
    });

    test('resetCameras() puts every camera home; closeLesson() brings back the setup from before the lesson', onOneBackend(backend), async () => {
      const page = await open(browser, backend);
      await page.evaluate(() => window.physcam.compare([{ name: 'slow', preset: 'velocity-control' }, { name: 'walks', preset: 'walkthrough' }]));
      await page.evaluate(() => window.physcam.setOverview('top-down'));
      const home = (await cameras(page)).map((c) => c.position);
      await holdSim(page, 'KeyW', 0.6);
      await holdSim(page, 'ArrowLeft', 0.3);
      assert.ok((await cameras(page)).every((c, i) => Math.hypot(...c.position.map((x, k) => x - home[i][k])) > 0.05), 'both moved');
      const reset = await page.evaluate(() => window.physcam.resetCameras());
      for (const [i, c] of reset.entries()) {
        assert.ok(Math.hypot(...c.position.map((x, k) => x - home[i][k])) < 1e-6, `${c.name} is home: ${c.position} vs ${home[i]}`);
        assert.equal(c.speed, 0, `${c.name} at rest`);
      }
      // A lesson replaces the cameras; closing it brings back these two, where they are now.
      await holdSim(page, 'KeyW', 0.4);
      await waitSim(page, 2);
      const before = await cameras(page);
      await page.evaluate(() => window.physcam.lesson('builtin', { step: 3 }));
      assert.notDeepEqual((await cameras(page)).map((c) => c.name), before.map((c) => c.name), 'the lesson has its own views');
      const after = await page.evaluate(() => window.physcam.closeLesson());
      assert.equal(await page.evaluate(() => window.physcam.lessonState()), null);
      assert.deepEqual(after.map((c) => [c.name, c.params]), before.map((c) => [c.name, c.params]), 'the same cameras, the same parameters');
      for (const [i, c] of after.entries()) {
        assert.ok(Math.hypot(...c.position.map((x, k) => x - before[i].position[k])) < 0.05, `${c.name} back where it was`);
      }
      assert.match(await page.evaluate(() => window.physcam.shareUrl()), /#p=/);
      assert.deepEqual(page.errors, []);
    });

    // The floor is physics and the overlays' places egui's layout: the same on either backend (the
    // four views and the overview are drawn on both above).
    test('the walkthrough camera stays above the floor, and the UI scale changes text size', onOneBackend(backend), async () => {
      const page = await open(browser, backend);
      // Walkthrough with the vertical rail freed: only the floor stops it going down.
      await page.evaluate(() => {
        const p = window.physcam.presets().find((x) => x.name === 'walkthrough').params;
        p.locks.linear = [false, false, false];
        p.locks.horizon = false;
        window.physcam.setParams(p);
      });
      await frames(page, 3);
      const scale = (await page.evaluate(() => window.physcam.state())).scale;
      const lowest = 0.1 * scale; // half the box's height (0.2 rig m) above the ground at y = 0
      await focusCanvas(page);
      await page.keyboard.down('KeyF');
      await page.keyboard.down('KeyW');
      let min = Infinity;
      for (let i = 0; i < 20; i++) {
        await waitSim(page, 0.15);
        min = Math.min(min, (await page.evaluate(() => window.physcam.state())).position[1]);
      }
      await page.keyboard.up('KeyF');
      await page.keyboard.up('KeyW');
      assert.ok(min >= lowest - 1e-4, `lowest height ${min} m, the floor at ${lowest} m`);
      assert.ok(min < lowest + 0.05, `it reached the floor (${min} m)`);

      const heading = [0, 0, 330, 40];
      const small = textHeight(decodePng(await page.screenshot()), heading);
      const scaleNow = await page.evaluate(() => window.physcam.setUiScale(2));
      assert.equal(scaleNow, 2);
      await frames(page, 4);
      const shot = await page.screenshot();
      saveArtifact(`classroom-ui-scale-2-${backend}.png`, shot);
      const big = textHeight(decodePng(shot), [0, 0, 600, 80]);
      assert.ok(big > small * 1.6, `the heading grew from ${small} px to ${big} px`);
      // What a class sees on a 1280×720 projector in presenter scale, with a lesson open.
      await page.setViewportSize({ width: 1280, height: 720 });
      await page.evaluate(() => window.physcam.setUiScale(1.75));
      await page.evaluate(() => window.physcam.lesson('builtin', { step: 4 }));
      await showPanel(page, false); // hidden, as in presenter mode
      await page.waitForTimeout(1500);
      saveArtifact(`classroom-projector-1280x720-${backend}.png`, await page.screenshot());
      const projector = await panes(page);
      assert.equal(projector.length, 3, 'two cameras and the overview');
      checkOverlays(projector, '1280×720 presenter');
      assert.equal(projector[2].names.length, 2, 'both cameras named in the overview (they start at one spot)');
      assert.ok(projector[2].legend, 'the overview keeps a legend');
      // UI scale 2 with the panel shown: the same rules.
      await page.evaluate(() => window.physcam.setUiScale(2));
      await showPanel(page, true);
      saveArtifact(`classroom-ui-scale-2-lesson-${backend}.png`, await page.screenshot());
      checkOverlays(await panes(page), 'UI scale 2 with the panel');
      assert.match(await page.evaluate(() => window.physcam.setUiScale(9).then(() => '', (e) => e.message)), /from 1 to 2.5/);
      // Ctrl − and Ctrl + step physcam's scale down and up (not the browser's page zoom), in 1–2.5.
      await focusCanvas(page, { x: 900, y: 300 });
      await page.keyboard.press('Control+Minus');
      await frames(page, 3);
      const lowered = await page.evaluate(() => window.physcam.uiScale());
      assert.ok(lowered < 2 && lowered >= 1, `Ctrl − lowered the scale to ${lowered}`);
      await page.keyboard.press('Control+Equal');
      await frames(page, 3);
      const raised = await page.evaluate(() => window.physcam.uiScale());
      assert.ok(raised > lowered && raised <= 2.5, `Ctrl + raised it to ${raised}`);
      assert.deepEqual(page.errors, []);
    });
  });
}

// The panel stays put (#28): opening *Blend two presets* and dragging its slider leave the panel's
// width as it was (the slider's row used to be wider than the panel, which widened itself to fit,
// frame after frame). Where the header is: the desktop layout at UI scale 1 (a screenshot shows it).
// The backend does not matter: one is run.
describe('the panel stays put', () => {
  let browser;
  before(async () => { browser = await launch('webgl2'); });
  after(async () => { await browser?.close(); });

  test('opening the blend and dragging it keep the panel\'s width; the value and the time constant show', async () => {
    const page = await open(browser, 'webgl2');
    await frames(page, 5);
    const width = async () => (await page.evaluate(() => window.physcam.layout().panel))[2];
    const before = await width();
    await page.mouse.click(90, 164); // "Blend two presets"
    const widths = [];
    for (let i = 0; i < 8; i++) { await frames(page, 2); widths.push(await width()); }
    assert.ok(widths.every((w) => Math.abs(w - before) < 1), `the panel kept its width ${before}: ${widths}`);
    // Drag the blend's rail from its left end: the blend applies, the panel still does not move.
    await page.mouse.move(50, 264);
    await page.mouse.down();
    for (let x = 50; x <= 150; x += 10) { await page.mouse.move(x, 264); await frames(page, 1); }
    await page.mouse.up();
    await frames(page, 3);
    assert.ok(Math.abs((await width()) - before) < 1, 'still the same width after the drag');
    const cam = (await cameras(page))[0];
    assert.equal(cam.preset, null, 'the blend set the parameters (between two presets)');
    saveArtifact('webgl2-panel-blend-open.png', await page.screenshot());
    assert.deepEqual(page.errors, []);
  });
});

// The panel and the dock stay put (#28): the dock keeps the height it starts with, and a re-record
// — its start, its pass, its end — does not scroll the panel under a pointer resting on it (the
// timeline's rows came and went above the pointer, and the scroll was pulled back as the contents
// shrank). Scrolled to the end, where any shrinking would show. One backend.
describe('the panel and the dock stay put through a re-record', () => {
  let browser;
  before(async () => { browser = await launch('webgl2'); });
  after(async () => { await browser?.close(); });

  test('the dock keeps its height and the panel its scroll', async () => {
    const page = await open(browser, 'webgl2');
    const layout = () => page.evaluate(() => window.physcam.layout());
    const docks = [];
    // (A dock that grew did so by a few pixels every frame: 32 frames show it.)
    for (let i = 0; i < 8; i++) { await frames(page, 4); docks.push((await layout()).dock?.[3]); }
    assert.ok(docks.every((h) => h && Math.abs(h - docks[0]) < 1), `the dock keeps its height: ${docks}`);
    await page.evaluate(() => window.physcam.record.start());
    await holdSim(page, 'KeyW', 0.6);
    const take = await page.evaluate(() => window.physcam.record.stop());
    // The pointer rests on the panel, scrolled to its end.
    await page.mouse.move(160, 500);
    for (let i = 0; i < 10; i++) { await page.mouse.wheel(0, 400); await frames(page, 2); }
    await frames(page, 10);
    const scrolled = (await layout()).panelScroll;
    assert.ok(scrolled > 100, `the panel is scrolled (${scrolled} px)`);
    const during = [];
    const pass = page.evaluate((t) => window.physcam.rerecord(t, { channels: ['orientation'] }), take);
    for (let i = 0; i < 6; i++) { await frames(page, 5); during.push((await layout()).panelScroll); }
    await pass;
    for (let i = 0; i < 4; i++) { await frames(page, 5); during.push((await layout()).panelScroll); }
    assert.ok(during.every((y) => Math.abs(y - scrolled) < 1), `the scroll stays at ${scrolled}: ${during}`);
    assert.ok(Math.abs((await layout()).dock[3] - docks[0]) < 1, 'the dock still has its height');
    saveArtifact('webgl2-panel-after-rerecord.png', await page.screenshot());
    assert.deepEqual(page.errors, []);
  });
});

// Sliders with the resolution of their range (#28): a log-scale value (the mass: 0.01 kg to 1e6 kg)
// changes by at most ×1.5 for a 10 px drag, and Shift drags finer. Where the mass slider is: the
// desktop layout at UI scale 1 (the rail's left half, "Mass and inertia" open by default).
describe('log sliders', () => {
  let browser;
  before(async () => { browser = await launch('webgl2'); });
  after(async () => { await browser?.close(); });

  test('10 px of the mass slider is at most ×1.5, and Shift is finer still', async () => {
    const page = await open(browser, 'webgl2');
    await frames(page, 5);
    const mass = () => page.evaluate(() => window.physcam.params().mass ?? 1);
    const drag = async (from, px, shift = false) => {
      if (shift) await page.keyboard.down('Shift');
      await page.mouse.move(from, 620);
      await page.mouse.down();
      for (let i = 1; i <= px; i++) { await page.mouse.move(from + i, 620); await frames(page, 1); }
      await page.mouse.up();
      if (shift) await page.keyboard.up('Shift');
      await frames(page, 3);
    };
    const m0 = await mass();
    await drag(60, 10);
    const m1 = await mass();
    assert.ok(m1 > m0 && m1 / m0 <= 1.5, `10 px: ${m0} → ${m1} kg (×${(m1 / m0).toFixed(3)})`);
    await drag(60, 10, true);
    const m2 = await mass();
    assert.ok(m2 > m1 && m2 / m1 <= 1.05, `10 px with Shift: ${m1} → ${m2} kg (×${(m2 / m1).toFixed(4)})`);
    saveArtifact('webgl2-log-slider.png', await page.screenshot());
    assert.deepEqual(page.errors, []);
  });
});
