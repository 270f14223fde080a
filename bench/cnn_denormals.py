"""The CNN abstraction's update time on the grid's sparse images, with denormals kept and flushed.

    python bench/cnn_denormals.py                   # about two minutes on one core
    python bench/cnn_denormals.py --updates 1000 --block 200

Runs `agents.dsaa.abstraction.train_abstraction` with the CNN encoder, the paper's FourRooms settings (N=4,
batch 1024) and the project's pixel beta, on 19x19 one-channel images with one lit pixel each (what
`fourrooms_grid` renders), twice from the same seed: as it is, flushing denormals for images
(`agents.common.networks.flush_denormals`), and with that flush swapped for a no-op, torch's default. It prints
the seconds of every block of updates side by side. With the default, the blocks grow as the small
gradients and Adam's second moments drift below 1.2e-38; flushed, they stay flat. One thread, as in
every sweep job. Figures go to docs/performance.md by hand, with the date and the machine.
"""

from __future__ import annotations

import argparse
import contextlib
import platform
import time
from unittest import mock

import numpy as np
import torch
from gymnasium import spaces

from agents.dsaa.abstraction import AbstractionConfig, train_abstraction


def block_seconds(images: np.ndarray, updates: int, block: int, flush: bool, seed: int = 0) -> list[float]:
    """Seconds of each block of `block` updates of `train_abstraction`, from `seed`.

    With flush=False, train_abstraction's flush_denormals is swapped for a no-op: the same code path,
    torch's default for denormals."""
    space = spaces.Box(0, 255, tuple(images.shape[1:]), np.uint8)
    config = AbstractionConfig.for_task("fourrooms_grid", obs_type="pixels", n_updates=updates)
    times, tic = [], [time.perf_counter()]

    def progress(update):
        if (update + 1) % block == 0 or update == updates - 1:
            times.append(time.perf_counter() - tic[0])
            tic[0] = time.perf_counter()

    keep = contextlib.nullcontext() if flush else mock.patch("agents.dsaa.abstraction.flush_denormals",
                                                            contextlib.nullcontext)
    with keep:  # next obs = obs: the cost of an update, not the SR, is measured
        train_abstraction(images, images, np.zeros(len(images)), space, config, seed=seed, progress=progress)
    return times


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--updates", type=int, default=300)
    parser.add_argument("--block", type=int, default=100)
    args = parser.parse_args(argv)
    if args.updates < 1 or args.block < 1:
        parser.error(f"--updates and --block must be positive, got {args.updates} and {args.block}")
    torch.set_num_threads(1)
    rng = np.random.default_rng(0)
    images = np.zeros((4096, 19, 19, 1), np.uint8)
    images[np.arange(len(images)), rng.integers(1, 18, len(images)), rng.integers(1, 18, len(images)), 0] = 255
    kept = block_seconds(images, args.updates, args.block, flush=False)
    flushed = block_seconds(images, args.updates, args.block, flush=True)
    print(f"{platform.machine()}, torch {torch.__version__}, 1 thread; 19x19 images, N=4, batch 1024")
    print("| updates | denormals kept, s | flushed, s | ratio |")
    print("|---|---|---|---|")
    for i, (a, b) in enumerate(zip(kept, flushed, strict=True)):
        first, last = i * args.block, min((i + 1) * args.block, args.updates)
        print(f"| {first}-{last} | {a:.1f} | {b:.1f} | {a / b:.2f} |")
    print(f"| all {args.updates} | {sum(kept):.1f} | {sum(flushed):.1f} | {sum(kept) / sum(flushed):.2f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
