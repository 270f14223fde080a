"""Whether DSAA's options on the arms still reach their targets once it found the reward: its runs, from inside.

    python -m eval.probe_options --out runs/experiments/option_reach --seeds 0,3 --episodes 60 \
        --variants "x400;x1:dsaa.options.task_reward_scale=1"

Under the fair protocol DSAA finds the reward, and then many of its episodes stall: no reward, and almost
none of the ~50 options the planner chooses reach their target (the report's stalled count). This probe
repeats the `dsaa` arm's runs of `reward_arm2d_easy_code` on `--seeds` for their first `--episodes` episodes
(the first 20 of the first iteration's uniform random actions, a retraining every 20 after them), with the
arm's config changed by each variant's `--set` overrides, through an agent that also measures its options
(`WatchedDSAA`) after every retraining and after every episode with options: from `--starts` starting
points (the arm's fixed start, then 0 to 300 uniform random steps drawn from the seed: the same points at
every measurement and in every variant) it runs, from the start's abstract state, the option to one of the
graph's neighbours (each start the next neighbour in turn) and counts those that reach it. The measurement
runs in an env of its own, draws from its own generator and puts the options' random stream back as it
found it, so the run itself is the arm's run.
Rows, one per measurement:

| column | what |
|---|---|
| `after` | `retraining` (the iteration's first measurement) or `episode` |
| `episode` | the index of the episode just run (after a retraining: the episode about to run) |
| `episode_return`, `success` | that episode's task reward and whether it earned any (None after a retraining) |
| `options_run`, `option_successes` | that episode's options and how many reached their target |
| `starts` | the starting points measured from (those whose abstract state has a neighbour) |
| `reached` | of them, how many options reached their target |

Writes OUT/option_reach_VARIANT_seedSEED.json per variant and seed (its rows, with the variant's name and
overrides).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

import suite
from agents.base import succeeded
from agents.dsaa.reward_agent import DSAARewardAgent
from eval import probe_cli

TASK = probe_cli.TASK  # the task whose fair-protocol DSAA runs are archived (reward_arm2d_easy_code)
STARTS = 40
WARMUP_STEPS = 300  # the most uniform random steps from the reset to a starting point


class WatchedDSAA(DSAARewardAgent):
    """DSAA's reward agent that measures its options' reach after every retraining and episode (`rows`)."""

    def __init__(self, *args, task: str = TASK, starts: int = STARTS, **kwargs):
        super().__init__(*args, **kwargs)
        self.probe_env = suite.make(task, terminate_on_success=False)
        self.starts = starts
        self.rows: list[dict] = []
        self._episodes = 0

    def retrain(self) -> dict:
        entry = super().retrain()
        self.rows.append({"after": "retraining", "episode": self._episodes, "episode_return": None,
                          "success": None, "options_run": None, "option_successes": None, **self.reach()})
        return entry

    def _episode(self, env, obs, info):
        record = super()._episode(env, obs, info)
        if self.abstraction is not None:  # an episode of abstract actions (a retraining, if due, came first)
            self.rows.append({"after": "episode", "episode": self._episodes, "episode_return": record.episode_return,
                              "success": succeeded(record), "options_run": record.options_run,
                              "option_successes": record.option_successes, **self.reach()})
        self._episodes += 1
        return record

    def reach(self) -> dict:
        """Of `starts` starting points, how many options to a neighbour reach it (see the module docstring)."""
        generator_state = self.options.generator.get_state()  # the options' draws of the run go on unchanged
        rng = np.random.default_rng(self.seed)
        env, measured, reached = self.probe_env, 0, 0
        for index in range(self.starts):
            obs, info = env.reset()  # the arm's one start pose
            for _ in range(int(rng.integers(WARMUP_STEPS + 1))):
                obs, _, _, _, info = env.step(int(rng.integers(self.n_actions)))
            state = self.assign(obs)
            neighbours = self.graph.neighbours(state)
            if not neighbours:
                continue
            target = neighbours[index % len(neighbours)]
            run = self.run_abstract_action(env, obs, info, state, target)
            measured += 1
            reached += int(self.assign(run.obs) == target)
        self.options.generator.set_state(generator_state)
        return {"starts": measured, "reached": reached}


def probe(seeds, episodes: int, sets: tuple[str, ...] = (), starts: int = STARTS) -> list[dict]:
    """The dsaa arm of reward_TASK, seed by seed, with its config and env as the experiment runs them
    (`sets`: eval.run's `--set dsaa.FIELD=VALUE` overrides, for a variant of it)."""
    from eval.runner import one_thread

    rows = []
    for seed in seeds:
        spec, env = probe_cli.arm_run("dsaa", sets, seed)
        agent = WatchedDSAA(env.observation_space, int(env.action_space.n), seed, spec["method_config"],
                            starts=starts)
        with one_thread():
            agent.solve(env, episodes, None, seed=seed)
        rows += [{"seed": seed, **row} for row in agent.rows]
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m eval.probe_options", description=__doc__.split("\n\n")[0])
    parser.add_argument("--episodes", type=int, default=60,
                        help="the first episodes of each run to repeat (default 60: the 20 uniform random ones "
                             "of the first iteration, then two iterations with options; the fair protocol runs 200)")
    parser.add_argument("--starts", type=int, default=STARTS,
                        help=f"starting points of each measurement (default {STARTS})")
    probe_cli.add_arm_arguments(parser, "dsaa", "0,3", "x400;x1:dsaa.options.task_reward_scale=1",
                                "option_reach_VARIANT_seedSEED.json")
    args = parser.parse_args(argv)
    for flag, value in (("--episodes", args.episodes), ("--starts", args.starts)):
        if value < 1:
            parser.error(f"{flag} must be a positive integer, got {value}")
    seeds, variants = probe_cli.parse_arm_arguments(parser, args, "dsaa", TASK)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name, sets in variants.items():
        for seed in seeds:  # a file per seed: runs of other seeds (another process) can fill the same folder
            rows = [{"variant": name, "overrides": " ".join(sets), **row}
                    for row in probe([seed], args.episodes, sets, args.starts)]
            (out / f"option_reach_{name}_seed{seed}.json").write_text(json.dumps(rows, indent=1) + "\n")
            print(f"{name} ({' '.join(sets) or 'the arm as run'}), seed {seed}: options reaching their target")
            for row in rows:
                print(f"  after {row['after']} {row['episode']}: return {row['episode_return']}, "
                      f"reached {row['reached']} of {row['starts']}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
