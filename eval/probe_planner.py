"""Why DSAA on the arms does not keep a reward it found: its planner's route to the reward, from inside.

    python -m eval.probe_planner --out runs/experiments/planner_route --experiment figure7e_hard \
        --seeds 3,9 --episodes 80 --variants "as_run;first:dsaa.walk.reward_credit=first"

While an episode has earned nothing and some (abstract state, abstract action) pair collected reward in
this iteration, DSAA's planner heads for the pair that collected most: a path on the graph to the pair's
source, then the pair's own action (`DSAARewardAgent.toward_reward`). This probe repeats the `dsaa` arm's
runs of `--experiment` on `--seeds` for their first `--episodes` episodes (the first 20 of uniform random
actions, a retraining every 20 after them), with the arm's config changed by each variant's `--set`
overrides, through an agent that also writes down, per episode with options, what the planner did
(`PlannerWatchedDSAA`). It only counts: it draws no random number and runs nothing of its own, so the run
is the arm's run. Rows, one per episode with options:

| column | what |
|---|---|
| `episode`, `iteration` | the episode's index (from 0) and the retrainings before it |
| `episode_return`, `success` | its task reward and whether it earned any |
| `planning` | whether some pair had collected reward in this iteration when the episode began |
| `pair`, `pair_reward` | that pair [source, action] and the reward it had collected (None, 0 when not planning) |
| `route_options`, `route_reached` | the planner's options toward the source, and those that reached their target |
| `no_path` | the planner's choices that found no path to the source (the lazy walk chose instead) |
| `at_source`, `pair_paid` | the times the pair's own action ran from its source, and those that earned reward |
| `first_reward` | which choice's abstract action earned the episode's first reward: `pair`, `route` (an option on \
the way to the source), `walk` (the SMDP values or the lazy walk), or None |

Writes OUT/planner_route_VARIANT_seedSEED.json per variant and seed (its rows, with the variant's name and
overrides).
"""

from __future__ import annotations

import argparse

from agents.base import succeeded
from agents.dsaa.reward_agent import DSAARewardAgent
from eval import probe_cli

EXPERIMENT = "figure7e_hard"  # the paper protocol on the authors' hard line, where DSAA misses on some seeds
CHOICES = ("pair", "route", "walk")


class PlannerWatchedDSAA(DSAARewardAgent):
    """DSAA's reward agent that writes down its planner's choices, one row per episode with options (`rows`)."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.rows: list[dict] = []
        self._episodes = 0
        self._row: dict | None = None
        self._choice = "walk"  # which part of `choose` made the latest choice
        self._reached = False  # whether the latest abstract action ended in its target

    def _episode(self, env, obs, info):
        self._row = None
        record = super()._episode(env, obs, info)
        if self._row is not None:  # an episode of abstract actions (a retraining, if due, came first)
            self.rows.append({"episode": self._episodes, "iteration": len(self.history),
                              "episode_return": record.episode_return, "success": succeeded(record), **self._row})
        self._episodes += 1
        return record

    def _abstract_episode(self, env, obs, info):
        planning = self.plans_to_reward()
        self._row = {"planning": bool(planning), "pair": list(self.rewarded_pair()) if planning else None,
                     "pair_reward": float(self.rewarding.max()) if planning else 0.0, "route_options": 0,
                     "route_reached": 0, "no_path": 0, "at_source": 0, "pair_paid": 0, "first_reward": None}
        return super()._abstract_episode(env, obs, info)

    def choose(self, state: int, earned: float = 0.0) -> int:
        self._choice = "walk"
        return super().choose(state, earned)

    def toward_reward(self, state: int) -> int | None:
        choice = super().toward_reward(state)
        if choice is None:
            self._row["no_path"] += 1
        else:
            self._choice = "pair" if state == self.rewarded_pair()[0] else "route"
        return choice

    def smdp_update(self, state: int, target: int, run, next_state: int) -> None:
        super().smdp_update(state, target, run, next_state)
        self._reached = next_state == target

    def credit(self, state: int, target: int, reward: float, earned: float) -> None:
        super().credit(state, target, reward, earned)
        row = self._row
        if self._choice == "route":
            row["route_options"] += 1
            row["route_reached"] += int(self._reached)
        elif self._choice == "pair":
            row["at_source"] += 1
            row["pair_paid"] += int(reward > 0)
        if earned <= 0 and reward > 0:
            row["first_reward"] = self._choice


def probe(seeds, episodes: int, sets: tuple[str, ...] = (), experiment: str = EXPERIMENT) -> list[dict]:
    """The dsaa arm of `experiment` repeated through PlannerWatchedDSAA (`probe_cli.repeat_dsaa_runs`)."""
    def watch(env, seed, config):
        return PlannerWatchedDSAA(env.observation_space, int(env.action_space.n), seed, config), env

    return probe_cli.repeat_dsaa_runs(seeds, episodes, sets, experiment, watch)


def make_parser() -> argparse.ArgumentParser:
    """The command line (its --experiment choices: the runnable arm experiments with a dsaa arm)."""
    parser = argparse.ArgumentParser(prog="python -m eval.probe_planner", description=__doc__.split("\n\n")[0])
    probe_cli.add_experiment_arguments(parser, EXPERIMENT, 80, "the 20 uniform random ones of the first iteration, "
                                       "then three iterations with options")
    probe_cli.add_arm_arguments(parser, "dsaa", "3,9", "as_run;first:dsaa.walk.reward_credit=first",
                                "planner_route_VARIANT_seedSEED.json")
    return parser


def main(argv=None) -> int:
    return probe_cli.run_dsaa_probe(make_parser(), argv, "planner_route", probe, lambda row: (
        f"episode {row['episode']}: return {row['episode_return']:.0f}, pair {row['pair']}, "
        f"route {row['route_reached']}/{row['route_options']}, no path {row['no_path']}, "
        f"pair paid {row['pair_paid']}/{row['at_source']}, first reward by {row['first_reward']}"))


if __name__ == "__main__":
    raise SystemExit(main())
