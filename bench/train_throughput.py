"""Training throughput of DSAA's networks on the CPU, at the paper's sizes.

    python bench/train_throughput.py           # about a minute

- abstraction updates/s: one Adam step of M(phi, psi) at batch 512 with Arm2D's sizes (5-d observation,
  N = 8, phi 128-256, psi 64-128), and the time the paper's 20k-update Arm2D schedule takes at that rate
  (target: at most 60 s on 2 cores);
- option updates/s: one soft-Q step of the option network (trunk 64-128-256-512, 8 heads of 6 actions)
  training every head at once, beside the same work done head by head (8 forward/backward passes), the
  reference this design is meant to beat.
"""

from __future__ import annotations

import os
import platform
import time

import numpy as np
import torch
from gymnasium import spaces

from agents.dsaa.abstraction import AbstractionConfig, AbstractionModel
from agents.dsaa.abstract_options import OptionConfig, Options, option_loss
from agents.common.soft_q_learner import soft_value

BATCH, N_STATES, N_ACTIONS, OBS_DIM, DATA = 512, 8, 6, 5, 100_000


def rate(step, n: int, repeats: int = 3) -> float:
    step()  # warm-up
    best = np.inf
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(n):
            step()
        best = min(best, time.perf_counter() - start)
    return n / best


def abstraction_step():
    space = spaces.Box(-1.0, 1.0, (OBS_DIM,), np.float32)
    config = AbstractionConfig.for_task("arm2d_hard")
    model = AbstractionModel(space, config)
    optimizer = torch.optim.Adam(model.parameters(), lr=config.lr)
    generator = torch.Generator().manual_seed(0)
    obs = torch.rand(DATA, OBS_DIM, generator=generator) * 2 - 1
    terminated = torch.zeros(DATA)

    def step():
        index = torch.randint(DATA, (BATCH,), generator=generator)
        loss, _ = model.loss(obs[index], obs[(index + 1) % DATA], terminated[index], generator)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()

    return step, config.n_updates


def option_steps():
    space = spaces.Box(-1.0, 1.0, (OBS_DIM,), np.float32)
    options = Options(space, N_STATES, N_ACTIONS, OptionConfig(), seed=0)
    rng = np.random.default_rng(0)
    options.add(rng.uniform(-1, 1, (DATA, OBS_DIM)).astype(np.float32), rng.integers(N_ACTIONS, size=DATA),
                rng.uniform(-1, 1, (DATA, OBS_DIM)).astype(np.float32), rng.integers(N_STATES, size=DATA),
                rng.integers(N_STATES, size=DATA), np.zeros(DATA, np.float32), np.zeros(DATA, bool))

    def per_head():  # the reference: the same targets, one head per forward/backward pass
        batch = {k: torch.as_tensor(v) for k, v in options.buffer.sample(BATCH, options.rng).items()}
        for head in range(N_STATES):
            q = options.net(batch["obs"], batch["state"])[:, head]
            q_taken = q.gather(1, batch["action"][:, None])
            with torch.no_grad():
                next_value = soft_value(options.target(batch["next_obs"], batch["next_state"]), 1.0)
            loss = option_loss(q_taken.expand(-1, N_STATES), next_value, batch["state"], batch["next_state"],
                               batch["reward"], batch["terminated"], options.config)
            options.optimizer.zero_grad(set_to_none=True)
            loss.backward()
            options.optimizer.step()

    return options.update, per_head


def main() -> None:
    print(f"{time.strftime('%Y-%m-%d')}  {platform.machine()}, {os.cpu_count()} cores, torch {torch.__version__}, "
          f"{torch.get_num_threads()} threads, batch {BATCH}")
    step, schedule = abstraction_step()
    abstraction_rate = rate(step, 300)
    print(f"abstraction updates/s        {abstraction_rate:8.0f}   Arm2D schedule ({schedule} updates): "
          f"{schedule / abstraction_rate:5.1f} s (target <= 60 s)")
    all_heads, per_head = option_steps()
    all_rate, per_rate = rate(all_heads, 100), rate(per_head, 10)
    print(f"option updates/s, all heads  {all_rate:8.0f}")
    print(f"option updates/s, per head   {per_rate:8.1f}   (reference: {N_STATES} passes; all heads is "
          f"{all_rate / per_rate:.1f}x faster)")


if __name__ == "__main__":
    main()
