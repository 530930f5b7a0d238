"""Matplotlib helpers (optional: ``pip install matplotlib``): the agent's path, LOB wedges,
the feasible region, ellipses, and the semi-major axis against the number of LOBs.

Import it as ``lobcore.plot`` (loaded on first use, so ``import lobcore`` never needs
matplotlib). Every function draws on ``ax`` (default: the current axes) and returns it.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np
import numpy.typing as npt

import matplotlib.pyplot as plt
from matplotlib.patches import Polygon as _Polygon

from . import _lobcore
from .simulation import SimulationResult

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ._lobcore import _EllipseMethod

__all__ = ["ellipse", "mission", "region", "region_of", "semi_major", "wedges"]


def _axes(ax: Axes | None) -> Axes:
    if ax is None:
        ax = plt.gca()
    return ax


def wedges(
    positions: npt.ArrayLike,
    bearings_deg: npt.ArrayLike,
    epsilon_deg: float,
    ax: Axes | None = None,
    *,
    length: float | None = None,
    color: str = "tab:orange",
    alpha: float = 0.12,
    **kwargs: Any,
) -> Axes:
    """Draw the wedge of each LOB (apex at the sensor, bisector ``bearings_deg`` and
    half-width ``epsilon_deg``, degrees, math convention) out
    to ``length`` metres (default: 1.5 × the extent of the positions, at least 1 km)."""
    ax = _axes(ax)
    p = np.asarray(positions, dtype=float).reshape(-1, 2)
    b = np.radians(np.asarray(bearings_deg, dtype=float).reshape(-1))
    epsilon = math.radians(epsilon_deg)
    if len(p) != len(b):
        raise _lobcore.InputError("positions and bearings_deg must have the same length")
    if length is None:
        span = float(np.ptp(p, axis=0).max()) if len(p) else 0.0
        length = max(1.5 * span, 1000.0)
    for (x, y), beta in zip(p, b):
        lo, hi = beta - epsilon, beta + epsilon
        tri = [(x, y), (x + length * math.cos(lo), y + length * math.sin(lo)),
               (x + length * math.cos(hi), y + length * math.sin(hi))]
        ax.add_patch(_Polygon(tri, closed=True, facecolor=color, edgecolor="none", alpha=alpha, **kwargs))
    return ax


def region(
    r: _lobcore.Region | _lobcore.Track | npt.ArrayLike,
    ax: Axes | None = None,
    *,
    color: str = "tab:green",
    alpha: float = 0.35,
    label: str | None = "feasible region",
    **kwargs: Any,
) -> Axes:
    """Draw a feasible region (a :class:`lobcore.Region`, a :class:`lobcore.Track`'s region or
    (n, 2) vertices)."""
    ax = _axes(ax)
    if isinstance(r, _lobcore.Region):
        v = r.vertices
    elif isinstance(r, _lobcore.Track):
        v = r.region
    else:
        v = np.asarray(r, dtype=float)
    if len(v) >= 3:
        ax.add_patch(_Polygon(v, closed=True, facecolor=color, edgecolor=color, alpha=alpha, label=label, **kwargs))
    return ax


def ellipse(
    e: _lobcore.Ellipse,
    ax: Axes | None = None,
    *,
    color: str = "tab:red",
    label: str | None = "ellipse",
    n: int = 200,
    **kwargs: Any,
) -> Axes:
    """Draw an ellipse outline and its centre."""
    ax = _axes(ax)
    b = e.boundary(n)
    b = np.vstack([b, b[:1]])
    ax.plot(b[:, 0], b[:, 1], color=color, label=label, **kwargs)
    ax.plot(*e.center, marker="+", color=color)
    return ax


def region_of(result: SimulationResult, target: int = 0) -> npt.NDArray[np.float64]:
    """The final feasible region of one target, (n, 2) counter-clockwise vertices: the
    region of the target's track at the end of the mission, after the scenario's integrity
    policy (``result.regions[target]``)."""
    if not 0 <= target < len(result.regions):
        raise _lobcore.InputError(f"target must be in [0, {len(result.regions)}), got {target}")
    return result.regions[target]


def _bounded_at_end(result: SimulationResult, target: int) -> bool:
    rows = np.flatnonzero(result.target == target)
    return bool(len(rows)) and bool(result.bounded[rows[-1]])


def mission(
    result: SimulationResult,
    epsilon_deg: float,
    ax: Axes | None = None,
    *,
    truth: npt.ArrayLike | None = None,
    show_wedges: bool = True,
    ellipse_method: _EllipseMethod = "vertex",
    zoom: bool = False,
) -> Axes:
    """The thesis-style picture of one mission: the path, the LOB wedges, the final region
    and ellipse of every target, and the true targets (``truth``, (k, 2)).

    With ``zoom=True`` the view is fitted to the final regions instead of the whole path.
    """
    ax = _axes(ax)
    if show_wedges:
        wedges(result.positions, result.bearings_deg, epsilon_deg, ax)
    ax.plot(result.positions[:, 0], result.positions[:, 1], ".-", color="tab:blue", lw=1, ms=3, label="path")
    ax.plot(*result.positions[0], "o", color="tab:blue", label="start")
    boxes = []
    for t in sorted(set(result.target.tolist())):
        v = region_of(result, t)
        region(v, ax, label="feasible region" if t == 0 else None)
        if _bounded_at_end(result, t):
            try:
                e = _lobcore.ellipse(v, ellipse_method)
                ellipse(e, ax, label=f"{ellipse_method} ellipse" if t == 0 else None)
            except _lobcore.LobError:
                pass
            boxes.append(v)
    if truth is not None:
        tr = np.asarray(truth, dtype=float).reshape(-1, 2)
        ax.plot(tr[:, 0], tr[:, 1], "k*", ms=10, label="target")
    ax.set_aspect("equal")
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")
    if zoom and boxes:
        v = np.vstack(boxes)
        lo, hi = v.min(axis=0), v.max(axis=0)
        pad = 0.3 * float((hi - lo).max()) + 1.0
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
    else:
        ax.autoscale_view()
        p = result.positions
        lo, hi = p.min(axis=0), p.max(axis=0)
        if truth is not None:
            lo, hi = np.minimum(lo, tr.min(axis=0)), np.maximum(hi, tr.max(axis=0))
        pad = 0.1 * float((hi - lo).max()) + 50.0
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
    ax.legend(loc="best", fontsize="small")
    return ax


def semi_major(
    result: SimulationResult,
    ax: Axes | None = None,
    *,
    goal: float | None = None,
    log: bool = True,
    label: str | None = None,
) -> Axes:
    """The semi-major axis of each target's ellipse against the LOB number, with the goal
    ρ_d as a dashed line."""
    ax = _axes(ax)
    for t in sorted(set(result.target.tolist())):
        rows = result.target == t
        name = label if label is not None else f"target {t}"
        ax.plot(np.arange(1, rows.sum() + 1), result.semi_major[rows], label=name)
    if goal is not None:
        ax.axhline(goal, ls="--", color="k", lw=1, label=f"goal ρ_d = {goal:g} m")
    if log:
        ax.set_yscale("log")
    ax.set_xlabel("number of LOBs")
    ax.set_ylabel("semi-major axis (m)")
    ax.legend(loc="best", fontsize="small")
    return ax
