"""The DSAA abstraction model M(phi, psi): a discrete abstraction learned through the successor representation.

phi maps an observation to N logits; a Gumbel-Softmax sample z = phi(x) (temperature tau) is the
differentiable soft one-hot abstract state, and `assign(obs)` its argmax. psi maps z to the successor
representation of the abstract state in R^N. The loss (paper Sec. 3, appendix A.1) is

    L = || psi(z) - [z + gamma * psi(z')] ||^2  +  beta * sum_s p(s) log p(s),   p = mean over the batch of z,

the TD error of the SR with the whole bracket held fixed (no gradient) and no bootstrap across a terminal
transition, plus beta times the negative entropy of the marginal over abstract states (the appendix and
the authors' code; the paper's Eq. 1 reads as a per-sample entropy, available as `entropy="per_sample"`).
The squared norm is summed over the N components and averaged over the batch.

    python -m agents.dsaa.abstraction --task fourrooms_grid --n-states 4 --dataset uniform --seed 0 --out runs/abs
"""

from __future__ import annotations

import contextlib
import json
import math
import sys
import time
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path

import numpy as np
import torch
from gymnasium import spaces
from torch import nn

import suite
from agents.common.config_checks import check_one_of, check_ranges
from agents.common.networks import flush_denormals, is_image_space, make_encoder, mlp, predict, seeded

ENTROPY_MODES = ("marginal", "per_sample")
RELAXATIONS = ("gumbel", "softmax")
DECODERS = ("sr", "reconstruction")


@dataclass(frozen=True)
class AbstractionConfig:
    """Hyper-parameters of M(phi, psi). Defaults: Arm2D (the authors' config files, reference-facts.md)."""

    n_states: int = 8  # N; Arm2D: authors' config
    tau: float = 0.5  # Gumbel-Softmax temperature; Arm2D: authors' config
    gamma: float = 0.95  # SR discount; Arm2D: authors' config
    beta: float = 25.0  # entropy weight; Arm2D: authors' code
    batch_size: int = 512  # Arm2D: authors' config
    n_updates: int = 20_000  # Arm2D: authors' config
    lr: float = 1e-3  # Adam; authors' config
    phi_hidden: tuple[int, ...] = (128, 256)  # paper appendix A.3.2 / authors' code
    psi_hidden: tuple[int, ...] = (64, 128)  # paper appendix A.3.2 / authors' code
    entropy: str = "marginal"  # "marginal" (appendix, code) or "per_sample" (Eq. 1 read literally)
    relaxation: str = "gumbel"  # "gumbel" or "softmax" (the appendix ablation)
    decoder: str = "sr"  # "sr" (psi) or "reconstruction" (the D-VAE ablation)
    # pixels only, this project's option (not the paper's): the CNN subtracts the training data's mean image.
    # Added after results were stored: left out of eval.run's config hash while False (eval.runner.config_json)
    centre_pixels: bool = field(default=False, metadata={"omit_at_default": True})
    # proprio only: False feeds phi the raw observation (degrees and the ball's coordinates on the arms), as
    # the authors' code does; True (this project's default) maps it to [-1, 1] first. On the arms the
    # choice decides whether beta 25 collapses the abstraction (docs/results.md); left out of the hash at True
    normalize_inputs: bool = field(default=True, metadata={"omit_at_default": True})

    def __post_init__(self):
        for name, valid in (("entropy", ENTROPY_MODES), ("relaxation", RELAXATIONS), ("decoder", DECODERS)):
            check_one_of(self, name, valid)
        if not (isinstance(self.n_states, int) and not isinstance(self.n_states, bool) and self.n_states >= 2):
            raise ValueError(f"AbstractionConfig.n_states must be an integer >= 2, got {self.n_states!r}")
        check_ranges(self, positive=("tau", "lr"), discount=("gamma",), non_negative=("beta",),
                     count=("batch_size", "n_updates"), layers=("phi_hidden", "psi_hidden"))

    @classmethod
    def for_task(cls, task: str, obs_type: str = "proprio", **overrides) -> "AbstractionConfig":
        """The paper's settings for a task family (and observation type), with overrides."""
        if suite.domain(task) == "maze":
            # FourRooms: N=4, tau 0.75, gamma 0.9, batch 1024, 5k updates, beta 10 (authors' code)
            base = cls(n_states=4, tau=0.75, gamma=0.9, beta=10.0, batch_size=1024, n_updates=5000)
        else:
            base = cls()  # Arm2D values; the paper reuses them for Arm10 (appendix A.5)
        if obs_type == "pixels":
            # This project's choice, not the paper's: with the CNN at a short budget (2k updates of 256),
            # beta 10 sends phi to the constant solution (Gumbel noise alone makes the marginal uniform; its
            # SR error, about 0.24, is lower than the rooms' partition's, about 1), seen on fourrooms_grid;
            # beta 2 leaves the SR term room. At the paper's 5k updates of 1024, beta 10 found the rooms
            # too (seed 0; docs/results.md, section 6).
            base = replace(base, beta=2.0)
        return replace(base, **overrides)


# ----------------------------------------------------------------------------- the math


ASSIGN_ONE_PASS_VALUES = 2**30  # AbstractionModel.assign: larger inputs are labelled in chunks
ASSIGN_CHUNK = 4096  # rows per chunk: about 1.2 GB of CNN activations for 64x64 RGB
_TINY = 1e-30  # stands in for an exact 0 probability in the entropy: p log p = -7e-29, no gradient


def gumbel_softmax(logits: torch.Tensor, tau: float, generator: torch.Generator | None) -> torch.Tensor:
    """A Gumbel-Softmax sample with noise from `generator` (torch's own uses the global RNG)."""
    uniform = torch.rand(logits.shape, generator=generator, device=logits.device).clamp_(1e-10, 1.0 - 1e-7)
    gumbel = -torch.log(-torch.log(uniform))
    return torch.softmax((logits + gumbel) / tau, dim=-1)


def negative_entropy(p: torch.Tensor, dim: int = -1) -> torch.Tensor:
    """sum p log p along `dim` (0 log 0 = 0, with a zero gradient there).

    xlogy's own gradient at p = 0 is NaN (log 0 times 0/0), and it poisons every weight in one update: on
    the arms with beta 2, a batch in which no sample gives some abstract state any probability (a
    Gumbel-Softmax probability that underflows to exactly 0) turned the whole model into NaN. An exact 0
    is swapped for a tiny constant, which carries no gradient; every p > 0 is computed as before, bit for
    bit.
    """
    p = torch.where(p == 0, torch.full_like(p, _TINY), p)
    return torch.sum(torch.xlogy(p, p), dim=dim)


def marginal_negentropy(z: torch.Tensor) -> torch.Tensor:
    """Negative entropy of the batch-mean assignment: minimised by using every abstract state equally."""
    return negative_entropy(z.mean(dim=0))


def per_sample_negentropy(z: torch.Tensor) -> torch.Tensor:
    """Mean negative entropy of each sample's assignment: minimised by making every assignment uniform."""
    return negative_entropy(z).mean()


def sr_target(z: torch.Tensor, psi_next: torch.Tensor, gamma: float, terminated: torch.Tensor) -> torch.Tensor:
    """The SR TD target z + gamma * psi(z'), without bootstrap after a terminal transition; no gradient."""
    with torch.no_grad():
        return z.detach() + gamma * (1.0 - terminated.float()).unsqueeze(-1) * psi_next.detach()


def sr_td_loss(psi_z: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """|| psi(z) - target ||^2, summed over the N components and averaged over the batch."""
    return torch.sum((psi_z - target) ** 2, dim=-1).mean()


# ----------------------------------------------------------------------------- the model


class AbstractionModel(nn.Module):
    """phi (encoder to N logits), and psi (SR decoder) or an observation decoder (the D-VAE ablation)."""

    def __init__(self, obs_space: spaces.Box, config: AbstractionConfig):
        super().__init__()
        self.obs_space = obs_space
        self.config = config
        n = config.n_states
        self.phi = make_encoder(obs_space, config.phi_hidden, n, centred=config.centre_pixels,
                                normalized=config.normalize_inputs)
        if config.decoder == "sr":
            self.decoder = mlp([n, *config.psi_hidden, n])
        else:
            self.decoder = mlp([n, *config.psi_hidden, int(np.prod(obs_space.shape))])

    def relax(self, logits: torch.Tensor, generator: torch.Generator | None) -> torch.Tensor:
        if self.config.relaxation == "gumbel":
            return gumbel_softmax(logits, self.config.tau, generator)
        return torch.softmax(logits, dim=-1)

    @torch.no_grad()
    def assign(self, obs) -> np.ndarray:
        """Integer abstract states (argmax of phi) for a batch of observations.

        One forward pass where the input has at most ASSIGN_ONE_PASS_VALUES values (every result in
        docs/results.md before 2026-12-15 was computed so, and a batch's size can change the last bits of
        a float); larger inputs go through in chunks of ASSIGN_CHUNK rows. 200k 64x64 RGB renders in one
        pass would need about 60 GB for the CNN's activations: one such run was killed for memory.
        """
        obs = np.asarray(obs)
        x = torch.as_tensor(obs)
        if x.shape == self.obs_space.shape:
            return self.phi(x.unsqueeze(0)).argmax(dim=-1).numpy()[0]
        if x.numel() <= ASSIGN_ONE_PASS_VALUES:
            return self.phi(x).argmax(dim=-1).numpy()
        return predict(self.phi, obs, ASSIGN_CHUNK).argmax(axis=-1)

    def _reconstruction_target(self, obs: torch.Tensor) -> torch.Tensor:
        if obs.dtype == torch.uint8:
            return obs.float().flatten(1) / 255.0
        return self.phi.normalize(obs).flatten(1)

    def loss(self, obs, next_obs, terminated, generator) -> tuple[torch.Tensor, dict]:
        z = self.relax(self.phi(obs), generator)
        if self.config.decoder == "sr":
            with torch.no_grad():
                psi_next = self.decoder(self.relax(self.phi(next_obs), generator))
            fit = sr_td_loss(self.decoder(z), sr_target(z, psi_next, self.config.gamma, terminated))
        else:
            fit = torch.sum((self.decoder(z) - self._reconstruction_target(obs)) ** 2, dim=-1).mean()
        negentropy = marginal_negentropy(z) if self.config.entropy == "marginal" else per_sample_negentropy(z)
        total = fit + self.config.beta * negentropy
        return total, {"fit": fit.item(), "negentropy": negentropy.item(), "loss": total.item()}


@dataclass
class TrainResult:
    model: AbstractionModel
    history: list[dict] = field(default_factory=list)  # loss parts every `log_every` updates
    seconds: float = 0.0
    optimizer: torch.optim.Optimizer | None = None  # its state, for a later call to go on from (`resume`)


def train_abstraction(
    obs: np.ndarray,
    next_obs: np.ndarray,
    terminated: np.ndarray,
    obs_space: spaces.Box,
    config: AbstractionConfig,
    seed: int,
    log_every: int = 100,
    progress=None,
    resume: TrainResult | None = None,
) -> TrainResult:
    """Trains M(phi, psi) on transitions; every random draw (init, batches, Gumbel noise) comes from `seed`.

    `resume`: an earlier call's result, whose model (trained in place) and Adam state go on learning from
    these transitions, as the authors' iterative loop trains one phi and psi throughout (experiments/dsaa.py);
    `seed` then draws only the batches and the Gumbel noise, and the model must have been made with `config`.
    """
    if len(obs) != len(next_obs) or len(obs) != len(terminated) or len(obs) == 0:
        raise ValueError(
            f"need equally many obs, next_obs and terminated (non-empty), got {len(obs)}, {len(next_obs)}, "
            f"{len(terminated)}"
        )
    if resume is None:
        with seeded(seed):  # initial weights from the seed, global generator left as it was
            model = AbstractionModel(obs_space, config)
        if config.centre_pixels:
            model.phi.set_mean_image(obs)
        optimizer = torch.optim.Adam(model.parameters(), lr=config.lr)
    else:
        if resume.model.config != config:
            raise ValueError(f"resume: the model to go on training was made with {resume.model.config}, not {config}")
        if resume.optimizer is None:
            raise ValueError("resume: the result has no optimizer")
        model, optimizer = resume.model, resume.optimizer
    generator = torch.Generator().manual_seed(seed)
    obs_t, next_t = torch.as_tensor(obs), torch.as_tensor(next_obs)
    term_t = torch.as_tensor(terminated, dtype=torch.float32)
    result = TrainResult(model, optimizer=optimizer)
    start = time.perf_counter()
    # pixels: flush denormals, or the CNN's updates slow down as its small gradients drift below 1e-38
    # (see flush_denormals); the MLP runs keep the default, which the committed results were made with
    with flush_denormals() if is_image_space(obs_space) else contextlib.nullcontext():
        for update in range(config.n_updates):
            index = torch.randint(len(obs_t), (config.batch_size,), generator=generator)
            loss, parts = model.loss(obs_t[index], next_t[index], term_t[index], generator)
            if not math.isfinite(parts["loss"]):  # a NaN or inf would silently become "one abstract state"
                raise FloatingPointError(
                    f"the abstraction loss is {parts['loss']} at update {update} of {config.n_updates} (fit "
                    f"{parts['fit']}, negentropy {parts['negentropy']}; beta {config.beta}, seed {seed}); "
                    f"the model diverged, its abstraction would be meaningless")
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            optimizer.step()
            if update % log_every == 0 or update == config.n_updates - 1:
                result.history.append({"update": update, **parts})
            if progress is not None:
                progress(update)
    result.seconds = time.perf_counter() - start
    return result


# ----------------------------------------------------------------------------- metrics


def balance(labels: np.ndarray, n_states: int) -> float:
    """Entropy of the abstract-state sizes over log N: 1 when all are equal, 0 when one takes all."""
    counts = np.bincount(np.asarray(labels), minlength=n_states).astype(np.float64)
    p = counts[counts > 0] / counts.sum()
    # + 0.0 turns the -0.0 of a single occupied state (-(1 * log 1)) into 0.0, so tables print "0.0".
    return float(-(p * np.log(p)).sum() / math.log(n_states)) + 0.0


def abstraction_metrics(labels: np.ndarray, n_states: int, rooms: np.ndarray | None = None) -> dict:
    """Balance, empty abstract states, and (where rooms exist) the adjusted Rand index against them.

    `rooms` holds a room id per labelled cell, -1 on doors; doors are left out of the ARI.
    """
    from sklearn.metrics import adjusted_rand_score

    labels = np.asarray(labels)
    metrics = {
        "balance": balance(labels, n_states),
        "empty_states": int(n_states - len(np.unique(labels))),
    }
    if rooms is not None:
        rooms = np.asarray(rooms)
        inside = rooms >= 0
        metrics["adjusted_rand_index"] = float(adjusted_rand_score(rooms[inside], labels[inside]))
        metrics["room_purity"] = room_purity(labels[inside], rooms[inside])
    return metrics


def room_purity(labels: np.ndarray, rooms: np.ndarray) -> float:
    """The fraction of cells whose abstract state's most common room is their own room.

    1 when every abstract state lies inside one room, whatever N: with N > 4 an abstraction can refine
    the rooms (purity 1) while its adjusted Rand index against the four rooms stays below 1.
    """
    labels, rooms = np.asarray(labels), np.asarray(rooms)
    agree = sum(np.bincount(rooms[labels == s]).max() for s in np.unique(labels))
    return float(agree / len(labels))


# ----------------------------------------------------------------------------- checkpoints


def save_checkpoint(model: AbstractionModel, directory: Path, extra: dict | None = None) -> Path:
    """Writes abstraction.pt (state dict) and abstraction.json (config and observation space)."""
    from agents.dsaa.checkpoint import save

    return save(
        directory, "abstraction", model.state_dict(),
        {"config": asdict(model.config), "obs_space": _space_to_json(model.obs_space), **(extra or {})},
    )


def load_checkpoint(directory: Path) -> AbstractionModel:
    from agents.dsaa.checkpoint import load

    state, meta = load(directory, "abstraction")
    try:
        config = AbstractionConfig(**{k: tuple(v) if isinstance(v, list) else v for k, v in meta["config"].items()})
        model = AbstractionModel(_space_from_json(meta["obs_space"]), config)
        model.load_state_dict(state)
    except (KeyError, TypeError, RuntimeError, ValueError) as error:
        raise ValueError(f"checkpoint in {directory} does not match an abstraction model: {error}") from error
    return model


def _space_to_json(space: spaces.Box) -> dict:
    return {"low": space.low.tolist(), "high": space.high.tolist(), "dtype": str(space.dtype)}


def _space_from_json(data: dict) -> spaces.Box:
    dtype = np.dtype(data["dtype"])
    return spaces.Box(np.array(data["low"], dtype=dtype), np.array(data["high"], dtype=dtype), dtype=dtype)


# ----------------------------------------------------------------------------- command line


def evaluation_points(env, task: str, dataset_name: str):
    """Observations to picture and score the abstraction on, with what each stands for.

    FourRooms: every free cell (and, for the noisy dataset, with each value of the noise bit).
    Arms: a slice over joints 1 and 2 in 5-degree steps, other joints at 0, ball at its start.
    """
    base = env.unwrapped
    if suite.domain(task) == "maze":
        cells = list(base.layout.free_cells)
        obs = np.array([base.observation_at(cell) for cell in cells])
        if dataset_name == "noisy":
            obs = np.concatenate([np.hstack([obs, np.full((len(obs), 1), bit, obs.dtype)]) for bit in (0, 1)])
            cells = cells * 2
        return {"kind": "cells", "obs": obs, "cells": cells, "rooms": np.array([base.room_of(c) for c in cells])}
    angles = np.arange(-90, 91, 5)
    poses = [np.r_[a1, a2, np.zeros(base.n_joints - 2)] for a1 in angles for a2 in angles]
    return {"kind": "slice", "obs": np.array([base.observation_at(p) for p in poses]), "angles": angles}


def picture_abstraction(model: AbstractionModel, graph, task: str, obs_type: str, dataset_name: str, label: str,
                        out, data=None) -> dict:
    """Writes abstraction.png (cells coloured by abstract state, or an arm slice) and graph.png into `out`,
    and on the arms, given the proprio `data` the model was trained on, poses.png (poses per abstract state
    and at the crossings between them); returns the abstraction's metrics (adjusted Rand index against the
    rooms where there are rooms)."""
    from agents.common.plots import plot_cells, plot_graph, plot_poses, plot_slice

    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    n_states = model.config.n_states
    env = suite.make(task, obs_type=obs_type)
    points = evaluation_points(env, task, dataset_name)
    labels = model.assign(points["obs"])
    if points["kind"] == "cells":
        metrics = abstraction_metrics(labels, n_states, points["rooms"])
        if dataset_name == "noisy":  # each cell twice, noise bit 0 then 1: does the abstraction ignore the bit?
            half = len(labels) // 2
            metrics["noise_invariance"] = float(np.mean(labels[:half] == labels[half:]))
        shown = dict(zip(points["cells"][: len(env.unwrapped.layout.free_cells)], labels.tolist()))
        plot_cells(shown, env.unwrapped.layout.shape, n_states, label, out / "abstraction.png")
    else:
        metrics = abstraction_metrics(labels, n_states)
        n = len(points["angles"])
        plot_slice(labels.reshape(n, n), points["angles"], n_states, label, out / "abstraction.png")
        if data is not None and obs_type == "proprio":
            plot_poses(env.unwrapped, data.obs, model.assign(data.obs), model.assign(data.next_obs), n_states, label,
                       out / "poses.png")
    plot_graph(graph, label, out / "graph.png")
    return metrics


def main(argv=None) -> int:
    import argparse

    from agents.common.explore import DATASETS, TransitionDataset, collect
    from agents.dsaa.graph import AbstractGraph
    parser = argparse.ArgumentParser(prog="python -m agents.dsaa.abstraction",
                                     description="Train a DSAA abstraction and picture it.")
    parser.add_argument("--task", default="fourrooms_grid", help=f"one of: {', '.join(suite.TASKS)}")
    parser.add_argument("--n-states", type=int, default=None, help="N (default: the paper's for the task)")
    parser.add_argument("--dataset", default="uniform",
                        help=f"an exploration policy ({', '.join(DATASETS)}) or a saved dataset .npz")
    parser.add_argument("--steps", type=int, default=None,
                        help="dataset size in env steps (default 200000 on FourRooms, 100000 on arms)")
    parser.add_argument("--updates", type=int, default=None, help="abstraction updates (default: the paper's)")
    parser.add_argument("--batch-size", type=int, default=None, help="default: the paper's")
    parser.add_argument("--obs-type", default="proprio", choices=["proprio", "pixels"],
                        help="proprio (default: the MLP encoder) or pixels (the CNN)")
    parser.add_argument("--entropy", default="marginal", choices=ENTROPY_MODES,
                        help="marginal (default: the entropy of the batch's mean assignment, as the authors' code) "
                             "or per_sample (the appendix's ablation)")
    parser.add_argument("--relaxation", default="gumbel", choices=RELAXATIONS,
                        help="gumbel (default: Gumbel-softmax) or softmax (the appendix's ablation)")
    parser.add_argument("--decoder", default="sr", choices=DECODERS,
                        help="sr (default: the successor representation psi) or reconstruction (the D-VAE "
                             "ablation)")
    parser.add_argument("--beta", type=float, default=None, help="entropy weight (default: the paper's)")
    parser.add_argument("--centre-pixels", action="store_true",
                        help="pixels: the CNN subtracts the data's mean image from its inputs (not the paper's)")
    parser.add_argument("--raw-inputs", action="store_true",
                        help="proprio: phi sees the raw observation, as the authors' code (default: scaled to [-1, 1])")
    parser.add_argument("--seed", type=int, default=0, help="seed of the data and the training (default 0)")
    parser.add_argument("--out", default="runs/abstraction", help="output folder")
    args = parser.parse_args(argv)
    if args.task not in suite.TASKS:
        parser.error(f"unknown task {args.task!r}; valid tasks: {', '.join(suite.TASKS)}")
    if args.centre_pixels and args.obs_type != "pixels":
        parser.error(f"--centre-pixels needs --obs-type pixels, got --obs-type {args.obs_type}")
    if args.raw_inputs and args.obs_type != "proprio":
        parser.error(f"--raw-inputs needs --obs-type proprio, got --obs-type {args.obs_type}")
    if not args.dataset.endswith(".npz") and args.dataset not in DATASETS:
        parser.error(f"unknown dataset {args.dataset!r}; valid: {', '.join(DATASETS)} or a .npz file")
    for flag, value, least in (("--seed", args.seed, 0), ("--steps", args.steps, 1), ("--updates", args.updates, 1),
                               ("--batch-size", args.batch_size, 1)):
        if value is not None and value < least:
            parser.error(f"{flag} must be an integer >= {least}, got {value}")

    overrides = {k: v for k, v in {"n_states": args.n_states, "n_updates": args.updates, "batch_size": args.batch_size,
                                   "beta": args.beta}.items() if v is not None}
    try:
        config = AbstractionConfig.for_task(args.task, args.obs_type, entropy=args.entropy,
                                            relaxation=args.relaxation, decoder=args.decoder,
                                            centre_pixels=args.centre_pixels,
                                            normalize_inputs=not args.raw_inputs, **overrides)
        if args.dataset.endswith(".npz"):
            data = TransitionDataset.load(args.dataset)
            dataset_name = data.meta["policy"]
        else:
            steps = args.steps or (200_000 if suite.domain(args.task) == "maze" else 100_000)
            data = collect(args.task, args.dataset, n_steps=steps, seed=args.seed, obs_type=args.obs_type)
            dataset_name = args.dataset
    except ValueError as error:
        parser.error(str(error))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    start = time.perf_counter()
    result = train_abstraction(data.obs, data.next_obs, data.terminated, data.obs_space, config, seed=args.seed)
    model = result.model
    states, next_states = model.assign(data.obs), model.assign(data.next_obs)
    graph = AbstractGraph.from_transitions(states, next_states, config.n_states)

    label = f"{data.meta['task']}, {dataset_name} data, N={config.n_states}, seed {args.seed}"
    metrics = picture_abstraction(model, graph, data.meta["task"], data.meta["obs_type"], dataset_name, label, out,
                                  data)
    metrics.update({
        "dataset_balance": balance(states, config.n_states),
        "final_sr_loss" if config.decoder == "sr" else "final_reconstruction_loss": result.history[-1]["fit"],
        "edges": len(graph.edges()),
        "train_seconds": result.seconds,
        "wall_seconds": time.perf_counter() - start,
        "n_transitions": len(data),
        "config": asdict(config),
        "dataset": {k: data.meta[k] for k in ("task", "policy", "n_steps", "seed", "obs_type")},
        "command": "python -m agents.dsaa.abstraction " + " ".join(argv if argv is not None else sys.argv[1:]),
    })
    (out / "metrics.json").write_text(json.dumps(metrics, indent=2))
    save_checkpoint(model, out, {"dataset": metrics["dataset"]})
    scores = ", ".join(f"{k} {metrics[k]:.3f}" for k in ("adjusted_rand_index", "balance") if k in metrics)
    print(f"{label}: {scores}, {metrics['edges']} edges, {result.seconds:.1f} s; wrote {out}/")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
