"""Replay a recorded log of bearings (SPEC §9): ``lobcore.replay(path_or_dataframe, ...)``.

The same library as ``lob-cli replay`` (the Rust crate ``lob-io``) does the work, so
``replay(path, **options).to_dict()`` equals ``lob-cli replay path --format json`` with the
same options. :class:`ReplayEngine` is the same replay fed one row at a time (rows as
they arrive). Keywords mirror the CLI flags (``--epsilon-deg`` → ``epsilon_deg``, …); names
are the core's (policy ``skip``/``stop``/``drop``/``drop_lp``/``inflate``; estimator
``ple``/``bias_compensated_ple`` (alias ``bc-ple``)/``ml``/``huber``/``andrews``/``stansfield``).
A keyword left at ``None`` takes the library's default (the CLI's: ``lob-cli replay --help``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any, Literal, TypedDict, Unpack

from ._lobcore import InputError, ReplayResult, replay_path, replay_table
from ._lobcore import ReplayEngine as _NativeReplayEngine

__all__ = ["replay", "ReplayEngine", "ReplayResult", "ReplayKeywords", "FileReplayKeywords"]


def _cell(v: Any) -> Any:
    """A table value as the native reader takes it: float, str or None (missing)."""
    if v is None:
        return None
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return v  # refused by the native reader with a clear message
    if isinstance(v, int) and abs(v) > 2**53:
        return str(v)  # kept exact (as the CSV's text): a float would merge nearby labels
    try:
        x = float(v)
    except (TypeError, ValueError):
        return str(v)
    return None if math.isnan(x) else x


def _table(data: Any) -> tuple[list[str], list[list[Any]]]:
    """Headers and columns of a pandas DataFrame or a mapping of column name → values."""
    if hasattr(data, "columns") and hasattr(data, "__getitem__"):
        headers = [str(c) for c in data.columns]
        twice = sorted({h for h in headers if headers.count(h) > 1})
        if twice:
            raise InputError(f"replay: the DataFrame has duplicate columns {twice}: each column must appear once")
        columns = [[_cell(v) for v in data[c].tolist()] for c in data.columns]
        return headers, columns
    if isinstance(data, Mapping):
        headers = [str(k) for k in data]
        columns = [[_cell(v) for v in data[k]] for k in data]
        return headers, columns
    raise TypeError(
        f"replay: expected a path, a pandas DataFrame or a mapping of columns, got {type(data).__name__}"
    )


class ReplayKeywords(TypedDict, total=False):
    """The replay options shared by :func:`replay` and :class:`ReplayEngine`, each the CLI
    flag of the same name (``--epsilon-deg`` → ``epsilon_deg``); ``None`` or absent takes
    the library's default."""

    epsilon_deg: float | None
    bearing_convention: Literal["azimuth", "math"] | None
    origin: tuple[float, float] | None
    allow_far_origin: bool | None
    policy: str | None
    max_drops: int | None
    inflate_factor: float | None
    inflate_max_deg: float | None
    ellipse: Literal["vertex", "area", "enclosing"] | None
    estimator: str | None
    near_field_m: float | None
    min_confidence: float | None
    position_sigma_m: float | None
    uere_m: float | None
    declination_deg: float | None
    confidence: float | None
    sigma: Literal["estimated", "given"] | None
    columns: Mapping[str, str] | None
    strict_columns: bool | None


class FileReplayKeywords(ReplayKeywords, total=False):
    """:class:`ReplayKeywords` and the options of a whole-log :func:`replay`."""

    device_sigma_deg: float | None


def _options(caller: str, allowed: frozenset[str], keywords: Mapping[str, Any]) -> dict[str, Any]:
    """The options dict of the native replay: the keywords that were given (``None``: the
    library's default); a keyword the caller does not take is a :class:`TypeError`, as for
    any Python function."""
    unknown = sorted(set(keywords) - allowed)
    if unknown:
        raise TypeError(f"{caller}() got an unexpected keyword argument {unknown[0]!r}")
    options = {k: v for k, v in keywords.items() if v is not None}
    if "columns" in options:
        options["columns"] = dict(options["columns"])
    return options


_REPLAY_KEYWORDS = ReplayKeywords.__required_keys__ | ReplayKeywords.__optional_keys__
_FILE_REPLAY_KEYWORDS = FileReplayKeywords.__required_keys__ | FileReplayKeywords.__optional_keys__


def replay(
    source: str | os.PathLike[str] | Any,
    *,
    name: str | None = None,
    error_model: str | os.PathLike[str] | None = None,
    telemetry: str | os.PathLike[str] | None = None,
    **keywords: Unpack[FileReplayKeywords],
) -> ReplayResult:
    """Localize the emitter(s) of a recorded log; every row gets a status.

    ``source`` is a log file (generic CSV with a header, or KrakenSDR DoA lines), a pandas
    DataFrame, or a mapping of column name → values (columns ``lat``, ``lon``,
    ``bearing_deg`` and optionally ``time``, ``heading_deg``, ``epsilon_deg``, ``sigma_deg``,
    ``target`` (or ``fix``), ``confidence``, ``position_sigma_m``, ``hdop``,
    ``declination_deg``). A table is converted to exactly the rows the CSV reader makes of
    the same values. The keywords are :class:`FileReplayKeywords` (the CLI's flags).
    ``columns`` maps lob's column names to the log's own headers
    (``{"bearing_deg": "DoA"}``). ``near_field_m`` is the device's near-field distance (off
    by default); ``position_sigma_m`` the 1σ GPS error (a row's ``position_sigma_m`` or
    ``hdop`` × ``uere_m`` overrides it); ``declination_deg`` turns magnetic bearings true. Rows farther than 200 km
    from ``origin`` (default: the first row) are an :class:`InputError` unless
    ``allow_far_origin`` (then a warning: the local frame distorts them). Every keyword
    left at ``None`` takes the library's default.

    ``device_sigma_deg`` is the floor of the confidence ellipse's σ (default 1°);
    ``error_model`` an error-model file of :func:`lobcore.calibrate` (bearings corrected by its
    bias, the ellipse with its σ, ε its ε(confidence) unless given, and a ``credible_region``
    per target; docs/confidence.md).

    ``telemetry`` is the flight's MAVLink telemetry log (``.tlog``) for a KrakenSDR log, as
    ``lob-cli replay --telemetry``: each row takes the autopilot's position and heading
    (ATTITUDE yaw) at its time and its bearing becomes the relative DoA plus that yaw; rows
    that cannot be placed are named in a ``UserWarning`` (docs/live.md).

    Raises :class:`InputError` for an option out of range and :class:`LogFileError` for a
    log that cannot be read (with ``row``, ``line``, ``column``).
    """
    options = _options("replay", _FILE_REPLAY_KEYWORDS, keywords)
    if error_model is not None:
        options["error_model"] = os.fspath(error_model)
    if telemetry is not None:
        options["telemetry"] = os.fspath(telemetry)
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        return replay_path(path, options)
    headers, cols = _table(source)
    return replay_table(name or "<dataframe>", headers, cols, options)


class ReplayEngine:
    """:func:`replay` as a push engine: rows go in one at a time, as they arrive.

    Takes the keywords of :func:`replay` (:class:`ReplayKeywords`; ``name`` is what the
    report calls the source).
    :meth:`push` takes one row — a mapping of column → value, the columns of a log — and
    returns what happened to it: ``{"row": {...}, "changed": [...], "stopped": bool}``,
    ``row`` as in ``to_dict()["rows"]``, ``changed`` the earlier rows whose status this row
    changed (an integrity recovery that dropped an earlier LOB). :meth:`finish` returns the
    :class:`ReplayResult`; its ``to_dict()`` equals ``replay(...)``'s for the same rows. The
    frame is at ``origin``, else at the first row pushed.

    >>> import lobcore
    >>> engine = lobcore.ReplayEngine(epsilon_deg=3.0)
    >>> engine.push({"lat": 47.0, "lon": 8.0, "bearing_deg": 34.3})["row"]["status"]
    'unbounded'
    """

    def __init__(self, *, name: str = "<stream>", **keywords: Unpack[ReplayKeywords]) -> None:
        options = _options("ReplayEngine", _REPLAY_KEYWORDS, keywords)
        self._engine = _NativeReplayEngine(options, name)

    def push(self, row: Mapping[str, Any]) -> dict[str, Any]:
        """Replay one row; raises :class:`LogFileError` for a value the reader refuses and
        :class:`InputError` for a row the replay refuses (the engine goes on)."""
        return self._engine.push({str(k): _cell(v) for k, v in row.items()})

    def report(self) -> ReplayResult:
        """The result of the rows so far (the engine goes on)."""
        return self._engine.report()

    def finish(self) -> ReplayResult:
        """The result; the engine takes no more rows."""
        return self._engine.finish()

    def __len__(self) -> int:
        return len(self._engine)
