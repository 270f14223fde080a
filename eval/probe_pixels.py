"""Can DSAA's CNN see the rooms in a task's pixels, and which abstraction does DSAA's loss prefer there?

    python -m eval.probe_pixels --task fourrooms --steps 50000 --seeds 5 --out runs/probe_pixels
    python -m eval.probe_pixels --task fourrooms_grid --seeds 5 --out runs/probe_pixels

The scalability experiment (docs/results.md) finds that on the point mass's 64x64 renders DSAA's
abstraction collapses to one abstract state on every seed, where on the grid's 19x19 images it finds the
rooms on some. Two
readings: the encoder cannot tell the renders apart, or it can and the loss prefers the constant. For each
seed this script takes the data of the sweep's pixel run of the same seed (`collect(task, "uniform",
steps, seed, obs_type="pixels")`) and its settings (N=4, beta 2, the reduced budget of 2k updates of 256
unless told otherwise), and:

1. measures how alike the fresh encoder sees the cells: phi at initialisation (the same weights as the
   sweep's run of this seed), the mean cosine similarity between two cells' normalised conv features,
   and the std across cells of its logits;
2. trains that same network, from the same initial weights, with DSAA's optimizer and batch draws, to
   classify the room of each sample (doors left out) with a cross-entropy loss. Its accuracy on the
   training samples and the ARI of its argmax against the rooms on every free cell say whether this CNN
   can see the rooms at this budget when it is told them;
3. does the same with the images minus the dataset's mean image (the same network and draws, built as
   `--centre-pixels` builds it): the walls and floor, identical in every render, are then zero, and
   only what moves is left;
4. scores two abstractions of the data under DSAA's loss, L = SR TD error + beta * marginal negentropy:
   the true rooms (each sample's room, a door counted in its first neighbouring room, as one-hot logits
   of 20) and constant logits (Gumbel noise alone, which is what a collapsed phi is). psi is trained as in
   DSAA (the same seed, updates and batches) with phi fixed, then both terms are averaged over 20 fresh
   batches. A lower L for "constant" means the loss prefers the collapse on this data, whatever the
   encoder.

Writes OUT/TASK.csv (one row per seed) and prints it as a markdown table.
"""

from __future__ import annotations

import argparse
import csv
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import torch
from torch import nn

FIELDS = ("task", "seed", "steps", "updates", "batch_size", "beta", "init_feature_similarity", "init_logit_std",
          "probe_accuracy", "probe_ari", "probe_balance", "probe_seconds", "centred_feature_similarity",
          "centred_accuracy", "centred_ari", "centred_balance", "rooms_sr_error", "rooms_negentropy", "rooms_loss",
          "constant_sr_error", "constant_negentropy", "constant_loss")
SHOWN = FIELDS[6:]  # what the printed table shows, beside the seed
EVALUATION_BATCHES = 20  # fresh batches the fixed abstractions' loss terms are averaged over
ONE_HOT_LOGIT = 20.0  # the true rooms as logits: Gumbel noise (tau 0.75) almost never flips a sample's room


def feature_similarity(phi, images: torch.Tensor) -> float:
    """Mean cosine similarity between two different images' LayerNorm-ed conv features (1: all alike)."""
    with torch.no_grad():
        features = phi.features(images)
    unit = features / features.norm(dim=1, keepdim=True)
    cosine = unit @ unit.T
    n = len(unit)
    return float((cosine.sum() - cosine.diagonal().sum()) / (n * (n - 1)))


def train_room_classifier(phi, images: torch.Tensor, rooms: torch.Tensor, updates: int, batch_size: int, lr: float,
                          seed: int) -> float:
    """Cross-entropy training of phi's logits on the room labels, with DSAA's optimizer and batch draws.
    Returns the training seconds."""
    from agents.common.networks import flush_denormals

    generator = torch.Generator().manual_seed(seed)
    optimizer = torch.optim.Adam(phi.parameters(), lr=lr)
    start = time.perf_counter()
    with flush_denormals():  # as train_abstraction does for every CNN
        for _ in range(updates):
            index = torch.randint(len(images), (batch_size,), generator=generator)
            loss = nn.functional.cross_entropy(phi(images[index]), rooms[index])
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
    return time.perf_counter() - start


def classifier_scores(phi, data_images: np.ndarray, data_rooms: np.ndarray, points, n_states: int) -> dict:
    """Accuracy on the training samples (doors left out) and the metrics of the argmax on every free cell."""
    from agents.dsaa.abstraction import abstraction_metrics
    from agents.common.networks import predict

    accuracy = float((predict(phi, data_images).argmax(axis=-1) == data_rooms).mean())
    metrics = abstraction_metrics(predict(phi, points["obs"]).argmax(axis=-1), n_states, points["rooms"])
    return {"accuracy": accuracy, "ari": metrics["adjusted_rand_index"], "balance": metrics["balance"]}


def true_rooms(layout, cells: np.ndarray) -> np.ndarray:
    """Each cell's room; a door is counted in the room of its first neighbour (in action order) that has one."""
    from suite.layout import MOVES

    def room(cell):
        if layout.room_of(cell) >= 0:
            return layout.room_of(cell)
        return next(layout.room_of(n) for n in (layout.step(cell, a) for a in range(len(MOVES)))
                    if layout.room_of(n) >= 0)

    return np.array([room(cell) for cell in map(tuple, cells)])


def loss_of_fixed_abstraction(logits: torch.Tensor, next_logits: torch.Tensor, terminated: torch.Tensor, space,
                              config, seed: int) -> dict:
    """DSAA's loss terms for a fixed phi, given as its logits on every sample: psi trained, then scored.

    The model's own `loss` computes every term (Gumbel sample, SR target, TD error, marginal entropy); phi
    is replaced by the identity, so that its input is the given logits.
    """
    from agents.dsaa.abstraction import AbstractionModel
    from agents.common.networks import seeded

    with seeded(seed):
        model = AbstractionModel(space, config)  # psi's initial weights as in the sweep's run of this seed
    model.phi = nn.Identity()
    optimizer = torch.optim.Adam(model.decoder.parameters(), lr=config.lr)
    generator = torch.Generator().manual_seed(seed)
    for _ in range(config.n_updates):
        index = torch.randint(len(logits), (config.batch_size,), generator=generator)
        loss, _ = model.loss(logits[index], next_logits[index], terminated[index], generator)
        optimizer.zero_grad(set_to_none=True)
        loss.backward()
        optimizer.step()
    parts = []
    with torch.no_grad():
        for _ in range(EVALUATION_BATCHES):  # the same generator goes on: batches the training did not draw
            index = torch.randint(len(logits), (config.batch_size,), generator=generator)
            parts.append(model.loss(logits[index], next_logits[index], terminated[index], generator)[1])
    fit = float(np.mean([p["fit"] for p in parts]))
    negentropy = float(np.mean([p["negentropy"] for p in parts]))
    return {"sr_error": fit, "negentropy": negentropy, "loss": fit + config.beta * negentropy}


def probe_seed(task: str, seed: int, steps: int, updates: int, batch_size: int) -> dict:
    import suite
    from agents.dsaa.abstraction import AbstractionConfig, AbstractionModel, evaluation_points
    from agents.common.explore import collect
    from agents.common.networks import seeded

    config = AbstractionConfig.for_task(task, "pixels", n_states=4, n_updates=updates, batch_size=batch_size)
    data = collect(task, "uniform", n_steps=steps, seed=seed, obs_type="pixels")
    env = suite.make(task, obs_type="pixels")
    layout = env.unwrapped.layout
    points = evaluation_points(env, task, "uniform")
    rooms = np.array([layout.room_of(tuple(cell)) for cell in data.cells])
    in_room = rooms >= 0
    room_obs, room_labels = data.obs[in_room], rooms[in_room]
    images, labels = torch.as_tensor(room_obs), torch.as_tensor(room_labels)
    row = {"task": task, "seed": seed, "steps": steps, "updates": updates, "batch_size": batch_size,
           "beta": config.beta}

    def fresh_phi(centred: bool):  # phi's initial weights exactly as in the sweep's DSAA run of this seed
        with seeded(seed):
            return AbstractionModel(data.obs_space, replace(config, centre_pixels=centred)).phi

    phi = fresh_phi(centred=False)
    cells = torch.as_tensor(points["obs"])
    row["init_feature_similarity"] = feature_similarity(phi, cells)
    with torch.no_grad():
        row["init_logit_std"] = float(phi(cells).std(dim=0).mean())
    row["probe_seconds"] = train_room_classifier(phi, images, labels, updates, batch_size, config.lr, seed)
    row.update({f"probe_{k}": v for k, v in classifier_scores(phi, room_obs, room_labels, points,
                                                               config.n_states).items()})

    phi = fresh_phi(centred=True)  # the shipped --centre-pixels encoder: it subtracts the data's mean image
    phi.set_mean_image(data.obs)
    row["centred_feature_similarity"] = feature_similarity(phi, cells)
    train_room_classifier(phi, images, labels, updates, batch_size, config.lr, seed)
    row.update({f"centred_{k}": v for k, v in classifier_scores(phi, room_obs, room_labels, points,
                                                                 config.n_states).items()})

    terminated = torch.as_tensor(data.terminated, dtype=torch.float32)
    one_hot = torch.eye(config.n_states) * ONE_HOT_LOGIT
    rooms_logits = one_hot[true_rooms(layout, data.cells)]
    next_rooms_logits = one_hot[true_rooms(layout, data.next_cells)]
    zeros = torch.zeros_like(rooms_logits)
    for name, (now, after) in {"rooms": (rooms_logits, next_rooms_logits), "constant": (zeros, zeros)}.items():
        scores = loss_of_fixed_abstraction(now, after, terminated, data.obs_space, config, seed)
        row.update({f"{name}_{k}": v for k, v in scores.items()})
    return {k: row[k] for k in FIELDS}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(prog="python -m eval.probe_pixels", description=__doc__.split("\n\n")[0])
    parser.add_argument("--task", default="fourrooms", choices=("fourrooms", "fourrooms_grid"))
    parser.add_argument("--steps", type=int, default=200_000, help="dataset size (the sweep: 50000 on fourrooms)")
    parser.add_argument("--updates", type=int, default=2000)
    parser.add_argument("--batch-size", type=int, default=256)
    parser.add_argument("--seeds", type=int, default=5, help="seeds 0 .. SEEDS-1")
    parser.add_argument("--out", default="runs/probe_pixels", help="folder for TASK.csv")
    args = parser.parse_args(argv)
    for name in ("steps", "updates", "batch_size", "seeds"):
        if getattr(args, name) < 1:
            parser.error(f"--{name.replace('_', '-')} must be at least 1, got {getattr(args, name)}")

    from eval.runner import one_thread

    rows = []
    with one_thread():  # as every sweep run
        for seed in range(args.seeds):
            rows.append(probe_seed(args.task, seed, args.steps, args.updates, args.batch_size))
            print(f"seed {seed}: " + ", ".join(f"{k} {rows[-1][k]:.3f}" for k in SHOWN), flush=True)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    with open(out / f"{args.task}.csv", "w", newline="") as handle:
        writer = csv.DictWriter(handle, FIELDS)
        writer.writeheader()
        writer.writerows(rows)
    print("| seed | " + " | ".join(SHOWN) + " |")
    print("|" + "---|" * (1 + len(SHOWN)))
    for row in rows:
        print(f"| {row['seed']} | " + " | ".join(f"{row[k]:.3f}" for k in SHOWN) + " |")
    print(f"wrote {out / (args.task + '.csv')}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
