#!/usr/bin/env python3
"""Fit of the UPPGlider's ASSUMED parameters to what the paper's Section 5 run shows.

usage: fit_paper_scenario.py [--build BUILD_DIR] [--quick] [--rudder-arms L,...] [--top N]
                             [--lift-slope CLA]

The paper (Section 5, Figs. 6-8) reports for its open-loop run: roll practically unchanged (we
take |phi| < 10 deg), yaw following the rudder programme, pitch alternating with the 30 s
moving-mass / ballast switching, about 250 m travelled in x after 500 s, and (implicitly) the
vehicle staying in the water. Table 3-4 values are the paper's and are not touched; the fit varies
only values that model/vehicles/uppglider.yaml marks ASSUMED, plus the scenario's moving-mass
amplitude a (tools/scenarios/paper_open_loop.yaml):

  a            moving-mass swing r_p1 = +-a (the paper writes 0.3 m)
  m_w, r_w3    trim lead and its depth below the CB (roll stiffness); m_h = 15 kg - m_bar - m_w,
               hull inertia that of a solid cylinder of m_h (as the file assumes)
  A_r          rudder area (0.01-0.02 m^2): side force K_SF_delta = -1/2 rho A_r C_La per rad per
               V^2 (C_La = 1.48 /rad, Helmbold's lift slope of an aspect-ratio-1 plate, --lift-slope)
  l_r          rudder arm, where that side force acts: K_N_delta = -l_r K_SF_delta. Default 0.57 m:
               Table 2's profile is 1.067 m long with its volume centroid (the CB) 0.521 m behind the
               nose, so the tail ends 0.546 m aft of the CB; a 0.1 m chord rudder hinged there has
               its quarter chord at 0.57 m (--rudder-arms to vary it)
  m_bar        moving mass (0.25 or 0.5 kg): with m_h = 15 kg - m_bar - m_w
  z0           start depth of the run (the paper starts at z = 0; 10 m keeps the climbs off the surface)

Objective (lower is better), from glider-sim's CSV of each candidate:
  ((x_500 - 250 m) / 25 m)^2
  + ((max|phi| - 10 deg) / 1 deg)^2 if max|phi| > 10 deg
  + (yaw change over 410-500 s, rudder 0 / 10 deg)^2 (yaw holds when the rudder is centred)
  + ((10 deg - yaw change) / 5 deg)^2 for each rudder phase whose yaw change (the right way) is
    under 10 deg (the yaw follows the rudder visibly)
  + 10 per violated qualitative law: yaw rises during the +20 deg rudder and falls during -20 deg;
    pitch has the sign of "nose down when heavy" for >= 70 % of the time after the first switch;
    the hull never breaks the surface (CB deeper than a hull radius: stays in the water).
Prints every candidate and the best; writes nothing into the repository (candidates are temporary
files): apply the best by hand to the ASSUMED value lines and say so in the comment.
"""
import argparse
import itertools
import os
import subprocess
import sys
import tempfile

import numpy as np
import yaml

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
VEHICLE = os.path.join(ROOT, "model", "vehicles", "uppglider.yaml")
SCENARIO = os.path.join(ROOT, "tools", "scenarios", "paper_open_loop.yaml")
TOTAL_MASS = 15.0  # kg, paper Table 1


def candidate_files(tmp, a, m_w, r_w3, area, arm, m_bar, z0, lift_slope):
    with open(VEHICLE, encoding="utf-8") as f:
        veh = yaml.safe_load(f)
    veh["moving_mass"]["mass"]["value"] = m_bar
    veh["trim_mass"]["mass"]["value"] = m_w
    veh["trim_mass"]["position"]["value"] = [0.0, 0.0, r_w3]
    m_h = TOTAL_MASS - m_bar - m_w
    veh["hull"]["mass"]["value"] = m_h
    # The file's hull inertia is a solid cylinder of m_h (radius D/2, length l): keep it so.
    r, l = veh["hull"]["diameter"]["value"] / 2.0, veh["hull"]["length"]["value"]
    veh["hull"]["inertia"]["value"] = [m_h * r * r / 2.0, m_h * (3 * r * r + l * l) / 12.0,
                                       m_h * (3 * r * r + l * l) / 12.0]
    rho = veh["nominal_density"]["value"]
    k_sf = -0.5 * rho * area * lift_slope  # delta_r > 0 pushes the tail to port
    veh["hydro"]["K_SF_delta"]["value"] = k_sf
    veh["hydro"]["K_N_delta"]["value"] = -arm * k_sf
    with open(SCENARIO, encoding="utf-8") as f:
        sc = yaml.safe_load(f)
    sc["commands"]["r_p1"]["square"]["high"] = a
    sc["commands"]["r_p1"]["square"]["low"] = -a
    sc["initial_state"]["position"] = [0.0, 0.0, z0]
    vpath, spath = os.path.join(tmp, "vehicle.yaml"), os.path.join(tmp, "scenario.yaml")
    with open(vpath, "w", encoding="utf-8") as f:
        yaml.safe_dump(veh, f)
    with open(spath, "w", encoding="utf-8") as f:
        yaml.safe_dump(sc, f)
    return vpath, spath, veh


def evaluate(sim, tmp, params, lift_slope):
    vpath, spath, veh = candidate_files(tmp, *params, lift_slope)
    out = os.path.join(tmp, "run.csv")
    r = subprocess.run([sim, "run", "--vehicle", vpath, "--scenario", spath, "--out", out],
                       capture_output=True, text=True)
    if r.returncode != 0:
        return None, {"error": (r.stderr or r.stdout).strip().splitlines()[-1]}
    d = np.genfromtxt(out, delimiter=",", names=True)
    t, x, z = d["t"], d["x"], d["z"]
    roll = np.degrees(np.max(np.abs(d["phi"])))
    psi = np.unwrap(d["psi"])
    up = np.interp(210.0, t, psi) - np.interp(60.0, t, psi)
    down = np.interp(410.0, t, psi) - np.interp(220.0, t, psi)
    after = t >= 30.0
    heavy = d["m_b"][after] > 0.0
    nose_down = d["theta"][after] < 0.0
    pitch_ok = np.mean(heavy == nose_down)
    radius = veh["hull"]["diameter"]["value"] / 2.0
    rudder_off = np.interp(500.0, t, psi) - np.interp(410.0, t, psi)
    metrics = {"x_500": x[-1], "y_500": d["y"][-1], "max_roll_deg": roll, "yaw_up_deg": np.degrees(up),
               "yaw_down_deg": np.degrees(down), "yaw_after_deg": np.degrees(rudder_off), "pitch_follows": pitch_ok, "z_min": z.min(),
               "z_max": z.max()}
    j = ((x[-1] - 250.0) / 25.0) ** 2
    if roll > 10.0:
        j += (roll - 10.0) ** 2
    j += (np.degrees(rudder_off) / 10.0) ** 2
    # The yaw should follow visibly: at least 10 deg each way over the 160 s / 190 s rudder phases.
    j += (max(0.0, 10.0 - np.degrees(up)) / 5.0) ** 2 + (max(0.0, 10.0 + np.degrees(down)) / 5.0) ** 2
    j += 10.0 * (up <= 0.0) + 10.0 * (down >= 0.0) + 10.0 * (pitch_ok < 0.7) + 10.0 * (z.min() < radius)
    return j, metrics


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.environ.get("GLIDER_BUILD_DIR", os.path.join(ROOT, "build")))
    ap.add_argument("--quick", action="store_true", help="a 2x2x2x2 grid only")
    ap.add_argument("--rudder-arms", default="0.57",
                    help="comma-separated rudder arms l_r (m): K_N_delta = -l_r K_SF_delta (default 0.57)")
    ap.add_argument("--lift-slope", type=float, default=1.48, help="rudder lift slope C_La, 1/rad (default 1.48)")
    ap.add_argument("--top", type=int, default=10, help="print the N best candidates at the end")
    args = ap.parse_args()
    arms = [float(x) for x in args.rudder_arms.split(",")]
    sim = os.path.join(args.build, "tools", "sim", "glider-sim")
    if not os.access(sim, os.X_OK):
        print(f"fit: {sim} not built", file=sys.stderr)
        return 2
    # Grid order: a, m_w, r_w3, A_r, l_r, m_bar, z0.
    if args.quick:
        grid = itertools.product([0.1, 0.3], [3.0, 6.0], [0.06], [0.01, 0.02], arms, [0.5], [10.0])
    else:
        grid = itertools.product([0.1, 0.15, 0.2, 0.25, 0.3], [3.0, 4.0, 5.0, 6.0], [0.06, 0.07],
                                 [0.01, 0.015, 0.02], arms, [0.25, 0.5], [0.0, 10.0])
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        for params in grid:
            j, m = evaluate(sim, tmp, params, args.lift_slope)
            label = "a=%g m_w=%g r_w3=%g A_r=%g l_r=%g m_bar=%g z0=%g" % params
            if j is None:
                print(f"{label}: failed ({m['error']})")
                continue
            print(f"{label}: J={j:8.2f} " + " ".join(f"{k}={v:.3g}" for k, v in m.items()), flush=True)
            results.append((j, label, m))
    if not results:
        return 1
    results.sort(key=lambda r: r[0])
    print(f"top {min(args.top, len(results))}:")
    for j, label, m in results[:args.top]:
        print(f"  {label}: J={j:.2f} " + " ".join(f"{k}={v:.3g}" for k, v in m.items()))
    j, label, m = results[0]
    print(f"best: {label}: J={j:.2f} " + " ".join(f"{k}={v:.3g}" for k, v in m.items()))
    return 0


if __name__ == "__main__":
    sys.exit(main())
