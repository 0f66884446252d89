#!/usr/bin/env python3
"""Log durability under SIGKILL: N real-time HIL runs of gliderd, each killed (SIGKILL) at a random
moment; every flight log must open and read, and the newest tick in it must be within about one
second (log.flush_interval_s) of the kill. Prints the figure and writes durability.csv.

Both clocks are CLOCK_MONOTONIC: the log's event timestamps (gliderd's tick utime at real time) and
Python's time.monotonic() at the kill.

  tools/glider durability [--kills 100] [--min-s 2] [--max-s 12] [--seed 1]
"""
import argparse
import csv
import os
import pathlib
import random
import signal
import subprocess
import sys
import time


def last_tick_us(log_dir):
    """(newest GLIDER_TICK_INPUTS timestamp in us or None, events read, error string)."""
    import lcm
    parts = sorted(pathlib.Path(log_dir).glob("*.lcmlog"))
    last, n, err = None, 0, ""
    for p in parts:
        try:
            log = lcm.EventLog(str(p), "r")
            for ev in log:
                n += 1
                if ev.channel == "GLIDER_TICK_INPUTS":
                    last = ev.timestamp if last is None else max(last, ev.timestamp)
            log.close()
        except Exception as e:  # a torn last event ends the read; what came before counts
            err = f"{p.name}: {type(e).__name__}: {e}"
    return last, n, err


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gliderd", required=True)
    ap.add_argument("--config", required=True, help="the bench config (firmware/config/hil.yaml)")
    ap.add_argument("--key", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--kills", type=int, default=100)
    ap.add_argument("--min-s", type=float, default=2.0, help="earliest kill after the start [s]")
    ap.add_argument("--max-s", type=float, default=12.0, help="latest kill after the start [s]")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--lcm-port", type=int, default=7700 + os.getpid() % 1000)
    a = ap.parse_args(argv)
    if a.kills < 1 or not (0.5 <= a.min_s <= a.max_s):
        ap.error("--kills >= 1 and 0.5 <= --min-s <= --max-s")
    rng = random.Random(a.seed)
    out = pathlib.Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for i in range(a.kills):
        d = out / f"kill-{i:03d}"
        d.mkdir(exist_ok=True)
        for p in d.glob("*.lcmlog"):
            p.unlink()
        after = rng.uniform(a.min_s, a.max_s)
        cmd = [a.gliderd, "--config", a.config, "--hil", "--realtime", "--out", str(d), "--key", a.key,
               "--lcm-url", f"udpm://239.255.76.67:{a.lcm_port}?ttl=0", "--duration", str(a.max_s + 30), "--quiet"]
        with open(d / "stderr.txt", "w") as err:
            p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=err)
            time.sleep(after)
            killed_at = time.monotonic()
            p.send_signal(signal.SIGKILL)
            p.wait()
        last, n, read_err = last_tick_us(d)
        lost = killed_at - last * 1e-6 if last is not None else None
        rows.append({"run": i, "kill_after_s": round(after, 3), "events": n, "readable": last is not None,
                     "lost_s": None if lost is None else round(lost, 4), "read_error": read_err})
        print(f"kill {i + 1}/{a.kills} at {after:5.2f} s: {n} events, "
              f"{'unreadable' if lost is None else f'{lost:.3f} s lost'}", flush=True)
        for q in d.glob("*.lcmlog"):
            q.unlink()  # the figure is what counts; 100 logs would fill the disk
    with open(out / "durability.csv", "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    lost = sorted(r["lost_s"] for r in rows if r["lost_s"] is not None)
    unreadable = sum(1 for r in rows if not r["readable"])
    if lost:
        p50 = lost[len(lost) // 2]
        p99 = lost[min(len(lost) - 1, int(0.99 * len(lost)))]
        print(f"durability: {len(rows)} SIGKILLs, {unreadable} logs unreadable; data lost before the kill: "
              f"median {p50:.3f} s, p99 {p99:.3f} s, max {lost[-1]:.3f} s, min {lost[0]:.3f} s -> {out}/durability.csv")
    ok = unreadable == 0 and lost and lost[-1] <= 1.5
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
