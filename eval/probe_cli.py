"""What the probes that repeat an arm's runs share (eval.probe_soft_q, eval.probe_options, which repeat
`reward_arm2d_easy_code`'s, and eval.probe_planner): the arm's run as the experiment makes it, and the command
line: the arm's seeds, its variants by eval.run's `--set` overrides, and the output folder."""

from __future__ import annotations

import argparse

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
