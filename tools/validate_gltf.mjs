#!/usr/bin/env node
// Validates one .gltf or .glb file with the Khronos glTF Validator (npm gltf-validator).
//
// Usage: node tools/validate_gltf.mjs FILE
// Prints one summary line:
//   FILE: 0 errors, 2 warnings, 1 infos, 0 hints
// then one line per message ("  error ACCESSOR_MIN_MISMATCH /accessors/3/min/0: ...").
// Exit code: 0 when the file has zero errors, 1 when it has errors, 2 when it cannot be
// read or validated at all. External buffers and images are loaded from beside the file.

import { readFile } from 'node:fs/promises';
import path from 'node:path';
import { createRequire } from 'node:module';

const kSeverityNames = ['error', 'warning', 'info', 'hint'];

async function main(argv) {
  if (argv.length !== 1 || argv[0] === '--help' || argv[0] === '-h') {
    console.error('usage: node tools/validate_gltf.mjs FILE.gltf|FILE.glb');
    return 2;
  }
  const file = argv[0];
  let validator;
  try {
    // Resolved from this script's folder, so it works from any working directory.
    validator = createRequire(import.meta.url)('gltf-validator');
  } catch (error) {
    console.error(`${file}: gltf-validator is not installed (run npm install in tools/): ${error.message}`);
    return 2;
  }
  let bytes;
  try {
    bytes = new Uint8Array(await readFile(file));
  } catch (error) {
    console.error(`${file}: cannot read: ${error.message}`);
    return 2;
  }
  const folder = path.dirname(path.resolve(file));
  let report;
  try {
    report = await validator.validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 0,
      writeTimestamp: false,
      externalResourceFunction: async (uri) =>
        new Uint8Array(await readFile(path.resolve(folder, decodeURIComponent(uri)))),
    });
  } catch (error) {
    console.error(`${file}: not a glTF asset the validator can read: ${error}`);
    return 2;
  }
  const issues = report.issues;
  console.log(`${file}: ${issues.numErrors} errors, ${issues.numWarnings} warnings, ` +
              `${issues.numInfos} infos, ${issues.numHints} hints`);
  for (const message of issues.messages) {
    const severity = kSeverityNames[message.severity] ?? `severity ${message.severity}`;
    const where = message.pointer ?? (message.offset !== undefined ? `@${message.offset}` : '');
    console.log(`  ${severity} ${message.code} ${where}: ${message.message}`);
  }
  return issues.numErrors === 0 ? 0 : 1;
}

process.exitCode = await main(process.argv.slice(2));
