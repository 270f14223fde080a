"""Tabular pieces for tasks with few distinct observations (`fourrooms_grid`): states indexed from the data,
the empirical transition model, and options computed by value iteration on an intrinsic reward.

Everything here is learned from the reward-free dataset; nothing reads the grid. A state is an observation
seen in the data (its bytes are the key, so image observations work too); an observation first seen online gets
a new index (`StateIndex.add`) and no option runs there.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

#: above this many distinct observations in the data a method uses function approximation instead
MAX_TABULAR_STATES = 4096


def _key(obs) -> bytes:
    return np.ascontiguousarray(obs).tobytes()


class StateIndex:
    """Observation -> state index, over the distinct observations of a dataset (in order of first visit)."""

    def __init__(self, observations):
        self._index: dict[bytes, int] = {}
        self.observations: list[np.ndarray] = []
        for obs in observations:
            self.add(obs)

    def __len__(self) -> int:
        return len(self.observations)

    def __call__(self, obs) -> int:
        return self._index.get(_key(obs), -1)

    def add(self, obs) -> int:
        """The index of `obs`, giving it a new one if it was never seen (online visits to new states)."""
        key = _key(obs)
        if key not in self._index:
            self._index[key] = len(self.observations)
            self.observations.append(np.asarray(obs))
        return self._index[key]

    def many(self, observations) -> np.ndarray:
        return np.fromiter((self(o) for o in observations), dtype=np.int64, count=len(observations))

    @classmethod
    def from_dataset(cls, dataset) -> "StateIndex":
        return cls(np.concatenate([dataset.obs[:1], dataset.next_obs]))


def fits_tabular(dataset) -> bool:
    """True when the dataset has at most MAX_TABULAR_STATES distinct observations."""
    flat = np.ascontiguousarray(dataset.next_obs.reshape(len(dataset), -1))
    return len(np.unique(flat, axis=0)) <= MAX_TABULAR_STATES


def transition_model(states, actions, next_states, n_states: int, n_actions: int) -> np.ndarray:
    """next_state[s, a]: the most frequent successor of (s, a) in the data, -1 where (s, a) was never tried."""
    counts: dict[tuple[int, int], dict[int, int]] = {}
    for s, a, s_next in zip(states.tolist(), actions.tolist(), next_states.tolist()):
        successors = counts.setdefault((s, a), {})
        successors[s_next] = successors.get(s_next, 0) + 1
    model = np.full((n_states, n_actions), -1, dtype=np.int64)
    for (s, a), successors in counts.items():
        model[s, a] = max(successors, key=lambda t: (successors[t], -t))
    return model


@dataclass
class TabularOption:
    """A deterministic option: its action in each state and where it terminates (True: stop there)."""

    policy: np.ndarray  # [S] action
    terminates: np.ndarray  # [S] bool
    values: np.ndarray  # [S] max(0, max_a Q(s, a)) of its value iteration (0 where it terminates)

    def act(self, state: int) -> int:
        return int(self.policy[state])

    def stops(self, state: int) -> bool:
        """True where the option terminates, and in states it has no policy for (unseen in the data)."""
        return not 0 <= state < len(self.terminates) or bool(self.terminates[state])


def option_by_value_iteration(model: np.ndarray, reward: np.ndarray, gamma: float = 0.99, tol: float = 1e-8,
                              max_iterations: int = 10_000) -> TabularOption:
    """The option maximizing an intrinsic reward, with a terminate action worth 0 (Machado et al. 2017).

    reward[s, a] is the reward of taking a in s (for an eigenpurpose, e[s'] - e[s]); untried (s, a) pairs
    are not available. Q(s, a) = r(s, a) + gamma V(s'), V(s) = max(0, max_a Q(s, a)); the option
    terminates where no action has a positive value.
    """
    known = model >= 0
    successor = np.where(known, model, 0)
    values = np.zeros(model.shape[0])
    for _ in range(max_iterations):
        q = np.where(known, reward + gamma * values[successor], -np.inf)
        new = np.maximum(0.0, q.max(axis=1))
        if np.max(np.abs(new - values)) < tol:
            values = new
            break
        values = new
    q = np.where(known, reward + gamma * values[successor], -np.inf)
    best = q.max(axis=1)
    terminates = ~(best > tol)
    return TabularOption(policy=np.argmax(q, axis=1), terminates=terminates, values=np.where(terminates, 0.0, best))


def potential_reward(model: np.ndarray, potential: np.ndarray) -> np.ndarray:
    """reward[s, a] = potential[s'] - potential[s] for the model's successor s' (0 where untried)."""
    successor = np.where(model >= 0, model, np.arange(len(model))[:, None])
    return potential[successor] - potential[:, None]


def option_paths(model: np.ndarray, options: list[TabularOption], max_steps: int) -> list[list[list[int]]]:
    """For each state, the states each option visits from there (the start excluded) until it terminates,
    after `max_steps` steps, or where the model does not know its action's successor; options that
    terminate in a state are not available there and give no path."""
    paths: list[list[list[int]]] = [[] for _ in range(len(model))]
    for option in options:
        for start in range(len(model)):
            state, path = start, []
            while not option.stops(state) and len(path) < max_steps and model[state, option.act(state)] >= 0:
                state = int(model[state, option.act(state)])
                path.append(state)
            if path:
                paths[start].append(path)
    return paths
