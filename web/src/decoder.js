// The salient decoder for JavaScript: a ProgressiveDecoder (include/salient/decoder.h) compiled
// to WebAssembly (web/wasm/salient_wasm.cpp), fed chunk by chunk, its current level of detail
// copied out as typed arrays that the caller owns (and may transfer to another thread).
import createSalientModule from '../dist/salient_wasm.js';

// The WASM beside emscripten's glue, found from this module's own URL: Vite, webpack 5 and
// Rollup recognise the pattern and ship the file as an asset, so users set up no path.
const WASM_URL = new URL('../dist/salient_wasm.wasm', import.meta.url);

/** StatusCode names, in include/salient/status.h order. */
export const STATUS_NAMES = ['ok', 'invalid argument', 'corrupt data', 'truncated', 'unsupported version',
  'limit exceeded', 'i/o error'];

/** ScalarType (include/salient/mesh.h order): PLY type name and typed array. */
export const SCALAR_TYPES = [
  { ply: 'char', array: Int8Array },
  { ply: 'uchar', array: Uint8Array },
  { ply: 'short', array: Int16Array },
  { ply: 'ushort', array: Uint16Array },
  { ply: 'int', array: Int32Array },
  { ply: 'uint', array: Uint32Array },
  { ply: 'float', array: Float32Array },
  { ply: 'double', array: Float64Array },
];

/** A decoder's failure: the stream's bytes contradict the format, or break a limit. */
export class SalientError extends Error {
  constructor(code, message, byteOffset) {
    super(`${STATUS_NAMES[code] ?? `status ${code}`}: ${message}${byteOffset >= 0 ? ` at byte ${byteOffset}` : ''}`);
    this.name = 'SalientError';
    this.code = code;
    this.codeName = STATUS_NAMES[code];
    this.byteOffset = byteOffset;
  }
}

// Header counts above these are refused before anything is allocated: a WebAssembly memory
// holds at most 4 GB, about 200 bytes per decoded vertex (docs/FORMAT.md limits are wider).
const DEFAULT_LIMITS = { maxVertices: 2 ** 23, maxTriangles: 2 ** 24 };

// Events a salient_feed call decodes at most: a few milliseconds of work, so that the call
// overhead is nothing and the optimised code takes over early.
const EVENTS_PER_CALL = 1 << 14;

let compiled = null;

async function compile(url) {
  // Node's fetch cannot read file: URLs; node:fs is imported only then, so that browser
  // bundles leave it out.
  if (url.protocol === 'file:') {
    const { readFile } = await import(/* @vite-ignore */ /* webpackIgnore: true */ 'node:fs/promises');
    return WebAssembly.compile(await readFile(url));
  }
  const response = await fetch(url);
  if (!response.ok) throw new Error(`salient decoder: ${url}: HTTP ${response.status}`);
  // compileStreaming compiles while the bytes arrive, but refuses any other MIME type.
  if (response.headers.get('Content-Type') === 'application/wasm') return WebAssembly.compileStreaming(response);
  return WebAssembly.compile(await response.arrayBuffer());
}

/**
 * A new WebAssembly instance of the decoder (its own memory). The module is compiled once per
 * JavaScript realm and shared by every instance, so a second decoder neither fetches nor
 * compiles it again. A failed compilation is not kept, so that a later call tries again.
 */
export async function createInstance() {
  compiled ??= compile(WASM_URL).catch((e) => {
    compiled = null;
    throw e;
  });
  const module = await compiled;
  return new Promise((resolve, reject) => {
    createSalientModule({
      // In place of emscripten's own fetch and instantiation (emscripten 3.1.6): it waits for
      // `receive(instance, module)` when this returns {}.
      instantiateWasm(imports, receive) {
        WebAssembly.instantiate(module, imports).then((instance) => receive(instance, module)).catch(reject);
        return {};
      },
    }).then(resolve, reject);
  });
}

function cString(heap, at) {
  let end = at;
  while (heap[end] !== 0) ++end;
  return new TextDecoder().decode(heap.subarray(at, end));
}

export class Decoder {
  /** Use `await Decoder.create()`: instantiating the WebAssembly is asynchronous. */
  constructor(module, limits) {
    this._m = module;
    this._h = module._salient_create(limits.maxVertices, limits.maxTriangles);
    this._error = null;
  }

  /**
   * A decoder in its own WebAssembly instance (its memory goes away with dispose()).
   * `instance`: the promise of one made ahead of time (src/worker.js), used by this decoder only.
   */
  static async create(options = {}, instance = createInstance()) {
    const limits = { ...DEFAULT_LIMITS, ...options };
    return new Decoder(await instance, limits);
  }

  _live() {
    if (!this._h) throw new Error('salient decoder used after dispose()');
    if (this._error) throw this._error;
    return this._m;
  }

  _fail(code) {
    const m = this._m;
    this._error = new SalientError(code, cString(m.HEAPU8, m._salient_error_message(this._h)),
      m._salient_error_offset(this._h));
    throw this._error;
  }

  _stage(bytes) {
    const m = this._live();
    m.HEAPU8.set(bytes, m._salient_staging(this._h, bytes.length));
    return m;
  }

  /** Appends bytes as they arrive and decodes every event they complete; throws SalientError. */
  feed(bytes) {
    const m = this._stage(bytes);
    let code;
    try {
      // In slices of events, so that V8 swaps its optimised code in after the first slices
      // (web/wasm/salient_wasm.cpp, salient_feed).
      code = m._salient_feed(this._h, EVENTS_PER_CALL);
      while (code === 0 && m._salient_paused(this._h)) code = m._salient_feed(this._h, EVENTS_PER_CALL);
    } catch (e) {
      // The one failure that is not a Status: the WASM memory cannot grow (4 GB at most, or
      // what the browser grants). The instance is left as it is, and this decoder unusable.
      if (!(e instanceof WebAssembly.RuntimeError)) throw e;
      this._error = new SalientError(5, `the decoder ran out of memory (${e.message})`, -1);
      throw this._error;
    }
    if (code !== 0) this._fail(code);
  }

  get hasHeader() { return this._live()._salient_has_header(this._h) !== 0; }
  /** Every event of the stream has been applied. */
  get complete() { return this._live()._salient_complete(this._h) !== 0; }
  get events() { return this._live()._salient_events(this._h); }
  /** Header and payload bytes the applied events depend on. */
  get bytesConsumed() { return this._live()._salient_bytes_consumed(this._h); }

  /** Header fields (docs/FORMAT.md §2) once hasHeader, else null. */
  get header() {
    const m = this._live();
    if (!m._salient_has_header(this._h)) return null;
    return {
      vertexCount: m._salient_vertex_count(this._h),
      triangleCount: m._salient_triangle_count(this._h),
      headerBytes: m._salient_header_bytes(this._h),
      split: m._salient_split_mode(this._h) === 1 ? 'data' : 'middle',
    };
  }

  /**
   * The current level of detail: positions (x y z per vertex, Float32Array), indices (three
   * per triangle, Uint32Array) and each attribute as a typed array of its stored type, by name
   * in `properties`; `attributes` lists them in stream order with their PLY type names. The
   * arrays are copies, the caller's to keep or transfer.
   */
  mesh() {
    const m = this._live();
    const h = this._h;
    m._salient_build_level(h);
    const vertices = m._salient_level_vertices(h);
    const triangles = m._salient_level_triangles(h);
    const copy = (Type, at, n) => new Type(m.HEAPU8.buffer, at, n).slice();
    const mesh = {
      positions: copy(Float32Array, m._salient_level_positions(h), 3 * vertices),
      indices: copy(Uint32Array, m._salient_level_indices(h), 3 * triangles),
      properties: {},
      attributes: [],
    };
    const count = m._salient_level_attribute_count(h);
    for (let i = 0; i < count; ++i) {
      const name = cString(m.HEAPU8, m._salient_level_attribute_name(h, i));
      const type = SCALAR_TYPES[m._salient_level_attribute_type(h, i)];
      const values = copy(type.array, m._salient_level_attribute_data(h, i), vertices);
      mesh.properties[name] = values;
      mesh.attributes.push({ name, type: type.ply, values });
    }
    m._salient_release_level(h);
    return mesh;
  }

  /** Frees the decoder; it cannot be used afterwards. */
  dispose() {
    if (!this._h) return;
    this._m._salient_destroy(this._h);
    this._h = 0;
    this._m = null;
  }
}

/** Parses just the header of a stream (read_header); throws SalientError. */
export async function readHeader(bytes, limits = {}) {
  const decoder = await Decoder.create(limits);
  try {
    const m = decoder._stage(bytes);
    const fields = m._malloc(4 * 8);
    const code = m._salient_read_header(decoder._h, fields);
    const [vertexCount, triangleCount, headerBytes, split] = new Float64Array(m.HEAPU8.buffer, fields, 4);
    m._free(fields);
    if (code !== 0) decoder._fail(code);
    return { vertexCount, triangleCount, headerBytes, split: split === 1 ? 'data' : 'middle' };
  } finally {
    decoder.dispose();
  }
}

/**
 * Decodes a whole stream or its first `maxBytes` bytes (as `salient decode --bytes`); a prefix
 * without the whole header is a SalientError 'truncated'.
 */
export async function decode(bytes, { maxBytes = Infinity, ...limits } = {}) {
  const decoder = await Decoder.create(limits);
  try {
    decoder.feed(bytes.subarray(0, Math.min(bytes.length, maxBytes)));
    if (!decoder.hasHeader) throw new SalientError(3, 'input ends inside the stream header', 0);
    return { ...decoder.mesh(), header: decoder.header, complete: decoder.complete,
      bytesConsumed: decoder.bytesConsumed, events: decoder.events };
  } finally {
    decoder.dispose();
  }
}
