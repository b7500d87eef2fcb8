#!/usr/bin/python3
"""footingd's loop with the live view and a viewer that never reads (issue 16).

In one invocation, footingd on the simulated HAL (run_daemon_bench.py's camera
configuration: a standing scene, the simulated Hokuyo at 40 scans/s, camera still at
30 frames/s, SCHED_FIFO unless --no-realtime) runs three times:

  off     live_view.enabled false: the loop as it ships (the baseline)
  idle    the live view on, no viewer
  stuck   the live view on and one viewer that connects, subscribes to every channel and
          then never reads a byte (a small receive buffer, so its socket fills at once)

Per run: the loop's scan-to-CAN latency p50/p99/max (footingd's pipeline.summary at
SIGINT), cycles and overruns, the daemon's CPU, and the live view's own counters
(live_view.summary: messages sent, dropped for the slow viewer, dropped by full queues).
The claim checked: the stuck viewer costs dropped messages (dropped_slow_client > 0),
not loop latency (stuck p99 against off p99, same invocation, same machine load).
--repeat N alternates the runs N times (off, idle, stuck, off, ...) to see the noise.
Exit status 0 when every run produced its figures and the stuck viewer did get stuck
(messages dropped for it); 1 otherwise; 2 for bad usage. Figures are reported, not
judged (a shared machine).
"""

import argparse
import json
import os
import socket
import sys
import tempfile
import threading
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
import run_daemon_bench as rdb  # noqa: E402  (derive_config, run_once, logfmt)

# footingd's live view (live_publisher.hpp, ids 1..9): /health, /camera/image,
# /camera/overlay, /laser/scan, /points/labelled, /map/terrain, /tf, /log, /can.
CHANNELS = 9


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class StuckViewer(threading.Thread):
    """Connects when footingd listens, upgrades, subscribes to every channel, then never
    reads again; closes when told to stop."""

    def __init__(self, port, token):
        super().__init__(daemon=True)
        self.port, self.token = port, token
        self.stop = threading.Event()
        self.subscribed = threading.Event()
        self.error = None

    def run(self):
        sock = None
        while not self.stop.is_set() and sock is None:
            s = socket.socket()
            s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
            try:
                s.connect(("127.0.0.1", self.port))
                sock = s
            except OSError:
                s.close()
                self.stop.wait(0.05)  # footingd is still starting (training its model)
        if sock is None:
            return
        try:
            sock.sendall((f"GET /?token={self.token} HTTP/1.1\r\nHost: 127.0.0.1:{self.port}\r\n"
                          "Upgrade: websocket\r\nConnection: Upgrade\r\n"
                          "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n"
                          "Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n").encode())
            head = b""
            while b"\r\n\r\n" not in head:
                chunk = sock.recv(1)
                if not chunk:
                    raise OSError("closed during the handshake")
                head += chunk
            if b" 101 " not in head.split(b"\r\n", 1)[0]:
                raise OSError(f"handshake refused: {head.splitlines()[0]!r}")
            subs = ",".join(f'{{"id":{i},"channelId":{i}}}' for i in range(1, CHANNELS + 1))
            payload = f'{{"op":"subscribe","subscriptions":[{subs}]}}'.encode()
            mask = b"\x01\x02\x03\x04"
            frame = bytes([0x81, 0x80 | 126]) + len(payload).to_bytes(2, "big") + mask
            frame += bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
            sock.sendall(frame)
            self.subscribed.set()
            self.stop.wait()  # ... and never read
        except OSError as e:
            self.error = str(e)
        finally:
            sock.close()


def live_config(cfg, port, token, client_buffer_kib):
    import yaml
    cfg = dict(cfg)
    cfg["live_view"] = {"enabled": True, "port": port, "token": token, "max_rate_hz": 10,
                        "client_buffer_kib": client_buffer_kib}
    return cfg, yaml.safe_dump(cfg, sort_keys=False)


def summary_of(stderr_path, site):
    with open(stderr_path, encoding="utf-8") as f:
        lines = [l for l in f if f"site={site} " in l]
    return rdb.logfmt(lines[-1]) if lines else {}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("footingd", help="the footingd binary")
    ap.add_argument("--seconds", type=float, default=20.0, help="measured interval per run (default 20)")
    ap.add_argument("--warmup", type=float, default=3.0, help="seconds after daemon.ready before measuring (default 3)")
    ap.add_argument("--scene", default="sidewalk1", help="sim.scene (default sidewalk1)")
    ap.add_argument("--fps", type=int, default=30, help="camera.fps (default 30)")
    ap.add_argument("--camera-timeout-ms", type=int, default=500, help="health.camera_timeout_ms (default 500)")
    ap.add_argument("--training", type=int, default=None, help="sim.training_per_material (default: sim.yaml's)")
    ap.add_argument("--base-config", default=str(rdb.DEFAULT_BASE), help="configuration to derive from (default sim.yaml)")
    ap.add_argument("--client-buffer-kib", type=int, default=64,
                    help="live_view.client_buffer_kib for the live runs (default 64: the stuck viewer fills it in seconds)")
    ap.add_argument("--repeat", type=int, default=1, help="alternate the three runs this many times (default 1)")
    ap.add_argument("--realtime", action=argparse.BooleanOptionalAction, default=True,
                    help="SCHED_FIFO as on the robot (default); --no-realtime for an unprivileged run")
    ap.add_argument("--json", metavar="FILE", help="also write every figure as JSON")
    ap.add_argument("--startup-timeout", type=float, default=120.0, help="seconds (default 120)")
    ap.add_argument("--stop-timeout", type=float, default=20.0, help="seconds after SIGINT (default 20)")
    args = ap.parse_args()
    footingd = os.path.abspath(args.footingd)
    if not os.access(footingd, os.X_OK):
        ap.error(f"{args.footingd} is not an executable")
    if args.repeat < 1:
        ap.error("--repeat must be at least 1")

    token = "bench-token"
    results = []
    load_start = rdb.loadavg()
    with tempfile.TemporaryDirectory(prefix="footingd-live-bench-") as tmp:
        workdir = Path(tmp)
        try:
            for rep in range(args.repeat):
                for kind in ("off", "idle", "stuck"):
                    name = f"{kind}-{rep + 1}" if args.repeat > 1 else kind
                    cfg, text = rdb.derive_config(args.base_config, "camera", args.scene, args.fps,
                                                  args.camera_timeout_ms, str(workdir / f"{name}-hokuyo.pty"),
                                                  args.training, args.realtime)
                    viewer = None
                    if kind != "off":
                        port = free_port()
                        cfg, text = live_config(cfg, port, token, args.client_buffer_kib)
                        if kind == "stuck":
                            viewer = StuckViewer(port, token)
                            viewer.start()
                    try:
                        r = rdb.run_once(footingd, name, cfg, text, workdir, args)
                    finally:
                        if viewer:
                            viewer.stop.set()
                            viewer.join(timeout=5)
                    r["kind"] = kind
                    live = summary_of(r["stderr"], "live_view.summary") if kind != "off" else {}
                    r["live_view"] = {k: int(v) for k, v in live.items()
                                      if k in ("clients", "messages_sent", "dropped_slow_client", "dropped_queue",
                                               "published", "throttled")}
                    if kind != "off" and not live:
                        raise rdb.BenchError(f"{name}: no live_view.summary line (see {r['stderr']})")
                    if viewer is not None:
                        if viewer.error or not viewer.subscribed.is_set():
                            raise rdb.BenchError(f"{name}: the stuck viewer did not subscribe: {viewer.error}")
                        if r["live_view"].get("dropped_slow_client", 0) == 0:
                            raise rdb.BenchError(f"{name}: the viewer never got stuck (no message dropped for it): {live}")
                    r.pop("vmrss_samples_kb", None)
                    results.append(r)
        except rdb.BenchError as e:
            print(f"run_live_view_bench: FAILED: {e}", file=sys.stderr)
            return 1
    load_end = rdb.loadavg()

    print(f"footingd live view benchmark: scene {args.scene}, camera {args.fps} fps still, {args.seconds:g} s "
          f"measured after {args.warmup:g} s warm-up, realtime {'on' if args.realtime else 'off'}, "
          f"client buffer {args.client_buffer_kib} KiB; load average {load_start[0]:.2f} -> {load_end[0]:.2f}")
    head = (f"{'run':<10}{'scans/s':>8}{'p50 ms':>8}{'p99 ms':>8}{'max ms':>8}{'overruns':>9}{'cores':>7}"
            f"{'sent':>8}{'dropped(viewer)':>16}{'dropped(queue)':>15}")
    print(head)
    for r in results:
        lv = r["live_view"]
        print(f"{r['name']:<10}{r['scans_per_s']:>8.1f}{r['latency_p50_ms']:>8.2f}{r['latency_p99_ms']:>8.2f}"
              f"{r['latency_max_ms']:>8.2f}{r['overruns']:>9}{r['daemon_cores']:>7.3f}"
              f"{lv.get('messages_sent', '-'):>8}{lv.get('dropped_slow_client', '-'):>16}"
              f"{lv.get('dropped_queue', '-'):>15}")
    by_kind = {k: [r["latency_p99_ms"] for r in results if r["kind"] == k] for k in ("off", "idle", "stuck")}
    med = {k: sorted(v)[len(v) // 2] for k, v in by_kind.items()}
    ratio = med["stuck"] / med["off"] if med["off"] else None
    print(f"p99 stuck / off: {ratio:.2f}" if ratio is not None else "p99 stuck / off: -")
    if args.json:
        with open(args.json, "w", encoding="utf-8") as f:
            json.dump({"args": vars(args), "loadavg_start": load_start, "loadavg_end": load_end,
                       "runs": results, "p99_median_ms": med, "p99_stuck_over_off": ratio}, f, indent=2)
    return 0


if __name__ == "__main__":
    sys.exit(main())
