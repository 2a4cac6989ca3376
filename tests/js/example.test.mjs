// examples/node/verify.mjs prints the same table as the native `aloft verify`.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync, spawnSync } from "node:child_process";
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
  assert.match(example.stdout, /VERIFIED: 10 cases: 8 pass, 0 fail, 2 no data; 288\/288 channels pass/);
});

test("the Node example exits 2 with a clear message for a missing data folder", () => {
  const r = spawnSync("node", ["examples/node/verify.mjs", "--data", "/nonexistent"], { cwd: root, encoding: "utf8" });
  assert.equal(r.status, 2);
  assert.match(r.stderr, /no NASA check-case data at \/nonexistent .*--data DIR or the ALOFT_NESC_DATA/);
  assert.equal(spawnSync("node", ["examples/node/verify.mjs", "--bogus"], { cwd: root }).status, 2);
});
