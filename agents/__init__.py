"""DSAA (Discrete State-Action Abstraction via the Successor Representation), its baselines, and the
building blocks they share.

- `agents.base`: the protocol every method implements (`pretrain(dataset)`, `solve(env, ...)`).
- `agents.registry`: the method table (`make_method`, `METHODS`, `default_config`).
- `agents.dsaa`: DSAA itself: `abstraction` (the model M(phi, psi), training, metrics; CLI
  `python -m agents.dsaa.abstraction`), `graph` (the abstract graph), `abstract_options` (options between
  abstract states), `agent` (the goal and reward agents, iterative DSAA), `checkpoint`.
- `agents.baselines`: `random`, `eigenoptions`, `successor_options`, `contrastive`, `flat_soft_q`; the two
  option baselines share `option_methods`, `tabular` and `learned_options`.
- `agents.common`: shared by all: `networks` (MLP and CNN encoders), `soft_q_learner` (canonical soft
  Q-learning), `replay`, `smdp` (running an option), `explore` (the reward-free datasets), `plots`,
  `config_checks`.
"""

# MuJoCo fixes its GL backend when it is first imported, and `suite` chooses one (suite._gl) when it is
# imported first: agents import mujoco through the suite, so `import agents` before `suite` renders too.
import suite  # noqa: E402,F401
