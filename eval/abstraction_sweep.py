"""Abstraction experiments over seeds: the paper's Figure 5 (exploration data) and its appendix ablations.

Each configuration is one `python -m agents.dsaa.abstraction` command; the sweep runs it for every seed on a
process pool (one thread per run), skips runs whose `metrics.json` already holds the same command (so an
interrupted sweep resumes), and summarizes the metrics over seeds:

- adjusted Rand index against the four rooms (doors left out), and the share of seeds where it is 1;
- room purity: the share of cells whose abstract state lies mostly in their own room (1 when the
  abstraction refines the rooms, whatever N);
- balance: entropy of the abstract-state sizes over the cells (on the arms: over a slice of poses), over
  log N; data balance: the same over the transitions the abstraction was trained on;
- noise invariance (noisy data only): the share of cells given the same abstract state with either value
  of the noise bit;
- edges of the abstract graph, and training seconds.

    python -m eval.abstraction_sweep --group figure5 --seeds 5 --workers 2 --out runs/abstractions
    python -m eval.abstraction_sweep --group ablations --seeds 5 --workers 2 --out runs/abstractions

writes `runs/abstractions/<group>.csv`, `<group>.md` (the summary over seeds), `<group>_per_seed.csv`
(every run's metrics, one row per configuration and seed) and `<group>.png` (each configuration's
pictures, one column per seed) beside one folder per run.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
from pathlib import Path

import numpy as np

# name -> (task, the agents.dsaa.abstraction arguments); every other setting is the paper's default
CONFIGS: dict[str, tuple[str, tuple[str, ...]]] = {
    # Figure 5: the exploration data (paper Sec. 5.2)
    "uniform_n4": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4")),
    "expert_n8": ("fourrooms_grid", ("--dataset", "expert", "--n-states", "8")),
    "options_n16": ("fourrooms_grid", ("--dataset", "options", "--n-states", "16")),
    "noisy_n16": ("fourrooms_grid", ("--dataset", "noisy", "--n-states", "16")),
    # appendix ablations, on the uniform data
    "uniform_n8": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "8")),
    "uniform_n16": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "16")),
    "softmax_beta1": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--relaxation", "softmax",
                                         "--beta", "1")),
    "softmax_beta10": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--relaxation", "softmax",
                                          "--beta", "10")),
    "softmax_beta100": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--relaxation", "softmax",
                                           "--beta", "100")),
    "reconstruction": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--decoder", "reconstruction")),
    "per_sample_entropy": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--entropy", "per_sample")),
    # the entropy weight: the ablations' N = 4, 8, 16 again with beta 2 instead of the paper's 10 (the
    # CNN with beta 2 did not collapse at N=8; section 6 of docs/results.md)
    "uniform_n4_beta2": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--beta", "2")),
    "uniform_n8_beta2": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "8", "--beta", "2")),
    "uniform_n16_beta2": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "16", "--beta", "2")),
    # scalability (appendix A.5): the CNN encoder on pixels (the paper's N: 4 and 8 on FourRooms, 16 on
    # Arm2D), and the 10-joint arm with its poses per abstract state
    # The CNN at a reduced budget: 2k updates of 256 (and 50k steps of 64x64 renders), which one CPU core
    # trains in minutes. The paper's 5k updates of 1024 on 64x64 renders: see pixels_fourrooms_n4_paper
    "pixels_grid_n4": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--obs-type", "pixels",
                                          "--updates", "2000", "--batch-size", "256")),
    "pixels_grid_n8": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "8", "--obs-type", "pixels",
                                          "--updates", "2000", "--batch-size", "256")),
    "pixels_grid_n4_beta10": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--obs-type", "pixels",
                                                 "--updates", "2000", "--batch-size", "256", "--beta", "10")),
    "pixels_fourrooms_n4": ("fourrooms", ("--dataset", "uniform", "--n-states", "4", "--obs-type", "pixels",
                                          "--steps", "50000", "--updates", "2000", "--batch-size", "256")),
    "pixels_arm2d_n16": ("arm2d_hard", ("--dataset", "uniform", "--n-states", "16", "--obs-type", "pixels",
                                        "--steps", "50000", "--updates", "2000", "--batch-size", "256")),
    # The 19x19 grid at the paper's budget (5k updates of 1024): about 80 ms an update on one core of the
    # dev VM once denormals are flushed (agents.common.networks.flush_denormals), so 7 min a run. With the
    # project's pixel beta (2), and with the paper's FourRooms beta (10)
    "pixels_grid_n4_paper": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--obs-type", "pixels")),
    "pixels_grid_n8_paper": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "8", "--obs-type", "pixels")),
    "pixels_grid_n4_paper_beta10": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--obs-type",
                                                       "pixels", "--beta", "10")),
    "pixels_grid_n8_paper_beta10": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "8", "--obs-type",
                                                       "pixels", "--beta", "10")),
    "arm10_n8": ("arm10_easy", ("--dataset", "uniform", "--n-states", "8")),
    # Figure 5's datasets (b)-(d) with beta 2 instead of the paper's 10 (with beta 2, N = 8 and 16 refine
    # the rooms on uniform data; section 4 of docs/results.md)
    "expert_n8_beta2": ("fourrooms_grid", ("--dataset", "expert", "--n-states", "8", "--beta", "2")),
    "options_n16_beta2": ("fourrooms_grid", ("--dataset", "options", "--n-states", "16", "--beta", "2")),
    "noisy_n16_beta2": ("fourrooms_grid", ("--dataset", "noisy", "--n-states", "16", "--beta", "2")),
    # the arms' N=8 abstraction on uniform data, with the paper's beta 25 and with beta 2
    "arm2d_n8": ("arm2d_hard", ("--dataset", "uniform", "--n-states", "8")),
    "arm2d_n8_beta2": ("arm2d_hard", ("--dataset", "uniform", "--n-states", "8", "--beta", "2")),
    "arm10_n8_beta2": ("arm10_easy", ("--dataset", "uniform", "--n-states", "8", "--beta", "2")),
    # beta 25 with phi on the raw observation, as the authors' code feeds it (added 2026-12-19)
    "arm2d_n8_raw": ("arm2d_hard", ("--dataset", "uniform", "--n-states", "8", "--raw-inputs")),
    "arm10_n8_raw": ("arm10_easy", ("--dataset", "uniform", "--n-states", "8", "--raw-inputs")),
    # The reduced-budget pixel runs again with the CNN's input minus the data's mean image (this project's
    # option, not the paper's): eval/probe_pixels.py found that the uncentred CNN cannot tell the point
    # mass's positions apart in the renders, even when trained on the room labels
    "pixels_grid_n4_centred": ("fourrooms_grid", ("--dataset", "uniform", "--n-states", "4", "--obs-type", "pixels",
                                                  "--updates", "2000", "--batch-size", "256", "--centre-pixels")),
    "pixels_fourrooms_n4_centred": ("fourrooms", ("--dataset", "uniform", "--n-states", "4", "--obs-type", "pixels",
                                                  "--steps", "50000", "--updates", "2000", "--batch-size", "256",
                                                  "--centre-pixels")),
    "pixels_arm2d_n16_centred": ("arm2d_hard", ("--dataset", "uniform", "--n-states", "16", "--obs-type", "pixels",
                                                "--steps", "50000", "--updates", "2000", "--batch-size", "256",
                                                "--centre-pixels")),
    # The point mass's 64x64 renders at the paper's budget (200k steps, 5k updates of 1024): 37 min on one
    # core of the dev VM (0.44 s an update)
    "pixels_fourrooms_n4_paper": ("fourrooms", ("--dataset", "uniform", "--n-states", "4", "--obs-type", "pixels")),
    # Arm2D's 64x64 renders at the paper's budget (100k steps, 20k updates of 512, N=16 as in the paper's
    # appendix A.5 figure): 61 min on one core of the dev VM (0.18 s an update)
    "pixels_arm2d_n16_paper": ("arm2d_hard", ("--dataset", "uniform", "--n-states", "16", "--obs-type", "pixels")),
}
GROUPS = {
    "figure5": ("uniform_n4", "expert_n8", "options_n16", "noisy_n16"),
    "ablations": ("uniform_n4", "uniform_n8", "uniform_n16", "softmax_beta1", "softmax_beta10", "softmax_beta100",
                  "reconstruction", "per_sample_entropy"),
    "entropy_weight": ("uniform_n4_beta2", "uniform_n8_beta2", "uniform_n16_beta2"),
    "pixels_grid": ("pixels_grid_n4", "pixels_grid_n8", "pixels_grid_n4_beta10"),
    "pixels_grid_paper": ("pixels_grid_n4_paper", "pixels_grid_n8_paper", "pixels_grid_n4_paper_beta10",
                          "pixels_grid_n8_paper_beta10"),
    "arm10": ("arm10_n8",),
    "pixels_mujoco": ("pixels_fourrooms_n4", "pixels_arm2d_n16"),
    "pixels_centred": ("pixels_grid_n4_centred", "pixels_fourrooms_n4_centred", "pixels_arm2d_n16_centred"),
    "pixels_mujoco_paper": ("pixels_fourrooms_n4_paper",),
    "pixels_arm2d_paper": ("pixels_arm2d_n16_paper",),
    "figure5_beta2": ("uniform_n4_beta2", "expert_n8_beta2", "options_n16_beta2", "noisy_n16_beta2"),
    "arms_entropy_weight": ("arm2d_n8", "arm2d_n8_beta2", "arm10_n8", "arm10_n8_beta2"),
    "arms_raw_inputs": ("arm2d_n8_raw", "arm10_n8_raw"),
}
SUMMARY_FIELDS = ("adjusted_rand_index", "room_purity", "balance", "dataset_balance", "noise_invariance", "edges",
                  "train_seconds")


def command(name: str, seed: int, out: Path, extra: tuple[str, ...] = ()) -> list[str]:
    """The agents.dsaa.abstraction arguments of one run."""
    task, args = CONFIGS[name]
    return ["--task", task, *args, *extra, "--seed", str(seed), "--out", str(out / name / f"seed{seed}")]


def run_one(spec: dict) -> dict:
    """One abstraction run in a fresh worker: one thread, like every eval run."""
    from agents.dsaa.abstraction import main
    from eval.runner import one_thread

    with one_thread():
        main(spec["argv"])
    return json.loads((Path(spec["folder"]) / "metrics.json").read_text())


def finished(folder: Path, argv: list[str]) -> dict | None:
    """The stored metrics of a run made by exactly this command, else None."""
    path = folder / "metrics.json"
    if not path.exists():
        return None
    metrics = json.loads(path.read_text())
    return metrics if metrics.get("command") == "python -m agents.dsaa.abstraction " + " ".join(argv) else None


def summarize(name: str, runs: list[dict]) -> dict:
    row = {"config": name, "task": CONFIGS[name][0], "args": " ".join(CONFIGS[name][1]), "n_seeds": len(runs)}
    for field in SUMMARY_FIELDS:
        values = np.array([run[field] for run in runs if field in run], dtype=float)
        if len(values):
            row[f"{field}_mean"], row[f"{field}_std"] = float(values.mean()), float(values.std())
    if all("adjusted_rand_index" in run for run in runs):
        row["rooms_recovered"] = sum(run["adjusted_rand_index"] > 0.999 for run in runs)
    return row


def write_tables(rows: list[dict], path_stem: Path) -> None:
    fields = sorted({key for row in rows for key in row}, key=lambda k: list(rows[0]).index(k) if k in rows[0] else 99)
    with open(path_stem.with_suffix(".csv"), "w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=fields)
        writer.writeheader()
        writer.writerows(rows)
    lines = ["| config | seeds | ARI (rooms) | rooms recovered | room purity | balance | data balance | "
             "noise invariance | edges | train s |", "|---|---|---|---|---|---|---|---|---|---|"]
    for row in rows:
        lines.append(f"| `{row['config']}` | {row['n_seeds']} | {_pm(row, 'adjusted_rand_index')} | "
                     f"{_recovered(row)} | {_pm(row, 'room_purity')} | "
                     f"{_pm(row, 'balance')} | {_pm(row, 'dataset_balance')} | {_pm(row, 'noise_invariance')} | "
                     f"{_pm(row, 'edges', 1)} | {_pm(row, 'train_seconds', 0)} |")
    path_stem.with_suffix(".md").write_text("\n".join(lines) + "\n")


PER_SEED_FIELDS = ("adjusted_rand_index", "room_purity", "balance", "dataset_balance", "noise_invariance",
                   "empty_states", "edges", "final_sr_loss", "train_seconds", "wall_seconds")


def write_per_seed(results: dict[tuple[str, int], dict], names: list[str], seeds: list[int], path: Path) -> None:
    """Every run's metrics, so that a claim about one seed can be checked against the committed table (a
    field a run does not have, such as the rooms' on the arms, is left empty)."""
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(("config", "seed", *PER_SEED_FIELDS))
        for name in names:
            for seed in seeds:
                run = results[(name, seed)]
                writer.writerow((name, seed, *(run.get(field, "") for field in PER_SEED_FIELDS)))


def _recovered(row: dict) -> str:
    """'3/5' seeds that recovered the rooms; '-' on the arms, which have no rooms."""
    return f"{row['rooms_recovered']}/{row['n_seeds']}" if "rooms_recovered" in row else "-"


def _pm(row: dict, field: str, digits: int = 2) -> str:
    """'mean ± std' of a summarized field, '-' where the runs have none."""
    if field + "_mean" not in row:
        return "-"
    # round, then + 0.0: a mean of -0.0 (the balance of a single occupied state, in older runs) or a tiny
    # negative one (an ARI of -2e-5) prints 0.00, not -0.00
    return f"{round(row[field + '_mean'], digits) + 0.0:.{digits}f} ± {row[field + '_std']:.{digits}f}"


def montage(names: list[str], seeds: list[int], out: Path, path: Path) -> None:
    """Every run's abstraction.png, one row per configuration and one column per seed."""
    from agents.common.plots import headless_pyplot

    plt = headless_pyplot()
    fig, axes = plt.subplots(len(names), len(seeds), figsize=(1.9 * len(seeds), 1.9 * len(names)), squeeze=False)
    for r, name in enumerate(names):
        for c, seed in enumerate(seeds):
            ax = axes[r, c]
            ax.imshow(plt.imread(out / name / f"seed{seed}" / "abstraction.png"))
            ax.set_xticks([])
            ax.set_yticks([])
            if c == 0:
                ax.set_ylabel(name, fontsize=8)
            if r == 0:
                ax.set_title(f"seed {seed}", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=65)  # small enough to commit: figure5.png (20 pictures) is about 110 KB
    plt.close(fig)


def main(argv=None) -> int:
    from eval.sweep import run_local

    parser = argparse.ArgumentParser(prog="python -m eval.abstraction_sweep", description=__doc__.split("\n\n")[0])
    parser.add_argument("--group", required=True, help=f"one of: {', '.join(GROUPS)}")
    parser.add_argument("--seeds", type=int, default=5, help="seeds 0..N-1")
    parser.add_argument("--seed-list", default=None, metavar="S,S,...",
                        help="these seeds instead of 0..N-1, e.g. 0,3,4 (eval.experiments runs a subset)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1)
    parser.add_argument("--out", default="runs/abstractions")
    parser.add_argument("--extra", default="", help="more agents.dsaa.abstraction arguments for every run, e.g. "
                                                    "'--steps 20000 --updates 200' (a smoke test)")
    args = parser.parse_args(argv)
    if args.group not in GROUPS:
        parser.error(f"unknown group {args.group!r}; valid groups: {', '.join(GROUPS)}")
    if args.seeds < 1 or args.workers < 1:
        parser.error(f"--seeds and --workers must be positive integers, got {args.seeds} and {args.workers}")
    seeds = list(range(args.seeds))
    if args.seed_list is not None:
        try:
            seeds = sorted({int(seed) for seed in args.seed_list.split(",")})
        except ValueError:
            parser.error(f"--seed-list must be comma-separated non-negative integers, got {args.seed_list!r}")
        if not seeds or seeds[0] < 0:
            parser.error(f"--seed-list must be comma-separated non-negative integers, got {args.seed_list!r}")
    out, names = Path(args.out), list(GROUPS[args.group])
    extra = tuple(args.extra.split())

    results: dict[tuple[str, int], dict] = {}
    todo = []
    for name in names:
        for seed in seeds:
            argv_run = command(name, seed, out, extra)
            done = finished(out / name / f"seed{seed}", argv_run)
            if done is not None:
                results[(name, seed)] = done
            else:
                todo.append({"name": name, "seed": seed, "argv": argv_run, "folder": str(out / name / f"seed{seed}")})
    print(f"{args.group}: {len(names)} configs x {len(seeds)} seeds, {len(results)} already done, {len(todo)} to run")

    def on_result(spec, metrics):
        results[(spec["name"], spec["seed"])] = metrics
        ari = f"ARI {metrics['adjusted_rand_index']:.3f}, " if "adjusted_rand_index" in metrics else ""  # no rooms
        print(f"  {spec['name']} seed {spec['seed']}: {ari}balance {metrics['balance']:.3f}, "
              f"{metrics['train_seconds']:.0f} s", flush=True)

    run_local(todo, args.workers, on_result, job=run_one)
    rows = [summarize(name, [results[(name, seed)] for seed in seeds]) for name in names]
    write_tables(rows, out / args.group)
    write_per_seed(results, names, seeds, out / f"{args.group}_per_seed.csv")
    montage(names, seeds, out, out / f"{args.group}.png")
    print((out / f"{args.group}.md").read_text())
    print(f"wrote {out / args.group}.csv, .md, _per_seed.csv and .png")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
