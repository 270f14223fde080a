"""Canonical discrete soft Q-learning (Haarnoja et al. 2017), the piece every learned policy here shares.

    V(x)  = alpha * logsumexp(Q(x, .) / alpha)
    pi(a|x) = exp((Q(x, a) - V(x)) / alpha)
    y     = r + gamma * (1 - terminal) * V_target(x')

The DSAA authors' code used a softmax-weighted Q minus a clipped log instead (reference-facts.md);
this is the standard form. `SoftQLearner` is a complete single-policy learner (an encoder from the
observation space to |A| Q-values, a target network copied every `target_every` updates, a replay
buffer); DSAA's options use the same functions with one head per target abstract state.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
import torch

from agents.common.config_checks import check_ranges
from agents.common.networks import make_encoder, seeded
from agents.common.replay import ReplayBuffer


def soft_value(q: torch.Tensor, alpha: float) -> torch.Tensor:
    """alpha * logsumexp(q / alpha) over the last dimension (the actions)."""
    return alpha * torch.logsumexp(q / alpha, dim=-1)


def soft_policy(q: torch.Tensor, alpha: float) -> torch.Tensor:
    """The Boltzmann policy softmax(q / alpha) over the last dimension."""
    return torch.softmax(q / alpha, dim=-1)


def td_target(reward: torch.Tensor, next_value: torch.Tensor, gamma, terminal: torch.Tensor) -> torch.Tensor:
    """r + gamma * (1 - terminal) * V(x'); gamma may be a tensor (gamma^k for a k-step SMDP transition)."""
    return reward + gamma * (1.0 - terminal.float()) * next_value


def sample_action(q: torch.Tensor, alpha: float, generator: torch.Generator) -> int:
    """An action drawn from the Boltzmann policy of a single state's Q-values."""
    return int(torch.multinomial(soft_policy(q, alpha), 1, generator=generator))


@dataclass(frozen=True)
class SoftQConfig:
    # the defaults are the authors' DSAA option settings (their Arm2D config.json); their soft Q baseline
    # used gamma 0.95 and batch 512 too, but lr 0.01 and entropy 0.01 (agents.baselines.flat_soft_q.authors_config)
    gamma: float = 0.95  # authors' config
    alpha: float = 0.1  # entropy coefficient; authors' config (option_entropy_coef)
    lr: float = 1e-3  # authors' config
    batch_size: int = 512  # authors' config
    target_every: int = 20  # target network copy period in updates; authors' config
    buffer_size: int = 100_000  # option replay size; authors' config
    hidden: tuple[int, ...] = (64, 128, 256, 512)  # the appendix's option trunk
    learning_starts: int = 64  # transitions before the first update

    def __post_init__(self):
        check_ranges(self, discount=("gamma",), positive=("alpha", "lr"),
                     count=("batch_size", "target_every", "buffer_size"), non_negative_count=("learning_starts",),
                     layers=("hidden",))


def goal_learner_config() -> SoftQConfig:
    """The learner that reaches a goal from the goal's reward of 1 (DSAA's inside the goal's abstract state,
    and every goal-reaching baseline's, so that all learn the task with the same learner). The paper does
    not specify it; this project's choice: a small net learning from its first transitions, with alpha
    scaled to the sparse reward of 1 (options get 200 with alpha 1) so that it turns greedy once the goal's
    value has spread."""
    return SoftQConfig(hidden=(128, 128), alpha=0.01, batch_size=64, learning_starts=32, buffer_size=20_000)


class SoftQLearner:
    """Soft Q-learning on one task: act(obs) draws from the Boltzmann policy, observe() stores and learns."""

    def __init__(self, obs_space, n_actions: int, config: SoftQConfig, seed: int):
        self.config = config
        self.n_actions = n_actions
        with seeded(seed):
            self.q = make_encoder(obs_space, config.hidden, n_actions)
        # The output layer starts at zero: Q = 0 everywhere, so the Boltzmann policy starts uniform and
        # explores until rewards arrive (random initial Q-values would make it near-greedy on noise).
        last = [m for m in self.q.modules() if isinstance(m, torch.nn.Linear)][-1]
        torch.nn.init.zeros_(last.weight)
        torch.nn.init.zeros_(last.bias)
        self.target = copy.deepcopy(self.q).requires_grad_(False)
        self.optimizer = torch.optim.Adam(self.q.parameters(), lr=config.lr)
        self.buffer = ReplayBuffer(config.buffer_size)
        self.rng = np.random.default_rng(seed)
        self.generator = torch.Generator().manual_seed(seed)
        self.updates = 0

    @torch.no_grad()
    def q_values(self, obs) -> torch.Tensor:
        """Q(obs, .) of one observation (what act() draws from; eval.probe_soft_q watches it)."""
        return self.q(torch.as_tensor(np.asarray(obs))[None])[0]

    def act(self, obs) -> int:
        return sample_action(self.q_values(obs), self.config.alpha, self.generator)

    def observe(self, obs, action, reward, next_obs, terminal, updates: int = 1, discount: float | None = None) -> None:
        """Stores a transition and learns. `discount` is gamma^k for a k-step SMDP transition (default gamma)."""
        discount = self.config.gamma if discount is None else discount
        self.buffer.add(obs=obs, action=action, reward=np.float32(reward), next_obs=next_obs, terminal=terminal,
                        discount=np.float32(discount))
        if len(self.buffer) >= self.config.learning_starts:
            for _ in range(updates):
                self.update()

    def update(self) -> float:
        batch = self.buffer.sample(self.config.batch_size, self.rng)
        obs, next_obs = torch.as_tensor(batch["obs"]), torch.as_tensor(batch["next_obs"])
        action = torch.as_tensor(batch["action"]).long()
        with torch.no_grad():
            target = td_target(torch.as_tensor(batch["reward"]), soft_value(self.target(next_obs), self.config.alpha),
                               torch.as_tensor(batch["discount"]), torch.as_tensor(batch["terminal"]))
        q = self.q(obs).gather(1, action[:, None]).squeeze(1)
        loss = torch.mean((q - target) ** 2)
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self.optimizer.step()
        self.updates += 1
        if self.updates % self.config.target_every == 0:
            self.target.load_state_dict(self.q.state_dict())
        return loss.item()
