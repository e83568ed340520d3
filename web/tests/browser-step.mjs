// Runs the wasm32-wasip1 build of `physcam-step-timing` inside headless Chromium (the browser the
// page runs in, with its V8), through a five-call WASI shim, and prints its `preset integrator ns`
// lines. `cargo xtask measure` prints these next to the native and node:wasi figures.
// Usage: node tests/browser-step.mjs path/to/physcam-step-timing.wasm
import { readFile } from 'node:fs/promises';
import { argv, env } from 'node:process';
import { launch } from './helpers.mjs';

const bytes = await readFile(argv[2]);
// Optimised code from the start (V8's TurboFan, no Liftoff baseline): the page runs the step for
// minutes, so its steady state is what counts, and a tier-up that lags on a busy machine would be
// read as a slow step.
const browser = await launch('webgl2', ['--js-flags=--no-liftoff']);
try {
  const page = await (await browser.newContext()).newPage();
  const out = await page.evaluate(async ({ b64, steps }) => {
    const bin = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    let memory;
    let text = '';
    const view = () => new DataView(memory.buffer);
    const envs = [`STEPS=${steps}`].map((s) => new TextEncoder().encode(`${s}\0`));
    class Exit { constructor(code) { this.code = code; } }
    const wasi = {
      environ_sizes_get(count, size) {
        view().setUint32(count, envs.length, true);
        view().setUint32(size, envs.reduce((n, e) => n + e.length, 0), true);
        return 0;
      },
      environ_get(ptrs, buf) {
        for (const e of envs) {
          view().setUint32(ptrs, buf, true);
          new Uint8Array(memory.buffer, buf, e.length).set(e);
          ptrs += 4;
          buf += e.length;
        }
        return 0;
      },
      // Monotonic and wall clock alike from performance.now (µs-coarse in a page: runs last tens of ms).
      clock_time_get(_id, _precision, out) {
        view().setBigUint64(out, BigInt(Math.round(performance.now() * 1e6)), true);
        return 0;
      },
      fd_write(_fd, iovs, n, written) {
        let total = 0;
        for (let i = 0; i < n; i++) {
          const ptr = view().getUint32(iovs + 8 * i, true);
          const len = view().getUint32(iovs + 8 * i + 4, true);
          text += new TextDecoder().decode(new Uint8Array(memory.buffer, ptr, len));
          total += len;
        }
        view().setUint32(written, total, true);
        return 0;
      },
      proc_exit(code) { throw new Exit(code); },
    };
    const { instance } = await WebAssembly.instantiate(bin, { wasi_snapshot_preview1: wasi });
    memory = instance.exports.memory;
    try {
      instance.exports._start();
    } catch (e) {
      if (!(e instanceof Exit) || e.code !== 0) throw e;
    }
    return text;
  }, { b64: bytes.toString('base64'), steps: env.STEPS || '300000' });
  process.stdout.write(out);
} finally {
  await browser.close();
}
