// examples/node/verify.mjs prints the same table as the native `aloft verify`.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";

import { caseIds } from "../../pkg/aloft.js";
import { caseFiles, dataDir } from "../../examples/node/nasa.mjs";
import path from "node:path";
import { fileURLToPath } from "node:url";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");
const withoutTime = (s) => s.trimEnd().replace(/ \(\d+\.\d+ s\)$/, "");

test("the Node example verifies every case in wasm and prints the CLI's table", () => {
  const example = spawnSync("node", ["examples/node/verify.mjs"], { cwd: root, encoding: "utf8" });
  assert.equal(example.status, 0, example.stderr);
  const native = execFileSync("cargo", ["run", "--quiet", "--release", "--bin", "aloft", "--", "verify"], {
    cwd: root,
    encoding: "utf8",
  });
  assert.equal(withoutTime(example.stdout), withoutTime(native));
  const withData = caseIds().filter((id) => Object.keys(caseFiles(dataDir(), id)).length > 0).length;
  const noData = caseIds().length - withData;
  assert.match(example.stdout, new RegExp(`VERIFIED: ${caseIds().length} cases: ${withData} pass, 0 fail, ${noData} no data`));
});

test("the Node example exits 2 with a clear message for a missing data folder", () => {
  const r = spawnSync("node", ["examples/node/verify.mjs", "--data", "/nonexistent"], { cwd: root, encoding: "utf8" });
  assert.equal(r.status, 2);
  assert.match(r.stderr, /no NASA check-case data at \/nonexistent .*--data DIR or the ALOFT_NESC_DATA/);
  assert.equal(spawnSync("node", ["examples/node/verify.mjs", "--bogus"], { cwd: root }).status, 2);
});
