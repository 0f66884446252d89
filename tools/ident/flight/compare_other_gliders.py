#!/usr/bin/env python3
"""glider-ident flight against gliderflight on the Seaglider SG542 and SeaExplorer SEA035 logs of
../shared/data/real-glider/: the same split in time (at a surfacing), the same inputs and the same
masks for every model, w only (neither glider carries a DVL), with a bootstrap over half-yos.

Our binary runs first (it splits the log, computes the measured w and writes the masks); then
gliderflight's SteadyStateCalibrate is calibrated for Cd0 and Vg on exactly our fit samples, with
the same time, pressure, pitch, buoyancy engine, density and measured depth rate, and (with
--gf-dynamic) its DynamicGliderModel is run with those values. gliderflight's models are the same
vertical-plane force balance as ours with Slocum geometry defaults; both sides get the same
geometry (S = 0.1 m^2, AR = 7, sweep 43 deg, a_h = 3.8), so the C_D0 of both is a drag coefficient
on the Slocum's reference area, not the glider's own.

    GLIDER_BUILD_DIR=build .venv/bin/python tools/ident/flight/compare_other_gliders.py --log sg542 --markdown
"""
import argparse
import os
import pathlib
import shlex
import subprocess
import sys
import tempfile
import time

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from bootstrap_compare import compare, half_yos  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[3]
DEFAULT_DATA = ROOT.parent / "shared" / "data" / "real-glider"
G = 9.81

# What each log gives (../shared/data/real-glider/README.md): the file, our options, and how to
# hand the same inputs to gliderflight (pressure in bar, buoyancy engine in cc, density).
LOGS = {
    "sg542": dict(
        file="seaglider_sg542_2016_dives304-317.csv",
        # pressure_pa, pitch_rad (> 0 nose up), vbd_cc (> 0 buoyant), density_insitu_kgm3 (QC'd CTD);
        # mass: sg_cal_mass; the fit starts below 20 m (the VBD and pitch manoeuvres of the surface).
        ours=["--col-pitch", "pitch_rad", "--col-ballast", "vbd_cc", "--col-speed", "", "--mass", "53.125",
              "--fit-min-depth", "20", "--split-at", "surfacing"],
        mass=53.125, ballast="vbd_cc", density="density_insitu_kgm3"),
    "sea035": dict(
        file="seaexplorer_sea035_m10_2019-06.csv",
        # depth_m only (no pressure), pitch_rad, ballast_cc (> 0 buoyant); no CTD in the .sub files:
        # a constant density. Mass: 59 kg, an assumption (not in the files; only rho V_g - m is
        # seen by w, the mass sets the inertia). Afloat it reads 1-1.5 m (nav_state 116): surface
        # below 2 m. Its surfacing manoeuvre (nav_state 115: +500 cc, pitched 55 deg nose down while
        # rising, above 10 m) is no glide: fitted and scored deeper than 10 m.
        ours=["--col-depth", "depth_m", "--col-pitch", "pitch_rad", "--col-ballast", "ballast_cc",
              "--col-density", "", "--col-speed", "", "--rho0", "1025", "--mass", "59", "--split-at", "surfacing",
              "--surface-depth", "2", "--fit-min-depth", "10", "--eval-min-depth", "10"],
        mass=59.0, ballast="ballast_cc", density=None, rho0=1025.0),
}


def binary(build_dir):
    b = pathlib.Path(build_dir) / "tools" / "ident" / "glider-ident"
    if not b.exists():
        sys.exit(f"compare_other_gliders: {b} not found (build glider-ident, or give --build-dir)")
    return b


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--log", choices=sorted(LOGS), required=True)
    ap.add_argument("--build-dir", default=os.environ.get("GLIDER_BUILD_DIR", str(ROOT / "build")))
    ap.add_argument("--data-dir", default=str(DEFAULT_DATA))
    ap.add_argument("--fit-fraction", type=float, default=0.5)
    ap.add_argument("--extra", default="", help="more options for our run (space separated)")
    ap.add_argument("--gf-dynamic", action="store_true", help="also run gliderflight's DynamicGliderModel")
    ap.add_argument("--boot", type=int, default=5000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--save-predictions", help="keep our per-sample CSV here")
    ap.add_argument("--save-npz", help="save every row's per-sample w with the masks here")
    ap.add_argument("--max-gap", type=float, default=120.0,
                    help="s: a gap longer than this starts a new half-yo (the bootstrap unit); the logs sample "
                         "every 5-40 s, so a shorter one would cut a dive into correlated pieces")
    a = ap.parse_args()
    import gliderflight

    spec = LOGS[a.log]
    path = pathlib.Path(a.data_dir) / spec["file"]
    exe = binary(a.build_dir)
    with tempfile.TemporaryDirectory() as tmp:
        pred = pathlib.Path(a.save_predictions or (pathlib.Path(tmp) / "pred.csv"))
        cmd = [str(exe), "flight", "--csv", str(path), "--fit-fraction", str(a.fit_fraction),
               "--predictions", str(pred)] + spec["ours"] + a.extra.split()
        t0 = time.time()
        r = subprocess.run(cmd, capture_output=True, text=True)
        ours_dt = time.time() - t0
        if r.returncode != 0:
            sys.exit(f"compare_other_gliders: our run failed ({r.returncode}):\n{r.stderr}{r.stdout}")
        d = np.genfromtxt(pred, delimiter=",", names=True)
    raw = np.genfromtxt(path, delimiter=",", names=True)
    idx = np.searchsorted(raw["time_s"], d["time_s"] - 1e-3)
    if not np.allclose(raw["time_s"][np.minimum(idx, raw.size - 1)], d["time_s"], atol=2e-3):
        sys.exit("compare_other_gliders: our predictions are not on the log's time base")
    t = raw["time_s"][idx]
    if spec["density"]:
        rho = raw[spec["density"]][idx]
        P_bar = raw["pressure_pa"][idx] / 1e5
    else:
        rho = np.full(t.size, spec["rho0"])
        P_bar = raw["depth_m"][idx] * spec["rho0"] * G / 1e5  # as our --col-depth does
    pitch = raw["pitch_rad"][idx]
    vb = raw[spec["ballast"]][idx]
    w_meas = d["w_meas_mps"]
    fit = d["fit"] == 1
    val = d["validation"] == 1
    dhdt = np.where(np.isfinite(w_meas), w_meas, 0.0)

    rows = [("glider-ident flight, dynamic (default)", d["w_model_mps"], ours_dt)]
    t0 = time.time()
    gm = gliderflight.SteadyStateCalibrate(rho0=float(np.mean(rho)))
    gm.define(ah=3.8, mg=spec["mass"], Cd0=0.15, Vg=spec["mass"] / float(np.mean(rho)))
    gm.set_input_data(time=t, pressure=P_bar, pitch=pitch, buoyancy_change=vb, density=rho, dhdt=dhdt)
    gm.set_mask(~fit)  # gliderflight masks out what is True
    res = gm.calibrate("Cd0", "Vg")
    gm.solve(gm.input_data)
    rows.append((f"gliderflight SteadyStateCalibrate (Cd0 = {res['Cd0']:.4f}, Vg = {res['Vg']:.6f})",
                 np.asarray(gm.wg), time.time() - t0))
    if a.gf_dynamic:
        t0 = time.time()
        dm = gliderflight.DynamicGliderModel(rho0=float(np.mean(rho)), k1=0.2, k2=0.92, dt=1.0, max_CPUs=1)
        dm.copy_settings(gm)
        dm.solve(dict(time=t, pressure=P_bar, pitch=pitch, buoyancy_change=vb, density=rho, dhdt=dhdt))
        rows.append(("gliderflight DynamicGliderModel, steady-calibrated values", np.asarray(dm.wg),
                     time.time() - t0))
    noskill = np.where(pitch > 0, np.nanmean(w_meas[fit & (pitch > 0)]), np.nanmean(w_meas[fit & (pitch <= 0)]))
    rows.append(("no-skill: mean dive/climb rate of the fit part", noskill, 0.0))

    if a.save_npz:
        arrays = dict(time_s=t, depth_m=d["depth_m"], pitch_rad=pitch, w_meas=w_meas, fit=fit, validation=val,
                      names=np.array([r[0] for r in rows]))
        for k, (_, wm, _) in enumerate(rows):
            arrays[f"w_{k}"] = np.asarray(wm)
        np.savez(a.save_npz, **arrays)
    lab = half_yos(val, pitch, t, max_gap_s=a.max_gap)
    n_units = lab.max() + 1
    dives = np.array([u for u in range(n_units) if pitch[lab == u][0] < 0])
    climbs = np.array([u for u in range(n_units) if pitch[lab == u][0] >= 0])
    print(f"log {spec['file']}: {t.size} samples; fit on {fit.sum()} samples (the last at t = {t[fit].max():.0f}), "
          f"validation {val.sum()} samples ({len(dives)} dive and {len(climbs)} climb half-yos)")
    shown = ["glider-ident"] + [f"../shared/data/real-glider/{spec['file']}" if c == str(path) else c
                                for c in cmd[1:] if c not in ("--predictions", str(pred))]
    print("our command: " + " ".join(shlex.quote(c) for c in shown))
    print(r.stdout)
    rng = np.random.default_rng(a.seed)
    ea = np.where(val, rows[0][1] - w_meas, np.nan)
    if a.markdown:
        print("| model | w val RMS | dives | climbs | ours - this, dives and climbs [95 % CI] | dives | climbs "
              "| run time (s) |")
        print("|---|---|---|---|---|---|---|---|")
    for name, wm, dt in rows:
        eb = np.where(val, wm - w_meas, np.nan)
        cells = []
        for sel in (None, dives, climbs):
            m = val if sel is None else val & np.isin(lab, sel)
            cells.append(np.sqrt(np.nanmean(eb[m] ** 2)) * 100)
        diffs = []
        if name != rows[0][0]:
            for units in ([dives, climbs], [dives], [climbs]):
                c = compare(ea, eb, lab, units, rng, a.boot)
                diffs.append(f"{c['d']*100:+.3f} [{c['lo']*100:+.3f}, {c['hi']*100:+.3f}]")
        else:
            diffs = ["-", "-", "-"]
        if a.markdown:
            print(f"| {name} | {cells[0]:.3f} | {cells[1]:.3f} | {cells[2]:.3f} | {diffs[0]} | {diffs[1]} | "
                  f"{diffs[2]} | {dt:.1f} |")
        else:
            print(f"{name:<60} w {cells[0]:.3f} (dives {cells[1]:.3f}, climbs {cells[2]:.3f}) cm/s  "
                  f"ours - this: {' / '.join(diffs)}  {dt:.1f} s")


if __name__ == "__main__":
    main()
