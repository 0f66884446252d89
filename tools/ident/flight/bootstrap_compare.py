#!/usr/bin/env python3
"""Margin of glider-ident flight over gliderflight on held-back dives, with a bootstrap confidence
interval over dives.

Reads the per-sample predictions that `compare_gliderflight.py --save-npz FILE` saved (every model
on the same time base, with the same fit and validation masks) and, optionally, more of our runs
(`--ours NAME=predictions.csv`, from `glider-ident flight ... --predictions`). Every model is scored
on the same samples: the validation part, in an optional depth window, U only on DVL samples that
pass the quality rule. The resampling unit is the half-yo (a dive or a climb of the validation
part): dives and climbs are resampled separately (stratified), and the statistic is the difference
of the pooled RMS errors, ours - theirs (negative: ours better). 95 % percentile intervals.

    .venv/bin/python tools/ident/flight/bootstrap_compare.py --npz comet.npz \
        --ours "dynamic + alpha_T=pred.csv" --theirs "gliderflight DynamicCalibrate (Cd0, Vg)"
"""
import argparse
import sys

import numpy as np


def half_yos(mask, pitch, time_s, max_gap_s=30.0):
    """Label each masked sample with its half-yo (a run of one pitch sign); -1 elsewhere."""
    lab = np.full(mask.size, -1)
    k = -1
    prev = None
    for i in np.flatnonzero(mask):
        sign = pitch[i] < 0
        if prev is None or sign != (pitch[prev] < 0) or time_s[i] - time_s[prev] > max_gap_s:
            k += 1
        lab[i] = k
        prev = i
    return lab


def spikes(t, U, window_s, max_dev):
    """True where a logged speed is further than max_dev from the median of the logged speeds within
    +-window_s (all samples, as glider-ident flight's --dvl-median-window rule)."""
    out = np.zeros(U.size, bool)
    lo = np.searchsorted(t, t - window_s, side="left")
    hi = np.searchsorted(t, t + window_s, side="right")
    for i in np.flatnonzero(np.isfinite(U)):
        win = U[lo[i]:hi[i]]
        win = np.sort(win[np.isfinite(win)])
        out[i] = abs(U[i] - win[win.size // 2]) > max_dev
    return out


def sums(err, lab, n_units):
    ok = np.isfinite(err) & (lab >= 0)
    s2 = np.bincount(lab[ok], weights=err[ok] ** 2, minlength=n_units)
    n = np.bincount(lab[ok], minlength=n_units).astype(float)
    return s2, n


def rms_of(s2, n, idx):
    tot = n[idx].sum()
    return np.sqrt(s2[idx].sum() / tot) if tot > 0 else np.nan


def compare(err_a, err_b, lab, units, rng, n_boot):
    """RMS of a, of b, the difference and its bootstrap CI over `units` (a list of unit-id arrays
    resampled separately)."""
    n_units = max(int(lab.max()) + 1, max((int(u.max()) + 1 for u in units if u.size), default=0))
    sa, na = sums(err_a, lab, n_units)
    sb, nb = sums(err_b, lab, n_units)
    units = [u[(na[u] > 0) & (nb[u] > 0)] for u in units]
    units = [u for u in units if u.size > 0]
    if not units:
        return None
    allu = np.concatenate(units)
    ra, rb = rms_of(sa, na, allu), rms_of(sb, nb, allu)
    diffs = np.empty(n_boot)
    for k in range(n_boot):
        pick = np.concatenate([rng.choice(u, size=u.size, replace=True) for u in units])
        diffs[k] = rms_of(sa, na, pick) - rms_of(sb, nb, pick)
    lo, hi = np.percentile(diffs, [2.5, 97.5])
    better = np.mean(diffs < 0)
    return dict(a=ra, b=rb, d=ra - rb, lo=lo, hi=hi, units=int(allu.size), n=int(na[allu].sum()), p_better=better)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--npz", required=True, help="compare_gliderflight.py --save-npz output")
    ap.add_argument("--ours", action="append", default=[],
                    help="NAME=CSV: one of our --predictions files (same log) to compare (repeatable); "
                         "default: the npz's first row")
    ap.add_argument("--theirs", default="gliderflight DynamicCalibrate (Cd0, Vg)", help="the npz row compared with")
    ap.add_argument("--min-depth", type=float, default=3.0)
    ap.add_argument("--max-depth", type=float, default=np.inf)
    ap.add_argument("--dvl-min-speed", type=float, default=0.0)
    ap.add_argument("--dvl-max-speed", type=float, default=np.inf)
    ap.add_argument("--dvl-median-window", type=float, default=0.0,
                    help="s: with --dvl-max-median-dev, drop a DVL speed further than that from the median of the "
                         "logged speeds within +-this (glider-ident flight's rule of the same name)")
    ap.add_argument("--dvl-max-median-dev", type=float, default=np.inf, help="m/s (see --dvl-median-window)")
    ap.add_argument("--boot", type=int, default=5000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--markdown", action="store_true", help="print a Markdown table")
    a = ap.parse_args()

    z = np.load(a.npz, allow_pickle=False)
    names = [str(x) for x in z["names"]]
    if a.theirs not in names:
        sys.exit(f"bootstrap_compare: no row '{a.theirs}' in {a.npz} (have: {names})")
    tb = names.index(a.theirs)
    t, depth, pitch = z["time_s"], z["depth_m"], z["pitch_rad"]
    w_meas, U_meas = z["w_meas"], z["U_meas"]
    val = z["validation"].astype(bool) & (depth >= a.min_depth) & (depth <= a.max_depth)
    dvl = val & np.isfinite(U_meas) & (U_meas >= a.dvl_min_speed) & (U_meas <= a.dvl_max_speed)
    if a.dvl_median_window > 0 and np.isfinite(a.dvl_max_median_dev):
        dvl &= ~spikes(t, U_meas, a.dvl_median_window, a.dvl_max_median_dev)
    lab = half_yos(val, pitch, t)
    n_units = lab.max() + 1
    dive_units = np.array([u for u in range(n_units) if pitch[lab == u][0] < 0])
    climb_units = np.array([u for u in range(n_units) if pitch[lab == u][0] >= 0])
    lab_u = np.where(dvl, lab, -1)

    ours = []
    if not a.ours:
        ours.append((names[0], z["w_0"], z["U_0"]))
    for spec in a.ours:
        name, _, path = spec.partition("=")
        d = np.genfromtxt(path, delimiter=",", names=True)
        if d["time_s"].size != t.size or not np.allclose(d["time_s"], t, atol=2e-3):
            sys.exit(f"bootstrap_compare: {path} is not on the npz's time base")
        ours.append((name, d["w_model_mps"], d["U_model_mps"]))

    rng = np.random.default_rng(a.seed)
    wb, Ub = z[f"w_{tb}"], z[f"U_{tb}"]
    rows = []
    for name, wa, Ua in ours:
        ea, eb = np.where(val, wa - w_meas, np.nan), np.where(val, wb - w_meas, np.nan)
        ua, ub = np.where(dvl, Ua - U_meas, np.nan), np.where(dvl, Ub - U_meas, np.nan)
        for metric, e1, e2, l, units in [
            ("w, dives and climbs", ea, eb, lab, [dive_units, climb_units]),
            ("w, dives", ea, eb, lab, [dive_units]),
            ("w, climbs", ea, eb, lab, [climb_units]),
            ("U vs DVL, dives", ua, ub, lab_u, [dive_units]),
            ("U vs DVL, climbs", ua, ub, lab_u, [climb_units]),
        ]:
            r = compare(e1, e2, l, units, rng, a.boot)
            rows.append((name, metric, r))

    print(f"scored: validation part, depth {a.min_depth:g} .. {a.max_depth:g} m; DVL speed "
          f"{a.dvl_min_speed:g} .. {a.dvl_max_speed:g} m/s"
          + (f", within {a.dvl_max_median_dev:g} m/s of the +-{a.dvl_median_window:g} s median"
             if a.dvl_median_window > 0 and np.isfinite(a.dvl_max_median_dev) else "")
          + f" ({int(dvl.sum())} DVL samples); {len(dive_units)} dives, {len(climb_units)} climbs; "
          f"theirs = {a.theirs}; {a.boot} resamples of half-yos (dives and climbs apart), seed {a.seed}")
    if a.markdown:
        print("\n| ours | metric | half-yos | n | ours RMS | theirs RMS | ours - theirs | 95 % CI | CI excludes 0 |")
        print("|---|---|---|---|---|---|---|---|---|")
    for name, metric, r in rows:
        if r is None:
            line = (f"| {name} | {metric} | 0 | 0 | - | - | - | - | - |" if a.markdown
                    else f"{name:<40} {metric:<22} no samples")
        else:
            excl = "yes" if (r['hi'] < 0 or r['lo'] > 0) else "no"
            if a.markdown:
                line = (f"| {name} | {metric} | {r['units']} | {r['n']} | {r['a']*100:.3f} | {r['b']*100:.3f} | "
                        f"{r['d']*100:+.3f} | [{r['lo']*100:+.3f}, {r['hi']*100:+.3f}] | {excl} |")
            else:
                line = (f"{name:<40} {metric:<22} units {r['units']:3d} n {r['n']:5d}  ours {r['a']*100:6.3f}  "
                        f"theirs {r['b']*100:6.3f}  diff {r['d']*100:+6.3f} cm/s  CI [{r['lo']*100:+.3f}, "
                        f"{r['hi']*100:+.3f}]  excludes 0: {excl}")
        print(line)


if __name__ == "__main__":
    main()
