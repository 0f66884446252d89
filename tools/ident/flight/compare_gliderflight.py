#!/usr/bin/env python3
"""Side-by-side validation of `glider-ident flight` against the PyPI package gliderflight
(Merckelbach et al. 2019) on the same log, the same fit/validation split and the same inputs.

Our binary is run first (it chooses the split, computes the measured vertical velocity w from
the pressure record and writes per-sample predictions with the fit and validation masks). Then
gliderflight's SteadyStateCalibrate is calibrated for Cd0 and Vg on exactly those fit samples with
the same time, pressure, pitch, ballast, density and measured depth rate; its DynamicGliderModel is
run with those calibrated values, and optionally (--gf-dynamic-calibrate, about 10 min) its
DynamicCalibrate is calibrated too. Every model is scored with the same masks.

    GLIDER_BUILD_DIR=build .venv/bin/python tools/ident/flight/compare_gliderflight.py \
        --write-doc docs/flight_model_comparison.md
"""
import argparse
import io
import os
import pathlib
import subprocess
import sys
import tempfile
import time

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[3]
DEFAULT_DATA = ROOT.parent / "shared" / "data" / "real-glider"
CTD = "slocum_comet_2016-06-23_ctd_flight.csv"


def binary(build_dir):
    b = pathlib.Path(build_dir) / "tools" / "ident" / "glider-ident"
    if not b.exists():
        sys.exit(f"compare_gliderflight: {b} not found (build glider-ident, or give --build-dir)")
    return b


def run_ours(exe, ctd, extra):
    with tempfile.TemporaryDirectory() as tmp:
        pred = pathlib.Path(tmp) / "pred.csv"
        frag = pathlib.Path(tmp) / "frag.yaml"
        cmd = [str(exe), "flight", "--ctd", str(ctd), "--predictions", str(pred), "--out", str(frag)] + extra
        t0 = time.time()
        out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
        dt = time.time() - t0
        d = np.genfromtxt(pred, delimiter=",", names=True)
        return d, out, frag.read_text(), dt, cmd


def stats(model, meas, mask):
    e = (model - meas)[mask]
    e = e[np.isfinite(e)]
    if e.size == 0:
        return (np.nan, np.nan, 0)
    return (np.sqrt(np.mean(e ** 2)), np.mean(e), e.size)


def parse_params(text):
    out = {}
    for line in text.splitlines():
        parts = line.split()
        if len(parts) >= 3 and parts[0] in ("C_D0", "V_g", "epsilon", "a_h"):
            try:
                out[parts[0]] = (float(parts[1]), parts[2])
            except ValueError:
                pass
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build-dir", default=os.environ.get("GLIDER_BUILD_DIR", str(ROOT / "build")))
    ap.add_argument("--data-dir", default=str(DEFAULT_DATA))
    ap.add_argument("--fit-fraction", type=float, default=0.5)
    ap.add_argument("--mass", type=float, default=70.0)
    ap.add_argument("--gf-dynamic-calibrate", action="store_true",
                    help="also calibrate gliderflight's DynamicCalibrate (slow: ~10 min)")
    ap.add_argument("--quick", action="store_true", help="skip gliderflight's DynamicGliderModel run (~20 s)")
    ap.add_argument("--write-doc", help="write the Markdown table here")
    ap.add_argument("--save-npz", help="save every row's per-sample w and U with the masks here (for "
                                       "tools/ident/flight/bootstrap_compare.py)")
    a = ap.parse_args()

    import gliderflight  # the venv's PyPI package

    exe = binary(a.build_dir)
    ctd = pathlib.Path(a.data_dir) / CTD
    common = ["--fit-fraction", str(a.fit_fraction), "--mass", str(a.mass)]
    ours, ours_out, ours_frag, ours_dt, ours_cmd = run_ours(exe, ctd, common)
    steady_flags = ["--model", "steady", "--fit", "C_D0,V_g", "--huber", "0", "--raw-w", "--delay-search", "0"]
    steady, steady_out, _, steady_dt, _ = run_ours(exe, ctd, common + steady_flags)

    raw = np.genfromtxt(ctd, delimiter=",", names=True)
    # Our predictions are on the cleaned series: match the raw rows by time.
    idx = np.searchsorted(raw["time_s"], ours["time_s"] - 1e-3)
    assert np.allclose(raw["time_s"][idx], ours["time_s"], atol=2e-3), "time bases differ"
    t = raw["time_s"][idx]
    P_bar = raw["pressure_pa"][idx] / 1e5
    pitch = raw["pitch_corrected_rad"][idx]
    vb = raw["ballast_interp_cc"][idx]
    rho = raw["density_insitu_kgm3"][idx]
    w_meas = ours["w_meas_mps"]
    U_meas = ours["U_meas_mps"]
    fit = ours["fit"] == 1
    val = ours["validation"] == 1
    dhdt = np.where(np.isfinite(w_meas), w_meas, 0.0)

    rows = []
    rows.append(("glider-ident flight, dynamic (default)", ours["w_model_mps"], ours["U_model_mps"],
                 ours_dt, parse_params(ours_out)))
    rows.append(("glider-ident flight --model steady, gliderflight's recipe", steady["w_model_mps"], steady["U_model_mps"],
                 steady_dt, parse_params(steady_out)))

    t0 = time.time()
    gm = gliderflight.SteadyStateCalibrate(rho0=float(np.mean(rho)))
    gm.define(ah=3.8, mg=a.mass, Cd0=0.15, Vg=a.mass / float(np.mean(rho)))
    gm.set_input_data(time=t, pressure=P_bar, pitch=pitch, buoyancy_change=vb, density=rho, dhdt=dhdt)
    gm.set_mask(~fit)  # gliderflight masks out what is True
    res = gm.calibrate("Cd0", "Vg")
    gm.solve(gm.input_data)
    gf_dt = time.time() - t0
    rows.append(("gliderflight SteadyStateCalibrate (Cd0, Vg)", np.asarray(gm.wg), np.asarray(gm.U), gf_dt,
                 {"C_D0": (res["Cd0"], ""), "V_g": (res["Vg"], "")}))

    if a.quick:
        a.gf_dynamic_calibrate = False
    t0 = time.time()
    dm = None if a.quick else gliderflight.DynamicGliderModel(rho0=float(np.mean(rho)), k1=0.2, k2=0.92, dt=1.0, max_CPUs=1)
    if dm is not None:
        dm.copy_settings(gm)
        dm.solve(dict(time=t, pressure=P_bar, pitch=pitch, buoyancy_change=vb, density=rho, dhdt=dhdt))
        rows.append(("gliderflight DynamicGliderModel, steady-calibrated values", np.asarray(dm.wg),
                     np.asarray(dm.U), time.time() - t0, {"C_D0": (res["Cd0"], ""), "V_g": (res["Vg"], "")}))

    if a.gf_dynamic_calibrate:
        t0 = time.time()
        dc = gliderflight.DynamicCalibrate(rho0=float(np.mean(rho)), k1=0.2, k2=0.92, dt=1.0, max_CPUs=1)
        dc.define(ah=3.8, mg=a.mass, Cd0=0.15, Vg=a.mass / float(np.mean(rho)))
        dc.set_input_data(time=t, pressure=P_bar, pitch=pitch, buoyancy_change=vb, density=rho, dhdt=dhdt)
        dc.set_mask(~fit)
        rd = dc.calibrate("Cd0", "Vg")
        dc.solve(dc.input_data)
        rows.append(("gliderflight DynamicCalibrate (Cd0, Vg)", np.asarray(dc.wg), np.asarray(dc.U),
                     time.time() - t0, {"C_D0": (rd["Cd0"], ""), "V_g": (rd["Vg"], "")}))

    noskill_up = np.nanmean(w_meas[fit & (pitch > 0)])
    noskill_dn = np.nanmean(w_meas[fit & (pitch <= 0)])
    noskill = np.where(pitch > 0, noskill_up, noskill_dn)

    if a.save_npz:
        arrays = dict(time_s=t, depth_m=ours["depth_m"], pitch_rad=pitch, w_meas=w_meas, U_meas=U_meas,
                      fit=fit, validation=val, names=np.array([r[0] for r in rows]))
        for k, (name, wm, Um, dt, par) in enumerate(rows):
            arrays[f"w_{k}"] = np.asarray(wm)
            arrays[f"U_{k}"] = np.asarray(Um)
        np.savez(a.save_npz, **arrays)
        print(f"saved {a.save_npz}")

    import re
    m = re.search(r"fit on t < ([0-9.]+)", ours_out)
    split = float(m.group(1)) if m else np.nan
    buf = io.StringIO()
    buf.write(f"Log: `{CTD}` ({len(t)} samples at 1 Hz). Fit on t < {split:.0f} "
              f"({fit.sum()} samples, first {a.fit_fraction:g} of the log moved to the next surfacing), "
              f"validation on the rest ({val.sum()} samples deeper than 3 m; "
              f"{int(np.sum(val & np.isfinite(U_meas)))} with DVL speed).\n")
    buf.write("Errors are model - measured, in cm/s. w: vertical velocity against -dP/dt/(rho g) "
              "(centred over +-4 s); U: speed through water against the DVL (dives only).\n\n")
    buf.write("| model | C_D0 | V_g (m^3) | w fit RMS | w val RMS | w val bias | U val RMS | U val bias | run time (s) |\n")
    buf.write("|---|---|---|---|---|---|---|---|---|\n")
    for name, wm, Um, dt, par in rows:
        wf = stats(wm, w_meas, fit)
        wv = stats(wm, w_meas, val)
        uv = stats(Um, U_meas, val)
        cd = par.get("C_D0", (np.nan, ""))[0]
        vg = par.get("V_g", (np.nan, ""))[0]
        buf.write(f"| {name} | {cd:.4f} | {vg:.6f} | {wf[0]*100:.2f} | {wv[0]*100:.2f} | {wv[1]*100:+.2f} | "
                  f"{uv[0]*100:.2f} | {uv[1]*100:+.2f} | {dt:.1f} |\n")
    nv = stats(noskill, w_meas, val)
    buf.write(f"| no-skill: mean dive/climb rate of the fit part | - | - | - | {nv[0]*100:.2f} | "
              f"{nv[1]*100:+.2f} | - | - | - |\n")
    wr = np.sqrt(np.nanmean(w_meas[val] ** 2))
    buf.write(f"\nRMS of measured w itself on the validation part: {wr*100:.2f} cm/s.\n")
    table = buf.getvalue()
    print(table)
    print("glider-ident flight output (default run):\n" + ours_out)

    if a.write_doc:
        cmdline = ("GLIDER_BUILD_DIR=<build> .venv/bin/python tools/ident/flight/compare_gliderflight.py "
                   f"--fit-fraction {a.fit_fraction:g}" + (" --gf-dynamic-calibrate" if a.gf_dynamic_calibrate else "")
                   + " --write-doc docs/flight_model_comparison.md")
        doc = ("# Flight-model identification: glider-ident flight vs gliderflight\n\n"
               "Written by `tools/ident/flight/compare_gliderflight.py`; remake it with\n\n"
               f"```\n{cmdline}\n```\n\n"
               f"Our command (the default run of the table):\n\n```\nglider-ident {' '.join(ours_cmd[1:3])} "
               f"../shared/data/real-glider/{CTD} {' '.join(common)}\n```\n\n"
               f"gliderflight {gliderflight.__version__ if hasattr(gliderflight, '__version__') else ''} "
               "gets the same time base, pressure, tilt-corrected pitch, ballast, in-situ density, the same "
               "measured depth rate (`dhdt`) and the same fit mask; it calibrates Cd0 and Vg with its "
               "defaults (ah = 3.8, Cd1 from AR = 7, sweep 43 deg, e = 0.8, Cd1_hull = 9.7, epsilon = 5e-10), "
               f"mass {a.mass:g} kg, as ours.\n\n"
               "Rows: our default (dynamic model, C_D0, V_g and epsilon fitted, Huber loss, measurement "
               "operator, input delay searched over +-4 s); our steady model with gliderflight's recipe "
               f"(`{' '.join(steady_flags)}`: the same physics fitted the same way, a check of the "
               "implementation); gliderflight's steady calibration; its dynamic model run with those "
               "steady-calibrated values; its dynamic calibration (if run). Run times are wall-clock on a "
               "shared 2-core machine.\n\n" + table +
               "\nSee docs/flight_model.md for the model, the method and what the numbers mean.\n")
        pathlib.Path(a.write_doc).write_text(doc)
        print(f"wrote {a.write_doc}")


if __name__ == "__main__":
    main()
