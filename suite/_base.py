"""What every dsaa-bench task shares: observation types, episode bookkeeping,
sparse success reward, argument and action validation, lazy offscreen rendering.

A task subclasses `TaskEnv` (or `MujocoTaskEnv` for physics tasks) and fills in
`_proprio_space`, `_pixels_space`, `_proprio`, `_pixels`, `_reset_task`,
`_apply_action`, `_is_success` and `_render_frame`.
"""

from __future__ import annotations

import abc
import numbers
from typing import Any

import gymnasium as gym
import mujoco  # suite/__init__.py has chosen the GL backend before this import
import numpy as np
from gymnasium import spaces

from suite import _gl

OBS_TYPES = ("proprio", "pixels", "both")
RENDER_MODES = ("rgb_array",)


# --------------------------------------------------------------------------- validation


def check_choice(name: str, value: Any, valid: tuple) -> Any:
    if value not in valid:
        raise ValueError(f"unknown {name} {value!r}; valid values: {', '.join(map(repr, valid))}")
    return value


def check_positive_int(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or value < 1:
        raise ValueError(f"{name} must be a positive integer, got {value!r}")
    return int(value)


def check_options(options: dict | None, valid: tuple[str, ...]) -> dict:
    if options is None:
        return {}
    if not isinstance(options, dict):
        raise ValueError(f"reset options must be a dict or None, got {options!r}")
    unknown = sorted(set(options) - set(valid))
    if unknown:
        raise ValueError(
            f"unknown reset option(s) {', '.join(map(repr, unknown))}; "
            f"valid options: {', '.join(map(repr, valid)) or 'none'}"
        )
    return options


def check_discrete_action(action: Any, n: int) -> int:
    """An integer in [0, n): Python or NumPy integers and 0-d integer arrays; never coerced from floats."""
    if type(action) is int:  # fast path: the common case
        value = action
    elif isinstance(action, np.integer):
        value = int(action)
    elif isinstance(action, np.ndarray) and action.shape == () and np.issubdtype(action.dtype, np.integer):
        value = int(action)
    else:
        raise ValueError(
            f"invalid action {action!r} (type {type(action).__name__}); "
            f"expected an integer in [0, {n - 1}]"
        )
    if not 0 <= value < n:
        raise ValueError(f"invalid action {value}; valid actions are the integers 0..{n - 1}")
    return value


def check_box_action(action: Any, space: spaces.Box) -> np.ndarray:
    """A finite real array of the space's shape, inside its bounds; never clipped."""
    try:
        array = np.asarray(action)
    except Exception:  # noqa: BLE001 - anything numpy refuses is a bad action
        array = None
    if array is None or not (np.issubdtype(array.dtype, np.floating) or np.issubdtype(array.dtype, np.integer)):
        raise ValueError(f"invalid action {action!r}; expected a real array of shape {space.shape}")
    if array.shape != space.shape:
        raise ValueError(f"invalid action shape {array.shape} for {action!r}; expected shape {space.shape}")
    if not np.all(np.isfinite(array)):
        raise ValueError(f"invalid action {action!r}: contains NaN or inf")
    if np.any(array < space.low) or np.any(array > space.high):
        raise ValueError(
            f"invalid action {action!r}: outside the action space bounds "
            f"[{space.low.tolist()}, {space.high.tolist()}] (actions are never clipped)"
        )
    return array.astype(np.float64)


# --------------------------------------------------------------------------- the env


class TaskEnv(gym.Env, abc.ABC):
    """Base class: sparse success reward, time limit, proprio/pixels/both observations."""

    metadata = {"render_modes": list(RENDER_MODES), "render_fps": 30}

    def __init__(
        self,
        *,
        obs_type: str,
        max_episode_steps: int,
        terminate_on_success: bool,
        render_mode: str | None,
    ):
        self.obs_type = check_choice("obs_type", obs_type, OBS_TYPES)
        self.max_episode_steps = check_positive_int("max_episode_steps", max_episode_steps)
        if not isinstance(terminate_on_success, bool):
            raise ValueError(f"terminate_on_success must be True or False, got {terminate_on_success!r}")
        self.terminate_on_success = terminate_on_success
        if render_mode is not None:
            check_choice("render_mode", render_mode, RENDER_MODES)
        self.render_mode = render_mode
        self._elapsed_steps = 0
        self._needs_reset = True

        if obs_type == "proprio":
            self.observation_space = self._proprio_space()
        elif obs_type == "pixels":
            self.observation_space = self._pixels_space()
        else:
            self.observation_space = spaces.Dict({"proprio": self._proprio_space(), "pixels": self._pixels_space()})

    # -- what a task defines --------------------------------------------------------
    @abc.abstractmethod
    def _proprio_space(self) -> spaces.Box:
        """The space of the proprioceptive observation."""

    @abc.abstractmethod
    def _pixels_space(self) -> spaces.Box:
        """The space of the pixel observation."""

    @abc.abstractmethod
    def _proprio(self) -> np.ndarray:
        """The current proprioceptive observation (a fresh array)."""

    @abc.abstractmethod
    def _pixels(self) -> np.ndarray:
        """The current pixel observation (a fresh uint8 array)."""

    @abc.abstractmethod
    def _reset_task(self, options: dict | None) -> dict:
        """Puts the task in its start state, drawing from self.np_random; returns the reset info."""

    @abc.abstractmethod
    def _apply_action(self, action) -> dict:
        """Advances the world by one validated action; returns the step info (without success)."""

    @abc.abstractmethod
    def _is_success(self) -> bool:
        """Whether the task's success condition holds now."""

    @abc.abstractmethod
    def _render_frame(self) -> np.ndarray:
        """An RGB frame for render()."""

    def _validate_action(self, action):
        if isinstance(self.action_space, spaces.Discrete):
            return check_discrete_action(action, int(self.action_space.n))
        return check_box_action(action, self.action_space)

    # -- gymnasium API ------------------------------------------------------------
    def _observation(self):
        if self.obs_type == "proprio":
            return self._proprio()
        if self.obs_type == "pixels":
            return self._pixels()
        return {"proprio": self._proprio(), "pixels": self._pixels()}

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        info = self._reset_task(options)
        self._elapsed_steps = 0
        self._needs_reset = False
        info["success"] = self._is_success()
        return self._observation(), info

    def step(self, action):
        if self._needs_reset:
            raise RuntimeError("step() called before reset() or after the episode ended; call reset() first")
        info = self._apply_action(self._validate_action(action))
        self._elapsed_steps += 1
        success = self._is_success()
        info["success"] = success
        terminated = success and self.terminate_on_success
        truncated = not terminated and self._elapsed_steps >= self.max_episode_steps
        self._needs_reset = terminated or truncated
        return self._observation(), 1.0 if success else 0.0, terminated, truncated, info

    def render(self):
        if self.render_mode is None:
            gym.logger.warn(
                "render() called without a render_mode; create the env with render_mode='rgb_array'"
            )
            return None
        return self._render_frame()

    @property
    def elapsed_steps(self) -> int:
        return self._elapsed_steps


class LazyRenderer:
    """A mujoco.Renderer created on first use, so that nothing touches GL unless it renders."""

    def __init__(self, model, size: int, camera: str):
        self._model, self._size, self._camera = model, size, camera
        self._renderer = None

    def render(self, data) -> np.ndarray:
        if self._renderer is None:
            try:
                self._renderer = mujoco.Renderer(self._model, self._size, self._size)
            except Exception as error:  # noqa: BLE001 - any GL failure gets the same explanation
                raise _gl.unavailable_error(error) from error
        self._renderer.update_scene(data, camera=self._camera)
        return self._renderer.render()

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


class MujocoTaskEnv(TaskEnv):
    """A TaskEnv backed by an MjModel/MjData, with Gymnasium MujocoEnv's `model`/`data`."""

    CAMERA = "top"

    def __init__(self, *, model, n_substeps: int, pixels_size: int, render_size: int, **kwargs):
        self.model = model
        self.data = mujoco.MjData(model)
        self.n_substeps = check_positive_int("n_substeps", n_substeps)
        self.pixels_size = check_positive_int("pixels_size", pixels_size)
        self.render_size = check_positive_int("render_size", render_size)
        limit = min(model.vis.global_.offwidth, model.vis.global_.offheight)
        for name, size in (("pixels_size", pixels_size), ("render_size", render_size)):
            if size > limit:
                raise ValueError(f"{name}={size} exceeds the offscreen framebuffer ({limit}); use at most {limit}")
        self._pixel_renderer = LazyRenderer(model, self.pixels_size, self.CAMERA)
        self._frame_renderer = LazyRenderer(model, self.render_size, self.CAMERA)
        self._state_spec = mujoco.mjtState.mjSTATE_INTEGRATION
        super().__init__(**kwargs)

    def _pixels_space(self) -> spaces.Box:
        return spaces.Box(0, 255, (self.pixels_size, self.pixels_size, 3), np.uint8)

    def _pixels(self) -> np.ndarray:
        return self._pixel_renderer.render(self.data)

    def _render_frame(self) -> np.ndarray:
        return self._frame_renderer.render(self.data)

    def _simulate(self):
        mujoco.mj_step(self.model, self.data, self.n_substeps)

    def get_state(self) -> np.ndarray:
        """The full physics state (time, qpos, qvel, act, ctrl, warm-start, ...), as mj_getState."""
        state = np.empty(mujoco.mj_stateSize(self.model, self._state_spec))
        mujoco.mj_getState(self.model, self.data, state, self._state_spec)
        return state

    def set_state(self, state) -> None:
        """Restores a state from `get_state()` and recomputes derived quantities (for rendering)."""
        state = np.asarray(state, dtype=np.float64)
        expected = mujoco.mj_stateSize(self.model, self._state_spec)
        if state.shape != (expected,):
            raise ValueError(f"state must have shape ({expected},) as returned by get_state(), got {state.shape}")
        mujoco.mj_setState(self.model, self.data, state, self._state_spec)
        mujoco.mj_forward(self.model, self.data)

    def close(self):
        self._pixel_renderer.close()
        self._frame_renderer.close()
        super().close()
