"""The fault kinds of the HIL campaign (firmware/hil/fault_plan.h) and what the runtime must do.

Each kind draws its time, duration and parameters from a seeded generator, and says what is
expected of the runtime for the fault it drew:
  "abort"   the supervisor must catch it and surface the vehicle;
  "nominal" the runtime must ride it out: no abort, the mission completes;
  "either"  an abort is allowed (the fault may or may not reach a limit), surfacing is not optional;
  "refused" a file with errors: gliderd refuses it before anything moves (exit 2, the file named).
Thresholds come from the mission's abort persistences (controller/mission.h: sensors 5 s,
actuators 5 s, battery 10 s, leak 1 s, depth 2 s) and the drivers' stale times.
"""
import random

# Kinds whose injection needs real time (a CPU hog has nothing to overrun in lockstep).
REALTIME_ONLY = {"cpu_hog"}
# Kinds the runner makes itself, around gliderd rather than inside it (campaign.py): another
# process flooding the command channel, a file-size limit on the process (the log's writes fail
# as on a full disk), and config or mission files with errors (tools/campaign/file_errors.py).
RUNNER_KINDS = {"lcm_flood", "disk_full", "config_error", "mission_error"}
COMMAND_KINDS = {"malformed_command", "forged_command", "replayed_command", "wall_clock_jump"}


def _by_duration(d, nominal_below, abort_above):
    if d < nominal_below:
        return "nominal"
    if d > abort_above:
        return "abort"
    return "either"


def draw(kind, rng: random.Random, t_min, t_max):
    """One fault of `kind`: (fault dict for the scenario file, expected outcome)."""
    at = round(rng.uniform(t_min, t_max), 2)
    p = {}
    dur = 0.0
    if kind == "leak":
        p = {"probe": rng.randint(0, 1)}
        exp = "abort"
    elif kind in ("pressure_stop", "imu_stop", "actuator_silent"):
        exp = "abort"
        if kind == "actuator_silent":
            p = {"node": rng.choice(["moving_mass", "ballast_pump", "rudder"])}
    elif kind == "imu_freeze":
        p = {"value": rng.choice([0, 255])}
        exp = "abort"
    elif kind == "i2c_hung":
        dur = round(rng.uniform(1.0, 20.0), 2)
        exp = _by_duration(dur, 4.0, 6.0)
    elif kind == "i2c_nack_burst":
        p = {"device": rng.choice(["imu", "pressure"]), "count": rng.randint(5, 50)}
        dur = 1.0
        exp = "nominal"
    elif kind == "i2c_bit_flips":
        p = {"probability": round(10 ** rng.uniform(-5, -3), 7)}
        dur = round(rng.uniform(10.0, 60.0), 1)
        exp = "either"
    elif kind == "pressure_spike":
        p = {"delta_pa": round(rng.uniform(0.5e5, 3e5))}
        dur = round(rng.uniform(0.05, 1.0), 3)
        exp = "nominal"
    elif kind == "imu_spike":
        p = {"gyro_rad_s": round(rng.uniform(0.2, 2.0), 3), "accel_m_s2": round(rng.uniform(5, 30), 2)}
        dur = round(rng.uniform(0.02, 0.3), 3)
        exp = "nominal"
    elif kind == "mag_bad":
        p = {"field_t": round(rng.uniform(20e-6, 100e-6), 8)}
        dur = round(rng.uniform(30.0, 300.0), 1)
        exp = "either"
    elif kind == "can_bus_off":
        dur = round(rng.uniform(0.5, 20.0), 2)
        exp = "either"
    elif kind == "can_disconnect":
        dur = round(rng.uniform(0.5, 20.0), 2)
        exp = _by_duration(dur, 2.0, 8.0)
    elif kind == "actuator_stall":
        node = rng.choice(["moving_mass", "ballast_pump"])
        p = {"node": node}
        exp = "abort"
    elif kind == "battery_sag":
        p = {"volts": round(rng.uniform(4.5, 7.0), 2)}
        exp = "abort"
    elif kind == "malformed_command":
        # Every plant step (5 ms): up to 1000 messages a simulated second.
        p = {"per_step": rng.randint(1, 5)}
        dur = round(rng.uniform(1.0, 10.0), 1)
        exp = "nominal"
    elif kind in ("forged_command", "replayed_command"):
        exp = "nominal"
    elif kind == "wall_clock_jump":
        p = {"jump_s": rng.choice([-1, 1]) * round(rng.uniform(120.0, 86400.0), 1)}
        exp = "nominal"
    elif kind == "prom_bad":
        # At start, before the driver reads the PROM: for 1-3 s (the driver's retry after its
        # 0.5 s backoff reads the good one and the mission flies; 5 s stale would abort), or for
        # the whole run (no depth: the vehicle must not leave the surface).
        at = 0.0
        p = {"mode": rng.choice(["crc", "zeros"])}
        dur = rng.choice([round(rng.uniform(1.0, 3.0), 1), 0.0])
        exp = "nominal" if dur > 0 else "either"
    elif kind == "lcm_flood":
        at = 0.0  # from before the start to the end: the whole mission under the flood
        p = {"rate_hz": rng.randint(2000, 20000)}
        exp = "nominal"
    elif kind == "disk_full":
        # RLIMIT_FSIZE: each log file stops growing at this size (EFBIG), as on a full disk; the
        # runtime retries a fresh file at its flush interval and counts what it drops.
        at = 0.0
        p = {"file_bytes": rng.randint(200_000, 20_000_000)}
        exp = "nominal"
    elif kind in ("config_error", "mission_error"):
        import file_errors
        at = 0.0
        p = {"mutation": rng.choice(file_errors.MUTATIONS), "pick": rng.randint(0, 2**31 - 1)}
        exp = "refused"
    elif kind == "cpu_hog":
        p = {"threads": rng.randint(1, 4)}
        dur = round(rng.uniform(1.0, 10.0), 1)
        exp = "either"
    else:
        raise ValueError(f"unknown fault kind {kind!r}")
    fault = {"kind": kind, "at_s": at, "duration_s": dur}
    if p:
        fault["params"] = p
    return fault, exp


KINDS = [
    # What the supervisor must catch first, then the buses, then the command channel.
    "leak", "pressure_stop", "imu_stop", "imu_freeze", "actuator_stall", "actuator_silent", "battery_sag",
    "i2c_hung", "i2c_nack_burst", "i2c_bit_flips", "pressure_spike", "imu_spike", "mag_bad", "prom_bad",
    "can_bus_off", "can_disconnect",
    "malformed_command", "forged_command", "replayed_command", "wall_clock_jump", "lcm_flood",
    "disk_full", "config_error", "mission_error",
    "cpu_hog",
]
LOCKSTEP_KINDS = [k for k in KINDS if k not in REALTIME_ONLY]
