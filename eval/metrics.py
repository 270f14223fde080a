"""The numbers the leaderboard reports.

- Diffusion time (the paper's Table 1): the 1-based index of the first episode of a task that reaches
  the goal. A task never solved within its `cap` episodes is censored: it scores `cap + 1` and is
  counted as unsolved, so that a mean over tasks never hides a failure.
- Aggregates over runs: mean and population std (what the paper reports), and the interquartile mean
  with a 95% stratified-bootstrap confidence interval (rliable; Agarwal et al. 2021). Diffusion time
  is lower-is-better: the IQM and its interval are of the times themselves (an order statistic does
  not care about direction), and the probability of improvement P(X better than Y) is computed by
  rliable on the negated times, so that rliable's higher-is-better convention holds; on returns it is
  computed as it is. Return curves get a percentile-bootstrap interval of the mean over seeds, episode
  by episode.
- Machado's exact diffusion time (`exact_diffusion_time`): the expected number of steps between two
  states under a random walk that picks uniformly among the primitive actions and the options
  available, averaged over all ordered pairs of distinct states; solved in closed form.
- The authors' Arm2D protocol (Figure 7e): a run stops once its last `window` episodes succeed more
  often than `threshold` (`episodes_to_threshold`, censored at the cap like the diffusion time), and the
  figure's curve is the success rate over seeds per episode index with a stopped seed counted as a
  success from then on (`success_curves`, which also gives the unpadded rate over the seeds still
  running).
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass

import numpy as np
from rliable import library as rly
from rliable import metrics as rly_metrics

BOOTSTRAP_REPS = 2000  # rliable's default is 50k; 2k keeps a leaderboard rebuild under a second


def diffusion_time(successes, cap: int) -> tuple[int, bool]:
    """(1-based index of the first success, solved?) over the first `cap` episodes; unsolved: (cap + 1, False)."""
    if cap < 1:
        raise ValueError(f"cap must be a positive integer, got {cap!r}")
    for index, success in enumerate(list(successes)[:cap], start=1):
        if success:
            return index, True
    return cap + 1, False


def episodes_to_threshold(successes, window: int = 10, threshold: float = 0.7) -> tuple[int, bool]:
    """(episodes run when the stopping rule first held, reached?): the rule of the authors' Arm2D loops,
    more than `window` episodes and a success rate over the last `window` strictly above `threshold`
    (DSAA 0.7, their soft Q 0.75). A run that never met it is censored: (its episodes + 1, False)."""
    if window < 1 or not 0 <= threshold < 1:
        raise ValueError(f"window must be a positive integer and threshold in [0, 1), got {window!r} and "
                         f"{threshold!r}")
    successes = [bool(s) for s in successes]
    for count in range(window + 1, len(successes) + 1):
        if np.mean(successes[count - window:count]) > threshold:
            return count, True
    return len(successes) + 1, False


def threshold_met(successes, window: int = 10, threshold: float = 0.7) -> bool:
    """Whether the authors' stopping rule holds after the last of `successes` (see episodes_to_threshold):
    more than `window` episodes, and a success rate over the last `window` strictly above `threshold`."""
    return len(successes) > window and float(np.mean([bool(s) for s in successes[-window:]])) > threshold


def trailing_mean(values, window: int) -> np.ndarray:
    """Per row of `values` [runs, episodes], the mean of the last `window` episodes up to each one (of
    all episodes so far for the first window - 1): with window 10 on successes, the rate the authors'
    stopping rule reads at every episode."""
    if not isinstance(window, int) or window < 1:
        raise ValueError(f"window must be a positive integer, got {window!r}")
    values = np.asarray(values, dtype=np.float64)
    sums = np.cumsum(values, axis=-1)
    sums[..., window:] = sums[..., window:] - sums[..., :-window]
    counts = np.minimum(np.arange(1, values.shape[-1] + 1), window)
    return sums / counts


def success_curves(runs, length: int, stopped=None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(padded, unpadded, running) per episode index 1..length over runs of per-episode successes.

    padded: the success rate over all runs, a run that `stopped` (default: every run, as the authors'
    runs each ended at their stopping rule or their cap) counted as a success after its last episode, a
    run that did not counted as a failure there; unpadded: the rate over the runs still running at that
    index (NaN where none is); running: how many runs are.
    """
    if length < 1 or not runs:
        raise ValueError(f"success_curves needs runs and a positive length, got {len(runs)} runs, {length!r}")
    stopped = [True] * len(runs) if stopped is None else list(stopped)
    padded = np.zeros((len(runs), length))
    alive = np.zeros((len(runs), length), dtype=bool)
    for row, (episodes, done) in enumerate(zip(runs, stopped)):
        episodes = np.asarray(episodes[:length], dtype=float)
        padded[row, :len(episodes)] = episodes
        padded[row, len(episodes):] = 1.0 if done else 0.0
        alive[row, :len(episodes)] = True
    running = alive.sum(axis=0)
    with np.errstate(invalid="ignore", divide="ignore"):
        unpadded = np.where(running > 0, (padded * alive).sum(axis=0) / np.maximum(running, 1), np.nan)
    return padded.mean(axis=0), unpadded, running


@dataclass(frozen=True)
class Summary:
    n: int
    mean: float
    std: float
    iqm: float
    ci_low: float
    ci_high: float


_SUMMARIES: dict[tuple, Summary] = {}  # summarize is a pure function of (scores, seed), and a bootstrap costs ~1 s


def summarize(scores, seed: int = 0) -> Summary:
    """Mean, population std, IQM and its 95% stratified-bootstrap CI of one method's scores.

    `scores` is [runs, tasks] (or [runs] for one task): rliable resamples runs within each task.
    """
    scores = np.asarray(scores, dtype=np.float64)
    if scores.ndim == 1:
        scores = scores[:, None]
    if scores.size == 0:
        raise ValueError("no scores to summarize")
    key = (scores.shape, scores.tobytes(), seed)
    if key not in _SUMMARIES:
        _SUMMARIES[key] = _summarize(scores, seed)
    return _SUMMARIES[key]


def _summarize(scores: np.ndarray, seed: int) -> Summary:
    # rliable 1.2's StratifiedBootstrap draws its indices from numpy's global generator (np.random.choice)
    # whatever random_state says (measured: two calls with the same RandomState gave different CIs). So the
    # global state is seeded here and restored afterwards: the interval is a function of `seed` alone.
    saved = np.random.get_state()
    try:
        np.random.seed(seed)
        with warnings.catch_warnings():  # rliable hands arch a RandomState, which arch now calls deprecated
            warnings.simplefilter("ignore", FutureWarning)
            point, interval = rly.get_interval_estimates(
                {"m": scores}, lambda x: np.array([rly_metrics.aggregate_iqm(x)]), reps=BOOTSTRAP_REPS,
                random_state=np.random.RandomState(seed))
    finally:
        np.random.set_state(saved)
    return Summary(n=int(scores.size), mean=float(scores.mean()), std=float(scores.std()),
                   iqm=float(point["m"][0]), ci_low=float(interval["m"][0, 0]), ci_high=float(interval["m"][1, 0]))


def bootstrap_mean_interval(values, seed: int = 0, reps: int = BOOTSTRAP_REPS) -> tuple[np.ndarray, np.ndarray]:
    """95% percentile-bootstrap interval of the mean over runs, per column of a [runs, points] array.

    For return curves: unlike mean +- 1.96 std / sqrt(n), the interval stays inside the values observed
    (a curve of non-negative returns never gets a band below 0), and it is a function of `seed` alone.
    """
    values = np.asarray(values, dtype=np.float64)
    if values.ndim == 1:
        values = values[:, None]
    if values.shape[0] == 0:
        raise ValueError("no runs to bootstrap")
    rows = np.random.default_rng(seed).integers(0, values.shape[0], size=(reps, values.shape[0]))
    means = values[rows].mean(axis=1)  # [reps, points]
    return np.percentile(means, 2.5, axis=0), np.percentile(means, 97.5, axis=0)


def probability_of_improvement(scores_x, scores_y, *, lower_is_better: bool) -> float:
    """P(a run of X scores better than a run of Y), ties counting half, averaged over tasks.

    Arrays are [runs, tasks]. rliable's estimator counts higher as better, so lower-is-better scores
    (diffusion times) are negated first; returns are passed as they are. The direction is a required
    argument because getting it wrong silently reports 1 - P.
    """
    x, y = (np.asarray(s, dtype=np.float64) for s in (scores_x, scores_y))
    x, y = (a[:, None] if a.ndim == 1 else a for a in (x, y))
    sign = -1.0 if lower_is_better else 1.0
    return float(rly_metrics.probability_of_improvement(sign * x, sign * y))


def exact_diffusion_time(model: np.ndarray, option_paths: list[list[list[int]]] | None = None) -> float:
    """Machado's diffusion time of a tabular MDP, in primitive steps.

    model[s, a]: the successor of a in s (-1: not available). option_paths[s]: for each option
    available in s, the states it visits until it terminates (excluding s). The walk picks uniformly
    among the available primitives and options; an option costs its length, and reaching the goal
    partway through an option counts there. For each goal g the expected hitting times h solve
    h(s) = sum_c (cost_c(s) + h(next_c(s))) / |choices(s)|, h(g) = 0.
    """
    n = len(model)
    option_paths = option_paths or [[] for _ in range(n)]
    total = 0.0
    for goal in range(n):
        matrix = np.eye(n)
        cost = np.zeros(n)
        for s in range(n):
            if s == goal:
                continue
            choices = [([int(t)], 1) for t in model[s] if t >= 0]
            choices += [(path, len(path)) for path in option_paths[s] if path]
            for path, length in choices:
                weight = 1.0 / len(choices)
                if goal in path:  # reached on the way: the walk stops there
                    cost[s] += weight * (path.index(goal) + 1)
                else:
                    cost[s] += weight * length
                    matrix[s, path[-1]] -= weight
        hitting = np.linalg.solve(matrix, cost)
        total += hitting.sum()  # h(goal) = 0
    return total / (n * (n - 1))
