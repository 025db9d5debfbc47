// TypeScript declarations of SPMLoader (src/SPMLoader.js), salient-decoder/three.
import { BufferGeometry, Loader, LoadingManager } from 'three';
import type { DecoderLimits, MeshAttribute } from './index.js';

/** A decoded level as a worker sends it. */
export interface SPMLevel {
  positions: Float32Array;
  indices: Uint32Array;
  attributes: MeshAttribute[];
  /** Normals computed from the triangles when the stream carries no nx ny nz, else null. */
  normals: Float32Array | null;
  bytes: number;
  bytesConsumed: number;
  vertices: number;
  faces: number;
  totalVertices: number;
  complete: boolean;
}

export interface SPMUpdateInfo {
  /** Bytes of the stream received and fed so far. */
  bytes: number;
  bytesConsumed: number;
  vertices: number;
  faces: number;
  /** Vertices of the full mesh (header). */
  totalVertices: number;
  /** 8 × bytes / totalVertices. */
  bpv: number;
  complete: boolean;
  /** The last update of this load. */
  final: boolean;
  /** Since load() or parse(). */
  ms: number;
  firstChunkMs: number | null;
  /** The page's thread's time for this update. */
  mainMs: number;
  level: SPMLevel;
}

/** Puts a level into a geometry: position, index, color (red green blue), normal, others by name. */
export declare function setLevel(geometry: BufferGeometry, level: SPMLevel): void;

export declare class SPMLoader extends Loader<BufferGeometry> {
  constructor(manager?: LoadingManager);
  byteBudget: number;
  targetBpv: number;
  updateInterval: number;
  onUpdate: ((geometry: BufferGeometry, info: SPMUpdateInfo) => void) | null;
  setByteBudget(bytes: number): this;
  setTargetBpv(bpv: number): this;
  setUpdateInterval(ms: number): this;
  setDecoderLimits(limits: DecoderLimits): this;
  /** Starts the two workers (drawer and finisher) and their WebAssembly instances now, for the next load() or parse(). */
  preload(): this;
  load(url: string, onLoad?: (geometry: BufferGeometry) => void, onProgress?: (event: { loaded: number; total: number }) => void,
    onError?: (error: unknown) => void): Promise<BufferGeometry>;
  /** The whole buffer, up to the byte budget (a target bpv applies to load() only). */
  parse(buffer: ArrayBuffer | ArrayBufferView, onLoad?: (geometry: BufferGeometry) => void, onError?: (error: unknown) => void): Promise<BufferGeometry>;
  dispose(): void;
}
