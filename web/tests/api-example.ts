// A small script against physcam's page API, type-checked by `tsc --noEmit` in `cargo xtask test`
// (it is not run): what an embedding or a classroom script writes, against web/physcam.d.ts.
/// <reference path="../physcam.d.ts" />

async function flyAndCompare(): Promise<string> {
  const { backend } = await physcam.ready;
  physcam.setParams({ version: 1, mass: 3 });
  const s: PageState = physcam.state();
  const [x, y, z] = s.position;
  const speed = Math.hypot(...s.velocity);
  const cams: PageCamera[] = await physcam.compare(['acceleration-control', { name: 'slow', preset: 'velocity-control' }]);
  const names = cams.map((c) => `${c.name}${c.selected ? ' (selected)' : ''}: ${c.preset ?? 'custom'}`);
  const lesson = await physcam.lesson('builtin', { step: 1 });
  const step = lesson ? `${lesson.stepTitle} (${lesson.step + 1}/${lesson.steps})` : 'no lesson';
  physcam.record.start();
  const take: TakeDocument = await physcam.record.stop();
  const glb: Uint8Array = physcam.exportTake(take, 'glb');
  const csv: string = physcam.exportTake(take, 'csv');
  const p: PagePlayback = await physcam.replay(take, { speed: 2 });
  const kept: TakeEntry[] = await physcam.takes();
  const panes = physcam.panes().map((pane) => `${pane.shows} at ${pane.rect.join(',')}${pane.mount ? ' with its mount' : ''}`);
  const layout = physcam.layout();
  const motion = physcam.motion();
  const tilt = motion.live ? motion.tilt.map((d) => d.toFixed(1)).join(' ') : motion.permission;
  const frame = physcam.stats().frameMs;
  const last: PageMessage | undefined = physcam.messages().at(-1);
  await physcam.setOverview('top-down');
  const views = physcam.viewpoints().map((v) => v.name);
  return [backend, x, y, z, speed, names, step, glb.length, csv.length, p.duration, kept.length, panes, layout.ratio,
    layout.panel?.[2] ?? 0, tilt, frame, last?.level, views].join(' ');
}

void flyAndCompare;
