"""Pixel observations, render(), videos, and the error when no GL backend works."""

import os
import subprocess
import sys
import textwrap

import imageio.v3 as iio
import numpy as np
import pytest

import suite
from suite import demo

from conftest import MUJOCO_TASKS

# Action 1 visibly changes every task's picture from its start state: "right" from (2, 2) in the
# FourRooms tasks, joint 1 by -1 degree on the arms.
MOVE = 1


@pytest.mark.parametrize("obs_type", ["pixels", "both"])
def test_pixel_observations_match_the_space_and_follow_the_agent(task, obs_type):
    env = suite.make(task, obs_type=obs_type)
    first, _ = env.reset(seed=0, options={"start": (2, 2), "goal": None} if "fourrooms" in task else None)
    moves = [env.step(MOVE)[0] for _ in range(10)]
    pixels = [o["pixels"] if obs_type == "both" else o for o in [first, *moves]]
    space = env.observation_space["pixels"] if obs_type == "both" else env.observation_space
    for image in pixels:
        assert image.shape == space.shape and image.dtype == space.dtype == np.uint8
        assert space.contains(image)
        assert image.min() != image.max()  # not constant
    assert not np.array_equal(pixels[0], pixels[-1])  # the agent moved, so did the picture


def test_default_pixel_sizes():
    assert suite.make("fourrooms_grid", obs_type="pixels").observation_space.shape == (19, 19, 1)
    for task_name in MUJOCO_TASKS:
        assert suite.make(task_name, obs_type="pixels").observation_space.shape == (64, 64, 3)
    assert suite.make("arm2d_easy", obs_type="pixels", pixels_size=32).reset(seed=0)[0].shape == (32, 32, 3)


def test_grid_pixels_mark_only_the_agent():
    env = suite.make("fourrooms_grid", obs_type="pixels")
    obs, _ = env.reset(seed=0, options={"start": (3, 5)})
    assert np.argwhere(obs[..., 0] > 0).tolist() == [[3, 5]] and obs[3, 5, 0] == 255
    assert env.cell_of(obs) == (3, 5)


def test_point_mass_cell_of_pixels_explains_itself():
    env = suite.make("fourrooms", obs_type="pixels")
    obs, _ = env.reset(seed=0)
    with pytest.raises(ValueError, match="obs_type='both'"):
        env.cell_of(obs)


def test_render_each_task(task):
    env = suite.make(task, render_mode="rgb_array")
    env.reset(seed=0)
    frame = env.render()
    side = 19 * 16 if task == "fourrooms_grid" else 480
    assert frame.shape == (side, side, 3) and frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) >= 3  # floor, walls or arm, agent or ball
    env.step(MOVE)
    for _ in range(9):
        env.step(MOVE)
    assert not np.array_equal(env.render(), frame)


def test_render_without_render_mode_warns_and_returns_none():
    env = suite.make("arm2d_easy")
    env.reset(seed=0)
    with pytest.warns(UserWarning, match="render_mode"):
        assert env.render() is None


def test_proprio_use_creates_no_renderer(task):
    env = suite.make(task)
    env.reset(seed=0)
    for _ in range(5):
        env.step(0)
    if task != "fourrooms_grid":
        assert env._pixel_renderer._renderer is None and env._frame_renderer._renderer is None


def test_demo_writes_a_video(tmp_path):
    path = tmp_path / "arm.mp4"
    assert demo.main(["--task", "arm2d_hard", "--steps", "20", "--size", "96", "--video", str(path)]) == 0
    frames = iio.imread(path)
    assert frames.shape[0] == 21 and frames.shape[1:] == (96, 96, 3)
    assert frames.std() > 0


def test_demo_rejects_bad_arguments(capsys):
    with pytest.raises(SystemExit):
        demo.main(["--task", "arm3d"])
    assert "unknown task 'arm3d'; valid tasks:" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        demo.main(["--policy", "greedy"])
    assert "valid policies: random, scripted" in capsys.readouterr().err
    for flag, value, message in (("--seed", "-1", "--seed must be an integer >= 0, got -1"),  # was a traceback
                                 ("--fps", "0", "--fps must be an integer >= 1, got 0")):
        with pytest.raises(SystemExit):
            demo.main([flag, value])
        assert message in capsys.readouterr().err


def _run_without_gl(code: str) -> subprocess.CompletedProcess:
    """Runs code where EGL finds no driver (an empty vendor list), as on a machine without Mesa's EGL."""
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    env["MUJOCO_GL"] = "egl"
    env["__EGL_VENDOR_LIBRARY_FILENAMES"] = "/nonexistent/egl_vendor.json"
    return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True, env=env,
                          timeout=120)


def test_without_gl_pixels_raise_a_helpful_error_and_proprio_still_works():
    result = _run_without_gl("""
        import suite
        env = suite.make("arm2d_easy")
        env.reset(seed=0)
        for _ in range(10):
            env.step(0)
        print("proprio ok")
        pixels = suite.make("arm2d_easy", obs_type="pixels")
        try:
            pixels.reset(seed=0)
        except suite.RenderingUnavailableError as error:
            print("ERROR:", error)
    """)
    assert "proprio ok" in result.stdout, result.stderr
    message = result.stdout.split("ERROR:", 1)[1]
    assert "MUJOCO_GL='egl'" in message  # what was tried
    assert "libegl1" in message and "libosmesa6" in message  # what to install
    assert "MUJOCO_GL=osmesa" in message  # the fallback


@pytest.mark.parametrize("first", ["agents.base", "agents.common.explore", "eval.metrics"])
def test_importing_agents_or_eval_before_suite_still_renders(first):
    """The GL backend is chosen when `suite` is imported, and MuJoCo fixes it at its own first import: a script
    that imports the agents (which import mujoco) first used to fail at its first frame."""
    env = {k: v for k, v in os.environ.items() if k not in ("MUJOCO_GL", "PYOPENGL_PLATFORM")}
    code = textwrap.dedent(f"""
        import {first}
        import suite
        env = suite.make("arm2d_hard", render_mode="rgb_array")
        env.reset(seed=0)
        print(env.render().shape)
    """)
    result = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=120)
    assert "(480, 480, 3)" in result.stdout, result.stderr
