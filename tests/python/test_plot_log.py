"""tools/plot/plot_log.py plots a gliderd flight log written with the real generated LCM types.

The synthetic run (a few yos in HIL: truth, estimate with its covariance, sensors, actuators,
mission, supervisor events, loop timing) is split into rotated parts like the runtime's log. The
tests check that every figure is written, that all parts are read, that a log cut in the middle
of an event (SIGKILL) still plots everything before the cut, and that missing channels only skip
their figures.
"""
import os
import pathlib
import subprocess
import sys

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("GLIDER_BUILD_DIR", ROOT / "build"))
sys.path.insert(0, str(BUILD / "gen" / "python"))
sys.path.insert(0, str(ROOT / "tools" / "plot"))
lcm = pytest.importorskip("lcm")
from glider_msgs import (actuators_t, estimate_t, gps_t, loop_stats_t, mission_status_t,  # noqa: E402
                         pressure_t, supervisor_event_t, tick_outputs_t, vehicle_state_t)
import flight_log  # noqa: E402
import plot_log  # noqa: E402

PLOT_LOG = ROOT / "tools" / "plot" / "plot_log.py"
ALL_FIGURES = {"orientation.png", "position.png", "path.png", "actuators.png", "estimate_error.png",
               "mission.png", "loop.png"}
T0 = 1_700_000_000_000_000  # us
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def synthetic_events(duration=120.0, rate=10.0):
    """(utime, channel, encoded) of a short HIL run: yos to 20 m at 0.2 m/s, heading 45 deg."""
    rng = np.random.default_rng(7)
    out = []
    n = int(duration * rate)
    for k in range(n):
        t = k / rate
        utime = T0 + int(t * 1e6)
        phase = (t % 200.0) / 100.0
        depth = 20.0 * (phase if phase < 1 else 2 - phase)
        diving = phase < 1
        theta = -0.45 if diving else 0.45
        x, y = 0.3 * t * np.cos(0.785), 0.3 * t * np.sin(0.785)

        truth = vehicle_state_t()
        truth.utime = utime
        truth.position_ned = [x, y, depth]
        truth.euler = [0.01 * np.sin(t), theta, 0.785]
        truth.quaternion = [1.0, 0.0, 0.0, 0.0]
        truth.velocity_body = [0.5, 0.0, 0.02]
        truth.r_p = [0.01 if diving else -0.01, 0.0, 0.0]
        truth.m_b = 0.2 if diving else -0.2
        out.append((utime, "GLIDER_TRUTH", truth.encode()))

        est = estimate_t()
        est.utime = utime
        est.position_ned = list(np.array(truth.position_ned) + rng.normal(0, 0.5, 3))
        est.euler = list(np.array(truth.euler) + rng.normal(0, 0.01, 3))
        est.velocity_body = list(np.array(truth.velocity_body) + rng.normal(0, 0.02, 3))
        est.n_states = 12
        est.covariance_diagonal = [0.25] * 3 + [1e-4] * 3 + [4e-4] * 3 + [1e-6] * 3
        out.append((utime, "GLIDER_ESTIMATE", est.encode()))

        outputs = tick_outputs_t()
        outputs.utime, outputs.tick = utime, k
        outputs.position_ned = est.position_ned
        outputs.quaternion = [1.0, 0.0, 0.0, 0.0]
        outputs.n_states = 0
        out.append((utime, "GLIDER_TICK_OUTPUTS", outputs.encode()))

        act = actuators_t()
        act.utime = utime
        act.moving_mass_cmd, act.moving_mass = truth.r_p[0], 0.9 * truth.r_p[0]
        act.ballast_cmd, act.ballast = truth.m_b, 0.9 * truth.m_b
        act.rudder_cmd, act.rudder = 0.1, 0.09
        out.append((utime, "GLIDER_ACTUATORS", act.encode()))

        if k % 4 == 0:
            p = pressure_t()
            p.utime, p.depth, p.pressure = utime, depth + rng.normal(0, 0.02), 101325 + 1025 * 9.81 * depth
            out.append((utime, "GLIDER_PRESSURE", p.encode()))
        if k % 5 == 0:
            m = mission_status_t()
            m.utime, m.target_depth = utime, 20.0
            m.mode, m.mode_name = (1, "descend") if diving else (2, "climb")
            out.append((utime, "GLIDER_MISSION", m.encode()))
        if k % int(rate) == 0:
            loop = loop_stats_t()
            loop.utime, loop.ticks, loop.period = utime, k, 0.02
            loop.lateness_max, loop.lateness_mean = 80e-6, 20e-6
            loop.compute_max, loop.compute_mean = 300e-6, 120e-6
            out.append((utime, "GLIDER_LOOP", loop.encode()))
        if k < 30 and k % 10 == 0:
            g = gps_t()
            g.utime, g.north_east, g.valid = utime, [x, y], True
            out.append((utime, "GLIDER_GPS", g.encode()))
        if k in (400, 900):
            ev = supervisor_event_t()
            ev.utime, ev.condition, ev.condition_name = utime, 3, "max depth"
            ev.tripped, ev.aborting = True, k == 900
            out.append((utime, "GLIDER_SUPERVISOR_EVENT", ev.encode()))
    return out


def write_log(path, events):
    log = lcm.EventLog(str(path), "w", overwrite=True)
    for utime, channel, data in events:
        log.write_event(utime, channel, data)
    log.close()


def event_size(channel, data):
    # LCM log event: sync word, event number, timestamp, channel length, data length, channel, data.
    return 4 + 8 + 8 + 4 + 4 + len(channel) + len(data)


def assert_pngs(folder, names):
    for name in names:
        p = pathlib.Path(folder) / name
        assert p.is_file(), f"{name} not written"
        assert p.read_bytes()[:8] == PNG_MAGIC, f"{name} is not a PNG"
        assert p.stat().st_size > 10_000, f"{name} looks empty"


def test_rotated_run_folder_gives_every_figure(tmp_path):
    events = synthetic_events()
    third = len(events) // 3
    run = tmp_path / "run"
    run.mkdir()
    # Three parts as the rotation writes them; the reader must not depend on the order of the names.
    write_log(run / "run.lcmlog", events[:third])
    write_log(run / "run.1.lcmlog", events[third:2 * third])
    write_log(run / "run.2.lcmlog", events[2 * third:])

    log = flight_log.FlightLog(str(run))
    assert [os.path.basename(p) for p in log.parts] == ["run.lcmlog", "run.1.lcmlog", "run.2.lcmlog"]
    assert sum(log.counts.values()) == len(events)
    assert sum(len(m) for m in log.messages.values()) == len(events)  # short run: nothing thinned
    truth_utimes = [m.utime for m in log.messages["GLIDER_TRUTH"]]
    assert truth_utimes == sorted(truth_utimes)

    out = tmp_path / "plots"
    r = subprocess.run([sys.executable, str(PLOT_LOG), str(run), str(out)], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert {pathlib.Path(p).name for p in r.stdout.split()} == ALL_FIGURES
    assert_pngs(out, ALL_FIGURES)


def test_log_cut_mid_event_still_plots(tmp_path):
    events = synthetic_events(duration=60.0)
    path = tmp_path / "run.lcmlog"
    write_log(path, events)
    sizes = [event_size(c, d) for _, c, d in events]
    assert path.stat().st_size == sum(sizes)
    # SIGKILL while the last event was half written: the file ends inside it.
    cut = sum(sizes[:-1]) + sizes[-1] // 2
    with open(path, "r+b") as f:
        f.truncate(cut)

    log = flight_log.FlightLog(str(path))
    assert sum(log.counts.values()) == len(events) - 1
    _, written, _ = plot_log.plot_log(str(path), str(tmp_path))
    assert {pathlib.Path(p).name for p in written} == ALL_FIGURES
    assert_pngs(tmp_path, ALL_FIGURES)


def test_long_run_is_thinned_evenly(tmp_path):
    path = tmp_path / "long.lcmlog"
    events = []
    for k in range(1000):
        p = pressure_t()
        p.utime, p.depth = T0 + 20_000 * k, 0.01 * k
        events.append((p.utime, "GLIDER_PRESSURE", p.encode()))
    ev = supervisor_event_t()
    ev.utime, ev.condition_name, ev.tripped = T0 + 1_000_000, "leak", True
    events.insert(50, (ev.utime, "GLIDER_SUPERVISOR_EVENT", ev.encode()))
    write_log(path, events)
    log = flight_log.FlightLog(str(path), max_per_channel=100)
    kept = [m.utime for m in log.messages["GLIDER_PRESSURE"]]
    stride = log.stride["GLIDER_PRESSURE"]
    assert 100 <= len(kept) < 200
    assert kept[0] == T0 and set(np.diff(kept)) == {20_000 * stride}  # evenly spaced, from the first
    assert len(log.messages["GLIDER_SUPERVISOR_EVENT"]) == 1  # events are never thinned
    assert log.counts["GLIDER_PRESSURE"] == 1000


def test_missing_channels_skip_their_figures(tmp_path):
    events = [e for e in synthetic_events(duration=30.0) if e[1] == "GLIDER_PRESSURE"]
    path = tmp_path / "pressure_only.lcmlog"
    write_log(path, events)
    r = subprocess.run([sys.executable, str(PLOT_LOG), str(path)], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert {pathlib.Path(p).name for p in r.stdout.split()} == {"position.png", "path.png"}
    assert "skipped estimate_error.png" in r.stderr
    assert_pngs(tmp_path, {"position.png", "path.png"})


def test_log_without_glider_messages_is_bad_input(tmp_path):
    path = tmp_path / "empty.lcmlog"
    write_log(path, [(T0, "SOMETHING_ELSE", b"x")])
    r = subprocess.run([sys.executable, str(PLOT_LOG), str(path)], capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 2
    assert "no glider message" in r.stderr and str(path) in r.stderr


@pytest.mark.skipif(sys.prefix == sys.base_prefix, reason="tools/glider needs the project venv (GLIDER_VENV)")
def test_glider_plot_takes_a_log_folder_or_a_csv(tmp_path):
    run = tmp_path / "run"
    run.mkdir()
    write_log(run / "run.lcmlog", synthetic_events(duration=20.0))
    csv = tmp_path / "sim.csv"
    cols = "t,x,y,z,phi,theta,psi,u,v,w,p,q,r,rp1,rp2,rp3,m_b,delta_r"
    rows = [",".join(str(v) for v in [0.1 * k, 0.05 * k, 0, 0.02 * k] + [0.0] * 14) for k in range(50)]
    csv.write_text(cols + "\n" + "\n".join(rows) + "\n")
    env = {**os.environ, "GLIDER_VENV": sys.prefix,
           "GLIDER_BUILD_DIR": str(BUILD)}
    r = subprocess.run([str(ROOT / "tools" / "glider"), "plot", str(run)], capture_output=True, text=True,
                       env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    assert "estimate_error.png" in r.stdout
    r = subprocess.run([str(ROOT / "tools" / "glider"), "plot", str(csv), str(tmp_path / "csv")],
                       capture_output=True, text=True, env=env, timeout=300)
    assert r.returncode == 0, r.stderr
    assert_pngs(tmp_path / "csv", {"orientation.png", "position.png", "path.png", "actuators.png"})
