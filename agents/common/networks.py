"""Networks shared by every method: observation normalisation, MLP trunks, a small CNN.

`make_encoder(space, out_dim)` picks the encoder from the observation space:
a Box of rank 1 gets an MLP, an image Box (H, W, C) of uint8 gets the CNN.
"""

from __future__ import annotations

import contextlib

import numpy as np
import torch
from gymnasium import spaces
from torch import nn


def mlp(sizes: list[int], activation=nn.LeakyReLU) -> nn.Sequential:
    """Linear layers of the given sizes with `activation` between them (none after the last)."""
    layers: list[nn.Module] = []
    for i, (n_in, n_out) in enumerate(zip(sizes[:-1], sizes[1:])):
        layers.append(nn.Linear(n_in, n_out))
        if i < len(sizes) - 2:
            layers.append(activation())
    return nn.Sequential(*layers)


class Normalize(nn.Module):
    """Maps a bounded Box observation to [-1, 1] per dimension (unbounded dims pass through)."""

    def __init__(self, space: spaces.Box):
        super().__init__()
        low, high = space.low.astype(np.float64), space.high.astype(np.float64)
        bounded = np.isfinite(low) & np.isfinite(high) & (high > low)
        centre = np.where(bounded, (low + high) / 2, 0.0)
        scale = np.where(bounded, (high - low) / 2, 1.0)
        self.register_buffer("centre", torch.as_tensor(centre, dtype=torch.float32))
        self.register_buffer("scale", torch.as_tensor(scale, dtype=torch.float32))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return (x.float() - self.centre) / self.scale


class MLPEncoder(nn.Module):
    """Proprioceptive input: normalise (unless `normalized=False`: the raw values, as the DSAA authors'
    code feeds them), then an MLP (hidden sizes as given)."""

    def __init__(self, space: spaces.Box, hidden: tuple[int, ...], out_dim: int, normalized: bool = True):
        super().__init__()
        self.normalize = Normalize(space)  # kept either way: the D-VAE's reconstruction target reads it
        self.normalized = normalized
        self.net = mlp([int(np.prod(space.shape)), *hidden, out_dim])

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.net((self.normalize(x) if self.normalized else x.float()).flatten(1))


class CNNEncoder(nn.Module):
    """Pixel input (H, W, C) uint8, scaled to [0, 1]; then

    conv 3x3 (16, stride 2) - conv 3x3 (32, stride 2) - conv 3x3 (32, stride 2) - flatten - MLP(hidden) - out,
    LeakyReLU throughout, padding 1, no biases, then LayerNorm. Three strided layers take 19x19 to 3x3 and
    64x64 to 8x8, so that the MLP sees a few hundred features on either; small enough to train at hundreds of
    updates per minute on a CPU. The paper does not give its image architecture.
    """

    def __init__(self, space: spaces.Box, hidden: tuple[int, ...], out_dim: int, centred: bool = False):
        super().__init__()
        height, width, channels = space.shape
        # centred: subtract `mean_image` (set it from the data with `set_mean_image`) from every input first.
        # On a 64x64 render the walls and floor, the same in every frame, dominate the normalised features:
        # the fresh CNN sees every position of the point mass alike (feature cosine 0.999), and even trained
        # on the room labels it cannot tell them apart; minus the mean image, only what moves is left
        # (eval/probe_pixels.py; the scalability section of docs/results.md). Off by default: the paper's CNN is
        # not centred.
        self.centred = centred
        if centred:
            self.register_buffer("mean_image", torch.zeros(space.shape, dtype=torch.float32))
        self.conv = nn.Sequential(
            nn.Conv2d(channels, 16, 3, stride=2, padding=1, bias=False), nn.LeakyReLU(),
            nn.Conv2d(16, 32, 3, stride=2, padding=1, bias=False), nn.LeakyReLU(),
            nn.Conv2d(32, 32, 3, stride=2, padding=1, bias=False), nn.LeakyReLU(),
            nn.Flatten(),
        )
        with torch.no_grad():
            n_flat = self.conv(torch.zeros(1, channels, height, width)).shape[1]
        # Bias-free convolutions and a LayerNorm on their features: with biases, a sparse image (the grid's
        # single lit pixel) gives features that the biases dominate, phi starts constant and the entropy
        # term keeps it there (seen here: every cell in one abstract state). Without them the features
        # are zero away from what the image shows, and normalised they differ from the first update on.
        self.norm = nn.LayerNorm(n_flat)
        self.head = mlp([n_flat, *hidden, out_dim])

    def set_mean_image(self, images: np.ndarray) -> None:
        """Sets the image a centred encoder subtracts: the mean of `images` (N, H, W, C)."""
        if not self.centred:
            raise ValueError("set_mean_image needs a CNNEncoder built with centred=True")
        mean = np.mean(images, axis=0, dtype=np.float64)
        if mean.shape != tuple(self.mean_image.shape):
            raise ValueError(f"images of shape {mean.shape} for an encoder of {tuple(self.mean_image.shape)} inputs")
        self.mean_image.copy_(torch.as_tensor(mean, dtype=torch.float32))

    def features(self, x: torch.Tensor) -> torch.Tensor:
        """The LayerNorm-ed conv features of images (N, H, W, C), centred first if the encoder is."""
        x = x.float() - self.mean_image if self.centred else x.float()
        return self.norm(self.conv(x.permute(0, 3, 1, 2) / 255.0))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return self.head(self.features(x))


def is_image_space(space: spaces.Space) -> bool:
    return isinstance(space, spaces.Box) and len(space.shape) == 3 and space.dtype == np.uint8


def make_encoder(space: spaces.Space, hidden: tuple[int, ...], out_dim: int, centred: bool = False,
                 normalized: bool = True) -> nn.Module:
    """The encoder for an observation space: CNN for uint8 images (H, W, C), MLP for flat Boxes.

    `centred` (images only): the CNN subtracts a mean image from its inputs (see CNNEncoder).
    `normalized=False` (flat Boxes only): the MLP sees the raw values (see MLPEncoder)."""
    if is_image_space(space):
        if not normalized:
            raise ValueError("normalized=False is for flat Box observations; images are always scaled to [0, 1]")
        return CNNEncoder(space, hidden, out_dim, centred)
    if centred:
        raise ValueError(f"centred encoders are for images (uint8 Box (H, W, C)); got observation space {space}")
    if isinstance(space, spaces.Box) and len(space.shape) == 1:
        return MLPEncoder(space, hidden, out_dim, normalized)
    raise ValueError(
        f"no encoder for observation space {space}; supported: Box of rank 1 (proprio) "
        "or uint8 Box (H, W, C) (pixels); for a Dict, pick one entry"
    )


def seeded(seed: int):
    """A context in which torch's global generator is seeded with `seed` and restored afterwards.

    Module constructors (nn.Linear, nn.Conv2d) draw their initial weights from the global generator;
    building them inside `with seeded(seed):` makes the weights a function of `seed` alone without
    leaving global state changed.
    """

    @contextlib.contextmanager
    def _ctx():
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            yield

    return _ctx()


@contextlib.contextmanager
def flush_denormals():
    """A context in which torch flushes denormal floats (below about 1.2e-38) to zero; off again after.

    Why: training the CNN on the grid's sparse images (one lit pixel), gradients and Adam's second moments
    drift into the denormal range, which x86 CPUs compute many times slower. At the paper's 1024 per batch,
    updates 200 to 300 took 4.6 times as long as flushed, and the gap kept growing (bench/cnn_denormals.py,
    docs/performance.md); flushed, every update costs the same. Normal floats are unaffected.
    """
    torch.set_flush_denormal(True)
    try:
        yield
    finally:
        torch.set_flush_denormal(False)  # torch's default; it has no getter to restore another value from


@torch.no_grad()
def predict(net: nn.Module, observations, batch_size: int = 4096) -> np.ndarray:
    """net(observations) as a numpy array, in batches (datasets of images do not fit one forward pass)."""
    observations = np.asarray(observations)
    outputs = [net(torch.as_tensor(observations[i:i + batch_size])).numpy()
               for i in range(0, len(observations), batch_size)]
    return np.concatenate(outputs) if outputs else np.zeros((0,))
