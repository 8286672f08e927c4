"""Speed and memory of ``selros eval`` end to end (the command line, as users run it).

Two targets of issue 6:

* ``release``: the SeLRoS release homes 01-10 scored with the offline reasoner in
  under 10 s in total (``examples/selros_release.yaml``);
* ``generated``: 1,000 generated homes evaluated end to end in under 10 minutes on
  this 2-core machine, with memory flat as the count grows (peak RSS at 100 and
  1,000 homes).

Each run is one ``selros eval`` process; a sampler reads the resident memory of
that process and of every descendant (the fork server and the workers) from
/proc four times a second and reports the peaks: of the whole process tree, of
the main process and of the largest worker.

    nice python benchmarks/eval_scale.py release
    nice python benchmarks/eval_scale.py generated --counts 100 1000
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RELEASE = ROOT.parent / "shared" / "data" / "selros30-dev"
SELROS = Path(sys.executable).with_name("selros")


def _children() -> dict[int, list[int]]:
    children: dict[int, list[int]] = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
        except OSError:
            continue
        children.setdefault(int(fields[1]), []).append(int(entry.name))
    return children


TICKS = os.sysconf("SC_CLK_TCK")


def _cpu_s(pid: int) -> float:
    try:
        fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    except OSError:
        return 0.0
    return (int(fields[11]) + int(fields[12])) / TICKS  # utime + stime


def _rss_mb(pid: int) -> float:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    except OSError:
        pass
    return 0.0


def run_measured(command: list[str]) -> dict[str, float]:
    """Run a command to completion; wall time and peak resident memory of its process tree."""
    started = time.perf_counter()
    process = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    peak_tree = peak_main = peak_worker = 0.0
    cpu: dict[int, float] = {}
    while process.poll() is None:
        children = _children()
        tree, stack = [], [process.pid]
        while stack:
            pid = stack.pop()
            tree.append(pid)
            stack.extend(children.get(pid, []))
        sizes = {pid: _rss_mb(pid) for pid in tree}
        cpu.update({pid: used for pid in tree if (used := _cpu_s(pid)) > 0})
        peak_tree = max(peak_tree, sum(sizes.values()))
        peak_main = max(peak_main, sizes.get(process.pid, 0.0))
        peak_worker = max([peak_worker] + [size for pid, size in sizes.items() if pid != process.pid])
        time.sleep(0.25)
    out, err = process.communicate()
    seconds = time.perf_counter() - started
    if process.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed ({process.returncode}):\n{err}")
    return {"seconds": seconds, "cpu_s": sum(cpu.values()), "load": os.getloadavg()[0], "peak_tree_mb": peak_tree, "peak_main_mb": peak_main,
            "peak_worker_mb": peak_worker, "stdout": out}


def release(args: argparse.Namespace) -> None:
    if not RELEASE.is_dir():
        raise SystemExit(f"{RELEASE} is absent; this benchmark needs the shared SeLRoS release homes")
    with tempfile.TemporaryDirectory() as out:
        command = [str(SELROS), "eval", str(ROOT / "examples" / "selros_release.yaml"),
                   "--dataset", f"selros-release:{RELEASE}", "--out", out]
        if args.workers:
            command += ["--workers", str(args.workers)]
        measured = run_measured(command)
        metrics = json.loads((Path(out) / "metrics.json").read_text())
    mean = metrics["mean"]
    print(f"release homes: {mean['homes']} scored, {len(metrics['failed'])} failed")
    print(f"  IoU {100 * mean['iou']:.2f}  MSIoU {100 * mean['msiou']:.2f}  accuracy(S) {100 * mean['accuracy']:.2f}"
          f"  accuracy(S') {100 * mean['accuracy_improved']:.2f}")
    print(f"  CPU time of the process tree {measured['cpu_s']:.1f} s")
    print(f"  wall time of `selros eval` end to end: {measured['seconds']:.2f} s (target < 10 s); "
          f"inside run_eval: {metrics['elapsed_s']:.2f} s for the homes")
    print(f"  peak RSS: process tree {measured['peak_tree_mb']:.0f} MB; load average at the end "
          f"{measured['load']:.1f} on {os.cpu_count()} cores")


def generated(args: argparse.Namespace) -> None:
    recipe = Path(args.recipe)
    for count in args.counts:
        with tempfile.TemporaryDirectory() as out:
            command = [str(SELROS), "eval", str(recipe), "--dataset", f"generated:{count}", "--out", out,
                       "--workers", str(args.workers)]
            measured = run_measured(command)
            metrics = json.loads((Path(out) / "metrics.json").read_text())
        mean = metrics["mean"]
        print(f"generated:{count} with {recipe.name}, {args.workers} workers: {mean['homes']} scored, "
              f"{len(metrics['failed'])} failed in {measured['seconds']:.1f} s "
              f"({count / measured['seconds']:.2f} homes/s)")
        print(f"  CPU time of the process tree {measured['cpu_s']:.0f} s "
              f"({measured['cpu_s'] / count:.2f} s per home; on 2 idle cores about {measured['cpu_s'] / 2:.0f} s)")
        print(f"  IoU {100 * mean['iou']:.2f}  MSIoU {100 * mean['msiou']:.2f}  accuracy(S) "
              f"{100 * (mean['accuracy'] or 0):.2f}  accuracy(S') {100 * (mean['accuracy_improved'] or 0):.2f}")
        print(f"  peak RSS: process tree {measured['peak_tree_mb']:.0f} MB, main {measured['peak_main_mb']:.0f} MB, "
              f"largest worker {measured['peak_worker_mb']:.0f} MB; load average at the end {measured['load']:.1f} "
              f"on {os.cpu_count()} cores")
        for home, error in list(metrics["failed"].items())[:3]:
            print(f"  failed {home}: {error}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parts = parser.add_subparsers(dest="part", required=True)
    first = parts.add_parser("release", help="SeLRoS release homes 01-10 with the offline reasoner")
    first.add_argument("--workers", type=int, help="default: selros eval's default (the number of cores)")
    second = parts.add_parser("generated", help="generated homes end to end, peak memory per count")
    second.add_argument("--counts", type=int, nargs="+", default=[100, 1000])
    second.add_argument("--workers", type=int, default=2)
    second.add_argument("--recipe", default=str(ROOT / "examples" / "quickstart.yaml"),
                        help="recipe to run (its input: section is ignored by eval)")
    args = parser.parse_args()
    {"release": release, "generated": generated}[args.part](args)


if __name__ == "__main__":
    main()
