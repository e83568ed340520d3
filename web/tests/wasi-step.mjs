// Runs a wasm32-wasip1 build of `physcam-dynamics`'s `steps_per_second` example under Node's WASI,
// so the physics step can be timed as wasm next to native (`cargo xtask measure` prints both).
// Usage: node tests/wasi-step.mjs path/to/steps_per_second.wasm
import { readFile } from 'node:fs/promises';
import { WASI } from 'node:wasi';
import { argv, env } from 'node:process';

const wasi = new WASI({ version: 'preview1', args: ['steps_per_second'], env: { STEPS: env.STEPS || '300000' } });
const module = await WebAssembly.compile(await readFile(argv[2]));
const instance = await WebAssembly.instantiate(module, wasi.getImportObject());
wasi.start(instance);
