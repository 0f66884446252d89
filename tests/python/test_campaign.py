"""tools/campaign: a small HIL fault campaign on a Dask LocalCluster (3 kinds x 2 short missions).

gliderd runs as a process per Dask task, in lockstep, with one fault drawn per mission; the table
must carry every column the issue asks for, and the faults the supervisor must catch must be
caught as the mission's limits say: a leak trips within its 1 s persistence (plus the power node's
10 Hz status), the abort follows detection within 1 s (issue 13), and the vehicle is back at the
surface at the end. Nothing crashes or hangs, and every log reads to its end and covers the run.
"""
import os
import pathlib
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
BUILD = pathlib.Path(os.environ.get("GLIDER_BUILD_DIR", ROOT / "build"))
sys.path.insert(0, str(BUILD / "gen" / "python"))
sys.path.insert(0, str(ROOT / "tools" / "campaign"))
pytest.importorskip("lcm")
pytest.importorskip("dask.distributed")
pd = pytest.importorskip("pandas")
GLIDERD = BUILD / "firmware" / "gliderd"

# One yo to 12 m and back: about three minutes of simulated flight.
SHORT_MISSION = """\
name: campaign-short
autostart: true
surfacing: {depth: 1.0, gps_fix_timeout: 60, interval: 10}
abort:
  max_depth: 40
  max_dive_time: 900
  max_mission_time: 1200
  stall_time: 120
  min_battery_voltage: 13.0
  max_loop_overruns: 10
  operator_link_timeout: 0
legs:
  - {dive_depth: 12, climb_depth: 3, glide_angle_deg: 25, net_buoyancy: 0.2, heading_deg: 90, yos: 1}
"""

COLUMNS = ["mission", "kind", "expected", "at_s", "duration_s", "crashed", "hung", "exit_code",
           "abort_taken", "abort_condition", "detected", "detect_s", "abort_s", "abort_after_detect_s",
           "surfaced", "log_complete", "fault_in_log", "as_expected"]


@pytest.mark.skipif(not GLIDERD.exists(), reason="gliderd not built")
def test_small_campaign_on_a_local_cluster(tmp_path):
    import campaign
    mission = tmp_path / "short.yaml"
    mission.write_text(SHORT_MISSION)
    out = tmp_path / "campaign"
    args = campaign.parse_args([
        "--gliderd", str(GLIDERD), "--mission", str(mission), "--out", str(out),
        "--kinds", "leak,battery_sag,forged_command,config_error,mission_error", "--missions", "2", "--seed", "7",
        "--fault-window", "20,40", "--workers", "2", "--threads", "--timeout", "90",
        "--lcm-port-base", str(30000 + os.getpid() % 20000)])
    df = campaign.run_campaign(args)

    assert len(df) == 10
    for c in COLUMNS:
        assert c in df.columns, c
    assert (out / "campaign.csv").exists() and (out / "campaign.png").exists()
    assert not df["crashed"].any() and not df["hung"].any(), df[["mission", "exit_code", "stderr_tail"]]
    assert df["log_complete"].all(), df[["mission", "log_seconds", "run_s", "log_error"]]
    assert df["fault_in_log"].all(), df[["mission", "kind", "fault_in_log"]]

    leak = df[df.kind == "leak"]
    assert len(leak) == 2
    assert (leak["detect_condition"] == "leak").all()
    assert (leak["abort_condition"] == "leak").all()
    assert leak["detect_s"].between(1.0, 1.0 + 0.2).all(), leak["detect_s"]
    assert (leak["abort_after_detect_s"] <= 1.0).all()
    assert leak["surfaced"].all(), leak["final_depth_m"]

    sag = df[df.kind == "battery_sag"]
    assert (sag["abort_condition"] == "battery_low").all() and sag["surfaced"].all()
    # A forged abort is refused and the mission flies on to its end.
    forged = df[df.kind == "forged_command"]
    assert (~forged["abort_taken"]).all() and (forged["final_mode"] == "complete").all()
    assert (forged["commands_accepted"] == 0).all() and (forged["commands_refused"] >= 1).all()
    # Files with errors: refused before anything moves, exit 2 naming the file, no flight log.
    files = df[df.kind.isin(["config_error", "mission_error"])]
    assert (files["exit_code"] == 2).all() and files["refused"].all(), files[["mission", "what", "stderr_tail"]]
    assert df["as_expected"].all(), df[["mission", "expected", "abort_condition", "surfaced", "final_mode"]]
