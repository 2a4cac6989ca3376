"""JSBSim baseline of aloft's benchmark: NASA's sphere or cannonball (bench/jsbsim/aircraft)
flown from Python with the `jsbsim` package from PyPI, as JSBSim users drive it: the run loop
of FGFDMExec.run() is what is timed. The initial conditions are aloft's for the workload
(position, body-axis velocity, attitude, body rates relative to the Earth), given by `aloft
bench`.

Prints one JSON object: the run times (s) of each run, the same loop's times with run()
replaced by a call that does nothing (get_sim_time(): the Python driving inside the figure),
the steps per run, and the altitude (ft) every `--record-every` steps of the last run,
starting at t = 0. A model, initial condition or step JSBSim refuses fails the script.
"""

import argparse
import json
import os
import sys
import time

import jsbsim


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--model", required=True, choices=["ball", "cannonball"])
    p.add_argument("--lat-deg", type=float, required=True, help="geodetic latitude")
    p.add_argument("--lon-deg", type=float, required=True)
    p.add_argument("--alt-ft", type=float, required=True)
    for axis in "uvw":
        p.add_argument(f"--{axis}", type=float, required=True, help="Earth-relative velocity, body axes, ft/s")
    for angle in ("psi", "theta", "phi"):
        p.add_argument(f"--{angle}", type=float, required=True, help="3-2-1 Euler angle from NED, deg")
    for rate in "pqr":
        p.add_argument(f"--{rate}", type=float, required=True, help="body rate relative to the Earth, rad/s")
    p.add_argument("--dt", type=float, required=True)
    p.add_argument("--steps", type=int, required=True)
    p.add_argument("--record-every", type=int, required=True)
    p.add_argument("--runs", type=int, default=5)
    a = p.parse_args()

    root = os.path.join(os.path.dirname(os.path.abspath(__file__)), "jsbsim")
    times = []
    loop_times = []
    alt = []
    every = a.record_every
    for _ in range(a.runs):
        fdm = jsbsim.FGFDMExec(root, None)
        fdm.set_debug_level(0)
        if not fdm.load_model(a.model):
            sys.exit(f"JSBSim could not load the model '{a.model}'")
        fdm.set_dt(a.dt)
        fdm["ic/lat-geod-deg"] = a.lat_deg
        fdm["ic/long-gc-deg"] = a.lon_deg
        fdm["ic/h-sl-ft"] = a.alt_ft
        # The velocity in body axes (JSBSim 1.3.3's run_ic() does not keep ic/vnorth-fps,
        # ic/veast-fps and ic/vdown-fps).
        fdm["ic/psi-true-deg"] = a.psi
        fdm["ic/theta-deg"] = a.theta
        fdm["ic/phi-deg"] = a.phi
        fdm["ic/u-fps"] = a.u
        fdm["ic/v-fps"] = a.v
        fdm["ic/w-fps"] = a.w
        fdm["ic/p-rad_sec"] = a.p
        fdm["ic/q-rad_sec"] = a.q
        fdm["ic/r-rad_sec"] = a.r
        if not fdm.run_ic():
            sys.exit("JSBSim refused the initial conditions")
        alt = [fdm["position/h-sl-ft"]]
        start = time.perf_counter()
        for i in range(1, a.steps + 1):
            if not fdm.run():
                sys.exit(f"JSBSim stopped at step {i} (t = {fdm.get_sim_time()} s)")
            if i % every == 0:
                alt.append(fdm["position/h-sl-ft"])
        times.append(time.perf_counter() - start)
        # The same loop without the simulation: what driving JSBSim from Python costs.
        sink = []
        start = time.perf_counter()
        for i in range(1, a.steps + 1):
            if not fdm.get_sim_time() >= 0.0:
                sys.exit("negative time")
            if i % every == 0:
                sink.append(fdm["position/h-sl-ft"])
        loop_times.append(time.perf_counter() - start)
    # The last line of standard output (JSBSim prints its banner before).
    print("\n" + json.dumps({"times": times, "loop_times": loop_times, "steps": a.steps, "alt_ft": alt}))


if __name__ == "__main__":
    main()
