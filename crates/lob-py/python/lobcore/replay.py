"""Replay a recorded log of bearings (SPEC §9): ``lobcore.replay(path_or_dataframe, ...)``.

The same library as ``lob-cli replay`` (the Rust crate ``lob-io``) does the work, so
``replay(path, **options).to_dict()`` equals ``lob-cli replay path --format json`` with the
same options. Keywords mirror the CLI flags (``--epsilon-deg`` → ``epsilon_deg``, …); names
are the core's (policy ``skip``/``stop``/``drop``/``drop_lp``/``inflate``; estimator
``ple``/``bias_compensated_ple`` (alias ``bc-ple``)/``ml``/``huber``/``andrews``/``stansfield``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping
from typing import Any, Literal

from ._lobcore import ReplayResult, replay_path, replay_table

__all__ = ["replay", "ReplayResult"]


def _cell(v: Any) -> Any:
    """A table value as the native reader takes it: float, str or None (missing)."""
    if v is None:
        return None
    if isinstance(v, str):
        return v
    if isinstance(v, bool):
        return v  # refused by the native reader with a clear message
    try:
        x = float(v)
    except (TypeError, ValueError):
        return str(v)
    return None if math.isnan(x) else x


def _table(data: Any) -> tuple[list[str], list[list[Any]]]:
    """Headers and columns of a pandas DataFrame or a mapping of column name → values."""
    if hasattr(data, "columns") and hasattr(data, "__getitem__"):
        headers = [str(c) for c in data.columns]
        columns = [[_cell(v) for v in data[c].tolist()] for c in data.columns]
        return headers, columns
    if isinstance(data, Mapping):
        headers = [str(k) for k in data]
        columns = [[_cell(v) for v in data[k]] for k in data]
        return headers, columns
    raise TypeError(
        f"replay: expected a path, a pandas DataFrame or a mapping of columns, got {type(data).__name__}"
    )


def replay(
    source: str | os.PathLike[str] | Any,
    *,
    epsilon_deg: float | None = None,
    bearing_convention: Literal["azimuth", "math"] = "azimuth",
    origin: tuple[float, float] | None = None,
    allow_far_origin: bool = False,
    policy: str = "drop",
    max_drops: int | None = None,
    inflate_factor: float | None = None,
    inflate_max_deg: float | None = None,
    ellipse: Literal["vertex", "area", "enclosing"] = "vertex",
    estimator: str | None = None,
    near_field_m: float | None = None,
    min_confidence: float = 1.0,
    position_sigma_m: float = 0.0,
    uere_m: float | None = None,
    declination_deg: float | None = None,
    confidence: float = 0.95,
    sigma: Literal["estimated", "given"] = "estimated",
    columns: Mapping[str, str] | None = None,
    strict_columns: bool = False,
    name: str | None = None,
    device_sigma_deg: float = 1.0,
    error_model: str | os.PathLike[str] | None = None,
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
    ``allow_far_origin`` (then a warning: the local frame distorts them).

    ``device_sigma_deg`` is the floor of the confidence ellipse's σ (default 1°);
    ``error_model`` an error-model file of :func:`lobcore.calibrate` (bearings corrected by its
    bias, the ellipse with its σ, ε its ε(confidence) unless given, and a ``credible_region``
    per target; docs/confidence.md).

    Raises :class:`InputError` for an option out of range and :class:`LogFileError` for a
    log that cannot be read (with ``row``, ``line``, ``column``).
    """
    options: dict[str, Any] = {
        "epsilon_deg": epsilon_deg,
        "bearing_convention": bearing_convention,
        "origin": origin,
        "allow_far_origin": allow_far_origin,
        "policy": policy,
        "max_drops": max_drops,
        "inflate_factor": inflate_factor,
        "inflate_max_deg": inflate_max_deg,
        "ellipse": ellipse,
        "estimator": estimator,
        "near_field_m": near_field_m,
        "min_confidence": min_confidence,
        "position_sigma_m": position_sigma_m,
        "uere_m": uere_m,
        "declination_deg": declination_deg,
        "confidence": confidence,
        "sigma": sigma,
        "columns": dict(columns) if columns is not None else None,
        "strict_columns": strict_columns,
        "device_sigma_deg": device_sigma_deg,
        "error_model": os.fspath(error_model) if error_model is not None else None,
    }
    if isinstance(source, (str, os.PathLike)):
        path = os.fspath(source)
        return replay_path(path, options)
    headers, cols = _table(source)
    return replay_table(name or "<dataframe>", headers, cols, options)
