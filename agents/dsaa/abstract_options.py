"""DSAA's learned phi-relative options: one network for every option pi(s -> s').

Input: the observation x and the one-hot of its abstract state s = phi(x); a shared trunk
(64-128-256-512, LeakyReLU: the paper's appendix A.3.2) and one head of |A| Q-values per target
abstract state s'. Trained off-policy by soft Q-learning (agents.common.soft_q_learner) on replayed transitions:
every transition trains every head at once (one forward and one backward for all options):

    reward_s'(x, a, x')   = success_reward * [phi(x') = s']   (+ task_reward_scale * the task reward when `rewarded`)
    terminal(x, a, x')    = [phi(x') != phi(x)] or the episode terminated

Head s' = s (the option from s to itself) has no target to reach: it is left out of the loss, unless
`self_loop_penalty` is set, where it learns to stay in s (the authors' code: -5 on leaving, plus the task
reward), so that a self-loop can be driven by the network instead of random actions.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np
import torch
from torch import nn
from torch.nn import functional as F

from agents.common.config_checks import check_one_of, check_ranges
from agents.common.networks import CNNEncoder, Normalize, is_image_space, mlp, seeded
from agents.common.replay import ReplayBuffer
from agents.common.soft_q_learner import SoftQConfig, sample_action, soft_value, td_target


TD_LOSSES = ("squared", "huber")  # OptionConfig.loss


@dataclass(frozen=True)
class OptionConfig:
    # gamma 0.95, batch 512, replay 100k: the authors' config. The target copy every 20 updates reads their
    # config's ddqn_target_update_steps 20, but their counter (update_models.py) steps once per head, so their
    # options' target is copied every 20 / N updates (2.5 on the arms' N = 8): not followed here. alpha 1, not
    # their 0.1: that was for their nonstandard soft value; with the canonical one and a reward of 200,
    # alpha 0.1 acts greedily on approximation error and options stick against walls (measured on
    # fourrooms_grid, 200 starts: 81% of options reach their target with 0.1, 97.5% with 1).
    soft_q: SoftQConfig = field(default_factory=lambda: SoftQConfig(alpha=1.0))
    success_reward: float = 200.0  # reward for entering the target abstract state; authors' config
    n_updates: int = 2000  # option updates after each abstraction; authors' config (Arm2D)
    max_steps: int = 100  # steps an option may spend in its source abstract state; authors' config
    rewarded: bool = False  # add the task reward to every head (the rewarded setting)
    # added after results were stored, so left out of a default config's hash (eval.runner.config_json):
    # the task reward in every head is scaled by this; authors' code: 2 x success_reward (400) per rewarded step
    task_reward_scale: float = field(default=1.0, metadata={"omit_at_default": True})
    # None: the head s' = s is not trained; a number: it is, with this penalty on leaving s (authors' code: 5)
    self_loop_penalty: float | None = field(default=None, metadata={"omit_at_default": True})
    # the TD error's loss: "squared" (this project) or "huber" (the authors' code: smooth_l1_loss, whose
    # gradient stays within +-1 however far a target lies: with the task reward x 400 targets reach thousands)
    loss: str = field(default="squared", metadata={"omit_at_default": True})

    def __post_init__(self):
        check_ranges(self, non_negative=("success_reward", "task_reward_scale"), non_negative_count=("n_updates",),
                     count=("max_steps",))
        check_one_of(self, "loss", TD_LOSSES)
        if self.self_loop_penalty is not None:
            check_ranges(self, non_negative=("self_loop_penalty",))


class OptionNetwork(nn.Module):
    def __init__(self, obs_space, n_states: int, n_actions: int, hidden: tuple[int, ...]):
        super().__init__()
        self.n_states, self.n_actions = n_states, n_actions
        if is_image_space(obs_space):
            self.features = CNNEncoder(obs_space, (), 64)
            n_features = 64
        else:
            self.features = nn.Sequential(Normalize(obs_space), nn.Flatten())
            n_features = int(np.prod(obs_space.shape))
        self.trunk = mlp([n_features + n_states, *hidden, n_states * n_actions])

    def forward(self, obs: torch.Tensor, state: torch.Tensor) -> torch.Tensor:
        """Q-values [batch, target abstract state, action]."""
        x = torch.cat([self.features(obs), F.one_hot(state.long(), self.n_states).float()], dim=-1)
        return self.trunk(x).view(-1, self.n_states, self.n_actions)


def option_loss(q_taken, next_value, state, next_state, task_reward, terminated, config: OptionConfig):
    """Mean squared (or, with `config.loss` "huber", Huber: smooth L1 with delta 1) soft-TD error over every
    (transition, head) pair with head != source state (every pair where the own head is trained).

    q_taken [B, N]: Q(x, s, a) for each head; next_value [B, N]: soft V of x' under each head (target net).
    """
    n_states = q_taken.shape[1]
    heads = torch.arange(n_states)
    own = heads[None, :] == state[:, None]  # the head of the option from s to itself
    left = (next_state != state).float()[:, None]
    reward = config.success_reward * (next_state[:, None] == heads).float()
    if config.self_loop_penalty is not None:  # the own head: staying is worth 0, leaving costs the penalty
        reward = torch.where(own, -config.self_loop_penalty * left, reward)
    if config.rewarded:
        reward = reward + config.task_reward_scale * task_reward[:, None]
    terminal = ((next_state != state) | terminated.bool())[:, None].expand(-1, n_states)
    with torch.no_grad():
        target = td_target(reward, next_value, config.soft_q.gamma, terminal)
    mask = torch.ones_like(q_taken) if config.self_loop_penalty is not None else (~own).float()
    if config.loss == "huber":
        errors = F.smooth_l1_loss(q_taken, target, reduction="none")
    else:
        errors = (q_taken - target) ** 2
    return torch.sum(mask * errors) / mask.sum().clamp(min=1.0)


class Options:
    """The option network, its target network, replay, training and action selection."""

    def __init__(self, obs_space, n_states: int, n_actions: int, config: OptionConfig, seed: int):
        self.config = config
        self.n_states = n_states
        with seeded(seed):
            self.net = OptionNetwork(obs_space, n_states, n_actions, config.soft_q.hidden)
        self.target = copy.deepcopy(self.net).requires_grad_(False)
        self.optimizer = torch.optim.Adam(self.net.parameters(), lr=config.soft_q.lr)
        self.buffer = ReplayBuffer(config.soft_q.buffer_size)
        self.rng = np.random.default_rng(seed)
        self.generator = torch.Generator().manual_seed(seed)
        self.updates = 0

    def add(self, obs, actions, next_obs, states, next_states, rewards, terminated) -> None:
        self.buffer.add_batch(obs=np.asarray(obs), action=np.asarray(actions, np.int64), next_obs=np.asarray(next_obs),
                              state=np.asarray(states, np.int64), next_state=np.asarray(next_states, np.int64),
                              reward=np.asarray(rewards, np.float32), terminated=np.asarray(terminated, bool))

    def update(self) -> float:
        batch = {k: torch.as_tensor(v) for k, v in self.buffer.sample(self.config.soft_q.batch_size, self.rng).items()}
        q = self.net(batch["obs"], batch["state"])  # [B, N, A]
        q_taken = q.gather(2, batch["action"][:, None, None].expand(-1, self.n_states, 1)).squeeze(2)
        with torch.no_grad():
            next_value = soft_value(self.target(batch["next_obs"], batch["next_state"]), self.config.soft_q.alpha)
        loss = option_loss(q_taken, next_value, batch["state"], batch["next_state"], batch["reward"],
                           batch["terminated"], self.config)
        self.optimizer.zero_grad(set_to_none=True)
        loss.backward()
        self.optimizer.step()
        self.updates += 1
        if self.updates % self.config.soft_q.target_every == 0:
            self.target.load_state_dict(self.net.state_dict())
        return loss.item()

    def replace_data(self, obs, actions, next_obs, states, next_states, rewards, terminated) -> None:
        """Empties the replay and fills it with these transitions (relabelled by a new abstraction); the
        networks are kept, as the authors' loop keeps them across abstraction updates."""
        self.buffer = ReplayBuffer(self.config.soft_q.buffer_size)
        self.add(obs, actions, next_obs, states, next_states, rewards, terminated)

    def train(self, n_updates: int | None = None) -> list[float]:
        return [self.update() for _ in range(self.config.n_updates if n_updates is None else n_updates)]

    @torch.no_grad()
    def act(self, obs, state: int, target: int) -> int:
        """An action of option (state -> target), drawn from its Boltzmann policy."""
        q = self.net(torch.as_tensor(np.asarray(obs))[None], torch.tensor([state]))[0, target]
        return sample_action(q, self.config.soft_q.alpha, self.generator)
