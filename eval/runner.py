"""One run: (task, method, seed) under a protocol and preset -> one record for the results store.

`execute(spec)` is a plain function of a picklable spec (JSON-friendly but for the method's config
dataclass, built once by `make_specs`), so that a process pool and Ray run the same code and return the
same record; only the driver writes the store. Per run: the seed's reward-free data (the same for every
method), `pretrain`, then `solve` on every task of the protocol; where the budget has no reward-free
data (the arms), `solve` alone, until the protocol's stopping rule or the episode cap.
"""

from __future__ import annotations

import hashlib
import inspect
import json
import platform
import subprocess
import time
from contextlib import contextmanager
from dataclasses import asdict, fields, is_dataclass
from importlib import metadata
from pathlib import Path

import torch
from threadpoolctl import threadpool_limits

import suite
from agents.dsaa.abstraction import picture_abstraction
from agents.base import Method
from agents.dsaa.agent import SEEDINGS, iterative_dsaa
from agents.registry import make_method, method_identity
from eval.metrics import diffusion_time, episodes_to_threshold, exact_diffusion_time, threshold_met
from eval.overrides import apply_all
from eval.overrides import parse as parse_override
from eval.presets import AUTHORS_STOP, Budget, goal_tasks, is_goal_task, scaled_config
from eval.video import LastEpisodeRecorder

#: a video: the first this many steps of the run's last episode (10 s at 30 fps; eval.run --video-steps)
VIDEO_STEPS = 300
#: the last episodes a reward task's final success rate is taken over (the stopping rule's window)
FINAL_WINDOW = 10

PACKAGES = ("dsaa-bench", "mujoco", "torch", "dm-control", "gymnasium", "numpy")


def config_json(config) -> dict:
    """The config as JSON: the payload its hash is taken of, and what a run records.

    A field whose metadata says `omit_at_default` is left out while it keeps its default. Such fields were
    added after results were stored: without them the hash of every earlier config is unchanged, so a store
    filled before the field existed still resumes (and `eval.run` does not refuse it as another config).
    """
    def plain(value):  # dataclasses.asdict, less the omitted fields
        if is_dataclass(value):
            return {f.name: plain(getattr(value, f.name)) for f in fields(value)
                    if not (f.metadata.get("omit_at_default") and getattr(value, f.name) == f.default)}
        if isinstance(value, (list, tuple)):
            return [plain(item) for item in value]
        if isinstance(value, dict):
            return {plain(k): plain(v) for k, v in value.items()}
        return value

    return json.loads(json.dumps(plain(config) if is_dataclass(config) else {}, default=str))


def config_hash(payload: dict) -> str:
    return hashlib.sha256(json.dumps(payload, sort_keys=True).encode()).hexdigest()[:12]


def method_config(method: str, task: str, budget: Budget, overrides: list[str]):
    """The method's config for a run: the paper's defaults, scaled by the preset, then `--set` overrides."""
    config = scaled_config(method, task, budget.training_scale, budget.online_update_scale)
    return apply_all(config, [parse_override(text, (method,)) for text in overrides], method)


def is_iterative(method: str, budget: Budget) -> bool:
    """Whether a run is iterative DSAA (`agents.dsaa.agent.iterative_dsaa`): `make_specs` hashes its seeding and
    `_execute` runs it, so both ask here and cannot disagree."""
    return method == "dsaa" and budget.exploration_iterations > 1


def make_specs(task: str, methods, seeds, protocol: str, preset: str, budget: Budget, out: str,
               video: bool, overrides=(), video_steps: int = VIDEO_STEPS) -> list[dict]:
    """One spec per (method, seed); the goal tasks are fixed by the protocol, not the seed. `overrides`
    (`eval.overrides.Override`s) change settings of their method's config, and so its config hash."""
    tasks = goal_tasks(task, protocol, budget.n_tasks) if is_goal_task(task) else [None]
    # the code's commit as the runs are scheduled: a run that finishes after a later commit was still made by this
    commit = git_commit()
    specs = []
    for method in methods:
        changed = [str(o) for o in overrides if o.method == method]
        built = method_config(method, task, budget, changed)  # once per method: every run of it uses this one
        config = config_json(built)
        payload = {"budget": config_json(budget), "config": config, "tasks": tasks}
        identity = method_identity(method, task)
        if identity:  # a method of your own: its version or source too (built-in hashes stay as they were)
            payload["method"] = identity
        if is_iterative(method, budget):
            # iterative DSAA's seeds changed on 2026-12-17 at an unchanged config (agents.dsaa.agent.iteration_seeds):
            # the hash names the seeding, so a store filled before never resumes as runs of this code
            payload["iteration_seeding"] = SEEDINGS[0]
        for seed in seeds:
            specs.append({"task": task, "method": method, "seed": int(seed), "protocol": protocol, "preset": preset,
                          "budget": asdict(budget), "tasks": tasks, "config": config, "method_config": built,
                          "overrides": changed,
                          "config_hash": config_hash(payload), "out": out,
                          "video": bool(video and seed == seeds[0]), "video_steps": int(video_steps),
                          "git_commit": commit})
    return specs


def provenance(task: str, commit: str | None = None) -> dict:
    """What made a run: package versions, the env, the commit (`commit`, else this code's now), the machine."""
    versions = {}
    for package in PACKAGES:
        try:
            versions[package] = metadata.version(package)
        except metadata.PackageNotFoundError:
            versions[package] = None
    commit = commit or git_commit()
    env_id = suite.gym_id(task)
    return {"versions": versions, "env_id": env_id, "env_version": env_id.rsplit("-v", 1)[-1],
            "git_commit": commit, "python": platform.python_version(), "machine": platform.machine(),
            "cpu": cpu_kind()}


def git_commit() -> str | None:
    """The commit of this code: the one a wheel was built from (setup.py writes eval/_build.py), else git's
    in a clone (an editable install); None where neither is known. The wheel's comes first: an installed
    package may sit inside someone else's git repository."""
    try:
        from eval._build import GIT_COMMIT
        return GIT_COMMIT
    except ImportError:
        pass
    try:
        return subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True, check=True,
                              cwd=Path(__file__).resolve().parent).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None


def cpu_kind() -> dict:
    """The CPU a run computed on: its model name and the instruction set torch's kernels use. A DSAA run on
    the arms repeats bit for bit on the same kind only (docs/results.md, section 5), so a record says which."""
    model = None
    try:
        with open("/proc/cpuinfo") as handle:
            model = next((line.split(":", 1)[1].strip() for line in handle if line.startswith("model name")), None)
    except OSError:  # not Linux
        pass
    return {"model": model or platform.processor() or None, "torch_capability": torch.backends.cpu.get_cpu_capability()}


def execute(spec: dict, progress=None) -> dict:
    """Runs one spec to its end; returns the record (metrics, per-episode logs, config, provenance).

    One thread per run, for torch and for numpy's BLAS alike: sweeps scale by workers, and a record must
    not depend on where it ran (with Ray's one-thread workers beside a pool's many-thread BLAS, the exact
    diffusion time's linear solves differed in the last bits; measured).
    """
    with one_thread():
        return _execute(spec, progress)


@contextmanager
def one_thread():
    """One thread for torch and for numpy's BLAS: every sweep job runs under it (see `execute`)."""
    torch.set_num_threads(1)
    with threadpool_limits(limits=1):
        yield


def _execute(spec: dict, progress) -> dict:
    start = time.perf_counter()
    task, budget = spec["task"], Budget(**spec["budget"])
    config = spec["method_config"]  # the dataclass make_specs built (picklable, for the pool and Ray)
    # goal reaching ends at the goal; reward maximization runs whole episodes earning 1 per step below the
    # line (the paper's Arm2D reward), so its return measures how soon and how stably the ball got there
    env_kwargs = {"max_episode_steps": budget.episode_steps, "terminate_on_success": is_goal_task(task)}
    env = suite.make(task, **env_kwargs)
    data, summary = None, {}
    if is_iterative(spec["method"], budget):
        # iterative DSAA: the same uniform data first (collect is seeded), then its options explore
        method, history = iterative_dsaa(task, budget.exploration_iterations, budget.reward_free_steps, config,
                                         seed=spec["seed"])
        summary = {"iterations": history}
    elif budget.reward_free_steps:
        data = Method.explore(task, budget.reward_free_steps, seed=spec["seed"])
        method = make_method(spec["method"], task, data.obs_space, int(env.action_space.n), spec["seed"], config)
        summary = method.pretrain(data)
    else:  # no reward-free data (the arms): the method learns from the reward from its first step
        method = make_method(spec["method"], task, env.observation_space, int(env.action_space.n), spec["seed"],
                             config)
    episodes, metrics = [], {}
    last_env = env
    if spec["video"]:  # the first seed films its last episode (the final policy), its first video_steps steps
        label = f"{spec['method']}, seed {spec['seed']}"
        frames = spec.get("video_steps", VIDEO_STEPS)
        filmed = suite.make(task, **env_kwargs, render_mode="rgb_array")
        # the last episode; under a stopping rule any episode may be the last, so each one's start is filmed
        # and the latest kept (rendering every episode: the paper protocol's first seed pays for it)
        last = None if budget.stop_threshold is not None and not is_goal_task(task) else budget.n_episodes - 1
        last_env = LastEpisodeRecorder(filmed, last, frames, label)
    if is_goal_task(task):
        times, solved = [], []
        for index, (start_cell, goal) in enumerate(spec["tasks"]):
            options = {"start": tuple(start_cell), "goal": tuple(goal)}
            run_env = last_env if index == len(spec["tasks"]) - 1 else env
            records = method.solve(run_env, budget.n_episodes, options, seed=spec["seed"] * 1000 + index)
            value, ok = diffusion_time([r.success for r in records], budget.n_episodes)
            times.append(value)
            solved.append(ok)
            episodes.append([vars(r) for r in records])
            if progress:
                progress()
        metrics = {"diffusion_time": times, "solved": solved, "exact_diffusion_time": exact_diffusion(method, data)}
    else:
        records = solve_reward_task(method, spec["method"], last_env, budget, spec["seed"])
        episodes.append([vars(r) for r in records])
        metrics = reward_metrics(records, budget)
        if progress:
            progress()
    artifacts = {}
    if spec["video"]:
        try:
            artifacts = _artifacts(spec, method, last_env)
        except Exception as error:  # a failed video or picture never loses the finished run: it says why
            artifacts = {"error": f"{type(error).__name__}: {error}"}
    online = getattr(method, "history", None)  # DSAA's online iterations (agents.dsaa.reward_agent)
    if online:
        summary = {**summary, "online_iterations": online}
    return {"metrics": metrics, "episodes": episodes, "config": spec["config"],
            "provenance": {**provenance(task, spec.get("git_commit")), "artifacts": artifacts,
                           "overrides": spec.get("overrides", []),
                           "pretrain": {k: v for k, v in summary.items() if _jsonable(v)}},
            "wall_seconds": time.perf_counter() - start}


def solve_reward_task(method, name: str, env, budget: Budget, seed: int) -> list:
    """The run's episodes on a reward task: `n_episodes`, or fewer where the protocol's stopping rule holds
    (a method of your own then needs `solve(..., stop=None)`, the `agents.base.Method` protocol)."""
    if budget.stop_threshold is None:
        return method.solve(env, budget.n_episodes, None, seed=seed)
    if "stop" not in inspect.signature(method.solve).parameters:
        raise ValueError(f"method {name!r}: its solve() takes no `stop`, which the paper protocol's stopping rule "
                         "needs (agents.base.Method.solve); run it with --protocol fair")
    threshold = budget.stop_threshold
    return method.solve(env, budget.n_episodes, None, seed=seed,
                        stop=lambda records: threshold_met([r.success for r in records], threshold=threshold))


def reward_metrics(records, budget: Budget) -> dict:
    """A reward task's metrics: returns, per-episode successes (any reward: the authors' criterion), the
    episodes to the authors' threshold (censored: (episodes run + 1, False) when never met), and the
    success rate of the last FINAL_WINDOW episodes run."""
    returns = [r.episode_return for r in records]
    successes = [bool(r.success) for r in records]
    first = next((r.env_steps for r in records if r.success), None)
    threshold = budget.stop_threshold if budget.stop_threshold is not None else AUTHORS_STOP
    episodes, met = episodes_to_threshold(successes, threshold=threshold)
    return {"return": returns, "final_return": returns[-1], "steps_to_first_success": first, "success": successes,
            "episodes_to_threshold": episodes, "threshold_met": met,
            "final_success_rate": float(sum(successes[-FINAL_WINDOW:]) / len(successes[-FINAL_WINDOW:])),
            "online_steps": int(records[-1].env_steps), "stopped": bool(budget.stop_threshold is not None and met)}


def exact_diffusion(method, dataset) -> float | None:
    """Machado's exact diffusion time of a method's primitives plus options, where both are tables.

    The random walk uses the empirical model of the reward-free data, which the method's optional
    `tabular_walk` hook gives with its options' paths (`agents.base.Method`): `random` has primitives only,
    the tabular eigenoptions and successor options add theirs, and methods with learned, stochastic options
    (DSAA, the neural variants) or none (soft Q, contrastive) have no hook and get None.
    """
    walk = method.tabular_walk(dataset) if isinstance(method, Method) else None
    if walk is None:
        return None
    model, paths = walk
    return float(exact_diffusion_time(model, paths))


def _jsonable(value) -> bool:
    try:
        json.dumps(value)
        return True
    except TypeError:
        return False


def _artifacts(spec: dict, method, recorder) -> dict:
    """The first seed's video of its last episode and, for DSAA, its abstraction picture."""
    out = Path(spec["out"])
    name = f"{spec['task']}_{spec['protocol']}_{spec['preset']}_{spec['method']}"
    artifacts = {"video": str(recorder.write(out / "videos" / f"{name}.mp4"))}
    if getattr(method, "abstraction", None) is not None:
        folder = out / "abstractions" / name
        data = getattr(method, "dataset", None)  # iterative DSAA: its last iteration's data
        picture_abstraction(method.abstraction, method.graph, spec["task"], "proprio",
                            data.meta["policy"] if data is not None else "uniform",
                            f"{spec['task']}, {spec['method']}, seed {spec['seed']}", folder, data)
        artifacts["abstraction"] = str(folder / "abstraction.png")
    return artifacts
