"""Successor Options (Ramesh, Tomar and Ravindran 2019): options to subgoals that are the centres of
clusters of the successor representation. The method closest to DSAA: both cluster states by their SR;
Successor Options clusters a fixed SR with k-means, DSAA learns the clustering end to end.

Tabular (`fourrooms_grid`):
1. the SR of the data's (uniform random) policy by TD along the reward-free transitions,
   M[s] <- M[s] + lr (1_s + gamma M[s'] - M[s]);
2. k-means over the rows M[s] (scikit-learn); the subgoal of a cluster is the state whose row is
   nearest its centroid;
3. option g's reward psi_g(s') - psi_g(s) with psi_g = M[g] (how much g's future visits s), by value
   iteration with a terminate action (agents.baselines.tabular).

Continuous (`fourrooms`, arms): the same with successor features. Base features phi(x) are Gaussian
radial basis functions around observations drawn from the data; psi(x) ~ phi(x) + gamma psi(x') is
learned by TD with a target network; k-means over psi of the data; psi_g(x) = psi(g) . phi(x), the
continuous form of M[g, s]. Options: `agents.baselines.learned_options`.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field

import numpy as np
import torch
from sklearn.cluster import KMeans

from agents.common.config_checks import check_ranges
from agents.common.networks import Normalize, make_encoder, predict, seeded
from agents.baselines.option_methods import OptionAgentConfig, PotentialOptionsMethod


@dataclass(frozen=True)
class SuccessorOptionsConfig:
    n_subgoals: int = 4  # as many options as DSAA's abstract states on FourRooms (N=4, the paper)
    sr_gamma: float = 0.95  # this project (DSAA's Arm2D SR discount)
    sr_lr: float = 0.1  # tabular TD step size (this project)
    sr_passes: int = 2  # TD sweeps over the data (this project: two suffice for 200k steps, measured)
    n_features: int = 64  # continuous: radial basis functions (this project)
    sf_updates: int = 3000  # continuous: successor-feature TD updates (this project)
    sf_batch_size: int = 512
    sf_target_every: int = 20  # as the soft-Q learners (authors' config)
    kmeans_sample: int = 5000  # continuous: data points clustered (this project)
    agent: OptionAgentConfig = field(default_factory=OptionAgentConfig)

    def __post_init__(self):
        check_ranges(self, count=("n_subgoals", "sr_passes", "n_features", "sf_batch_size", "sf_target_every",
                                  "kmeans_sample"),
                     discount=("sr_gamma",), step_size=("sr_lr",), non_negative_count=("sf_updates",))


def successor_representation_td(states, next_states, terminated, n_states: int, gamma: float, lr: float,
                                passes: int) -> np.ndarray:
    """M [S, S] learned by TD(0) along the transitions, in their order."""
    sr = np.zeros((n_states, n_states))
    eye = np.eye(n_states)
    for _ in range(passes):
        for s, s_next, term in zip(states.tolist(), next_states.tolist(), terminated.tolist()):
            target = eye[s] + (0.0 if term else gamma) * sr[s_next]
            sr[s] += lr * (target - sr[s])
    return sr


def subgoals(features: np.ndarray, k: int, seed: int) -> np.ndarray:
    """Indices of the rows nearest each of the k k-means centroids of `features`."""
    if k > len(features):
        raise ValueError(f"n_subgoals {k} exceeds the {len(features)} states to cluster")
    kmeans = KMeans(n_clusters=k, n_init=10, random_state=seed).fit(features)
    distances = np.linalg.norm(features[None] - kmeans.cluster_centers_[:, None], axis=2)  # [k, rows]
    return np.argmin(distances, axis=1)


class RadialBasis(torch.nn.Module):
    """phi(x) = exp(-||x - c_i||^2 / (2 w^2)) on the normalized observation; w: the median centre distance."""

    def __init__(self, obs_space, centres: np.ndarray):
        super().__init__()
        self.normalize = Normalize(obs_space)
        c = self.normalize(torch.as_tensor(centres)).flatten(1)
        self.register_buffer("centres", c)
        distances = torch.cdist(c, c)
        self.width = float(torch.median(distances[distances > 0])) if torch.any(distances > 0) else 1.0

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        d2 = torch.cdist(self.normalize(x).flatten(1), self.centres) ** 2
        return torch.exp(-d2 / (2 * self.width**2))


class SuccessorOptions(PotentialOptionsMethod):
    name = "successor_options"

    def __init__(self, obs_space, n_actions: int, seed: int, config: SuccessorOptionsConfig | None = None):
        self.method_config = config or SuccessorOptionsConfig()
        super().__init__(obs_space, n_actions, seed, self.method_config.agent)
        self.subgoal_obs: list[np.ndarray] = []

    def tabular_potentials(self, dataset, index, states, next_states) -> np.ndarray:
        c = self.method_config
        sr = successor_representation_td(states, next_states, dataset.terminated, len(index), c.sr_gamma, c.sr_lr,
                                          c.sr_passes)
        goals = subgoals(sr, c.n_subgoals, self.seed)
        self.subgoal_obs = [index.observations[g] for g in goals]
        return sr[goals]

    def learned_potentials(self, dataset):
        c = self.method_config
        rng = np.random.default_rng(self.seed)
        phi = RadialBasis(self.obs_space, dataset.obs[rng.choice(len(dataset), c.n_features, replace=False)])
        with seeded(self.seed):
            psi = make_encoder(self.obs_space, (256, 256), c.n_features)
        target = copy.deepcopy(psi).requires_grad_(False)
        optimizer = torch.optim.Adam(psi.parameters(), lr=1e-3)
        obs, next_obs = torch.as_tensor(dataset.obs), torch.as_tensor(dataset.next_obs)
        alive = torch.as_tensor(~dataset.terminated).float()[:, None]
        for update in range(1, c.sf_updates + 1):
            batch = torch.as_tensor(rng.integers(len(dataset), size=c.sf_batch_size))
            with torch.no_grad():
                y = phi(obs[batch]) + c.sr_gamma * alive[batch] * target(next_obs[batch])
            loss = torch.mean(torch.sum((psi(obs[batch]) - y) ** 2, dim=1))
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
            if update % c.sf_target_every == 0:
                target.load_state_dict(psi.state_dict())
        psi.eval()
        sample = dataset.obs[rng.choice(len(dataset), min(c.kmeans_sample, len(dataset)), replace=False)]
        goals = subgoals(predict(psi, sample), c.n_subgoals, self.seed)
        self.subgoal_obs = [sample[g] for g in goals]
        goal_sf = torch.as_tensor(predict(psi, sample[goals]))  # [K, F]

        def potential(observations) -> np.ndarray:
            return predict(phi, observations) @ goal_sf.numpy().T  # psi(g) . phi(x) for each subgoal g

        return potential
