"""DSAA (Discrete State-Action Abstraction via the Successor Representation), its baselines, and the
building blocks they share.

- `agents.base`: the protocol every method implements (`pretrain(dataset)`, `solve(env, ...)`).
- `agents.registry`: methods by name (`make_method`, `METHODS`).
- DSAA: `agents.abstraction` (the model M(phi, psi), training, metrics; CLI `python -m agents.abstraction`),
  `agents.graph`, `agents.options`, `agents.dsaa`.
- Baselines: `agents.random_agent`, `agents.eigenoptions`, `agents.successor_options`,
  `agents.contrastive`, `agents.soft_q_agent`; the option baselines share `agents.option_agent`,
  `agents.tabular` and `agents.feature_options`.
- Shared by all: `agents.networks` (MLP and CNN encoders), `agents.soft_q` (canonical soft Q-learning),
  `agents.replay`, `agents.smdp` (running an option), `agents.explore` (the reward-free datasets).
"""
