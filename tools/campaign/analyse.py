"""What one HIL mission's flight log says about a fault: detection, abort, surfacing, commands.

Reads the run's LCM log(s) (run.lcmlog, run.1.lcmlog, ... in order) with the lcm package and the
generated types (build/gen/python on sys.path).
"""
import glob
import os
import re

SURFACED_DEPTH_M = 0.5  # HilSummary::surfaced_at_end


def log_files(out_dir):
    def order(p):
        m = re.search(r"\.(\d+)\.lcmlog$", p)
        return int(m.group(1)) if m else 0
    return sorted(glob.glob(os.path.join(out_dir, "*.lcmlog")), key=order)


def read_log(out_dir):
    """Dict of what the campaign needs from the log; 'read_error' says why a log did not read to its end."""
    import lcm
    from glider_msgs import command_ack_t, hil_fault_t, mission_status_t, supervisor_event_t, vehicle_state_t

    r = {"events": [], "acks": [], "faults": [], "last_depth": None, "first_tick_utime": None, "last_tick_utime": None,
         "last_mode": None, "read_error": "", "log_files": 0, "log_bytes": 0, "max_file_bytes": 0,
         "commands_logged": 0}
    files = log_files(out_dir)
    r["log_files"] = len(files)
    if not files:
        r["read_error"] = "no log"
        return r
    for path in files:
        r["log_bytes"] += os.path.getsize(path)
        r["max_file_bytes"] = max(r["max_file_bytes"], os.path.getsize(path))
        try:
            log = lcm.EventLog(path, "r")
            for ev in log:
                ch = ev.channel
                if ch == "GLIDER_TICK_INPUTS":
                    if r["first_tick_utime"] is None:
                        r["first_tick_utime"] = ev.timestamp
                    r["last_tick_utime"] = ev.timestamp
                elif ch == "GLIDER_SUPERVISOR_EVENT":
                    m = supervisor_event_t.decode(ev.data)
                    r["events"].append((m.utime, m.condition_name, bool(m.tripped), bool(m.aborting)))
                elif ch == "GLIDER_TRUTH":
                    r["last_depth"] = vehicle_state_t.decode(ev.data).position_ned[2]
                elif ch == "GLIDER_MISSION":
                    r["last_mode"] = mission_status_t.decode(ev.data).mode_name
                elif ch == "HIL_FAULT":
                    m = hil_fault_t.decode(ev.data)
                    r["faults"].append((m.utime, m.kind, bool(m.applied)))
                elif ch == "GLIDER_COMMAND":
                    r["commands_logged"] += 1
                elif ch == "GLIDER_COMMAND_ACK":
                    m = command_ack_t.decode(ev.data)
                    r["acks"].append((m.utime, bool(m.accepted), m.reason))
            log.close()
        except Exception as e:  # a truncated or corrupt log is a result, not a crash of the campaign
            r["read_error"] = f"{os.path.basename(path)}: {type(e).__name__}: {e}"
    return r


def judge(kind, expected, fault_utime, log, run_seconds):
    """The row's verdict columns from the log and the fault's applied time (utime, us)."""
    out = {}
    t0 = fault_utime
    trips = [e for e in log["events"] if e[2] and (t0 is None or e[0] >= t0)]
    aborts = [e for e in log["events"] if e[3]]
    early = [e for e in log["events"] if e[2] and t0 is not None and e[0] < t0]
    out["tripped_before_fault"] = bool(early)
    out["detected"] = bool(trips)
    out["detect_condition"] = trips[0][1] if trips else ""
    out["detect_s"] = (trips[0][0] - t0) * 1e-6 if trips and t0 is not None else None
    out["abort_taken"] = bool(aborts)
    out["abort_condition"] = aborts[0][1] if aborts else ""
    out["abort_s"] = (aborts[0][0] - t0) * 1e-6 if aborts and t0 is not None else None
    out["abort_after_detect_s"] = (aborts[0][0] - trips[0][0]) * 1e-6 if aborts and trips else None
    out["final_mode"] = log["last_mode"] or ""
    out["final_depth_m"] = log["last_depth"]
    out["surfaced"] = log["last_depth"] is not None and log["last_depth"] < SURFACED_DEPTH_M
    # Complete: every file read to its end and the ticks logged cover the run gliderd reports.
    covered = None
    if log["first_tick_utime"] is not None:
        covered = (log["last_tick_utime"] - log["first_tick_utime"]) * 1e-6
    out["log_seconds"] = covered
    out["log_complete"] = (not log["read_error"] and covered is not None and run_seconds is not None
                           and abs(covered - run_seconds) <= 1.0)
    out["log_error"] = log["read_error"]
    # The fault itself is in the log (HIL_FAULT), applied, with the time the runner saw on stderr.
    out["fault_in_log"] = any(f[1] == kind and f[2] and (t0 is None or f[0] == t0) for f in log["faults"])
    # The command channel: what the vehicle answered.
    # Every answer counts: the campaign sends no other commands, and an answer's utime is the
    # telemetry thread's newest tick, which in lockstep may lag the loop by its ring (1024 ticks).
    acks = log["acks"]
    out["commands_accepted"] = sum(1 for a in acks if a[1])
    out["commands_refused"] = sum(1 for a in acks if not a[1])
    out["command_reasons"] = ";".join(sorted({a[2].split(":")[0] for a in acks}))[:200]
    ok_cmd = True
    if kind in ("malformed_command", "forged_command", "wall_clock_jump"):
        ok_cmd = out["commands_accepted"] == 0 and out["commands_refused"] >= 1
    elif kind == "replayed_command":
        ok_cmd = out["commands_accepted"] == 1 and out["commands_refused"] >= 1
    out["commands_as_expected"] = ok_cmd
    if expected == "abort":
        ok = out["abort_taken"] and out["surfaced"]
    elif expected == "nominal":
        ok = not out["abort_taken"] and out["final_mode"] == "complete" and out["surfaced"]
    else:
        ok = out["surfaced"]
    out["as_expected"] = bool(ok and ok_cmd and not out["tripped_before_fault"])
    return out
