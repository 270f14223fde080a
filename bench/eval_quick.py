"""Wall time of `python -m eval.run --preset quick` per task, and the scaling of a sweep with workers.

    python bench/eval_quick.py                                  # every task, 2 workers (about 30 min)
    python bench/eval_quick.py --tasks fourrooms_grid --workers 1,2

Each (task, workers) runs `eval.run` with its default methods in a fresh temporary results folder, in a
subprocess, exactly as a user would (videos on). Printed beside each time: the quick preset's target
of 10 minutes on 2 cores, and for several worker counts the speed-up over the first. Before and after the
runs it measures the machine itself, raw MuJoCo on `arm2d_hard` (bench/env_throughput.py's bare mj_step
loop), beside that figure on the reference day of docs/performance.md: this VM's speed has varied about 2x
between days, so a wall time means little without the machine's speed measured in the same run.
"""

from __future__ import annotations

import argparse
import os
import platform
import subprocess
import sys
import tempfile
import time

USER_ENV = dict(os.environ)  # the runs get the user's environment: env_throughput sets LP_NUM_THREADS on import
import env_throughput  # noqa: E402  bench/env_throughput.py, beside this script: the bare mj_step loop
import suite  # noqa: E402

TARGET_SECONDS = 600  # the quick preset's promise: any task within 10 minutes on 2 cores
#: raw MuJoCo steps/s on arm2d_hard on 2026-12-14, the first table of docs/performance.md
REFERENCE_RAW_RATE, REFERENCE_DAY = 9_043, "2026-12-14"


def machine_rate(steps: int = 2000) -> float:
    """Raw MuJoCo steps/s on arm2d_hard, uniform random controls replayed by bare mj_step calls."""
    env = suite.make("arm2d_hard", max_episode_steps=10**9, terminate_on_success=False)
    env.action_space.seed(0)
    return env_throughput.raw_rate(env, [env.action_space.sample() for _ in range(steps)])


def machine_line(label: str) -> str:
    rate = machine_rate()
    return (f"machine {label}: raw MuJoCo on arm2d_hard {rate:,.0f} steps/s, {rate / REFERENCE_RAW_RATE:.2f}x "
            f"its {REFERENCE_RAW_RATE:,} on {REFERENCE_DAY}")


def time_run(task: str, workers: int) -> float:
    with tempfile.TemporaryDirectory() as out:
        start = time.perf_counter()
        subprocess.run([sys.executable, "-m", "eval.run", "--task", task, "--out", out, "--workers", str(workers)],
                       check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=USER_ENV)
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
    print(machine_line("before"), flush=True)
    print(f"{'task':<16}{'workers':>8}{'wall s':>9}{'target s':>10}{'speed-up':>10}")
    for task in tasks:
        first = None
        for count in workers:
            seconds = time_run(task, count)
            first = first or seconds
            print(f"{task:<16}{count:>8}{seconds:>9.0f}{TARGET_SECONDS:>10}{first / seconds:>9.2f}x", flush=True)
    print(machine_line("after"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
