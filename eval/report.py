"""docs/results.md, its figures and the README's results table, rendered from the committed run archives.

    python -m eval.experiments render            # writes them
    python -m eval.experiments render --check    # exits 1 if a committed file differs (tests run this)

Every number, table and figure comes from docs/archives/*.jsonl.gz through the functions below; the
prose around them is this module's template. A verdict is a rule over the numbers (`_arm_verdict`,
`_ablation_verdict`, ...), so a new seed that changes a result changes its verdict too. Do not edit
docs/results.md by hand: change the archives (`eval.experiments archive`) or this template.
"""

from __future__ import annotations

import functools
import re
import sys
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from eval import archive, experiments, leaderboard
from eval.abstraction_sweep import GROUPS, summarize
from eval.presets import AUTHORS_STOP, QUICK_TASKS, budget, task_line
from suite.arm import AUTHORS_CODE_LINES

ROOT = experiments.ROOT
REPORT = ROOT / "docs" / "results.md"
README = ROOT / "README.md"
PICTURES = ROOT / "docs" / "img" / "results"  # committed pictures: montages written by `run`, copied by `archive`
FIGURES = PICTURES  # where the rendered figures go (a scratch folder while --check compares)
README_BEGIN, README_END = "<!-- results table: rendered by `python -m eval.experiments render` -->", \
    "<!-- end of the rendered results table -->"
QUICKSTART_BEGIN, QUICKSTART_END = "<!-- main command's output: rendered by `python -m eval.experiments render` -->", \
    "<!-- end of the rendered output -->"
ARM_NAMES = {"random": "random actions", "soft_q": "soft Q", "soft_q_authors": "soft Q (the authors' schedule)",
             "soft_q_gamma_0.999": "soft Q, gamma 0.999 (diverging)",
             "dsaa": "DSAA", "dsaa_beta2": "DSAA, beta 2", "dsaa_keep_abstraction": "DSAA, abstraction kept",
             "dsaa_options_gamma_0.99": "DSAA, options' gamma 0.99",
             "dsaa_first_reward_credit": "DSAA, first reward credited",
             "dsaa_task_reward_x1": "DSAA, options' task reward x 1",
             "dsaa_first_abstraction": "DSAA, first abstraction kept as is",
             "dsaa_huber_options": "DSAA, options' Huber loss",
             "dsaa_walk_only": "DSAA, walk alone", "eigenoptions": "eigenoptions",
             "successor_options": "successor options", "contrastive": "contrastive"}


# ---- the archives, as runs --------------------------------------------------------------------------

def _records(name: str) -> tuple[dict, list[dict]]:
    return archive.read(experiments.archive_path(name))


def experiment_runs(name: str) -> list[dict]:
    """An eval.run experiment's runs, the shared arms' taken from their experiment (by arm and config
    hash), each named by this experiment's arm label."""
    experiment = experiments.get(name)
    runs = []
    for label, arm in experiment.arms.items():
        source, source_arm = arm.shared_from or (name, label)
        found = [r for r in archive.runs_of(experiments.archive_path(source)) if r["method"] == source_arm
                 and r["seed"] in experiment.seeds]
        runs += [{**r, "method": label} for r in found]
    return runs


def legacy_runs() -> list[dict]:
    return archive.runs_of(experiments.archive_path("legacy_offset_seeding"))


def abstraction_runs(name: str) -> dict[tuple[str, int], dict]:
    """(configuration, seed) -> the run's metrics."""
    _, records = _records(name)
    return {(r["config"], r["seed"]): r["metrics"] for r in records if r["kind"] == "abstraction"}


def table(name: str, table_name: str):
    _, records = _records(name)
    return next(r["rows"] for r in records if r["kind"] == "table" and r["name"] == table_name)


# ---- numbers ------------------------------------------------------------------------------------------

def by_method(runs: list[dict]) -> dict[str, list[dict]]:
    groups = defaultdict(list)
    for run in sorted(runs, key=lambda r: r["seed"]):
        groups[run["method"]].append(run)
    return groups


def rewarded(run: dict) -> np.ndarray:
    """Per online episode of `run`, whether it earned any reward: the authors' success (`episode_reward > 0`)."""
    return np.asarray(run["metrics"]["return"], dtype=float) > 0


def seeds_rewarded(runs: list[dict]) -> list[int]:
    """The seeds whose run earned a reward in any online episode (counted from the returns)."""
    return sorted(run["seed"] for run in runs if rewarded(run).any())


def rewarded_episodes(runs: list[dict]) -> tuple[int, int]:
    """(episodes with any reward, episodes) over the runs."""
    flags = [rewarded(run) for run in runs]
    return sum(int(f.sum()) for f in flags), sum(f.size for f in flags)


def threshold_met(runs: list[dict]) -> int:
    """How many of these runs met the authors' stopping rule (the last 10 episodes above 70% success)."""
    return sum(r["metrics"]["threshold_met"] for r in runs)


def row_of(rows: list[dict], method: str, metric: str) -> dict:
    return next(r for r in rows if r["method"] == method and r["metric"] == metric)


def interval(row: dict) -> str:
    return f"{row['iqm']:.2f} [{row['ci_low']:.2f}, {row['ci_high']:.2f}]"


def overlaps(a: dict, b: dict) -> bool:
    return a["ci_low"] <= b["ci_high"] and b["ci_low"] <= a["ci_high"]


def p_better(runs: list[dict], focus: str, other: str) -> float:
    return next(r["p_dsaa_better"] for r in leaderboard.improvements(runs, focus) if r["baseline"] == other)


def _seeds(seeds) -> str:
    return ", ".join(map(str, seeds)) if seeds else "none"


def _span(seeds) -> str:
    return experiments._span(seeds)


# ---- the template ---------------------------------------------------------------------------------------

@dataclass
class Section:
    lines: list[str]
    summary: list[tuple[str, str, str, str]]  # (experiment, the paper's claim, here, verdict)


def _command(name: str) -> str:
    experiment = experiments.get(name)
    if isinstance(experiment, experiments.RunExperiment) and not experiment.runnable:
        return (f"```bash\ngit checkout {experiment.made_by} && python -m eval.experiments run {name} --workers 2\n```"
                "\n\n(made by that commit: today's arm protocol is another, see the next sections)")
    return (f"```bash\npython -m eval.experiments run {name} --workers 2 && python -m eval.experiments archive "
            f"{name}\n```")


def archived(name: str) -> bool:
    return experiments.archive_path(name).exists()


def _provenance(name: str, runs=None) -> str:
    header, records = _records(name)
    recorded = header.get("recorded") or {}
    parts = []
    if runs is None:  # an abstraction sweep: each run's metrics.json has its wall time
        walls = [r["metrics"]["wall_seconds"] for r in records if r["kind"] == "abstraction"
                 and "wall_seconds" in r["metrics"]]
        if walls:
            parts.append(f"wall time {min(walls) / 60:.1f} to {max(walls) / 60:.1f} min a run, one core each")
    if runs:
        walls = [r["wall_seconds"] for r in runs if r.get("wall_seconds") is not None]
        cpus = _cpu_models(runs)
        if walls:
            parts.append(f"wall time {min(walls) / 60:.0f} to {max(walls) / 60:.0f} min a run, "
                         f"{sum(walls) / 3600:.1f} h in all")
        if cpus:
            parts.append("CPU " + "; ".join(cpus))
    if recorded.get("machine") and not any(p.startswith("CPU") for p in parts):
        parts.append(recorded["machine"])
    if recorded.get("wall") and not any(p.startswith("wall") for p in parts):
        parts.append(recorded["wall"])
    archived = f"[`docs/archives/{name}.jsonl.gz`](archives/{name}.jsonl.gz)"
    return f"*Runs: {archived}" + (f"; {'; '.join(parts)}" if parts else "") + ".*"


def _cpu_models(runs: list[dict]) -> list[str]:
    """The CPU models the runs recorded, each with the vector instructions torch used on it where recorded
    (runs repeat bit for bit only on the same kind; a run that recorded no CPU is left out)."""
    kinds = set()
    for run in runs:
        cpu = run["provenance"].get("cpu") or {}
        if cpu.get("model"):
            kinds.add(cpu["model"] + (f" ({cpu['torch_capability']})" if cpu.get("torch_capability") else ""))
    return sorted(kinds)


def _headline(verdict: str) -> str:
    """A verdict's bold word and its parenthesis, without the reasons after the colon."""
    return verdict.split(":")[0]


def _leaderboard_table(rows: list[dict], improvements: list[dict], metric: str, focus: str = "dsaa") -> list[str]:
    p = {r["baseline"]: r["p_dsaa_better"] for r in improvements}
    lines = [f"| method | runs x tasks | mean ± std | IQM [95% CI] | unsolved | P({ARM_NAMES.get(focus, focus)} "
             "better) |", "|---|---|---|---|---|---|"]
    for row in rows:
        if row["metric"] != metric:
            continue
        chance = f"{p[row['method']]:.2f}" if row["method"] in p else "-"
        lines.append(f"| {ARM_NAMES.get(row['method'], row['method'])} | {row['n']} | {row['mean']:.2f} ± "
                     f"{row['std']:.2f} | {interval(row)} | {row['unsolved']} | {chance} |")
    return lines


@functools.lru_cache(maxsize=None)
def table1_section() -> Section:
    lines = ["## Table 1: diffusion time on FourRooms", "",
             "Diffusion time: the 1-based index of the first of at most 100 online episodes (200 steps each) that "
             "reaches the goal, while the method learns from the sparse goal reward; lower is better, a goal never "
             "reached scores 101 and counts as unsolved. Every method gets the same 200k-step reward-free walk. "
             "The authors' protocol: start (2, 2), 30 goals drawn from the walk's cells, one pretraining seed. "
             "The fair protocol: 30 start-goal pairs drawn from all free cells, 5 seeds. `fourrooms` is the "
             "MuJoCo point mass in the same maze (not in the paper).", ""]
    summary = []
    paper_order = ("dsaa", "contrastive", "eigenoptions", "random")  # the paper's Table 1 ranking
    for name in ("table1_grid_paper", "table1_grid_fair", "table1_fourrooms_paper", "table1_fourrooms_fair"):
        experiment = experiments.get(name)
        runs = experiment_runs(name)
        rows, improvements = leaderboard.table_rows(runs), leaderboard.improvements(runs)
        times = {r["method"]: r for r in rows if r["metric"] == "diffusion_time"}
        best_iqm = min(times.values(), key=lambda r: r["iqm"])
        closest = max(improvements, key=lambda r: -r["p_dsaa_better"])
        means = [times[m]["mean"] for m in paper_order]
        best_mean = min(times.values(), key=lambda r: r["mean"])
        if means == sorted(means) and experiment.protocol == "paper" and experiment.task == "fourrooms_grid":
            verdict = "**reproduced** (DSAA best, the paper's ranking holds)"
        elif len(experiment.seeds) == 1:  # one pretraining seed: the bootstrap interval says nothing
            verdict = (f"{ARM_NAMES[best_mean['method']]} best mean, {ARM_NAMES[best_iqm['method']]} best IQM "
                       "(one seed: no interval)")
        elif best_iqm["method"] != "dsaa" and not overlaps(best_iqm, times["dsaa"]):
            verdict = f"{ARM_NAMES[best_iqm['method']]} **better** than DSAA"
        elif closest["p_dsaa_better"] < 0.6:
            verdict = f"DSAA **not told apart** from {ARM_NAMES[closest['baseline']]}"
        else:
            verdict = "DSAA best"
        here = "; ".join(f"{ARM_NAMES[m]} {times[m]['mean']:.2f}" for m in times) + \
            f"; closest: {ARM_NAMES[closest['baseline']]}, P(DSAA better) = {closest['p_dsaa_better']:.2f}"
        lines += [f"### {experiment.task}, the {experiment.protocol} protocol (`{name}`)", "", _command(name), "",
                  *_leaderboard_table(rows, improvements, "diffusion_time"), ""]
        exact = [r for r in rows if r["metric"] == "exact_diffusion_time"]
        summary_rows = [r for r in _records(name)[1] if r["kind"] == "table" and r["name"] ==
                        "exact_diffusion_time_summary"]
        if exact:
            lines += ["Machado's exact diffusion time of the options as tables (primitive steps, from the reward-free "
                      "data's model): " + ", ".join(f"{ARM_NAMES[r['method']]} {r['mean']:,.0f}" for r in exact) +
                      ".", ""]
        elif summary_rows:
            lines += ["Machado's exact diffusion time, mean over the seeds (primitive steps; the archive keeps this "
                      "summary only): " + ", ".join(f"{ARM_NAMES[r['method']]} {float(r['mean']):,.0f}"
                                                    for r in summary_rows[0]["rows"]) + ".", ""]
        lines += [f"Seeds {_span(experiment.seeds)}. Verdict: {verdict}.", "", _provenance(name, runs), ""]
        summary.append((name, experiment.claim, here, verdict))
    lines += ["DSAA here learns its options and finds the goal's abstract state itself; the authors' DSAA was "
              "given both. Eigenoptions are run without the authors' bugs; the few goals beside the central wall "
              "junction that they cannot reach set their mean (the exact diffusion time above). The paper's Random "
              "was scored by another rule than the other methods (reference-facts).", ""]
    return Section(lines, summary)


def figure1_section() -> Section:
    rows = table("figure1", "sr_distance")
    lines = ["## Figure 1: the successor representation as a distance", "", _command("figure1"), "",
             f"Exact SRs on the two-room grid (gamma {rows['gamma']}), from three reference cells, without and with "
             "the wall-hugging option. Other room / own room: the mean SR distance to the cells of the other room "
             "over that to the cells of the reference's own room.", "",
             "| policy | reference | max distance | mean distance | other room / own room |", "|---|---|---|---|---|"]
    for policy, items in rows["rows"].items():
        for item in items:
            lines.append(f"| {policy} | {tuple(item['reference'])} | {item['max_distance']:.2f} | "
                         f"{item['mean_distance']:.2f} | {item['other_room_over_own_room']:.2f} |")
    plain, option = rows["rows"].values()
    shrinks = all(b["max_distance"] < a["max_distance"] and b["mean_distance"] < a["mean_distance"]
                  for a, b in zip(plain, option))
    separates = all(item["other_room_over_own_room"] > 1 for item in plain)
    verdict = "**reproduced**" if shrinks and separates else "**not reproduced**"
    lines += ["", "![Figure 1](img/results/figure1_sr_distance.png)", "",
              f"Verdict: {verdict} (the other room is farther from every reference: {separates}; the option shrinks "
              f"every distance: {shrinks}).", "", _provenance("figure1"), ""]
    return Section(lines, [("figure1", experiments.get("figure1").claim, "exact computation", verdict)])


# pictures of single runs that a sweep's `archive` copies beside its montages: group -> (picture, caption)
EXTRA_PICTURES = {"arms_entropy_weight": ("arm10_n8_beta2_poses.png",
                                          "Arm10, N=8, beta 2, seed 0: poses per abstract state"),
                  "arm10": ("arm10_n8_poses.png", "Arm10, N=8, beta 25, seed 0: poses per abstract state"),
                  "pixels_arm2d_paper": ("pixels_arm2d_n16_paper_abstraction.png",
                                         "Arm2D's 64x64 renders at the paper's budget, seed 0")}
SWEEP_COLUMNS = ("adjusted_rand_index", "room_purity", "balance", "dataset_balance", "edges")


COLLAPSE_BALANCE = 0.2  # a run whose abstract states' balance is below this collapsed to about one state


def _balance(metrics: dict) -> float:
    """The balance a collapse is judged on: over the maze's cells, or on the arms (no rooms, and the pose
    picture is only a slice of joints 1 and 2) over the transitions the abstraction was trained on."""
    return metrics["balance"] if "adjusted_rand_index" in metrics else metrics["dataset_balance"]


def _sweep_table(name: str, groups: dict[str, tuple[int, ...]]) -> tuple[list[str], dict[str, dict]]:
    """One table of every configuration of the groups (a configuration in two groups is listed once)."""
    runs = abstraction_runs(name)
    rows = {}
    lines = ["| group | configuration | seeds | ARI (rooms) | rooms recovered | room purity | balance | data balance | "
             "edges | collapsed |", "|---|---|---|---|---|---|---|---|---|---|"]
    for group, seeds in groups.items():
        for config in GROUPS[group]:
            if config in rows:
                continue
            metrics = [runs[(config, s)] for s in seeds]
            row = rows[config] = {**summarize(config, metrics),
                                  "collapsed": sum(_balance(m) < COLLAPSE_BALANCE for m in metrics)}
            cells = [f"{round(row[field + '_mean'], 2) + 0.0:.2f} ± {row[field + '_std']:.2f}"
                     if field + "_mean" in row else "-" for field in SWEEP_COLUMNS]
            recovered = f"{row['rooms_recovered']}/{row['n_seeds']}" if "rooms_recovered" in row else "-"
            lines.append(f"| `{group}` | `{config}` | {row['n_seeds']} | {cells[0]} | {recovered} | {cells[1]} | "
                         f"{cells[2]} | {cells[3]} | {cells[4]} | {row['collapsed']}/{row['n_seeds']} |")
    return lines, rows


def _sweep_block(name: str, lines: list[str], shown: str | None = None, caption: str = "") -> dict[str, dict]:
    """Appends an abstraction experiment's table, one montage shown and links to the others; returns its rows."""
    groups = experiments.get(name).groups
    table_lines, rows = _sweep_table(name, groups)
    lines += [*table_lines, ""]
    if shown:
        lines += [f"![{caption}](img/results/{shown}.png)", ""]
    lines += [_pictures(groups), ""]
    return rows


def _pictures(groups) -> str:
    """The groups' montages (one row per configuration, one column per seed) and single-run pictures."""
    links = [f"[`{group}`](img/results/{group}.png)" for group in groups if (PICTURES / f"{group}.png").exists()]
    links += [f"[{EXTRA_PICTURES[g][1]}](img/results/{EXTRA_PICTURES[g][0]})" for g in groups if g in EXTRA_PICTURES]
    return "Pictures (each configuration's abstraction, one column per seed): " + ", ".join(links) + "."


def _recovered(rows: dict, config: str) -> str:
    row = rows[config]
    return f"{row['rooms_recovered']}/{row['n_seeds']}"


def _collapsed(rows: dict, config: str) -> bool:
    """Most of the configuration's runs collapsed (balance below COLLAPSE_BALANCE)."""
    return 2 * rows[config]["collapsed"] > rows[config]["n_seeds"]


def figure5_section() -> Section:
    experiment = experiments.get("figure5")
    lines = ["## Figure 5: the effect of the exploration data", "", _command("figure5"), "",
             "DSAA's MLP abstraction of four datasets: (a) uniform random walk, N=4; (b) an expert to one room, N=8; "
             "(c) options' data, N=16; (d) uniform data with a noise bit, N=16. The adjusted Rand index against "
             "the rooms (doors left out); a run recovers the rooms at ARI 1; room purity is 1 for any refinement "
             "of the rooms; a run whose balance (of the abstract states over the cells; on the arms, over the "
             f"training data) is below {COLLAPSE_BALANCE} has collapsed to about one abstract state. With the "
             "authors' beta 10, then with beta 2. Whether an uncollapsed (b) or (c) groups the expert's goal room "
             "or the options' first room, as the paper's picture does, the montage shows.", ""]
    summary = []
    all_rows = _sweep_block("figure5", lines, "figure5_beta2", "Figure 5 with beta 2")
    for group in ("figure5", "figure5_beta2"):
        rows = {config: all_rows[config] for config in GROUPS[group]}
        collapsed = [c for c in rows if _collapsed(rows, c)]
        runs_collapsed = sum(row["collapsed"] for row in rows.values())
        total = sum(row["n_seeds"] for row in rows.values())
        here = f"(a) rooms on {_recovered(rows, GROUPS[group][0])} seeds; collapsed runs: {runs_collapsed} of {total}"
        verdict = ("**not reproduced** for " + ", ".join(collapsed) + " (most seeds collapse)") if collapsed else \
            "no panel collapses"
        summary.append(("figure5" if group == "figure5" else "figure5 (beta 2)", experiment.claim, here, verdict))
    lines += [f"Seeds {_span(experiment.groups['figure5'])}. Verdicts: " +
              "; ".join(f"{s[0]}: {s[3]}" for s in summary) + ".", "",
              "The collapses are a property of the loss with the paper's beta: a near-constant encoder whose Gumbel "
              "noise alone keeps the batch marginal uniform has a lower SR error than the informative one "
              "(the scalability section's probe scores both). A smaller beta avoids it.", "",
              _provenance("figure5"), ""]
    return Section(lines, summary)


def ablations_section() -> Section:
    experiment = experiments.get("ablations")
    lines = ["## Appendix ablations", "", _command("ablations"), "",
             "On uniform data: N = 4, 8, 16; the softmax relaxation instead of Gumbel; a reconstruction decoder "
             "(the D-VAE); the per-sample entropy instead of the marginal one; then N = 4, 8, 16 with beta 2; then "
             "the arms' N=8 abstraction of uniform data with the paper's beta 25 and with 2.", ""]
    summary = []
    all_rows = _sweep_block("ablations", lines)
    for group in ("ablations", "entropy_weight", "arms_entropy_weight"):
        rows = {config: all_rows[config] for config in GROUPS[group]}
        if group == "ablations":
            fail = [c for c in ("softmax_beta1", "softmax_beta10", "reconstruction") if rows[c]["rooms_recovered"] == 0]
            verdict = "**not reproduced** (softmax and the D-VAE recover the rooms)" if not fail else \
                "**reproduced** for " + ", ".join(fail)
            here = ", ".join(f"{c} {_recovered(rows, c)}" for c in rows)
            summary.append(("ablations", experiment.claim, here, verdict))
        elif group == "arms_entropy_weight":
            collapsed = [c for c in rows if _collapsed(rows, c)]
            here = "data balance " + ", ".join(f"{c} {rows[c]['dataset_balance_mean']:.2f}" for c in rows)
            summary.append(("ablations (arms)", "(appendix) the arms' N=8 abstractions, with the paper's beta 25",
                            here, "most seeds collapse in " + (", ".join(collapsed) or "none")))
    lines += [f"Seeds {_span(experiment.groups['ablations'])}. The paper's claim that softmax and the D-VAE fail "
              "does not hold on this grid, whose rooms are compact in (row, col); the marginal entropy's advantage "
              "over the per-sample one does.", "", _provenance("ablations"), ""]
    return Section(lines, summary)


def _arm_table(runs: list[dict], methods, focus: str = "dsaa") -> list[str]:
    rows = leaderboard.table_rows(runs)
    improvements = {r["baseline"]: r["p_dsaa_better"] for r in leaderboard.improvements(runs, focus)}
    lines = [f"| method | seeds rewarded | rewarded episodes | mean return, IQM [95% CI] | final return, mean | "
             f"P({ARM_NAMES.get(focus, focus)} better) |", "|---|---|---|---|---|---|"]
    groups = by_method(runs)
    for method in methods:
        seeds = seeds_rewarded(groups[method])
        rewarded, total = rewarded_episodes(groups[method])
        chance = f"{improvements[method]:.2f}" if method in improvements else "-"
        lines.append(f"| {ARM_NAMES.get(method, method)} | {len(seeds)} of {len(groups[method])} ({_seeds(seeds)}) | "
                     f"{rewarded} of {total} | {interval(row_of(rows, method, 'mean_return'))} | "
                     f"{row_of(rows, method, 'final_return')['mean']:.1f} | {chance} |")
    return lines


def _arm_verdict(runs: list[dict], focus: str, other: str) -> str:
    rows = leaderboard.table_rows(runs)
    a, b = row_of(rows, focus, "mean_return"), row_of(rows, other, "mean_return")
    chance = p_better(runs, focus, other)
    if not overlaps(a, b):
        word = "better" if a["iqm"] > b["iqm"] else "worse"
        return f"{ARM_NAMES[focus]} **{word}** than {ARM_NAMES[other]} (P = {chance:.2f}, intervals apart)"
    return f"{ARM_NAMES[focus]} **not told apart** from {ARM_NAMES[other]} (P = {chance:.2f}, intervals overlap)"


def _kept(runs: list[dict]) -> int:
    """Runs whose last 5 episodes are all rewarded: a found reward kept."""
    return sum(bool(rewarded(run)[-5:].all()) for run in runs)


def _returns_figure(runs: list[dict], name: str) -> str:
    path = FIGURES / f"{name}_returns.png"
    leaderboard.plot_returns(runs, path)
    return f"![{name}: return curves](img/results/{path.name})"


FAIR_WINDOW = 10  # the fair protocol's curves: each run's trailing mean over the stopping rule's window


def _fair_figures(runs: list[dict], name: str) -> str:
    """The fair protocol's success-rate and return curves over 200 episodes, each run smoothed by its
    trailing mean over FAIR_WINDOW episodes (per-episode curves of 200 points are unreadable)."""
    success, returns = FIGURES / f"{name}_success.png", FIGURES / f"{name}_returns.png"
    leaderboard.plot_success(runs, success, window=FAIR_WINDOW)
    leaderboard.plot_returns(runs, returns, window=FAIR_WINDOW)
    return (f"![{name}: success rate, trailing {FAIR_WINDOW} episodes](img/results/{success.name}) "
            f"![{name}: return curves, trailing {FAIR_WINDOW} episodes](img/results/{returns.name})")


def arms_section() -> Section:
    lines = ["## Arm2D and Arm10 before 2026-12-19: reward-free exploration, then 20 episodes", "",
             "The arms' protocol until 2026-12-19 (runs of commit "
             f"{experiments.PRETRAINED_PROTOCOL}, whose DSAA kept defects found since: the options' replay held no "
             "task reward from pretraining, a rewarded step gave the options 1 against 200 for a target, the "
             "self-loop was random, nothing planned back to the reward, and phi's scaled inputs let beta 25 "
             "collapse the abstraction; the next section's protocol replaces it). "
             "The paper's budgets: 10 seeds; DSAA explores for 10 iterations of 100k reward-free steps (its options "
             "drive iterations 2 to 10), then every method has 20 online episodes of 5000 steps with the reward, 1 "
             "per step with the ball below the line (`arm2d_easy` y < 11, `arm2d_hard` y < 9, the paper's text). "
             "Soft Q learns from the same uniform data and online; random actions are the floor. A seed is "
             "rewarded when any of its episodes earned a reward; the mean return over a run's episodes is the "
             "compared score.", ""]
    summary = []
    for name, methods, focus_pairs in (("arm2d_easy", ("random", "soft_q", "dsaa"), (("dsaa", "soft_q"),)),
                                       ("arm2d_hard", ("random", "soft_q", "dsaa"), (("dsaa", "soft_q"),)),
                                       ("arm10_easy", ("random", "soft_q", "dsaa", "dsaa_beta2"),
                                        (("dsaa", "soft_q"), ("dsaa_beta2", "soft_q")))):
        experiment = experiments.get(name)
        runs = experiment_runs(name)
        lines += [f"### `{experiment.task}`", "", _command(name), "", *_arm_table(runs, methods)]
        if "dsaa_beta2" in methods:
            beta2 = [r for r in runs if r["method"] != "dsaa"]
            rows = {r["baseline"]: r["p_dsaa_better"] for r in leaderboard.improvements(beta2, "dsaa_beta2")}
            lines += ["", "P(DSAA with beta 2 better): " + ", ".join(f"than {ARM_NAMES[m]} {p:.2f}"
                                                                        for m, p in rows.items()) + "."]
        verdicts = [_arm_verdict(runs, focus, other) for focus, other in focus_pairs]
        kept = {m: _kept(g) for m, g in by_method(runs).items()}
        lines += ["", _returns_figure(runs, name), "",
                  f"Seeds {_span(experiment.seeds)}. Runs that kept the reward over their last 5 episodes: " +
                  ", ".join(f"{ARM_NAMES[m]} {kept[m]}" for m in methods) + ". Verdict: " + "; ".join(verdicts) +
                  ".", "", _provenance(name, runs), ""]
        groups = by_method(runs)
        here = "; ".join(f"{ARM_NAMES[m]} rewarded on {len(seeds_rewarded(groups[m]))} of {len(groups[m])} seeds"
                         for m in methods)
        summary.append((name, experiment.claim, here, "; ".join(verdicts)))
    lines += ["The rewards are single episodes: no run keeps the ball below the line, whatever the method. The "
              "abstractions of the paper's beta 25 are nearly collapsed in most exploration iterations "
              "(`per_iteration` in the archives: balance), so DSAA has little graph to plan over; with beta 2 they "
              "are not, and on the 10-joint arm DSAA then reaches the reward on more seeds. The next section "
              "asks whether DSAA's SMDP values, rather than its abstraction and lazy walk, earn those rewards.", ""]
    return Section(lines, summary)


def _options(runs: list[dict]) -> tuple[int, int]:
    episodes = [e for run in runs for e in run["episodes"][0]]
    return sum(e["options_run"] for e in episodes), sum(e["option_successes"] for e in episodes)


def smdp_section() -> Section:
    lines = ["## Ablation: DSAA's SMDP choice against its lazy walk alone", "",
             "Online, DSAA picks the abstract action greedily from its SMDP values, or with probability epsilon "
             "from its lazy walk (stay, the least visited or a random neighbour). With epsilon 1 (`dsaa_walk_only`) "
             "every choice is the walk's. Run on the seeds where the main runs reached the reward: on the others "
             "the values stay 0 and the walk alone repeats the run. Until a seed's first reward the two arms are "
             "one run.", ""]
    summary = []
    for name in ("smdp_choice_arm2d_easy", "smdp_choice_arm2d_hard", "smdp_choice_arm10_easy"):
        experiment = experiments.get(name)
        runs = experiment_runs(name)
        groups = by_method(runs)
        lines += [f"### `{experiment.task}`" + (" (beta 2)" if "beta" in experiment.claim else ""), "",
                  _command(name), "", "| arm | rewarded episodes | mean return, IQM [95% CI] | options run | options "
                  "reaching their target | P(SMDP choice better) |", "|---|---|---|---|---|---|"]
        rows = leaderboard.table_rows(runs)
        chance = p_better(runs, "dsaa", "dsaa_walk_only")
        for arm in ("dsaa", "dsaa_walk_only"):
            rewarded, total = rewarded_episodes(groups[arm])
            run_count, reached = _options(groups[arm])
            lines.append(f"| {ARM_NAMES[arm]} | {rewarded} of {total} | {interval(row_of(rows, arm, 'mean_return'))} | "
                         f"{run_count:,} | {reached:,} ({reached / max(run_count, 1):.2f}) | "
                         f"{f'{chance:.2f}' if arm == 'dsaa' else '-'} |")
        a, b = row_of(rows, "dsaa", "mean_return"), row_of(rows, "dsaa_walk_only", "mean_return")
        verdict = "**no measurable difference**" if overlaps(a, b) else \
            ("the SMDP values **help**" if a["iqm"] > b["iqm"] else "the SMDP values **hurt**")
        lines += ["", f"Seeds {_seeds(experiment.seeds)}. Verdict: {verdict} (P(SMDP choice better) = {chance:.2f}).",
                  "", _provenance(name, runs), ""]
        summary.append((name, experiment.claim, f"rewarded episodes {rewarded_episodes(groups['dsaa'])[0]} with the "
                        f"values, {rewarded_episodes(groups['dsaa_walk_only'])[0]} with the walk alone", verdict))
    return Section(lines, summary)


PROBE_COLUMNS = (("init_feature_similarity", "fresh CNN: cell similarity"), ("probe_ari", "trained on rooms: ARI"),
                 ("centred_ari", "centred, trained on rooms: ARI"), ("rooms_loss", "DSAA loss, rooms"),
                 ("constant_loss", "DSAA loss, constant"))


def scalability_section() -> Section:
    experiment = experiments.get("scalability")
    lines = ["## Scalability (appendix A.5): pixels and the 10-joint arm", "", _command("scalability"), "",
             "DSAA's CNN encoder on pixels: the 19x19 grid images at a reduced budget (2k updates of 256) and the "
             "paper's (5k of 1024), with beta 2 and the paper's 10; the point mass's and Arm2D's 64x64 renders at "
             "the reduced budget (50k steps) and the paper's; the same reduced runs with the data's mean image "
             "subtracted (`--centre-pixels`, this project's option); and the 10-joint arm's N=8 abstraction.", ""]
    summary = []
    rows_all = _sweep_block("scalability", lines, "pixels_grid_paper", "the grid's pixels at the paper's budget")
    lines += ["The pixel probe (`python -m eval.probe_pixels`): can the CNN see the rooms when trained on them, "
              "with and without the mean image subtracted, and which abstraction does DSAA's loss prefer?", "",
              "| task | seeds | " + " | ".join(title for _, title in PROBE_COLUMNS) + " |",
              "|---|---|" + "---|" * len(PROBE_COLUMNS)]
    probes = {}
    for task in ("fourrooms_grid", "fourrooms"):
        rows = table("scalability", f"probe_pixels/{task}")
        probes[task] = rows
        means = [np.mean([float(r[field]) for r in rows]) for field, _ in PROBE_COLUMNS]
        lines.append(f"| {task} | {len(rows)} | " + " | ".join(f"{m:.2f}" for m in means) + " |")
    blind = sum(float(r["probe_ari"]) < 0.5 for r in probes["fourrooms"])
    collapsed = [c for c in rows_all if _collapsed(rows_all, c)]
    lines += ["", f"On the renders the fresh CNN sees every cell alike, and trained on the room labels it cannot tell "
              f"the point mass's rooms apart on {blind} of {len(probes['fourrooms'])} seeds; centred, it can. Where "
              "the constant's loss is below the rooms', DSAA's loss prefers the collapse whatever the encoder.", "",
              _provenance("scalability"), ""]
    grid = rows_all["pixels_grid_n4_paper"]
    summary.append(("scalability", experiment.claim, f"grid pixels, paper budget, N=4: rooms on "
                    f"{grid['rooms_recovered']}/{grid['n_seeds']} seeds; most seeds collapse in " +
                    (", ".join(collapsed) or "none"),
                    "grid **partial**; 64x64 renders **not reproduced**" if any("fourrooms_n4" in c or "arm2d" in c
                                                                                for c in collapsed) else "reproduced"))
    return Section(lines, summary)


AUTHORS_THRESHOLDS = {"dsaa": 0.7, "soft_q_authors": 0.75}  # their DSAA's success_threshold; baseline.py's 0.75
AUTHORS_CAP = 999  # their soft Q ran at most 1,000 epochs and skipped the first


def authors_runs() -> dict[tuple[str, str], list[list[bool]]]:
    """(method, task) -> each seed's per-episode successes, as the authors' loops saw them, less the first
    entry of DSAA's lists, which is no episode (the archive's note says why)."""
    _, records = _records("authors_figure7e")
    runs = {}
    for record in records:
        method, task = record["name"].split("/")
        runs[(method, task)] = [row[1:] if method == "dsaa" else row for row in record["rows"]]
    return runs


OUR_STYLES = {"dsaa": "tab:green", "soft_q_authors": "tab:red", "random": "tab:gray"}


def _authors_figure(runs, path: Path, ours=None) -> None:
    """The authors' padded and unpadded curves per task; `ours`: {(method, task): (successes per seed,
    stopped per seed)} of this project's runs under their protocol, drawn on the same axes (dashed)."""
    from agents.common.plots import headless_pyplot
    from eval.metrics import success_curves

    plt = headless_pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(9, 3.4), sharey=True)
    length = 1000
    for (method, task), (seeds, stopped) in sorted((ours or {}).items()):
        ax = axes[0 if task == "easy" else 1]
        padded, _, _ = success_curves(seeds, length, stopped)
        ax.plot(np.arange(1, length + 1), padded, color=OUR_STYLES.get(method, "k"), ls="--", lw=1.2,
                label=f"{ARM_NAMES[method]}, this project, padded ({len(seeds)} seeds)")
    for ax, task in zip(axes, ("easy", "hard")):
        for (method, style) in (("dsaa", "tab:blue"), ("soft_q_authors", "tab:orange")):
            seeds = runs[(method, task)]
            stopped = [len(s) < AUTHORS_CAP for s in seeds]
            padded, unpadded, running = success_curves(seeds, length, stopped)
            x = np.arange(1, length + 1)
            name = "DSAA" if method == "dsaa" else "soft Q"
            ax.plot(x, padded, color=style, label=f"{name}, padded (a stopped seed counts 1)")
            shown = np.where(running >= 3, unpadded, np.nan)  # fewer seeds than 3 still running: too few to rate
            ax.plot(x, shown, color=style, ls=":", lw=0.8, alpha=0.7, label=f"{name}, the 3+ seeds still running")
        ax.set_xscale("log")
        ax.set_title(f"{task} (their line y < {13 if task == 'easy' else 11})", fontsize=9)
        ax.set_xlabel("episode")
    axes[0].set_ylabel("success rate over 9 seeds (theirs)")
    axes[1].legend(fontsize=6)
    ours_easy = [line for line in axes[0].get_lines() if line.get_linestyle() == "--"]
    if ours_easy:  # this project's runs (dashed) get a legend of their own on the left panel
        axes[0].legend(handles=ours_easy, fontsize=6, loc="upper left")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def figure7e_section() -> Section:
    from eval.metrics import episodes_to_threshold

    runs = authors_runs()
    lines = ["## Figure 7e as the authors ran it: their saved runs", "",
             "The authors' code ran Arm2D otherwise than this project's protocol (the Arm2D section above): their "
             "lines are y < 13 (easy) and 11 (hard), an episode succeeds when it earns any reward, DSAA learns from "
             "the reward in every iteration, their soft Q makes one update per 5000-step episode, and each run stops "
             "once its last 10 episodes succeed more often than a threshold (DSAA 0.7, soft Q 0.75; soft Q at "
             f"most {AUTHORS_CAP} episodes). Their saved successes (seeds 1-9, "
             "[`docs/archives/authors_figure7e.jsonl.gz`](archives/authors_figure7e.jsonl.gz)) give the episodes "
             "each run took to its threshold; `eval.metrics.episodes_to_threshold` finds every run's stop at the "
             "length the authors saved, which checks the rule. This project's runs under that protocol are the "
             "next section's, drawn dashed in the figure below.", "",
             "| method | task | seeds stopped at the threshold | episodes to the threshold, per seed | median |",
             "|---|---|---|---|---|"]
    medians = {}
    for method in ("dsaa", "soft_q_authors"):
        for task in ("easy", "hard"):
            seeds = runs[(method, task)]
            threshold = AUTHORS_THRESHOLDS[method]
            stops = [episodes_to_threshold(s, 10, threshold) for s in seeds]
            reached = [count for count, ok in stops if ok]
            cells = ", ".join(str(count) if ok else f">{len(s)}" for (count, ok), s in zip(stops, seeds))
            medians[(method, task)] = float(np.median([count for count, _ in stops]))
            name = "DSAA" if method == "dsaa" else "soft Q (theirs)"
            lines.append(f"| {name} | {task} | {len(reached)} of {len(seeds)} | {cells} | "
                         f"{medians[(method, task)]:.0f} |")
    path = FIGURES / "authors_figure7e.png"
    ours = {}
    for task in ("easy", "hard"):
        if archived(f"figure7e_{task}"):
            for method, group in by_method(experiment_runs(f"figure7e_{task}")).items():
                group = sorted(group, key=lambda r: r["seed"])
                ours[(method, task)] = ([r["metrics"]["success"] for r in group],
                                        [bool(r["metrics"]["stopped"]) for r in group])
    _authors_figure(runs, path, ours)
    faster = all(medians[("dsaa", t)] < medians[("soft_q_authors", t)] for t in ("easy", "hard"))
    lines += ["", "![the authors' Figure 7e data, padded and unpadded](img/results/authors_figure7e.png)", "",
              "The padded curve is the figure's: per episode index, the success rate over the 9 seeds, a seed that "
              "stopped at its threshold counted as a success from then on (a seed at the cap as a failure). The "
              "dotted curve is the rate over the seeds still running, which the padding hides. Verdict on their "
              "own data: DSAA " + ("needs fewer" if faster else "does not need fewer") + " episodes than their "
              "soft Q on both tasks (medians above), with 9 seeds and no interval in the paper.", ""]
    summary = [("authors_figure7e", experiments.get("authors_figure7e").claim,
                "their saved runs: median episodes to the threshold " + ", ".join(
                    f"{'DSAA' if m == 'dsaa' else 'soft Q'} {t} {v:.0f}" for (m, t), v in medians.items()),
                "their data supports it" if faster else "their data does not support it")]
    return Section(lines, summary)


def _episodes_cell(run: dict) -> str:
    metrics = run["metrics"]
    return str(metrics["episodes_to_threshold"]) if metrics["threshold_met"] else f">{len(metrics['success'])}"


def _figure7e_table(runs: list[dict]) -> tuple[list[str], dict]:
    """Per method: seeds at the threshold, episodes to it per seed (censored), median and IQM [95% CI], and
    P(DSAA needs fewer episodes), from the leaderboard's rows."""
    rows = {r["method"]: r for r in leaderboard.table_rows(runs) if r["metric"] == "episodes_to_threshold"}
    better = {r["baseline"]: r["p_dsaa_better"] for r in leaderboard.improvements(runs, "dsaa")}
    lines = ["| method | seeds | at the threshold | episodes to the threshold, per seed | median | IQM [95% CI] | "
             "P(DSAA needs fewer) |", "|---|---|---|---|---|---|---|"]
    stats = {}
    for method, group in sorted(by_method(runs).items(), key=lambda item: leaderboard._method_rank(item[0])):
        group = sorted(group, key=lambda r: r["seed"])
        met = threshold_met(group)
        median = float(np.median([r["metrics"]["episodes_to_threshold"] for r in group]))
        stats[method] = {"met": met, "n": len(group), "median": median, "row": rows[method],
                         "p_dsaa_better": better.get(method),
                         "met_at": [r["metrics"]["episodes_to_threshold"] for r in group
                                    if r["metrics"]["threshold_met"]]}
        chance = "-" if method == "dsaa" or method not in better else f"{better[method]:.2f}"
        lines.append(f"| {ARM_NAMES[method]} | {_span([r['seed'] for r in group])} | {met} of {len(group)} | "
                     f"{', '.join(map(_episodes_cell, group))} | {median:.0f} | {interval(rows[method])} | {chance} |")
    return lines, stats


def _dsaa_at_threshold(stats: dict, subject: str = "DSAA ") -> str:
    """DSAA's count at the threshold; `subject` starts the phrase (empty where a table column names DSAA)."""
    if "dsaa" not in stats:
        return f"{subject}not run yet"
    dsaa = stats["dsaa"]
    return (f"{subject}at the threshold on {dsaa['met']} of {dsaa['n']} seeds, median {dsaa['median']:.0f} "
            "episodes")


MIN_SEEDS_FOR_CI = 3  # fewer seeds than this on either side: no interval comparison


def _figure7e_verdict(stats: dict, authors: list[int], declared: int = 10) -> str:
    """The issue's target, as a rule: DSAA at the threshold on at least 9 of 10 seeds, its median within the
    authors' range of episodes, and their soft Q needing more episodes than DSAA with the CIs apart. With
    fewer seeds run than declared: open; DSAA's part alone: partly reproduced."""
    if "dsaa" not in stats:
        return f"**open** (0 of {declared} seeds run): DSAA not run yet"
    dsaa = stats["dsaa"]
    low, high = min(authors), max(authors)
    below, above = (sum(e < low for e in dsaa["met_at"]), sum(e > high for e in dsaa["met_at"]))
    inside = len(dsaa["met_at"]) - below - above
    parts = [f"DSAA reached the threshold on {dsaa['met']} of {dsaa['n']} seeds (target 9 of 10)",
             f"its median {dsaa['median']:.0f} episodes is " + ("within" if low <= dsaa["median"] <= high else
                                                                 "outside") +
             f" the authors' {low}-{high} (of the {dsaa['met']} seeds that met it, {inside} inside that range, "
             f"{below} below, {above} above)"]
    slower = False
    if "soft_q_authors" in stats and min(stats["soft_q_authors"]["n"], dsaa["n"]) < MIN_SEEDS_FOR_CI:
        parts.append(f"soft Q (the authors' schedule) on {stats['soft_q_authors']['n']} seed(s): too few to "
                     "compare by intervals")
    elif "soft_q_authors" in stats:
        slower = stats["soft_q_authors"]["row"]["ci_low"] > dsaa["row"]["ci_high"]
        parts.append("soft Q (the authors' schedule) needs more episodes, CIs apart" if slower else
                     "soft Q (the authors' schedule) is not shown to need more episodes: the CIs overlap")
    dsaa_part = dsaa["met"] * 10 >= 9 * dsaa["n"] and low <= dsaa["median"] <= high
    missed = dsaa["n"] - dsaa["met"]
    if dsaa["n"] < declared and (declared - missed) * 10 < 9 * declared:  # the seeds left cannot reach 9 of 10
        return (f"**not reproduced** ({dsaa['n']} of {declared} seeds run, {missed} missed the threshold, so at most "
                f"{declared - missed} of {declared} can meet it): " + "; ".join(parts))
    if dsaa["n"] < declared:
        return f"**open** ({dsaa['n']} of {declared} seeds run): " + "; ".join(parts)
    if dsaa_part and not slower:
        return "**partly reproduced** (DSAA's part of the target, not soft Q's): " + "; ".join(parts)
    return ("**reproduced**: " if dsaa_part else "**not reproduced**: ") + "; ".join(parts)


def _authors_under_cap(name: str) -> str:
    """How many of the authors' own DSAA runs on this experiment's line met their rule within its cap."""
    experiment = experiments.get(name)
    cap = budget(experiment.task, experiment.preset, experiment.protocol).n_episodes
    theirs = authors_dsaa_counts(name.split("_")[1])
    within = sum(count <= cap for count in theirs)
    return (f"Within this cap of {cap} episodes the authors' own DSAA met the rule on {within} of their "
            f"{len(theirs)} seeds" + (f" (their longest took {max(theirs)}: their runs went on past it)."
                                  if max(theirs) > cap else "."))


def authors_dsaa_counts(task: str) -> list[int]:
    """The episodes the authors' DSAA seeds took to their threshold on `task` ("easy" or "hard")."""
    return [c for c, ok in (episodes_from(s) for s in authors_runs()[("dsaa", task)]) if ok]


@functools.lru_cache(maxsize=None)
def figure7e_result(name: str) -> tuple[list[str], dict, str]:
    """An archived Figure 7e experiment's table, stats and verdict, computed once per render (the report's
    section and the README's table both show them)."""
    experiment = experiments.get(name)
    table, stats = _figure7e_table(experiment_runs(name))
    return table, stats, _figure7e_verdict(stats, authors_dsaa_counts(name.split("_")[1]), len(experiment.seeds))


def _success_table(runs: list[dict]) -> list[str]:
    rows = {(r["method"], r["metric"]): r for r in leaderboard.table_rows(runs)}
    lines = ["| method | seeds | seeds rewarded | final success rate (last 10 episodes), IQM [95% CI] | episodes to "
             "the threshold, IQM [95% CI] | threshold met |", "|---|---|---|---|---|---|"]
    for method, group in sorted(by_method(runs).items(), key=lambda item: leaderboard._method_rank(item[0])):
        met = threshold_met(group)
        lines.append(f"| {ARM_NAMES[method]} | {_span([r['seed'] for r in group])} | "
                     f"{len(seeds_rewarded(group))} of {len(group)} | "
                     f"{interval(rows[(method, 'final_success_rate')])} | "
                     f"{interval(rows[(method, 'episodes_to_threshold')])} | {met} of {len(group)} |")
    return lines


def _rewarded_online(group: list[dict] | None) -> str:
    """A fair-protocol arm in a phrase: its episodes with reward, and its seeds at the authors' threshold."""
    if not group:
        return "not run yet"
    rewarded, episodes = rewarded_episodes(group)
    met = threshold_met(group)
    return f"{rewarded} of {episodes} episodes rewarded, the threshold met on {met} of {len(group)} seeds"


#: variants of a method, each compared with it on the seeds both ran (same seed and CPU kind: the same first
#: iteration and first retraining, so the two differ only from where the variant's change acts)
PAIRED_VARIANTS = {"dsaa_keep_abstraction": ("dsaa", "its abstraction trained on through the iterations, as "
                                                     "the authors' loop does, rather than anew at each"),
                   "dsaa_options_gamma_0.99": ("dsaa", "its options discounting by 0.99, soft Q's discount, rather "
                                                       "than the authors' 0.95"),
                   "dsaa_first_reward_credit": ("dsaa", "its planner heading for the abstract action that earned "
                                                        "an episode's first reward, rather than for the one that "
                                                        "collected the most"),
                   "dsaa_task_reward_x1": ("dsaa", "its options seeing the task reward x 1 per rewarded step, "
                                                   "the paper's text, rather than the authors' x 400"),
                   "dsaa_first_abstraction": ("dsaa", "its abstraction trained once, on the uniform random "
                                                      "iteration, and never retrained, where the graph and the "
                                                      "options are"),
                   "dsaa_huber_options": ("dsaa", "its options learning by the authors' Huber loss rather than "
                                                  "the squared TD error")}


def _paired_runs(runs: list[dict], variant: str, base: str) -> list[tuple[dict, dict]]:
    """(the variant's run, the base's run) on every seed both ran, by seed."""
    groups = by_method(runs)
    theirs = {r["seed"]: r for r in groups.get(base, [])}
    return [(r, theirs[r["seed"]]) for r in groups.get(variant, []) if r["seed"] in theirs]


def paired_rewarded(runs: list[dict], variant: str, base: str) -> list[tuple[int, int, int, int]]:
    """(seed, the variant's episodes rewarded, the base's, episodes) on every seed both ran."""
    pairs = []
    for mine, theirs in _paired_runs(runs, variant, base):
        (earned, episodes), (base_earned, _) = rewarded_episodes([mine]), rewarded_episodes([theirs])
        pairs.append((mine["seed"], earned, base_earned, episodes))
    return pairs


def _paired_sentences(runs: list[dict]) -> list[str]:
    """Per variant with runs: its episodes rewarded per seed against its base method's on the same seeds."""
    sentences = []
    for variant, (base, what) in PAIRED_VARIANTS.items():
        pairs = paired_rewarded(runs, variant, base)
        if pairs:
            sentences.append(
                f"{ARM_NAMES[variant]} ({what}), on the seeds both ran ({_span([p[0] for p in pairs])}): "
                f"{sum(p[1] for p in pairs)} of {sum(p[3] for p in pairs)} episodes rewarded against "
                f"{ARM_NAMES[base]}'s {sum(p[2] for p in pairs)} (per seed: " +
                ", ".join(f"{p[1]} vs {p[2]}" for p in pairs) + ").")
    return sentences


def _rewarded_of_run(run: dict) -> str:
    """One run's episodes with reward of its episodes run, e.g. "31 of 200" (a run that met the rule stops)."""
    rewarded, episodes = rewarded_episodes([run])
    return f"{rewarded} of {episodes}"


def _paired_threshold_sentences(runs: list[dict]) -> list[str]:
    """Per variant with runs: its episodes to the threshold per seed against its base method's."""
    sentences = []
    for variant, (base, what) in PAIRED_VARIANTS.items():
        pairs = _paired_runs(runs, variant, base)
        if pairs:
            mine, theirs = zip(*pairs)
            sentences.append(
                f"{ARM_NAMES[variant]} ({what}), on the seeds both ran ({_span([r['seed'] for r in mine])}): at the "
                f"threshold on {threshold_met(mine)} of {len(pairs)} against {ARM_NAMES[base]}'s "
                f"{threshold_met(theirs)}; episodes to it per seed (variant vs base): " +
                ", ".join(f"{_episodes_cell(a)} vs {_episodes_cell(b)}" for a, b in pairs) +
                "; episodes rewarded per seed, of those run (variant vs base): " +
                ", ".join(f"{_rewarded_of_run(a)} vs {_rewarded_of_run(b)}" for a, b in pairs) + ".")
    return sentences


STALLED_REACH = 0.1  # an episode stalls where it earns nothing and at most this share of its options reach their target


def stalled_episodes(run: dict) -> tuple[int, int]:
    """(episodes that stalled, episodes that ran options) of one run: those after the first iteration's uniform
    actions (an episode with abstract actions but no option run has nothing to stall on)."""
    ran = [e for e in run["episodes"][0] if e.get("options_run", 0) > 0]
    stalled = [e for e in ran if e["episode_return"] <= 0 and e["option_successes"] <= STALLED_REACH * e["options_run"]]
    return len(stalled), len(ran)


def _stalled_sentences(runs: list[dict], method: str = "dsaa") -> list[str]:
    """Where the method's episodes go, in one sentence: how many stalled, on its seeds that missed the threshold
    and on those that met it (none for a method that ran no options, or no run)."""
    group = by_method(runs).get(method, [])
    counts = {run["seed"]: stalled_episodes(run) for run in group}
    if not group or not sum(ran for _, ran in counts.values()):
        return []
    parts = []
    for label, met in (("missed", False), ("met", True)):
        seeds = [r["seed"] for r in group if bool(r["metrics"]["threshold_met"]) == met]
        if seeds:
            stalled, ran = (sum(counts[s][i] for s in seeds) for i in (0, 1))
            parts.append(f"{stalled} of {ran} on the seeds that {label} the threshold ({_span(seeds)})")
    return [f"Episodes of {ARM_NAMES[method]} that stalled (no reward, at most {STALLED_REACH:.0%} of their options "
            f"reaching their target), of those that ran options: " + "; ".join(parts) + "."]


def retraining_states(runs: list[dict], method: str) -> list[list[int]]:
    """Per retraining of an online DSAA arm (iteration 1 on uniform actions' data, then on its own), the
    abstract states its abstraction used on the data it was trained on, one entry per seed that got there."""
    per_iteration: dict[int, list[int]] = defaultdict(list)
    for run in by_method(runs).get(method, []):
        for entry in run["provenance"].get("pretrain", {}).get("online_iterations", []):
            per_iteration[entry["iteration"]].append(entry["states_used"])
    return [per_iteration[i] for i in sorted(per_iteration)]


def _spread(values) -> str:
    """Median [min, max] of a few per-seed counts, as the per-iteration tables show them."""
    return f"{np.median(values):g} [{min(values)}, {max(values)}]"


def _method_header(columns: list[str]) -> list[str]:
    """The header rows of a table with a row per method and these columns."""
    return ["| method | " + " | ".join(columns) + " |", "|---|" + "---|" * len(columns)]


def _retraining_table(runs: list[dict]) -> list[str]:
    """DSAA's abstraction after each retraining: the states it used (of N), over the seeds of each arm."""
    groups = by_method(runs)
    states = {m: retraining_states(runs, m) for m in groups}
    arms = [m for m in groups if states[m]]
    if not arms:
        return []
    n_states = groups[arms[0]][0]["config"]["abstraction"]["n_states"]
    columns = max(len(states[m]) for m in arms)
    lines = [f"Abstract states used (of {n_states}) by the abstraction of each retraining, on the 100k transitions it "
             "was trained on: median [min, max] over seeds, and the seeds at 1 state (collapsed). Retraining 1 "
             "learns from the first iteration's uniform random actions, every later one from the agent's own "
             "behaviour.", "", *_method_header([str(i + 1) for i in range(columns)])]
    for method in arms:
        cells = [f"{_spread(v)}, {sum(x == 1 for x in v)} of {len(v)}" for v in states[method]]
        lines.append(f"| {ARM_NAMES[method]} | " + " | ".join(cells) + " |")
    return lines


def iteration_episodes(runs: list[dict]) -> int:
    """Episodes per online DSAA iteration in these runs (its `walk.iteration_steps` over the episode length)."""
    for run in runs:
        steps = run["config"].get("walk", {}).get("iteration_steps")
        if steps:
            return int(steps * len(run["metrics"]["return"]) // run["metrics"]["online_steps"])
    raise ValueError("no online DSAA run among these runs: no iteration length to block the episodes by")


def block_rewarded(runs: list[dict], method: str, block: int) -> list[list[int]]:
    """Per seed of `method`, its episodes that earned reward in each consecutive block of `block` episodes."""
    return [[int(flags[i:i + block].sum()) for i in range(0, flags.size, block)]
            for flags in map(rewarded, by_method(runs).get(method, []))]


def after_good_block(blocks: list[list[int]], block: int) -> list[int]:
    """The episodes rewarded in the block after every block where at least half the episodes earned reward."""
    return [seed[i + 1] for seed in blocks for i in range(len(seed) - 1) if 2 * seed[i] >= block]


def _iteration_table(runs: list[dict]) -> list[str]:
    """Episodes rewarded per DSAA iteration (the same blocks of episodes for every method), and what follows a
    block in which at least half of them earned reward."""
    if not any(r["method"].startswith("dsaa") for r in runs):
        return []
    block = iteration_episodes(runs)
    groups = by_method(runs)
    arms = sorted(groups, key=leaderboard._method_rank)
    blocks = {m: block_rewarded(runs, m, block) for m in arms}
    columns = max(len(seed) for m in arms for seed in blocks[m])
    lines = [f"Episodes that earned reward in each block of {block} (one DSAA iteration, between two of its "
             "retrainings; the same blocks for every method): median [min, max] over seeds.", "",
             *_method_header([f"{i * block + 1}-{(i + 1) * block}" for i in range(columns)])]
    for method in arms:
        lines.append(f"| {ARM_NAMES[method]} | " + " | ".join(_spread(v) for v in zip(*blocks[method])) + " |")
    after = {m: after_good_block(blocks[m], block) for m in arms}
    told = [f"{ARM_NAMES[m]} a median {np.median(v):g} ({len(v)} such blocks)" for m, v in after.items() if v]
    if told:
        lines += ["", f"In the block after one where at least {(block + 1) // 2} of {block} episodes earned reward: "
                  + "; ".join(told) + "."]
    return lines


def _comparable(runs: list[dict]) -> bool:
    """Whether DSAA and soft Q each have MIN_SEEDS_FOR_CI seeds: the fair protocol compares them from there."""
    groups = by_method(runs)
    return min(len(groups.get(m, [])) for m in ("dsaa", "soft_q")) >= MIN_SEEDS_FOR_CI


def _fair_verdict(runs: list[dict], declared: int) -> str:
    """The fair protocol's verdict on DSAA against this project's soft Q (mean return, intervals): open while
    either has fewer seeds than declared, and then only "so far" from MIN_SEEDS_FOR_CI seeds on each side."""
    groups = by_method(runs)
    counts = {m: len(groups.get(m, [])) for m in ("dsaa", "soft_q")}
    # the compared methods' seeds, named where they differ (random's, run first and cheapest, are not counted)
    run = (f"{counts['dsaa']} of {declared} seeds run" if counts["dsaa"] == counts["soft_q"] else
           f"DSAA {counts['dsaa']}, soft Q {counts['soft_q']} of {declared} seeds run")
    missing = [ARM_NAMES[m] for m in ("dsaa", "soft_q") if not counts[m]]
    if missing:
        seeds = f"0 of {declared} seeds of DSAA and soft Q run" if len(missing) == 2 else run
        return f"**open** ({seeds}): {' and '.join(missing)} not run yet"
    if min(counts.values()) >= declared:
        return _arm_verdict(runs, "dsaa", "soft_q")
    if not _comparable(runs):
        return f"**open** ({run}): too few seeds to compare by intervals"
    return f"**open** ({run}): so far " + _arm_verdict(runs, "dsaa", "soft_q").replace("**", "")


@functools.lru_cache(maxsize=None)
def fair_result(name: str) -> tuple[list[dict], str, float | None]:
    """An archived fair-protocol experiment's runs, verdict and P(DSAA's mean return beats soft Q's), computed
    once per render (the report's section and the README's table both show them). P is None while either
    method has fewer than MIN_SEEDS_FOR_CI seeds, the verdict's own rule for comparing at all."""
    runs = experiment_runs(name)
    return (runs, _fair_verdict(runs, len(experiments.get(name).seeds)),
            p_better(runs, "dsaa", "soft_q") if _comparable(runs) else None)


def _one_action_block(summary: list) -> list[str]:
    """What one action, held with the authors' 30% forced random actions, reaches on their lines: the part
    of soft Q's success there that needs no learning beyond preferring that action."""
    name = "arms_one_action"
    lines = ["### One action, held, on the authors' lines", "", _command(name), "",
             "The authors' soft Q forces a uniform action 30% of the time, so a network that prefers one action "
             "everywhere acts as \"that action with probability 0.7, else uniform\". `eval.probe_one_action` runs "
             "that policy for every action, and uniform actions, for 20 episodes of 5000 steps per task "
             "(seeded), and counts the episodes that earn any reward.", ""]
    if not archived(name):
        return _not_run_yet(name, lines, summary)
    rows = table(name, "one_action")
    lines += ["| task | policy | episodes with reward | median step of the first reward |", "|---|---|---|---|"]
    lines += [f"| `{r['task']}` | {r['policy']} | {r['successes']} of {r['episodes']} | "
              f"{r['median_first_reward_step'] or '-'} |" for r in rows]
    parts = []
    for task in dict.fromkeys(r["task"] for r in rows):
        mine = [r for r in rows if r["task"] == task]
        uniform = next(r for r in mine if r["policy"] == "uniform")
        best = max((r for r in mine if r["policy"] != "uniform"), key=lambda r: r["successes"])
        parts.append(f"on `{task}` the best held action ({best['policy']}) earns the reward in "
                     f"{best['successes']} of {best['episodes']} episodes, uniform actions in "
                     f"{uniform['successes']} of {uniform['episodes']}")
    here = "; ".join(parts)
    enough = [r for r in rows if r["policy"] != "uniform" and r["successes"] > AUTHORS_STOP * r["episodes"]]
    verdict = ("a held action alone succeeds more often than the stopping rule asks (0.7) on " +
               ", ".join(sorted({f"`{r['task']}`" for r in enough})) if enough else
               "no held action succeeds as often as the stopping rule asks (above 0.7): a run that meets it has "
               "learned more than a preference for one action")
    lines += ["", f"So {here}; {verdict}.", "", _provenance(name), ""]
    summary.append((name, experiments.get(name).claim, here, "a measurement"))
    return lines


def longest_streak(successes) -> tuple[int, int] | None:
    """(first, last) episode index of the longest run of successive successes (the earliest of equals)."""
    best, start = None, None
    for index, ok in enumerate([*successes, False]):
        if ok and start is None:
            start = index
        elif not ok and start is not None:
            if best is None or index - start > best[1] - best[0] + 1:
                best = (start, index - 1)
            start = None
    return best


SOFT_Q_LOSS_PANELS = (("episode_return", None, "return"), ("start_value", "mean_value", "soft value V"),
                      ("start_entropy", "mean_entropy", "policy entropy, nats"),
                      ("replay_rewarded", None, "rewarded share of the replay"))


def _soft_q_loss_figure(rows: list[dict], bound: float, label: str, path: Path) -> None:
    """Per seed (columns), per episode: the return, V and the entropy at s0 (solid) and over the episode
    (dashed) with V's bound (dotted), the replay's rewarded share; the longest rewarded streak shaded."""
    from agents.common.plots import headless_pyplot

    plt = headless_pyplot()
    seeds = sorted({r["seed"] for r in rows})
    fig, axes = plt.subplots(len(SOFT_Q_LOSS_PANELS), len(seeds), figsize=(4.2 * len(seeds), 7.5), sharex=True,
                             squeeze=False)
    for column, seed in enumerate(seeds):
        mine = [r for r in rows if r["seed"] == seed]
        x = np.array([r["episode"] + 1 for r in mine])
        streak = longest_streak([r["success"] for r in mine])
        for row, (key, mean_key, label) in enumerate(SOFT_Q_LOSS_PANELS):
            ax = axes[row][column]
            if streak:
                ax.axvspan(streak[0] + 0.5, streak[1] + 1.5, color="tab:green", alpha=0.12, lw=0)
            ax.plot(x, [r[key] for r in mine], marker=".", ms=3, lw=1, color="tab:blue",
                    label="at the episode's first observation" if mean_key else None)
            if mean_key:
                ax.plot(x, [r[mean_key] for r in mine], ls="--", lw=1, color="tab:orange",
                        label="mean over the episode")
            if key == "start_value":
                ax.axhline(bound, ls=":", lw=1, color="k", label="the largest value any policy can have")
            if column == 0:
                ax.set_ylabel(label, fontsize=8)
            ax.tick_params(labelsize=7)
        axes[0][column].set_title(f"soft Q ({label}), seed {seed} (shaded: longest rewarded streak)", fontsize=8)
        axes[-1][column].set_xlabel("episode")
    axes[1][0].legend(fontsize=6)
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)


def soft_q_loss_phases(rows: list[dict]) -> list[dict]:
    """Per seed: the probe's numbers before the first reward (means), at the first and last episode of the
    longest rewarded streak, at the episode after it, and over the episodes after it (means)."""
    keys = ("episode_return", "start_value", "start_entropy", "mean_entropy", "td_loss", "replay_rewarded")
    phases = []
    for seed in sorted({r["seed"] for r in rows}):
        mine = [r for r in rows if r["seed"] == seed]
        streak = longest_streak([r["success"] for r in mine])
        if streak is None:
            continue
        first = next(i for i, r in enumerate(mine) if r["success"])
        parts = [("before the first reward", mine[:first]), ("first episode of the longest streak",
                 [mine[streak[0]]]), ("last episode of the streak", [mine[streak[1]]]),
                 ("the episode after it", mine[streak[1] + 1:streak[1] + 2]),
                 ("every episode after it", mine[streak[1] + 1:])]
        for phase, group in parts:
            if not group:
                continue
            values = {k: float(np.mean([r[k] for r in group if r[k] is not None] or [np.nan])) for k in keys}
            episodes = (f"{group[0]['episode'] + 1}" if len(group) == 1 else
                        f"{group[0]['episode'] + 1}-{group[-1]['episode'] + 1}")
            rewarded = sum(r["success"] for r in group)
            phases.append({"seed": seed, "phase": phase, "episodes": episodes, "rewarded": rewarded,
                           "n": len(group), **values})
    return phases


SOFT_Q_FIRST = "gamma_0.999"  # the probe's variant that is soft Q as the fair runs first ran it (their arm)
DIVERGED = 2.0  # an episode's mean V above this many times the bound: values that diverged


def _matching_archived_returns(rows: list[dict], arm: str, experiment: str = "reward_arm2d_easy_code"
                               ) -> tuple[int, int]:
    """A probe's repeat of `arm` of `experiment` against its archived runs: of the rows (seed, episode,
    episode_return) whose seed and episode are archived, how many have the archived run's return, and how
    many there are."""
    archived_returns = {r["seed"]: [e["episode_return"] for e in r["episodes"][0]]
                        for r in experiment_runs(experiment) if r["method"] == arm}
    compared = [r for r in rows if r["seed"] in archived_returns and r["episode"] < len(archived_returns[r["seed"]])]
    return sum(r["episode_return"] == archived_returns[r["seed"]][r["episode"]] for r in compared), len(compared)


def soft_q_probe_tables() -> dict[str, list[dict]]:
    """The archived soft Q probe's rows, by variant name."""
    return {record["name"].removeprefix("soft_q_episodes_"): record["rows"]
            for record in _records("soft_q_reward_loss")[1] if record["kind"] == "table"}


def _gamma(overrides: str) -> float | None:
    """The discount a variant's overrides set (None: they leave it)."""
    found = [o.split("=", 1)[1] for o in overrides.split() if o.startswith("soft_q.learner.gamma=")]
    return float(found[-1]) if found else None


def soft_q_variant_rows(tables: dict[str, list[dict]]) -> list[dict]:
    """Per variant and seed of the probe: rewarded episodes, the longest streak, the last 10 episodes, their
    mean V against the bound of the variant's config, and the first episode whose V passed DIVERGED bounds."""
    from eval.presets import budget as budget_of
    from eval.probe_soft_q import TASK, value_bound
    from eval.runner import method_config

    out = []
    for variant in sorted(tables, key=lambda name: (name != SOFT_Q_FIRST, name)):
        rows = tables[variant]
        sets = rows[0]["overrides"].split()
        bound = value_bound(method_config("soft_q", TASK, budget_of(TASK, "paper", "fair"), sets))
        for seed in sorted({r["seed"] for r in rows}):
            mine = [r for r in rows if r["seed"] == seed]
            streak = longest_streak([r["success"] for r in mine])
            out.append({"variant": variant, "overrides": " ".join(sets), "seed": seed, "episodes": len(mine),
                        "rewarded": sum(r["success"] for r in mine),
                        "streak": None if streak is None else streak[1] - streak[0] + 1,
                        "last_10": sum(r["success"] for r in mine[-10:]),
                        "late_value": float(np.mean([r["mean_value"] for r in mine[-10:]])), "bound": bound,
                        "passed": next((r["episode"] + 1 for r in mine if r["mean_value"] > DIVERGED * bound),
                                       None)})
    return out


def _soft_q_loss_verdict(phases: list[dict], variants: list[dict]) -> tuple[str, str]:
    """What the probe found, and the verdict: whether soft Q as first run diverges and loses the reward, and
    which variant keeps its values bounded and the reward on every seed."""
    from agents.baselines.flat_soft_q import ARM_GAMMA

    def of(name: str) -> list[dict]:
        return [v for v in variants if v["variant"] == name]

    def described(name: str) -> str:
        mine = of(name)
        return (f"`{name}`: mean V over the last 10 of {mine[0]['episodes']} episodes " +
                ", ".join(f"{v['late_value'] / v['bound']:.2f}" for v in mine) + " times its bound, last 10 "
                "episodes rewarded " + ", ".join(str(v["last_10"]) for v in mine))

    names = [SOFT_Q_FIRST] + sorted({v["variant"] for v in variants} - {SOFT_Q_FIRST})
    after = [p for p in phases if p["phase"] == "the episode after it"]
    here = ("; ".join(described(name) for name in names) + " (seeds " +
            ", ".join(str(v["seed"]) for v in of(SOFT_Q_FIRST)) + "); when the first's longest streak ended, its "
            "replay held " + ", ".join(f"{p['replay_rewarded']:.0%}" for p in after) + " rewarded transitions")
    if not all(v["passed"] is not None and v["last_10"] < 10 for v in of(SOFT_Q_FIRST)):
        return here, "the probe does not show soft Q's values diverging on every seed as it loses the reward"
    verdict = (f"soft Q with gamma 0.999 **diverges**: on every seed its values pass {DIVERGED:g} times the largest "
               "any policy can have, and it loses the reward")
    if any(p["replay_rewarded"] >= 0.5 for p in after):
        verdict += " (on some seed with a replay still mostly rewarded: not the replay forgetting the reward)"
    keeping = [name for name in names[1:] if all(v["passed"] is None and v["last_10"] == 10 for v in of(name))]
    if not keeping:
        return here, verdict + "; no variant probed keeps its values bounded and the reward on every seed"
    default = [name for name in keeping if _gamma(of(name)[0]["overrides"]) == ARM_GAMMA]
    return here, (verdict + "; " + ", ".join(f"`{name}`" for name in keeping) + " keeps its values bounded and the "
                  "reward on every seed probed" + (f" (`{default[0]}` is the arms' soft Q since 0.2.3)" if default
                                                    else ""))


def _soft_q_loss_block(summary: list) -> list[str]:
    """Soft Q's fair-protocol runs repeated through a learner that writes down what it held (eval.probe_soft_q)."""
    name = "soft_q_reward_loss"
    experiment = experiments.get(name)
    lines = ["### Why soft Q loses the reward it found", "", _command(name), "",
             "Under the fair protocol soft Q holds the ball below the line for whole episodes, many in a row, and "
             "then earns nothing again. `eval.probe_soft_q` repeats the `soft_q` arm's runs above for their first "
             "episodes (its config and seeds) through a learner that also writes down, per episode, its soft "
             "value V(s0) and policy entropy at the first observation and over the episode, its TD loss, and the "
             "share of its replay's transitions that carry reward; it draws no random number and changes no float "
             "of the run. No policy's soft value can exceed (1 + alpha log 6) / (1 - gamma), the bound below: the "
             "reward is at most 1 a step and the entropy bonus at most alpha log 6. The same probe runs variants "
             "of the arm, one setting of the learner changed each.", ""]
    if not archived(name):
        return _not_run_yet(name, lines, summary)
    tables = soft_q_probe_tables()
    rows = tables[SOFT_Q_FIRST]
    same, _ = _matching_archived_returns(rows, "soft_q_gamma_0.999")
    lines += [f"`{SOFT_Q_FIRST}` is soft Q as the fair runs above first ran it (their arm `soft_q_gamma_0.999`); "
              f"the repeat is those runs: the returns of {same} of its {len(rows)} episodes equal the archive's.", "",
              "| seed | phase | episodes | rewarded | return | V(s0) | entropy at s0 | entropy, episode | TD loss | "
              "rewarded share of the replay |", "|---|---|---|---|---|---|---|---|---|---|"]
    phases = soft_q_loss_phases(rows)
    for p in phases:
        lines.append(f"| {p['seed']} | {p['phase']} | {p['episodes']} | {p['rewarded']} of {p['n']} | "
                     f"{p['episode_return']:.0f} | {p['start_value']:.1f} | {p['start_entropy']:.2f} | "
                     f"{p['mean_entropy']:.2f} | {p['td_loss']:.3g} | {p['replay_rewarded']:.2f} |")
    variants = soft_q_variant_rows(tables)
    path = FIGURES / f"{name}.png"
    _soft_q_loss_figure(rows, next(v["bound"] for v in variants if v["variant"] == SOFT_Q_FIRST), SOFT_Q_FIRST,
                        path)
    lines += ["", f"![{name}: per episode, soft Q's return, V, entropy and replay](img/results/{path.name})", "",
              "| variant | overrides | seed | rewarded episodes | longest streak | last 10 rewarded | mean V, last 10 "
              f"episodes | bound | V passed {DIVERGED:g} bounds at episode |", "|---|---|---|---|---|---|---|---|---|"]
    for v in variants:
        lines.append(f"| `{v['variant']}` | {v['overrides']} | {v['seed']} | {v['rewarded']} of {v['episodes']} | "
                     f"{v['streak'] or '-'} | {v['last_10']} | {v['late_value']:.0f} | {v['bound']:.0f} | "
                     f"{v['passed'] or 'never'} |")
    here, verdict = _soft_q_loss_verdict(phases, variants)
    lines += ["", f"So {here}. Verdict: {verdict}.", "", _provenance(name), ""]
    summary.append((name, experiment.claim, here, verdict))
    return lines


def _not_run_yet(name: str, lines: list[str], summary: list) -> list[str]:
    """A block whose experiment has no archive yet: `lines` and a line saying so; its summary row too."""
    summary.append((name, experiments.get(name).claim, "not run yet", "-"))
    return lines + ["Not run yet: no archive.", ""]


def _probe_conclusion(name: str, here: str, verdict: str, summary: list) -> list[str]:
    """A probe block's closing lines ("So HERE. Verdict: VERDICT." with the archive's note, then where its runs
    are), its summary row added."""
    note = _records(name)[0].get("note")
    summary.append((name, experiments.get(name).claim, here, verdict))
    return ["", f"So {here}. Verdict: {verdict}." + (f" Note: {note}" if note else ""), "", _provenance(name), ""]


OPTIONS_AS_RUN = "x400"  # the option probe's variant that is the dsaa arm as the fair runs ran it


def _probe_rows(name: str, as_run: str) -> dict[tuple[str, int], list[dict]]:
    """An archived probe's rows, by (variant, seed), in the order measured; the `as_run` variant first."""
    groups: dict[tuple[str, int], list[dict]] = defaultdict(list)
    for record in _records(name)[1]:
        if record["kind"] == "table":
            for row in record["rows"]:
                groups[(row["variant"], row["seed"])].append(row)
    return dict(sorted(groups.items(), key=lambda item: (item[0][0] != as_run, item[0])))


def option_reach_rows() -> dict[tuple[str, int], list[dict]]:
    """The archived option probe's rows, by (variant, seed), in the order measured."""
    return _probe_rows("option_reach", OPTIONS_AS_RUN)


def option_reach_summary(groups: dict[tuple[str, int], list[dict]]) -> list[dict]:
    """Per variant and seed: options reaching their target from the probe's starts after the first
    retraining and after the last episode probed, the fewest after any episode, the episodes rewarded, and
    whether the options lost half their reach within an iteration (after some episode fewer than half as
    many reached their target as after the retraining before it)."""
    out = []
    for (variant, seed), rows in groups.items():
        episodes = [r for r in rows if r["after"] == "episode"]
        degraded, retrained = False, None
        for row in rows:
            if row["after"] == "retraining":
                retrained = row["reached"]
            elif retrained is not None and row["reached"] < retrained / 2:
                degraded = True
        out.append({"variant": variant, "overrides": rows[0]["overrides"], "seed": seed,
                    "first": rows[0]["reached"], "last": rows[-1]["reached"],
                    "fewest": min((r["reached"] for r in episodes), default=None), "starts": rows[0]["starts"],
                    "mean": float(np.mean([r["reached"] for r in episodes])) if episodes else None,
                    # any reward: the archived rows' "success" is info["success"] at the last step (fixed since)
                    "episodes": len(episodes), "rewarded": sum(r["episode_return"] > 0 for r in episodes),
                    "last_episode": rows[-1]["episode"] + 1,  # counted from 1, as the report counts episodes
                    "degraded": degraded})
    return out


def _option_reach_verdict(summary: list[dict]) -> str:
    """Whether the options lose half their reach in the probed episodes, by variant: the arm as run against
    the others."""
    as_run = [s for s in summary if s["variant"] == OPTIONS_AS_RUN]
    others = [s for s in summary if s["variant"] != OPTIONS_AS_RUN]
    if not any(s["degraded"] for s in summary):
        return ("no measurable difference: no variant's options lose half their reach from the starts within an "
                "iteration")
    if as_run and all(s["degraded"] for s in as_run) and not any(s["degraded"] for s in others):
        return (f"with the authors' task reward x 400 (`{OPTIONS_AS_RUN}`) the options' online learning **undoes "
                "them** on every seed probed (after some episode fewer than half as many reach their target as "
                "after the retraining before it), with " + ", ".join(sorted({f"`{s['variant']}`" for s in others}))
                + " on none")
    return "mixed: the options lose half their reach within an iteration on " + ", ".join(
        f"`{s['variant']}` seed {s['seed']}" for s in summary if s["degraded"])


def _option_reward_contrast(summary: list[dict]) -> list[str]:
    """For each variant beside the arm as run, on the seeds both ran: whether its options reach their target
    more often on every seed and yet earn reward in fewer episodes (or the other way round)."""
    as_run = {s["seed"]: s for s in summary if s["variant"] == OPTIONS_AS_RUN}
    out = []
    for variant in dict.fromkeys(s["variant"] for s in summary if s["variant"] != OPTIONS_AS_RUN):
        pairs = [(s, as_run[s["seed"]]) for s in summary if s["variant"] == variant and s["seed"] in as_run]
        if not pairs:
            continue
        if all(v["mean"] > b["mean"] and v["rewarded"] < b["rewarded"] for v, b in pairs):
            out.append(f"with `{variant}` the options reach their target more often on every seed probed and yet "
                       "earn reward in fewer episodes: reaching their targets more often does not bring the reward "
                       f"back more often, and `{OPTIONS_AS_RUN}`'s reward comes with options that mostly miss theirs")
        elif all(v["mean"] > b["mean"] and v["rewarded"] > b["rewarded"] for v, b in pairs):
            out.append(f"with `{variant}` the options reach their target more often and earn reward in more "
                       "episodes on every seed probed")
    return out


def _option_reach_block(summary: list) -> list[str]:
    """DSAA's fair-protocol runs repeated through an agent that measures its options (eval.probe_options)."""
    name = "option_reach"
    lines = ["### DSAA's options after it found the reward: reaching their targets, and the reward", "",
             _command(name), "",
             "Under the fair protocol many of DSAA's episodes stall after it found the reward (the stalled counts "
             "above). `eval.probe_options` repeats the `dsaa` arm's runs of `reward_arm2d_easy_code` for their "
             "first episodes (the first 20 of uniform random actions, then the first with options), with its "
             "config and seeds, through an agent that also measures its options after every retraining and after "
             "every episode: from fixed starting points (the arm's start, then up to 300 uniform random steps, the "
             "same points at every measurement and in every variant) it runs the option to one of the start's "
             "neighbours on the graph and counts those that reach it. The measurement has an env and a random "
             "stream of its own, so the run is the arm's run. The same probe runs the arm with the options' task "
             "reward x 1, the paper's text (the arm `dsaa_task_reward_x1`), instead of the authors' x 400.", ""]
    if not archived(name):
        return _not_run_yet(name, lines, summary)
    groups = option_reach_rows()
    same, compared = _matching_archived_returns([r for (variant, _), rows in groups.items()
                                                 if variant == OPTIONS_AS_RUN for r in rows if r["after"] == "episode"],
                                                "dsaa")
    lines += [f"`{OPTIONS_AS_RUN}` is the arm `dsaa` as the fair runs above ran it: the returns of {same} of its "
              f"{compared} probed episodes with options equal the archive's (a run repeats bit for bit only on "
              "the CPU kind that made it).", "",
              "| variant | seed | returns of the episodes with options | options reaching their target from the "
              "starts, after each retraining [in brackets] and each episode |", "|---|---|---|---|"]
    for (variant, seed), rows in groups.items():
        returns = ", ".join(f"{r['episode_return']:.0f}" for r in rows if r["after"] == "episode")
        reached = ", ".join(f"[{r['reached']}]" if r["after"] == "retraining" else str(r["reached"]) for r in rows)
        lines.append(f"| `{variant}` | {seed} | {returns} | {reached} (of {rows[0]['starts']}) |")
    results = option_reach_summary(groups)
    here = "; ".join(
        f"`{variant}`: of up to {max(s['starts'] for s in results)} starts, a mean "
        + ", ".join(f"{s['mean']:.1f}" for s in results if s["variant"] == variant)
        + " reached their target after an episode (after the first retraining "
        + ", ".join(str(s["first"]) for s in results if s["variant"] == variant) + "), and "
        + ", ".join(f"{s['rewarded']} of {s['episodes']}" for s in results if s["variant"] == variant)
        + " episodes with options earned reward" for variant in dict.fromkeys(s["variant"] for s in results))
    here += " (seeds " + ", ".join(str(s["seed"]) for s in results if s["variant"] == results[0]["variant"]) + ")"
    verdict = "; ".join([_option_reach_verdict(results), *_option_reward_contrast(results)])
    return lines + _probe_conclusion(name, here, verdict, summary)


PLANNER_AS_RUN = "as_run"  # the planner probe's variant that is the dsaa arm as its experiment ran it


def planner_route_rows() -> dict[tuple[str, int], list[dict]]:
    """The archived planner probe's rows, by (variant, seed), in episode order."""
    return _probe_rows("planner_route", PLANNER_AS_RUN)


def planner_route_summary(rows: list[dict]) -> dict:
    """What the planner did over `rows` (episodes with options): the episodes it planned in (some pair
    rewarded in the iteration when the episode began) and those of them rewarded; of the planned episodes that
    earned nothing, those that never reached the pair's source and those that ran the pair's action there
    without reward; the planned episodes whose pair is a self-loop; its route options and their reach, its
    no-path choices, the pair's runs and their pay; and, over all `rows`, which choice earned each rewarded
    episode's first reward (an episode not planned in: the walk's)."""
    from eval.probe_planner import CHOICES

    planned = [r for r in rows if r["planning"]]
    failed = [r for r in planned if not r["episode_return"] > 0]
    return {"episodes": len(rows), "rewarded": sum(r["episode_return"] > 0 for r in rows),
            "planned": len(planned), "planned_rewarded": len(planned) - len(failed), "failed": len(failed),
            "self_loop_pairs": sum(r["pair"][0] == r["pair"][1] for r in planned),
            "never_at_source": sum(r["at_source"] == 0 for r in failed),
            "ran_unpaid": sum(r["at_source"] > 0 for r in failed),
            "route_options": sum(r["route_options"] for r in planned),
            "route_reached": sum(r["route_reached"] for r in planned),
            "no_path": sum(r["no_path"] for r in planned), "at_source": sum(r["at_source"] for r in planned),
            "pair_paid": sum(r["pair_paid"] for r in planned),
            "first_reward": {c: sum(r["first_reward"] == c for r in rows) for c in CHOICES}}


def _planner_route_verdict(summaries: list[dict]) -> str:
    """Where the planner's way back to the reward fails, over every seed's planned episodes that earned
    nothing: before the pair's source (the route), at it (the pair's own action), or both."""
    failed = sum(s["failed"] for s in summaries)
    if not failed:
        return "the planner brings the reward back in every episode it plans in"
    never, unpaid = sum(s["never_at_source"] for s in summaries), sum(s["ran_unpaid"] for s in summaries)
    routes, reached = sum(s["route_options"] for s in summaries), sum(s["route_reached"] for s in summaries)
    runs, paid = sum(s["at_source"] for s in summaries), sum(s["pair_paid"] for s in summaries)
    route = (f"its options toward the source reached their target in {reached} of {routes} tries, and "
             f"{sum(s['no_path'] for s in summaries)} of its choices found no path")
    pair = f"the pair's own action, run from its source, earned reward in {paid} of {runs} runs"
    if never >= 2 * failed / 3:
        return (f"**the route fails**: in {never} of the {failed} planned episodes that earned nothing the agent "
                f"never reached the rewarded pair's source ({route}; {pair})")
    if unpaid >= 2 * failed / 3:
        return (f"**the pair fails**: in {unpaid} of the {failed} planned episodes that earned nothing the agent "
                f"reached the rewarded pair's source and its action earned nothing there ({pair}; {route})")
    return (f"both: of the {failed} planned episodes that earned nothing, {never} never reached the rewarded "
            f"pair's source and {unpaid} reached it without reward ({route}; {pair})")


def _planner_variant_contrast(by_variant: dict[str, list[dict]]) -> list[str]:
    """For each variant beside the arm as run, on the seeds both ran: its episodes rewarded and its pair's runs
    earning reward, against the arm's, and whether it earns reward in more episodes on every seed."""
    as_run = {s["seed"]: s for s in by_variant.get(PLANNER_AS_RUN, [])}
    out = []
    for variant, mine in by_variant.items():
        pairs = [(s, as_run[s["seed"]]) for s in mine if s["seed"] in as_run and variant != PLANNER_AS_RUN]
        if not pairs:
            continue
        numbers = ", ".join(f"seed {v['seed']}: {v['rewarded']} vs {b['rewarded']} episodes rewarded, the pair's "
                            f"runs earning reward {v['pair_paid']} of {v['at_source']} vs {b['pair_paid']} of "
                            f"{b['at_source']}" for v, b in pairs)
        more = all(v["rewarded"] > b["rewarded"] for v, b in pairs)
        fewer = all(v["rewarded"] < b["rewarded"] for v, b in pairs)
        out.append(f"`{variant}` against `{PLANNER_AS_RUN}` ({numbers}): " +
                   ("more episodes rewarded on every seed probed" if more else
                    "fewer episodes rewarded on every seed probed" if fewer else
                    "no measurable difference in the episodes rewarded (neither more nor fewer on every seed)"))
    return out


def _planner_route_block(summary: list) -> list[str]:
    """DSAA's paper-protocol runs repeated through an agent that writes down its planner's choices
    (eval.probe_planner)."""
    name = "planner_route"
    experiment = experiments.get(name)
    source = experiment.args[experiment.args.index("--experiment") + 1]
    lines = ["### DSAA's planner after it found the reward: the route back", "", _command(name), "",
             "While an episode has earned nothing and some (abstract state, abstract action) pair collected reward "
             "in the iteration, DSAA plans a path on the graph to the source of the pair that collected most and "
             f"runs the pair's action there. `eval.probe_planner` repeats the `dsaa` arm's runs of `{source}` "
             "for their first episodes, with its config and seeds, through an agent "
             "that writes down, per episode, what the planner chose: the pair, its options on the way to the "
             "source and whether they reached their target, the choices that found no path, the pair's runs "
             "from its source and whether they earned reward, and which choice earned the episode's first "
             "reward. It only counts (no random draw, no run of its own), so the run is the arm's run. The same "
             "probe runs the arm with the planner heading for the pair that earned an episode's first reward "
             "(`dsaa.walk.reward_credit=first`, the arm `dsaa_first_reward_credit`) instead of the one that "
             "collected the most, mostly while the ball already sat below the line (the authors').", ""]
    if not archived(name):
        return _not_run_yet(name, lines, summary)
    groups = planner_route_rows()
    same, compared = _matching_archived_returns([r for (variant, _), rows in groups.items()
                                                 if variant == PLANNER_AS_RUN for r in rows], "dsaa", source)
    probed = sorted({seed for variant, seed in groups if variant == PLANNER_AS_RUN})
    stops = {r["seed"]: _episodes_cell(r) for r in experiment_runs(source) if r["method"] == "dsaa"}
    lines += [f"`{PLANNER_AS_RUN}` is the arm `dsaa` as `{source}` ran it: the returns of {same} of its "
              f"{compared} probed episodes with options equal the archive's. Its archived runs of the seeds probed "
              "took " + ", ".join(f"{stops.get(seed, 'not archived')} (seed {seed})" for seed in probed) +
              " episodes to the threshold.", "",
              "| variant | seed | iteration | episodes | rewarded | planned in | of them rewarded | planned, "
              "unrewarded: source never reached | source reached, no reward | route options reaching their target "
              "| no path | pair's runs earning reward | first reward by pair / route / walk |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    by_variant: dict[str, list[dict]] = {}
    for (variant, seed), rows in groups.items():
        for iteration in sorted({r["iteration"] for r in rows}) + ["all"]:
            mine = rows if iteration == "all" else [r for r in rows if r["iteration"] == iteration]
            s = planner_route_summary(mine)
            first = s["first_reward"]
            lines.append(f"| `{variant}` | {seed} | {iteration} | {s['episodes']} | {s['rewarded']} | {s['planned']} | "
                         f"{s['planned_rewarded']} | {s['never_at_source']} | {s['ran_unpaid']} | "
                         f"{s['route_reached']} of {s['route_options']} | {s['no_path']} | {s['pair_paid']} of "
                         f"{s['at_source']} | {first['pair']} / {first['route']} / {first['walk']} |")
        by_variant.setdefault(variant, []).append({"seed": seed, **s})  # the last row's: all of the seed's
    here = "; ".join(f"`{variant}` seed {s['seed']}: planned in {s['planned']} of {s['episodes']} episodes with "
                     f"options (its pair a self-loop, staying in the source, in {s['self_loop_pairs']}), "
                     f"{s['planned_rewarded']} of them rewarded" for variant, mine in by_variant.items() for s in mine)
    verdict = "; ".join([_planner_route_verdict(by_variant.get(PLANNER_AS_RUN, [])),
                         *_planner_variant_contrast(by_variant)])
    return lines + _probe_conclusion(name, here, verdict, summary)


RETRAINING_AS_RUN = "as_run"  # the retraining probe's variant that is the dsaa arm as its experiment ran it


def retraining_data_rows() -> dict[tuple[str, int], list[dict]]:
    """The archived retraining probe's rows, by (variant, seed), in retraining order."""
    return _probe_rows("retraining_data", RETRAINING_AS_RUN)


def _matching_archived_retrainings(rows: list[dict], arm: str, experiment: str) -> tuple[int, int]:
    """A probe's repeat of `arm` of `experiment` against its archived runs: of the rows (seed, iteration,
    states_used, balance) whose seed and retraining are archived, how many have the archived retraining's
    states used and balance, and how many there are."""
    archived_entries = {r["seed"]: r["provenance"]["pretrain"].get("online_iterations") or []
                        for r in experiment_runs(experiment) if r["method"] == arm}
    compared = [(r, archived_entries[r["seed"]][r["iteration"] - 1]) for r in rows
                if r["seed"] in archived_entries and r["iteration"] <= len(archived_entries[r["seed"]])]
    same = sum((r["states_used"], r["balance"]) == (e["states_used"], e["balance"]) for r, e in compared)
    return same, len(compared)


def _refused_share(rows: list[dict]) -> float:
    """The share of the rows' steps whose move the arm refused at a joint limit."""
    return sum(r["joint_limit_moves"] for r in rows) / max(1, sum(r["steps"] for r in rows))


def _retraining_variant_contrast(groups: dict[tuple[str, int], list[dict]]) -> list[str]:
    """For each variant beside the arm as run, on the seeds both probed, over the retrainings after the first:
    its moves refused at a joint limit and its retrained abstractions' states against the arm's."""
    out = []
    for variant in sorted({v for v, _ in groups} - {RETRAINING_AS_RUN}):
        pairs = [([r for r in groups[(variant, seed)] if r["iteration"] > 1],
                  [r for r in groups[(RETRAINING_AS_RUN, seed)] if r["iteration"] > 1], seed)
                 for v, seed in groups if v == variant and (RETRAINING_AS_RUN, seed) in groups]
        pairs = [(mine, base, seed) for mine, base, seed in pairs if mine and base]
        if not pairs:
            continue
        numbers = ", ".join(f"seed {seed}: {_refused_share(mine):.0%} vs {_refused_share(base):.0%} of the moves "
                            f"refused at a joint limit, {sum(r['states_used'] for r in mine)} vs "
                            f"{sum(r['states_used'] for r in base)} abstract states retrained"
                            for mine, base, seed in pairs)
        fewer = all(_refused_share(mine) < _refused_share(base) for mine, base, _ in pairs)
        more = all(_refused_share(mine) > _refused_share(base) for mine, base, _ in pairs)
        out.append(f"`{variant}` against `{RETRAINING_AS_RUN}` after the first retraining ({numbers}): " +
                   ("fewer moves refused at a joint limit on every seed probed" if fewer else
                    "more moves refused at a joint limit on every seed probed" if more else
                    "no measurable difference in the moves refused at a joint limit"))
    return out


def retraining_data_verdict(rows: list[dict]) -> str:
    """Over the retrainings after the first (each on the options' data): the moves refused at a joint limit
    there against the first iteration's (uniform random), and whether the retrained abstraction used fewer
    abstract states on its data than the first abstraction does on the same data."""
    first, later = [r for r in rows if r["iteration"] == 1], [r for r in rows if r["iteration"] > 1]
    if not later:
        return "no retraining after the first was probed"
    limits = (f"the arm refused {_refused_share(later):.0%} of the options' moves at a joint limit, against "
              f"{_refused_share(first):.0%} of the uniform random iteration's")
    fewer = sum(r["states_used"] < r["first_states_used"] for r in later)
    used = (f"{sum(r['states_used'] for r in later)} abstract states in all against the first abstraction's "
            f"{sum(r['first_states_used'] for r in later)} on the same data, balance "
            f"{np.mean([r['balance'] for r in later]):.2f} against {np.mean([r['first_balance'] for r in later]):.2f} "
            "on average")
    if fewer == len(later):
        return (f"**the retraining loses abstract states**: every one of the {len(later)} later retrainings probed "
                f"left fewer abstract states on its data than the first abstraction labels it with ({used}); "
                f"{limits}")
    if fewer == 0:
        return f"the retraining keeps the abstract states: no later retraining left fewer ({used}); {limits}"
    return f"mixed: {fewer} of the {len(later)} later retrainings left fewer abstract states ({used}); {limits}"


def _retraining_data_block(summary: list) -> list[str]:
    """DSAA's paper-protocol runs repeated through an agent that writes down each retraining's data
    (eval.probe_retraining)."""
    name = "retraining_data"
    experiment = experiments.get(name)
    source = experiment.args[experiment.args.index("--experiment") + 1]
    lines = ["### DSAA's retrainings: what the abstraction learns from after the first iteration", "",
             _command(name), "",
             "The runs that miss the threshold mostly use few of their 8 abstract states after the first "
             "retraining (the retrainings table's states used). `eval.probe_retraining` repeats the `dsaa` arm's "
             f"runs of `{source}` through their first retrainings, with its config and seeds, and writes down, per "
             "retraining, how often the arm refused a move at a joint limit (the env's `info[\"move\"]`) in the "
             "iteration the retraining learns from, and how many abstract states label that data: the retrained "
             "abstraction's, and the first retraining's (on the uniform random iteration), had it been kept. It "
             "only counts, so the run is the arm's run. The arm `dsaa_first_abstraction` of the same experiment "
             "keeps the first abstraction (`dsaa.walk.retrain_abstraction=false`); its runs are in the section "
             "above. The same probe runs the arm with its options learning by the authors' Huber loss "
             "(`dsaa.options.loss=huber`, where this project's is squared) and with its self-loop by random actions "
             "(`dsaa.walk.self_loop=random`) instead of the option network's own head, which learns to stay in its "
             "abstract state and may stay by pushing a joint against its limit.", ""]
    if not archived(name):
        return _not_run_yet(name, lines, summary)
    groups = retraining_data_rows()
    as_run = [r for (variant, _), rows in groups.items() if variant == RETRAINING_AS_RUN for r in rows]
    same, compared = _matching_archived_retrainings(as_run, "dsaa", source)
    lines += [f"`{RETRAINING_AS_RUN}` is the arm `dsaa` as `{source}` ran it: {same} of its {compared} probed "
              "retrainings have the archived run's states used and balance.", "",
              "| variant | seed | retraining | steps before it | moves refused at a joint limit | rewarded "
              "transitions | states used (balance): retrained | first abstraction |",
              "|---|---|---|---|---|---|---|---|"]
    for (variant, seed), rows in groups.items():
        for r in rows:
            lines.append(f"| `{variant}` | {seed} | {r['iteration']} | {r['steps']} | {r['joint_limit_moves']} "
                         f"({_refused_share([r]):.0%}) | {r['rewarded_transitions']} | "
                         f"{r['states_used']} ({r['balance']:.2f}) | {r['first_states_used']} "
                         f"({r['first_balance']:.2f}) |")
    probed = sorted({seed for variant, seed in groups if variant == RETRAINING_AS_RUN})
    here = (f"the arm as run (`{RETRAINING_AS_RUN}`) on seeds {', '.join(map(str, probed))}: {len(as_run)} "
            "retrainings probed")
    verdict = "; ".join([retraining_data_verdict(as_run), *_retraining_variant_contrast(groups)])
    return lines + _probe_conclusion(name, here, verdict, summary)


def online_arms_section() -> Section:
    """Figure 7e under the authors' protocol, the fair reward protocol, and the arms' abstraction inputs."""
    lines = ["## The arms learning from the reward: Figure 7e's protocol and a fair one", "",
             "Since 2026-12-19 every method on the arms learns from the task reward from its first step, with no "
             "reward-free data: DSAA runs the authors' loop (`agents/dsaa/reward_agent.py`: iterations of 100k "
             "steps, the first of uniform random actions, the abstraction, graph and options retrained between "
             "them on the latest 100k transitions with their reward (the options go on from their network, the "
             "abstraction starts anew each time, where the authors' code trains one on: the arm "
             "`dsaa_keep_abstraction` does that); the options see 2 x 200 per rewarded step; "
             "the self-loop is the option network's own head; while an episode has earned nothing it plans to the "
             "abstract action that collected the most reward; phi sees the raw observation). An episode succeeds "
             "when it earns any reward. The paper protocol (`--protocol paper`) stops a run once more than 10 "
             "episodes ran and the last 10 succeeded more than 70% of the time, at most 200 episodes (a run at the "
             "cap is censored: shown as >200), and compares DSAA with soft Q as the authors ran it (one update per "
             "5000-step episode, `soft_q_authors`); the fair protocol gives every method the same 200 episodes "
             "(1M steps), no early stop, and this project's soft Q (discount 0.99, one update every 10 steps: "
             "`agents/baselines/flat_soft_q.py` says why).", ""]
    summary = []
    for task in ("easy", "hard"):
        name = f"figure7e_{task}"
        experiment = experiments.get(name)
        lines += [f"### `{experiment.task}` (y < {AUTHORS_CODE_LINES[task]:g}), the paper protocol", "",
                  _command(name), ""]
        if not archived(name):
            lines += ["Not run yet: no archive.", ""]
            summary.append((name, experiment.claim, "not run yet", "-"))
            continue
        runs = experiment_runs(name)
        table, stats, verdict = figure7e_result(name)
        per_method = {method: {r["seed"] for r in group} for method, group in by_method(runs).items()}
        unrun = ", ".join(ARM_NAMES[arm] for arm in experiment.arms if arm not in per_method)  # declared, no runs
        if all(seeds == set(experiment.seeds) for seeds in per_method.values()):
            run_seeds = f"Seeds run: {_span(experiment.seeds)}, every method" + (
                f" but {unrun} (not run yet)" if unrun else "")
        else:  # the methods ran different seeds so far: the table's seeds column says which
            run_seeds = (f"Seeds run: per method in the table's seeds column, of the declared {_span(experiment.seeds)}"
                         + (f"; not run yet: {unrun}" if unrun else ""))
        note = _records(name)[0].get("note")
        lines += [*table, "", " ".join([f"{run_seeds}. Verdict: {verdict}.", _authors_under_cap(name),
                                        *_paired_threshold_sentences(runs), *_stalled_sentences(runs)]) +
                  (f" Note: {note}" if note else ""), "", _provenance(name, runs), ""]
        summary.append((name, experiment.claim, _dsaa_at_threshold(stats), verdict))
    lines += ["The figure of the previous section draws these runs' padded curves (dashed) on the authors' axes.",
              ""]
    lines += _one_action_block(summary)
    fair = [n for n in experiments.EXPERIMENTS if n.startswith("reward_")]
    pending = [n for n in fair if not archived(n)]
    if pending:
        lines += ["### The fair protocol: declared, not run yet", "",
                  "No archive yet for " + ", ".join(f"`{n}`" for n in pending) + ". Each is run by `python -m "
                  "eval.experiments run NAME --workers 2` (any subset of `--seeds` and `--arms`, on any machine) "
                  "and added by `archive NAME`. What one seed costs on this project's machine, part by part: "
                  "[docs/performance.md](performance.md) (`bench/profile_arm_run.py`).", ""]
    for name in [n for n in fair if n not in pending]:
        experiment = experiments.get(name)
        lines += [f"### `{experiment.task}`, the fair protocol", "", _command(name), ""]
        runs, verdict, _ = fair_result(name)
        here = "; ".join(f"{ARM_NAMES[m]}: {_rewarded_online(g)}"
                         for m, g in sorted(by_method(runs).items(), key=lambda i: leaderboard._method_rank(i[0])))
        note = _records(name)[0].get("note")
        retrainings = _retraining_table([r for r in runs if r["method"].startswith("dsaa")])
        per_iteration = _iteration_table(runs)
        lines += [*_success_table(runs), "", *(per_iteration + [""] if per_iteration else []),
                  *(retrainings + [""] if retrainings else []),
                  " ".join([f"So {here}. Verdict: {verdict}.", *_paired_sentences(runs), *_stalled_sentences(runs)])
                  + (f" Note: {note}" if note else ""),
                  "", _fair_figures(runs, name), "", _provenance(name, runs), ""]
        summary.append((name, experiment.claim, here, verdict))
    lines += _soft_q_loss_block(summary)
    lines += _option_reach_block(summary)
    lines += _planner_route_block(summary)
    lines += _retraining_data_block(summary)
    name = "arms_raw_inputs"
    lines += ["### The arms' abstraction on the authors' inputs", "", _command(name), "",
              "The arms' N = 8 abstraction of 100k uniform steps with the paper's beta 25, phi on the raw observation "
              "(degrees and coordinates, as the authors' code feeds it) instead of one scaled to [-1, 1] (the "
              "ablations section's `arm2d_n8` and `arm10_n8`).", ""]
    if archived(name):
        rows = _sweep_block(name, lines)
        collapsed = [c for c in rows if _collapsed(rows, c)]
        here = "data balance " + ", ".join(f"{c} {rows[c]['dataset_balance_mean']:.2f}" for c in rows)
        verdict = "most seeds collapse in " + ", ".join(collapsed) if collapsed else "no configuration collapses"
        _, scaled = _sweep_table("ablations", {"arms_entropy_weight": experiments.get("ablations").groups[
            "arms_entropy_weight"]})
        verdict += " (scaled inputs, the ablations section: " + ", ".join(
            f"`{c}` {scaled[c]['collapsed']}/{scaled[c]['n_seeds']} collapsed" for c in ("arm2d_n8", "arm10_n8")) + ")"
        lines += [f"Verdict: {verdict}.", "", _provenance(name), ""]
        summary.append((name, experiments.get(name).claim, here, verdict))
    else:
        lines += ["Not run yet: no archive.", ""]
    return Section(lines, summary)


def episodes_from(successes) -> tuple[int, bool]:
    from eval.metrics import episodes_to_threshold

    return episodes_to_threshold(successes, 10, AUTHORS_THRESHOLDS["dsaa"])


def legacy_section() -> Section:
    """The fixed seeding against the runs made before it, per task and DSAA setting."""
    lines = ["## The runs made before the seeding fix", "",
             "Until 2026-12-17 iterative DSAA seeded iteration k of seed s with s + k, so neighbouring seeds shared "
             "random streams ([history](history.md)). Those runs are archived in "
             "[`docs/archives/legacy_offset_seeding.jsonl.gz`](archives/legacy_offset_seeding.jsonl.gz); "
             "`git checkout e335eaa` repeats them. The same seeds with the fix (the sections above), against the "
             "same soft Q runs:", "",
             "| task | DSAA | seeds rewarded, fixed | before | P(better than soft Q), fixed | before |",
             "|---|---|---|---|---|---|"]
    legacy = legacy_runs()
    for task, arm in (("arm2d_easy", "dsaa"), ("arm2d_hard", "dsaa"), ("arm10_easy", "dsaa"),
                      ("arm10_easy", "dsaa_beta2")):
        current = experiment_runs(task)
        fixed = [r for r in current if r["method"] == arm]
        old = [r for r in legacy if r["task"] == task and r["method"] == arm]
        soft_q = [r for r in current if r["method"] == "soft_q"]
        p_fixed = p_better(fixed + soft_q, arm, "soft_q")
        p_old = p_better(old + soft_q, arm, "soft_q")
        lines.append(f"| `{task}` | {ARM_NAMES[arm]} | {len(seeds_rewarded(fixed))} of {len(fixed)} | "
                     f"{len(seeds_rewarded(old))} of {len(old)} | {p_fixed:.2f} | {p_old:.2f} |")
    texts = [r for r in _records("legacy_offset_seeding")[1] if r["kind"] == "text"]
    lines += ["", "The archive also holds the legacy arms `dsaa_beta2` on `arm2d_hard` and the walk-alone runs of "
              f"that seeding, and the {len(texts)} diagnostic outputs of those runs (`text` records: "
              + ", ".join(f"`{t['name']}`" for t in texts) + ").", ""]
    return Section(lines, [])


# the paper's N > 4 abstractions with its entropy weight, and the same with beta 2 (eval.abstraction_sweep.CONFIGS)
PAPER_BETA_LARGE_N = {"figure5": ("expert_n8", "options_n16", "noisy_n16"),
                      "ablations": ("uniform_n8", "uniform_n16", "arm2d_n8", "arm10_n8")}
BETA2_LARGE_N = {"figure5": ("expert_n8_beta2", "options_n16_beta2", "noisy_n16_beta2"),
                 "ablations": ("uniform_n8_beta2", "uniform_n16_beta2", "arm2d_n8_beta2", "arm10_n8_beta2")}


def _collapsed_runs(configs: dict[str, tuple[str, ...]]) -> tuple[int, int]:
    collapsed = total = 0
    for name, names in configs.items():
        runs = abstraction_runs(name)
        for (config, _), metrics in runs.items():
            if config in names:
                total += 1
                collapsed += _balance(metrics) < COLLAPSE_BALANCE
    return collapsed, total


def discussion_section() -> Section:
    paper, small = _collapsed_runs(PAPER_BETA_LARGE_N), _collapsed_runs(BETA2_LARGE_N)
    arm_runs = [r for name in ("arm2d_easy", "arm2d_hard", "arm10_easy") for r in experiment_runs(name)]
    kept = _kept(arm_runs)
    fair = experiment_runs("table1_grid_fair")
    lines = ["## Discussion", "",
             f"**The main finding.** With more than 4 abstract states and the paper's entropy weights (beta 10 on "
             f"FourRooms, 25 on the arms), the abstraction collapses on {paper[0]} of {paper[1]} runs (Figure 5 "
             f"(b)-(d), the ablations' N = 8 and 16, the arms' N = 8); with beta 2 on {small[0]} of {small[1]}. "
             "The paper's loss then prefers a near-constant encoder whose Gumbel noise alone keeps the marginal "
             "uniform, and everything downstream that plans over the abstraction (Figure 5, the arms) inherits "
             "it. The paper gives no reason for its weights and shows one picture per setting, so it cannot say "
             "how often its own runs avoided this." + _raw_inputs_sentence(), "",
             "**The arms, before 2026-12-19.** Over the three arm tasks, the seeds rewarded: " + ", ".join(
                 f"{ARM_NAMES[m]} {len(seeds_rewarded(g))} of {len(g)}" for m, g in by_method(arm_runs).items()) +
             f". Of those {len(arm_runs)} runs, {kept} kept the reward over their last 5 episodes: a found reward "
             "is not kept, and the SMDP values, which should route the agent back to it, make no measurable "
             "difference (the SMDP-choice section). Random actions, which the paper does not run, are the floor "
             "every method must clear.", "",
             *_figure7e_discussion(),
             f"**The fair protocol.** The authors' Table 1 has one start, one pretraining seed and no interval; "
             f"with 30 start-goal pairs from all cells and 5 seeds, P(DSAA better than contrastive) is "
             f"{p_better(fair, 'dsaa', 'contrastive'):.2f} on the grid, and on the point mass contrastive is ahead. "
             "DSAA is as reliable as its abstraction: its failures sit on the seeds whose abstraction missed the "
             "rooms.", "",
             "**Doubts about the paper.** The appendix puts beta on the SR term in one formula and on the entropy "
             "everywhere else. The arms' lines differ between the paper (y < 11 and 9) and the authors' configs "
             "(13 and 11); this project's `arm2d_easy` and `arm2d_hard` follow the text, `arm2d_easy_code` and "
             "`arm2d_hard_code` the configs. The paper's Random was scored by another rule than the other "
             "methods.", ""]
    return Section(lines, [])


def _figure7e_discussion() -> list[str]:
    """Figure 7e's verdicts in one paragraph, computed like its section's (nothing where no archive)."""
    parts = []
    for name in ("figure7e_easy", "figure7e_hard"):
        if not archived(name):
            continue
        _, stats, verdict = figure7e_result(name)
        theirs = stats.get("soft_q_authors")
        line = f"on `{experiments.get(name).task}` {_headline(verdict)}, {_dsaa_at_threshold(stats)}"
        if theirs:
            line += f", soft Q on the authors' schedule on {theirs['met']} of {theirs['n']}"
        parts.append(line)
    if not parts:
        return []
    return ["**Figure 7e, as the authors ran it.** Under their lines, loop and stopping rule: " + "; ".join(parts) +
            ". Their soft Q makes one update per 5000-step episode, so \"soft Q more slowly\" compares DSAA with "
            "a learner starved of updates; the fair protocol gives this project's soft Q its updates" +
            ("" if any(archived(n) for n in experiments.EXPERIMENTS if n.startswith("reward_")) else
             " and is declared, not run yet") + ".", ""]


def _raw_inputs_sentence() -> str:
    """What the arms' abstraction on the authors' raw inputs adds to the main finding (empty until run)."""
    if not archived("arms_raw_inputs"):
        return ""
    runs = abstraction_runs("arms_raw_inputs")
    collapsed = sum(_balance(m) < COLLAPSE_BALANCE for m in runs.values())
    if 2 * collapsed < len(runs):
        return (f" On the arms, the collapse at beta 25 comes with phi's inputs scaled to [-1, 1]: on the raw "
                f"observation, as the authors feed it, {collapsed} of {len(runs)} runs collapse (the arms section).")
    return (f" On the arms, phi on the raw observation, as the authors feed it, collapses too: {collapsed} of "
            f"{len(runs)} runs (the arms section).")


def sections() -> list[Section]:
    return [table1_section(), figure1_section(), figure5_section(), ablations_section(), figure7e_section(),
            online_arms_section(), arms_section(), smdp_section(), scalability_section(), legacy_section(),
            discussion_section()]


def render_report(parts: list[Section]) -> str:
    head = ["# Results: the paper's experiments, rerun", "",
            "<!-- Rendered by `python -m eval.experiments render` from docs/archives/; edit eval/report.py, not "
            "this file. -->", "",
            "Every number, table and figure below is computed from the committed run archives "
            "([`docs/archives/`](archives/), one per experiment; `python -m eval.experiments list` names them) "
            "by `eval/report.py`. Each section gives the command that reruns its experiment: it resumes from the "
            "store, runs any subset of seeds (`--seeds 8-9`), and `archive` adds its runs to the archive. A run "
            "repeats bit for bit on the same kind of CPU, not across kinds ([history](history.md)). The paper: "
            "\"Discrete State-Action Abstraction via the Successor Representation\" (Attali et al.).", "",
            "## Summary", "", "| experiment | the paper's claim | here | verdict |", "|---|---|---|---|"]
    for part in parts:
        head += [f"| `{name}` | {claim} | {here} | {verdict} |" for name, claim, here, verdict in part.summary]
    body = [line for part in parts for line in part.lines]
    headings = iter(range(1, len(body) + 1))  # the sections are numbered in the order they are rendered
    body = [f"## {next(headings)}. {line[3:]}" if line.startswith("## ") else line for line in body]
    return "\n".join(head + [""] + body).rstrip() + "\n"


def readme_table() -> str:
    """The headline in two sentences and one row per task: the numbers and verdicts the report computes."""
    rows, paper, fair_said = [], [], []
    for name in ("table1_grid_paper", "table1_grid_fair", "table1_fourrooms_fair"):
        experiment = experiments.get(name)
        runs = experiment_runs(name)
        scores = [r for r in leaderboard.table_rows(runs) if r["metric"] == "diffusion_time"]
        dsaa = next(r for r in scores if r["method"] == "dsaa")
        best = min((r for r in scores if r["method"] != "dsaa"), key=lambda r: r["mean"])
        headline = table1_verdict(name)
        rows.append(f"| `{experiment.task}` | {experiment.protocol} | {dsaa['mean']:.2f} episodes | "
                    f"{ARM_NAMES[best['method']]} {best['mean']:.2f} | {p_better(runs, 'dsaa', best['method']):.2f} | "
                    f"{headline} |")
        if experiment.protocol == "paper":
            paper.append((f"Table 1 on `{experiment.task}`", headline))
        else:
            fair_said.append((f"`{experiment.task}`", headline))
    for name in ("figure7e_easy", "figure7e_hard"):
        if not archived(name):
            continue
        experiment = experiments.get(name)
        _, stats, verdict = figure7e_result(name)
        theirs = stats.get("soft_q_authors")
        other = f"soft Q (authors' schedule): {theirs['met']} of {theirs['n']}" if theirs else "-"
        chance = f"{theirs['p_dsaa_better']:.2f}" if theirs and theirs["p_dsaa_better"] is not None else "-"
        rows.append(f"| `{experiment.task}` | paper | {_dsaa_at_threshold(stats, subject='')} | {other} | "
                    f"{chance} | {_headline(verdict)} |")
        paper.append((f"Figure 7e on `{experiment.task}`", _headline(verdict)))
    fair = [n for n in experiments.EXPERIMENTS if n.startswith("reward_") and archived(n)]
    for name in fair:
        runs, verdict, chance = fair_result(name)
        groups = by_method(runs)
        task = experiments.get(name).task
        rows.append(f"| `{task}` | fair | {_rewarded_online(groups.get('dsaa'))} | "
                    f"soft Q: {_rewarded_online(groups.get('soft_q'))} | "
                    f"{'-' if chance is None else f'{chance:.2f}'} | {_headline(verdict)} |")
        fair_said.append((f"`{task}`", _headline(verdict)))
    summary = ("Under the paper's protocols: " + "; ".join(f"{claim}: {said}" for claim, said in paper) +
               ". Under the fair ones (the same data or budget for every method): " +
               "; ".join(f"{claim}: {said}" for claim, said in fair_said) + ".")
    lines = [README_BEGIN, "", summary, "", "| task | protocol | DSAA | best other method | P(DSAA better) | verdict |",
             "|---|---|---|---|---|---|", *rows]
    lines += ["", "Diffusion time: episodes to first reach the goal, mean over runs and goals (lower is better). "
              "Arms (the authors' lines and stopping rule): seeds whose last 10 episodes succeeded more than 70% "
              "of the time within 200 episodes of 5000 steps; P(DSAA better): needing fewer episodes." +
              (f" Arms, fair: 200 episodes for every method, no early stop; P(DSAA better): a higher mean return, "
               f"compared once DSAA and soft Q each have {MIN_SEEDS_FOR_CI} seeds or more." if fair else "") +
              " Details, commands and seeds: [docs/results.md](docs/results.md).", "", README_END]
    return "\n".join(lines)


def quickstart_block() -> str:
    """What the main command printed, from the quickstart archive (its runs are the command's, by test)."""
    lines = [QUICKSTART_BEGIN, ""]
    if not archived("quickstart"):
        lines += ["(not archived yet: `python -m eval.experiments run quickstart && python -m eval.experiments "
                  "archive quickstart`)", "", QUICKSTART_END]
        return "\n".join(lines)
    runs = experiment_runs("quickstart")
    rows = {(r["method"], r["metric"]): r for r in leaderboard.table_rows(runs)}
    better = {r["baseline"]: r["p_dsaa_better"] for r in leaderboard.improvements(runs)}
    lines += ["| method | final success rate (last 10 episodes), mean | mean return, IQM [95% CI] | "
              "episodes rewarded | P(DSAA better), mean return |", "|---|---|---|---|---|"]
    for method, group in sorted(by_method(runs).items(), key=lambda item: leaderboard._method_rank(item[0])):
        rewarded, total = rewarded_episodes(group)
        chance = f"{better[method]:.2f}" if method in better else "-"
        lines.append(f"| {ARM_NAMES[method]} | {rows[(method, 'final_success_rate')]['mean']:.2f} | "
                     f"{interval(rows[(method, 'mean_return')])} | {rewarded} of {total} | {chance} |")
    experiment = experiments.get("quickstart")
    commits = sorted({(r["provenance"].get("git_commit") or "?")[:7] for r in runs})
    cpus = _cpu_models(runs) or ["?"]
    plan = budget(experiment.task, experiment.preset, experiment.protocol)
    picture = FIGURES / "quickstart_success.png"
    leaderboard.plot_success(runs, picture)
    named = next(task for task, runs_as in QUICK_TASKS.items() if runs_as == experiment.task)
    lines += ["", f"`{named}` on the quick preset runs as `{experiment.task}`, the same arm with the authors' line "
              f"(y < {task_line(experiment.task):g}; the paper's text: y < {task_line(named):g}) so that "
              "its episodes can show learning (the output says so). "
              f"Seeds {_span(experiment.seeds)}, {plan.n_episodes} episodes of {plan.episode_steps} steps each, "
              f"{plan.training_scale:.0%} of every training budget and {plan.online_update_scale:.0%} of the online "
              "update rates: the quick "
              "preset checks the pipeline and is not a result (the report's runs are). Rendered by `python -m "
              f"eval.experiments render` from [`docs/archives/quickstart.jsonl.gz`](docs/archives/quickstart.jsonl.gz) "
              f"(commit {', '.join(commits)}, {', '.join(cpus)}; its time on 2 cores: [docs/performance.md]"
              "(docs/performance.md)).", "",
              f"![the main command's success rate per episode, mean over seeds](docs/img/results/{picture.name})", "",
              QUICKSTART_END]
    return "\n".join(lines)


def table1_verdict(name: str) -> str:
    part = table1_section()
    return next(v for n, _, _, v in part.summary if n == name)


def render_readme(text: str) -> str:
    for begin, end, what, block in ((README_BEGIN, README_END, "results table", readme_table),
                                    (QUICKSTART_BEGIN, QUICKSTART_END, "main command's output", quickstart_block)):
        pattern = re.compile(re.escape(begin) + ".*?" + re.escape(end), re.S)
        if not pattern.search(text):
            raise ValueError(f"README.md has no rendered {what} (the lines {begin!r} ... {end!r})")
        text = pattern.sub(lambda _, block=block: block(), text)
    return text


def rendered(figures: Path) -> dict[Path, bytes]:
    """Every rendered file's bytes, figures written into `figures` (a scratch folder for --check)."""
    global FIGURES
    saved, FIGURES = FIGURES, Path(figures)
    try:
        FIGURES.mkdir(parents=True, exist_ok=True)
        report = render_report(sections())
        readme = render_readme(README.read_text())
        out = {REPORT: report.encode(), README: readme.encode()}
        for path in sorted([*FIGURES.glob("*_returns.png"), *FIGURES.glob("*_success.png"),
                            FIGURES / "authors_figure7e.png"]):
            out[saved / path.name] = path.read_bytes()
        return out
    finally:
        FIGURES = saved


def main(check: bool = False) -> int:
    import tempfile

    with tempfile.TemporaryDirectory() as scratch:
        files = rendered(Path(scratch))
    stale = [path for path, data in files.items() if not path.exists() or path.read_bytes() != data]
    if check:
        for path in stale:
            print(f"{path.relative_to(ROOT)} differs from what the archives render", file=sys.stderr)
        if stale:
            print("run `python -m eval.experiments render` and commit the result", file=sys.stderr)
        return 1 if stale else 0
    for path, data in files.items():
        path.write_bytes(data)
    print(f"wrote {len(files)} files ({len(stale)} changed): " + ", ".join(str(p.relative_to(ROOT)) for p in files))
    return 0


if __name__ == "__main__":
    raise SystemExit(main("--check" in sys.argv[1:]))
