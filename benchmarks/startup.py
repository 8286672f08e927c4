"""Start-up time of the ``selros`` command, whole process (issue 14, item 11).

Runs each command several times in a fresh process and prints the median and the
fastest wall time, and the median CPU time (user + system, which a busy machine
inflates less than the wall time): ``python -c pass`` (the interpreter alone), ``selros --version``,
``selros plugins``, ``selros plugins --params offline``, and ``selros segment`` with
``morphological`` and ``distance`` on Bormann et al.'s ``office_a.png`` (0.05 m/px,
from ``../shared/data/ipa-maps``; skipped when absent). IPA's own command takes
0.26-0.48 s on the same map (whole process, figure quoted in issue 14); the target is
to stay within 0.3 s of it, and ``selros plugins`` under 0.4 s.

    nice .venv/bin/python benchmarks/startup.py [--runs 9]

Figures are wall-clock times and depend on what else runs on the machine.
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
OFFICE_A = REPO.parent / "shared" / "data" / "ipa-maps" / "office_a.png"
SCRIPT = Path(sys.executable).with_name("selros")  # the console script users run
SELROS = [str(SCRIPT)] if SCRIPT.exists() else [sys.executable, "-m", "selros_core.cli"]


def timed_runs(argv: list[str], runs: int) -> tuple[list[float], list[float]]:
    """Wall and CPU (user + system) seconds of ``runs`` fresh processes running ``argv``, after one warm-up run.

    CPU time is what the process itself spent; on a busy machine the wall time grows, it does not.
    """
    subprocess.run(argv, check=True, capture_output=True)
    walls, cpus = [], []
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        started = time.perf_counter()
        subprocess.run(argv, check=True, capture_output=True)
        walls.append(time.perf_counter() - started)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return walls, cpus


def commands(out: Path) -> dict[str, list[str]]:
    listed = {
        "python -c pass": [sys.executable, "-c", "pass"],
        "selros --version": [*SELROS, "--version"],
        "selros plugins": [*SELROS, "plugins"],
        "selros plugins --params offline": [*SELROS, "plugins", "--params", "offline"],
    }
    if OFFICE_A.exists():
        for algorithm in ("morphological", "distance"):
            listed[f"selros segment office_a --algorithm {algorithm}"] = [
                *SELROS, "segment", str(OFFICE_A), "--resolution", "0.05", "--algorithm", algorithm,
                "--out", str(out / f"{algorithm}.png")]
    else:
        print(f"note: {OFFICE_A} is absent; the segment commands are skipped", file=sys.stderr)
    return listed


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=9, help="timed runs per command (default 9)")
    args = parser.parse_args()
    print(f"load average {os.getloadavg()[0]:.2f} on {os.cpu_count()} cores; {args.runs} runs per command")
    with tempfile.TemporaryDirectory() as folder:
        print("| command | wall, median (s) | wall, fastest (s) | CPU, median (s) |\n|---|---:|---:|---:|")
        for title, argv in commands(Path(folder)).items():
            walls, cpus = timed_runs(argv, args.runs)
            print(f"| `{title}` | {statistics.median(walls):.3f} | {min(walls):.3f} | {statistics.median(cpus):.3f} |",
                  flush=True)

if __name__ == "__main__":
    main()
