"""dm_env conformance with dm_env's own EnvironmentTestMixin, one test class per task."""

import dm_env
import numpy as np
from absl.testing import absltest
from dm_env import test_utils

import suite
from conftest import MUJOCO_TASKS


class _TaskEnvironmentTest(test_utils.EnvironmentTestMixin):
    task: str

    def make_object_under_test(self):
        # A short time limit, so that the action sequence reaches LAST steps.
        return suite.load(self.task, seed=0, max_episode_steps=25)

    def make_action_sequence(self):
        spec = self.environment.action_spec()
        rng = np.random.default_rng(0)
        for _ in range(80):
            yield np.int64(rng.integers(spec.num_values))


for _task in ("fourrooms_grid", *MUJOCO_TASKS):
    _name = "Test" + "".join(part.title() for part in _task.split("_")) + "DmEnv"
    globals()[_name] = type(_name, (_TaskEnvironmentTest, absltest.TestCase), {"task": _task})
del _task, _name


def test_termination_has_discount_zero_and_truncation_discount_one():
    env = suite.load("fourrooms_grid", seed=0, max_episode_steps=3)
    env.reset()
    env.gym_env.reset(seed=0, options={"start": (1, 1), "goal": (1, 2)})
    step = env.step(1)
    assert step.step_type == dm_env.StepType.LAST and step.discount == 0.0 and step.reward == 1.0
    assert env.step(0).step_type == dm_env.StepType.FIRST
    env.step(3)
    env.step(3)
    step = env.step(3)
    assert step.last() and step.discount == 1.0


def test_info_and_dict_specs():
    env = suite.load("fourrooms", seed=0, obs_type="both")
    step = env.reset()
    assert set(env.observation_spec()) == {"proprio", "pixels"}
    assert env.info["goal_obs"]["pixels"].shape == env.observation_spec()["pixels"].shape
    assert env.observation_spec()["pixels"].dtype == np.uint8
    assert step.observation["proprio"].shape == (4,)
