"""Scenarios (SPEC §8): the shared TOML format, resolved and checked by the Rust
``lob-scenario`` crate (the same code the CLI uses), editable from Python.

A :class:`Scenario` holds the *resolved* scenario (every default applied, positions in the
local frame) as plain data, so it pickles and crosses process boundaries cheaply. Edit it
with attributes or dotted keys; every edit is checked, and a bad one is refused::

    s = lobcore.load_scenario("scenarios/thesis-single.toml")
    s.agent.speed_mps = 20.0
    s["goal.semi_major_m"] = 25.0
    s.targets[0].position = [100.0, 50.0]
"""

from __future__ import annotations

import copy
import json
import os
import warnings
from collections.abc import Iterator, Mapping
from typing import Any

from . import _lobcore

__all__ = ["Scenario", "load_scenario"]

_Key = str | int
_Path = tuple[_Key, ...]


def _split(key: str) -> _Path:
    parts: list[_Key] = []
    for part in key.split("."):
        parts.append(int(part) if part.isdigit() else part)
    return tuple(parts)


# Old field names still read and written, each with a DeprecationWarning: the old path and
# the field's name today (the scenario file's `[planner] keep_out_m` is read the same way).
_RENAMED: dict[_Path, str] = {("planner", "keep_out_m"): "keep_out_radius_m"}


def _current(path: _Path) -> _Path:
    """``path`` with an old field name replaced by its name today (warning once per use)."""
    for i in range(len(path), 0, -1):
        new = _RENAMED.get(path[:i])
        if new is not None:
            old = ".".join(map(str, path[:i]))
            current = path[: i - 1] + (new,) + path[i:]
            warnings.warn(
                f"scenario field {old!r} is deprecated: use {'.'.join(map(str, current[:i]))!r}",
                DeprecationWarning,
                stacklevel=4,
            )
            return current
    return path


def _get(data: Any, path: _Path) -> Any:
    node = data
    for i, key in enumerate(path):
        try:
            node = node[key]
        except (KeyError, IndexError, TypeError):
            where = ".".join(map(str, path[: i + 1]))
            raise KeyError(f"scenario has no field {where!r}") from None
    return node


class _View:
    """A live view of one section (a table or a list) of a scenario; edits go to it."""

    __slots__ = ("_root", "_path")

    def __init__(self, root: Scenario, path: _Path) -> None:
        object.__setattr__(self, "_root", root)
        object.__setattr__(self, "_path", path)

    def _node(self) -> Any:
        return _get(self._root._data, self._path)

    def __getattr__(self, name: str) -> Any:
        node = self._node()
        if isinstance(node, dict) and (name in node or self._path + (name,) in _RENAMED):
            return self._root._wrap(self._path + (name,))
        raise AttributeError(f"scenario section {'.'.join(map(str, self._path))!r} has no field {name!r}")

    def __setattr__(self, name: str, value: Any) -> None:
        self._root._set(self._path + (name,), value)

    def __getitem__(self, key: _Key) -> Any:
        return self._root._wrap(self._path + (key,))

    def __setitem__(self, key: _Key, value: Any) -> None:
        self._root._set(self._path + (key,), value)

    def __len__(self) -> int:
        return len(self._node())

    def __iter__(self) -> Iterator[Any]:
        node = self._node()
        if isinstance(node, list):
            return (self[i] for i in range(len(node)))
        return iter(list(node))

    def __dir__(self) -> list[str]:
        node = self._node()
        return sorted(node) if isinstance(node, dict) else []

    def __eq__(self, other: object) -> bool:
        if isinstance(other, _View):
            return bool(self._node() == other._node())
        return bool(self._node() == other)

    def __hash__(self) -> int:
        raise TypeError("scenario sections are mutable and unhashable")

    def to_dict(self) -> Any:
        """A deep copy of this section as plain Python data."""
        return copy.deepcopy(self._node())

    def __repr__(self) -> str:
        return f"<scenario section {'.'.join(map(str, self._path))}: {self._node()!r}>"


class Scenario:
    """A resolved, checked scenario. Build it with :func:`load_scenario`,
    :meth:`from_toml` or from the dict of :meth:`to_dict`."""

    __slots__ = ("_data",)
    _data: dict[str, Any]

    def __init__(self, data: Mapping[str, Any]) -> None:
        if not isinstance(data, Mapping):
            raise TypeError(f"Scenario(data) takes a mapping, got {type(data).__name__}")
        object.__setattr__(self, "_data", json.loads(_lobcore.check_scenario(dict(data))))

    @classmethod
    def from_toml(cls, text: str, name: str = "<string>") -> Scenario:
        """Parse a scenario's TOML text (``name`` is shown in error messages). Raises
        :class:`lobcore.ScenarioError` with ``line``/``column`` for a bad file."""
        return cls._trusted(_lobcore.parse_scenario(text, name))

    @classmethod
    def from_json(cls, text: str) -> Scenario:
        """The scenario of :meth:`to_json` (checked)."""
        return cls(json.loads(text))

    @classmethod
    def _trusted(cls, resolved_json: str) -> Scenario:
        s = object.__new__(cls)
        object.__setattr__(s, "_data", json.loads(resolved_json))
        return s

    def to_json(self) -> str:
        """The resolved scenario as JSON (what the simulator reads)."""
        return json.dumps(self._data)

    def to_dict(self) -> dict[str, Any]:
        """A deep copy of the resolved scenario as plain Python data."""
        return copy.deepcopy(self._data)

    def copy(self) -> Scenario:
        """An independent copy."""
        return Scenario._trusted(self.to_json())

    def replace(self, changes: Mapping[str, Any]) -> Scenario:
        """A copy with dotted-key changes applied, e.g.
        ``s.replace({"agent.speed_mps": 20.0, "goal.semi_major_m": 50.0})``."""
        new = self.copy()
        for key, value in changes.items():
            new[key] = value
        return new

    def _wrap(self, path: _Path) -> Any:
        path = _current(path)
        node = _get(self._data, path)
        if isinstance(node, (dict, list)):
            return _View(self, path)
        return node

    def _set(self, path: _Path, value: Any) -> None:
        if not path:
            raise KeyError("empty scenario key")
        path = _current(path)
        parent = _get(self._data, path[:-1])
        last = path[-1]
        where = ".".join(map(str, path))
        if isinstance(parent, dict):
            if last not in parent:
                raise KeyError(f"scenario has no field {where!r}")
        elif isinstance(parent, list):
            if not isinstance(last, int) or not -len(parent) <= last < len(parent):
                raise KeyError(f"scenario has no field {where!r}")
        else:
            raise KeyError(f"scenario field {'.'.join(map(str, path[:-1]))!r} is not a section")
        if isinstance(value, _View):
            value = value.to_dict()
        elif isinstance(value, Scenario):
            raise TypeError("cannot assign a Scenario into a scenario field")
        old = parent[last]
        parent[last] = value
        try:
            resolved = _lobcore.check_scenario(self._data)
        except _lobcore.LobError as exc:
            err = type(exc)(f"{where} = {value!r}: {exc}")
            for attr in ("problems", "file", "line", "column"):
                if hasattr(exc, attr):
                    setattr(err, attr, getattr(exc, attr))
            raise err from None
        finally:
            parent[last] = old
        # The scenario as the resolver made it (warnings included) replaces the old one.
        object.__setattr__(self, "_data", json.loads(resolved))

    def __getitem__(self, key: str) -> Any:
        return self._wrap(_split(key))

    def __setitem__(self, key: str, value: Any) -> None:
        self._set(_split(key), value)

    def __getattr__(self, name: str) -> Any:
        if name.startswith("__"):
            raise AttributeError(name)
        if name in self._data:
            return self._wrap((name,))
        raise AttributeError(f"scenario has no field {name!r}")

    def __setattr__(self, name: str, value: Any) -> None:
        self._set((name,), value)

    def __dir__(self) -> list[str]:
        return sorted(set(super().__dir__()) | set(self._data))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Scenario) and self._data == other._data

    def __hash__(self) -> int:
        raise TypeError("Scenario is mutable and unhashable")

    def __getstate__(self) -> dict[str, Any]:
        return {"json": self.to_json()}

    def __setstate__(self, state: dict[str, Any]) -> None:
        object.__setattr__(self, "_data", json.loads(state["json"]))

    def __repr__(self) -> str:
        d = self._data
        return (
            f"Scenario(name={d.get('name')!r}, targets={len(d.get('targets', []))}, "
            f"preset={d.get('planner', {}).get('preset')!r}, "
            f"goal_semi_major_m={d.get('goal', {}).get('semi_major_m')!r})"
        )


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Read, parse and resolve a scenario file (TOML). Raises
    :class:`lobcore.ScenarioError` (with ``file``, ``line``, ``column``, ``problems``)."""
    return Scenario._trusted(_lobcore.load_scenario_file(os.fspath(path)))
