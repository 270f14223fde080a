"""`eval.run --set METHOD.FIELD=VALUE`: change one setting of a method's config for an ablation.

    python -m eval.run --task arm2d_hard --preset paper --methods dsaa --set dsaa.abstraction.beta=2

FIELD is a dotted path into the method's config dataclass (`agents.registry.default_config`), e.g.
`abstraction.beta` or `options.n_updates` for DSAA. VALUE is read as the type the field already has (int,
float, bool or str); a tuple field takes comma-separated values. A changed config has another config
hash, so its runs are stored beside, never mixed with, the default's (and `eval.run` refuses to write both
into one `--out`).
"""

from __future__ import annotations

from dataclasses import dataclass, fields, is_dataclass, replace

_TRUE, _FALSE = ("true", "1", "yes"), ("false", "0", "no")


@dataclass(frozen=True)
class Override:
    method: str
    path: tuple[str, ...]
    value: str  # as typed; converted against the field's type when applied

    def __str__(self) -> str:
        return f"{self.method}.{'.'.join(self.path)}={self.value}"


def parse(text: str, methods: tuple[str, ...]) -> Override:
    """'dsaa.abstraction.beta=2' -> Override('dsaa', ('abstraction', 'beta'), '2'), for one of `methods`."""
    name, sep, value = text.partition("=")
    parts = name.strip().split(".")
    if not sep or len(parts) < 2 or not all(parts) or not value.strip():
        raise ValueError(f"--set {text!r}: expected METHOD.FIELD=VALUE, e.g. dsaa.abstraction.beta=2")
    if parts[0] not in methods:
        raise ValueError(f"--set {text!r}: method {parts[0]!r} is not run; the methods run are: {', '.join(methods)}")
    return Override(parts[0], tuple(parts[1:]), value.strip())


def _convert(text: str, current, where: str):
    if isinstance(current, bool):  # before int: bool is an int
        if text.lower() not in _TRUE + _FALSE:
            raise ValueError(f"{where}: {text!r} is not a bool; use true or false")
        return text.lower() in _TRUE
    if isinstance(current, tuple):
        return tuple(_convert(item.strip(), current[0] if current else "", where) for item in text.split(","))
    for kind in (int, float):
        if isinstance(current, kind):
            try:
                return kind(text)
            except ValueError:
                raise ValueError(f"{where}: {text!r} is not a{'n' if kind is int else ''} {kind.__name__}") from None
    if isinstance(current, str):
        return text
    raise ValueError(f"{where}: a field of type {type(current).__name__} cannot be set from the command line")


def apply(config, override: Override):
    """A copy of `config` with the override's field set (its type checked, nested dataclasses rebuilt)."""
    where = f"--set {str(override)!r}"  # quoted as parse() quotes what was typed
    if not is_dataclass(config):
        raise ValueError(f"{where}: {override.method} has no config to set")

    def set_in(obj, path: tuple[str, ...], walked: str):
        names = [f.name for f in fields(obj)]
        if path[0] not in names:
            raise ValueError(f"{where}: {type(obj).__name__} has no field {path[0]!r}; its fields: "
                             f"{', '.join(names)}")
        current, here = getattr(obj, path[0]), f"{walked}{path[0]}"
        if len(path) == 1:
            if is_dataclass(current):
                raise ValueError(f"{where}: {here} is a group of settings; name one of its fields: "
                                 f"{', '.join(f.name for f in fields(current))}")
            value = _convert(override.value, current, where)
        elif is_dataclass(current):
            value = set_in(current, path[1:], here + ".")
        else:
            raise ValueError(f"{where}: {here} is a single setting, it has no field {path[1]!r}")
        try:
            return replace(obj, **{path[0]: value})
        except ValueError as error:  # the config's own checks (e.g. an invalid choice)
            raise ValueError(f"{where}: {error}") from None

    return set_in(config, override.path, f"{override.method}.")


def apply_all(config, overrides, method: str):
    """`config` with every override of `method` applied, in order."""
    for override in overrides:
        if override.method == method:
            config = apply(config, override)
    return config
