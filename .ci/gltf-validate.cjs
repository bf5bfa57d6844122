// Validates glTF files with the Khronos glTF-Validator (npm `gltf-validator`) and fails
// on any error or warning: `node .ci/gltf-validate.cjs assets/*.glb`.
const fs = require("fs");
const path = require("path");
const validator = require("gltf-validator");

async function main(files) {
  let bad = 0;
  for (const file of files) {
    const report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file),
      externalResourceFunction: () => Promise.reject(new Error("external resources are not used")),
    });
    const { numErrors, numWarnings, numInfos, messages } = report.issues;
    console.log(`${file}: ${numErrors} error(s), ${numWarnings} warning(s), ${numInfos} info(s)`);
    for (const m of messages.filter((m) => m.severity <= 1)) {
      console.log(`  ${m.severity === 0 ? "error" : "warning"} ${m.code} at ${m.pointer}: ${m.message}`);
    }
    if (numErrors > 0 || numWarnings > 0) bad += 1;
  }
  if (files.length === 0) {
    console.log("no files given");
    process.exit(2);
  }
  process.exit(bad > 0 ? 1 : 0);
}

main(process.argv.slice(2)).catch((e) => {
  console.error(e);
  process.exit(2);
});
