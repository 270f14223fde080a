"""Gymnasium conformance, registration, arguments and bad input."""

import ast
import inspect
import re

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import suite
from suite.arm import Arm2DEnv, Arm10Env
from suite.fourrooms import FourRoomsEnv
from suite.fourrooms_grid import FourRoomsGridEnv

from conftest import MUJOCO_TASKS


@pytest.mark.parametrize("obs_type", ["proprio", "pixels", "both"])
def test_gymnasium_check_env(task, obs_type):
    env = suite.make(task, obs_type=obs_type)
    check_env(env.unwrapped, skip_render_check=True)


def test_gymnasium_check_env_continuous_point_mass():
    check_env(suite.make("fourrooms", continuous=True).unwrapped, skip_render_check=True)


def test_three_routes_build_the_same_env(task):
    direct = suite.make(task)
    registered = gymnasium.make(suite.gym_id(task))
    dm = suite.load(task)
    assert type(direct) is type(registered.unwrapped) is type(dm.gym_env)
    assert direct.observation_space == registered.observation_space
    assert direct.action_space == registered.action_space


def test_gym_ids():
    assert [suite.gym_id(t) for t in suite.TASKS] == [
        "dsaa/FourRoomsGrid-v0", "dsaa/FourRooms-v0", "dsaa/Arm2D-Easy-v0", "dsaa/Arm2D-Hard-v0",
        "dsaa/Arm2D-EasyCode-v0", "dsaa/Arm2D-HardCode-v0", "dsaa/Arm10-Easy-v0", "dsaa/Arm10-Hard-v0",
    ]


def test_make_vec_sync(task):
    envs = gymnasium.make_vec(suite.gym_id(task), num_envs=2, vectorization_mode="sync")
    obs, _ = envs.reset(seed=0)
    assert obs.shape == (2, *envs.single_observation_space.shape)
    for _ in range(3):
        obs, reward, terminated, truncated, info = envs.step(envs.action_space.sample())
    assert reward.shape == (2,) and "success" in info
    envs.close()


def test_episode_lengths_and_time_limit():
    assert suite.make("fourrooms_grid").max_episode_steps == 200
    assert suite.make("fourrooms").max_episode_steps == 200
    assert suite.make("arm2d_hard").max_episode_steps == 5000
    assert suite.make("arm10_easy").max_episode_steps == 5000
    env = suite.make("fourrooms_grid", max_episode_steps=7)
    env.reset(seed=0, options={"start": (1, 1), "goal": (17, 17)})
    flags = [env.step(3)[2:4] for _ in range(7)]
    assert flags[-1] == (False, True) and all(f == (False, False) for f in flags[:-1])
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)


def test_success_reward_and_termination():
    env = suite.make("fourrooms_grid")
    env.reset(seed=0, options={"start": (1, 1), "goal": (1, 2)})
    obs, reward, terminated, truncated, info = env.step(1)
    assert (reward, terminated, truncated, info["success"]) == (1.0, True, False, True)
    env = suite.make("fourrooms_grid", terminate_on_success=False)
    env.reset(seed=0, options={"start": (1, 1), "goal": (1, 2)})
    steps = [env.step(a) for a in (1, 1, 3, 0)]  # onto the goal, away, back, bump the wall on the goal
    assert [s[1] for s in steps] == [1.0, 0.0, 1.0, 1.0]
    assert not any(s[2] for s in steps)


def test_reward_free_episode():
    env = suite.make("fourrooms_grid")
    obs, info = env.reset(seed=0, options={"goal": None})
    assert info["goal"] is None and info["goal_obs"] is None
    rewards = [env.step(a)[1] for a in np.random.default_rng(0).integers(4, size=199)]
    assert sum(rewards) == 0


@pytest.mark.parametrize("task_name", ["fourrooms_grid", "fourrooms"])
@pytest.mark.parametrize("obs_type", ["proprio", "pixels", "both"])
def test_goal_obs_is_what_the_agent_sees_on_the_goal(task_name, obs_type):
    env = suite.make(task_name, obs_type=obs_type)
    _, info = env.reset(seed=0, options={"start": (2, 2), "goal": (2, 3)})
    obs, _, terminated, _, _ = env.step(1)
    assert terminated
    goal_obs = info["goal_obs"]
    assert env.observation_space.contains(goal_obs)
    pairs = [(obs, goal_obs)] if obs_type != "both" else [(obs[k], goal_obs[k]) for k in obs]
    for seen, expected in pairs:
        if seen.dtype == np.uint8:  # the mass has nearly settled: at most a sliver of pixels differs
            assert np.mean(np.abs(seen.astype(int) - expected.astype(int)) > 30) < 0.01
        else:
            np.testing.assert_allclose(seen[:2], expected[:2], atol=0.05)
    if not (task_name == "fourrooms" and obs_type == "pixels"):  # a point-mass render has no cell_of
        assert env.cell_of(goal_obs) == (2, 3)


def test_random_start_and_goal_are_free_distinct_and_seeded():
    env = suite.make("fourrooms_grid")
    pairs = []
    for seed in range(200):
        _, info = env.reset(seed=seed)
        assert env.layout.is_free(info["start"]) and env.layout.is_free(info["goal"])
        assert info["start"] != info["goal"]
        pairs.append((info["start"], info["goal"]))
    assert len(set(pairs)) > 190
    assert env.reset(seed=5)[1]["goal"] == env.reset(seed=5)[1]["goal"]


@pytest.mark.parametrize("task_name", ["fourrooms_grid", "fourrooms"])
def test_cell_of_and_start_option(task_name):
    env = suite.make(task_name, obs_type="both")
    obs, info = env.reset(seed=0, options={"start": (14, 9)})
    assert env.cell_of(obs) == (14, 9) == info["start"] and env.room_of((14, 9)) == -1


# ----------------------------------------------------------------------------- bad input


def test_unknown_task():
    with pytest.raises(ValueError, match=r"unknown task 'arm3d'.*valid tasks: fourrooms_grid, fourrooms"):
        suite.make("arm3d")
    with pytest.raises(ValueError, match="unknown task"):
        suite.load("arm3d")


def test_unknown_kwarg(task):
    with pytest.raises(ValueError, match=r"unknown argument\(s\) 'colour'.*valid arguments: .*obs_type"):
        suite.make(task, colour="red")
    with pytest.raises(ValueError, match=r"unknown argument\(s\) 'colour'"):
        gymnasium.make(suite.gym_id(task), colour="red")


def test_fixed_kwarg_is_refused():
    with pytest.raises(ValueError, match="difficulty is fixed by the task name"):
        suite.make("arm2d_easy", difficulty="hard")


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"obs_type": "rgb"}, r"unknown obs_type 'rgb'; valid values: 'proprio', 'pixels', 'both'"),
        ({"render_mode": "human"}, r"unknown render_mode 'human'; valid values: 'rgb_array'"),
        ({"max_episode_steps": 0}, r"max_episode_steps must be a positive integer, got 0"),
        ({"terminate_on_success": 1}, r"terminate_on_success must be True or False, got 1"),
    ],
)
def test_bad_common_arguments(task, kwargs, message):
    with pytest.raises(ValueError, match=message):
        suite.make(task, **kwargs)


def test_bad_task_specific_arguments():
    with pytest.raises(ValueError, match=r"unknown layout 'maze'; valid values: 'fourrooms', 'tworooms'"):
        suite.make("fourrooms_grid", layout="maze")
    with pytest.raises(ValueError, match=r"pixels_size=1000 exceeds the offscreen framebuffer \(640\)"):
        suite.make("arm2d_easy", pixels_size=1000)
    with pytest.raises(ValueError, match=r"n_substeps must be a positive integer, got -3"):
        suite.make("fourrooms", n_substeps=-3)
    with pytest.raises(ValueError, match=r"continuous must be True or False, got 'yes'"):
        suite.make("fourrooms", continuous="yes")


@pytest.mark.parametrize(
    "make_action",  # each builds a bad action from the number of actions n
    [lambda n: n, lambda n: -1, lambda n: np.int64(n), lambda n: 1.0, lambda n: np.float32(2), lambda n: "up",
     lambda n: None, lambda n: True, lambda n: np.array([1]), lambda n: np.array(2.0)],
    ids=["n", "-1", "int64-n", "float", "float32", "str", "None", "bool", "shape-1", "float-array"],
)
def test_invalid_discrete_action(task, make_action):
    env = suite.make(task)
    env.reset(seed=0)
    n = int(env.action_space.n)
    with pytest.raises(ValueError, match=r"invalid action .*(0\.\.|\[0, )" + str(n - 1)):
        env.step(make_action(n))


def test_valid_discrete_action_types():
    env = suite.make("fourrooms_grid")
    env.reset(seed=0)
    for action in (1, np.int64(1), np.int32(1), np.array(1)):
        env.step(action)


@pytest.mark.parametrize(
    "action, message",
    [
        (np.array([0.5, np.nan]), "NaN or inf"),
        (np.array([1.5, 0.0]), "outside the action space bounds.*never clipped"),
        (np.array([0.5]), r"invalid action shape \(1,\)"),
        ("left", "expected a real array of shape"),
        (np.array([1 + 1j, 0]), "expected a real array"),
    ],
)
def test_invalid_continuous_action(action, message):
    env = suite.make("fourrooms", continuous=True)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=message):
        env.step(action)


@pytest.mark.parametrize("task_name", ["fourrooms_grid", "fourrooms"])
@pytest.mark.parametrize(
    "options, message",
    [
        ({"start": (0, 0)}, r"start \(0, 0\) is a wall cell"),
        ({"goal": (9, 9)}, r"goal \(9, 9\) is a wall cell"),
        ({"start": (30, 2)}, r"start \(30, 2\) is outside the 19x19 grid"),
        ({"goal": (1.5, 2)}, r"goal must be a \(row, col\) pair of integers"),
        ({"start": (2, 2), "goal": (2, 2)}, "equals start"),
        ({"target": (2, 2)}, r"unknown reset option\(s\) 'target'; valid options: 'start', 'goal'"),
    ],
)
def test_bad_start_and_goal(task_name, options, message):
    env = suite.make(task_name)
    with pytest.raises(ValueError, match=message):
        env.reset(seed=0, options=options)


def test_arm_reset_takes_no_options():
    with pytest.raises(ValueError, match=r"unknown reset option\(s\) 'start'; valid options: none"):
        suite.make("arm2d_easy").reset(options={"start": (0, 0)})


# ----------------------------------------------------------------------------- documentation


def _documented_arguments(cls) -> dict:
    section = cls.__doc__.split("## Arguments")[1].split("##")[0]
    rows = re.findall(r"^\s*\| `(\w+)` \| [^|]+ \| `([^`]+)` \|", section, flags=re.M)
    return {name: ast.literal_eval(default) for name, default in rows}


@pytest.mark.parametrize("cls", [FourRoomsGridEnv, FourRoomsEnv, Arm2DEnv, Arm10Env])
def test_documented_defaults_equal_the_code(cls):
    documented = _documented_arguments(cls)
    signature = {
        name: p.default for name, p in inspect.signature(cls.__init__).parameters.items() if name != "self"
    }
    assert documented == signature


@pytest.mark.parametrize("cls", [FourRoomsGridEnv, FourRoomsEnv, Arm2DEnv, Arm10Env])
def test_docstring_has_every_section(cls):
    for section in ("Description", "Action Space", "Observation Space", "Rewards", "Starting State",
                    "Episode End", "Arguments", "Version History"):
        assert f"## {section}" in cls.__doc__, section


def test_documented_success_lines():
    for cls in (Arm2DEnv, Arm10Env):
        assert "y < 11.0" in cls.__doc__ and "y < 9.0" in cls.__doc__
    assert suite.make("arm2d_easy").task_line == 11.0 and suite.make("arm2d_hard").task_line == 9.0


def test_the_line_is_an_argument_and_decides_success():
    """`line=13` is the authors' easy line: the ball at its start (y = 13) is not below it, and a ball pushed
    to y = 12 is below 13 but not below the paper's 11."""
    from suite.arm import AUTHORS_CODE_LINES

    authors, paper = suite.make("arm2d_easy", line=AUTHORS_CODE_LINES["easy"]), suite.make("arm2d_easy")
    assert authors.task_line == 13.0 and gymnasium.make("dsaa/Arm2D-Easy-v0", line=12.5).unwrapped.task_line == 12.5
    for env in (authors, paper):
        env.reset(seed=0)
        assert not env._is_success()
        env.data.qpos[env._ball_qadr + 1] = -1.0  # the ball's y is 13 + qpos: 12
    assert authors._is_success() and not paper._is_success()
    for bad in ("13", float("nan"), True):
        with pytest.raises(ValueError, match="line must be a finite number"):
            suite.make("arm2d_hard", line=bad)


def test_the_code_tasks_are_arm2d_on_the_authors_lines():
    """arm2d_easy_code and arm2d_hard_code: the lines of the configs that made Figure 7e, fixed by the name."""
    for task, line in (("arm2d_easy_code", 13.0), ("arm2d_hard_code", 11.0)):
        assert suite.make(task).task_line == line
        assert gymnasium.make(suite.gym_id(task)).unwrapped.task_line == line
        assert suite.domain(task) == "arm" and not suite.is_goal_task(task)
        with pytest.raises(ValueError, match="line is fixed by the task name"):
            suite.make(task, line=9.0)


@pytest.mark.parametrize("task_name", MUJOCO_TASKS)
def test_every_mjcf_element_is_named(task_name):
    import mujoco

    model = suite.make(task_name).model
    kinds = {"body": model.nbody, "geom": model.ngeom, "joint": model.njnt, "actuator": model.nu,
             "camera": model.ncam, "site": model.nsite, "light": model.nlight}
    unnamed = [(kind, i) for kind, count in kinds.items() for i in range(count)
               if not (kind == "body" and i == 0)  # the world body
               and not mujoco.mj_id2name(model, getattr(mujoco.mjtObj, f"mjOBJ_{kind.upper()}"), i)]
    assert unnamed == []


@pytest.mark.parametrize("task_name", MUJOCO_TASKS)
def test_mujoco_tasks_expose_model_and_data(task_name):
    env = suite.make(task_name)
    env.reset(seed=0)
    assert env.model.nq == env.data.qpos.size
    assert env.model.camera("top").id >= 0
