"""Wall time of `python -m eval.run --preset quick` per task, and the scaling of a sweep with workers.

    python bench/eval_quick.py                                  # every task, 2 workers (about 30 min)
    python bench/eval_quick.py --tasks fourrooms_grid --workers 1,2

Each (task, workers) runs `eval.run` with its default methods in a fresh temporary results folder, in a
subprocess, exactly as a user would (videos on). Printed beside each time: the quick preset's target
of 10 minutes on 2 cores, and for several worker counts the speed-up over the first.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time

import suite

TARGET_SECONDS = 600  # the quick preset's promise: any task within 10 minutes on 2 cores


def time_run(task: str, workers: int) -> float:
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "eval.run", "--task", task, "--out", out, "--workers", str(workers)],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        return time.perf_counter() - start


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tasks", default=",".join(suite.TASKS), help="comma-separated (default: all)")
    parser.add_argument("--workers", default="2", help="comma-separated worker counts (default: 2)")
    args = parser.parse_args(argv)
    tasks = args.tasks.split(",")
    for task in tasks:
        if task not in suite.TASKS:
            parser.error(f"unknown task {task!r}; valid tasks: {', '.join(suite.TASKS)}")
    workers = [int(w) for w in args.workers.split(",")]
    print(f"{time.strftime('%Y-%m-%d')}, {platform.machine()}, {os.cpu_count()} cores; quick preset, default methods")
    print(f"{'task':<16}{'workers':>8}{'wall s':>9}{'target s':>10}{'speed-up':>10}")
    for task in tasks:
        first = None
        for count in workers:
            seconds = time_run(task, count)
            first = first or seconds
            print(f"{task:<16}{count:>8}{seconds:>9.0f}{TARGET_SECONDS:>10}{first / seconds:>9.2f}x", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
