// TypeScript declarations of salient-decoder (src/index.js).

/** StatusCode names, indexed by code (include/salient/status.h). */
export declare const STATUS_NAMES: readonly string[];

export type TypedArray = Int8Array | Uint8Array | Int16Array | Uint16Array | Int32Array | Uint32Array
  | Float32Array | Float64Array;
export type PlyType = 'char' | 'uchar' | 'short' | 'ushort' | 'int' | 'uint' | 'float' | 'double';
export declare const SCALAR_TYPES: readonly { ply: PlyType; array: new (n: number) => TypedArray }[];

/** A decoder's failure, with the status code of include/salient/status.h. */
export declare class SalientError extends Error {
  /** 1 invalid argument, 2 corrupt data, 3 truncated, 4 unsupported version, 5 limit exceeded, 6 i/o. */
  readonly code: number;
  readonly codeName: string;
  /** Where in the stream the problem was seen, or -1. */
  readonly byteOffset: number;
}

export interface DecoderLimits {
  /** The most vertices a header may announce (default 2^23). */
  maxVertices?: number;
  /** The most triangles a header may announce (default 2^24). */
  maxTriangles?: number;
}

/** Header fields of a stream (docs/FORMAT.md §2). */
export interface StreamHeader {
  vertexCount: number;
  triangleCount: number;
  headerBytes: number;
  split: 'middle' | 'data';
}

export interface MeshAttribute {
  name: string;
  type: PlyType;
  values: TypedArray;
}

/** A level of detail; every array is the caller's (transferable). */
export interface DecodedMesh {
  /** x y z per vertex. */
  positions: Float32Array;
  /** Three vertex indices per triangle. */
  indices: Uint32Array;
  /** Each per-vertex attribute by name ("red", "nx", "quality", ...). */
  properties: Record<string, TypedArray>;
  /** The same attributes in stream order, with their types. */
  attributes: MeshAttribute[];
}

export declare class Decoder {
  /** A decoder in its own WebAssembly instance. */
  static create(limits?: DecoderLimits): Promise<Decoder>;
  /**
   * Appends bytes as they arrive and decodes every event they complete; throws SalientError
   * (also, code 5, when the WASM memory cannot grow). After an error the decoder stays failed.
   */
  feed(bytes: Uint8Array): void;
  readonly hasHeader: boolean;
  readonly complete: boolean;
  readonly events: number;
  /** Header and payload bytes the applied events depend on. */
  readonly bytesConsumed: number;
  readonly header: StreamHeader | null;
  /** The current level of detail, copied out. */
  mesh(): DecodedMesh;
  dispose(): void;
}

export interface DecodeResult extends DecodedMesh {
  header: StreamHeader;
  complete: boolean;
  bytesConsumed: number;
  events: number;
}

/** Decodes a whole stream or its first maxBytes bytes, like `salient decode --bytes`. */
export declare function decode(bytes: Uint8Array, options?: DecoderLimits & { maxBytes?: number }): Promise<DecodeResult>;

/** The binary PLY that `salient decode` writes for this mesh. */
export declare function toPLY(mesh: DecodedMesh): Uint8Array;

/** Parses just the header of a stream; throws SalientError. */
export declare function readHeader(bytes: Uint8Array, limits?: DecoderLimits): Promise<StreamHeader>;
