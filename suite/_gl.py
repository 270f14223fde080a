"""Choosing MuJoCo's headless OpenGL backend, and explaining it when none works.

MuJoCo fixes its GL backend when `mujoco` is first imported (from the
`MUJOCO_GL` environment variable), so the choice has to happen before that.
`select_backend()` runs when `suite` is imported: if the user has not set
`MUJOCO_GL`, it picks EGL when libEGL can be found and OSMesa otherwise. It only
looks for shared libraries; no GL context is created until something renders,
so proprioceptive use never touches GL.
"""

from __future__ import annotations

import ctypes.util
import os
import sys

# backend -> (shared library it loads, Debian packages that provide a software build)
BACKENDS = {
    "egl": ("EGL", "libegl1 libgl1-mesa-dri"),
    "osmesa": ("OSMesa", "libosmesa6"),
}

#: What this process tried, in order, for error messages: [(MUJOCO_GL value, outcome)].
TRIED: list[tuple[str, str]] = []


def select_backend() -> str | None:
    """Sets MUJOCO_GL (and PYOPENGL_PLATFORM) unless the user already chose; returns the value in force."""
    chosen = os.environ.get("MUJOCO_GL")
    if chosen is not None:
        TRIED.append((chosen, "set by the user"))
        return chosen
    if "mujoco" in sys.modules:  # too late to choose: MuJoCo picked its default (GLFW)
        TRIED.append(("glfw", "mujoco was imported before suite, with MUJOCO_GL unset"))
        return None
    for backend, (library, _packages) in BACKENDS.items():
        if ctypes.util.find_library(library) is None:
            TRIED.append((backend, f"lib{library} not found"))
            continue
        os.environ["MUJOCO_GL"] = backend
        os.environ.setdefault("PYOPENGL_PLATFORM", backend)
        TRIED.append((backend, "selected"))
        return backend
    return None


class RenderingUnavailableError(RuntimeError):
    """Raised when a pixel observation or render is requested but no GL backend works."""


def unavailable_error(cause: BaseException) -> RenderingUnavailableError:
    tried = "; ".join(f"MUJOCO_GL={value!r}: {outcome}" for value, outcome in TRIED) or "none"
    hints = "; ".join(f"MUJOCO_GL={b} needs {pkgs}" for b, (_, pkgs) in BACKENDS.items())
    return RenderingUnavailableError(
        f"offscreen rendering failed ({type(cause).__name__}: {cause}). Tried: {tried}. "
        f"Headless rendering needs one of: {hints} (Debian/Ubuntu: apt-get install ...). "
        "Proprioceptive observations (obs_type='proprio', render_mode=None) need no GL."
    )
