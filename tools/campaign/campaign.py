#!/usr/bin/env python3
"""HIL fault campaign (issue 13): N lockstep missions of gliderd per fault kind, each with a fault
drawn from a seeded generator, one Dask task per mission; one table of what the runtime did.

  tools/glider campaign --missions 50 --out runs/campaign
  tools/glider campaign --kinds leak,battery_sag --missions 5 --scheduler tcp://head:8786
  tools/glider campaign --jobqueue slurm --jobs 20 ...     (dask-jobqueue; SLURM or PBS)

Each task runs gliderd as a process with a timeout: a crash (signal, exit status) and a hang
(timeout, then SIGKILL) are rows of the table, never a stall of the campaign. After a mission the
task reads its LCM log (tools/campaign/analyse.py) and judges it against what the fault kind
expects (tools/campaign/faults.py). Writes OUT/campaign.csv (and .parquet with pyarrow),
OUT/campaign.png, and prints the table by fault kind. Exit status 0 when every mission went as
expected, 1 otherwise, 2 for bad arguments.

On a cluster the workers must see the same paths (gliderd, config, mission, OUT): a shared file
system. Command-channel faults use udpm:// with one port per mission (--lcm-port-base + index),
so missions on the same host do not hear each other.
"""
import argparse
import hashlib
import json
import os
import pathlib
import random
import re
import secrets
import subprocess
import sys
import time

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[1]
sys.path.insert(0, str(HERE))

import faults as fault_kinds  # noqa: E402


def build_dir():
    return pathlib.Path(os.environ.get("GLIDER_BUILD_DIR", ROOT / "build"))


def make_key(path):
    """A command key (64 hex digits, mode 600) for the campaign's runs."""
    path = pathlib.Path(path)
    if not path.exists():
        fd = os.open(path, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        with os.fdopen(fd, "w") as f:
            f.write(secrets.token_hex(32) + "\n")
    os.chmod(path, 0o600)
    return str(path)


def mission_config(base_config, out_dir, hil_seed):
    """The base config with absolute paths (it moves into the run folder) and the mission's HIL seed."""
    import yaml
    base = pathlib.Path(base_config).resolve()
    c = yaml.safe_load(base.read_text())
    for k in ("vehicle", "mission"):
        if k in c:
            c[k] = str((base.parent / c[k]).resolve())
    for sec, keys in (("security", ("key_file", "counter_file")), ("log", ("folder",))):
        for k in keys:
            if sec in c and k in c[sec]:
                c[sec][k] = str((base.parent / c[sec][k]).resolve())
    c.setdefault("hil", {})["seed"] = hil_seed
    p = pathlib.Path(out_dir) / "config.yaml"
    p.write_text(yaml.safe_dump(c, sort_keys=False))
    return str(p)


def plan_missions(kinds, n, seed, t_min, t_max):
    specs = []
    for kind in kinds:
        for i in range(n):
            # One generator per (seed, kind, i): a mission's draw does not depend on the others.
            h = hashlib.sha256(f"{seed}:{kind}:{i}".encode()).digest()
            rng = random.Random(int.from_bytes(h[:8], "little"))
            fault, expected = fault_kinds.draw(kind, rng, t_min, t_max)
            specs.append({"kind": kind, "index": i, "name": f"{kind}-{i:03d}", "fault": fault,
                          "expected": expected, "hil_seed": rng.randint(1, 2**31 - 1)})
    for j, s in enumerate(specs):
        s["global_index"] = j
    return specs


def run_mission(spec, opts):
    """One Dask task: gliderd in lockstep with one fault, then the judgement of its log. Never raises."""
    import yaml
    sys.path.insert(0, str(HERE))
    sys.path.insert(0, opts["gen_python"])
    import analyse

    out = pathlib.Path(opts["out"]) / "runs" / spec["name"]
    out.mkdir(parents=True, exist_ok=True)
    for p in out.glob("*.lcmlog"):
        p.unlink()
    kind = spec["kind"]
    params = spec["fault"].get("params", {})
    cfg = mission_config(opts["config"], out, spec["hil_seed"])
    mission = opts["mission"]
    url = f"udpm://239.255.76.67:{opts['lcm_port_base'] + spec['global_index']}?ttl=0"
    bad_file = None
    if kind in ("config_error", "mission_error"):
        import file_errors
        if kind == "mission_error":
            mission = str(out / "mission.yaml")
            pathlib.Path(mission).write_text(pathlib.Path(opts["mission"]).read_text())
        bad_file = cfg if kind == "config_error" else mission
        text, what = file_errors.mutate(pathlib.Path(bad_file).read_text(), params["mutation"],
                                        random.Random(params["pick"]))
        pathlib.Path(bad_file).write_text(text)
        spec["fault"]["params"]["what"] = what
    cmd = [opts["gliderd"], "--config", cfg, "--hil", "--lockstep", "--mission", mission,
           "--key", opts["key"], "--out", str(out), "--lcm-url", url, "--linger", str(opts["linger"])]
    if kind not in fault_kinds.RUNNER_KINDS:
        (out / "faults.yaml").write_text(yaml.safe_dump({"faults": [spec["fault"]]}, sort_keys=False))
        cmd += ["--faults", str(out / "faults.yaml")]
    if opts["duration"] > 0:
        cmd += ["--duration", str(opts["duration"])]
    if opts["max_sim_s"] > 0:
        cmd += ["--max-duration", str(opts["max_sim_s"])]
    row = {"mission": spec["name"], "kind": spec["kind"], "expected": spec["expected"],
           "at_s": spec["fault"]["at_s"], "duration_s": spec["fault"]["duration_s"],
           "params": yaml.safe_dump(spec["fault"].get("params", {}), default_flow_style=True).strip(),
           "hil_seed": spec["hil_seed"]}
    t_start = time.monotonic()
    stdout = stderr = ""
    rc = None
    hung = False
    flooder = None
    preexec = None
    if kind == "lcm_flood":
        env = dict(os.environ, PYTHONPATH=opts["gen_python"])
        flooder = subprocess.Popen([sys.executable, str(HERE / "flood.py"), url, str(params["rate_hz"])],
                                   stdout=subprocess.PIPE, text=True, env=env)
    elif kind == "disk_full":
        import resource
        limit = int(params["file_bytes"])
        preexec = lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))  # noqa: E731
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=opts["timeout"], preexec_fn=preexec)
        rc, stdout, stderr = p.returncode, p.stdout, p.stderr
    except subprocess.TimeoutExpired as e:  # subprocess.run has killed it (SIGKILL)
        hung = True
        stdout = e.stdout.decode() if isinstance(e.stdout, bytes) else (e.stdout or "")
        stderr = e.stderr.decode() if isinstance(e.stderr, bytes) else (e.stderr or "")
    flood_sent = None
    if flooder is not None:
        flooder.terminate()
        try:
            flood_sent = int((flooder.communicate(timeout=10)[0] or "0").strip() or 0)
        except (subprocess.TimeoutExpired, ValueError):
            flooder.kill()
            flooder.communicate()
    row["wall_s"] = round(time.monotonic() - t_start, 2)
    row["exit_code"] = rc
    row["hung"] = hung
    row["crashed"] = (not hung) and rc != 0
    row["signal"] = -rc if rc is not None and rc < 0 else 0
    (out / "stdout.txt").write_text(stdout)
    (out / "stderr.txt").write_text(stderr)
    m = re.search(r"fault 0 \S+ applied utime=(\d+)", stderr)
    fault_utime = int(m.group(1)) if m else None
    row["fault_applied"] = fault_utime is not None
    if kind in fault_kinds.RUNNER_KINDS:
        return finish_runner_kind(row, spec, opts, out, rc, hung, stdout, stderr, flood_sent, bad_file)
    m = re.search(r"simulated time\s+([0-9.]+) s", stdout)
    run_seconds = float(m.group(1)) if m else None
    row["run_s"] = run_seconds
    # The cap: the mission could not end (e.g. a vehicle that cannot surface) in max_sim_s.
    row["capped"] = bool(run_seconds is not None and opts["max_sim_s"] > 0 and run_seconds >= opts["max_sim_s"] - 0.05)
    log = analyse.read_log(str(out))
    row.update(analyse.judge(spec["kind"], spec["expected"], fault_utime, log, run_seconds))
    return finish_row(row, opts, out, hung, stderr)


def finish_row(row, opts, out, hung, stderr):
    """The verdict every mission shares (ran, not hung or crashed, the fault applied and in a complete
    log), the stderr of a crash, and the logs kept as --keep says."""
    row["as_expected"] = bool(row["as_expected"] and not hung and not row["crashed"] and row["fault_applied"]
                              and row["log_complete"] and row["fault_in_log"])
    row["stderr_tail"] = " | ".join(stderr.strip().splitlines()[-2:])[:300] if (hung or row["crashed"]) else ""
    if opts["keep"] == "none" or (opts["keep"] == "failed" and row["as_expected"]):
        for p in out.glob("*.lcmlog"):
            p.unlink()
    return row


def summary_end(stdout):
    """(mode, depth m) from the `end` line of gliderd's HIL run summary, or None."""
    m = re.search(r"^\s+end\s+(\w+), depth (-?[0-9.]+) m", stdout, re.M)
    return (m.group(1), float(m.group(2))) if m else None


def finish_runner_kind(row, spec, opts, out, rc, hung, stdout, stderr, flood_sent, bad_file):
    """The verdict for the kinds the runner makes around gliderd (faults.RUNNER_KINDS)."""
    import analyse
    kind = spec["kind"]
    row["params"] = str(spec["fault"].get("params", {}))[:200]
    m = re.search(r"simulated time\s+([0-9.]+) s", stdout)
    run_seconds = float(m.group(1)) if m else None
    row["run_s"] = run_seconds
    row["capped"] = bool(run_seconds is not None and opts["max_sim_s"] > 0 and run_seconds >= opts["max_sim_s"] - 0.05)
    if kind in ("config_error", "mission_error"):
        # Refused before anything moves: exit 2, the file named, no flight log.
        row["crashed"] = (not hung) and rc not in (0, 2)
        row["fault_applied"] = True
        row["refused"] = rc == 2 and bad_file in stderr
        logs = analyse.log_files(str(out))
        row.update({"abort_taken": False, "detect_s": None, "abort_s": None, "abort_after_detect_s": None,
                    "surfaced": True, "log_complete": not logs, "fault_in_log": True, "final_mode": "refused",
                    "abort_condition": "", "detect_condition": "", "log_error": "",
                    "what": spec["fault"]["params"].get("what", "")})
        row["as_expected"] = bool(row["refused"] and not logs and not hung)
        row["stderr_tail"] = " | ".join(stderr.strip().splitlines()[-2:])[:300]
        return row
    log = analyse.read_log(str(out))
    row.update(analyse.judge(kind, spec["expected"], None, log, run_seconds))
    if kind == "lcm_flood":
        # Applied: the flooder sent; in the log: its messages (the first of each second's refusals).
        row["flood_sent"] = flood_sent
        row["fault_applied"] = bool(flood_sent)
        row["fault_in_log"] = log["commands_logged"] > 0
        row["commands_as_expected"] = row["commands_accepted"] == 0 and row["commands_refused"] >= 1
        row["as_expected"] = bool(row["as_expected"] and row["commands_as_expected"])
    else:  # disk_full: the run flies on; every file reads; the losses are counted, not hidden
        m = re.search(r"(\d+) records dropped", stdout)
        dropped = int(m.group(1)) if m else None
        row["log_dropped"] = dropped
        row["fault_applied"] = True
        limit = int(spec["fault"]["params"]["file_bytes"])
        # A file that reached the limit is where the fault acted (EFBIG); then the runtime must
        # have counted what it lost. A log that stayed under the limit met no fault.
        row["disk_full_hit"] = log["max_file_bytes"] >= limit
        row["fault_in_log"] = bool(dropped) if row["disk_full_hit"] else True
        row["log_complete"] = not log["read_error"]
        # The log has gaps by design here: the end of the run is what gliderd's summary says.
        end = summary_end(stdout)
        if end is not None:
            row["final_mode"], row["final_depth_m"] = end
            row["surfaced"] = end[1] < analyse.SURFACED_DEPTH_M
            ok = row["final_mode"] == "complete" and row["surfaced"] and not row["abort_taken"]
            row["as_expected"] = bool(ok and not row["tripped_before_fault"])
    return finish_row(row, opts, out, hung, stderr)


def make_client(args):
    """A Dask client: --scheduler ADDRESS, --jobqueue slurm|pbs, or a LocalCluster on this machine."""
    from dask.distributed import Client, LocalCluster
    if args.scheduler:
        return Client(args.scheduler), None
    if args.jobqueue:
        import dask_jobqueue  # only when asked: pip install dask-jobqueue
        cls = {"slurm": dask_jobqueue.SLURMCluster, "pbs": dask_jobqueue.PBSCluster}[args.jobqueue]
        cluster = cls(cores=1, processes=1, memory="1GB", walltime="01:00:00")
        cluster.scale(jobs=args.jobs)
        return Client(cluster), cluster
    cluster = LocalCluster(n_workers=args.workers if args.processes else 1,
                           threads_per_worker=1 if args.processes else args.workers,
                           processes=args.processes, dashboard_address=None)
    return Client(cluster), cluster


def summarise(df):
    import pandas as pd
    g = df.groupby("kind", sort=False)

    def fmax(s):
        s = pd.to_numeric(s, errors="coerce").dropna()
        return round(float(s.max()), 2) if len(s) else None

    def fmed(s):
        s = pd.to_numeric(s, errors="coerce").dropna()
        return round(float(s.median()), 2) if len(s) else None

    t = pd.DataFrame({
        "runs": g.size(),
        "crash": g["crashed"].sum(),
        "hang": g["hung"].sum(),
        "capped": g["capped"].sum(),
        "abort_exp": g["expected"].apply(lambda s: int((s == "abort").sum())),
        "abort_taken": g["abort_taken"].sum(),
        "detect_med_s": g["detect_s"].apply(fmed),
        "detect_max_s": g["detect_s"].apply(fmax),
        "abort_after_det_max_s": g["abort_after_detect_s"].apply(fmax),
        "surfaced": g["surfaced"].sum(),
        "log_ok": g["log_complete"].sum(),
        "fault_logged": g["fault_in_log"].sum(),
        "as_expected": g["as_expected"].sum(),
    })
    for c in ("crash", "hang", "capped", "abort_taken", "surfaced", "log_ok", "fault_logged", "as_expected"):
        t[c] = t[c].astype(int)
    return t


def plot(df, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd
    kinds = list(dict.fromkeys(df["kind"]))
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(14, 0.35 * len(kinds) + 2.5))
    y = range(len(kinds))
    frac = lambda col: [df[df.kind == k][col].astype(bool).mean() for k in kinds]
    a1.barh([i + 0.2 for i in y], frac("as_expected"), 0.4, label="as expected")
    a1.barh([i - 0.2 for i in y], frac("surfaced"), 0.4, label="surfaced")
    a1.set_yticks(list(y), kinds)
    a1.set_xlim(0, 1)
    a1.set_xlabel("fraction of missions")
    a1.legend(loc="lower right")
    a1.invert_yaxis()
    for i, k in enumerate(kinds):
        d = pd.to_numeric(df[df.kind == k]["detect_s"], errors="coerce").dropna()
        a2.plot(d, [i] * len(d), "o", ms=4, alpha=0.6, color="C0")
        a = pd.to_numeric(df[df.kind == k]["abort_s"], errors="coerce").dropna()
        a2.plot(a, [i + 0.15] * len(a), "x", ms=4, alpha=0.6, color="C3")
    a2.plot([], [], "o", color="C0", label="first trip after the fault")
    a2.plot([], [], "x", color="C3", label="abort")
    a2.set_yticks(list(y), kinds)
    a2.invert_yaxis()
    a2.set_xscale("symlog", linthresh=1.0)
    tmax = pd.to_numeric(df["abort_s"], errors="coerce").max()
    a2.set_xlim(0.0, max(20.0, 1.5 * tmax) if tmax == tmax else 20.0)
    a2.set_xlabel("time from fault [s]")
    a2.legend(loc="lower right")
    fig.suptitle(f"HIL fault campaign: {len(df)} missions")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def parse_args(argv):
    b = build_dir()
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gliderd", default=str(b / "firmware" / "gliderd"))
    ap.add_argument("--config", default=str(ROOT / "firmware" / "config" / "hil.yaml"))
    ap.add_argument("--mission", default=str(ROOT / "tests" / "firmware" / "data" / "test_mission.yaml"))
    ap.add_argument("--kinds", default=",".join(fault_kinds.LOCKSTEP_KINDS),
                    help="comma-separated fault kinds (default: every lockstep kind)")
    ap.add_argument("--missions", type=int, default=5, help="missions per kind")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--fault-window", default="30,700", help="fault time drawn in [A,B] s after the start")
    ap.add_argument("--out", default=str(ROOT / "runs" / "campaign"))
    ap.add_argument("--timeout", type=float, default=180.0, help="per mission, wall seconds: longer is a hang")
    ap.add_argument("--duration", type=float, default=0.0, help="cap each mission (simulated s; 0: to its end)")
    ap.add_argument("--max-sim-s", type=float, default=2400.0,
                    help="stop a mission that has not ended after this many simulated s (0: no cap)")
    ap.add_argument("--linger", type=float, default=10.0, help="simulated s gliderd runs on after the end")
    ap.add_argument("--workers", type=int, default=os.cpu_count() or 2)
    ap.add_argument("--threads", dest="processes", action="store_false",
                    help="LocalCluster with threads in one process (quicker to start) instead of processes")
    ap.add_argument("--scheduler", help="address of an existing Dask scheduler (tcp://host:8786)")
    ap.add_argument("--jobqueue", choices=["slurm", "pbs"], help="start workers as batch jobs (dask-jobqueue)")
    ap.add_argument("--jobs", type=int, default=10, help="--jobqueue: number of jobs")
    ap.add_argument("--lcm-port-base", type=int, default=20000 + (os.getpid() % 200) * 100)
    ap.add_argument("--keep", choices=["all", "failed", "none"], default="failed", help="which logs to keep")
    ap.add_argument("--list", action="store_true", help="print the fault kinds and exit")
    a = ap.parse_args(argv)
    kinds = [k for k in a.kinds.split(",") if k]
    bad = [k for k in kinds if k not in fault_kinds.KINDS]
    if bad:
        ap.error(f"unknown fault kind(s): {', '.join(bad)} (known: {', '.join(fault_kinds.KINDS)})")
    rt = [k for k in kinds if k in fault_kinds.REALTIME_ONLY]
    if rt:
        ap.error(f"{', '.join(rt)}: real time only (the campaign runs lockstep, where no tick has a deadline)")
    a.kinds = kinds
    try:
        a.t_min, a.t_max = (float(x) for x in a.fault_window.split(","))
    except ValueError:
        ap.error("--fault-window: two numbers A,B")
    if not (0 <= a.t_min <= a.t_max) or a.missions < 1 or a.workers < 1:
        ap.error("need 0 <= A <= B, --missions >= 1, --workers >= 1")
    if not a.list and not os.access(a.gliderd, os.X_OK):
        ap.error(f"--gliderd {a.gliderd}: not an executable (tools/glider build)")
    return a


def run_campaign(a):
    import pandas as pd
    out = pathlib.Path(a.out).resolve()
    out.mkdir(parents=True, exist_ok=True)
    opts = {"gliderd": str(pathlib.Path(a.gliderd).resolve()), "config": str(pathlib.Path(a.config).resolve()),
            "mission": str(pathlib.Path(a.mission).resolve()), "key": make_key(out / "command.key"),
            "out": str(out), "timeout": a.timeout, "duration": a.duration, "max_sim_s": a.max_sim_s, "linger": a.linger,
            "lcm_port_base": a.lcm_port_base, "keep": a.keep,
            "gen_python": str(build_dir() / "gen" / "python")}
    specs = plan_missions(a.kinds, a.missions, a.seed, a.t_min, a.t_max)
    t0 = time.monotonic()
    client, cluster = make_client(a)
    try:
        from dask.distributed import as_completed
        # Round robin over the kinds: a campaign stopped early has some missions of every kind.
        order = sorted(specs, key=lambda s: (s["index"], s["global_index"]))
        futs = [client.submit(run_mission, s, opts, key=f"mission-{s['name']}-{a.seed}", pure=False) for s in order]
        rows = []
        # Each row as it comes (one JSON line): a campaign stopped early keeps what it ran.
        with open(out / "campaign.partial.jsonl", "w") as partial:
            for f in as_completed(futs):
                rows.append(f.result())
                partial.write(json.dumps(rows[-1], default=str) + "\n")
                partial.flush()
                print(f"[campaign] {len(rows)}/{len(specs)} {rows[-1]['mission']}: "
                      f"{'ok' if rows[-1]['as_expected'] else 'NOT as expected'}", file=sys.stderr, flush=True)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    wall = time.monotonic() - t0
    order = {s["name"]: s["global_index"] for s in specs}
    df = pd.DataFrame(rows).sort_values("mission", key=lambda c: c.map(order)).reset_index(drop=True)
    df.to_csv(out / "campaign.csv", index=False)
    try:
        df.to_parquet(out / "campaign.parquet", index=False)
    except ImportError:
        pass
    table = summarise(df)
    table.to_csv(out / "campaign_by_kind.csv")
    plot(df, out / "campaign.png")
    with pd.option_context("display.width", 200, "display.max_columns", 30):
        print(table.to_string())
    print(f"\n{len(df)} missions in {wall:.0f} s wall; {int(df['as_expected'].sum())} as expected; "
          f"table {out / 'campaign.csv'}, plot {out / 'campaign.png'}")
    bad = df[~df["as_expected"].astype(bool)]
    for _, r in bad.iterrows():
        print(f"  not as expected: {r['mission']} ({r['expected']}): abort={r['abort_taken']} "
              f"({r['abort_condition']}) surfaced={r['surfaced']} mode={r['final_mode']} "
              f"log_complete={r['log_complete']} rc={r['exit_code']} hung={r['hung']} {r['stderr_tail']}")
    return df


def main(argv=None):
    a = parse_args(sys.argv[1:] if argv is None else argv)
    if a.list:
        for k in fault_kinds.KINDS:
            print(k + ("  (real time only)" if k in fault_kinds.REALTIME_ONLY else ""))
        return 0
    df = run_campaign(a)
    return 0 if bool(df["as_expected"].all()) else 1


if __name__ == "__main__":
    sys.exit(main())
