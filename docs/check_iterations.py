"""Reruns DSAA's exploration iterations of one committed Arm2D seed and compares them with the report.

    python docs/check_iterations.py --task arm2d_hard --seed 8     # about 25 min on one core
    python docs/check_iterations.py --task arm2d_hard --seed 0 --iterations 1   # iteration 0 only, about 3 min
    python docs/check_iterations.py --task arm2d_hard --step arm2d_hard_beta2 --set dsaa.abstraction.beta=2 --seed 0

Runs `agents.dsaa.iterative_dsaa` with the paper preset's budget and DSAA's default config (one thread,
as every sweep run; `--set` changes a setting as `eval.run --set` does) and the committed run's seeding
(`agents.dsaa.iteration_seeds`; "offset" for a run made before 2026-12-17), then prints, per iteration,
the data balance and graph edges next to the committed `docs/results/STEP/per_iteration.csv` (STEP is
the task unless `--step` names another), how many training batches had an abstract state with a
probability of exactly 0 in the batch marginal, and how many of the iteration's reward-free samples
had the ball below the task line. Before commit 622ac8a such a batch made the entropy's gradient NaN
(see docs/results.md, section 4): a count of 0 everywhere says that the committed run did not go
through one. Then, for the final iteration's abstraction (the one DSAA plans with online), it prints
each abstract state's samples, how many had the ball below the line, and its graph neighbours: does
any abstract state single out where the reward is? The online episodes are not rerun. Exits 1 if an
iteration differs from the committed one.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python docs/check_iterations.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", default="arm2d_hard", choices=("arm2d_easy", "arm2d_hard", "arm10_easy"))
    parser.add_argument("--step", help="the docs/reproduce.sh step whose runs to compare with (default: the task)")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="dsaa.FIELD=VALUE",
                        help="the step's `eval.run --set` overrides, e.g. dsaa.abstraction.beta=2 (repeatable)")
    parser.add_argument("--seed", type=int, required=True)
    parser.add_argument("--iterations", type=int, help="rerun only the first N iterations (default: all of the "
                        "preset's); 1 retrains the abstraction of the seed's uniform data alone, in about 3 min")
    args = parser.parse_args(argv)
    step = args.step or args.task
    steps = sorted(p.parent.name for p in (ROOT / "docs" / "results").glob("*/per_iteration.csv"))
    if step not in steps:
        parser.error(f"--step {step!r} has no committed per_iteration.csv; the steps that have one: {', '.join(steps)}")
    with open(ROOT / "docs" / "results" / step / "per_iteration.csv") as handle:
        committed = [row for row in csv.DictReader(handle) if row["method"] == "dsaa" and int(row["seed"]) == args.seed]
    if not committed:
        parser.error(f"docs/results/{step}/per_iteration.csv has no DSAA seed {args.seed}")
    if committed[0]["task"] != args.task:
        parser.error(f"--step {step} ran task {committed[0]['task']!r}, not --task {args.task!r}")
    # the seeding the committed run used: runs made before 2026-12-17 name none and used "offset"
    seeding = committed[0].get("seeding") or "offset"

    import agents.abstraction as abstraction
    import agents.dsaa as dsaa
    from eval.presets import budget
    from eval.runner import method_config, one_thread
    from suite.arm import TASK_LINES

    plan = budget(args.task, "paper", "fair")
    iterations = plan.exploration_iterations if args.iterations is None else args.iterations
    if not 1 <= iterations <= plan.exploration_iterations:
        parser.error(f"--iterations must be in 1..{plan.exploration_iterations} (the preset's), got {iterations}")
    try:
        config = method_config("dsaa", args.task, plan, args.overrides)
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
    print(f"Retrained with the committed run's seeding, {seeding!r} (agents.dsaa.iteration_seeds).\n")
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
