// A batch of simulations spread across cores with worker_threads: each worker holds its own
// aloft module and a Batch of its share of the vehicles, steps it with controls computed in JS
// from the batch's flat observation buffer, and sends back its vehicles' final observations.
// The same vehicles are first flown in one Batch on the main thread; the example checks that
// the split run is bit-identical to it and prints both speeds and the speed-up.
//
//   node examples/node/batch_workers.mjs [--vehicles N] [--seconds S] [--workers W]
//
// The vehicles are NASA's F-16 (its DAVE-ML files from the NASA data folder, as in
// examples/scenarios/f16_throttle_step.json), all trimmed at 15 000 ft, each told to climb to
// an altitude of its own (15 000 to 15 200 ft) with the loop of examples/node/f16.mjs, ten
// control updates a second.
//
//   node examples/node/batch_workers.mjs [--vehicles N] [--seconds S] [--workers W] [--data DIR]
//
// Uses the package built into pkg/ (npm run build); from an installed package, import from
// "aloft" instead.
import { readFileSync } from "node:fs";
import os from "node:os";
import { Worker, isMainThread, parentPort, workerData } from "node:worker_threads";

import { Batch } from "../../pkg/index.js";
import { dataDir, scenarioModels } from "./nasa.mjs";

const FT = 0.3048;

function f16Scenario(seconds, data) {
  const scenario = JSON.parse(readFileSync(new URL("../scenarios/f16_throttle_step.json", import.meta.url), "utf8"));
  scenario.events = [];
  scenario.duration = `${seconds} s`;
  return { scenario, files: scenarioModels(scenario, { dir: dataDir(data) }) };
}

/**
 * Fly vehicles `first` to `first + count - 1` of `total` for `seconds`: their final
 * observations (one Float64Array, vehicle after vehicle) and the seconds the stepping took.
 */
export function fly({ first, count, total, seconds, data }) {
  const { scenario, files } = f16Scenario(seconds, data);
  const batch = new Batch(scenario, files, count);
  const controlNames = batch.controlNames();
  const observationNames = batch.observationNames();
  const [nc, no] = [controlNames.length, observationNames.length];
  const [stick, throttle] = ["pilotControl_long", "pilotControl_throttle"].map((n) => controlNames.indexOf(n));
  const [h, vDown, v] = ["altitude_m", "v_down_m_s", "airspeed_m_s"].map((n) => observationNames.indexOf(n));
  // setControls sets every control: start from the ones each vehicle flies (its trimmed
  // stick and throttle, its centre of mass, its switches), and change only stick and throttle.
  const controls = new Float64Array(count * nc);
  batch.controls(controls);
  const observations = new Float64Array(count * no);
  batch.observe(observations);
  const trimSpeed = observations[v]; // every vehicle starts in the same trimmed flight
  const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));
  const stepsPerControl = 10; // 0.1 s at the scenario's 0.01 s
  const updates = Math.round(seconds * 10);
  const start = performance.now();
  for (let k = 0; k < updates; k++) {
    for (let i = 0; i < count; i++) {
      const o = i * no;
      const target = 15_000 + (200 * (first + i)) / total; // ft
      const climb = -observations[o + vDown] / FT;
      controls[i * nc + stick] = clamp(0.0002 * (target - observations[o + h] / FT) - 0.004 * climb, -0.05, 0.05);
      controls[i * nc + throttle] = clamp(0.1 * (trimSpeed - observations[o + v]), -0.1, 0.8);
    }
    batch.setControls(controls);
    batch.step(stepsPerControl);
    batch.observe(observations);
  }
  const elapsed = (performance.now() - start) / 1000;
  batch.free();
  return { observations, elapsed, steps: count * updates * stepsPerControl, observationLength: no };
}

if (!isMainThread) {
  parentPort.postMessage(fly(workerData));
} else {
  const args = process.argv.slice(2);
  const option = (name, fallback, ok, what) => {
    if (!args.includes(name)) return fallback;
    const value = Number(args[args.indexOf(name) + 1]);
    if (!ok(value)) {
      console.error(`batch_workers: ${name} must be ${what}, got '${args[args.indexOf(name) + 1]}'`);
      process.exit(2);
    }
    return value;
  };
  const whole = (x) => Number.isInteger(x) && x >= 1;
  const total = option("--vehicles", 200, whole, "a whole number of vehicles, at least 1");
  const data = args.includes("--data") ? args[args.indexOf("--data") + 1] : undefined;
  // Whole tenths: the control loop runs ten times a second.
  const seconds = option("--seconds", 10, (x) => x > 0 && Math.abs(x * 10 - Math.round(x * 10)) < 1e-9, "a positive number of tenths of a second");
  // No more workers than vehicles: each worker flies at least one.
  const workers = Math.min(total, option("--workers", os.availableParallelism(), whole, "a whole number of workers, at least 1"));

  const one = fly({ first: 0, count: total, total, seconds, data });
  console.log(`1 thread:   ${total} F-16s for ${seconds} s in ${one.elapsed.toFixed(3)} s, ${Math.round(one.steps / one.elapsed)} vehicle-steps/s`);

  const shares = Array.from({ length: workers }, (_, w) => {
    const first = Math.floor((w * total) / workers);
    return { first, count: Math.floor(((w + 1) * total) / workers) - first, total, seconds, data };
  });
  const start = performance.now();
  const results = await Promise.all(
    shares.map(
      (share) =>
        new Promise((resolve, reject) => {
          const worker = new Worker(new URL(import.meta.url), { workerData: share });
          worker.once("message", resolve);
          worker.once("error", reject);
        }),
    ),
  );
  const wall = (performance.now() - start) / 1000; // includes starting the workers and their modules
  const stepping = Math.max(...results.map((r) => r.elapsed));
  const steps = results.reduce((n, r) => n + r.steps, 0);
  console.log(
    `${workers} thread${workers === 1 ? ": " : "s:"}  ${total} F-16s for ${seconds} s in ${stepping.toFixed(3)} s of stepping ` +
      `(${wall.toFixed(3)} s with the workers' start-up), ${Math.round(steps / stepping)} vehicle-steps/s`,
  );
  const joined = new Float64Array(total * one.observationLength);
  results.forEach((r, w) => joined.set(r.observations, shares[w].first * one.observationLength));
  const identical = joined.every((x, i) => Object.is(x, one.observations[i]));
  console.log(`speed-up ${(one.elapsed / stepping).toFixed(2)}x on ${os.availableParallelism()} cores; final states ${identical ? "bit-identical" : "DIFFERENT"} to the 1-thread run`);
  process.exitCode = identical ? 0 : 1;
}
