"""SciPy baseline of aloft's benchmark: the same rigid-body equations as aloft (ECI state
with a quaternion, WGS-84 rotating Earth, J2 gravitation, U.S. 1976 density, drag on the
air-relative velocity), written the way Python flight-dynamics codes are, in NumPy, and
integrated with `scipy.integrate.solve_ivp` (RK45, the same Dormand-Prince 5(4) pair as
aloft's DOPRI5, run with the same tolerances, maximum and first step) from the initial state
aloft starts the workload from, with outputs at its output step (0.1 s). The solve_ivp call is
what is timed; a run that does not reach the end fails the script.

Prints one JSON object: the run times (s), the right-hand-side evaluations per run, and the
geodetic altitude (ft) at the output times of the last run.
"""

import argparse
import json
import math
import sys
import time

import numpy as np
from scipy.integrate import solve_ivp

FT = 0.3048
A = 6378137.0
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)
B = A * (1.0 - F)
OMEGA = 7.292115e-5
GM = 3.986004418e14
J2 = 1.08262982e-3
SLUG = 14.593902937206362
# U.S. Standard Atmosphere 1976 to 47 km: base geopotential height (m), T (K), lapse (K/m), P (Pa).
LAYERS = [(0.0, 288.15, -0.0065, 101325.0), (11000.0, 216.65, 0.0, 22632.06397346293),
          (20000.0, 216.65, 0.001, 5474.88866967778), (32000.0, 228.65, 0.0028, 868.0186847552274)]
R0 = 6356766.0
GMR = 9.80665 * 28.9644 / 8314.32
R_AIR = 8314.32 / 28.9644


def density(z):
    h = R0 * z / (R0 + z)
    hb, tb, lapse, pb = LAYERS[0]
    for layer in LAYERS:
        if h >= layer[0]:
            hb, tb, lapse, pb = layer
    if lapse == 0.0:
        t = tb
        p = pb * math.exp(-GMR * (h - hb) / tb)
    else:
        t = tb + lapse * (h - hb)
        p = pb * (tb / t) ** (GMR / lapse)
    return p / (R_AIR * t)


def height(x, y, z):
    """Geodetic height by two Bowring iterations."""
    rho = math.hypot(x, y)
    ep2 = E2 / (1.0 - E2)
    beta = math.atan2(A * z, B * rho)
    for _ in range(2):
        phi = math.atan2(z + ep2 * B * math.sin(beta) ** 3, rho - E2 * A * math.cos(beta) ** 3)
        beta = math.atan2(B * math.sin(phi), A * math.cos(phi))
    s = math.sin(phi)
    return rho * math.cos(phi) + z * s - A * math.sqrt(1.0 - E2 * s * s)


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--cd", type=float, required=True)
    p.add_argument("--state", required=True,
                   help="the initial state as aloft keeps it, 13 numbers, SI: ECI position, ECI velocity, "
                        "the quaternion ECI-from-body (w, x, y, z), the body rate relative to inertial space")
    p.add_argument("--duration", type=float, required=True)
    p.add_argument("--output-step", type=float, required=True)
    p.add_argument("--rtol", type=float, default=1e-12)
    p.add_argument("--atol", type=float, default=1e-12)
    p.add_argument("--max-step", type=float, default=np.inf)
    p.add_argument("--first-step", type=float, default=None)
    p.add_argument("--runs", type=int, default=5)
    a = p.parse_args()

    mass = 1.0 * SLUG
    area = 0.1963495 * FT * FT
    inertia = np.diag([3.6, 3.6, 3.6]) * SLUG * FT * FT
    inertia_inv = np.linalg.inv(inertia)
    omega = np.array([0.0, 0.0, OMEGA])

    def rhs(t, s):
        r = s[0:3]
        v = s[3:6]
        q = s[6:10] / np.linalg.norm(s[6:10])
        w = s[10:13]
        r2 = r @ r
        rn = math.sqrt(r2)
        k = 1.5 * J2 * A * A / r2
        z2 = r[2] * r[2] / r2
        g0 = -GM / (r2 * rn)
        g = np.array([r[0] * g0 * (1 + k * (1 - 5 * z2)), r[1] * g0 * (1 + k * (1 - 5 * z2)),
                      r[2] * g0 * (1 + k * (3 - 5 * z2))])
        acc = g
        if a.cd != 0.0:
            c, sn = math.cos(OMEGA * t), math.sin(OMEGA * t)
            x_e, y_e = c * r[0] + sn * r[1], -sn * r[0] + c * r[1]
            v_air = v - np.cross(omega, r)
            speed = math.sqrt(v_air @ v_air)
            if speed > 0.0:
                qbar = 0.5 * density(height(x_e, y_e, r[2])) * speed * speed
                acc = acc - v_air / speed * (qbar * area * a.cd / mass)
        qw, qx, qy, qz = q
        qdot = 0.5 * np.array([-qx * w[0] - qy * w[1] - qz * w[2], qw * w[0] + qy * w[2] - qz * w[1],
                               qw * w[1] + qz * w[0] - qx * w[2], qw * w[2] + qx * w[1] - qy * w[0]])
        wdot = inertia_inv @ (-np.cross(w, inertia @ w))
        return np.concatenate([v, acc, qdot, wdot])

    s0 = np.array([float(v) for v in a.state.split(",")])
    if s0.shape != (13,):
        sys.exit(f"--state: 13 numbers expected, got {s0.shape[0]}")
    samples = int(round(a.duration / a.output_step)) + 1
    # k × step rounds past the duration at the end (300 × 0.1 = 30.000000000000004).
    t_eval = np.minimum(np.round(np.arange(samples) * a.output_step, 10), a.duration)
    times = []
    for _ in range(a.runs):
        start = time.perf_counter()
        sol = solve_ivp(rhs, (0.0, a.duration), s0, method="RK45", t_eval=t_eval, rtol=a.rtol, atol=a.atol,
                        max_step=a.max_step, first_step=a.first_step)
        times.append(time.perf_counter() - start)
        if not sol.success:
            sys.exit(f"solve_ivp failed at t = {sol.t[-1] if len(sol.t) else 0.0} s: {sol.message}")
    alt = []
    for t, col in zip(sol.t, sol.y.T):
        c, sn = math.cos(OMEGA * t), math.sin(OMEGA * t)
        x, y = c * col[0] + sn * col[1], -sn * col[0] + c * col[1]
        alt.append(height(x, y, col[2]) / FT)
    print(json.dumps({"times": times, "rhs_evals": int(sol.nfev), "steps": int(sol.nfev // 6), "alt_ft": alt}))


if __name__ == "__main__":
    main()
