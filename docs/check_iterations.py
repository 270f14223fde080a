"""Reruns DSAA's exploration iterations of one committed Arm2D seed and compares them with the report.

    python docs/check_iterations.py --task arm2d_hard --seed 8     # about 25 min on one core

Runs `agents.dsaa.iterative_dsaa` with the paper preset's budget and DSAA's default config (one thread,
as every sweep run), then prints, per iteration, the data balance and graph edges next to the committed
`docs/results/TASK/per_iteration.csv`, and how many training batches had an abstract state with a
probability of exactly 0 in the batch marginal. Before commit 622ac8a such a batch made the entropy's
gradient NaN (see docs/results.md, section 4): a count of 0 everywhere says that the committed run did
not go through one. The online episodes are not rerun. Exits 1 if an iteration differs.
"""

from __future__ import annotations

import argparse
import csv
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python docs/check_iterations.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", default="arm2d_hard", choices=("arm2d_easy", "arm2d_hard", "arm10_easy"))
    parser.add_argument("--seed", type=int, required=True)
    args = parser.parse_args(argv)
    with open(ROOT / "docs" / "results" / args.task / "per_iteration.csv") as handle:
        committed = [row for row in csv.DictReader(handle) if row["method"] == "dsaa" and int(row["seed"]) == args.seed]
    if not committed:
        parser.error(f"docs/results/{args.task}/per_iteration.csv has no DSAA seed {args.seed}")

    import agents.abstraction as abstraction
    import agents.dsaa as dsaa
    from eval.presets import budget
    from eval.runner import method_config, one_thread

    zero_batches = [0]
    entropy = abstraction.negative_entropy

    def counting_entropy(p, dim=-1):  # the training batches' marginals (they carry a gradient)
        if p.requires_grad and bool((p == 0).any()):
            zero_batches[0] += 1
        return entropy(p, dim)

    per_iteration = []
    train = abstraction.train_abstraction

    def counting_train(*args, **kwargs):
        before = zero_batches[0]
        result = train(*args, **kwargs)
        per_iteration.append(zero_batches[0] - before)
        return result

    plan = budget(args.task, "paper", "fair")
    abstraction.negative_entropy, dsaa.train_abstraction = counting_entropy, counting_train
    try:
        with one_thread():
            _, history = dsaa.iterative_dsaa(args.task, plan.exploration_iterations, plan.reward_free_steps,
                                             method_config("dsaa", args.task, plan, []), seed=args.seed)
    finally:  # the counting wrappers are for this check only
        abstraction.negative_entropy, dsaa.train_abstraction = entropy, train
    print("| iteration | data balance | committed | edges | committed | batches with a probability of 0 |")
    print("|---|---|---|---|---|---|")
    same = True
    for rerun, row, zeros in zip(history, committed, per_iteration):
        match = rerun["balance"] + 0.0 == float(row["balance"]) + 0.0 and rerun["edges"] == int(row["edges"])
        same &= match
        print(f"| {rerun['iteration']} | {rerun['balance']:.6f} | {float(row['balance']):.6f} | {rerun['edges']} | "
              f"{row['edges']} | {zeros} |" + ("" if match else " differs"))
    print("every iteration as committed" if same else "some iterations differ from the committed run")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())
