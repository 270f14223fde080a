"""`python -m eval.run --task arm2d_hard`: the benchmark's main job.

Runs every (method, seed) of a task under a protocol and preset, stores each finished run in the
results store under `--out` (a rerun skips finished runs; Ctrl-C stops cleanly and a rerun resumes),
then rebuilds and prints the leaderboard (`eval.leaderboard`).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

from tqdm import tqdm

import suite
from agents.registry import METHODS, check_method
from eval import leaderboard, overrides, sweep
from eval.presets import (PRESETS, PROTOCOLS, QUICK_EPISODES, budget, default_methods, is_goal_task, task_line,
                          task_run)
from eval.runner import VIDEO_STEPS, make_specs
from eval.store import ResultsStore, RunKey, StoreError



def _int_at_least(minimum: int, kind: str):
    """An argparse type: an integer >= minimum, else an error that names the value and the kind wanted."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            value = minimum - 1
        if value < minimum:
            raise argparse.ArgumentTypeError(f"must be a {kind} integer, got {text!r}")
        return value

    return parse


_positive_int = _int_at_least(1, "positive")
_non_negative_int = _int_at_least(0, "non-negative")


def _choice(valid: tuple[str, ...], what: str):
    def parse(text: str) -> str:
        if text not in valid:
            raise argparse.ArgumentTypeError(f"unknown {what} {text!r}; valid {what}s: {', '.join(valid)}")
        return text

    return parse


def parse_args(argv=None) -> argparse.Namespace:
    parser = argparse.ArgumentParser(prog="python -m eval.run", description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", required=True, type=_choice(suite.TASKS, "task"),
                        help=f"one of: {', '.join(suite.TASKS)}")
    parser.add_argument("--methods", help=f"comma-separated, from: {', '.join(METHODS)} (default: per task), or "
                        "a method of your own as package.module:Class (agents/registry.py)")
    parser.add_argument("--seeds", type=_positive_int, help="how many seeds: K..K+N-1, K from --first-seed "
                        "(default: the preset's)")
    parser.add_argument("--first-seed", type=_non_negative_int, default=0, metavar="K",
                        help="the first seed (default 0): adds seeds to a sweep in another sitting or on another "
                             "machine, whose store the leaderboard can pool (eval.leaderboard --runs A B)")
    parser.add_argument("--preset", default="quick", type=_choice(PRESETS, "preset"),
                        metavar="{" + ",".join(PRESETS) + "}",
                        help="quick (default): small budgets, a check of the pipeline and not a result (arm2d_easy "
                             "and arm2d_hard on the authors' lines); paper: the paper's budgets (eval/presets.py)")
    parser.add_argument("--protocol", default="fair", type=_choice(PROTOCOLS, "protocol"),
                        metavar="{" + ",".join(PROTOCOLS) + "}",
                        help="fair (default): start-goal pairs from every cell and the preset's seeds; paper: the "
                             "authors' FourRooms protocol (start (2, 2), goals from the reward-free walk, 1 seed)")
    parser.add_argument("--out", default="runs", help="results folder (created; default runs/)")
    parser.add_argument("--workers", type=_positive_int, default=os.cpu_count() or 1,
                        help=f"runs side by side, one thread each (default: the core count, {os.cpu_count() or 1})")
    parser.add_argument("--backend", default="local", type=_choice(sweep.BACKENDS, "backend"),
                        metavar="{" + ",".join(sweep.BACKENDS) + "}",
                        help="local (default): a process pool; ray: one Ray task per run (pip install -e \".[ray]\")")
    parser.add_argument("--ray-address", default=None, help="a Ray cluster to join (default: a local Ray)")
    parser.add_argument("--video", action=argparse.BooleanOptionalAction, default=True,
                        help="film the first seed's last episode per method (default: on)")
    parser.add_argument("--video-steps", type=_positive_int, default=VIDEO_STEPS, metavar="N",
                        help=f"the video's length: the last episode's first N steps (default {VIDEO_STEPS}; "
                             "under --protocol paper on the arms every episode's are rendered, any may be the last)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="METHOD.FIELD=VALUE",
                        help="change one setting of a method's config, e.g. dsaa.abstraction.beta=2 or "
                             "dsaa.walk.epsilon=1 (repeatable); a bad name lists the valid fields")
    args = parser.parse_args(argv)
    args.named_task, args.task = args.task, task_run(args.task, args.preset)
    try:
        args.methods = tuple(check_method(m.strip()) for m in args.methods.split(",")) if args.methods else \
            default_methods(args.task, args.protocol)
        args.overrides = [overrides.parse(text, args.methods) for text in args.overrides]
        plan = budget(args.task, args.preset, args.protocol)
        n_seeds = args.seeds or plan.n_seeds
        # every method's config, built once: a bad field or value fails here, before any run starts
        args.specs = make_specs(args.task, args.methods, list(range(args.first_seed, args.first_seed + n_seeds)),
                                args.protocol, args.preset, plan, args.out, args.video, args.overrides,
                                args.video_steps)
    except ValueError as error:
        parser.error(str(error))
    if os.path.exists(args.out) and not os.path.isdir(args.out):
        parser.error(f"--out {args.out} is a file; it must be a directory")
    return args


def _seed_range(seeds: list[int]) -> str:
    return f"seed {seeds[0]}" if len(seeds) == 1 else f"seeds {seeds[0]}-{seeds[-1]}"


def _check_one_config_per_method(store: ResultsStore, specs: list[dict]) -> None:
    """The leaderboard pools a method's seeds, so one store must not hold two configs of the same method
    (after a `--set`, or a change of the defaults): that is an error, not a silent mix."""
    stored = store.config_hashes()
    for spec in specs:
        others = stored.get((spec["task"], spec["protocol"], spec["preset"], spec["method"]), set()) - \
            {spec["config_hash"]}
        if others:
            raise ValueError(
                f"{store.path} already holds {spec['method']} runs of {spec['task']} ({spec['protocol']} protocol, "
                f"{spec['preset']} preset) with another config (hash {', '.join(sorted(others))}; this one: "
                f"{spec['config_hash']}, set: {', '.join(spec['overrides']) or 'none'}); use another --out")


def main(argv=None) -> int:
    args = parse_args(argv)
    specs = args.specs
    seeds = sorted({spec["seed"] for spec in specs})
    n_seeds = len(seeds)
    try:
        store = ResultsStore(args.out)
    except (StoreError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    try:
        _check_one_config_per_method(store, specs)
    except ValueError as error:
        store.close()
        print(f"error: {error}", file=sys.stderr)
        return 2
    keys = {id(s): RunKey(s["task"], s["protocol"], s["preset"], s["method"], s["seed"], s["config_hash"])
            for s in specs}
    todo = [s for s in specs if not store.has(keys[id(s)])]
    kind = "goals" if is_goal_task(args.task) else "episodes"
    if args.task != args.named_task:
        print(f"quick preset: {args.named_task} runs as {args.task}, the same arm with the authors' line (ball "
              f"y < {task_line(args.task):g}; the paper's text: y < {task_line(args.named_task):g}), where "
              f"{QUICK_EPISODES} quick episodes can show learning; --preset paper runs {args.named_task}")
    print(f"{args.task}: {len(specs)} runs ({', '.join(args.methods)} x {n_seeds} seeds, {_seed_range(seeds)}), "
          f"preset {args.preset}, protocol {args.protocol}; {len(specs) - len(todo)} already in {store.path} "
          "(the same method, seed and config hash: skipped)")
    if args.preset == "quick":
        print("quick preset: small budgets and few seeds, a check of the pipeline and not a result; "
              "use --preset paper for the paper's budgets")
    start = time.perf_counter()
    bar = tqdm(total=len(todo), desc="runs", unit="run", disable=None)

    finished = []

    def on_result(spec, record):
        store.put(keys[id(spec)], record)
        finished.append(spec)
        failed = record["provenance"].get("artifacts", {}).get("error")
        if failed:
            tqdm.write(f"warning: {spec['method']} seed {spec['seed']} is stored, but its video or picture failed: "
                       f"{failed}", file=sys.stderr)
        bar.update()
        done = f"{spec['method']} seed {spec['seed']} ({record['wall_seconds']:.0f} s)"
        bar.set_postfix_str(done)
        if bar.disable:  # no terminal (a log file, CI): one line per finished run instead of the bar
            print(f"  done {len(finished)} of {len(todo)}: {done}", flush=True)

    def run_bar(spec):
        total = len(spec["tasks"]) if is_goal_task(args.task) else 1
        return tqdm(total=total, desc=f"  {spec['method']} seed {spec['seed']}", unit=kind[:-1], leave=False,
                    disable=None)

    try:
        sweep.run(todo, args.backend, min(args.workers, max(1, len(todo))), args.ray_address, on_result, run_bar)
    except KeyboardInterrupt:
        bar.close()
        store.close()
        print("\nstopped; finished runs are stored, rerun the same command to resume", file=sys.stderr)
        return 130
    bar.close()
    store.close()
    result = leaderboard.build(args.out)
    print(f"\n{len(todo)} runs in {time.perf_counter() - start:.0f} s")
    print((Path(args.out) / "leaderboard.md").read_text(), end="")
    print(f"wrote {args.out}/leaderboard.md, .csv, .html, {', '.join(result['pictures'])}"
          + (f", {len(result['abstractions'])} abstraction pictures" if result["abstractions"] else "")
          + (f", videos in {args.out}/videos" if args.video else ""))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
