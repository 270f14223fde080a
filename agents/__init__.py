"""DSAA (Discrete State-Action Abstraction via the Successor Representation) and its building blocks.

- `agents.networks`: MLP and CNN encoders chosen from the observation space.
- `agents.abstraction`: the abstraction model M(phi, psi), its training and metrics
  (CLI: `python -m agents.abstraction`).
- `agents.graph`: the abstract graph with edge counts and option success rates.
- `agents.soft_q`: canonical discrete soft Q-learning (shared by options and baselines).
- `agents.options`: the learned phi-relative options, one network for all of them.
- `agents.dsaa`: DSAA's goal-reaching agent.
- `agents.explore`: the exploration datasets of the paper's Figure 5.
"""
