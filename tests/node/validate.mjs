// Validates one .glb with the Khronos glTF validator and prints its report's issues as
// one JSON line: {"errors", "warnings", "infos", "messages": [...]}. Exit 0 when it ran.
import { readFileSync } from "node:fs";
import validator from "gltf-validator";

const path = process.argv[2];
if (!path) {
  console.error("usage: node validate.mjs FILE.glb");
  process.exit(2);
}
const bytes = new Uint8Array(readFileSync(path));
const report = await validator.validateBytes(bytes, { maxIssues: 100 });
const issues = report.issues;
console.log(
  JSON.stringify({
    errors: issues.numErrors,
    warnings: issues.numWarnings,
    infos: issues.numInfos,
    messages: issues.messages.map((m) => `${m.severity} ${m.code} ${m.pointer ?? ""}: ${m.message}`),
    generator: report.info && report.info.generator,
  })
);
