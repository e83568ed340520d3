// What a wasm build holds, by crate: `node tests/wasm-sizes.mjs FILE.wasm [TOP]` prints the code
// section's bytes and function count, then (for a build with its name section:
// `PHYSCAM_KEEP_NAMES=1 cargo xtask dist`) the bytes and functions of each crate, biggest first. A
// function counts for the crate its name starts with (`<&mut egui::… as …>` is egui's; a generic
// instance counts where it was written, e.g. `alloc` or `core`). It is how the font stack's share
// of the build (read_fonts, skrifa, harfrust, fearless_simd, vello_cpu) was found. Not a test.
import fs from 'node:fs';

const [file, topArg] = process.argv.slice(2);
if (!file || !fs.existsSync(file)) {
  console.error('wasm-sizes needs a .wasm file. Usage: node tests/wasm-sizes.mjs ../dist/pkg/physcam_viewer_bg.wasm [TOP]');
  process.exit(2);
}
const bytes = fs.readFileSync(file);
if (bytes.readUInt32LE(0) !== 0x6d736100) {
  console.error(`${file} is not a wasm module: it does not start with \\0asm.`);
  process.exit(2);
}

let at = 8;
const leb = () => {
  let value = 0;
  let shift = 0;
  for (;;) {
    const b = bytes[at++];
    value += (b & 0x7f) * 2 ** shift;
    shift += 7;
    if (b < 0x80) return value;
  }
};
const name = () => { const n = leb(); const s = bytes.toString('utf8', at, at + n); at += n; return s; };

let importedFunctions = 0;
const sizes = []; // each defined function's body size, in order
const names = new Map(); // function index (imports first) → name
while (at < bytes.length) {
  const id = bytes[at++];
  const size = leb();
  const end = at + size;
  if (id === 2) { // imports: only functions take a function index
    for (let i = leb(); i > 0; i--) {
      name(); name();
      const kind = bytes[at++];
      if (kind === 0) { leb(); importedFunctions++; }
      else if (kind === 1) { at++; const flags = bytes[at++]; leb(); if (flags & 1) leb(); }
      else if (kind === 2) { const flags = bytes[at++]; leb(); if (flags & 1) leb(); }
      else if (kind === 3) at += 2;
      else if (kind === 4) { at++; leb(); }
    }
  } else if (id === 10) {
    for (let i = leb(); i > 0; i--) { const n = leb(); sizes.push(n); at += n; }
  } else if (id === 0 && name() === 'name') {
    while (at < end) {
      const sub = bytes[at++];
      const subEnd = leb() + at;
      if (sub === 1) for (let i = leb(); i > 0; i--) { const index = leb(); names.set(index, name()); }
      at = subEnd;
    }
  }
  at = end;
}

const total = sizes.reduce((a, b) => a + b, 0);
console.log(`${file}: code ${(total / 1e6).toFixed(2)} MB in ${sizes.length} functions (${importedFunctions} imported)`);
if (!names.size) {
  console.log('no name section: build with PHYSCAM_KEEP_NAMES=1 cargo xtask dist for the crates');
  process.exit(0);
}
const byCrate = new Map();
sizes.forEach((size, i) => {
  const crate = (names.get(i + importedFunctions) || '?').replace(/^(<|&(mut |dyn )?|\[|\(|dyn )+/, '').match(/^[A-Za-z_]\w*/)?.[0] || '?';
  const row = byCrate.get(crate) || { bytes: 0, functions: 0 };
  row.bytes += size;
  row.functions += 1;
  byCrate.set(crate, row);
});
for (const [crate, row] of [...byCrate].sort((a, b) => b[1].bytes - a[1].bytes).slice(0, Number(topArg || 30))) {
  console.log(`${(row.bytes / 1e3).toFixed(0).padStart(7)} kB ${(100 * row.bytes / total).toFixed(1).padStart(5)} % ${String(row.functions).padStart(6)} functions  ${crate}`);
}
