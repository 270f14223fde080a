"""Contrastive (after Erraqabi et al. 2021): a latent space where consecutive states are close, and a
soft-Q learner guided toward the goal by its latent distance.

Reward-free: an encoder z(x) in R^2 trained on the data with the DSAA authors' loss

    E_(x, x')[ ||z(x) - z(x')||^2 ] + E_(x_i, x_j)[ exp(-||z(x_i) - z(x_j)||_1) ]

(consecutive pairs pulled together, independent pairs pushed apart). Online: flat soft Q-learning
(`agents.baselines.flat_soft_q`) on the task reward plus the potential-based shaping (Ng et al. 1999)
F = gamma Phi(x') - Phi(x), Phi(x) = -weight ||z(x) - z(x_goal)|| / d, d the mean latent distance
between random pairs of the data. Potential-based shaping leaves the optimal policy unchanged; the
heuristic still steers exploration, into dead ends where the latent straight line crosses a wall (the
paper's appendix). The goal is seen only as `info["goal_obs"]`: tasks without one (the arms) are refused.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import torch

from agents.common.config_checks import check_ranges
from agents.common.networks import make_encoder, predict, seeded
from agents.baselines.flat_soft_q import SoftQAgent, SoftQAgentConfig


@dataclass(frozen=True)
class ContrastiveConfig:
    latent_dim: int = 2  # the DSAA authors' 2-D latent (their Figure 4)
    hidden: tuple[int, ...] = (256, 256)  # this project
    n_updates: int = 3000  # this project
    batch_size: int = 512
    lr: float = 1e-3
    shaping_weight: float = 1.0  # this project: of the order of the goal reward
    agent: SoftQAgentConfig = field(default_factory=SoftQAgentConfig)

    def __post_init__(self):
        check_ranges(self, count=("latent_dim", "batch_size"), layers=("hidden",), non_negative_count=("n_updates",),
                     positive=("lr",), non_negative=("shaping_weight",))


def contrastive_loss(z: torch.Tensor, z_next: torch.Tensor, z_i: torch.Tensor, z_j: torch.Tensor) -> torch.Tensor:
    """E||z - z'||^2 + E exp(-||z_i - z_j||_1)."""
    attract = torch.sum((z - z_next) ** 2, dim=1).mean()
    repel = torch.exp(-torch.sum(torch.abs(z_i - z_j), dim=1)).mean()
    return attract + repel


class Contrastive(SoftQAgent):
    name = "contrastive"

    def __init__(self, obs_space, n_actions: int, seed: int, config: ContrastiveConfig | None = None):
        self.method_config = config or ContrastiveConfig()
        super().__init__(obs_space, n_actions, seed, self.method_config.agent)
        self.encoder = None
        self.scale = 1.0
        self._goal_latent: np.ndarray | None = None

    def pretrain(self, dataset) -> dict:
        c = self.method_config
        rng = np.random.default_rng(self.seed)
        with seeded(self.seed):
            self.encoder = make_encoder(self.obs_space, c.hidden, c.latent_dim)
        optimizer = torch.optim.Adam(self.encoder.parameters(), lr=c.lr)
        obs, next_obs = torch.as_tensor(dataset.obs), torch.as_tensor(dataset.next_obs)
        losses = []
        for _ in range(c.n_updates):
            pair, i, j = (torch.as_tensor(rng.integers(len(dataset), size=c.batch_size)) for _ in range(3))
            loss = contrastive_loss(self.encoder(obs[pair]), self.encoder(next_obs[pair]), self.encoder(obs[i]),
                                    self.encoder(obs[j]))
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
            losses.append(loss.item())
        self.encoder.eval()
        sample = predict(self.encoder, dataset.obs[rng.integers(len(dataset), size=2 * 2048)])
        self.scale = float(np.mean(np.linalg.norm(sample[:2048] - sample[2048:], axis=1))) or 1.0
        return {"contrastive_loss": losses[-1], "latent_scale": self.scale}

    def latent(self, observations) -> np.ndarray:
        return predict(self.encoder, observations)

    def begin_task(self, info: dict) -> None:
        if self.encoder is None:
            raise RuntimeError("call pretrain(dataset) before solve")
        if info.get("goal_obs") is None:
            raise ValueError("contrastive needs a goal observation (info['goal_obs']); this task has none")
        self._goal_latent = self.latent(np.asarray(info["goal_obs"])[None])[0]

    def potential(self, obs) -> float:
        distance = np.linalg.norm(self.latent(np.asarray(obs)[None])[0] - self._goal_latent)
        return -self.method_config.shaping_weight * float(distance) / self.scale

    def shaped_reward(self, obs, reward: float, next_obs, terminated: bool) -> float:
        gamma = self.config.learner.gamma
        next_potential = 0.0 if terminated else self.potential(next_obs)
        return reward + gamma * next_potential - self.potential(obs)
