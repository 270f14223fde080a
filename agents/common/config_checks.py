"""Range checks for the agents' config dataclasses.

A config with a value out of range fails where it is built (in code, or by `eval.run --set`, which reports
the override as typed) with the field, the value and the valid range, instead of training on it: a
probability of 1.5 or a discount of 1.2 would otherwise run for an hour and produce numbers.

    def __post_init__(self):
        check_ranges(self, probability=("epsilon",), discount=("gamma",), count=("batch_size",))
"""

from __future__ import annotations

from numbers import Integral, Real


def _real(value) -> bool:
    return isinstance(value, Real) and not isinstance(value, bool)


def _integer(value) -> bool:
    return isinstance(value, Integral) and not isinstance(value, bool)


# kind -> (test, the valid values in words)
RANGES = {
    "positive": (lambda v: _real(v) and v > 0, "a number > 0"),
    "non_negative": (lambda v: _real(v) and v >= 0, "a number >= 0"),
    "probability": (lambda v: _real(v) and 0 <= v <= 1, "a probability in [0, 1]"),
    "discount": (lambda v: _real(v) and 0 <= v < 1, "a discount in [0, 1)"),
    "step_size": (lambda v: _real(v) and 0 < v <= 1, "a step size in (0, 1]"),
    "count": (lambda v: _integer(v) and v >= 1, "an integer >= 1"),
    "non_negative_count": (lambda v: _integer(v) and v >= 0, "an integer >= 0"),
    "layers": (lambda v: isinstance(v, tuple) and len(v) > 0 and all(_integer(w) and w >= 1 for w in v),
               "one or more layer widths, integers >= 1"),
}


def check_ranges(config, **fields_by_kind: tuple[str, ...]) -> None:
    """Raise ValueError naming the first field of `config` outside its kind's range (kinds: RANGES)."""
    for kind, names in fields_by_kind.items():
        if kind not in RANGES:
            raise ValueError(f"unknown range {kind!r}; valid ranges: {', '.join(RANGES)}")
        test, valid = RANGES[kind]
        for name in names:
            value = getattr(config, name)
            if not test(value):
                raise ValueError(f"{type(config).__name__}.{name} must be {valid}, got {value!r}")


def check_sum_at_most_one(config, *names: str) -> None:
    """Raise ValueError when probabilities of one draw (e.g. the lazy walk's branches) sum above 1."""
    total = sum(getattr(config, name) for name in names)
    if total > 1 + 1e-12:  # the tolerance: 0.7 + 0.3 and the like may round above 1
        parts = " + ".join(f"{name} ({getattr(config, name)!r})" for name in names)
        raise ValueError(f"{type(config).__name__}: {parts} must sum to at most 1, got {total!r}")


def check_one_of(config, name: str, valid: tuple[str, ...]) -> None:
    """Raise ValueError naming the field, its value and the valid ones unless the value is one of `valid`."""
    value = getattr(config, name)
    if value not in valid:
        raise ValueError(f"{type(config).__name__}.{name} must be one of {', '.join(valid)}, got {value!r}")
