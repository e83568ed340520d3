// Decodes compressed glTF meshes (KHR_draco_mesh_compression, EXT_/KHR_meshopt_compression) into a
// plain .glb before physcam's reader sees it. The page imports this module, and it loads the
// decoders (web/decoders/, from three.js's copies), only for a file that uses them: the first
// frame's download does not grow. Quantized attributes stay quantized: the Rust reader reads
// KHR_mesh_quantization itself.

const DRACO = 'KHR_draco_mesh_compression';
const MESHOPT = ['EXT_meshopt_compression', 'KHR_meshopt_compression'];
export const DECODED = [DRACO, ...MESHOPT];

const COMPONENT_BYTES = { 5120: 1, 5121: 1, 5122: 2, 5123: 2, 5125: 4, 5126: 4 };
const TYPE_COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4, MAT2: 4, MAT3: 9, MAT4: 16 };

class DecodeError extends Error {}
const fail = (message) => { throw new DecodeError(message); };

let meshopt = null;
let draco = null;

function loadMeshopt() {
  meshopt ??= import(new URL('decoders/meshopt_decoder.module.js', import.meta.url).href)
    .then(async ({ MeshoptDecoder }) => { await MeshoptDecoder.ready; return MeshoptDecoder; });
  return meshopt.catch((e) => { meshopt = null; throw e; });
}

function loadDraco() {
  draco ??= (async () => {
    const [wasmBinary] = await Promise.all([
      fetch(new URL('decoders/draco_decoder.wasm', import.meta.url)).then((r) => {
        if (!r.ok) throw new Error(`the server answered ${r.status} for decoders/draco_decoder.wasm`);
        return r.arrayBuffer();
      }),
      new Promise((resolve, reject) => {
        if (globalThis.DracoDecoderModule) { resolve(); return; }
        if (typeof document === 'undefined') {
          // In the scene worker (a module worker: no <script>, no importScripts): the wrapper is a
          // classic script defining one global, run at global scope by indirect eval.
          fetch(new URL('decoders/draco_wasm_wrapper.js', import.meta.url))
            .then((r) => { if (!r.ok) throw new Error(`the server answered ${r.status} for decoders/draco_wasm_wrapper.js`); return r.text(); })
            .then((text) => { (0, eval)(`${text}\nglobalThis.DracoDecoderModule = DracoDecoderModule;`); resolve(); }, reject);
          return;
        }
        const script = document.createElement('script');
        script.src = new URL('decoders/draco_wasm_wrapper.js', import.meta.url).href;
        script.onload = resolve;
        script.onerror = () => reject(new Error('decoders/draco_wasm_wrapper.js could not be loaded'));
        document.head.append(script);
      }),
    ]);
    return new Promise((resolve) => { globalThis.DracoDecoderModule({ wasmBinary, onModuleLoaded: resolve }); });
  })();
  return draco.catch((e) => { draco = null; throw e; });
}

/** The JSON and binary chunk of a .glb, or the JSON of a .gltf. */
function container(bytes) {
  const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
  const isGlb = bytes.length >= 12 && view.getUint32(0, true) === 0x46546c67;
  if (!isGlb) return { json: JSON.parse(new TextDecoder().decode(bytes)), bin: null };
  const declared = view.getUint32(8, true);
  if (declared > bytes.length) fail(`malformed binary glTF (.glb): the file ends after ${bytes.length} of ${declared} bytes (truncated?)`);
  let json = null;
  let bin = null;
  for (let at = 12; at + 8 <= bytes.length;) {
    const length = view.getUint32(at, true);
    const type = view.getUint32(at + 4, true);
    const chunk = bytes.subarray(at + 8, at + 8 + length);
    if (chunk.length < length) fail(`malformed binary glTF (.glb): a chunk ends after ${chunk.length} of ${length} bytes`);
    if (type === 0x4e4f534a) json = JSON.parse(new TextDecoder().decode(chunk));
    else if (type === 0x004e4942 && bin === null) bin = chunk;
    at += 8 + length + ((4 - (length % 4)) % 4);
  }
  if (!json) fail('malformed binary glTF (.glb): it has no JSON chunk');
  return { json, bin };
}

function dataUri(uri) {
  const comma = uri.indexOf(',');
  if (comma < 0 || !uri.slice(0, comma).endsWith(';base64')) fail('a data URI is not base64');
  const text = atob(uri.slice(comma + 1));
  const out = new Uint8Array(text.length);
  for (let i = 0; i < text.length; i++) out[i] = text.charCodeAt(i);
  return out;
}

/** Each buffer's bytes (null for a meshopt fallback buffer, which has none). */
function buffers(json, bin, external) {
  return (json.buffers || []).map((b, i) => {
    if (MESHOPT.some((e) => b.extensions?.[e]?.fallback)) return null;
    if (b.uri === undefined) return bin ?? fail(`buffer ${i} needs the .glb's binary chunk, which is missing`);
    if (b.uri.startsWith('data:')) return dataUri(b.uri);
    return external.get(b.uri) ?? fail(`buffer ${i} \`${b.uri}\` is an external file that could not be fetched; load the scene from its URL`);
  });
}

function viewBytes(json, data, index) {
  const v = json.bufferViews?.[index] ?? fail(`buffer view ${index} does not exist`);
  const buffer = data[v.buffer] ?? fail(`buffer view ${index} lies in buffer ${v.buffer}, which holds no data`);
  const start = v.byteOffset || 0;
  if (start + v.byteLength > buffer.length) {
    fail(`buffer view ${index} reaches byte ${start + v.byteLength}, past the end of buffer ${v.buffer} (${buffer.length} bytes)`);
  }
  return buffer.subarray(start, start + v.byteLength);
}

/**
 * Puts decoded data into Draco's placeholder accessor `index` (which has no buffer view, and the
 * Rust reader wants every accessor backed), or into a new one if another primitive filled it.
 */
function fill(json, index, accessor) {
  if (typeof json.accessors[index].bufferView === 'string') return json.accessors.push(accessor) - 1;
  json.accessors[index] = accessor;
  return index;
}

/** Decodes one Draco primitive: new accessors for its attributes and indices, in `added` views. */
function decodeDraco(d, json, data, where, primitive, added) {
  const ext = primitive.extensions[DRACO];
  const encoded = viewBytes(json, data, ext.bufferView);
  const decoder = new d.Decoder();
  const mesh = new d.Mesh();
  try {
    const status = decoder.DecodeArrayToMesh(encoded, encoded.byteLength, mesh);
    if (!status.ok() || mesh.ptr === 0) fail(`${where}: its Draco data does not decode (${status.error_msg()})`);
    const types = {
      5120: [d.DT_INT8, Int8Array], 5121: [d.DT_UINT8, Uint8Array], 5122: [d.DT_INT16, Int16Array],
      5123: [d.DT_UINT16, Uint16Array], 5125: [d.DT_UINT32, Uint32Array], 5126: [d.DT_FLOAT32, Float32Array],
    };
    const points = mesh.num_points();
    for (const [semantic, id] of Object.entries(ext.attributes || {})) {
      const original = json.accessors?.[primitive.attributes?.[semantic]];
      if (!original) fail(`${where}: the Draco attribute ${semantic} has no accessor`);
      const attribute = decoder.GetAttributeByUniqueId(mesh, id);
      if (!attribute || attribute.ptr === 0) fail(`${where}: the Draco data has no attribute ${id} (${semantic})`);
      const [dataType, Array] = types[original.componentType] ?? fail(`${where}: ${semantic} has component type ${original.componentType}`);
      const components = attribute.num_components();
      const values = points * components;
      const ptr = d._malloc(values * Array.BYTES_PER_ELEMENT);
      decoder.GetAttributeDataArrayForAllPoints(mesh, attribute, dataType, values * Array.BYTES_PER_ELEMENT, ptr);
      const decoded = new Uint8Array(new Array(d.HEAPF32.buffer, ptr, values).slice().buffer);
      d._free(ptr);
      // Vertex elements start on 4-byte boundaries (glTF §3.6.2.4): pad short ones.
      const element = components * Array.BYTES_PER_ELEMENT;
      const stride = Math.ceil(element / 4) * 4;
      let bytes = decoded;
      if (stride !== element) {
        bytes = new Uint8Array(points * stride);
        for (let i = 0; i < points; i++) bytes.set(decoded.subarray(i * element, (i + 1) * element), i * stride);
      }
      const view = added.push({ bytes, stride: stride !== element ? stride : undefined }) - 1;
      primitive.attributes[semantic] = fill(json, primitive.attributes[semantic], { ...original, bufferView: `added:${view}`, byteOffset: 0, count: points, sparse: undefined });
    }
    const count = mesh.num_faces() * 3;
    const ptr = d._malloc(count * 4);
    decoder.GetTrianglesUInt32Array(mesh, count * 4, ptr);
    const indices = new Uint32Array(d.HEAPF32.buffer, ptr, count).slice();
    d._free(ptr);
    const view = added.push({ bytes: new Uint8Array(indices.buffer) }) - 1;
    const indexAccessor = { bufferView: `added:${view}`, componentType: 5125, type: 'SCALAR', count };
    primitive.indices = primitive.indices === undefined ? json.accessors.push(indexAccessor) - 1 : fill(json, primitive.indices, indexAccessor);
    delete primitive.extensions[DRACO];
  } finally {
    d.destroy(mesh);
    d.destroy(decoder);
  }
}

function glb(json, bin) {
  const text = new TextEncoder().encode(JSON.stringify(json));
  const jsonLength = Math.ceil(text.length / 4) * 4;
  const binLength = Math.ceil(bin.length / 4) * 4;
  const out = new Uint8Array(12 + 8 + jsonLength + 8 + binLength);
  const v = new DataView(out.buffer);
  v.setUint32(0, 0x46546c67, true);
  v.setUint32(4, 2, true);
  v.setUint32(8, out.length, true);
  v.setUint32(12, jsonLength, true);
  v.setUint32(16, 0x4e4f534a, true);
  out.set(text, 20);
  out.fill(0x20, 20 + text.length, 20 + jsonLength);
  v.setUint32(20 + jsonLength, binLength, true);
  v.setUint32(24 + jsonLength, 0x004e4942, true);
  out.set(bin, 28 + jsonLength);
  return out;
}

/**
 * The mesh-compression extensions `bytes` (a .glb or .gltf) uses, read cheaply; [] for a plain file.
 * The page calls this before importing the decoders.
 */
export function compressionUsed(json) {
  return (json.extensionsUsed || []).filter((e) => DECODED.includes(e));
}

/**
 * Decodes every compressed buffer view and primitive of `bytes` (a .glb or .gltf; `external` maps
 * the .gltf's URIs to the fetched files) and returns an equivalent .glb without those extensions.
 * Throws an Error whose message says what is wrong first.
 */
export async function decodeMeshes(bytes, external = new Map()) {
  let parsed;
  try { parsed = container(bytes); } catch (e) {
    if (e instanceof DecodeError) throw e;
    fail(`malformed glTF: ${e.message}`);
  }
  const { json, bin } = parsed;
  const used = compressionUsed(json);
  const data = buffers(json, bin, external);
  const views = json.bufferViews || [];
  const decodedViews = new Map();
  if (views.some((v) => MESHOPT.some((e) => v.extensions?.[e]))) {
    let decoder;
    try { decoder = await loadMeshopt(); } catch (e) {
      fail(`the file uses ${used.find((u) => MESHOPT.includes(u)) || MESHOPT[0]}, and its decoder could not be loaded (${e.message})`);
    }
    views.forEach((v, i) => {
      const name = MESHOPT.find((e) => v.extensions?.[e]);
      if (!name) return;
      const ext = v.extensions[name];
      const source = (data[ext.buffer] ?? fail(`buffer view ${i}: its compressed data lies in buffer ${ext.buffer}, which holds none`))
        .subarray(ext.byteOffset || 0, (ext.byteOffset || 0) + ext.byteLength);
      if (source.length < ext.byteLength) fail(`buffer view ${i}: its compressed data ends after ${source.length} of ${ext.byteLength} bytes`);
      const target = new Uint8Array(ext.count * ext.byteStride);
      try {
        decoder.decodeGltfBuffer(target, ext.count, ext.byteStride, source, ext.mode, ext.filter || 'NONE');
      } catch (e) {
        fail(`buffer view ${i}: its ${name} data does not decode (${e.message})`);
      }
      decodedViews.set(i, target);
      delete v.extensions[name];
    });
  }
  const added = [];
  const primitives = (json.meshes || []).flatMap((m, mi) => (m.primitives || []).map((p, pi) => [p, `mesh ${mi} primitive ${pi}`]));
  if (primitives.some(([p]) => p.extensions?.[DRACO])) {
    let d;
    try { d = await loadDraco(); } catch (e) {
      fail(`the file uses ${DRACO}, and its decoder could not be loaded (${e.message})`);
    }
    for (const [p, where] of primitives) {
      if (!p.extensions?.[DRACO]) continue;
      try {
        decodeDraco(d, json, data, where, p, added);
      } catch (e) {
        if (e instanceof DecodeError) throw e;
        draco = null; // a decoder that trapped is not reused
        fail(`${where}: its Draco data does not decode (${e.message})`);
      }
    }
  }
  // One binary chunk holding every view (decoded or as stored) and the new ones, 16-byte aligned.
  const pieces = [];
  let length = 0;
  const place = (bytes) => {
    length = Math.ceil(length / 16) * 16;
    pieces.push([length, bytes]);
    length += bytes.length;
    return length - bytes.length;
  };
  views.forEach((v, i) => {
    const bytes = decodedViews.get(i) ?? (data[v.buffer] ? viewBytes(json, data, i) : new Uint8Array(v.byteLength));
    Object.assign(v, { buffer: 0, byteOffset: place(bytes), byteLength: bytes.length });
    if (v.extensions && !Object.keys(v.extensions).length) delete v.extensions;
  });
  for (const a of added) {
    views.push({ buffer: 0, byteOffset: place(a.bytes), byteLength: a.bytes.length, ...(a.stride ? { byteStride: a.stride } : {}) });
    a.index = views.length - 1;
  }
  for (const accessor of json.accessors || []) {
    if (typeof accessor.bufferView === 'string') accessor.bufferView = added[Number(accessor.bufferView.slice(6))].index;
  }
  json.bufferViews = views;
  const out = new Uint8Array(length);
  for (const [at, bytes] of pieces) out.set(bytes, at);
  json.buffers = [{ byteLength: length }];
  for (const key of ['extensionsUsed', 'extensionsRequired']) {
    if (json[key]) json[key] = json[key].filter((e) => !DECODED.includes(e));
  }
  for (const m of json.meshes || []) for (const p of m.primitives || []) if (p.extensions && !Object.keys(p.extensions).length) delete p.extensions;
  return glb(json, out);
}
