// Fly NASA's F-16 from Node: build it from NASA's DAVE-ML files, trim it, then close a loop
// of your own around it through setInput, ten times a second.
//   node examples/node/f16.mjs [--data DIR]      (default: $ALOFT_NESC_DATA, else ../shared/nesc)
// Uses the package built into pkg/ (npm run build); from an installed package, import from
// "aloft" instead.
import { readFileSync } from "node:fs";

import { Simulation } from "../../pkg/index.js";
import { dataDir, scenarioModels } from "./nasa.mjs";

const args = process.argv.slice(2);
const dir = dataDir(args[0] === "--data" ? args[1] : undefined);

// The example scenario: the F-16 trimmed for level flight at 15 000 ft, unaugmented. We fly
// it ourselves, so without its throttle step.
const scenario = JSON.parse(readFileSync(new URL("../scenarios/f16_throttle_step.json", import.meta.url), "utf8"));
scenario.events = [];
scenario.duration = "90 s";

const sim = new Simulation(scenario, scenarioModels(scenario, { dir }));
const trim = sim.trimResult;
console.log(`trimmed in ${trim.iterations} iterations: pitch ${trim.values.pitch_deg.toFixed(4)} deg, ` +
  `throttle ${(100 * trim.values.trimmedPilotControl_throttle).toFixed(2)} %`);

// Climb 500 ft at the trimmed airspeed: stick from the altitude error and the climb rate (aft
// stick is positive; gentle, the unaugmented F-16 answers 0.2 of stick with 17 deg of alpha),
// throttle (added to the trimmed throttle) from the airspeed error.
const FT = 0.3048;
const target = 15_500;
const keas = sim.state().channels.equivalentAirspeed_nmi_h;
const clamp = (x, lo, hi) => Math.min(hi, Math.max(lo, x));
while (sim.time < sim.duration) {
  const s = sim.state();
  const h = s.altitude_m / FT;
  const climb = -s.velocity_ned_m_s[2] / FT; // ft/s
  sim.setInput("pilotControl_long", clamp(0.0002 * (target - h) - 0.004 * climb, -0.05, 0.05));
  sim.setInput("pilotControl_throttle", clamp(0.05 * (keas - s.channels.equivalentAirspeed_nmi_h), -0.1, 0.8));
  sim.step(10); // 0.1 s
  if (Math.round(sim.time * 10) % 150 === 0) {
    console.log(`t = ${sim.time.toFixed(0).padStart(3)} s   h = ${(sim.state().altitude_m / FT).toFixed(1)} ft   ` +
      `pitch = ${sim.state().euler_deg.pitch.toFixed(2)} deg   alpha = ${sim.state().alpha_deg.toFixed(2)} deg   ${sim.state().channels.equivalentAirspeed_nmi_h.toFixed(1)} KEAS`);
  }
}
console.log(`final altitude ${(sim.state().altitude_m / FT).toFixed(1)} ft (target ${target} ft)`);
sim.free(); // free what you create: the garbage collector does not see wasm memory's size
