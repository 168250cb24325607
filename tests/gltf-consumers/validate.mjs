#!/usr/bin/env node
// Runs the Khronos glTF-Validator on each file given (.glb or .gltf).
//
//   node validate.mjs FILE...
//
// Prints the counts of errors, warnings, infos and hints and every issue reported. Exits 1 if
// any file has an error or a warning (infos and hints are allowed), 2 on bad usage or a file
// that cannot be read or recognised.

import { readFile } from 'node:fs/promises';
import path from 'node:path';
import validator from 'gltf-validator';

const SEVERITY = ['error', 'warning', 'info', 'hint'];

async function validateFile(file) {
  const bytes = new Uint8Array(await readFile(file));
  const report = await validator.validateBytes(bytes, {
    uri: path.basename(file),
    maxIssues: 0, // unlimited
    externalResourceFunction: (uri) =>
      readFile(path.resolve(path.dirname(file), decodeURIComponent(uri))).then((b) => new Uint8Array(b)),
  });
  const { numErrors, numWarnings, numInfos, numHints, messages } = report.issues;
  const info = report.info ?? {};
  console.log(
    `${file}: ${numErrors} errors, ${numWarnings} warnings, ${numInfos} infos, ${numHints} hints ` +
      `(validator ${report.validatorVersion}; ${info.animationCount ?? '?'} animations, ` +
      `${info.materialCount ?? '?'} materials, ${info.totalVertexCount ?? '?'} vertices, ` +
      `${info.totalTriangleCount ?? '?'} triangles)`,
  );
  for (const m of messages) {
    console.log(`  ${SEVERITY[m.severity] ?? m.severity} ${m.code} at ${m.pointer ?? m.offset ?? '-'}: ${m.message}`);
  }
  return numErrors + numWarnings;
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate.mjs FILE.glb|FILE.gltf...');
  process.exit(2);
}
let failed = 0;
for (const file of files) {
  try {
    if ((await validateFile(file)) > 0) failed++;
  } catch (e) {
    console.error(`${file}: cannot validate: ${e}`);
    process.exit(2);
  }
}
console.log(failed === 0 ? `validate: all ${files.length} file(s) clean` : `validate: ${failed} of ${files.length} file(s) have errors or warnings`);
process.exit(failed === 0 ? 0 : 1);
