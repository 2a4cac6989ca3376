// The npm package as a user gets it: `npm pack` the built pkg/, install the tarball into an
// empty folder, import it from an ES module there, fly case 01 for 30 s, and check the final
// altitude against NASA's data.
import { test } from "node:test";
import assert from "node:assert/strict";
import { execFileSync } from "node:child_process";
import { mkdtempSync, readFileSync, rmSync, writeFileSync } from "node:fs";
import { tmpdir } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { caseFiles, dataDir } from "../../examples/node/nasa.mjs";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");

/** Altitude (ft) at the last row of a NASA CSV whose time is `t`. */
function altitudeAt(text, t) {
  const lines = text.trim().split("\n");
  const header = lines[0].split(",");
  const [ti, hi] = [header.indexOf("time"), header.indexOf("altitudeMsl_ft")];
  for (const line of lines.slice(1).reverse()) {
    const f = line.split(",");
    if (Math.abs(Number(f[ti]) - t) < 1e-4) return Number(f[hi]);
  }
  throw new Error(`no row at t = ${t}`);
}

test("npm pack, install into an empty folder, import from ESM, fly case 01", () => {
  const work = mkdtempSync(path.join(tmpdir(), "aloft-package-"));
  try {
    const packed = JSON.parse(
      execFileSync("npm", ["pack", "--json", "--pack-destination", work, path.join(root, "pkg")], { encoding: "utf8" }),
    );
    const tarball = path.join(work, packed[0].filename);
    const files = packed[0].files.map((f) => f.path).sort();
    assert.deepEqual(files, ["LICENSE", "README.md", "aloft.d.ts", "aloft.js", "aloft_bg.wasm", "index.d.ts", "index.js", "package.json"]);
    // The Node it needs is declared where npm reads it, as the workspace declares it.
    const engines = (p) => JSON.parse(readFileSync(path.join(p, "package.json"), "utf8")).engines;
    assert.deepEqual(engines(path.join(root, "pkg")), { node: ">=20.10" });
    assert.deepEqual(engines(path.join(root, "pkg")), engines(root));

    const app = path.join(work, "app");
    execFileSync("mkdir", ["-p", app]);
    writeFileSync(path.join(app, "package.json"), JSON.stringify({ name: "app", private: true, type: "module" }));
    execFileSync("npm", ["install", "--no-audit", "--no-fund", "--offline", tarball], { cwd: app, stdio: "pipe" });
    writeFileSync(
      path.join(app, "main.mjs"),
      `import { readFileSync } from "node:fs";
import { Simulation, caseModelFiles } from "aloft";
// NASA's DAVE-ML files case 01 flies, from the data folder NASA distributes.
const files = {};
for (const ref of caseModelFiles("01")) files[ref] = readFileSync(process.env.NESC + "/" + ref.slice("nesc:".length), "utf8");
const sim = Simulation.fromCase("01", files);
sim.runUntil(30);
console.log(JSON.stringify({ t: sim.time, h: sim.channel("altitudeMsl_ft").at(-1) }));
sim.free();
`,
    );
    const out = JSON.parse(execFileSync("node", ["main.mjs"], { cwd: app, encoding: "utf8", env: { ...process.env, NESC: dataDir() } }));
    assert.equal(out.t, 30);

    // NASA's tools at t = 30 s: aloft must be closer to their median than the farthest tool.
    const tools = Object.values(caseFiles(dataDir(), "01")).map((text) => altitudeAt(text, 30));
    assert.ok(tools.length >= 4, "case 01 has six NASA tools");
    const sorted = tools.slice().sort((a, b) => a - b);
    const mid = sorted.length >> 1;
    const median = sorted.length % 2 ? sorted[mid] : (sorted[mid - 1] + sorted[mid]) / 2;
    const envelope = Math.max(...tools.map((h) => Math.abs(h - median)));
    assert.ok(
      Math.abs(out.h - median) <= envelope,
      `final altitude ${out.h} ft: ${Math.abs(out.h - median)} ft from the NASA median ${median}, envelope ${envelope}`,
    );
    // The package's own README, for package users, and its complete example runs as written.
    const readme = readFileSync(path.join(app, "node_modules/aloft/README.md"), "utf8");
    assert.equal(readme, readFileSync(path.join(root, "npm/README.md"), "utf8"));
    assert.doesNotMatch(readme, /scripts\/|cargo /, "the package README does not send users to the repository's tools");
    const example = /## A complete example[\s\S]*?```js\n([\s\S]*?)```/.exec(readme)[1];
    writeFileSync(path.join(app, "example.mjs"), example);
    const printed = execFileSync("node", ["example.mjs"], { cwd: app, encoding: "utf8" });
    assert.match(printed, /^t = 10 s, altitude \d+\.\d m, pitch -?\d+\.\d\d deg\n301 samples, final altitude \d+\.\d ft\n$/);
    // And the package's typings ship with it.
    const dts = readFileSync(path.join(app, "node_modules/aloft/aloft.d.ts"), "utf8");
    assert.match(dts, /export interface Scenario/);
    assert.match(dts, /static fromCase\(id: string, files\?: ModelFiles( \| null)?\): Simulation;/);
  } finally {
    rmSync(work, { recursive: true, force: true });
  }
});
