"""Leaderboard exports from the results store: `python -m eval.leaderboard --runs runs/`, or from several
stores and run archives pooled (`--runs A B --archives docs/archives/arm2d_hard.jsonl.gz --out C`;
eval/pooling.py).

Writes, under the runs folder: leaderboard.md, leaderboard.csv, leaderboard.html (a static page with
the plots), diffusion_time.png (IQM and 95% CI per method), per_goal.csv and diffusion_per_goal.png
(every goal's score) for goal-reaching tasks, per_episode.csv (every online episode), success.png (the
success rate per episode) and returns.png (return against environment steps, mean and 95% bootstrap CI
over seeds) for reward maximization, and
per_iteration.csv (iterative DSAA's exploration iterations, from the runs' provenance). leaderboard.md
names, under its table, the `--set` overrides and each method's config hash.
Every number comes from the store; rebuilding from the same store gives the same files. The metric rows
are diffusion_time and, for methods whose options are tables (random's are none), Machado's
exact_diffusion_time in primitive steps; on the arms, final_return (the last episode's), mean_return
(the mean over all of a run's online episodes: its area under the return curve per episode, which
counts a success in any episode, not only the last), episodes_to_threshold (the authors' stopping rule,
censored) and final_success_rate (the last 10 episodes). Below the table, rliable's probability that a
run of the focus method (`--focus`, DSAA by default) beats each other method's: on the diffusion time for
goal tasks, on mean_return for reward tasks (on episodes_to_threshold under the paper protocol); the same
probabilities in improvements.csv, full precision, for scripts.
"""

from __future__ import annotations

import argparse
import csv
import html
import sys
from collections import defaultdict
from pathlib import Path

import numpy as np

from agents.registry import METHODS
from eval.metrics import bootstrap_mean_interval, probability_of_improvement, summarize, trailing_mean
from eval.pooling import load_store, pooled_runs

FOCUS = "dsaa"


def improvement_caption(focus: str = FOCUS) -> str:
    return (f"Probability that a {focus} run does better than a run of the other method, ties counting half "
            "(rliable): diffusion_time, in fewer episodes; mean_return, with a higher mean return per episode.")


IMPROVEMENT_CAPTION = improvement_caption()
COLUMNS = ("task", "protocol", "preset", "method", "metric", "n", "mean", "std", "iqm", "ci_low", "ci_high",
           "unsolved")


def _groups(runs: list[dict]) -> dict:
    groups = defaultdict(list)
    for run in runs:
        groups[(run["task"], run["protocol"], run["preset"], run["method"])].append(run)
    return groups


def _scores(runs: list[dict]) -> tuple[str, np.ndarray, int]:
    """(metric, [seeds, tasks] scores, unsolved count) of one group's headline metric."""
    if "diffusion_time" in runs[0]["metrics"]:
        times = np.array([run["metrics"]["diffusion_time"] for run in runs], dtype=np.float64)
        unsolved = int(sum(not ok for run in runs for ok in run["metrics"]["solved"]))
        return "diffusion_time", times, unsolved
    finals = np.array([[run["metrics"]["final_return"]] for run in runs], dtype=np.float64)
    return "final_return", finals, _never_rewarded(runs)


def _never_rewarded(runs: list[dict]) -> int:
    """Runs that earned no reward in any episode. Counted from the returns, not from the episodes' success
    (the ball below the line at an episode's last step): an arm can push the ball below the line and back
    above it, earning a reward in an episode that does not end in success."""
    return int(sum(not any(value > 0 for value in run["metrics"]["return"]) for run in runs))


def _mean_returns(runs: list[dict]) -> np.ndarray:
    """[seeds, 1]: each run's return averaged over its online episodes."""
    return np.array([[np.mean(run["metrics"]["return"])] for run in runs], dtype=np.float64)


def _all_scores(runs: list[dict]):
    """The headline metric, then Machado's exact diffusion time where every run of the group has one, then
    the mean return over the episodes on reward tasks."""
    yield _scores(runs)
    exact = [run["metrics"].get("exact_diffusion_time") for run in runs]
    if all(value is not None for value in exact):
        yield "exact_diffusion_time", np.array(exact, dtype=np.float64)[:, None], 0
    if "return" in runs[0]["metrics"]:
        yield "mean_return", _mean_returns(runs), _never_rewarded(runs)
    if all("episodes_to_threshold" in run["metrics"] for run in runs):  # runs made since 2026-12-19
        # the authors' measure: episodes until the last 10 succeeded more than the threshold (censored at
        # the episodes run + 1; `unsolved` counts the runs that never met it), then the final success rate
        yield ("episodes_to_threshold", np.array([[run["metrics"]["episodes_to_threshold"]] for run in runs], float),
               int(sum(not run["metrics"]["threshold_met"] for run in runs)))
        yield ("final_success_rate", np.array([[run["metrics"]["final_success_rate"]] for run in runs], float),
               _never_rewarded(runs))


def table_rows(runs: list[dict]) -> list[dict]:
    rows = []
    for (task, protocol, preset, method), group in sorted(_groups(runs).items(), key=_order):
        for metric, scores, unsolved in _all_scores(group):
            summary = summarize(scores)
            rows.append({"task": task, "protocol": protocol, "preset": preset, "method": method, "metric": metric,
                         "n": summary.n, "mean": summary.mean, "std": summary.std, "iqm": summary.iqm,
                         "ci_low": summary.ci_low, "ci_high": summary.ci_high, "unsolved": unsolved})
    return rows


def _method_rank(method: str) -> int:
    return METHODS.index(method) if method in METHODS else len(METHODS)


def _order(item):
    (task, protocol, preset, method), _ = item
    return (task, protocol, preset, _method_rank(method), method)


def _compared_scores(runs: list[dict]) -> tuple[str, np.ndarray, bool] | None:
    """(metric, [seeds, tasks] scores, lower is better) that DSAA is compared on: the diffusion time on
    goal tasks; on reward tasks the mean return over the episodes, which, unlike the last episode's,
    counts a success in any episode."""
    metrics = runs[0]["metrics"]
    if "diffusion_time" in metrics:
        return "diffusion_time", _scores(runs)[1], True
    if runs[0]["protocol"] == "paper" and all("episodes_to_threshold" in run["metrics"] for run in runs):
        # the paper protocol stops a run at the authors' rule: the runs differ in length, so they are
        # compared on the episodes they needed (censored), as the figure's curves compare them
        return ("episodes_to_threshold", np.array([[run["metrics"]["episodes_to_threshold"]] for run in runs], float),
                True)
    if "return" in metrics:
        return "mean_return", _mean_returns(runs), False
    return None


def improvements(runs: list[dict], focus: str = FOCUS) -> list[dict]:
    """P(the focus method scores better than each other method) per (task, protocol, preset) that has the
    focus method, on _compared_scores. The column keeps its name, p_dsaa_better, for scripts."""
    compared = {key: _compared_scores(group) for key, group in _groups(runs).items()}  # each group's once
    rows = []
    for (task, protocol, preset, method), scores in sorted(compared.items(), key=_order):
        dsaa = compared.get((task, protocol, preset, focus))
        if method == focus or dsaa is None or scores is None:
            continue
        metric, theirs, lower_is_better = scores
        _, ours, _ = dsaa
        rows.append({"task": task, "protocol": protocol, "preset": preset, "metric": metric, "baseline": method,
                     "p_dsaa_better": probability_of_improvement(ours, theirs, lower_is_better=lower_is_better)})
    return rows


def _fmt(value) -> str:
    return f"{value:.2f}" if isinstance(value, float) else str(value)


def overrides_in(runs: list[dict]) -> list[str]:
    """The `eval.run --set` overrides the stored runs were made with (none for the defaults)."""
    return sorted({text for run in runs for text in run["provenance"].get("overrides", [])})


def hashes_in(runs: list[dict]) -> dict:
    """{(task, protocol, preset, method): config hash} of the runs that have one (a pool holds one each)."""
    return {tuple(run[f] for f in ("task", "protocol", "preset", "method")): run["config_hash"]
            for run in runs if run.get("config_hash")}


def overrides_line(overrides) -> str:
    return "Not the defaults: these runs were made with `--set " + " --set ".join(overrides) + "`."


def hashes_line(hashes: dict) -> str:
    """{(task, protocol, preset, method): config hash} as one line of leaderboard.md."""
    return "Config hashes (eval.run's, one config per method): " + "; ".join(
        f"{method} on {task} ({protocol}, {preset}) `{digest}`"
        for (task, protocol, preset, method), digest in sorted(hashes.items())) + "."


QUICK_BANNER = ("quick preset: a check of the pipeline, not a result (small budgets and few seeds; "
                "--preset paper runs the paper's budgets)")
COLLAPSED_BALANCE = 0.2  # as the report's rule (eval.report.COLLAPSE_BALANCE)


def banners(runs: list[dict]) -> list[str]:
    """What a reader must know before reading the table: a quick preset's runs are no result."""
    return [QUICK_BANNER] if any(run["preset"] == "quick" for run in runs) else []


def abstraction_warnings(runs: list[dict]) -> list[str]:
    """One sentence per method whose final abstraction collapsed on some seeds (balance of the abstract
    states over the data below 0.2, or a graph without an edge): its options and plans had nothing to use."""
    collapsed = defaultdict(list)
    for run in runs:
        pretrain = run["provenance"].get("pretrain", {})
        iterations = pretrain.get("iterations")
        final = max(iterations, key=lambda r: r.get("iteration", 0)) if iterations else pretrain  # iterative: the last
        edges = final.get("edges")
        edges = len(edges) if isinstance(edges, list) else edges
        if edges is None and final.get("balance") is None:
            continue  # a method without an abstraction
        if edges == 0 or (final.get("balance") is not None and final["balance"] < COLLAPSED_BALANCE):
            collapsed[(run["task"], run["protocol"], run["preset"], run["method"])].append(run["seed"])
    return [f"{method} on {task} ({protocol} protocol, {preset} preset): the final abstraction collapsed on seed"
            f"{'s' if len(seeds) > 1 else ''} {', '.join(map(str, sorted(seeds)))} (balance below "
            f"{COLLAPSED_BALANCE} or no graph edge): its abstract graph had little or nothing to plan over"
            for (task, protocol, preset, method), seeds in sorted(collapsed.items())]


def seed_count_warnings(runs: list[dict]) -> list[str]:
    """One sentence per (task, protocol, preset) whose methods were run on different numbers of seeds: a
    comparison of 1 seed against 10 says little, and the leaderboard says so."""
    seeds = defaultdict(set)
    for run in runs:
        seeds[(run["task"], run["protocol"], run["preset"], run["method"])].add(run["seed"])
    groups = defaultdict(dict)
    for (task, protocol, preset, method), found in seeds.items():
        groups[(task, protocol, preset)][method] = len(found)
    return [f"on {task} ({protocol} protocol, {preset} preset) the methods ran on different numbers of seeds ("
            + ", ".join(f"{method} {count}" for method, count in sorted(counts.items(), key=lambda kv: _method_rank(
                kv[0]))) + "): compare them with care, or on common seeds (--seeds)"
            for (task, protocol, preset), counts in sorted(groups.items()) if len(set(counts.values())) > 1]


def write_markdown(rows, improvement_rows, path: Path, overrides=(), hashes=None, focus: str = FOCUS,
                   warnings=(), banners=()) -> None:
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    lines += ["| " + " | ".join(_fmt(row[c]) for c in COLUMNS) + " |" for row in rows]
    lines = [f"**{banner}**\n" for banner in banners] + lines
    lines += [f"\n**Warning:** {warning}." for warning in warnings]
    if overrides:
        lines += ["", overrides_line(overrides)]
    if hashes:
        lines += ["", hashes_line(hashes)]
    if improvement_rows:
        lines += ["", improvement_caption(focus), "",
                  f"| task | protocol | preset | metric | baseline | P({focus} better) |", "|---|---|---|---|---|---|"]
        lines += [f"| {r['task']} | {r['protocol']} | {r['preset']} | {r['metric']} | {r['baseline']} | "
                  f"{r['p_dsaa_better']:.2f} |" for r in improvement_rows]
    path.write_text("\n".join(lines) + "\n")


def write_csv(rows, path: Path) -> None:
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=COLUMNS)
        writer.writeheader()
        for row in rows:
            writer.writerow({c: (f"{row[c]:.6g}" if isinstance(row[c], float) else row[c]) for c in COLUMNS})


def _pyplot():
    from agents.common.plots import headless_pyplot

    return headless_pyplot()


def _save(fig, path: Path) -> None:
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    _pyplot().close(fig)


def plot_diffusion(rows, path: Path) -> bool:
    rows = [r for r in rows if r["metric"] == "diffusion_time"]
    if not rows:
        return False
    plt = _pyplot()
    labels = [f"{r['method']}\n{r['task']}/{r['protocol']}/{r['preset']}" for r in rows]
    fig, ax = plt.subplots(figsize=(7, 0.5 * len(rows) + 1.2))
    y = np.arange(len(rows))
    iqm = np.array([r["iqm"] for r in rows])
    ax.errorbar(iqm, y, xerr=[iqm - [r["ci_low"] for r in rows], np.array([r["ci_high"] for r in rows]) - iqm],
                fmt="o", capsize=4)
    ax.set_yticks(y, labels, fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("diffusion time: episodes to first reach the goal (IQM, 95% CI; lower is better)")
    _save(fig, path)
    return True


def _band_plot(series, path: Path, xlabel: str, ylabel: str, title: str, ylim=None, marker_size=None) -> None:
    """One curve per (label, x, values [runs, points]): the mean over runs and its 95% bootstrap band."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    markers = "osD^vP*X"
    for index, (label, x, values) in enumerate(series):
        low, high = bootstrap_mean_interval(values)
        size = {"ms": marker_size} if marker_size else {}
        ax.plot(x, values.mean(axis=0), marker=markers[index % len(markers)], alpha=0.85, label=label, **size)
        ax.fill_between(x, low, high, alpha=0.2)
    if ylim:
        ax.set_ylim(*ylim)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=8)
    ax.legend(fontsize=7)
    _save(fig, path)


def plot_returns(runs, path: Path, window: int = 1) -> bool:
    """Per method, the episode return against online steps, mean over seeds with a 95% bootstrap band;
    `window` > 1 draws each run's trailing mean over that many episodes (eval.metrics.trailing_mean)."""
    curves = defaultdict(list)
    for run in runs:
        if "return" in run["metrics"]:
            episodes = run["episodes"][0]
            curves[(run["task"], run["preset"], run["method"])].append(
                ([e["env_steps"] for e in episodes], [e["episode_return"] for e in episodes]))
    if not curves:
        return False
    series = []
    for index, ((task, preset, method), seeds) in enumerate(sorted(curves.items())):
        length = min(len(steps) for steps, _ in seeds)
        steps = np.array(seeds[0][0][:length], dtype=np.float64)
        returns = trailing_mean([r[:length] for _, r in seeds], window)
        # curves that coincide (all zeros, say) would hide each other: each method is shifted a little in steps
        shift = (index - (len(curves) - 1) / 2) * 0.01 * (steps[-1] if len(steps) else 0.0)
        series.append((f"{method} ({task}, {preset} preset, {len(returns)} seeds)", steps + shift, returns))
    ylabel = "episode return (steps with the ball below the line)"
    if window > 1:
        ylabel = f"return, mean of the last {window} episodes"
    _band_plot(series, path, "online environment steps", ylabel, "mean over seeds, 95% bootstrap CI",
               marker_size=3 if window > 1 else None)
    return True


def plot_success(runs, path: Path, window: int = 1) -> bool:
    """Per method, the success rate over seeds per episode (an episode succeeds when it earns any reward),
    with a 95% bootstrap band; a run that a stopping rule ended counts as a success from then on (the
    authors' Figure 7e padding), one that ran out of episodes is drawn to its last. `window` > 1 draws
    each run's trailing success rate over that many episodes (10: what the stopping rule reads)."""
    curves = defaultdict(list)
    for run in runs:
        if "success" in run["metrics"]:
            curves[(run["task"], run["preset"], run["method"])].append(run)
    if not curves:
        return False
    series = []
    for index, ((task, preset, method), group) in enumerate(sorted(curves.items())):
        length = max(len(r["metrics"]["success"]) for r in group)
        padded = np.array([np.r_[r["metrics"]["success"], [float(bool(r["metrics"].get("stopped")))] *
                                 (length - len(r["metrics"]["success"]))] for r in group], dtype=np.float64)
        x = np.arange(1, length + 1) + (index - (len(curves) - 1) / 2) * 0.08  # coinciding curves stay apart
        series.append((f"{method} ({task}, {preset} preset, {len(group)} seeds)", x, trailing_mean(padded, window)))
    ylabel = "success rate over seeds (any reward in the episode)"
    if window > 1:
        ylabel = f"success rate of the last {window} episodes"
    _band_plot(series, path, "episode", ylabel,
               "mean over seeds, 95% bootstrap CI; a run stopped by its rule counts as a success after",
               ylim=(-0.05, 1.05), marker_size=3)
    return True


def per_goal_rows(runs: list[dict]) -> list[dict]:
    """One row per (run, goal task): the score behind every diffusion-time mean, with its start and goal."""
    from eval.presets import goal_tasks

    rows, tasks = [], {}
    for run in runs:
        if "diffusion_time" not in run["metrics"]:
            continue
        times = run["metrics"]["diffusion_time"]
        key = (run["task"], run["protocol"], len(times))
        if key not in tasks:  # the protocol fixes the tasks: rebuilt, not stored
            tasks[key] = goal_tasks(*key)
        for index, (time_, ok, (start, goal)) in enumerate(zip(times, run["metrics"]["solved"], tasks[key])):
            rows.append({**_run_fields(run), "goal_index": index, "start": tuple(start), "goal": tuple(goal),
                         "diffusion_time": time_, "solved": ok})
    return rows


def _run_fields(run: dict) -> dict:
    """The columns that name a run in the per-goal, per-episode and per-iteration tables."""
    return {name: run[name] for name in ("task", "protocol", "preset", "method", "seed")}


def _in_method_order(runs: list[dict]) -> list[dict]:
    """Runs ordered as the leaderboard orders methods (METHODS), then by seed."""
    return sorted(runs, key=lambda run: (run["task"], run["protocol"], run["preset"], _method_rank(run["method"]),
                                         run["method"], run["seed"]))


def per_episode_rows(runs: list[dict]) -> list[dict]:
    """One row per online episode of a reward task: the points behind returns.png and the return rows,
    and how many options the episode started and how many of those reached what they aimed for (DSAA: the
    option's target abstract state; 0 and 0 for a flat method)."""
    return [{**_run_fields(run), "episode": index, "env_steps": episode["env_steps"],
             "episode_return": episode["episode_return"], "success": episode["success"],
             "options_run": episode["options_run"], "option_successes": episode["option_successes"]}
            for run in _in_method_order(runs) if "return" in run["metrics"]
            for index, episode in enumerate(run["episodes"][0], start=1)]


def per_iteration_rows(runs: list[dict]) -> list[dict]:
    """One row per exploration iteration of iterative DSAA (from each run's provenance): the data's
    coverage, the balance of its abstract states and the abstract graph's edges, iteration by iteration."""
    return [{**_run_fields(run), **record}
            for run in _in_method_order(runs)
            for record in sorted(run["provenance"].get("pretrain", {}).get("iterations", []),
                                 key=lambda record: record["iteration"])]


def write_rows(rows: list[dict], path: Path) -> None:
    """A CSV of dict rows whose columns are every key, in the order first seen."""
    columns = list(dict.fromkeys(key for row in rows for key in row))
    with path.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)


def plot_per_goal(rows: list[dict], path: Path) -> bool:
    """Every goal's diffusion time per method (log scale; a cross at the cap + 1 marks a goal never reached)."""
    if not rows:
        return False
    plt = _pyplot()
    groups = defaultdict(list)
    for row in rows:
        groups[(row["task"], row["protocol"], row["preset"], row["method"])].append(row)
    keys = sorted(groups, key=lambda k: (k[:3], _method_rank(k[3])))
    jitter = np.random.default_rng(0)  # fixed: the same store gives the same picture
    fig, ax = plt.subplots(figsize=(7, 0.5 * len(keys) + 1.2))
    for y, key in enumerate(keys):
        times = np.array([r["diffusion_time"] for r in groups[key]], dtype=float)
        solved = np.array([r["solved"] for r in groups[key]])
        offsets = y + jitter.uniform(-0.2, 0.2, len(times))
        ax.scatter(times[solved], offsets[solved], s=10, alpha=0.6, color="tab:blue")
        ax.scatter(times[~solved], offsets[~solved], s=18, marker="x", color="tab:red")
        ax.plot([times.mean()] * 2, [y - 0.3, y + 0.3], color="black", lw=2)
    ax.set_xscale("log")
    ax.set_yticks(range(len(keys)), [f"{k[3]}\n{k[0]}/{k[1]}/{k[2]}" for k in keys], fontsize=7)
    ax.invert_yaxis()
    ax.set_xlabel("diffusion time per goal (log; bar: mean; red x: never reached, cap + 1)")
    _save(fig, path)
    return True


def write_html(rows, improvement_rows, pictures: list[str], abstractions: list[str], path: Path,
               focus: str = FOCUS, notes=()) -> None:
    head = "".join(f"<th>{c}</th>" for c in COLUMNS)
    body = "".join("<tr>" + "".join(f"<td>{html.escape(_fmt(r[c]))}</td>" for c in COLUMNS) + "</tr>" for r in rows)
    parts = ["<!doctype html><meta charset='utf-8'><title>dsaa-bench leaderboard</title>",
             "<style>body{font-family:sans-serif}td,th{padding:2px 8px;border-bottom:1px solid #ddd}</style>",
             "<h1>dsaa-bench leaderboard</h1>"]
    parts += [f"<p style='background:#fff3cd;padding:6px'><b>{html.escape(note)}</b></p>" for note in notes]
    parts.append(f"<table><tr>{head}</tr>{body}</table>")
    if improvement_rows:
        caption = html.escape(improvement_caption(focus))
        parts.append(f"<h2>P({focus} better)</h2><p>{caption}</p><table><tr><th>task</th>"
                     "<th>protocol</th><th>preset</th><th>metric</th><th>baseline</th><th>P</th></tr>" + "".join(
                         f"<tr><td>{r['task']}</td><td>{r['protocol']}</td><td>{r['preset']}</td><td>{r['metric']}</td>"
                         f"<td>{r['baseline']}</td><td>{r['p_dsaa_better']:.2f}</td></tr>" for r in improvement_rows)
                     + "</table>")
    for picture in pictures:
        parts.append(f"<figure><img src='{html.escape(picture)}'><figcaption>{html.escape(PICTURE_CAPTIONS[picture])}"
                     "</figcaption></figure>")
    for picture in abstractions:
        folder = Path(picture).parent
        extra = [(name, text) for name, text in (("graph.png", "its abstract graph"), ("poses.png", "poses per state"))
                 if (path.parent / folder / name).exists()]
        links = ", ".join(f"<a href='{html.escape(str(folder / name))}'>{text}</a>" for name, text in extra)
        parts.append(f"<figure><img src='{html.escape(picture)}' width='400'><figcaption>The abstraction of "
                     f"{html.escape(folder.name)} (first seed): each cell or pose coloured by its abstract state"
                     + (f"; {links}" if links else "") + ".</figcaption></figure>")
    videos = sorted(path.parent.glob("videos/*.mp4"))
    if videos:
        parts.append("<h2>Videos</h2><p>Each method's last online episode, first seed:</p><ul>" + "".join(
            f"<li><a href='{html.escape(str(v.relative_to(path.parent)))}'>{html.escape(v.stem)}</a></li>"
            for v in videos) + "</ul>")
    path.write_text("\n".join(parts) + "\n")


PICTURE_CAPTIONS = {
    "diffusion_time.png": "Diffusion time per method: interquartile mean over runs and goals, with its 95% "
                          "stratified-bootstrap interval (lower is better).",
    "diffusion_per_goal.png": "Every goal's diffusion time (log scale); a bar marks the mean, a red cross a goal "
                              "never reached.",
    "returns.png": "Episode return against online environment steps: the mean over seeds and its 95% bootstrap "
                   "interval, one marker per episode; methods are offset a little in steps so that overlapping "
                   "curves stay visible.",
    "success.png": "Success rate per episode (an episode that earned any reward): the mean over seeds and its 95% "
                   "bootstrap interval; a run stopped by the paper protocol's rule counts as a success after it.",
}


def build(runs_dir) -> dict:
    """Rebuilds every export from the store under `runs_dir`, into it; returns the table rows and file paths."""
    return export(load_store(runs_dir), runs_dir)


def export(runs: list[dict], out_dir, focus: str = FOCUS) -> dict:
    """Writes every export of `runs` (one store's, or a pool's) under `out_dir`; returns the rows and paths."""
    runs_dir = Path(out_dir)
    runs_dir.mkdir(parents=True, exist_ok=True)
    rows = table_rows(runs) if runs else []
    improvement_rows = improvements(runs, focus) if runs else []
    notes = seed_count_warnings(runs) + abstraction_warnings(runs)
    write_markdown(rows, improvement_rows, runs_dir / "leaderboard.md", overrides_in(runs), hashes_in(runs), focus,
                   notes, banners(runs))
    write_csv(rows, runs_dir / "leaderboard.csv")
    if improvement_rows:
        write_rows(improvement_rows, runs_dir / "improvements.csv")
    goal_rows = per_goal_rows(runs)
    if goal_rows:
        write_rows([{**row, "start": "%d %d" % row["start"], "goal": "%d %d" % row["goal"]} for row in goal_rows],
                   runs_dir / "per_goal.csv")
    for name, table in (("per_episode.csv", per_episode_rows(runs)), ("per_iteration.csv", per_iteration_rows(runs))):
        if table:
            write_rows(table, runs_dir / name)
    pictures = [name for name, made in (("diffusion_time.png", plot_diffusion(rows, runs_dir / "diffusion_time.png")),
                                        ("diffusion_per_goal.png", plot_per_goal(goal_rows, runs_dir /
                                                                                 "diffusion_per_goal.png")),
                                        ("returns.png", plot_returns(runs, runs_dir / "returns.png")),
                                        ("success.png", plot_success(runs, runs_dir / "success.png"))) if made]
    abstractions = sorted(str(p.relative_to(runs_dir)) for p in runs_dir.glob("abstractions/*/abstraction.png"))
    write_html(rows, improvement_rows, pictures, abstractions, runs_dir / "leaderboard.html", focus,
               banners(runs) + notes)
    return {"rows": rows, "improvements": improvement_rows, "pictures": pictures, "abstractions": abstractions}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m eval.leaderboard",
                                     description="Rebuild the leaderboard files from a results store, or from "
                                                 "several stores and run archives pooled (eval/pooling.py).")
    parser.add_argument("--runs", nargs="+", default=None, metavar="DIR",
                        help="the --out folders of eval.run whose stores to export (default: runs)")
    parser.add_argument("--archives", nargs="+", default=[], metavar="FILE",
                        help="run archives to pool with them (docs/archives/*.jsonl.gz; their runs are named by "
                             "their arm, e.g. dsaa_walk_only)")
    parser.add_argument("--seeds", nargs="+", type=int, default=None, metavar="SEED",
                        help="only these seeds' runs, each of which every method must have (to compare the "
                             "methods on the same seeds)")
    parser.add_argument("--reference", action="store_true",
                        help="pool the committed reference runs (docs/archives) of the pool's tasks, protocols and "
                             "presets: DSAA and the task's baselines at the paper preset, every seed")
    parser.add_argument("--focus", default=None, metavar="METHOD",
                        help=f"the method whose P(better) against each other method is tabled (default {FOCUS})")
    parser.add_argument("--out", default=None,
                        help="where to write (default: the one --runs folder; required to pool several sources)")
    args = parser.parse_args(argv)
    stores = args.runs if args.runs is not None else ([] if args.archives else ["runs"])
    if args.out is None:
        if len(stores) != 1 or args.archives:
            parser.error(f"--out is needed to pool {len(stores) + len(args.archives)} sources "
                         f"({', '.join(stores + args.archives)})")
        if args.seeds is not None:
            parser.error(f"--out is needed to export a selection of seeds ({' '.join(map(str, args.seeds))}): it "
                         f"would go into {stores[0]}, over the whole store's export")
        args.out = stores[0]
    try:
        runs = pooled_runs(stores, args.archives)
        if args.reference:
            from eval.experiments import reference_experiments, reference_runs

            keys = {(run["task"], run["protocol"], run["preset"]) for run in runs}
            found = reference_runs(keys)
            if not found:
                declared = reference_experiments(keys)
                parser.error("--reference: no reference runs of " + ", ".join(f"{t} ({p} protocol, {s} preset)"
                                                                             for t, p, s in sorted(keys)) +
                             ("; declared but not run yet: " + ", ".join(declared) + " (python -m "
                              "eval.experiments run NAME, then archive NAME)" if declared else
                              "; the reference runs are at the paper preset (eval.run --preset paper)"))
            runs = pooled_runs(extra=runs + found)  # the union checked as one sweep; nothing is read again
        if args.seeds is not None:
            runs = pooled_runs(extra=runs, seeds=args.seeds)
    except ValueError as error:
        parser.error(str(error))
    methods = sorted({run["method"] for run in runs})
    if args.focus is not None and runs and args.focus not in methods:
        parser.error(f"--focus {args.focus!r}: the pool has no runs of it; it holds {', '.join(methods)}")
    result = export(runs, args.out, args.focus or FOCUS)
    print((Path(args.out) / "leaderboard.md").read_text(), end="")
    for warning in seed_count_warnings(runs) + abstraction_warnings(runs):
        print(f"warning: {warning}", file=sys.stderr)
    print(f"wrote {args.out}/leaderboard.md, leaderboard.csv, leaderboard.html, "
          f"{', '.join(result['pictures']) or 'no plots'}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
