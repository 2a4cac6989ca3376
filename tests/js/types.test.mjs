// The TypeScript declarations are real types, not `any`: a correct program compiles under
// `tsc --strict`, and a program that misuses the API does not.
import { test } from "node:test";
import assert from "node:assert/strict";
import { spawnSync } from "node:child_process";
import { readFileSync } from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");
const tsc = path.join(root, "node_modules/typescript/bin/tsc");

function compile(file) {
  return spawnSync(
    "node",
    [tsc, "--noEmit", "--strict", "--target", "es2022", "--lib", "es2022", "--module", "nodenext", "--moduleResolution", "nodenext",
      "--skipLibCheck", "false", "--types", "", path.join(root, "tests/js/types", file)],
    { cwd: root, encoding: "utf8" },
  );
}

test("the declarations have no `any`", () => {
  const dts = readFileSync(path.join(root, "pkg/aloft.d.ts"), "utf8");
  const code = dts.replace(/\/\*[\s\S]*?\*\//g, "").replace(/\/\/.*$/gm, "");
  assert.doesNotMatch(code, /\bany\b/);
});

test("a correct program type-checks under --strict", () => {
  const r = compile("usage.ts");
  assert.equal(r.status, 0, r.stdout + r.stderr);
});

test("misusing the API is a type error", () => {
  const r = compile("misuse.ts");
  assert.notEqual(r.status, 0);
  const out = r.stdout + r.stderr;
  for (const line of [5, 7, 8]) assert.match(out, new RegExp(`misuse\\.ts\\(${line},`), `line ${line} is rejected:\n${out}`);
});
