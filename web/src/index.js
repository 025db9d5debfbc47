// salient-decoder: the progressive .spm decoder in WebAssembly (docs/FORMAT.md).
export { Decoder, SalientError, STATUS_NAMES, SCALAR_TYPES, decode, readHeader } from './decoder.js';
export { toPLY } from './ply.js';
