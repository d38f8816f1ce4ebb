// Validates glTF 2.0 files (.gltf with embedded buffers, or .glb) with the
// Khronos glTF Validator (npm gltf-validator, installed beside this script
// by `npm ci --prefix tools/gltf-validate`, which scripts/test.sh does) and
// prints one JSON line per file:
//   {"file", "errors", "warnings", "infos", "hints", "messages": [{"code", "severity", "pointer", "message"}]}
// with every error and warning among the messages (infos and hints only
// counted). Exit status: 0 when every file has no error and no warning, 1
// otherwise, 2 for a usage or loading problem.
//   node tools/gltf-validate/validate.mjs FILE...
import fs from 'node:fs';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const validator = require('gltf-validator');
const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE.gltf|FILE.glb ...');
  process.exit(2);
}
let status = 0;
for (const file of files) {
  let report;
  try {
    report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: file,
      maxIssues: 0,  // every issue, so the counts are whole
      externalResourceFunction: (uri) => Promise.reject(new Error(`external resource ${uri}: the export embeds its buffer`)),
    });
  } catch (e) {
    console.error(`gltf-validator could not read ${file}: ${e}`);
    process.exit(2);
  }
  const issues = report.issues;
  const messages = issues.messages.filter((m) => m.severity <= 1).slice(0, 200)
    .map((m) => ({ code: m.code, severity: m.severity === 0 ? 'error' : 'warning', pointer: m.pointer ?? '', message: m.message }));
  console.log(JSON.stringify({ file, validator: report.validatorVersion, errors: issues.numErrors, warnings: issues.numWarnings,
                               infos: issues.numInfos, hints: issues.numHints, messages }));
  if (issues.numErrors > 0 || issues.numWarnings > 0) status = 1;
}
process.exit(status);
