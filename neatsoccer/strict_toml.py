"""Strict TOML loading into frozen dataclasses.

Every spec and config in neatsoccer is a frozen dataclass with defaults; a TOML table fills it.
Unknown keys, wrong types and values the dataclass rejects in ``__post_init__`` all become a
:class:`~neatsoccer.errors.SpecError` naming the file, the dotted key and the value.

Supported field types: ``bool``, ``int``, ``float`` (ints are accepted), ``str``, ``Literal``
of strings, nested dataclasses, ``tuple[float, float]`` (and other fixed tuples),
``tuple[X, ...]`` of any of these, ``dict[str, X]`` and ``X | None``.
"""

from __future__ import annotations

import dataclasses
import tomllib
import types
import typing
from pathlib import Path
from typing import Any, TypeVar, get_args, get_origin, get_type_hints

from neatsoccer.errors import SpecError, missing

T = TypeVar("T")


class FieldCheckError(ValueError):
    """Raised by a dataclass ``__post_init__`` to reject a value: (relative key, message).

    The loader prefixes the key with the table it was loading, so the message names the full
    dotted key. ``key`` may be empty for a check on the table as a whole.
    """

    def __init__(self, key: str, value: Any, expected: str) -> None:
        self.key = key
        self.value = value
        self.expected = expected
        super().__init__(f"{key} = {value!r}: {expected}")


def read_toml(path: str | Path) -> dict[str, Any]:
    """Parse a TOML file; a missing or malformed file is a SpecError naming it."""
    path = Path(path)
    try:
        with path.open("rb") as handle:
            return tomllib.load(handle)
    except FileNotFoundError:
        raise SpecError(path, "", missing(), "no such file") from None
    except IsADirectoryError:
        raise SpecError(path, "", missing(), "is a directory, expected a TOML file") from None
    except tomllib.TOMLDecodeError as exc:
        raise SpecError(path, "", missing(), f"not valid TOML ({exc})") from None
    except UnicodeDecodeError:
        raise SpecError(path, "", missing(), "not valid TOML (not UTF-8 text)") from None


def load_dataclass(cls: type[T], data: Any, source: str | Path | None, prefix: str = "") -> T:
    """Build ``cls`` from a parsed TOML table, strictly. ``prefix`` is the table's dotted key."""
    return _convert(cls, data, source, prefix)


def _join(prefix: str, key: str) -> str:
    if not prefix:
        return key
    if key.startswith("["):
        return prefix + key
    return f"{prefix}.{key}"


def _type_name(tp: Any) -> str:
    origin = get_origin(tp)
    if tp is float:
        return "a number"
    if tp is int:
        return "an integer"
    if tp is bool:
        return "true or false"
    if tp is str:
        return "a string"
    if origin is typing.Literal:
        return "one of " + ", ".join(repr(a) for a in get_args(tp))
    if dataclasses.is_dataclass(tp):
        return "a table"
    if origin is tuple:
        args = get_args(tp)
        if len(args) == 2 and args[1] is Ellipsis:
            return f"a list of {_type_name(args[0])}"
        return f"a list of {len(args)} values"
    if origin is dict:
        return "a table"
    return str(tp)


def _convert(tp: Any, value: Any, source: str | Path | None, key: str) -> Any:
    origin = get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        args = [a for a in get_args(tp) if a is not type(None)]
        if value is None:
            return None
        if len(args) == 1:
            return _convert(args[0], value, source, key)
        for arg in args:
            try:
                return _convert(arg, value, source, key)
            except SpecError:
                continue
        raise SpecError(source, key, value, "must be " + " or ".join(_type_name(a) for a in args))
    if tp is Any:
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise SpecError(source, key, value, "must be true or false")
        return value
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise SpecError(source, key, value, "must be an integer")
        return value
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise SpecError(source, key, value, "must be a number")
        result = float(value)
        if result != result or result in (float("inf"), float("-inf")):
            raise SpecError(source, key, value, "must be a finite number")
        return result
    if tp is str:
        if not isinstance(value, str):
            raise SpecError(source, key, value, "must be a string")
        return value
    if origin is typing.Literal:
        allowed = get_args(tp)
        if value not in allowed:
            raise SpecError(source, key, value, "must be " + _type_name(tp))
        return value
    if origin is tuple:
        args = get_args(tp)
        if not isinstance(value, list):
            raise SpecError(source, key, value, "must be " + _type_name(tp))
        if len(args) == 2 and args[1] is Ellipsis:
            return tuple(
                _convert(args[0], item, source, f"{key}[{i}]") for i, item in enumerate(value)
            )
        if len(value) != len(args):
            raise SpecError(source, key, value, "must be " + _type_name(tp))
        return tuple(
            _convert(arg, item, source, f"{key}[{i}]")
            for i, (arg, item) in enumerate(zip(args, value, strict=True))
        )
    if origin is dict:
        key_type, value_type = get_args(tp)
        if not isinstance(value, dict):
            raise SpecError(source, key, value, "must be a table")
        return {
            _convert(key_type, k, source, _join(key, str(k))): _convert(
                value_type, v, source, _join(key, str(k))
            )
            for k, v in value.items()
        }
    if dataclasses.is_dataclass(tp):
        return _convert_dataclass(tp, value, source, key)
    raise TypeError(f"strict_toml cannot load type {tp!r} (at {key})")


def _convert_dataclass(cls: Any, value: Any, source: str | Path | None, key: str) -> Any:
    if not isinstance(value, dict):
        raise SpecError(source, key, value, "must be a table")
    hints = get_type_hints(cls)
    fields = {f.name: f for f in dataclasses.fields(cls) if f.init}
    unknown = [k for k in value if k not in fields]
    if unknown:
        valid = ", ".join(sorted(fields))
        raise SpecError(source, _join(key, unknown[0]), value[unknown[0]],
                        f"unknown key; valid keys here: {valid}")
    kwargs = {}
    for name, field in fields.items():
        if name in value:
            kwargs[name] = _convert(hints[name], value[name], source, _join(key, name))
        elif field.default is dataclasses.MISSING and field.default_factory is dataclasses.MISSING:
            raise SpecError(source, _join(key, name), missing(),
                            f"required key is missing ({_type_name(hints[name])})")
    try:
        return cls(**kwargs)
    except FieldCheckError as exc:
        raise SpecError(source, _join(key, exc.key), exc.value, exc.expected) from None


def to_plain(obj: Any) -> Any:
    """A dataclass (or nested structure of them) as plain TOML/JSON-ready data."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        return {f.name: to_plain(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (list, tuple)):
        return [to_plain(v) for v in obj]
    if isinstance(obj, dict):
        return {k: to_plain(v) for k, v in obj.items()}
    return obj
