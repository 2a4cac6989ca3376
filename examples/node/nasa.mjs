// Reading NASA's check-case files and DAVE-ML models from Node (used by verify.mjs and the
// JS tests).
import { existsSync, readdirSync, readFileSync } from "node:fs";
import path from "node:path";
import { fileURLToPath } from "node:url";

import { caseFolder, caseModelFiles, toolFromFileName } from "../../pkg/index.js";

const root = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");

/**
 * The NASA data folder: `explicit`, else $ALOFT_NESC_DATA (both relative to the working
 * directory), else ../shared/nesc relative to the project root. Throws, saying where it
 * looked, when it holds no Atmospheric_checkcases/.
 */
export function dataDir(explicit) {
  const given = explicit ?? process.env.ALOFT_NESC_DATA;
  const dir = given ? path.resolve(given) : path.resolve(root, "../shared/nesc");
  const cases = path.join(dir, "Atmospheric_checkcases");
  if (!existsSync(cases)) {
    throw new Error(
      `no NASA check-case data at ${dir} (looked for ${cases}). Point at the folder that holds ` +
        "Atmospheric_checkcases/ with --data DIR or the ALOFT_NESC_DATA environment variable.",
    );
  }
  return dir;
}

/** `{ fileName: text }` of case `id`'s NASA files under `dir` (empty when there are none). */
export function caseFiles(dir, id) {
  const folder = path.join(dir, "Atmospheric_checkcases", caseFolder(id));
  if (!existsSync(folder)) return {};
  const files = {};
  for (const name of readdirSync(folder).sort()) {
    if (toolFromFileName(id, name) !== undefined) files[name] = readFileSync(path.join(folder, name), "utf8");
  }
  return files;
}

/**
 * `{ reference: text }` of the DAVE-ML files a scenario's vehicle names
 * (`vehicle.models[*].dml`): `nesc:...` references from NASA's data folder `dir`, others
 * relative to `base` (the scenario file's folder). A reference neither provides is left
 * out, and aloft says which file it cannot read.
 */
export function scenarioModels(scenario, { dir, base = "." } = {}) {
  const files = {};
  for (const model of scenario?.vehicle?.models ?? []) {
    const ref = model.dml;
    if (typeof ref !== "string" || ref in files) continue;
    const file = ref.startsWith("nesc:") ? path.join(dir ?? dataDir(), ref.slice("nesc:".length)) : path.join(base, ref);
    if (existsSync(file)) files[ref] = readFileSync(file, "utf8");
  }
  return files;
}

/** `{ reference: text }` of the NASA DAVE-ML files check-case `id` flies (`caseModelFiles(id)`). */
export function caseModels(dir, id) {
  const files = {};
  for (const ref of caseModelFiles(id)) files[ref] = readFileSync(path.join(dir, ref.slice("nesc:".length)), "utf8");
  return files;
}
