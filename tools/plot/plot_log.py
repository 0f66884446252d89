#!/usr/bin/env python3
"""PNG plots of a gliderd run from its LCM flight log (one file, or the run folder with its parts).

usage: plot_log.py LOG_OR_RUN_FOLDER [OUT_DIR] [--cov-index position=0,euler=3,velocity=6]

Writes into OUT_DIR (default: the run's folder) each figure whose channels the log holds:
  orientation.png     phi, theta, psi: estimate, and truth in HIL        (paper Fig. 6, right)
  position.png        x, y, z: estimate, truth, pressure depth, GPS fixes (paper Fig. 7)
  path.png            3-D path, x-z and x-y projections                   (paper Fig. 8)
  actuators.png       rudder, moving mass, ballast: command and measured (else the plant's, from truth)
  estimate_error.png  estimate - truth with the 3-sigma bounds of the covariance diagonal (HIL)
  mission.png         mode, depth against target depth, supervisor events
  loop.png            wake-up lateness, tick compute time, overruns
Supervisor events are drawn as dashed vertical lines on the time plots (red: abort, orange:
tripped, green: cleared). Figures whose channels are missing are skipped with a note on stderr.
--cov-index says where position, attitude and body velocity sit in the estimate's covariance
diagonal (default: the EKF's error state, estimator/nav_state.h: kIdxP 0, kIdxTh 3, kIdxV 6). The
attitude bounds are those of the body-axis attitude error, which the Euler-angle errors follow
closely only near level flight (yaw at a steep pitch less so).
"""
import argparse
import os
import sys

import numpy as np

from flight_log import FlightLog, sibling_parts
from paper_figures import (Event, Track, plot_actuators, plot_orientation, plot_path, plot_position,
                           save, time_panels, mark_events, GRID_ALPHA, LINE)
import matplotlib.pyplot as plt

TRUTH_STYLE = {"color": "k", "lw": 0.8}
ESTIMATE_STYLE = {"color": "C0"}
DEFAULT_COV_INDEX = {"position": 0, "euler": 3, "velocity": 6}


def wrap(a):
    return (a + np.pi) % (2 * np.pi) - np.pi


def euler_from_quaternion(q):
    """ZYX Euler angles (phi, theta, psi) of body->NED quaternions (w x y z), N x 4 -> N x 3."""
    w, x, y, z = q.T
    phi = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    theta = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    psi = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return np.column_stack([phi, theta, psi])


def pose(t, position, euler, **extra):
    d = {"t": t, "x": position[:, 0], "y": position[:, 1], "z": position[:, 2],
         "phi": euler[:, 0], "theta": euler[:, 1], "psi": euler[:, 2]}
    d.update(extra)
    return d


def truth_track(log):
    if not log.has("GLIDER_TRUTH"):
        return None
    c = "GLIDER_TRUTH"
    return Track("truth", pose(log.t(c), log.field(c, "position_ned"), log.field(c, "euler"),
                               u=log.field(c, "velocity_body")[:, 0], v=log.field(c, "velocity_body")[:, 1],
                               w=log.field(c, "velocity_body")[:, 2]), TRUTH_STYLE)


def covariance(log, channel):
    """The covariance diagonals as an N x max(n_states) array, NaN where a message had fewer."""
    rows = [list(m.covariance_diagonal)[:max(m.n_states, 0)] for m in log.messages[channel]]
    width = max((len(r) for r in rows), default=0)
    out = np.full((len(rows), width), np.nan)
    for i, r in enumerate(rows):
        out[i, :len(r)] = r
    return out


def estimate_track(log):
    """The estimate from GLIDER_ESTIMATE, else from the core's outputs (GLIDER_TICK_OUTPUTS)."""
    if log.has("GLIDER_ESTIMATE"):
        c = "GLIDER_ESTIMATE"
        euler = log.field(c, "euler")
    elif log.has("GLIDER_TICK_OUTPUTS"):
        c = "GLIDER_TICK_OUTPUTS"
        euler = euler_from_quaternion(log.field(c, "quaternion"))
    else:
        return None
    vel = log.field(c, "velocity_body")
    d = pose(log.t(c), log.field(c, "position_ned"), euler, u=vel[:, 0], v=vel[:, 1], w=vel[:, 2],
             cov=covariance(log, c))
    # Before the filter has initialised it publishes zeros, its covariance too (an initialised one
    # has every variance above min_sigma^2): those are left out.
    cov = d["cov"]
    if cov.shape[1] > 0:
        keep = np.any(np.nan_to_num(cov) != 0.0, axis=1)
        d = {k: v[keep] for k, v in d.items()}
    return Track("estimate", d, ESTIMATE_STYLE)


def sensor_tracks(log):
    tracks = []
    if log.has("GLIDER_PRESSURE"):
        c = "GLIDER_PRESSURE"
        tracks.append(Track("pressure depth", {"t": log.t(c), "z": log.field(c, "depth")},
                            {"color": "C2", "lw": 0.6}))
    if log.has("GLIDER_GPS"):
        c = "GLIDER_GPS"
        valid = log.field(c, "valid") > 0
        ne = log.field(c, "north_east").reshape(-1, 2)
        tracks.append(Track("GPS fix", {"t": log.t(c)[valid], "x": ne[valid, 0], "y": ne[valid, 1]},
                            {"color": "C3", "marker": "o", "ls": "none", "ms": 3}))
    return tracks


def supervisor_events(log):
    events = []
    c = "GLIDER_SUPERVISOR_EVENT"
    for t, m in zip(log.t(c), log.messages.get(c, [])):
        name = m.condition_name or f"condition {m.condition}"
        if m.aborting:
            events.append(Event(t, f"{name}: abort", "red"))
        elif m.tripped:
            events.append(Event(t, name, "orange"))
        else:
            events.append(Event(t, f"{name} cleared", "green"))
    return events


def actuator_tracks(log):
    """Command and measured from GLIDER_ACTUATORS; else the plant's own positions (glider-sim logs)."""
    if not log.has("GLIDER_ACTUATORS"):
        c = "GLIDER_TRUTH"
        return [Track("truth", {"t": log.t(c), "rp1": log.field(c, "r_p")[:, 0], "m_b": log.field(c, "m_b"),
                                "delta_r": log.field(c, "delta_r")}, TRUTH_STYLE)]
    c = "GLIDER_ACTUATORS"
    t = log.t(c)
    cmd = {"t": t, "rp1": log.field(c, "moving_mass_cmd"), "m_b": log.field(c, "ballast_cmd"),
           "delta_r": log.field(c, "rudder_cmd")}
    meas = {"t": t, "rp1": log.field(c, "moving_mass"), "m_b": log.field(c, "ballast"),
            "delta_r": log.field(c, "rudder")}
    return [Track("command", cmd, {"color": "C1", "ls": "--"}), Track("measured", meas, {"color": "C0"})]


def plot_estimate_error(est, truth, cov_index, out):
    """Estimate minus truth (truth interpolated to the estimate's times) and +-3 sigma."""
    e, tr = est.data, truth.data
    t = e["t"]
    inside = (t >= tr["t"][0]) & (t <= tr["t"][-1])
    rows = [("position", ["x", "y", "z"], "[m]", 1.0),
            ("euler", ["phi", "theta", "psi"], "[deg]", np.degrees(1.0)),
            ("velocity", ["u", "v", "w"], "[m/s]", 1.0)]
    fig, axes = plt.subplots(3, 3, sharex=True, figsize=(13, 8))
    for r, (group, keys, unit, scale) in enumerate(rows):
        for k, key in enumerate(keys):
            ax = axes[r, k]
            if group == "euler":
                err = wrap(e[key] - np.interp(t, tr["t"], np.unwrap(tr[key])))
            else:
                err = e[key] - np.interp(t, tr["t"], tr[key])
            ax.plot(t[inside], scale * err[inside], label="estimate - truth", **{**LINE, "color": "C0"})
            idx = cov_index.get(group)
            if idx is not None and e["cov"].shape[1] > idx + k:
                sigma3 = 3 * np.sqrt(np.abs(e["cov"][:, idx + k]))
                ax.fill_between(t[inside], -scale * sigma3[inside], scale * sigma3[inside], color="C0",
                                alpha=0.15, lw=0, label=r"$\pm 3\sigma$")
            ax.set_ylabel(f"{key} error {unit}")
            ax.grid(True, alpha=GRID_ALPHA)
    axes[0, 0].legend(fontsize=8, loc="best")
    for ax in axes[-1]:
        ax.set_xlabel("t [s]")
    fig.suptitle("Estimate against truth (HIL), 3-sigma from the covariance diagonal")
    save(fig, out)


def plot_mission(log, events, out):
    fig, axes = plt.subplots(2, 1, sharex=True, figsize=(8, 5.5))
    c = "GLIDER_MISSION"
    if log.has(c):
        t = log.t(c)
        axes[0].step(t, log.field(c, "mode"), where="post", **LINE)
        names = {}
        for m in log.messages[c]:
            names.setdefault(m.mode, m.mode_name or str(m.mode))
        axes[0].set_yticks(sorted(names), [names[k] for k in sorted(names)])
        axes[1].plot(t, log.field(c, "target_depth"), label="target depth",
                     **{**LINE, "color": "C1", "ls": "--"})
    for track in [tr for tr in [estimate_track(log), truth_track(log)] + sensor_tracks(log) if tr]:
        if "z" in track.data and track.label != "GPS fix":
            axes[1].plot(track.data["t"], track.data["z"], label=track.label, **{**LINE, **track.style})
    axes[0].set_ylabel("mode")
    axes[1].set_ylabel("z depth [m]")
    axes[1].invert_yaxis()
    for ax in axes:
        ax.grid(True, alpha=GRID_ALPHA)
    if axes[1].get_legend_handles_labels()[1]:
        axes[1].legend(fontsize=8, loc="best")
    mark_events(axes, events)
    axes[-1].set_xlabel("t [s]")
    fig.suptitle("Mission and supervisor events")
    save(fig, out)


def plot_loop(log, events, out):
    c = "GLIDER_LOOP"
    t = log.t(c)
    us = lambda name: 1e6 * log.field(c, name)  # noqa: E731
    data = [Track("max", {"t": t, "late": us("lateness_max"), "compute": us("compute_max")}, {"color": "C3"}),
            Track("mean", {"t": t, "late": us("lateness_mean"), "compute": us("compute_mean")},
                  {"color": "C0"}),
            Track("", {"t": t, "overruns": log.field(c, "overruns")}, {"color": "C3"})]
    period_ms = 1e3 * log.field(c, "period")
    time_panels(data, [("late", "wake-up lateness [us]", None), ("compute", "tick compute [us]", None),
                       ("overruns", "overruns since start", None)],
                out, f"Loop timing (period {np.median(period_ms):.1f} ms, per 1 s window)", events,
                figsize=(8, 6.5))


def plot_log(path, out_dir, cov_index=None):
    """Writes the figures the log has data for; returns (written paths, skipped notes)."""
    log = FlightLog(path)
    cov_index = DEFAULT_COV_INDEX if cov_index is None else cov_index
    os.makedirs(out_dir, exist_ok=True)
    truth, est = truth_track(log), estimate_track(log)
    vehicle = [tr for tr in (est, truth) if tr]  # truth drawn over the estimate
    events = supervisor_events(log)
    written, skipped = [], []

    def emit(name, ready, why, draw):
        if not ready:
            skipped.append(f"{name}: {why}")
            return
        p = os.path.join(out_dir, name)
        draw(p)
        written.append(p)

    emit("orientation.png", vehicle, "no GLIDER_ESTIMATE, GLIDER_TICK_OUTPUTS or GLIDER_TRUTH",
         lambda p: plot_orientation(vehicle, p, events))
    position = vehicle + sensor_tracks(log)
    emit("position.png", position, "no estimate, truth, pressure or GPS",
         lambda p: plot_position(position, p, events))
    emit("path.png", position, "no estimate, truth, pressure or GPS", lambda p: plot_path(position, p))
    emit("actuators.png", log.has("GLIDER_ACTUATORS") or log.has("GLIDER_TRUTH"),
         "no GLIDER_ACTUATORS or GLIDER_TRUTH",
         lambda p: plot_actuators(actuator_tracks(log), p, events))
    emit("estimate_error.png", truth and est, "needs both the estimate and GLIDER_TRUTH (HIL)",
         lambda p: plot_estimate_error(est, truth, cov_index, p))
    emit("mission.png", log.has("GLIDER_MISSION") or events, "no GLIDER_MISSION or GLIDER_SUPERVISOR_EVENT",
         lambda p: plot_mission(log, events, p))
    emit("loop.png", log.has("GLIDER_LOOP"), "no GLIDER_LOOP", lambda p: plot_loop(log, events, p))
    return log, written, skipped


def parse_cov_index(text):
    out = {}
    for item in text.split(","):
        key, sep, value = item.partition("=")
        if not sep or key not in DEFAULT_COV_INDEX or not value.isdigit():
            raise ValueError(f"--cov-index: '{item}' is not NAME=INDEX with NAME in "
                             f"{', '.join(DEFAULT_COV_INDEX)}")
        out[key] = int(value)
    return out


def main(argv):
    ap = argparse.ArgumentParser(prog="plot_log.py", description=__doc__.strip().splitlines()[0])
    ap.add_argument("log", help="an LCM log file, or a run folder holding run.lcmlog, run.1.lcmlog, ...")
    ap.add_argument("out_dir", nargs="?", help="where the PNG files go (default: the run's folder)")
    ap.add_argument("--cov-index", default=None, help="position=0,euler=3,velocity=6")
    args = ap.parse_args(argv[1:])
    run_dir = args.log if os.path.isdir(args.log) else os.path.dirname(os.path.abspath(args.log))
    out_dir = args.out_dir or run_dir
    try:
        cov_index = {**DEFAULT_COV_INDEX, **parse_cov_index(args.cov_index)} if args.cov_index else None
        if os.path.isfile(args.log):
            others = sibling_parts(args.log)
            if others:
                print(f"plot_log: note: {len(others)} more part(s) of this run beside it; pass the folder "
                      "to plot them all", file=sys.stderr)
        log, written, skipped = plot_log(args.log, out_dir, cov_index)
    except (OSError, ValueError) as e:
        print(f"plot_log: error: {e}", file=sys.stderr)
        return 2
    print(f"plot_log: {log.summary()}", file=sys.stderr)
    for note in skipped:
        print(f"plot_log: skipped {note}", file=sys.stderr)
    for p in written:
        print(p)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
