// SPMLoader: .spm streams into a three.js BufferGeometry that refines while the bytes arrive,
// with the conventions of three.js's DRACOLoader (load / parse / loadAsync from THREE.Loader),
// plus onUpdate(geometry, info) for each refinement.
//
// The bytes come from fetch() and its body reader, chunk by chunk, and go to two Web Workers
// (src/worker.js): a drawer that sends levels back with their arrays transferred, and a
// finisher that decodes every byte as it comes and sends the last level, so that drawing a
// large level never holds up the end of the stream. The page's thread only swaps
// BufferAttributes. A byte budget, or a target bpv (8 × bytes /
// vertices of the full mesh), asks the server for that prefix alone with an HTTP Range request.
import { BufferAttribute, BufferGeometry, Loader } from 'three';

const HEADER_PROBE = 4096;  // bytes asked first when a target bpv needs the header's vertex count

/**
 * Puts a level (as onUpdate's info.level) into `geometry`: position and index; red green blue
 * as `color`, nx ny nz as `normal` (else normals computed by the worker); every other
 * attribute under its own name. The geometry's arrays become the level's (no copy).
 */
export function setLevel(geometry, level) {
  const byName = new Map(level.attributes.map((a) => [a.name, a]));
  const used = new Set();
  const take = (names) => {
    if (!names.every((n) => byName.has(n))) return null;
    names.forEach((n) => used.add(n));
    return names.map((n) => byName.get(n).values);
  };
  const interleave = (arrays) => {
    const out = new arrays[0].constructor(arrays[0].length * arrays.length);
    for (let v = 0; v < arrays[0].length; ++v)
      for (let k = 0; k < arrays.length; ++k) out[arrays.length * v + k] = arrays[k][v];
    return out;
  };
  // The geometry's old GPU buffers go with dispose(); the renderer uploads the new ones.
  geometry.dispose();
  for (const name of Object.keys(geometry.attributes)) geometry.deleteAttribute(name);
  geometry.setAttribute('position', new BufferAttribute(level.positions, 3));
  geometry.setIndex(new BufferAttribute(level.indices, 1));
  const rgb = take(['red', 'green', 'blue']);
  if (rgb) {
    const normalized = !(rgb[0] instanceof Float32Array || rgb[0] instanceof Float64Array);
    geometry.setAttribute('color', new BufferAttribute(interleave(rgb), 3, normalized));
  }
  const normals = take(['nx', 'ny', 'nz']);
  if (normals) geometry.setAttribute('normal', new BufferAttribute(new Float32Array(interleave(normals)), 3));
  else if (level.normals) geometry.setAttribute('normal', new BufferAttribute(level.normals, 3));
  for (const a of level.attributes) if (!used.has(a.name)) geometry.setAttribute(a.name, new BufferAttribute(a.values, 1));
  geometry.computeBoundingSphere();
  geometry.computeBoundingBox();
}

export class SPMLoader extends Loader {
  constructor(manager) {
    super(manager);
    this.byteBudget = Infinity;
    this.targetBpv = Infinity;
    // The drawer's decoding between two levels, in ms: at most a few updates a second. At 10
    // Mbit/s, 150 gave the 150k painted sample longest waits of 0.48–0.63 s between levels (six
    // runs), where 250 gave 0.69–0.72 s and 100 0.56–0.62 s (docs/RESULTS.md §5).
    this.updateInterval = 150;
    this.limits = {};
    /** Called with (geometry, info) for every level shown, the last one included. */
    this.onUpdate = null;
    this._workers = new Set();
    this._spare = null;  // the workers started by preload(), for the next load or parse
  }

  /**
   * Starts the workers and their WebAssembly instances now, for the next load() or parse(), as
   * DRACOLoader's preload() does: created before the stream is requested, they are ready when
   * the first bytes arrive (docs/RESULTS.md §5).
   */
  preload() {
    this._spare ??= this._startWorkers();
    return this;
  }

  _startWorkers() {
    const start = () => {
      const worker = new Worker(new URL('./worker.js', import.meta.url), { type: 'module' });
      this._workers.add(worker);
      return worker;
    };
    return { drawer: start(), finisher: start() };
  }

  /** Stop after this many bytes of the stream (a Range request for them). */
  setByteBudget(bytes) { this.byteBudget = bytes; return this; }
  /** Stop at this many bits per vertex of the full mesh. */
  setTargetBpv(bpv) { this.targetBpv = bpv; return this; }
  setUpdateInterval(ms) { this.updateInterval = ms; return this; }
  /** Header counts above these are refused (see Decoder.create). */
  setDecoderLimits(limits) { this.limits = limits; return this; }

  /**
   * Streams `url`: onUpdate(geometry, info) at each refinement, onLoad(geometry) at the end,
   * onProgress({loaded, total}) per chunk, onError(error). Returns the promise of the geometry.
   */
  load(url, onLoad, onProgress, onError) {
    const job = this._stream(this.manager.resolveURL(this.path + url), onProgress);
    this.manager.itemStart(url);
    job.then((g) => {
      onLoad?.(g);
      this.manager.itemEnd(url);
    }, (e) => {
      if (onError) onError(e); else console.error(e);
      this.manager.itemError(url);
      this.manager.itemEnd(url);
    });
    return job;
  }

  /** Decodes a whole stream held in an ArrayBuffer or typed array, up to the byte budget. */
  parse(buffer, onLoad, onError) {
    const bytes = buffer instanceof ArrayBuffer ? new Uint8Array(buffer) : new Uint8Array(buffer.buffer, buffer.byteOffset, buffer.byteLength);
    const job = this._decode(async (session) => {
      session.send(bytes.slice(0, Math.min(bytes.length, session.budget())));
    });
    job.then(onLoad, onError ?? (() => {}));
    return job;
  }

  /** Ends every decoding still running. */
  dispose() {
    for (const w of this._workers) w.terminate();
    this._workers.clear();
    this._spare = null;
  }

  _stream(url, onProgress) {
    return this._decode(async (session) => {
      const request = async (first, last) => {
        const headers = { ...this.requestHeader };
        if (Number.isFinite(last)) headers.Range = `bytes=${first}-${last}`;
        const response = await fetch(url, { headers, credentials: this.withCredentials ? 'include' : 'same-origin' });
        if (!response.ok) throw new Error(`SPMLoader: ${url}: HTTP ${response.status}`);
        // A server that ignores Range sends the whole file: its first bytes are skipped.
        const skip = response.status === 206 ? 0 : first;
        const total = Number(response.headers.get('Content-Length')) || 0;
        return { reader: response.body.getReader(), skip, total };
      };
      let at = 0;
      const pump = async ({ reader, skip, total }, stopAt) => {
        let skipped = 0;
        for (;;) {
          const { done, value } = await reader.read();
          if (done) return;
          let chunk = value;
          if (skipped < skip) {
            const drop = Math.min(skip - skipped, chunk.length);
            skipped += drop;
            chunk = chunk.subarray(drop);
          }
          const room = Math.min(stopAt, session.budget()) - at;
          if (chunk.length > room) chunk = chunk.subarray(0, Math.max(0, room));
          if (chunk.length > 0) {
            session.send(chunk);
            at += chunk.length;
          }
          onProgress?.({ loaded: at, total });
          if (at >= Math.min(stopAt, session.budget())) {
            await reader.cancel();
            return;
          }
        }
      };
      if (Number.isFinite(this.targetBpv) && !Number.isFinite(this.byteBudget)) {
        // The budget follows from the header's vertex count: ask for the header first.
        await pump(await request(0, HEADER_PROBE - 1), HEADER_PROBE);
        await session.headerKnown();
        if (at < HEADER_PROBE || at >= session.budget()) return;  // the whole stream, or enough
      }
      const last = session.budget() - 1;
      await pump(await request(at, last), Infinity);
    });
  }

  // One decoding: two workers, a geometry, and `feedAll(session)` sending them the bytes.
  _decode(feedAll) {
    const { drawer, finisher } = this._spare ?? this._startWorkers();
    this._spare = null;
    const geometry = new BufferGeometry();
    const started = performance.now();
    let header = null;
    let headerWaiters = [];
    const budget = () => {
      let b = this.byteBudget;
      if (Number.isFinite(this.targetBpv) && header) b = Math.min(b, Math.floor((this.targetBpv * header.vertexCount) / 8));
      return b;
    };
    let firstChunkMs = null;
    // The drawer is sent what arrived since it last asked (`ready`), in one message: sent as
    // they come, the chunks would queue up behind a long draw and be fed one level late.
    let forDrawer = [];
    let drawerReady = true;
    const toDrawer = () => {
      if (!drawerReady || forDrawer.length === 0) return;
      drawer.postMessage({ type: 'chunks', list: forDrawer }, forDrawer.map((c) => c.buffer));
      forDrawer = [];
      drawerReady = false;
    };
    // The finisher starts once the drawer has drawn its first level (or wants more bytes):
    // decoding beside it from the first chunk on, on a machine of two cores, delayed that level
    // by 40 ms (median 120 ms after the first chunk against 84 ms in one worker, painted sample).
    let forFinisher = [];
    let finisherHeld = true;
    let ended = false;  // every chunk is sent: the finisher gets `end` after them, once
    let endSent = false;
    const toFinisher = () => {
      if (finisherHeld) return;
      if (forFinisher.length > 0) finisher.postMessage({ type: 'chunks', list: forFinisher }, forFinisher.map((c) => c.buffer));
      forFinisher = [];
      if (ended && !endSent) {
        endSent = true;
        finisher.postMessage({ type: 'end' });
      }
    };
    const session = {
      budget,
      send: (chunk) => {
        firstChunkMs ??= performance.now() - started;
        forDrawer.push(chunk.slice());
        forFinisher.push(chunk.slice());
        toDrawer();
        toFinisher();
      },
      headerKnown: () => (header ? Promise.resolve() : new Promise((r) => headerWaiters.push(r))),
    };
    let shownBytes = -1;
    let finished = false;
    return new Promise((resolve, reject) => {
      const finish = (error) => {
        finished = true;
        for (const w of [drawer, finisher]) {
          w.terminate();
          this._workers.delete(w);
        }
        headerWaiters.forEach((r) => r());
        if (error) reject(error); else resolve(geometry);
      };
      const onmessage = ({ data }) => {
        if (finished) return;
        if (data.type === 'ready' || data.type === 'level') finisherHeld = false;
        toFinisher();
        if (data.type === 'ready') {
          drawerReady = true;
          toDrawer();
        } else if (data.type === 'header') {
          header = data.header;
          headerWaiters.forEach((r) => r());
          headerWaiters = [];
        } else if (data.type === 'level' || data.type === 'done') {
          const level = data.level;
          // Only a drawer's level of more bytes than the one shown goes up (the finisher's
          // last level ends the load, and whatever comes after it).
          if (data.type === 'level' && level.bytes <= shownBytes) return;
          shownBytes = level.bytes;
          const took = performance.now();
          setLevel(geometry, level);
          const info = {
            bytes: level.bytes,
            bytesConsumed: level.bytesConsumed,
            vertices: level.vertices,
            faces: level.faces,
            totalVertices: level.totalVertices,
            bpv: (8 * level.bytes) / level.totalVertices,
            complete: level.complete,
            final: data.type === 'done',
            ms: performance.now() - started,
            firstChunkMs,
            // The page's thread's share of this update (the worker decoded): swapping arrays.
            mainMs: performance.now() - took,
            level,
          };
          this.onUpdate?.(geometry, info);
          if (data.type === 'done') finish(null);
        } else if (data.type === 'error') {
          const e = new Error(`SPMLoader: ${data.message}`);
          e.code = data.code;
          finish(e);
        }
      };
      for (const [w, draw] of [[drawer, true], [finisher, false]]) {
        w.onmessage = onmessage;
        w.onerror = (e) => finish(new Error(`SPMLoader: worker failed: ${e.message}`));
        w.postMessage({ type: 'start', draw, interval: this.updateInterval, limits: this.limits });
      }
      feedAll(session).then(() => {
        ended = true;
        toFinisher();
      }, finish);
    });
  }
}
