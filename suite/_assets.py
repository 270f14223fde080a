"""Locating the MJCF files in `assets/mjcf/`, for source trees and installed wheels."""

from __future__ import annotations

import sys
from pathlib import Path

_CANDIDATES = (
    Path(__file__).resolve().parent.parent / "assets" / "mjcf",  # source tree / editable install
    Path(sys.prefix) / "share" / "dsaa-bench" / "mjcf",  # wheel (pyproject data-files)
)


def mjcf_dir() -> Path:
    """The folder holding the suite's MJCF models."""
    for candidate in _CANDIDATES:
        if (candidate / "common.xml").is_file():
            return candidate
    tried = ", ".join(str(c) for c in _CANDIDATES)
    raise FileNotFoundError(f"dsaa-bench MJCF assets not found; looked in: {tried}")


def mjcf_path(name: str) -> Path:
    path = mjcf_dir() / name
    if not path.is_file():
        raise FileNotFoundError(f"no MJCF file {name!r} in {mjcf_dir()}")
    return path
