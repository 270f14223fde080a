"""Checkpoints: a state dict (NAME.pt, loaded with weights_only=True) beside its metadata (NAME.json)."""

from __future__ import annotations

import json
import pickle
import zipfile
from pathlib import Path

import torch


def save(directory, name: str, state_dict: dict, meta: dict) -> Path:
    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    torch.save(state_dict, directory / f"{name}.pt")
    (directory / f"{name}.json").write_text(json.dumps(meta, indent=2, sort_keys=True))
    return directory / f"{name}.pt"


def load(directory, name: str) -> tuple[dict, dict]:
    """(state_dict, meta); a missing, corrupt or truncated checkpoint raises ValueError saying which file."""
    directory = Path(directory)
    weights, meta_path = directory / f"{name}.pt", directory / f"{name}.json"
    for path in (weights, meta_path):
        if not path.is_file():
            raise ValueError(f"checkpoint file {path} not found")
    try:
        meta = json.loads(meta_path.read_text())
    except json.JSONDecodeError as error:
        raise ValueError(f"checkpoint metadata {meta_path} is not valid JSON: {error}") from error
    try:
        state = torch.load(weights, weights_only=True, map_location="cpu")
    except (RuntimeError, EOFError, pickle.UnpicklingError, zipfile.BadZipFile, OSError) as error:
        raise ValueError(f"checkpoint weights {weights} are corrupt or truncated: {error}") from error
    if not isinstance(state, dict):
        raise ValueError(f"checkpoint weights {weights} hold a {type(state).__name__}, not a state dict")
    return state, meta
