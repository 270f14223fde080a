"""A ring-buffer replay memory of named numpy arrays, sampled with an explicit generator."""

from __future__ import annotations

import numpy as np


class ReplayBuffer:
    """Fixed capacity; the oldest transitions are overwritten first. Fields are allocated on first add."""

    def __init__(self, capacity: int):
        if capacity < 1:
            raise ValueError(f"capacity must be positive, got {capacity}")
        self.capacity = capacity
        self._data: dict[str, np.ndarray] = {}
        self._next = 0
        self._size = 0

    def __len__(self) -> int:
        return self._size

    def add_batch(self, **fields: np.ndarray) -> None:
        """Appends transitions given as arrays with one row each (all fields of equal length)."""
        lengths = {name: len(value) for name, value in fields.items()}
        if len(set(lengths.values())) != 1:
            raise ValueError(f"fields must have equal lengths, got {lengths}")
        n = next(iter(lengths.values()))
        if not self._data:
            self._data = {name: np.empty((self.capacity, *np.shape(v)[1:]), dtype=np.asarray(v).dtype)
                          for name, v in fields.items()}
        elif set(fields) != set(self._data):
            raise ValueError(f"fields {sorted(fields)} differ from the buffer's {sorted(self._data)}")
        if n > self.capacity:  # only the newest `capacity` rows survive
            fields = {name: np.asarray(v)[-self.capacity:] for name, v in fields.items()}
            n = self.capacity
        index = (self._next + np.arange(n)) % self.capacity
        for name, value in fields.items():
            self._data[name][index] = value
        self._next = (self._next + n) % self.capacity
        self._size = min(self._size + n, self.capacity)

    def add(self, **fields) -> None:
        self.add_batch(**{name: np.asarray(value)[None] for name, value in fields.items()})

    def contents(self) -> dict[str, np.ndarray]:
        """Every stored transition, oldest first (copies)."""
        order = (self._next + np.arange(self._size)) % self.capacity if self._size == self.capacity else \
            np.arange(self._size)
        return {name: value[order] for name, value in self._data.items()}

    def sample(self, batch_size: int, rng: np.random.Generator) -> dict[str, np.ndarray]:
        if self._size == 0:
            raise ValueError("cannot sample from an empty replay buffer")
        index = rng.integers(self._size, size=batch_size)
        return {name: value[index] for name, value in self._data.items()}
