// Validates a glTF or .glb file with the Khronos glTF validator; prints its report's
// issue counts and messages as one JSON object on stdout.
// Usage: node validate_gltf.js FILE
"use strict";
const fs = require("fs");
const validator = require("gltf-validator");

const file = process.argv[2];
if (!file) {
  console.error("usage: node validate_gltf.js FILE");
  process.exit(2);
}
validator
  .validateBytes(new Uint8Array(fs.readFileSync(file)), { maxIssues: 1000 })
  .then((report) => {
    const issues = report.issues;
    console.log(
      JSON.stringify({
        errors: issues.numErrors,
        warnings: issues.numWarnings,
        infos: issues.numInfos,
        hints: issues.numHints,
        messages: issues.messages.map((m) => `${m.code} ${m.pointer || ""}: ${m.message}`),
        info: report.info,
      })
    );
  })
  .catch((e) => {
    console.error(`validator failed: ${e}`);
    process.exit(1);
  });
