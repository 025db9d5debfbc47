// Runs the Khronos glTF-Validator on one .gltf or .glb file and prints its counts as JSON.
// Usage: node validate.mjs NODE_MODULES_PARENT FILE (where `npm ci` installed gltf-validator).
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const require = createRequire(path.resolve(process.argv[2], 'package.json'));
const validator = require('gltf-validator');
const file = process.argv[3];
const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), { maxIssues: 100 });
console.log(JSON.stringify({
  errors: report.issues.numErrors,
  warnings: report.issues.numWarnings,
  messages: report.issues.messages.slice(0, 10).map((m) => `${m.severity} ${m.code} ${m.pointer ?? ''} ${m.message}`),
}));
