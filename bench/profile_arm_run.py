"""Where an arm run's time goes: one DSAA seed and one soft Q seed, timed part by part, one thread.

    python bench/profile_arm_run.py                       # about 6 min on the dev VM
    python bench/profile_arm_run.py --steps 50000 --abstraction-updates 5000 --soft-q-steps 10000

DSAA runs the arms' default loop (agents.dsaa.reward_agent) on arm2d_easy_code for two iterations of `--steps`
steps with `--abstraction-updates` per retraining; soft Q at one update per step (its cost per update; the
arms' `soft_q` makes one every 10 steps) and soft Q on the authors' schedule run `--soft-q-steps` steps each.
Each part's time is exclusive (a part called inside another is the inner one's): env steps, abstraction
updates, option updates (after a retraining and online), acting (phi and the option network on one
observation), soft Q updates and acting, and the rest (Python: the loops, the replay, the graph). Then the
per-unit costs extrapolated to one seed of the paper schedule, beside the compute floor: the FLOPs of its
matrix products at this machine's rate for a 512 x 512 float32 product, measured in the same run."""

from __future__ import annotations

import argparse
import time
from collections import defaultdict
from dataclasses import replace

import torch

import suite
from agents.baselines.flat_soft_q import SoftQAgent, SoftQAgentConfig, authors_config
from agents.common import soft_q_learner
from agents.dsaa import abstract_options, abstraction, reward_agent
from agents.dsaa.agent import DSAAConfig
from suite import _base

TIMES: dict[str, float] = defaultdict(float)
CALLS: dict[str, int] = defaultdict(int)
_STACK: list[list[float]] = []  # per open call: [start, time spent in inner timed calls]


def timed(owner, name: str, part: str):
    """Wraps owner.name so that its exclusive time goes to `part`."""
    original = getattr(owner, name)

    def wrapper(*args, **kwargs):
        _STACK.append([time.perf_counter(), 0.0])
        try:
            return original(*args, **kwargs)
        finally:
            start, inner = _STACK.pop()
            spent = time.perf_counter() - start
            TIMES[part] += spent - inner
            CALLS[part] += 1
            if _STACK:
                _STACK[-1][1] += spent

    setattr(owner, name, wrapper)


def counted(owner, name: str, key: str):
    """Counts the calls of owner.name (their time stays with the timed part that makes them)."""
    original = getattr(owner, name)

    def wrapper(*args, **kwargs):
        CALLS[key] += 1
        return original(*args, **kwargs)

    setattr(owner, name, wrapper)


def instrument() -> None:
    timed(_base.MujocoTaskEnv, "step", "env steps")
    timed(reward_agent, "train_abstraction", "abstraction updates")
    timed(abstract_options.Options, "train", "option updates, after retraining")
    timed(reward_agent.DSAARewardAgent, "_learn", "option updates, online")  # with filing the transitions
    counted(abstract_options.Options, "update", "option update calls")
    timed(abstract_options.Options, "act", "acting: option network")
    timed(abstraction.AbstractionModel, "assign", "acting: phi")
    timed(soft_q_learner.SoftQLearner, "update", "soft Q updates")
    timed(soft_q_learner.SoftQLearner, "act", "acting: soft Q network")


def matmul_rate() -> float:
    """GFLOP/s of a 512 x 512 float32 product on one thread (best of 5 blocks of 50)."""
    a, b = torch.randn(512, 512), torch.randn(512, 512)
    best = float("inf")
    for _ in range(5):
        start = time.perf_counter()
        for _ in range(50):
            a @ b
        best = min(best, (time.perf_counter() - start) / 50)
    return 2 * 512**3 / best / 1e9


def macs(widths) -> int:
    return sum(a * b for a, b in zip(widths[:-1], widths[1:]))


def run(label: str, fn) -> float:
    TIMES.clear()
    CALLS.clear()
    start = time.perf_counter()
    fn()
    total = time.perf_counter() - start
    print(f"\n{label}: {total:.1f} s")
    print("| part | s | share | calls | ms per call |\n|---|---|---|---|---|")
    if CALLS.get("option update calls"):
        print(f"({CALLS['option update calls']:,} option updates in all)")
    for part, seconds in sorted(TIMES.items(), key=lambda item: -item[1]):
        print(f"| {part} | {seconds:.1f} | {100 * seconds / total:.0f}% | {CALLS[part]:,} | "
              f"{1000 * seconds / CALLS[part]:.3f} |")
    rest = total - sum(TIMES.values())
    print(f"| the rest (Python) | {rest:.1f} | {100 * rest / total:.0f}% | | |")
    return total


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python bench/profile_arm_run.py", description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=25_000, help="DSAA's steps per iteration, soft Q's steps")
    parser.add_argument("--abstraction-updates", type=int, default=2_000, help="per DSAA retraining")
    parser.add_argument("--soft-q-steps", type=int, default=5_000, help="soft Q's steps (one update each)")
    args = parser.parse_args(argv)
    torch.set_num_threads(1)
    instrument()
    task = "arm2d_easy_code"
    env = suite.make(task, max_episode_steps=5000, terminate_on_success=False)
    n_actions = int(env.action_space.n)
    config = DSAAConfig.for_task(task)
    config = replace(config, abstraction=replace(config.abstraction, n_updates=args.abstraction_updates),
                     walk=replace(config.walk, iteration_steps=args.steps))
    # two iterations and the first episode of a third, so that both retrainings happen (each is made as the
    # episode after its iteration starts)
    episodes = 2 * max(1, args.steps // 5000) + 1
    agent = reward_agent.DSAARewardAgent(env.observation_space, n_actions, 0, config)
    run(f"DSAA, 2 iterations of {args.steps:,} steps and one episode",
        lambda: agent.solve(env, episodes, None, seed=0))
    dsaa = dict(TIMES), dict(CALLS)
    soft_episodes = max(1, args.soft_q_steps // 5000)
    run(f"soft Q, {soft_episodes * 5000:,} steps, one update per step", lambda: SoftQAgent(
        env.observation_space, n_actions, 0, SoftQAgentConfig()).solve(env, soft_episodes, None, seed=0))
    soft = dict(TIMES), dict(CALLS)
    run(f"soft Q (the authors' schedule), {soft_episodes * 5000:,} steps", lambda: SoftQAgent(
        env.observation_space, n_actions, 0, authors_config(task)).solve(env, soft_episodes, None, seed=0))

    rate = matmul_rate()
    per = lambda times, calls, part: times.get(part, 0.0) / max(1, calls.get(part, 0))  # noqa: E731
    retrainings = len(agent.history)  # the agent's own record of its retrainings
    per_abstraction_update = dsaa[0]["abstraction updates"] / (retrainings * args.abstraction_updates)
    paper = DSAAConfig.for_task(task)
    iterations, steps = 10, 1_000_000  # the paper protocol's cap: 200 episodes, 10 retrainings at most
    counts = {"env steps": steps, "abstraction updates": iterations * paper.abstraction.n_updates,
              "option updates, after retraining": iterations * paper.options.n_updates,
              "option updates, online": int(steps * paper.walk.option_updates_per_step)}
    obs = int(env.observation_space.shape[0])
    n = paper.abstraction.n_states
    phi = macs([obs, *paper.abstraction.phi_hidden, n])
    psi = macs([n, *paper.abstraction.psi_hidden, n])
    option = macs([obs + n, *paper.options.soft_q.hidden, n * n_actions])
    # forward with gradient, the no-gradient target, and a backward of twice the forward's products
    flops = {"abstraction updates": 2 * paper.abstraction.batch_size * (4 * (phi + psi)),
             "option updates, after retraining": 2 * paper.options.soft_q.batch_size * 4 * option,
             "option updates, online": 2 * paper.options.soft_q.batch_size * 4 * option}
    unit = {"env steps": per(*dsaa, "env steps"), "abstraction updates": per_abstraction_update,
            "option updates, after retraining": dsaa[0]["option updates, after retraining"] /
            max(1, retrainings * paper.options.n_updates),
            "option updates, online": dsaa[0]["option updates, online"] /
            max(1, dsaa[1]["option update calls"] - retrainings * paper.options.n_updates)}
    print(f"\nOne DSAA seed of the paper protocol at its cap (200 episodes, 10 retrainings), one thread; "
          f"matmul rate {rate:.0f} GFLOP/s (512 x 512, float32):")
    print("| part | count | ms each | minutes | floor, minutes |\n|---|---|---|---|---|")
    for part, count in counts.items():
        floor = f"{count * flops[part] / (rate * 1e9) / 60:.1f}" if part in flops else "-"
        print(f"| {part} | {count:,} | {1000 * unit[part]:.2f} | {count * unit[part] / 60:.1f} | {floor} |")
    acting = per(*dsaa, "acting: option network") + 2 * per(*dsaa, "acting: phi")
    print(f"| acting (option network and phi twice a step) | {steps:,} | {1000 * acting:.3f} | "
          f"{steps * acting / 60:.1f} | - |")
    soft_unit = per(*soft, "soft Q updates")
    print(f"\nsoft Q (one update per step) over the same 1M steps: {1_000_000 * soft_unit / 60:.0f} min of updates "
          f"({1000 * soft_unit:.2f} ms each); at the arms' default of one every 10 steps (`soft_q`): "
          f"{100_000 * soft_unit / 60:.0f} min")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
