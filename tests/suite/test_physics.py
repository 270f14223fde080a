"""The MuJoCo tasks behave physically: clean long rollouts, solid walls, joint limits, a ball that
moves only when pushed, scripted success and refused self-contact."""

import numpy as np
import pytest

import suite
from suite.arm import MOVE_OUTCOMES
from suite.scripted import ArmSweepPolicy, shortest_path_actions

from conftest import ARM_TASKS, MUJOCO_TASKS, random_actions

LONG = 20_000  # random steps per MuJoCo task


def _warnings(env) -> dict:
    import mujoco

    return {mujoco.mjtWarning(i).name: w.number for i, w in enumerate(env.data.warning) if w.number}


@pytest.mark.slow
@pytest.mark.parametrize("task_name", MUJOCO_TASKS + ("fourrooms_continuous",))
def test_long_random_rollout_has_no_warning_nan_or_escape(task_name):
    kwargs = {"continuous": True} if task_name == "fourrooms_continuous" else {}
    env = suite.make(task_name.replace("_continuous", ""), max_episode_steps=LONG, **kwargs)
    env.reset(seed=0, options={"goal": None} if task_name.startswith("fourrooms") else None)
    worst = np.zeros(env.observation_space.shape)
    for action in random_actions(env, LONG, seed=0):
        obs, _, terminated, _, info = env.step(action)
        if terminated:  # an arm's ball crossed the line: go on from a fresh start
            env.reset()
        worst = np.maximum(worst, np.abs(obs))
        assert np.all(np.isfinite(obs))
        assert env.observation_space.contains(obs), obs
    assert _warnings(env) == {}
    assert np.all(np.isfinite(env.data.qpos)) and np.all(np.isfinite(env.data.qvel))
    if task_name.startswith("arm"):
        limit = 90 if task_name.startswith("arm2d") else 180
        assert np.all(worst[: env.n_joints] <= limit + 0.1), worst  # joints stay in their limits
    else:
        assert np.all(worst[2:] < 6.0), worst  # velocities well inside the +-10 cells/s bound


def _penetration(env) -> float:
    """How far the mass's sphere reaches into the nearest wall box (<= 0: not touching)."""
    x, y = env.data.qpos
    row, col = env.cell
    deepest = -np.inf
    for d_row in (-1, 0, 1):
        for d_col in (-1, 0, 1):
            cell = (row + d_row, col + d_col)
            if env.layout.walls[cell]:
                cx, cy = env.position_of(cell)
                gap = np.hypot(max(abs(x - cx) - 0.5, 0.0), max(abs(y - cy) - 0.5, 0.0))
                deepest = max(deepest, 0.3 - gap)
    return deepest


@pytest.mark.slow
def test_point_mass_never_enters_a_wall_driven_at_walls_and_corners():
    env = suite.make("fourrooms", max_episode_steps=100_000)
    pushes = [[a] * 12 for a in range(4)] + [[a, b] * 8 for a, b in ((0, 1), (1, 2), (2, 3), (3, 0))]
    for start in env.layout.free_cells:
        for actions in pushes:
            env.reset(seed=0, options={"start": start, "goal": None})
            for action in actions:
                env.step(action)
                assert env.layout.is_free(env.cell), (start, actions, env.cell)
                assert _penetration(env) < 0.05, (start, actions, _penetration(env))
    assert _warnings(env) == {}


def test_continuous_point_mass_full_force_into_corners():
    env = suite.make("fourrooms", continuous=True, max_episode_steps=100_000)
    for start in [(4, 4), (4, 14), (14, 4), (14, 14), (9, 4), (4, 9)]:
        for force in ([1, 1], [1, -1], [-1, 1], [-1, -1], [1, 0], [0, -1]):
            env.reset(seed=0, options={"start": start, "goal": None})
            for _ in range(60):
                env.step(np.array(force, dtype=np.float32))
                assert env.layout.is_free(env.cell) and _penetration(env) < 0.05


def test_a_discrete_move_goes_one_cell_and_a_bump_stays():
    env = suite.make("fourrooms", obs_type="proprio")
    env.reset(seed=0, options={"start": (2, 2), "goal": None})
    obs, *_ = env.step(1)  # right, into free space
    np.testing.assert_allclose(obs[:2], env.position_of((2, 3)), atol=0.05)
    env.reset(seed=0, options={"start": (1, 1), "goal": None})
    for _ in range(3):
        obs, *_ = env.step(0)  # up, into the outer wall
    assert env.cell == (1, 1) and abs(obs[3]) < 0.05


def test_point_mass_follows_a_shortest_path_like_the_grid():
    grid, mass = suite.make("fourrooms_grid"), suite.make("fourrooms")
    options = {"start": (2, 2), "goal": (16, 15)}
    grid.reset(seed=0, options=options)
    mass.reset(seed=0, options=options)
    actions = shortest_path_actions(grid.layout, (2, 2), (16, 15))
    for action in actions:
        _, _, grid_done, _, grid_info = grid.step(action)
        _, _, mass_done, _, mass_info = mass.step(action)
        assert mass.cell == grid.cell  # the same cell, step by step, through both doors
    assert grid_done and mass_done and mass_info["success"]


def test_ball_does_not_move_unless_touched():
    env = suite.make("arm2d_easy", max_episode_steps=10_000)
    env.reset(seed=0)
    for _ in range(90):  # swing the stretched arm down, away from the ball
        env.step(1)
    rng = np.random.default_rng(0)
    for action in rng.integers(2, 6, size=2000):  # then move only joints 2 and 3
        env.step(int(action))
    np.testing.assert_array_equal(env.ball_position, [13.0, 13.0])


@pytest.mark.parametrize("task_name", ARM_TASKS)
def test_scripted_policy_pushes_the_ball_below_the_line(task_name):
    env = suite.make(task_name)
    policy = ArmSweepPolicy(env)
    obs, info = env.reset(seed=0)
    ys = []
    for step in range(1, 1001):
        obs, reward, terminated, truncated, info = env.step(policy(obs, info))
        ys.append(env.ball_position[1])
        if terminated:
            break
    assert terminated and reward == 1.0 and info["success"] and step < 1000
    assert ys[0] == 13.0 and ys[-1] < env.task_line <= ys[-2]  # it got there by being pushed down


def test_pushed_ball_stops_when_the_arm_backs_off():
    env = suite.make("arm2d_easy", terminate_on_success=False)
    policy = ArmSweepPolicy(env)
    obs, info = env.reset(seed=0)
    while np.linalg.norm(env.ball_position - 13.0) < 1.0:
        obs, _, _, _, info = env.step(policy(obs, info))
    env.step(0)  # turn joint 1 back (counter-clockwise): the arm leaves the ball
    env.step(0)
    settled = env.ball_position.copy()
    for _ in range(10):
        env.step(0)
    np.testing.assert_allclose(env.ball_position, settled, atol=1e-3)


def test_arm10_rejects_a_move_into_self_contact():
    env = suite.make("arm10_easy")
    env.reset(seed=0)
    # Keep folding joint 9 (action 16): links 9 and 10 turn about the end of link 8, far from the ball.
    outcomes = [env.step(16)[4]["move"] for _ in range(200)]
    first_refused = outcomes.index("self_contact")
    assert 160 < first_refused < 180  # links 8 and 10 (radius 0.25) would touch near 170 degrees
    assert set(outcomes[first_refused:]) == {"self_contact"}
    assert env.targets[8] == first_refused
    angles_when_refused = env.joint_angles.copy()
    for _ in range(20):
        assert env.step(16)[4]["move"] == "self_contact"
    np.testing.assert_allclose(env.joint_angles, angles_when_refused, atol=1e-3)  # the arm holds still
    assert env.step(17)[4]["move"] == "ok"  # unfolding is allowed
    np.testing.assert_array_equal(env.ball_position, [13.0, 13.0])


def test_joint_limit_refusal():
    env = suite.make("arm2d_easy")
    env.reset(seed=0)
    outcomes = [env.step(5)[4]["move"] for _ in range(95)]  # joint 3 down to its -90 limit and past
    assert outcomes[:90] == ["ok"] * 90 and set(outcomes[90:]) == {"joint_limit"}
    assert set(outcomes) <= set(MOVE_OUTCOMES)
    assert env.targets[2] == -90 and abs(env.joint_angles[2] + 90) < 0.1
