"""Why soft Q finds the reward on the arms and loses it again: its fair-protocol runs, seen from inside.

    python -m eval.probe_soft_q --out runs/experiments/soft_q_reward_loss \
        --variants "gamma_0.999:soft_q.learner.gamma=0.999;gamma_0.99:soft_q.learner.gamma=0.99"

Under the fair protocol (`reward_arm2d_easy_code`) soft Q with gamma 0.999 held the ball below the line for
whole episodes, tens of them in a row, and then stopped earning anything. This probe repeats the soft_q
arm's runs of `--seeds` for their first `--episodes` episodes, with the arm's config (changed by each
variant's `--set` overrides) and seeds, through a learner that also writes down, per episode, what it held
(`WatchedLearner`): nothing it adds draws a random number or touches a float the run uses, so the repeat
of an archived run is that run, episode for episode (the report checks the returns against the archive).
Per episode:

| column | what |
|---|---|
| `episode_return` | the task reward earned (1 per step with the ball below the line) |
| `start_value` | the soft value V(s0) = alpha logsumexp(Q(s0, .) / alpha) of the episode's first observation |
| `start_entropy` | the Boltzmann policy's entropy at s0, in nats (uniform over 6 actions: 1.79) |
| `mean_value` | V over the episode's observations |
| `mean_entropy` | the policy's entropy over the episode's observations |
| `td_loss` | the mean squared TD error of the episode's updates |
| `replay_rewarded` | the share of the replay's transitions with reward at the episode's end |
| `replay_size` | the transitions the replay holds then |

Writes OUT/soft_q_episodes_VARIANT.json per variant (one row per seed and episode, with the variant's
name and overrides) and prints the rows where a run's success changes, the points that matter.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import torch

from agents.baselines.flat_soft_q import SoftQAgent
from agents.common.soft_q_learner import SoftQLearner, soft_policy, soft_value
from eval import probe_cli

TASK = probe_cli.TASK  # the task whose fair-protocol soft Q runs are archived (reward_arm2d_easy_code)


class WatchedLearner(SoftQLearner):
    """A SoftQLearner that keeps the Q-values it acted on, the rewards it stored and its TD losses."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.seen_q: list[torch.Tensor] = []
        self.losses: list[float] = []

    def q_values(self, obs) -> torch.Tensor:
        q = super().q_values(obs)
        self.seen_q.append(q)
        return q

    def update(self) -> float:
        loss = super().update()
        self.losses.append(loss)
        return loss

    def episode_row(self) -> dict:
        """The watched numbers of the episode since the last call (and forgets them)."""
        alpha = self.config.alpha
        q = torch.stack(self.seen_q)
        value = soft_value(q, alpha)
        p = soft_policy(q, alpha)
        entropy = -(p * torch.log(p.clamp_min(1e-30))).sum(-1)
        rewards = self.buffer.contents()["reward"]
        row = {"start_value": float(value[0]), "start_entropy": float(entropy[0]),
               "mean_value": float(value.mean()), "mean_entropy": float(entropy.mean()),
               "td_loss": float(np.mean(self.losses)) if self.losses else None,
               "replay_rewarded": float(np.mean(rewards > 0)), "replay_size": int(len(rewards))}
        self.seen_q, self.losses = [], []
        return row


class WatchedSoftQ(SoftQAgent):
    """Soft Q on a WatchedLearner, one row of its numbers per episode in `rows`."""

    learner_class = WatchedLearner

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.rows: list[dict] = []

    def begin_task(self, info: dict) -> None:  # at each reset: the episode before it has ended
        super().begin_task(info)
        if self.learner.seen_q:
            self.rows.append(self.learner.episode_row())

    def solve(self, *args, **kwargs):
        records = super().solve(*args, **kwargs)
        self.rows.append(self.learner.episode_row())
        return records


def watch(env, config, seed: int, episodes: int) -> tuple[list, WatchedSoftQ]:
    """Soft Q with `config` on `env` for `episodes` episodes from `seed`, as eval.runner runs it (one
    thread): its records, and the agent whose `rows` hold one row of watched numbers per episode."""
    from eval.runner import one_thread

    agent = WatchedSoftQ(env.observation_space, int(env.action_space.n), seed, config)
    with one_thread():
        records = agent.solve(env, episodes, None, seed=seed)
    return records, agent


def probe(seeds, episodes: int, sets: tuple[str, ...] = ()) -> list[dict]:
    """The soft_q arm of reward_TASK, seed by seed, with its config and env as the experiment runs them
    (`sets`: eval.run's `--set soft_q.FIELD=VALUE` overrides, for a variant of it)."""
    rows = []
    for seed in seeds:
        spec, env = probe_cli.arm_run("soft_q", sets, seed)
        records, agent = watch(env, spec["method_config"], seed, episodes)
        for index, (record, numbers) in enumerate(zip(records, agent.rows, strict=True)):
            rows.append({"seed": seed, "episode": index, "episode_return": record.episode_return,
                         "success": record.success, **numbers})
    return rows


def value_bound(config) -> float:
    """The largest soft value any policy can have on the arms: reward at most 1 a step plus the entropy
    bonus at most alpha log |A|, discounted: (1 + alpha log 6) / (1 - gamma). A V above it is no return."""
    learner = config.learner
    return (1 + learner.alpha * float(np.log(6))) / (1 - learner.gamma)


def changes(rows: list[dict]) -> list[dict]:
    """The rows where a seed's success differs from its episode before (and each seed's first row)."""
    return [row for i, row in enumerate(rows)
            if i == 0 or row["seed"] != rows[i - 1]["seed"] or row["success"] != rows[i - 1]["success"]]


COLUMNS = ("seed", "episode", "episode_return", "start_value", "start_entropy", "mean_value", "mean_entropy",
           "td_loss", "replay_rewarded")


def markdown(rows: list[dict]) -> str:
    def cell(value):
        return "-" if value is None else f"{value:.3g}" if isinstance(value, float) else str(value)
    lines = ["| " + " | ".join(COLUMNS) + " |", "|" + "---|" * len(COLUMNS)]
    return "\n".join(lines + ["| " + " | ".join(cell(row[c]) for c in COLUMNS) + " |" for row in rows])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m eval.probe_soft_q", description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=60,
                        help="the first episodes of each run to repeat (default 60; the fair protocol runs 200)")
    probe_cli.add_arm_arguments(parser, "soft_q", "0,1", "as_run;gamma_0.99:soft_q.learner.gamma=0.99",
                                "soft_q_episodes_VARIANT.json")
    args = parser.parse_args(argv)
    if args.episodes < 1:
        parser.error(f"--episodes must be a positive integer, got {args.episodes}")
    seeds, variants = probe_cli.parse_arm_arguments(parser, args, "soft_q", TASK)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name, sets in variants.items():
        rows = [{"variant": name, "overrides": " ".join(sets), **row} for row in probe(seeds, args.episodes, sets)]
        (out / f"soft_q_episodes_{name}.json").write_text(json.dumps(rows, indent=1) + "\n")
        print(f"{name} ({' '.join(sets) or 'the arm as run'}): the episodes where success changes")
        print(markdown(changes(rows)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
