"""What the probes that repeat an arm's runs share (eval.probe_soft_q, eval.probe_options, which repeat
`reward_arm2d_easy_code`'s, eval.probe_planner and eval.probe_retraining): the arm's run as the experiment
makes it, and the command line: the arm's seeds, its variants by eval.run's `--set` overrides, the output
folder, and (for the DSAA probes of any arm experiment) `--experiment`, `--episodes` and one file per seed."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import suite
from agents import registry
from eval import overrides

TASK = "arm2d_easy_code"  # the task whose fair-protocol runs the probes repeat (reward_arm2d_easy_code)


def arm_run(method: str, sets: tuple[str, ...], seed: int, experiment: str = f"reward_{TASK}"):
    """(spec, env) of the `method` arm of `experiment` (default reward_TASK) on `seed`, changed by the `--set`
    overrides `sets`: its eval.runner spec (config, budget) and an env as the experiment makes it."""
    from eval.experiments import EXPERIMENTS, Arm, arm_spec

    declared = EXPERIMENTS[experiment]
    spec = arm_spec(declared, Arm(method, tuple(sets)), [seed], "unused")[0]
    return spec, suite.make(declared.task, max_episode_steps=spec["budget"]["episode_steps"],
                            terminate_on_success=False)


def parse_variants(text: str) -> dict[str, tuple[str, ...]]:
    """'as_run;gamma_0.99:soft_q.learner.gamma=0.99' -> {'as_run': (), 'gamma_0.99': ('soft_q.learner...',)}:
    variants separated by ';', a name and its `--set` overrides by ':', overrides by '+'."""
    variants = {}
    for part in filter(None, (p.strip() for p in text.split(";"))):
        name, _, sets = part.partition(":")
        if not name.replace("_", "").replace(".", "").isalnum() or name in variants:
            raise ValueError(f"--variants: bad or repeated variant name {name!r} in {text!r} (letters, digits, _ .)")
        variants[name] = tuple(filter(None, (o.strip() for o in sets.split("+"))))
    if not variants:
        raise ValueError(f"--variants: no variant in {text!r}")
    return variants


def add_arm_arguments(parser: argparse.ArgumentParser, method: str, seeds: str, example: str, files: str) -> None:
    """--seeds (default `seeds`), --variants (`example` shown in the help) and --out (a folder for `files`)."""
    parser.add_argument("--seeds", default=seeds, help=f"comma-separated seeds of the {method} arm (default {seeds})")
    parser.add_argument("--variants", default="as_run",
                        help="NAME[:SET+SET...];... : the arm as run, and variants of it by eval.run's --set "
                             f"overrides, e.g. '{example}' (default as_run)")
    parser.add_argument("--out", required=True, help=f"folder for {files}")


def parse_arm_arguments(parser: argparse.ArgumentParser, args, method: str, task: str):
    """(seeds, variants) from `args`; a bad seed list or a bad override, every one checked against `method`'s
    config for `task` before the first run starts, exits through `parser.error` naming it."""
    try:
        seeds = [int(s) for s in args.seeds.split(",") if s.strip()]
    except ValueError:
        seeds = []
    if not seeds or min(seeds) < 0:
        parser.error(f"--seeds: comma-separated non-negative integers, got {args.seeds!r}")
    try:
        variants = parse_variants(args.variants)
        for sets in variants.values():
            for text in sets:
                overrides.apply(registry.default_config(method, task), overrides.parse(text, (method,)))
    except ValueError as error:
        parser.error(str(error))
    return seeds, variants


def add_experiment_arguments(parser: argparse.ArgumentParser, default: str, episodes: int, episodes_help: str) -> None:
    """--experiment (its choices: the runnable arm experiments with a dsaa arm; `default`) and --episodes."""
    from eval.experiments import EXPERIMENTS, RunExperiment

    runs = sorted(name for name, e in EXPERIMENTS.items() if isinstance(e, RunExperiment) and
                  e.task.startswith("arm") and "dsaa" in e.arms and e.runnable)
    parser.add_argument("--experiment", default=default, choices=runs,
                        help=f"the experiment whose dsaa arm is repeated (default {default}): " + ", ".join(runs))
    parser.add_argument("--episodes", type=int, default=episodes,
                        help=f"the first episodes of each run to repeat (default {episodes}: {episodes_help})")


def repeat_dsaa_runs(seeds, episodes: int, sets: tuple[str, ...], experiment: str, watch) -> list[dict]:
    """The dsaa arm of `experiment`, seed by seed, with its config and env as the experiment runs them (`sets`:
    eval.run's `--set dsaa.FIELD=VALUE` overrides, for a variant of it), for `episodes` episodes (no stopping
    rule: a run the rule stopped earlier is repeated only up to its stop), each through the watching agent that
    `watch(env, seed, config)` returns with the env to run it in: the agents' `rows`, each with its seed."""
    from eval.runner import one_thread

    rows = []
    for seed in seeds:
        spec, env = arm_run("dsaa", sets, seed, experiment)
        agent, env = watch(env, seed, spec["method_config"])
        with one_thread():
            agent.solve(env, episodes, None, seed=seed)
        rows += [{"seed": seed, **row} for row in agent.rows]
    return rows


def run_dsaa_probe(parser: argparse.ArgumentParser, argv, table: str, probe, describe) -> int:
    """A DSAA probe's main: per variant and seed, the rows of `probe([seed], episodes, sets, experiment)`, with
    the variant's name and overrides, written to OUT/TABLE_VARIANT_seedSEED.json (a file per seed: runs of other
    seeds, in another process, can fill the same folder) and printed, a line per row by `describe(row)`."""
    from eval.experiments import EXPERIMENTS

    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be a positive integer, got {args.episodes}")
    seeds, variants = parse_arm_arguments(parser, args, "dsaa", EXPERIMENTS[args.experiment].task)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name, sets in variants.items():
        for seed in seeds:
            rows = [{"variant": name, "overrides": " ".join(sets), "experiment": args.experiment, **row}
                    for row in probe([seed], args.episodes, sets, args.experiment)]
            (out / f"{table}_{name}_seed{seed}.json").write_text(json.dumps(rows, indent=1) + "\n")
            print(f"{name} ({' '.join(sets) or 'the arm as run'}), {args.experiment} seed {seed}: {table}")
            for row in rows:
                print("  " + describe(row))
    return 0
