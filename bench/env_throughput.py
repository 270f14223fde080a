"""Environment throughput, side by side with raw MuJoCo and Gymnasium's Reacher-v5.

    python bench/env_throughput.py            # about two minutes on 2 cores
    python bench/env_throughput.py --steps 1000 --repeats 3

For every task it prints, from one run:
- env steps/s: `env.step` with random actions (proprio observations, no wrappers);
- raw physics steps/s: the same physics as a bare loop, `mujoco.mj_step(model, data, n_substeps)`
  per env step on the env's own model, replaying the controls the env applied from its
  start state (the script checks that both end in the same state);
- their ratio (the cost of the Python layer; target >= 0.8);
- 64x64 pixel observations per second (`obs_type="pixels"`, env.step included), with
  Mesa's llvmpipe held to one thread, so the figure is per core (target >= 200).
Reacher-v5 (Gymnasium's MujocoEnv, frame_skip 2) is measured the same way as a peer.
Figures go to docs/performance.md by hand, with the date and the machine.
"""

from __future__ import annotations

import argparse
import os
import platform
import time

os.environ.setdefault("LP_NUM_THREADS", "1")  # llvmpipe: one render thread, before any GL starts

import gymnasium  # noqa: E402
import numpy as np  # noqa: E402

import suite  # noqa: E402  (chooses the GL backend before mujoco is imported)
import mujoco  # noqa: E402


# default --repeats: each figure is the best of this many runs, alternating env and raw: this VM's timings are noisy
REPEATS = 5


def _timed(fn) -> float:
    """The shortest of REPEATS runs of fn, in seconds."""
    best = np.inf
    for _ in range(REPEATS):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def _actions(env, n: int, seed: int) -> list:
    env.action_space.seed(seed)
    return [env.action_space.sample() for _ in range(n)]


def env_rate(env, actions, seed: int = 0) -> float:
    """env.step per second over a fixed action sequence (terminate_on_success=False: no resets)."""

    def run():
        env.reset(seed=seed)
        for action in actions:
            env.step(action)

    return len(actions) / _timed(run)


def raw_rate(env, actions, seed: int = 0) -> float:
    """The same physics as bare mj_step calls: the controls the env set, replayed from its start state."""
    env.reset(seed=seed)
    start_state = env.get_state()
    controls = []
    for action in actions:  # untimed pass: which controls did each env step apply?
        env.step(action)
        controls.append(env.data.ctrl.copy())
    model, data, n_substeps = env.model, mujoco.MjData(env.model), env.n_substeps
    spec = mujoco.mjtState.mjSTATE_INTEGRATION

    def run():
        mujoco.mj_setState(model, data, start_state, spec)
        mujoco.mj_forward(model, data)
        for ctrl in controls:
            data.ctrl[:] = ctrl
            mujoco.mj_step(model, data, n_substeps)

    seconds = _timed(run)
    # Same work, checked: the replay ends where the env ended.
    np.testing.assert_allclose(data.qpos, env.data.qpos, atol=1e-9)
    return len(controls) / seconds


def measure(task: str, steps: int, pixel_steps: int) -> dict:
    env = suite.make(task, max_episode_steps=10**9, terminate_on_success=False)
    actions = _actions(env, steps, seed=0)
    row = {"task": task, "env": env_rate(env, actions)}
    if hasattr(env, "model"):
        row["raw"] = raw_rate(env, actions)
        row["substeps"] = env.n_substeps
    pixel_env = suite.make(task, obs_type="pixels", max_episode_steps=10**9, terminate_on_success=False)
    row["pixels"] = env_rate(pixel_env, actions[:pixel_steps])
    pixel_env.close()
    return row


class _Reacher:
    """Reacher-v5 seen through the few names raw_rate uses."""

    def __init__(self):
        self.env = gymnasium.make("Reacher-v5").unwrapped  # no wrappers, like suite.make
        self.model, self.data, self.n_substeps = self.env.model, self.env.data, self.env.frame_skip
        self.action_space = self.env.action_space

    def reset(self, seed=None):
        return self.env.reset(seed=seed)

    def step(self, action):
        return self.env.step(action)

    def get_state(self):
        state = np.empty(mujoco.mj_stateSize(self.model, mujoco.mjtState.mjSTATE_INTEGRATION))
        mujoco.mj_getState(self.model, self.data, state, mujoco.mjtState.mjSTATE_INTEGRATION)
        return state


def measure_reacher(steps: int) -> dict:
    # Reacher-v5 truncates at 50 steps only through its TimeLimit wrapper, absent here: no resets.
    reacher = _Reacher()
    actions = _actions(reacher, steps, seed=0)
    return {"task": "Reacher-v5 (Gymnasium)", "env": env_rate(reacher, actions), "raw": raw_rate(reacher, actions),
            "substeps": reacher.n_substeps}


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--steps", type=int, default=3000, help="env steps per proprio measurement")
    parser.add_argument("--pixel-steps", type=int, default=300, help="env steps per pixel measurement")
    parser.add_argument("--repeats", type=int, default=REPEATS, help="best of this many runs per figure")
    args = parser.parse_args(argv)
    globals()["REPEATS"] = args.repeats

    print(f"{time.strftime('%Y-%m-%d')}  {platform.processor() or platform.machine()}, {os.cpu_count()} cores, "
          f"Python {platform.python_version()}, MuJoCo {mujoco.__version__}, MUJOCO_GL={os.environ.get('MUJOCO_GL')}, "
          f"LP_NUM_THREADS={os.environ['LP_NUM_THREADS']}")
    header = f"{'task':<24}{'substeps':>9}{'env steps/s':>13}{'raw steps/s':>13}{'ratio':>7}{'64px obs/s':>12}"
    print(header)
    print("-" * len(header))
    rows = [measure(task, args.steps, args.pixel_steps) for task in suite.TASKS]
    rows.append(measure_reacher(args.steps))
    for row in rows:
        raw, pixels = row.get("raw"), row.get("pixels")
        raw_text = f"{raw:,.0f}" if raw else "no physics"
        ratio_text = f"{row['env'] / raw:.2f}" if raw else "-"
        pixels_text = f"{pixels:,.0f}" if pixels else "-"
        print(f"{row['task']:<24}{row.get('substeps', '-'):>9}{row['env']:>13,.0f}{raw_text:>13}"
              f"{ratio_text:>7}{pixels_text:>12}")


if __name__ == "__main__":
    main()
