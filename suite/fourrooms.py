"""FourRooms: a MuJoCo point mass in the DSAA paper's FourRooms maze."""

from __future__ import annotations

import mujoco
import numpy as np
from gymnasium import spaces

from suite._assets import mjcf_path
from suite._base import MujocoTaskEnv
from suite._maze import MazeMixin, draw_start_and_goal
from suite.layout import MOVES, Cell, Layout, get_layout

# Discrete mode: a position servo pulls the mass one cell from the centre of
# its current cell. kp = 100 N/m on a 1 kg mass with kv + joint damping = 20 N s/m
# is critically damped (omega = 10 rad/s); 60 steps of 10 ms settle a free move
# to within 2% of a cell.
_SERVO_KP, _SERVO_KV = 100.0, 19.0
# Continuous mode: force = 5 N * action against 1 N s/m damping: at most 5 cells/s.
_MOTOR_GEAR = 5.0
_DEFAULT_SUBSTEPS = {False: 60, True: 10}  # keyed by `continuous`
_WALL_HALF_HEIGHT = 0.5
# Observation bound on each velocity component, in cells/s: a servo move peaks
# near 4 cells/s and full force tends to 5 cells/s (tests/suite/test_physics.py checks).
_SPEED_BOUND = 10.0


def _wall_runs(layout: Layout):
    """Maximal horizontal runs of wall cells: (row, first col, last col)."""
    for row in range(layout.shape[0]):
        col = 0
        while col < layout.shape[1]:
            if layout.walls[row, col]:
                start = col
                while col + 1 < layout.shape[1] and layout.walls[row, col + 1]:
                    col += 1
                yield row, start, col
            col += 1


def build_model(layout: Layout, continuous: bool) -> mujoco.MjModel:
    """fourrooms.xml plus one box per wall run and the actuators of the chosen action space."""
    spec = mujoco.MjSpec.from_file(str(mjcf_path("fourrooms.xml")))
    top = layout.shape[0] - 1
    for row, first, last in _wall_runs(layout):
        spec.worldbody.add_geom(
            name=f"wall_r{row}_c{first}-{last}",
            default=spec.find_default("wall"),
            type=mujoco.mjtGeom.mjGEOM_BOX,
            pos=[(first + last) / 2, top - row, _WALL_HALF_HEIGHT],
            size=[(last - first + 1) / 2, 0.5, _WALL_HALF_HEIGHT],
            material="wall",
        )
    for axis in ("x", "y"):
        actuator = spec.add_actuator(name=f"{'motor' if continuous else 'servo'}_{axis}", target=axis)
        actuator.trntype = mujoco.mjtTrn.mjTRN_JOINT
        if continuous:
            actuator.set_to_motor()
            actuator.gear[0] = _MOTOR_GEAR
            actuator.ctrlrange = [-1.0, 1.0]
            actuator.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
        else:
            actuator.set_to_position(kp=_SERVO_KP, kv=_SERVO_KV)
    return spec.compile()


class FourRoomsEnv(MazeMixin, MujocoTaskEnv):
    """
    ## Description
    A point mass (a sphere of radius 0.3 and mass 1 on two slide joints) in the
    FourRooms maze of `FourRoomsGridEnv`: the same 19x19 layout, each wall cell
    a MuJoCo box (merged into one box per horizontal run), so walls stop the
    mass physically. Lengths are in cell units: cell (row, col) is centred at
    (x, y) = (col, 18 - row), so the top-down camera shows row 0 at the top,
    like the grid. Reaching the goal cell gives the sparse reward.

    ## Action Space
    Default `Discrete(4)`, the grid's up/right/down/left (0-3): a position servo
    pulls the mass to the centre of the neighbouring cell (from the centre of the
    cell it is in), which takes it about one cell in free space; against a wall
    it stays in its cell. `continuous=True`: `Box(-1, 1, (2,), float32)`, a force
    of 5 N per unit along x and y (joint damping 1 N s/m: at most 5 cells/s).

    ## Observation Space
    `obs_type="proprio"`: `Box((4,), float32)`:

    | Num | Observation | Unit | Min | Max |
    |-----|-------------|------|-----|-----|
    | 0   | x of the mass | cell | 0 | 18 |
    | 1   | y of the mass | cell | 0 | 18 |
    | 2   | x velocity | cell/s | -10 | 10 |
    | 3   | y velocity | cell/s | -10 | 10 |

    `obs_type="pixels"`: `Box(0, 255, (pixels_size, pixels_size, 3), uint8)`, an
    RGB render from the top-down camera `top`; the goal cell is drawn in green.
    `obs_type="both"`: `Dict(proprio=..., pixels=...)`.

    ## Rewards
    1 when the mass is in the goal cell (its centre rounds to the goal), else 0.
    With `terminate_on_success=False` every step in the goal cell earns 1. A
    reward-free episode (`goal=None`) always gives 0.

    ## Starting State
    At rest at the centre of the start cell. `reset(options={"start": (row, col),
    "goal": (row, col)})` as in `FourRoomsGridEnv`: cells left out are drawn from
    the env's seeded generator, `"goal": None` gives a reward-free episode; the
    reset `info` holds `goal_obs` (the observation at rest on the goal), `start`
    and `goal`.

    ## Episode End
    Terminates on reaching the goal cell (unless `terminate_on_success=False`);
    truncates after `max_episode_steps` steps. `info["success"]` and
    `info["cell"]` on every step.

    ## Arguments
    | Parameter | Type | Default | Description |
    |-----------|------|---------|-------------|
    | `obs_type` | str | `"proprio"` | `"proprio"`, `"pixels"` or `"both"` |
    | `continuous` | bool | `False` | force control instead of cell moves |
    | `max_episode_steps` | int | `200` | time limit (the paper's 200) |
    | `terminate_on_success` | bool | `True` | end the episode on the goal |
    | `n_substeps` | int or None | `None` | MuJoCo steps of 10 ms per action; None: 60 (discrete) or 10 (continuous) |
    | `pixels_size` | int | `64` | side of the pixel observation |
    | `render_size` | int | `480` | side of `render()` frames |
    | `render_mode` | str or None | `None` | `"rgb_array"` |

    ## Version History
    - v0: initial release.
    """

    def __init__(
        self,
        obs_type: str = "proprio",
        continuous: bool = False,
        max_episode_steps: int = 200,
        terminate_on_success: bool = True,
        n_substeps: int | None = None,
        pixels_size: int = 64,
        render_size: int = 480,
        render_mode: str | None = None,
    ):
        if not isinstance(continuous, bool):
            raise ValueError(f"continuous must be True or False, got {continuous!r}")
        self.continuous = continuous
        self.layout = get_layout("fourrooms")
        self._top = self.layout.shape[0] - 1
        if continuous:
            self.action_space = spaces.Box(-1.0, 1.0, (2,), np.float32)
        else:
            self.action_space = spaces.Discrete(len(MOVES))
        if n_substeps is None:
            n_substeps = _DEFAULT_SUBSTEPS[continuous]
        model = build_model(self.layout, continuous)
        self._goal_site = model.site("goal").id
        self._start: Cell = self.layout.free_cells[0]
        self._goal: Cell | None = None
        super().__init__(
            model=model,
            n_substeps=n_substeps,
            pixels_size=pixels_size,
            render_size=render_size,
            obs_type=obs_type,
            max_episode_steps=max_episode_steps,
            terminate_on_success=terminate_on_success,
            render_mode=render_mode,
        )

    # -- coordinates --------------------------------------------------------------
    def position_of(self, cell: Cell) -> np.ndarray:
        """The (x, y) centre of a cell."""
        return np.array([cell[1], self._top - cell[0]], dtype=np.float64)

    def _cell_at(self, x: float, y: float) -> Cell:
        return (self._top - int(round(y)), int(round(x)))

    def _cell_of_proprio(self, proprio) -> Cell:
        return self._cell_at(float(proprio[0]), float(proprio[1]))

    @property
    def cell(self) -> Cell:
        """The cell the mass is in now."""
        return self._cell_at(self.data.qpos[0], self.data.qpos[1])

    @property
    def goal(self) -> Cell | None:
        return self._goal

    # -- observations -------------------------------------------------------------
    def _proprio_space(self):
        v = _SPEED_BOUND
        return spaces.Box(np.array([0, 0, -v, -v], np.float32), np.array([self._top, self._top, v, v], np.float32))

    def _proprio(self):
        obs = np.empty(4, dtype=np.float32)
        obs[:2] = self.data.qpos
        obs[2:] = self.data.qvel
        return obs

    def observation_at(self, cell) -> object:
        """The observation of the mass at rest in `cell` (any obs_type); the env's state is left as it was."""
        position = self.position_of(self.layout.check_free(cell, "cell"))
        proprio = np.array([*position, 0.0, 0.0], dtype=np.float32)
        if self.obs_type == "proprio":
            return proprio
        saved = self.get_state()  # render the mass on the goal, then put everything back
        self.data.qpos[:] = position
        self.data.qvel[:] = 0.0
        mujoco.mj_forward(self.model, self.data)
        pixels = self._pixels()
        self.set_state(saved)
        return pixels if self.obs_type == "pixels" else {"proprio": proprio, "pixels": pixels}

    # -- dynamics -----------------------------------------------------------------
    def _reset_task(self, options):
        self._start, self._goal = draw_start_and_goal(self.layout, self.np_random, options)
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[:] = self.position_of(self._start)
        if not self.continuous:
            self.data.ctrl[:] = self.data.qpos  # the servo holds the mass where it starts
        # The goal marker is drawn at the goal (off the board when there is none).
        goal_xy = self.position_of(self._goal) if self._goal is not None else (-10.0, -10.0)
        self.model.site_pos[self._goal_site, :2] = goal_xy
        mujoco.mj_forward(self.model, self.data)
        goal_obs = None if self._goal is None else self.observation_at(self._goal)
        return {"start": self._start, "goal": self._goal, "goal_obs": goal_obs}

    def _apply_action(self, action) -> dict:
        if self.continuous:
            self.data.ctrl[:] = action
        else:
            row, col = self.cell
            d_row, d_col = MOVES[action]
            self.data.ctrl[0] = col + d_col
            self.data.ctrl[1] = self._top - (row + d_row)
        self._simulate()
        return {"cell": self.cell}

    def _is_success(self) -> bool:
        return self._goal is not None and self.cell == self._goal
