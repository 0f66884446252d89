"""Reads a gliderd flight log: one LCM log file, or a run folder holding its rotated parts.

A run writes run.lcmlog, run.1.lcmlog, run.2.lcmlog ... into one folder (size-based rotation). The
parts are read in that order and each channel's messages are then ordered by their utime, so the
result does not depend on which way the rotation numbers its parts. A log cut short (SIGKILL, power
cut) ends at its last whole event; a message that does not decode (wrong fingerprint, cut) is
counted and left out, never trusted.

Only the channels a plot draws are decoded (PLOTTED); the others are counted. A long run is thinned
as it is read: a channel keeps every stride-th message, the stride doubling whenever it holds twice
max_per_channel, so memory and time stay bounded (a 4-hour run at 50 Hz keeps about every 64th
tick) and the kept samples stay evenly spaced. Events and fixes (SPARSE) are always kept whole.
"""
import os
import re
import sys

import numpy as np


def _import_types():
    """The lcm-gen Python types, from build/gen/python when they are not on the path already."""
    try:
        import glider_msgs  # noqa: F401
    except ImportError:
        root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
        build = os.environ.get("GLIDER_BUILD_DIR", os.path.join(root, "build"))
        sys.path.insert(0, os.path.join(build, "gen", "python"))
    import glider_msgs
    return glider_msgs


_msgs = _import_types()
import lcm  # noqa: E402

# Channel -> type, as in docs/lcm_channels.md.
CHANNEL_TYPES = {
    "GLIDER_TRUTH": _msgs.vehicle_state_t,
    "GLIDER_IMU": _msgs.imu_t,
    "GLIDER_PRESSURE": _msgs.pressure_t,
    "GLIDER_ACTUATORS": _msgs.actuators_t,
    "GLIDER_ESTIMATE": _msgs.estimate_t,
    "GLIDER_ESTIMATOR_HEALTH": _msgs.estimator_health_t,
    "GLIDER_MISSION": _msgs.mission_status_t,
    "GLIDER_SUPERVISOR_EVENT": _msgs.supervisor_event_t,
    "GLIDER_LOOP": _msgs.loop_stats_t,
    "GLIDER_GPS": _msgs.gps_t,
    "GLIDER_HEALTH": _msgs.health_t,
    "GLIDER_COMMAND": _msgs.command_t,
    "GLIDER_COMMAND_ACK": _msgs.command_ack_t,
    "GLIDER_TICK_INPUTS": _msgs.tick_inputs_t,
    "GLIDER_TICK_OUTPUTS": _msgs.tick_outputs_t,
    "GLIDER_RUN_CONFIG": _msgs.run_config_t,
}

# What plot_log.py draws; the estimate comes from GLIDER_TICK_OUTPUTS only when GLIDER_ESTIMATE is absent.
PLOTTED = {"GLIDER_TRUTH", "GLIDER_PRESSURE", "GLIDER_ACTUATORS", "GLIDER_ESTIMATE", "GLIDER_MISSION",
           "GLIDER_SUPERVISOR_EVENT", "GLIDER_LOOP", "GLIDER_GPS", "GLIDER_TICK_OUTPUTS"}
SPARSE = {"GLIDER_SUPERVISOR_EVENT", "GLIDER_GPS", "GLIDER_COMMAND_ACK", "GLIDER_RUN_CONFIG"}
MAX_PER_CHANNEL = 10000

_PART = re.compile(r"^(?P<stem>.*?)(?:\.(?P<index>\d+))?\.lcmlog$")


def log_parts(path):
    """The files of a run: a file is itself; a folder gives its *.lcmlog in rotation order."""
    if os.path.isfile(path):
        return [path]
    if not os.path.isdir(path):
        raise ValueError(f"{path}: no such file or folder")
    parts = []
    for name in os.listdir(path):
        m = _PART.match(name)
        if m and os.path.isfile(os.path.join(path, name)):
            parts.append((m.group("stem"), int(m.group("index") or 0), name))
    if not parts:
        raise ValueError(f"{path}: no *.lcmlog file in this folder")
    return [os.path.join(path, name) for _, _, name in sorted(parts)]


def sibling_parts(path):
    """Other parts of the same run beside a file run.lcmlog (run.1.lcmlog, ...)."""
    m = _PART.match(os.path.basename(path))
    if not m:
        return []
    folder = os.path.dirname(os.path.abspath(path))
    return [p for p in log_parts(folder) if _PART.match(os.path.basename(p)).group("stem") == m.group("stem")
            and os.path.abspath(p) != os.path.abspath(path)]


class _Thinned:
    """Every stride-th message of a channel; the stride doubles when twice `limit` are held."""

    def __init__(self, limit):
        self.limit, self.stride, self.seen, self.items = limit, 1, 0, []

    def wants_next(self):
        take = self.seen % self.stride == 0
        self.seen += 1
        return take

    def add(self, item):
        self.items.append(item)
        if self.limit and len(self.items) >= 2 * self.limit:
            self.items = self.items[::2]  # kept indices were multiples of stride, now of 2 * stride
            self.stride *= 2


class FlightLog:
    """messages[channel]: decoded messages by utime (thinned, see above); counts[channel]: events in
    the log; stride[channel]: the thinning kept one in stride; decode_errors[channel]: did not decode."""

    def __init__(self, path, channels=PLOTTED, max_per_channel=MAX_PER_CHANNEL):
        self.parts = log_parts(path)
        self.counts = {}
        self.decode_errors = {}
        self._wanted = set(channels)
        self._max = max_per_channel
        self._kept = {}
        for part in self.parts:
            self._read(part)
        self.messages = {c: sorted(k.items, key=lambda m: m.utime) for c, k in self._kept.items()}
        self.stride = {c: k.stride for c, k in self._kept.items()}
        utimes = [msgs[0].utime for msgs in self.messages.values() if msgs]
        if not utimes:
            raise ValueError(f"{path}: no glider message in the log ({', '.join(self.parts)})")
        self.t0_utime = min(utimes)

    def _read(self, part):
        try:
            log = lcm.EventLog(part, "r")
        except (OSError, IOError) as e:
            raise ValueError(f"{part}: cannot open as an LCM log: {e}") from e
        # The iterator ends at the last whole event, so a cut-off tail is left out by itself.
        for event in log:
            channel = event.channel
            self.counts[channel] = self.counts.get(channel, 0) + 1
            kind = CHANNEL_TYPES.get(channel)
            if kind is None or channel not in self._wanted:
                continue
            kept = self._kept.get(channel)
            if kept is None:
                kept = self._kept[channel] = _Thinned(0 if channel in SPARSE else self._max)
            if not kept.wants_next():
                continue
            try:
                kept.add(kind.decode(event.data))
            except Exception:  # any undecodable message is counted and dropped, whatever the cause
                self.decode_errors[channel] = self.decode_errors.get(channel, 0) + 1
        log.close()

    def has(self, channel):
        return bool(self.messages.get(channel))

    def t(self, channel):
        """Times [s] of a channel's messages from the start of the log."""
        return np.array([(m.utime - self.t0_utime) * 1e-6 for m in self.messages.get(channel, [])])

    def field(self, channel, name):
        """A field of every message of a channel as an array (N, or N x len for arrays)."""
        return np.array([getattr(m, name) for m in self.messages.get(channel, [])], dtype=float)

    def summary(self):
        def one(c):
            n = self.counts[c]
            if c not in self.messages:
                return f"{c} {n}" + ("" if c in CHANNEL_TYPES else " (unknown channel)")
            stride = self.stride.get(c, 1)
            return f"{c} {n}" + (f" (plotted 1 in {stride})" if stride > 1 else "")
        text = f"{len(self.parts)} part(s); events: " + ", ".join(one(c) for c in sorted(self.counts))
        if self.decode_errors:
            text += "; not decoded: " + ", ".join(f"{c} {n}" for c, n in sorted(self.decode_errors.items()))
        return text
