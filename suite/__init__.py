"""dsaa-bench tasks: FourRooms (grid and MuJoCo point mass) and planar arms pushing a ball.

    import suite
    env = suite.make("arm2d_hard")                    # a gymnasium.Env
    env = gymnasium.make("dsaa/Arm2D-Hard-v0")         # the same, through Gymnasium's registry
    env = suite.load("arm2d_hard", seed=0)             # a dm_env.Environment

`suite.TASKS` lists the task names. All three routes build the same class with
the same arguments, so dynamics and seeding are identical.
"""

from suite import _gl

_gl.select_backend()  # must run before anything imports mujoco

from suite._gl import RenderingUnavailableError  # noqa: E402
from suite.registry import TASKS, domain, gym_id, is_goal_task, load, make  # noqa: E402

__all__ = ["TASKS", "RenderingUnavailableError", "domain", "gym_id", "is_goal_task", "load", "make"]
