// Compiled by tests/js/types.test.mjs with `tsc --strict`: the declarations are real types.
import { Simulation, caseScenario, verifyCase, formatReport } from "../../../pkg/aloft.js";
import type { CaseReport, ChannelName, Scenario, State } from "../../../pkg/aloft.js";

declare const console: { log(...values: unknown[]): void };

const scenario: Scenario = caseScenario("09");
scenario.initial.altitude = "100 ft";
scenario.integrator = { method: "dopri5", rtol: 1e-10 };
const sim = new Simulation(scenario);
sim.step(10);
sim.runUntil(5);
const state: State = sim.state();
const yaw: number = state.euler_deg.yaw;
const h: number = state.channels.altitudeMsl_ft;
const name: ChannelName = "eulerAngle_deg_Roll";
const roll: Float64Array = sim.channel(name);
const report: CaseReport = verifyCase("09", {});
const pass: boolean = report.channels.every((c) => c.pass && (c.ratio === null || c.ratio >= 0));
const text: string = formatReport({ cases: [report] }, 0.1);
console.log(yaw, h, roll.length, pass, text.length, report.status === "no-data");
sim.free();
