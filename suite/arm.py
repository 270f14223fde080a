"""Arm2D and Arm10: planar arms that must push a ball below a line (MuJoCo)."""

from __future__ import annotations

import mujoco
import numpy as np
from gymnasium import spaces

from suite._assets import mjcf_path
from suite._base import MujocoTaskEnv, check_choice, check_options

DIFFICULTIES = ("easy", "hard")
# Success when the ball's centre is below this height. source: paper, appendix
# A.3 (easy y < 11, hard y < 9); the authors' config files say 13 and 11 (`line=`).
TASK_LINES = {"easy": 11.0, "hard": 9.0}
AUTHORS_CODE_LINES = {"easy": 13.0, "hard": 11.0}  # experiments/{easy,hard}_task/config.json, ball_goal_height
MOVE_OUTCOMES = ("ok", "joint_limit", "self_contact")  # the values of info["move"]
_OBS_ANGLE_MARGIN = 1.0  # degrees: MuJoCo joint limits are soft, a servo may overshoot a limit by a hair
_OBS_BALL_BOUND = 40.0  # the ball moves only when pushed, so it stays within reach (30) + radius (2)


class _ArmEnv(MujocoTaskEnv):
    """Shared dynamics of the arm tasks; see Arm2DEnv and Arm10Env for the documentation."""

    MJCF: str
    CHECK_SELF_CONTACT: bool

    def __init__(
        self,
        difficulty: str = "easy",
        line: float | None = None,
        obs_type: str = "proprio",
        max_episode_steps: int = 5000,
        terminate_on_success: bool = True,
        n_substeps: int = 40,
        pixels_size: int = 64,
        render_size: int = 480,
        render_mode: str | None = None,
    ):
        self.difficulty = check_choice("difficulty", difficulty, DIFFICULTIES)
        if line is not None and not (isinstance(line, (int, float)) and not isinstance(line, bool)
                                     and np.isfinite(line)):
            raise ValueError(f"line must be a finite number (the height the ball must go below) or None, got "
                             f"{line!r}")
        self.task_line = TASK_LINES[difficulty] if line is None else float(line)
        model = mujoco.MjModel.from_xml_path(str(mjcf_path(self.MJCF)))
        self.n_joints = model.nu
        self.action_space = spaces.Discrete(2 * self.n_joints)
        self._limits_deg = np.rad2deg(model.jnt_range[: self.n_joints]).round().astype(np.int64)
        self._ball_qadr = model.jnt_qposadr[model.joint("ball_x").id]
        self._ball_origin = model.body("ball").pos[:2].copy()
        self._targets = np.zeros(self.n_joints, dtype=np.int64)  # commanded angles, whole degrees
        link_geoms = [model.geom(f"link{i + 1}").id for i in range(self.n_joints)]
        self._is_link = np.zeros(model.ngeom, dtype=bool)
        self._is_link[link_geoms] = True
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
        self._probe = mujoco.MjData(model)  # scratch data for the self-contact check

    # -- observations -------------------------------------------------------------
    def _proprio_space(self):
        low = np.concatenate([self._limits_deg[:, 0] - _OBS_ANGLE_MARGIN, [-_OBS_BALL_BOUND] * 2])
        high = np.concatenate([self._limits_deg[:, 1] + _OBS_ANGLE_MARGIN, [_OBS_BALL_BOUND] * 2])
        return spaces.Box(low.astype(np.float32), high.astype(np.float32), dtype=np.float32)

    def _proprio(self):
        qpos = self.data.qpos
        obs = np.empty(self.n_joints + 2, dtype=np.float32)
        obs[: self.n_joints] = np.rad2deg(qpos[: self.n_joints])
        obs[self.n_joints :] = qpos[self._ball_qadr : self._ball_qadr + 2] + self._ball_origin
        return obs

    @property
    def ball_position(self) -> np.ndarray:
        """The ball centre (x, y) in the paper's units."""
        return self.data.qpos[self._ball_qadr : self._ball_qadr + 2] + self._ball_origin

    @property
    def joint_angles(self) -> np.ndarray:
        """The measured joint angles in degrees."""
        return np.rad2deg(self.data.qpos[: self.n_joints])

    @property
    def targets(self) -> np.ndarray:
        """The servo targets in whole degrees (what the actions have commanded)."""
        return self._targets.copy()

    def observation_at(self, angles, ball=None):
        """The observation of the arm at rest at `angles` (degrees), ball at `ball` (default: its start).

        For analysis (pictures of abstractions over poses); the env's own state is left as it was.
        """
        angles = np.asarray(angles, dtype=np.float64)
        if angles.shape != (self.n_joints,):
            raise ValueError(f"angles must have shape ({self.n_joints},), got {angles.shape}")
        ball = self._ball_origin if ball is None else np.asarray(ball, dtype=np.float64)
        saved = self.get_state()
        self.data.qpos[: self.n_joints] = np.deg2rad(angles)
        self.data.qpos[self._ball_qadr : self._ball_qadr + 2] = ball - self._ball_origin
        self.data.qvel[:] = 0.0
        mujoco.mj_forward(self.model, self.data)
        obs = self._observation()
        super().set_state(saved)  # the physics only: the servo targets were never touched
        return obs

    def arm_points(self, angles) -> np.ndarray:
        """The base, every joint and the fingertip (x, y) of the arm at `angles` (degrees): for drawing poses.

        Kinematics only, on scratch data; the env's own state is left as it was.
        """
        angles = np.asarray(angles, dtype=np.float64)
        if angles.shape != (self.n_joints,):
            raise ValueError(f"angles must have shape ({self.n_joints},), got {angles.shape}")
        probe = self._probe
        probe.qpos[: self.n_joints] = np.deg2rad(angles)
        mujoco.mj_kinematics(self.model, probe)
        joints = np.array([probe.xpos[self.model.body(f"link{i + 1}").id][:2] for i in range(self.n_joints)])
        # the last link's capsule runs from its joint to the fingertip: the tip is its centre mirrored
        tip = 2 * probe.geom_xpos[self.model.geom(f"link{self.n_joints}").id][:2] - joints[-1]
        return np.vstack([joints, tip])

    # -- dynamics -----------------------------------------------------------------
    def _reset_task(self, options):
        check_options(options, ())
        mujoco.mj_resetData(self.model, self.data)  # arm at [0, ..., 0], ball at its body position
        self._targets[:] = 0
        mujoco.mj_forward(self.model, self.data)
        return {}

    def _apply_action(self, action: int) -> dict:
        joint, delta = divmod(action, 2)
        target = self._targets[joint] + (1 if delta == 0 else -1)
        low, high = self._limits_deg[joint]
        if not low <= target <= high:
            outcome = "joint_limit"
        elif self.CHECK_SELF_CONTACT and self._self_contact(joint, target):
            outcome = "self_contact"
        else:
            outcome = "ok"
            self._targets[joint] = target
            self.data.ctrl[joint] = np.deg2rad(target)
        self._simulate()  # time passes either way; a rejected move holds the pose
        return {"move": outcome}

    def set_state(self, state) -> None:
        super().set_state(state)
        # The servo targets are the actuator controls, part of the physics state.
        self._targets[:] = np.rint(np.rad2deg(self.data.ctrl)).astype(np.int64)

    def _self_contact(self, joint: int, target: int) -> bool:
        """Whether the commanded pose with `joint` at `target` puts non-adjacent links in contact."""
        probe = self._probe
        angles = self._targets.astype(np.float64)
        angles[joint] = target
        probe.qpos[: self.n_joints] = np.deg2rad(angles)
        mujoco.mj_kinematics(self.model, probe)
        mujoco.mj_collision(self.model, probe)
        if probe.ncon == 0:
            return False
        geoms = probe.contact.geom[: probe.ncon]
        return bool(np.any(self._is_link[geoms[:, 0]] & self._is_link[geoms[:, 1]]))

    def _is_success(self) -> bool:
        return bool(self.data.qpos[self._ball_qadr + 1] + self._ball_origin[1] < self.task_line)


_ARM_DOC = """
    ## Rewards
    1 when the ball's centre is below the task line (y < {easy} for `"easy"`,
    y < {hard} for `"hard"`), else 0. With `terminate_on_success=False` the
    episode goes on and every step below the line earns 1 (the paper's variant).

    ## Starting State
    All joints at 0 degrees (the arm lies along +x, below the ball), servo
    targets at 0, the ball at rest at (13, 13). No randomness: the seed only
    seeds `np_random`.

    ## Episode End
    Terminates when the ball's centre crosses the task line (unless
    `terminate_on_success=False`); truncates after `max_episode_steps` steps
    (the paper's 5000). `info["success"]` on every step, and `info["move"]`:
    `"ok"`, `"joint_limit"` (the move would leave the joint range: the arm holds
    its pose){self_contact}.

    ## Physics
    Each action sets one position servo's target one degree further and runs
    `n_substeps` MuJoCo steps of 5 ms (0.2 s by default, in which a free move
    settles to within 0.05 degree). The ball has two slide joints with viscous
    damping and dry friction, so it moves only while the arm pushes it; contacts
    between arm and ball are frictionless (the arm pushes along the contact
    normal, as in the authors' kinematic model).

    ## Arguments
    | Parameter | Type | Default | Description |
    |-----------|------|---------|-------------|
    | `difficulty` | str | `"easy"` | `"easy"` (y < 11) or `"hard"` (y < 9); fixed by the task name in `suite.make` |
    | `line` | float or None | `None` | the height the ball goes below; None: the difficulty's (authors' code: 13, 11) |
    | `obs_type` | str | `"proprio"` | `"proprio"`, `"pixels"` or `"both"` |
    | `max_episode_steps` | int | `5000` | time limit (Arm2D: the paper's 5000) |
    | `terminate_on_success` | bool | `True` | end the episode on success |
    | `n_substeps` | int | `40` | MuJoCo steps of 5 ms per action |
    | `pixels_size` | int | `64` | side of the pixel observation |
    | `render_size` | int | `480` | side of `render()` frames |
    | `render_mode` | str or None | `None` | `"rgb_array"` |

    ## Version History
    - v0: initial release.
"""


class Arm2DEnv(_ArmEnv):
    """
    ## Description
    The DSAA paper's Arm2D (Section 5.3, appendix A.3) in MuJoCo: a planar arm
    of 3 hinge joints and links of length 10 with its base at (0, 0) starts
    stretched along +x, below a ball of radius 2 at (13, 13). It must push the
    ball below a line: y < 11 (`difficulty="easy"`) or y < 9 (`"hard"`). To do
    so it has to get round and above the ball first: the reward is sparse and
    far. Angles are relative to the previous link and counter-clockwise
    positive (MuJoCo's convention; the authors' code turned clockwise for +1).

    ## Action Space
    `Discrete(6)`: action `2 j` turns joint `j` (0-based) by +1 degree, action
    `2 j + 1` by -1 degree:

    | Num | Action |
    |-----|--------|
    | 0 / 1 | joint 1 +1 / -1 degree |
    | 2 / 3 | joint 2 +1 / -1 degree |
    | 4 / 5 | joint 3 +1 / -1 degree |

    Joints are limited to [-90, 90] degrees; a move past a limit is refused.

    ## Observation Space
    `obs_type="proprio"`: `Box((5,), float32)`:

    | Num | Observation | Unit | Min | Max |
    |-----|-------------|------|-----|-----|
    | 0-2 | joint angles 1-3 (measured) | degree | -91 | 91 |
    | 3   | ball centre x | paper unit (link = 10) | -40 | 40 |
    | 4   | ball centre y | paper unit (link = 10) | -40 | 40 |

    The angle bounds are the joint limits widened by one degree, since MuJoCo's
    limits are soft. `obs_type="pixels"`: `Box(0, 255, (pixels_size,
    pixels_size, 3), uint8)`, an RGB render from the top-down camera `top`
    (x right, y up, covering [-31, 31]^2). `obs_type="both"`:
    `Dict(proprio=..., pixels=...)`.
{arm_doc}    """

    MJCF = "arm2d.xml"
    CHECK_SELF_CONTACT = False  # three links within [-90, 90] cannot reach each other


class Arm10Env(_ArmEnv):
    """
    ## Description
    The 10-joint arm of the DSAA paper's appendix A.5 in MuJoCo: ten hinge
    joints and links of length 3 (total reach 30, as Arm2D), base at (0, 0),
    every joint in [-180, 180] degrees relative to the previous link,
    counter-clockwise positive. The ball and the task lines are Arm2D's (this
    project's choice; the paper shows only the abstraction of this arm): a ball
    of radius 2 at (13, 13) to be pushed below y < 11 (`"easy"`) or y < 9
    (`"hard"`). A move whose target pose would bring two non-adjacent links into
    contact is refused, like the authors' segment-crossing check.

    ## Action Space
    `Discrete(20)`: action `2 j` turns joint `j` (0-based) by +1 degree, action
    `2 j + 1` by -1 degree. A move past a joint limit or into self-contact is
    refused and the arm holds its pose (`info["move"]` says which).

    ## Observation Space
    `obs_type="proprio"`: `Box((12,), float32)`:

    | Num | Observation | Unit | Min | Max |
    |-----|-------------|------|-----|-----|
    | 0-9 | joint angles 1-10 (measured) | degree | -181 | 181 |
    | 10  | ball centre x | paper unit (link = 3) | -40 | 40 |
    | 11  | ball centre y | paper unit (link = 3) | -40 | 40 |

    `obs_type="pixels"`: `Box(0, 255, (pixels_size, pixels_size, 3), uint8)`, an
    RGB render from the top-down camera `top` (covering [-33, 33]^2).
    `obs_type="both"`: `Dict(proprio=..., pixels=...)`.
{arm_doc}    """

    MJCF = "arm10.xml"
    CHECK_SELF_CONTACT = True


if Arm2DEnv.__doc__ and Arm10Env.__doc__:  # absent under python -OO
    _COMMON = _ARM_DOC.format(easy=TASK_LINES["easy"], hard=TASK_LINES["hard"], self_contact="{self_contact}")
    Arm2DEnv.__doc__ = Arm2DEnv.__doc__.format(arm_doc=_COMMON.format(self_contact=""))
    Arm10Env.__doc__ = Arm10Env.__doc__.format(
        arm_doc=_COMMON.format(
            self_contact=' or `"self_contact"` (the target pose would make two non-adjacent links touch)'
        )
    )
