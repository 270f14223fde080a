"""How far does one action, held with noise, get on the arms?

    python -m eval.probe_one_action --out runs/experiments/arms_one_action

The authors' soft Q baseline forces a uniform action 30% of the time (`agents.baselines.flat_soft_q.
authors_config`). A Q-network that prefers one action everywhere then acts as "action a with probability
0.7, else uniform", which needs no learning beyond that preference. For each action of each task this
probe runs that policy for `--episodes` episodes of the task's 5000 steps (the stopping of an episode at
its success switched off, as in the Figure 7e runs) and counts the episodes that earn any reward (the
authors' success), beside uniform actions. Each episode draws from its own generator, seeded by `--seed`,
the policy (0 uniform, a + 1 action a) and the episode's index, which is also its reset seed.

Writes OUT/one_action.json (one row per task and policy) and prints it as a markdown table.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

import suite

TASKS = ("arm2d_easy_code", "arm2d_hard_code")  # the authors' lines, where their soft Q ran
FORCED = 0.3  # the authors' soft Q's forced random actions (their experiments/baseline.py)


def run_policy(env, action: int | None, episodes: int, seed: int) -> dict:
    """`action` with probability 1 - FORCED, else uniform (None: always uniform), for `episodes` episodes."""
    n_actions = int(env.action_space.n)
    policy = "uniform" if action is None else f"action {action}"
    successes, first_rewards = 0, []
    for episode in range(episodes):
        rng = np.random.default_rng([seed, 0 if action is None else action + 1, episode])
        env.reset(seed=episode)
        earned, steps, done = False, 0, False
        while not done:
            forced = action is None or rng.random() < FORCED
            _, reward, terminated, truncated, _ = env.step(int(rng.integers(n_actions)) if forced else action)
            steps += 1
            if reward > 0 and not earned:
                earned = True
                first_rewards.append(steps)
            done = terminated or truncated
        successes += earned
    return {"policy": policy, "episodes": episodes, "successes": successes,
            "median_first_reward_step": int(np.median(first_rewards)) if first_rewards else None}


def probe(tasks, episodes: int, seed: int) -> list[dict]:
    rows = []
    for task in tasks:
        env = suite.make(task, terminate_on_success=False)
        for action in [None, *range(int(env.action_space.n))]:
            rows.append({"task": task, **run_policy(env, action, episodes, seed)})
    return rows


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m eval.probe_one_action", description=__doc__.split("\n\n")[0])
    parser.add_argument("--tasks", default=",".join(TASKS),
                        help=f"comma-separated arm tasks (default {','.join(TASKS)}; valid: "
                             f"{', '.join(t for t in suite.TASKS if not suite.is_goal_task(t))})")
    parser.add_argument("--episodes", type=int, default=20, help="episodes per task and policy (default 20)")
    parser.add_argument("--seed", type=int, default=0, help="the generators' seed (default 0)")
    parser.add_argument("--out", required=True, help="folder for one_action.json")
    args = parser.parse_args(argv)
    tasks = [t for t in args.tasks.split(",") if t]
    bad = [t for t in tasks if t not in suite.TASKS or suite.is_goal_task(t)]
    if bad or not tasks:
        parser.error(f"--tasks: {', '.join(bad) or 'none given'}; valid: "
                     f"{', '.join(t for t in suite.TASKS if not suite.is_goal_task(t))}")
    if args.episodes < 1:
        parser.error(f"--episodes must be a positive integer, got {args.episodes}")
    rows = probe(tasks, args.episodes, args.seed)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "one_action.json").write_text(json.dumps(rows, indent=1))
    print("| task | policy | episodes with reward | median step of the first reward |\n|---|---|---|---|")
    for row in rows:
        print(f"| {row['task']} | {row['policy']} | {row['successes']} of {row['episodes']} | "
              f"{row['median_first_reward_step'] or '-'} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
