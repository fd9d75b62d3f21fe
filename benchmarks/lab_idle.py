"""What an idle lab costs: the CPU share of demos/lab.py left alone in a window under Xvfb, drawing
on change only (its default) against drawing every frame (``--continuous``, what a plain render
loop does, as the old viewer did).

Run as ``.venv/bin/python benchmarks/lab_idle.py [--seconds 10] [--rounds 3] [--size 960x540]``.
Each round starts one lab of each kind on a private Xvfb, waits for its first frame and a settling
second, then reads the CPU time (user + system, /proc/PID/stat) that the lab and the X server used
over ``--seconds`` of wall time. The kinds alternate round by round, so that the machine's noise
hits them alike; medians are reported. Needs Xvfb and the `window` extra; Linux only (/proc).
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

from pygl_lighting.arguments import parse_size

ROOT = Path(__file__).resolve().parent.parent
LAB = ROOT / "demos" / "lab.py"
SETTLE_S = 1.0  # after the first frame: the lab draws a few more while ImGui settles
TICKS_PER_S = os.sysconf("SC_CLK_TCK")
KINDS = {"on change": [], "continuous": ["--continuous"]}


def cpu_seconds(pid: int) -> float:
    """User + system CPU time of process ``pid`` so far."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / TICKS_PER_S  # utime, stime: fields 14 and 15 of stat(5)


def start_xvfb() -> tuple[subprocess.Popen[bytes], str]:
    read_end, write_end = os.pipe()
    command = ["Xvfb", "-displayfd", str(write_end), "-screen", "0", "1920x1080x24", "-nolisten", "tcp"]
    server = subprocess.Popen(command, pass_fds=(write_end,), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_end)
    with os.fdopen(read_end) as pipe:
        return server, f":{pipe.readline().strip()}"


def measure(display: str, size: tuple[int, int], extra: list[str], seconds: float,
            server_pid: int) -> tuple[float, float]:
    """CPU % of one core used by a lab of this kind and by the X server, over ``seconds`` idle."""
    env = {**os.environ, "DISPLAY": display}
    lab = subprocess.Popen([sys.executable, str(LAB), "--size", "x".join(map(str, size)), *extra], env=env,
                           stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, cwd=ROOT)
    try:
        for line in lab.stdout:  # type: ignore[union-attr]
            if line.startswith("lab: ready"):
                break
        else:
            raise SystemExit(f"lab_idle: the lab ended before its first frame (exit {lab.wait()})")
        time.sleep(SETTLE_S)
        start, lab_start, server_start = time.perf_counter(), cpu_seconds(lab.pid), cpu_seconds(server_pid)
        time.sleep(seconds)
        wall = time.perf_counter() - start
        return (100 * (cpu_seconds(lab.pid) - lab_start) / wall, 100 * (cpu_seconds(server_pid) - server_start) / wall)
    finally:
        lab.terminate()
        lab.wait(timeout=30)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="idle time measured per run (default 10)")
    parser.add_argument("--rounds", type=int, default=3, help="runs of each kind, interleaved (default 3)")
    parser.add_argument("--size", type=parse_size, default=(960, 540), metavar="WxH",
                        help="window size (default 960x540)")
    args = parser.parse_args()
    server, display = start_xvfb()
    results: dict[str, list[tuple[float, float]]] = {kind: [] for kind in KINDS}
    try:
        for round_ in range(args.rounds):
            for kind, extra in KINDS.items():
                lab_cpu, server_cpu = measure(display, args.size, extra, args.seconds, server.pid)
                results[kind].append((lab_cpu, server_cpu))
                print(f"round {round_ + 1} {kind:>10}: lab {lab_cpu:6.1f} %  Xvfb {server_cpu:5.1f} %", flush=True)
    finally:
        server.terminate()
        server.wait(timeout=10)
    print(f"\nidle CPU, % of one core, medians of {args.rounds} runs of {args.seconds:g} s, "
          f"{args.size[0]}x{args.size[1]} (resolution: one clock tick, {100 / TICKS_PER_S / args.seconds:.2g} %):")
    print("| drawing | lab | Xvfb |\n|---|---|---|")
    for kind, runs in results.items():
        print(f"| {kind} | {statistics.median(r[0] for r in runs):.1f} | {statistics.median(r[1] for r in runs):.1f} |")


if __name__ == "__main__":
    main()
