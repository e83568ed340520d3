// The page API is what web/physcam.d.ts declares (the file dist ships): every member of
// window.physcam is declared and every declared member exists, and the values the page returns
// have exactly the members their declared types list (those types are made from the Rust types).
// The backend does not matter: one is run.
import { describe, test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { launch, open, frames } from './helpers.mjs';

const DECLARATIONS = readFileSync(new URL('../physcam.d.ts', import.meta.url), 'utf8');

/** The members of `interface NAME { … }` (or `type NAME = { … }`) at `indent` spaces. */
function members(name, indent = 2) {
  const start = DECLARATIONS.search(new RegExp(`(interface ${name} \\{|type ${name} = \\{)\\n`));
  assert.ok(start >= 0, `${name} is declared`);
  const body = DECLARATIONS.slice(start, DECLARATIONS.indexOf('\n}', start));
  const pattern = new RegExp(`^ {${indent}}(?:readonly )?([A-Za-z_][A-Za-z0-9_]*)\\??[(:]`, 'gm');
  return [...new Set([...body.matchAll(pattern)].map((m) => m[1]))].sort();
}

/** The members of a one-line `type NAME = { a: …; b: … };`. */
function inlineMembers(name) {
  const line = DECLARATIONS.split('\n').find((l) => l.startsWith(`type ${name} = {`));
  assert.ok(line, `${name} is declared`);
  return [...line.matchAll(/[{;] ([A-Za-z]+)\??:/g)].map((m) => m[1]).sort();
}

const keys = (v) => Object.keys(v).sort();

describe('the page API and its declarations', () => {
  let browser;
  before(async () => { browser = await launch('webgl2'); });
  after(async () => { await browser?.close(); });

  test('window.physcam has exactly the declared members, and its values the declared fields', async () => {
    const page = await open(browser, 'webgl2');
    await frames(page, 3);
    const api = await page.evaluate(() => ({
      top: Object.keys(window.physcam).sort(),
      record: Object.keys(window.physcam.record).sort(),
    }));
    assert.deepEqual(api.top, members('Physcam').filter((m) => m !== 'record').concat('record').sort(), 'window.physcam vs interface Physcam');
    const recordBlock = DECLARATIONS.slice(DECLARATIONS.indexOf('  record: {'), DECLARATIONS.indexOf('  };', DECLARATIONS.indexOf('  record: {')));
    assert.deepEqual(api.record, [...recordBlock.matchAll(/^ {4}([a-z]+)\(/gm)].map((m) => m[1]).sort(), 'physcam.record');

    const values = await page.evaluate(async () => {
      await window.physcam.compare(['velocity-control', 'tripod']);
      return {
        state: window.physcam.state(),
        camera: window.physcam.cameras()[0],
        playback: window.physcam.playback(),
        stats: window.physcam.stats(),
        message: window.physcam.messages()[0] ?? null,
        preset: window.physcam.presets()[0],
        pane: window.physcam.panes()[0],
        layout: window.physcam.layout(),
        motion: window.physcam.motion(),
        viewpoint: window.physcam.viewpoints()[0],
        lesson: await window.physcam.lesson('builtin'),
      };
    });
    assert.deepEqual(keys(values.state), members('PageState'));
    assert.deepEqual(keys(values.camera), members('PageCamera'));
    assert.deepEqual(keys(values.playback), members('PagePlayback'));
    assert.deepEqual(keys(values.stats), members('PageStats'));
    if (values.message) assert.deepEqual(keys(values.message), members('PageMessage'));
    assert.deepEqual(keys(values.preset), members('PagePreset'));
    assert.deepEqual(keys(values.pane), members('PanePlace'));
    assert.deepEqual(keys(values.layout), [...members('PageLayout'), ...inlineMembers('BufferInfo')].sort());
    assert.deepEqual(keys(values.motion), [...members('PageMotion'), ...inlineMembers('MotionStatus')].sort());
    assert.deepEqual(keys(values.motion.calibration), members('MotionCalibration'));
    assert.deepEqual(keys(values.viewpoint), members('Viewpoint'));
    assert.deepEqual(keys(values.lesson), members('PageLesson'));
    // Values, not text: numbers are numbers, an absent value null, a document an object.
    assert.equal(typeof values.state.t, 'number');
    assert.equal(typeof values.playback.takeSerial, 'number');
    assert.equal(values.playback.recording, null);
    assert.equal(values.camera.params.version, 1);
    assert.ok(Array.isArray(values.state.position) && values.state.position.length === 3);
    assert.deepEqual(page.errors, []);
  });
});
