"""The evaluation: runs, the results store, leaderboards, the report's experiments and their archives."""

import importlib.util
import sys
from pathlib import Path


def _prefer_our_packages() -> None:
    """Run from a folder that has its own `agents/` or `suite/` (OGBench's layout has `agents/` at the top),
    `python -m eval.run` would import that folder's package, which comes first on sys.path, instead of
    dsaa-bench's, and fail on `agents.registry`. Ours are put first, and a warning names the folder's."""
    ours = Path(__file__).resolve().parent.parent
    for name in ("suite", "agents"):
        loaded = sys.modules.get(name)
        if loaded is not None:
            places = list(getattr(loaded, "__path__", []))
        else:
            spec = importlib.util.find_spec(name)
            places = list(spec.submodule_search_locations or []) if spec else []
        theirs = [p for p in places if not Path(p).resolve().is_relative_to(ours)]
        if not theirs:
            continue
        print(f"dsaa-bench: {theirs[0]} shadows dsaa-bench's `{name}` package here; eval uses dsaa-bench's. A "
              f"method of yours in that folder is not importable as `{name}.…`: give its package another name",
              file=sys.stderr)
        sys.path.insert(0, str(ours))
        for module in [m for m in sys.modules if m == name or m.startswith(name + ".")]:
            del sys.modules[module]
        importlib.invalidate_caches()


_prefer_our_packages()

# MuJoCo fixes its GL backend when it is first imported: `suite` chooses it (suite._gl), so it comes first.
import suite  # noqa: E402,F401
