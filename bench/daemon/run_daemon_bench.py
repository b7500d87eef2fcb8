#!/usr/bin/python3
"""footingd on the simulated HAL: scan-to-CAN latency, memory and CPU (issue #9).

Runs footingd twice (SCHED_FIFO as on the robot unless --no-realtime) from configurations
derived from platform/packaging/examples/sim.yaml
(a standing scene, the simulated Hokuyo at its 40 scans/s, the simulated camera at
30 frames/s with camera_source: still):

  camera      camera-guided segmentation (Felzenszwalb on the camera thread)
  camera-half the same with perception.segment_scale 0.5 (a half-size copy segmented; issue
              #17), only when --runs names it
  laser-only  the baseline: camera.enabled false, same everything else

Per run, after a warm-up and over a measured interval of --seconds:
  - latency p50/p99/max (ms) from footingd's `site=pipeline.summary` line at SIGINT
    (footingd's histogram covers the whole run, warm-up included);
  - VmRSS (median of 1 s samples over the interval) and VmHWM just before SIGINT, also
    less the simulated Hokuyo's short history of sent scans (simulation memory), and
    footing-world-scan's memory (the simulated world in a process of its own);
  - CPU: utime+stime of every thread (/proc/PID/task/*/stat) at the start and the end of
    the interval, as a fraction of one core; "daemon" = every thread except "sim-hokuyo"
    (the simulated sensor's ray casting). The simulated camera's still and its YUYV
    encoding (done once, reused while the still is unchanged) run on "footing-camera" and
    are counted against the daemon.

Each figure is reported as a ratio against its target (p99 <= 20 ms, memory <= 64 MB,
daemon threads <= 0.5 core, the camera thread footing-camera <= 0.12 core at 10 segmented
frames/s, issue #17) and the camera run against the laser-only baseline measured
in the same invocation (the machine is shared and noisy). Exit status: 0 when every run
produced its figures (targets are reported, not enforced), 1 when footingd failed, did
not exit 0 at SIGINT or printed no summary line, 2 for bad usage.
"""

import argparse
import json
import os
import re
import shlex
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

TARGET_P99_MS = 20.0
TARGET_MEM_MB = 64.0
TARGET_DAEMON_CORES = 0.5
TARGET_CAMERA_THREAD_CORES = 0.12  # issue #17, at perception.segment_fps 10
RUN_NAMES = ("camera", "camera-half", "laser-only")
SIM_THREADS = {"sim-hokuyo"}
HERE = Path(__file__).resolve().parent
REPO = HERE.parent.parent
DEFAULT_BASE = REPO / "platform" / "packaging" / "examples" / "sim.yaml"
CLK_TCK = os.sysconf("SC_CLK_TCK")


class BenchError(Exception):
    pass


# ---------------------------------------------------------------- configurations

def derive_config(base_path, variant, scene, fps, camera_timeout_ms, link, training, realtime=True,
                  segment_scale=1.0):
    """The base configuration with the benchmark's overrides, as a dict."""
    try:
        import yaml  # python3-yaml (Debian) / PyYAML
    except ImportError as e:
        raise BenchError("PyYAML is needed to derive the configurations (apt install python3-yaml)") from e
    with open(base_path, encoding="utf-8") as f:
        c = yaml.safe_load(f)
    base_dir = Path(base_path).resolve().parent
    cam = c.setdefault("camera", {})
    # The temporary file lives elsewhere: relative paths become absolute.
    calib = cam.get("calibration_file")
    if calib and not os.path.isabs(calib):
        cam["calibration_file"] = str(base_dir / calib)
    cam["fps"] = fps
    cam["enabled"] = variant == "camera"
    c.setdefault("health", {})["camera_timeout_ms"] = camera_timeout_ms
    if segment_scale != 1.0:
        c.setdefault("perception", {})["segment_scale"] = segment_scale
    c.setdefault("logging", {})["level"] = "info"
    c["logging"]["sink"] = "stderr"
    sim = c.setdefault("sim", {})
    sim["scene"] = scene
    sim["camera_source"] = "still"
    sim["laser_link"] = link
    if training is not None:
        sim["training_per_material"] = training
    c.pop("record", None)
    if realtime:
        # As on the robot (robot.yaml): SCHED_FIFO for the acquisition threads and the
        # loop, so the figures are the daemon's, not the shared machine's other load.
        c["realtime"] = {"enabled": True,
                         "threads": {"laser": {"priority": 80}, "pipeline": {"priority": 60},
                                     "camera": {"priority": 40}}}
    return c, yaml.safe_dump(c, sort_keys=False)


# ---------------------------------------------------------------- /proc readers

def read_status(pid):
    out = {}
    with open(f"/proc/{pid}/status", encoding="ascii", errors="replace") as f:
        for line in f:
            k, _, v = line.partition(":")
            if k in ("VmRSS", "VmHWM", "RssAnon", "RssFile", "RssShmem", "Threads"):
                out[k] = int(v.split()[0])  # kB, or a count
    return out


def read_threads(pid):
    """{tid: (comm, utime+stime ticks)} of every live thread of pid."""
    res = {}
    task = f"/proc/{pid}/task"
    for tid in os.listdir(task):
        try:
            with open(f"{task}/{tid}/stat", encoding="ascii", errors="replace") as f:
                s = f.read()
        except OSError:  # the thread ended meanwhile
            continue
        lp, rp = s.index("("), s.rindex(")")
        comm = s[lp + 1:rp]
        fields = s[rp + 2:].split()  # fields[0] is field 3 (state)
        res[int(tid)] = (comm, int(fields[11]) + int(fields[12]))  # fields 14, 15
    return res


def read_process_ticks(pid):
    with open(f"/proc/{pid}/stat", encoding="ascii", errors="replace") as f:
        s = f.read()
    fields = s[s.rindex(")") + 2:].split()
    return int(fields[11]) + int(fields[12])


def loadavg():
    with open("/proc/loadavg", encoding="ascii") as f:
        a = f.read().split()
    return [float(a[0]), float(a[1]), float(a[2])]


# ---------------------------------------------------------------- logfmt

LOGFMT = re.compile(r'(\w+)=("(?:[^"\\]|\\.)*"|\S+)')


def logfmt(line):
    d = {}
    for k, v in LOGFMT.findall(line):
        d[k] = v[1:-1] if v.startswith('"') else v
    return d


class StderrReader(threading.Thread):
    """Keeps footingd's stderr (so the pipe never fills) and signals the first line
    matching `ready`."""

    def __init__(self, stream, log_path, ready):
        super().__init__(daemon=True)
        self.stream, self.ready_re = stream, ready
        self.lines = []
        self.ready = threading.Event()
        self.ready_at = None
        self.log = open(log_path, "w", encoding="utf-8")

    def run(self):
        for raw in self.stream:
            line = raw.decode("utf-8", "replace").rstrip("\n")
            self.lines.append(line)
            self.log.write(line + "\n")
            if not self.ready.is_set() and self.ready_re.search(line):
                self.ready_at = time.monotonic()
                self.ready.set()
        self.log.close()


# ---------------------------------------------------------------- one run

SIM_SENT_HISTORY = 4  # footingd's simulated sensor keeps its last 4 sent scans (sim_world.cpp)


def sim_history_bytes_per_scan(config):
    """hal/sim's SimScipSensor keeps its last sent scans (SentScan: range and intensity
    as uint32 per step, for the tests' ground truth): about 8.7 kB a scan, at most
    SIM_SENT_HISTORY of them in footingd. That is the simulation's memory, not the
    daemon's; the figures are also given without it."""
    laser = config.get("laser", {})
    steps = int(laser.get("last_step", 1080)) - int(laser.get("first_step", 0)) + 1
    cluster = max(1, int(laser.get("cluster", 1)))
    steps = (steps + cluster - 1) // cluster
    arrays = 2 if str(laser.get("command", "ME")).upper() == "ME" else 1
    return steps * 4 * arrays + 56  # + the SentScan itself in the vector


def slope_mb_per_s(samples_kb, dt=1.0):
    n = len(samples_kb)
    if n < 3:
        return None
    xs = [i * dt for i in range(n)]
    mx, my = sum(xs) / n, sum(samples_kb) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    return sum((x - mx) * (y - my) for x, y in zip(xs, samples_kb)) / sxx / 1024.0


def run_once(footingd, name, config, config_text, workdir, args):
    cfg = workdir / f"{name}.yaml"
    cfg.write_text(config_text, encoding="utf-8")
    log_path = workdir / f"{name}.stderr.log"
    cmd = [footingd, "--config", str(cfg)]
    t_start = time.monotonic()
    proc = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    # Steady state starts after `site=daemon.ready` (start-up trains the model from the
    # scene, ~2 s) and --warmup more seconds.
    ready_re = re.compile(r"\bsite=daemon\.ready\b")
    reader = StderrReader(proc.stderr, log_path, ready_re)
    reader.start()
    try:
        deadline = t_start + args.startup_timeout
        while not reader.ready.is_set():
            if proc.poll() is not None:
                raise BenchError(f"{name}: footingd exited with status {proc.returncode} during start-up "
                                 f"(see {log_path}):\n  " + "\n  ".join(reader.lines[-8:]))
            if time.monotonic() > deadline:
                raise BenchError(f"{name}: footingd printed no site=daemon.ready line within "
                                 f"{args.startup_timeout:.0f} s (see {log_path})")
            reader.ready.wait(0.1)
        startup_s = reader.ready_at - t_start
        time.sleep(args.warmup)
        if proc.poll() is not None:
            raise BenchError(f"{name}: footingd exited with status {proc.returncode} during warm-up (see {log_path})")
        pid = proc.pid
        t0 = time.monotonic()
        th0, p0 = read_threads(pid), read_process_ticks(pid)
        rss = []
        status = read_status(pid)
        while time.monotonic() - t0 < args.seconds:
            time.sleep(min(1.0, max(0.0, args.seconds - (time.monotonic() - t0))))
            if proc.poll() is not None:
                raise BenchError(f"{name}: footingd exited with status {proc.returncode} while measured "
                                 f"(see {log_path}):\n  " + "\n  ".join(reader.lines[-8:]))
            status = read_status(pid)
            rss.append(status["VmRSS"])
        th1, p1 = read_threads(pid), read_process_ticks(pid)
        t1 = time.monotonic()
        status = read_status(pid)  # just before stopping
        t_sigint = time.monotonic()
        proc.send_signal(signal.SIGINT)
        try:
            rc = proc.wait(timeout=args.stop_timeout)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
            raise BenchError(f"{name}: footingd did not stop within {args.stop_timeout:.0f} s of SIGINT "
                             f"(killed; see {log_path})")
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    reader.join(timeout=5)
    if rc != 0:
        raise BenchError(f"{name}: footingd exited with status {rc} after SIGINT, not 0 (see {log_path}):\n  "
                         + "\n  ".join(reader.lines[-8:]))
    summary = next((logfmt(l) for l in reversed(reader.lines) if "site=pipeline.summary" in l), None)
    if summary is None:
        raise BenchError(f"{name}: footingd printed no site=pipeline.summary line (see {log_path}); "
                         "its last lines:\n  " + "\n  ".join(reader.lines[-8:]))
    if not any("site=daemon.stopping" in l for l in reader.lines):
        raise BenchError(f"{name}: footingd printed no site=daemon.stopping line (see {log_path})")
    for key in ("latency_p50_ms", "latency_p99_ms", "latency_max_ms", "scans"):
        if key not in summary:
            raise BenchError(f"{name}: the summary line has no {key}: {summary}")
    if int(summary["scans"]) == 0 or int(summary.get("frames_sent", 0)) == 0:
        raise BenchError(f"{name}: no scans or no CAN frames in the summary, the figures mean nothing: {summary}")
    if name != "laser-only" and int(summary.get("images", 0)) == 0:
        raise BenchError(f"{name}: no camera image reached the pipeline: {summary}")

    interval = t1 - t0
    per_thread = {}
    for tid, (comm, ticks) in th1.items():
        before = th0.get(tid, (comm, 0))[1]
        e = per_thread.setdefault(comm, {"threads": 0, "cores": 0.0})
        e["threads"] += 1
        e["cores"] += (ticks - before) / CLK_TCK / interval
    for comm in per_thread:
        per_thread[comm]["cores"] = round(per_thread[comm]["cores"], 4)
    sim_cores = sum(v["cores"] for k, v in per_thread.items() if k in SIM_THREADS)
    daemon_cores = sum(v["cores"] for k, v in per_thread.items() if k not in SIM_THREADS)
    process_cores = (p1 - p0) / CLK_TCK / interval
    # footingd's counters cover the run from daemon.ready to SIGINT.
    running_s = t_sigint - reader.ready_at
    # The camera thread's CPU per frame: its share over the interval over the frame rate
    # (the first frame's rendering of the still, ~0.2 s, falls before the interval).
    images_per_s = int(summary.get("images", 0)) / running_s
    cam_cores = per_thread.get("footing-camera", {}).get("cores", 0.0)
    segment_scale = float(config.get("perception", {}).get("segment_scale", 1.0))
    camera_ms_per_frame = cam_cores / images_per_s * 1000.0 if images_per_s > 0 else None
    history_mb = min(int(summary["scans"]), SIM_SENT_HISTORY) * sim_history_bytes_per_scan(config) / 1048576.0
    warnings = [l for l in reader.lines if "level=warn" in l or "level=error" in l]
    stopping = next((logfmt(l) for l in reversed(reader.lines) if "site=daemon.stopping" in l), {})
    num = lambda d, k: float(d[k]) if k in d else None
    return {
        "name": name,
        "command": " ".join(shlex.quote(c) for c in cmd),
        "config": str(cfg),
        "stderr": str(log_path),
        "startup_s": round(startup_s, 2),
        "measured_s": round(interval, 2),
        "exit_status": rc,
        "scans": int(summary["scans"]),
        "images": int(summary.get("images", 0)),
        "images_segmented": int(summary.get("images_segmented_by_camera_thread", 0)),
        "frames_sent": int(summary.get("frames_sent", 0)),
        "frames_failed": int(summary.get("frames_failed", 0)),
        "cycles": int(stopping.get("cycles", 0)),
        "overruns": int(stopping.get("overruns", 0)),
        "running_s": round(running_s, 2),
        "scans_per_s": round(int(summary["scans"]) / running_s, 1),
        "images_per_s": round(images_per_s, 1),
        "camera_cpu_ms_per_frame": round(camera_ms_per_frame, 2) if camera_ms_per_frame else None,
        "camera_cores_at_fps": round(camera_ms_per_frame * args.fps / 1000.0, 3) if camera_ms_per_frame else None,
        "latency_p50_ms": num(summary, "latency_p50_ms"),
        "latency_p99_ms": num(summary, "latency_p99_ms"),
        "latency_max_ms": num(summary, "latency_max_ms"),
        "vmrss_mb": round(statistics.median(rss) / 1024.0, 1) if rss else round(status["VmRSS"] / 1024.0, 1),
        "vmrss_end_mb": round(status["VmRSS"] / 1024.0, 1),
        "vmrss_first_mb": round(rss[0] / 1024.0, 1) if rss else None,
        "vmrss_samples_kb": rss,
        "vmrss_slope_mb_per_s": round(slope_mb_per_s(rss), 3) if slope_mb_per_s(rss) is not None else None,
        "sim_scan_history_mb": round(history_mb, 1),
        "vmhwm_less_sim_history_mb": round(status["VmHWM"] / 1024.0 - history_mb, 1),
        "vmhwm_mb": round(status["VmHWM"] / 1024.0, 1),
        "rss_anon_mb": round(status.get("RssAnon", 0) / 1024.0, 1),
        "rss_file_mb": round(status.get("RssFile", 0) / 1024.0, 1),
        "daemon_cores": round(daemon_cores, 4),
        "camera_thread_cores": round(cam_cores, 4),
        "segment_scale": segment_scale,
        "sim_cores": round(sim_cores, 4),
        "process_cores": round(process_cores, 4),
        "threads": per_thread,
        "warn_lines": len(warnings),
        "first_warnings": warnings[:5],
    }


def measure_world(tool, scene, seconds=2.0):
    """VmHWM/VmRSS of footing-world-scan (the simulated world alone: scene, height field,
    camera ray table, laser model, in a small process of its own), sampled while it
    simulates; None when the tool is missing or fails."""
    if not tool or not os.access(tool, os.X_OK):
        return None
    proc = subprocess.Popen([tool, "--scenario", scene, "--seconds", "3600"], stdin=subprocess.DEVNULL,
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    last = None
    t0 = time.monotonic()
    try:
        while time.monotonic() - t0 < seconds and proc.poll() is None:
            try:
                last = read_status(proc.pid)
            except OSError:
                break
            time.sleep(0.05)
    finally:
        if proc.poll() is None:
            proc.terminate()
        proc.wait()
    if not last or "VmHWM" not in last:
        return None
    return {"tool": tool, "vmrss_mb": round(last["VmRSS"] / 1024.0, 1), "vmhwm_mb": round(last["VmHWM"] / 1024.0, 1)}


# ---------------------------------------------------------------- output

def ratio(a, b):
    if a is None or b is None or b == 0:
        return None
    return a / b


def fmt(v, spec):
    return "-" if v is None else format(v, spec)


def print_table(runs, load_start, load_end, args, world):
    cam, base = runs.get("camera"), runs.get("laser-only")
    rows = [
        ("scans/s", "scans_per_s", None, ".1f"),
        ("camera images/s", "images_per_s", None, ".1f"),
        ("latency p50 (ms)", "latency_p50_ms", None, ".1f"),
        ("latency p99 (ms)", "latency_p99_ms", TARGET_P99_MS, ".1f"),
        ("latency max (ms)", "latency_max_ms", None, ".1f"),
        ("VmRSS steady (MB)", "vmrss_mb", TARGET_MEM_MB, ".1f"),
        ("  VmRSS first 1 s (MB)", "vmrss_first_mb", None, ".1f"),
        ("  VmRSS at stop (MB)", "vmrss_end_mb", None, ".1f"),
        ("VmHWM at stop (MB)", "vmhwm_mb", TARGET_MEM_MB, ".1f"),
        ("  VmRSS growth (MB/s)", "vmrss_slope_mb_per_s", None, ".3f"),
        ("  sim scan history (MB)", "sim_scan_history_mb", None, ".1f"),
        ("VmHWM less history (MB)", "vmhwm_less_sim_history_mb", TARGET_MEM_MB, ".1f"),
        ("daemon threads (cores)", "daemon_cores", TARGET_DAEMON_CORES, ".3f"),
        ("  footing-camera (cores)", "camera_thread_cores", TARGET_CAMERA_THREAD_CORES, ".3f"),
        ("  camera ms CPU/frame", "camera_cpu_ms_per_frame", None, ".1f"),
        ("  camera cores @fps", "camera_cores_at_fps", None, ".3f"),
        ("sim-hokuyo (cores)", "sim_cores", None, ".3f"),
        ("whole process (cores)", "process_cores", None, ".3f"),
    ]
    names = [n for n in RUN_NAMES if n in runs]
    half = runs.get("camera-half")
    print(f"footingd benchmark: scene {args.scene}, camera {args.fps} fps still, {args.seconds:g} s measured "
          f"after {args.warmup:g} s warm-up; load average at start {load_start[0]:.2f} {load_start[1]:.2f} "
          f"{load_start[2]:.2f}, at end {load_end[0]:.2f} {load_end[1]:.2f} {load_end[2]:.2f}")
    head = f"{'figure':<24}" + "".join(f"{n:>12}" for n in names) + f"{'target':>9}"
    head += "".join(f"{'/' + 'target ' + n:>20}" for n in names)
    if cam and base:
        head += f"{'camera/laser-only':>19}"
    if cam and half:
        head += f"{'half/camera':>13}"
    print(head)
    for label, key, target, spec in rows:
        line = f"{label:<24}" + "".join(f"{fmt(runs[n][key], spec):>12}" for n in names)
        line += f"{fmt(target, 'g') if target else '':>9}"
        line += "".join(f"{fmt(ratio(runs[n][key], target), '.2f') if target else '':>20}" for n in names)
        if cam and base:
            line += f"{fmt(ratio(cam[key], base[key]), '.2f'):>19}"
        if cam and half:
            line += f"{fmt(ratio(half[key], cam[key]), '.2f'):>13}"
        print(line)
    for n in names:
        r = runs[n]
        verdict = []
        if r["latency_p99_ms"] is not None:
            verdict.append("p99 " + ("met" if r["latency_p99_ms"] <= TARGET_P99_MS else "MISSED"))
        mem = lambda v: "met" if v <= TARGET_MEM_MB else "MISSED"
        verdict.append(f"memory VmHWM {mem(r['vmhwm_mb'])} (less the sim's scan history "
                       f"{mem(r['vmhwm_less_sim_history_mb'])})")
        verdict.append("CPU " + ("met" if r["daemon_cores"] <= TARGET_DAEMON_CORES else "MISSED"))
        if n != "laser-only":
            verdict.append(f"camera thread at segment_scale {r['segment_scale']:g} " +
                           ("met" if r["camera_thread_cores"] <= TARGET_CAMERA_THREAD_CORES else "MISSED"))
        print(f"{n}: {', '.join(verdict)}; scans {r['scans']} images {r['images']} "
              f"(segmented {r['images_segmented']}) frames_sent {r['frames_sent']} cycles {r['cycles']} "
              f"overruns {r['overruns']} warn/error lines {r['warn_lines']}; start-up {r['startup_s']} s")
        per = ", ".join(f"{c} {v['cores']:.3f}" + (f" (x{v['threads']})" if v["threads"] > 1 else "")
                        for c, v in sorted(r["threads"].items(), key=lambda kv: -kv[1]["cores"]))
        print(f"  threads (cores): {per}")
    if world:
        print(f"simulated world alone (footing-world-scan, {args.scene}): VmRSS {world['vmrss_mb']} MB, "
              f"VmHWM {world['vmhwm_mb']} MB (includes that program's own binary and libraries)")
    if cam:
        print(f"note: 'less history' subtracts the simulated sensor's kept scans ({SIM_SENT_HISTORY} x 8.7 kB).")
        print("note: footing-camera includes the simulated camera's per-frame copy and comparison of "
              "the still (its YUYV encoding is reused while unchanged) for every frame, and the decode "
              "of the segmented frames only (the others are read, not decoded); latency covers the whole run.")


def main():
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n\n")[0],
        epilog="Example: bench/daemon/run_daemon_bench.py build/dbench/platform/daemon/footingd --seconds 20 "
               "--json /tmp/daemon-bench.json")
    ap.add_argument("footingd", help="the footingd binary")
    ap.add_argument("--seconds", type=float, default=20.0, help="measured interval per run (default 20)")
    ap.add_argument("--warmup", type=float, default=3.0,
                    help="seconds after footingd's site=daemon.ready line before measuring (default 3)")
    ap.add_argument("--scene", default="sidewalk1", help="sim.scene: a standing scenario (default sidewalk1)")
    ap.add_argument("--fps", type=int, default=30, help="camera.fps (default 30)")
    ap.add_argument("--camera-timeout-ms", type=int, default=500,
                    help="health.camera_timeout_ms (default 500, a real camera's value)")
    ap.add_argument("--training", type=int, default=None,
                    help="sim.training_per_material (default: the base configuration's)")
    ap.add_argument("--base-config", default=str(DEFAULT_BASE), help="configuration to derive from (default sim.yaml)")
    ap.add_argument("--runs", default="camera,laser-only",
                    help="comma-separated subset of camera,camera-half,laser-only (default camera,laser-only; "
                         "camera-half: perception.segment_scale 0.5)")
    ap.add_argument("--realtime", action=argparse.BooleanOptionalAction, default=True,
                    help="SCHED_FIFO priorities as robot.yaml sets them (default on; --no-realtime: "
                         "normal scheduling, at the mercy of the machine's other load)")
    ap.add_argument("--json", metavar="FILE", help="also write every figure as JSON")
    ap.add_argument("--keep", metavar="DIR", help="keep the configurations and footingd's stderr in DIR")
    ap.add_argument("--world-scan", metavar="PATH", default="auto",
                    help="footing-world-scan, to measure the simulated world's memory alone "
                         "(default: next to footingd's build tree; 'none' to skip)")
    ap.add_argument("--startup-timeout", type=float, default=120.0, help="seconds (default 120)")
    ap.add_argument("--stop-timeout", type=float, default=20.0, help="seconds after SIGINT (default 20)")
    args = ap.parse_args()
    runs_wanted = [r.strip() for r in args.runs.split(",") if r.strip()]
    if not runs_wanted or any(r not in RUN_NAMES for r in runs_wanted):
        ap.error("--runs takes camera, camera-half and/or laser-only")
    if args.seconds <= 0 or args.warmup < 0:
        ap.error("--seconds must be > 0 and --warmup >= 0")
    footingd = os.path.abspath(args.footingd)
    if not os.access(footingd, os.X_OK):
        ap.error(f"{args.footingd} is not an executable")

    if args.keep:
        workdir = Path(args.keep).resolve()
        workdir.mkdir(parents=True, exist_ok=True)
        tmp = None
    else:
        tmp = tempfile.TemporaryDirectory(prefix="footingd-bench-")
        workdir = Path(tmp.name)
    load_start = loadavg()
    runs = {}
    try:
        for name in runs_wanted:
            cfg, text = derive_config(args.base_config, "laser" if name == "laser-only" else "camera",
                                    args.scene, args.fps, args.camera_timeout_ms,
                                    str(workdir / f"{name}-hokuyo.pty"), args.training, args.realtime,
                                    0.5 if name == "camera-half" else 1.0)
            runs[name] = run_once(footingd, name, cfg, text, workdir, args)
            runs[name]["config_text"] = text
    except BenchError as e:
        print(f"run_daemon_bench: FAILED: {e}", file=sys.stderr)
        if tmp is not None:
            print("run_daemon_bench: (rerun with --keep DIR to keep the logs)", file=sys.stderr)
        return 1
    finally:
        load_end = loadavg()
        if tmp is not None:
            tmp.cleanup()
    tool = args.world_scan
    if tool == "auto":
        tool = str(Path(footingd).parents[2] / "sim" / "world" / "tools" / "footing-world-scan")
    world = None if tool == "none" else measure_world(tool, args.scene)
    print_table(runs, load_start, load_end, args, world)
    if args.json:
        cam, base = runs.get("camera"), runs.get("laser-only")
        out = {
            "scene": args.scene, "fps": args.fps, "seconds": args.seconds, "warmup": args.warmup,
            "loadavg_start": load_start, "loadavg_end": load_end, "nproc": os.cpu_count(),
            "targets": {"latency_p99_ms": TARGET_P99_MS, "memory_mb": TARGET_MEM_MB,
                        "daemon_cores": TARGET_DAEMON_CORES, "camera_thread_cores": TARGET_CAMERA_THREAD_CORES},
            "runs": runs,
            "world_alone": world,
            "ratios_to_target": {
                n: {"latency_p99": ratio(r["latency_p99_ms"], TARGET_P99_MS),
                    "vmrss": ratio(r["vmrss_mb"], TARGET_MEM_MB), "vmhwm": ratio(r["vmhwm_mb"], TARGET_MEM_MB),
                    "vmhwm_less_sim_history": ratio(r["vmhwm_less_sim_history_mb"], TARGET_MEM_MB),
                    "daemon_cores": ratio(r["daemon_cores"], TARGET_DAEMON_CORES)} for n, r in runs.items()},
        }
        if cam and base:
            out["camera_over_laser_only"] = {
                k: ratio(cam[k], base[k]) for k in ("latency_p50_ms", "latency_p99_ms", "latency_max_ms",
                                                    "vmrss_mb", "vmhwm_mb", "vmhwm_less_sim_history_mb", "daemon_cores", "sim_cores",
                                                    "process_cores")}
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump(out, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
