"""Reruns DSAA's exploration iterations of one archived arm seed and compares them with the archive.

    python -m eval.check_iterations --task arm2d_hard --seed 8     # about 25 min on one core
    python -m eval.check_iterations --task arm2d_hard --seed 0 --iterations 1   # iteration 0 only, about 3 min
    python -m eval.check_iterations --task arm10_easy --arm dsaa_beta2 --seed 0
    python -m eval.check_iterations --task arm2d_hard --experiment legacy_offset_seeding --arm dsaa_beta2 \
        --set dsaa.abstraction.beta=2 --seed 0

Runs `agents.dsaa.agent.iterative_dsaa` with the paper preset's budget and DSAA's default config (one thread,
as every sweep run; `--set` changes a setting as `eval.run --set` does) and the committed run's seeding
(`agents.dsaa.agent.iteration_seeds`; "offset" for a run made before 2026-12-17), then prints, per iteration,
the data balance and graph edges next to the archived run's (docs/archives/EXPERIMENT.jsonl.gz, the
task's experiment unless `--experiment` names another; an arm declared in eval/experiments.py brings its
`--set` overrides), how many training batches had an abstract state with a
probability of exactly 0 in the batch marginal, and how many of the iteration's reward-free samples
had the ball below the task line. Before commit 622ac8a such a batch made the entropy's gradient NaN
(see docs/history.md): a count of 0 everywhere says that the committed run did not go
through one. Then, for the final iteration's abstraction (the one DSAA plans with online), it prints
each abstract state's samples, how many had the ball below the line, and its graph neighbours: does
any abstract state single out where the reward is? The online episodes are not rerun. Exits 1 if an
iteration differs from the committed one.
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

def main(argv=None) -> int:
    from eval import archive, experiments

    parser = argparse.ArgumentParser(prog="python -m eval.check_iterations", description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", default="arm2d_hard", choices=("arm2d_easy", "arm2d_hard", "arm10_easy"),
                        help="the arm task (default arm2d_hard)")
    parser.add_argument("--experiment", help="the experiment whose archived run to compare with (default: the task's)")
    parser.add_argument("--arm", default="dsaa", help="the experiment's arm (default dsaa)")
    parser.add_argument("--set", dest="overrides", action="append", default=None, metavar="dsaa.FIELD=VALUE",
                        help="`eval.run --set` overrides (repeatable; default: the declared arm's)")
    parser.add_argument("--seed", type=int, required=True)
    parser.add_argument("--iterations", type=int, help="rerun only the first N iterations (default: all of the "
                        "preset's); 1 retrains the abstraction of the seed's uniform data alone, in about 3 min")
    args = parser.parse_args(argv)
    name = args.experiment or args.task
    try:
        declared = experiments.get(name)
        _, records = archive.read(experiments.archive_path(name))
    except ValueError as error:
        parser.error(str(error))
    runs = [r for r in records if r["kind"] == "run" and r["arm"] == args.arm and r["task"] == args.task]
    if not runs:
        tasks_arms = sorted({(r["task"], r["arm"]) for r in records if r["kind"] == "run"})
        parser.error(f"{name} has no runs of arm {args.arm!r} on {args.task}; it has "
                     + ", ".join(f"{arm} on {task}" for task, arm in tasks_arms))
    run = next((r for r in runs if r["seed"] == args.seed), None)
    if run is None:
        parser.error(f"{name} has no {args.arm} seed {args.seed} on {args.task}; its seeds: "
                     + ", ".join(str(r["seed"]) for r in sorted(runs, key=lambda r: r["seed"])))
    if args.overrides is None:
        arms = getattr(declared, "arms", {})
        args.overrides = list(arms[args.arm].overrides) if args.arm in arms else list(run["provenance"]["overrides"])
    committed = sorted(run["provenance"].get("pretrain", {}).get("iterations", []), key=lambda r: r["iteration"])
    if not committed:
        parser.error(f"{name}'s {args.arm} seed {args.seed} has no exploration iterations archived")
    # the seeding the committed run used: runs made before 2026-12-17 name none and used "offset"
    seeding = committed[0].get("seeding") or run["provenance"].get("iteration_seeding") or "offset"

    import agents.dsaa.abstraction as abstraction
    import agents.dsaa.agent as dsaa
    from eval import presets
    from agents.dsaa.abstraction import AbstractionConfig
    from agents.dsaa.agent import DSAAConfig
    from eval.overrides import apply_all
    from eval.overrides import parse as parse_override
    from eval.runner import one_thread
    from suite.arm import TASK_LINES

    plan = presets.PRETRAINED_ARMS  # the archived runs' protocol (reward-free iterations), not today's arm budget
    iterations = plan.exploration_iterations if args.iterations is None else args.iterations
    if not 1 <= iterations <= plan.exploration_iterations:
        parser.error(f"--iterations must be in 1..{plan.exploration_iterations} (the preset's), got {iterations}")
    try:
        # the arms' DSAA config of that protocol: the abstraction's defaults, every other setting the
        # dataclasses' (today's arm defaults, agents.dsaa.agent.DSAAConfig.for_task, are the online loop's)
        legacy = presets.scaled(DSAAConfig(abstraction=AbstractionConfig.for_task(args.task)), plan.training_scale)
        config = apply_all(legacy, [parse_override(text, ("dsaa",)) for text in args.overrides], "dsaa")
    except ValueError as error:  # names the bad --set and what is valid
        parser.error(str(error))
    line = TASK_LINES[args.task.split("_")[1]]

    def below_line(obs) -> np.ndarray:  # the ball's centre y is the observation's last entry
        return np.asarray(obs)[:, -1] < line

    zero_batches, per_iteration, below = [0], [], []
    entropy, train, coverage = abstraction.negative_entropy, dsaa.train_abstraction, dsaa.coverage

    def counting_entropy(p, dim=-1):  # the training batches' marginals (they carry a gradient)
        if p.requires_grad and bool((p == 0).any()):
            zero_batches[0] += 1
        return entropy(p, dim)

    def counting_train(*args, **kwargs):
        before = zero_batches[0]
        result = train(*args, **kwargs)
        per_iteration.append(zero_batches[0] - before)
        return result

    def counting_coverage(task, data):  # called once per iteration, on the data it trained on
        below.append(int(below_line(data.next_obs).sum()))
        return coverage(task, data)

    abstraction.negative_entropy, dsaa.train_abstraction, dsaa.coverage = counting_entropy, counting_train, \
        counting_coverage
    try:
        with one_thread():
            agent, history = dsaa.iterative_dsaa(args.task, iterations, plan.reward_free_steps,
                                                 config, seed=args.seed, seeding=seeding)
    finally:  # the counting wrappers are for this check only
        abstraction.negative_entropy, dsaa.train_abstraction, dsaa.coverage = entropy, train, coverage
    print(f"Retrained with the archived run's seeding, {seeding!r} (agents.dsaa.agent.iteration_seeds).\n")
    print(f"| iteration | data balance | committed | edges | committed | batches with a probability of 0 | "
          f"samples with the ball below y = {line:g} |")
    print("|---|---|---|---|---|---|---|")
    same = True
    for rerun, row, zeros, n_below in zip(history, committed, per_iteration, below):
        match = rerun["balance"] + 0.0 == float(row["balance"]) + 0.0 and rerun["edges"] == int(row["edges"])
        same &= match
        print(f"| {rerun['iteration']} | {rerun['balance']:.6f} | {float(row['balance']):.6f} | {rerun['edges']} | "
              f"{row['edges']} | {zeros} | {n_below:,} |" + ("" if match else " differs"))
    print("every iteration as committed" if same else "some iterations differ from the committed run")

    states = agent.abstraction.assign(agent.dataset.next_obs)
    in_reward = below_line(agent.dataset.next_obs)
    print(f"\nThe final iteration's abstraction, on the {len(states):,} samples it was trained on:\n")
    print(f"| abstract state | samples | with the ball below y = {line:g} | neighbours |")
    print("|---|---|---|---|")
    for s in range(config.abstraction.n_states):
        mine = states == s
        neighbours = ", ".join(map(str, agent.graph.neighbours(s))) or "-"
        print(f"| {s} | {int(mine.sum()):,} | {int((mine & in_reward).sum()):,} | {neighbours} |")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
