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
from typing import Any, Literal

from ._lobcore import InputError, ReplayResult, replay_path, replay_table
from ._lobcore import ReplayEngine as _NativeReplayEngine

__all__ = ["replay", "ReplayEngine", "ReplayResult"]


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


def _options(**keywords: Any) -> dict[str, Any]:
    """The options dict of the native replay: the keywords that were given (``None``: the
    library's default)."""
    options = {k: v for k, v in keywords.items() if v is not None}
    if "columns" in options:
        options["columns"] = dict(options["columns"])
    return options


def replay(
    source: str | os.PathLike[str] | Any,
    *,
    epsilon_deg: float | None = None,
    bearing_convention: Literal["azimuth", "math"] | None = None,
    origin: tuple[float, float] | None = None,
    allow_far_origin: bool | None = None,
    policy: str | None = None,
    max_drops: int | None = None,
    inflate_factor: float | None = None,
    inflate_max_deg: float | None = None,
    ellipse: Literal["vertex", "area", "enclosing"] | None = None,
    estimator: str | None = None,
    near_field_m: float | None = None,
    min_confidence: float | None = None,
    position_sigma_m: float | None = None,
    uere_m: float | None = None,
    declination_deg: float | None = None,
    confidence: float | None = None,
    sigma: Literal["estimated", "given"] | None = None,
    columns: Mapping[str, str] | None = None,
    strict_columns: bool | None = None,
    name: str | None = None,
    device_sigma_deg: float | None = None,
    error_model: str | os.PathLike[str] | None = None,
    telemetry: str | os.PathLike[str] | None = None,
) -> ReplayResult:
    """Localize the emitter(s) of a recorded log; every row gets a status.

    ``source`` is a log file (generic CSV with a header, or KrakenSDR DoA lines), a pandas
    DataFrame, or a mapping of column name → values (columns ``lat``, ``lon``,
    ``bearing_deg`` and optionally ``time``, ``heading_deg``, ``epsilon_deg``, ``sigma_deg``,
    ``target`` (or ``fix``), ``confidence``, ``position_sigma_m``, ``hdop``,
    ``declination_deg``). A table is converted to exactly the rows the CSV reader makes of
    the same values. ``columns`` maps lob's column names to the log's own headers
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
    options = _options(
        epsilon_deg=epsilon_deg,
        bearing_convention=bearing_convention,
        origin=origin,
        allow_far_origin=allow_far_origin,
        policy=policy,
        max_drops=max_drops,
        inflate_factor=inflate_factor,
        inflate_max_deg=inflate_max_deg,
        ellipse=ellipse,
        estimator=estimator,
        near_field_m=near_field_m,
        min_confidence=min_confidence,
        position_sigma_m=position_sigma_m,
        uere_m=uere_m,
        declination_deg=declination_deg,
        confidence=confidence,
        sigma=sigma,
        columns=columns,
        strict_columns=strict_columns,
        device_sigma_deg=device_sigma_deg,
        error_model=os.fspath(error_model) if error_model is not None else None,
        telemetry=os.fspath(telemetry) if telemetry is not None else None,
    )
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        return replay_path(path, options)
    headers, cols = _table(source)
    return replay_table(name or "<dataframe>", headers, cols, options)


class ReplayEngine:
    """:func:`replay` as a push engine: rows go in one at a time, as they arrive.

    Takes the keywords of :func:`replay` (``name`` is what the report calls the source).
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

    def __init__(
        self,
        *,
        epsilon_deg: float | None = None,
        bearing_convention: Literal["azimuth", "math"] | None = None,
        origin: tuple[float, float] | None = None,
        allow_far_origin: bool | None = None,
        policy: str | None = None,
        max_drops: int | None = None,
        inflate_factor: float | None = None,
        inflate_max_deg: float | None = None,
        ellipse: Literal["vertex", "area", "enclosing"] | None = None,
        estimator: str | None = None,
        near_field_m: float | None = None,
        min_confidence: float | None = None,
        position_sigma_m: float | None = None,
        uere_m: float | None = None,
        declination_deg: float | None = None,
        confidence: float | None = None,
        sigma: Literal["estimated", "given"] | None = None,
        columns: Mapping[str, str] | None = None,
        strict_columns: bool | None = None,
        name: str = "<stream>",
    ) -> None:
        options = _options(
            epsilon_deg=epsilon_deg,
            bearing_convention=bearing_convention,
            origin=origin,
            allow_far_origin=allow_far_origin,
            policy=policy,
            max_drops=max_drops,
            inflate_factor=inflate_factor,
            inflate_max_deg=inflate_max_deg,
            ellipse=ellipse,
            estimator=estimator,
            near_field_m=near_field_m,
            min_confidence=min_confidence,
            position_sigma_m=position_sigma_m,
            uere_m=uere_m,
            declination_deg=declination_deg,
            confidence=confidence,
            sigma=sigma,
            columns=columns,
            strict_columns=strict_columns,
        )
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
