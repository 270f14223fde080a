"""Options that climb learned potentials, for tasks too large for tables (`fourrooms`, the arms).

Given K potential functions f_k(x) (Laplacian eigenfunctions for eigenoptions, successor-feature
similarities for successor options), option k maximizes the intrinsic reward

    r_k(x, a, x') = (f_k(x') - f_k(x)) / scale_k      (scale_k: the std of f_k(x') - f_k(x) over the data)

One network with K heads of |A| soft Q-values (the canonical soft Q of `agents.common.soft_q_learner`) is trained
off-policy on the reward-free transitions, every transition training every head. Option k terminates
where its potential has stopped rising: f_k now is no higher than `patience` steps ago (a peak, or a
wall in the way), or after the agent's step cap. The tabular rule, stop where no action has a positive
value, did not carry over: with approximate soft Q-values (an entropy bonus and an overestimate of a
few reward units at the potential's peaks) the options never stopped (measured on `fourrooms`).
Rewards are scaled by the std of one step's change so that they are of unit size, far above the
entropy bonus alpha log|A|; gamma is 0.9, as climbing needs only a short horizon.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import torch

from agents.common.config_checks import check_ranges
from agents.common.networks import make_encoder, seeded
from agents.common.replay import ReplayBuffer
from agents.common.soft_q_learner import SoftQConfig, sample_action, soft_value, td_target


@dataclass(frozen=True)
class FeatureOptionConfig:
    # alpha 0.1 suits rewards of unit scale (the potentials are scaled to unit std); the rest as the
    # DSAA options (agents.dsaa.abstract_options, the authors' config).
    soft_q: SoftQConfig = field(default_factory=lambda: SoftQConfig(gamma=0.9, alpha=0.1, hidden=(256, 256)))
    n_updates: int = 2000  # as DSAA's Arm2D options (authors' config)
    patience: int = 3  # stop when the potential has not risen over this many steps (this project)

    def __post_init__(self):
        check_ranges(self, non_negative_count=("n_updates",), count=("patience",))


class FeatureOptions:
    """K options from K potentials: act(k, obs), and stopper(k, obs) for the stop test of a run."""

    def __init__(self, obs_space, n_actions: int, potential: Callable[[np.ndarray], np.ndarray], n_options: int,
                 config: FeatureOptionConfig, seed: int):
        self.config, self.n_options, self.n_actions = config, n_options, n_actions
        self.potential = potential
        with seeded(seed):
            self.net = make_encoder(obs_space, config.soft_q.hidden, n_options * n_actions)
        self.target = copy.deepcopy(self.net).requires_grad_(False)
        self.optimizer = torch.optim.Adam(self.net.parameters(), lr=config.soft_q.lr)
        self.buffer: ReplayBuffer | None = None  # fit() fills it with the whole dataset
        self.rng = np.random.default_rng(seed)
        self.generator = torch.Generator().manual_seed(seed)
        self.scale = np.ones(n_options, np.float32)
        self.updates = 0

    def q_values(self, obs: torch.Tensor, net=None) -> torch.Tensor:
        return (net or self.net)(obs).view(-1, self.n_options, self.n_actions)

    def fit(self, dataset) -> list[float]:
        """Intrinsic rewards of every dataset transition, then `n_updates` soft-Q updates of all heads."""
        before, after = self.potential(dataset.obs), self.potential(dataset.next_obs)
        self.scale = np.maximum(np.std(after - before, axis=0), 1e-6).astype(np.float32)
        reward = ((after - before) / self.scale).astype(np.float32)
        self.buffer = ReplayBuffer(len(dataset))
        self.buffer.add_batch(obs=dataset.obs, action=dataset.actions, next_obs=dataset.next_obs, reward=reward,
                              terminal=dataset.terminated)
        return [self._update() for _ in range(self.config.n_updates)]

    def _update(self) -> float:
        config = self.config.soft_q
        batch = {k: torch.as_tensor(v) for k, v in self.buffer.sample(config.batch_size, self.rng).items()}
        q = self.q_values(batch["obs"])
        q_taken = q.gather(2, batch["action"].long()[:, None, None].expand(-1, self.n_options, 1)).squeeze(2)
        with torch.no_grad():
            next_value = soft_value(self.q_values(batch["next_obs"], self.target), config.alpha)
            target = td_target(batch["reward"], next_value, config.gamma, batch["terminal"][:, None])
        loss = torch.mean((q_taken - target) ** 2)
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self.optimizer.step()
        self.updates += 1
        if self.updates % config.target_every == 0:
            self.target.load_state_dict(self.net.state_dict())
        return loss.item()

    @torch.no_grad()
    def _q(self, k: int, obs) -> torch.Tensor:
        return self.q_values(torch.as_tensor(np.asarray(obs))[None])[0, k]

    def act(self, k: int, obs) -> int:
        return sample_action(self._q(k, obs), self.config.soft_q.alpha, self.generator)

    def stopper(self, k: int, obs) -> Callable[[object], bool]:
        """The stop test of one run of option k started in `obs` (it remembers the run's potentials)."""
        history = [float(self.potential(np.asarray(obs)[None])[0, k])]
        patience = self.config.patience

        def stop(next_obs) -> bool:
            history.append(float(self.potential(np.asarray(next_obs)[None])[0, k]))
            return len(history) > patience and history[-1] <= history[-1 - patience]

        return stop
