"""Calibrate a direction finder (SPEC §12): ``lobcore.calibrate(path, ...)``.

The same library as ``lob-cli calibrate`` (the Rust crate ``lob-io``) does the work, so
``calibrate(path, **options).to_dict()`` equals ``lob-cli calibrate path --format json`` with
the same options. Keywords mirror the CLI flags (``--leave-one-out`` → ``leave_one_out``, …).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from typing import Any, Literal

from ._lobcore import CalibrationResult, calibrate_path

__all__ = ["calibrate", "CalibrationResult"]


def calibrate(
    source: str | os.PathLike[str],
    *,
    emitter: tuple[float, float] | None = None,
    bearing_convention: Literal["azimuth", "math"] = "azimuth",
    declination_deg: float | None = None,
    probability: float = 0.95,
    bootstrap: int = 1000,
    seed: int = 20260916,
    max_range_m: float | None = None,
    leave_one_out: bool = False,
    synthetic: int | None = None,
    parameter_draws: int = 0,
    level: float = 0.95,
    model: Literal[
        "preferred",
        "wrapped_normal",
        "wrapped_normal_uniform",
        "wrapped_normal_fix_offset",
        "wrapped_normal_uniform_fix_offset",
    ] = "preferred",
    columns: Mapping[str, str] | None = None,
) -> CalibrationResult:
    """Fit the bearing error model of a calibration log with known emitter positions.

    ``source`` is a log file (``lat,lon,bearing_deg`` and the truth as ``true_lat,true_lon``
    per row or per fix, ``fix`` labelling the fixes), or give one ``emitter`` (lat, lon).
    The result has the errors, the four models (wrapped normal; wrapped normal + uniform
    tail; each with or without an offset shared by a fix's bearings) fitted by maximum
    likelihood and compared by AIC, ``bootstrap`` percentile intervals over
    fixes (seeded), ε(``probability``), the error-model file (``model_file()``) and, when
    asked, the leave-one-fix-out and ``synthetic`` coverage of the credible regions at
    ``level`` (with ``parameter_draws`` > 0, predictive regions averaged over that many
    bootstrap refits of the model).

    Raises :class:`InputError` for an option out of range or unusable truth and
    :class:`LogFileError` for a log that cannot be read.
    """
    options: dict[str, Any] = {
        "emitter": emitter,
        "bearing_convention": bearing_convention,
        "declination_deg": declination_deg,
        "probability": probability,
        "bootstrap": bootstrap,
        "seed": seed,
        "max_range_m": max_range_m,
        "leave_one_out": leave_one_out,
        "synthetic": synthetic,
        "parameter_draws": parameter_draws,
        "level": level,
        "model": model,
        "columns": dict(columns) if columns is not None else None,
    }
    return calibrate_path(os.fspath(source), options)
