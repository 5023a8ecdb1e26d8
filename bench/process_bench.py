#!/usr/bin/env python3
"""Whole-process benchmark of shadescan: what a kiosk operator would time with a stopwatch.

Prints one Markdown table, every figure the median of --runs runs (default 5): cold start, the
CLI's `reconstruct` of a 640x480 JPEG and PNG per mode, the pipeline per stage at 640x480 and
1080p (from the Google Benchmark, build/bench/shadescan_bench), the daemon's replay throughput at
1 worker and at one per core, and the daemon's RSS after 1,000 and 10,000 frames.

    python3 bench/process_bench.py [--build build] [--runs 5] [--rss-frames 1000,10000]

Timings are wall time on whatever else the machine is doing: run it on a quiet machine.
"""
import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

MODES = ["paper", "value", "gray", "tsai-shah", "color-sfs"]
STAGES = ["Contour", "Vertices", "Mesh", "Intensity", "FlatRegions", "Cutting", "MedianSmooth",
          "BuildModel", "ColorSfs"]


def wall_ms(cmd, runs, env=None):
    times = []
    for _ in range(runs):
        start = time.perf_counter()
        r = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
        times.append((time.perf_counter() - start) * 1000)
        if r.returncode != 0:
            sys.exit(f"process_bench: {' '.join(map(str, cmd))} failed: {r.stderr.decode()}")
    return statistics.median(times)


def stage_times(build, runs):
    """{(stage, size): median cpu ms} from the Google Benchmark's repetitions."""
    bench = build / "bench" / "shadescan_bench"
    out = subprocess.run([bench, "--benchmark_format=json", f"--benchmark_repetitions={runs}",
                          "--benchmark_filter=BM_(" + "|".join(STAGES) + "|Reconstruct)/"],
                         capture_output=True, check=True, text=True).stdout
    per = {}
    for b in json.loads(out)["benchmarks"]:
        if b.get("run_type") != "iteration":
            continue
        name = b["run_name"].split("/")
        key = (name[0][3:], name[1]) + ((name[2],) if name[0] == "BM_Reconstruct" else ())
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0}[b["time_unit"]]
        per.setdefault(key, []).append(b["cpu_time"] * scale)
    return {k: statistics.median(v) for k, v in per.items()}


def daemon_config(frames, spool, workers, loop):
    return (f'[source]\nkind = "replay"\npath = "{frames}"\nfps = 0\nloop = {loop}\n'
            f'[pipeline]\nworkers = {workers}\n[output]\nspool = "{spool}"\nkeep = 100\n')


def replay_fps(build, frames, n_frames, workers, loop, runs, work):
    rates = []
    for i in range(runs):
        spool = work / f"spool-{workers}-{i}"
        cfg = work / f"replay-{workers}.toml"
        cfg.write_text(daemon_config(frames, spool, workers, loop))
        start = time.perf_counter()
        subprocess.run([build / "daemon" / "shadescand", "--config", cfg], check=True,
                       stderr=subprocess.DEVNULL)
        rates.append(n_frames / (time.perf_counter() - start))
        shutil.rmtree(spool, ignore_errors=True)
    return statistics.median(rates)


def rss_after(build, frames, counts, work):
    """RSS (MiB) of one daemon replaying forever, read when `counts` frames are published."""
    spool = work / "spool-rss"
    cfg = work / "rss.toml"
    cfg.write_text(daemon_config(frames, spool, 0, 0))
    daemon = subprocess.Popen([build / "daemon" / "shadescand", "--config", cfg],
                              stderr=subprocess.DEVNULL)
    found = {}
    try:
        for count in counts:
            while True:
                try:
                    published = json.loads((spool / "status.json").read_text())["frames_published"]
                except (OSError, ValueError, KeyError):
                    published = 0
                if published >= count:
                    break
                if daemon.poll() is not None:
                    sys.exit("process_bench: the daemon stopped during the RSS run")
                time.sleep(0.05)
            for line in Path(f"/proc/{daemon.pid}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    found[count] = int(line.split()[1]) / 1024
    finally:
        daemon.terminate()
        daemon.wait()
    return found


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build")
    parser.add_argument("--runs", type=int, default=5)
    parser.add_argument("--rss-frames", default="1000,10000")
    args = parser.parse_args()
    build = Path(args.build).resolve()
    cli = build / "cli" / "shadescan"
    rows = []
    with tempfile.TemporaryDirectory(prefix="shadescan-bench-") as tmp:
        work = Path(tmp)
        png, jpg = work / "dome.png", work / "dome.jpg"
        for picture in (png, jpg):
            subprocess.run([cli, "synth", "lettered-dome", "-o", picture, "--size", "640x480"],
                           check=True)
        rows.append(("cold start: `shadescan --version`", wall_ms([cli, "--version"], args.runs)))
        rows.append(("cold start: `shadescand --version`",
                     wall_ms([build / "daemon" / "shadescand", "--version"], args.runs)))
        for mode in MODES:
            for picture, kind in ((jpg, "JPEG"), (png, "PNG")):
                rows.append((f"`reconstruct` 640x480 {kind}, `{mode}`, whole process",
                             wall_ms([cli, "reconstruct", picture, "-o", work / "m.om", "--mode",
                                      mode], args.runs)))
        stages = stage_times(build, args.runs)
        for stage in STAGES:
            for size in ("480", "1080"):
                if (stage, size) in stages:
                    rows.append((f"pipeline stage {stage}, {size}p (ms CPU, one core)",
                                 stages[(stage, size)]))
        for index, mode in enumerate(["paper", "value", "color-sfs"]):  # the bench's kModes
            for size in ("480", "1080"):
                key = ("Reconstruct", size, str(index))
                if key in stages:
                    rows.append((f"pipeline whole, `{mode}`, {size}p (ms CPU, one core)",
                                 stages[key]))
        frames = work / "frames"
        frames.mkdir()
        scenes = ["lettered-dome", "sphere-plate", "vase", "patches", "concave", "two-objects"]
        for i, scene in enumerate(scenes * 3 + scenes[:2]):  # 20 frames, played 10 times
            subprocess.run([cli, "synth", scene, "-o", frames / f"f{i:02}.png", "--size",
                            "640x480"], check=True)
        cores = len(os.sched_getaffinity(0))
        one = replay_fps(build, frames, 200, 1, 10, args.runs, work)
        many = replay_fps(build, frames, 200, cores, 10, args.runs, work)
        rows.append(("daemon replay, 200 frames 640x480, `workers = 1` (frames/s)", one))
        rows.append((f"daemon replay, 200 frames 640x480, `workers = {cores}` (frames/s)", many))
        rows.append((f"speed-up of {cores} workers over 1 (x)", many / one))
        counts = [int(c) for c in args.rss_frames.split(",")]
        found = rss_after(build, frames, counts, work)
        for count, rss in found.items():
            rows.append((f"daemon RSS after {count} frames (MiB)", rss))
        if len(counts) == 2 and all(c in found for c in counts):
            rows.append((f"RSS growth from {counts[0]} to {counts[1]} frames (%)",
                         100 * (found[counts[1]] / found[counts[0]] - 1)))
    print("| measure | median |")
    print("|---|---|")
    for name, value in rows:
        unit = "" if "(" in name else " ms"
        print(f"| {name} | {value:.2f}{unit} |")


if __name__ == "__main__":
    main()
