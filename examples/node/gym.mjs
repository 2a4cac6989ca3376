// A gym-style environment on aloft, to copy into a reinforcement-learning project:
// reset() / step(action) / observation / reward, deterministic for a seed, and fast.
//
// The task: NASA's F-16 (its DAVE-ML files from the NASA data folder, as in
// examples/scenarios/f16_throttle_step.json, stability augmentation and autopilot off)
// starts in level flight at 15 000 ft, trimmed, but up to 100 ft above or below its target
// altitude, and must reach and hold the target with its stick. An action is the longitudinal
// stick from trim (a fraction of full travel, aft positive, clipped to ±0.05), held for 0.1 s
// (ten RK4 steps of 0.01 s); the throttle stays at trim. An episode lasts 30 s, or ends when
// the flight stops (a state that is not finite).
//
//   node examples/node/gym.mjs [--episodes N] [--seed S] [--data DIR]
//
// It runs a hand-written PD controller, the trim (no action) and a random policy for N
// episodes each (same seeds), and prints their mean returns and the measured speed in agent
// steps (and simulation steps) per second. Uses the package built into pkg/ (npm run
// build); from an installed package, import from "aloft" instead.
import { readFileSync } from "node:fs";

import { Simulation } from "../../pkg/index.js";
import { dataDir, scenarioModels } from "./nasa.mjs";

const FT = 0.3048;

/** A seeded uniform random number generator on [0, 1) (mulberry32). */
function random(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

export class F16AltitudeEnv {
  /** What `reset()` and `step()` return, in this order. */
  static observationNames = ["altitude_error_ft", "climb_rate_ft_s", "pitch_from_trim_rad", "pitch_rate_rad_s", "stick_from_trim"];

  constructor({ targetAltitudeFt = 15_000, seed = 1, episodeSeconds = 30, stepsPerAction = 10, data } = {}) {
    const scenario = JSON.parse(readFileSync(new URL("../scenarios/f16_throttle_step.json", import.meta.url), "utf8"));
    const files = scenarioModels(scenario, { dir: dataDir(data) });
    scenario.events = [];
    scenario.duration = `${episodeSeconds} s`;
    scenario.record = "off"; // an environment reads observations, it needs no time histories
    // Trim once for level flight; episodes start from that trim at other altitudes, untrimmed.
    const trimmed = new Simulation(scenario, files);
    const values = trimmed.trimResult.values;
    trimmed.free();
    delete scenario.trim;
    scenario.initial.attitude.pitch = `${values.pitch_deg} deg`;
    scenario.vehicle.inputs.trimmedPilotControl_throttle = values.trimmedPilotControl_throttle;
    scenario.vehicle.inputs.trimmedPilotControl_long = values.trimmedPilotControl_long;
    this.trimPitchRad = (values.pitch_deg * Math.PI) / 180;
    this.initial = scenario.initial;
    this.sim = new Simulation(scenario, files);
    this.target = targetAltitudeFt;
    this.stepsPerAction = stepsPerAction;
    this.random = random(seed);
    this.raw = new Float64Array(this.sim.observationNames().length);
    const at = (name) => this.sim.observationNames().indexOf(name);
    this.index = { h: at("altitude_m"), vDown: at("v_down_m_s"), pitch: at("pitch_rad"), q: at("q_rad_s") };
    this.observation = new Float64Array(F16AltitudeEnv.observationNames.length);
    this.action = 0;
  }

  /** Start an episode: level and trimmed, at a random altitude within 100 ft of the target. */
  reset() {
    const altitude = this.target + 200 * (this.random() - 0.5);
    this.sim.resetTo({ ...this.initial, altitude: `${altitude} ft` });
    this.action = 0;
    this.sim.setInput("pilotControl_long", 0);
    return this.#observe();
  }

  /** Hold `action` (stick from trim, fraction of travel) for one agent step. */
  step(action) {
    this.action = Math.max(-0.05, Math.min(0.05, Number.isFinite(action) ? action : 0));
    this.sim.setInput("pilotControl_long", this.action);
    this.sim.step(this.stepsPerAction); // ends early, without error, if the flight stops
    const observation = this.#observe();
    const error = observation[0] / 100;
    const reward = -(error * error) - 100 * this.action * this.action;
    const terminated = this.sim.stopReason !== undefined;
    const truncated = !terminated && this.sim.time >= this.sim.duration - 1e-9;
    return { observation, reward, terminated, truncated };
  }

  #observe() {
    this.sim.observe(this.raw);
    const o = this.observation;
    o[0] = this.raw[this.index.h] / FT - this.target;
    o[1] = -this.raw[this.index.vDown] / FT;
    o[2] = this.raw[this.index.pitch] - this.trimPitchRad;
    o[3] = this.raw[this.index.q];
    o[4] = this.action;
    return o;
  }

  close() {
    this.sim.free(); // give its wasm memory back now
  }
}

/** Run `episodes` episodes of `policy` (observation → action); their mean return and the work done. */
export function evaluate(env, policy, episodes) {
  let total = 0;
  let agentSteps = 0;
  for (let e = 0; e < episodes; e++) {
    let observation = env.reset();
    for (;;) {
      const r = env.step(policy(observation));
      total += r.reward;
      agentSteps += 1;
      observation = r.observation;
      if (r.terminated || r.truncated) break;
    }
  }
  return { meanReturn: total / episodes, agentSteps, simSteps: agentSteps * env.stepsPerAction };
}

// A hand-written baseline (the loop of examples/node/f16.mjs): aft stick for an altitude
// below the target, damped by the climb rate.
export const pd = (o) => -0.0002 * o[0] - 0.004 * o[1];

if (import.meta.url === `file://${process.argv[1]}`) {
  const args = process.argv.slice(2);
  const option = (name, fallback) => (args.includes(name) ? Number(args[args.indexOf(name) + 1]) : fallback);
  const episodes = option("--episodes", 20);
  const seed = option("--seed", 1);
  const data = args.includes("--data") ? args[args.indexOf("--data") + 1] : undefined;
  for (const [name, makePolicy] of [["PD controller", () => pd], ["trim only", () => () => 0], ["random policy", () => { const r = random(seed + 1); return () => 0.1 * (r() - 0.5); }]]) {
    const env = new F16AltitudeEnv({ seed, data });
    const start = performance.now();
    const r = evaluate(env, makePolicy(), episodes);
    const seconds = (performance.now() - start) / 1000;
    console.log(
      `${name.padEnd(14)} mean return ${r.meanReturn.toFixed(3).padStart(10)} over ${episodes} episodes; ` +
        `${Math.round(r.agentSteps / seconds)} agent steps/s (${Math.round(r.simSteps / seconds)} simulation steps/s)`,
    );
    env.close();
  }
}
