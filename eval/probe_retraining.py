"""What DSAA on the arms retrains its abstraction on, and how many abstract states the retraining leaves.

    python -m eval.probe_retraining --out runs/experiments/retraining_data --experiment figure7e_hard \
        --seeds 5,9 --episodes 41 \
        --variants "as_run;huber:dsaa.options.loss=huber;self_loop_random:dsaa.walk.self_loop=random"

Between its online iterations DSAA retrains its abstraction on the latest transitions (`DSAARewardAgent.
retrain`). The first retraining learns from the uniform random actions of the first iteration; every later
one from what the options did. This probe repeats the `dsaa` arm's runs of `--experiment` on `--seeds` for
their first `--episodes` episodes (a retraining at the start of episodes 20, 40, ...), with the arm's
config changed by each variant's `--set` overrides, and writes down, per retraining, how the arm moved in
the iteration it learns from (the env's `info["move"]`: how many moves the arm refused at a joint limit)
and how many abstract states label that data: the new abstraction's, as the run trains it, and the first
abstraction's, had it been kept (the arm `dsaa_first_abstraction` keeps it). It only counts and labels:
it draws no random number, so the run is the arm's run. Rows, one per retraining:

| column | what |
|---|---|
| `iteration`, `online_steps` | the retraining's index (from 1) and the environment steps before it |
| `steps`, `joint_limit_moves`, `self_contact_moves` | the steps of the iteration just ended, and the moves \
among them that the arm refused at a joint limit or for self-contact |
| `transitions`, `rewarded_transitions` | the data retrained on (the latest transitions) and those rewarded |
| `states_used`, `balance` | the retrained abstraction's abstract states on that data, and its balance |
| `first_states_used`, `first_balance` | the same for the first retraining's abstraction on that data |

Writes OUT/retraining_data_VARIANT_seedSEED.json per variant and seed (its rows, with the variant's name and
overrides).
"""

from __future__ import annotations

import argparse
from collections import Counter

import gymnasium as gym
import numpy as np

from agents.dsaa.abstraction import balance
from agents.dsaa.reward_agent import DSAARewardAgent
from eval import probe_cli

EXPERIMENT = "figure7e_hard"  # the paper protocol on the authors' hard line, where DSAA misses on some seeds


class MoveCounter(gym.Wrapper):
    """Counts the arm's move outcomes (`info["move"]`) of every step; the env and its results are unchanged."""

    def __init__(self, env):
        super().__init__(env)
        self.moves: Counter = Counter()

    def step(self, action):
        result = super().step(action)
        self.moves[result[4]["move"]] += 1
        return result


class RetrainingWatchedDSAA(DSAARewardAgent):
    """DSAA's reward agent that writes down each retraining's data and abstractions (`rows`); `moves` is the
    MoveCounter of the env it runs in."""

    def __init__(self, *args, moves: MoveCounter, **kwargs):
        super().__init__(*args, **kwargs)
        self.moves = moves
        self.rows: list[dict] = []
        self._first = None  # the first retraining's abstraction

    def retrain(self) -> dict:
        steps, moves = self.online_steps - self.retrained_at, dict(self.moves.moves)
        self.moves.moves.clear()
        entry = super().retrain()
        if self._first is None:
            self._first = self.abstraction
        obs = self.replay.contents()["obs"]
        first = self._first.assign(obs)
        n = self.config.abstraction.n_states
        self.rows.append({"iteration": entry["iteration"], "online_steps": entry["online_steps"], "steps": steps,
                          "joint_limit_moves": moves.get("joint_limit", 0),
                          "self_contact_moves": moves.get("self_contact", 0),
                          "transitions": entry["transitions"], "rewarded_transitions": entry["rewarded_transitions"],
                          "states_used": entry["states_used"], "balance": entry["balance"],
                          "first_states_used": int(len(np.unique(first))), "first_balance": balance(first, n)})
        return entry


def probe(seeds, episodes: int, sets: tuple[str, ...] = (), experiment: str = EXPERIMENT) -> list[dict]:
    """The dsaa arm of `experiment` repeated through RetrainingWatchedDSAA in a MoveCounter
    (`probe_cli.repeat_dsaa_runs`)."""
    def watch(env, seed, config):
        env = MoveCounter(env)
        return RetrainingWatchedDSAA(env.observation_space, int(env.action_space.n), seed, config, moves=env), env

    return probe_cli.repeat_dsaa_runs(seeds, episodes, sets, experiment, watch)


def make_parser() -> argparse.ArgumentParser:
    """The command line (its --experiment choices: the runnable arm experiments with a dsaa arm)."""
    parser = argparse.ArgumentParser(prog="python -m eval.probe_retraining", description=__doc__.split("\n\n")[0])
    probe_cli.add_experiment_arguments(parser, EXPERIMENT, 41, "the 20 uniform random ones, 20 with options, and "
                                       "the retraining before episode 41")
    probe_cli.add_arm_arguments(parser, "dsaa", "5,9", "as_run;keep:dsaa.walk.keep_abstraction=true",
                                "retraining_data_VARIANT_seedSEED.json")
    return parser


def main(argv=None) -> int:
    return probe_cli.run_dsaa_probe(make_parser(), argv, "retraining_data", probe, lambda row: (
        f"retraining {row['iteration']}: {row['joint_limit_moves']} of {row['steps']} moves refused at a joint "
        f"limit; states used {row['states_used']} (first abstraction: {row['first_states_used']}), balance "
        f"{row['balance']:.2f} ({row['first_balance']:.2f})"))


if __name__ == "__main__":
    raise SystemExit(main())
