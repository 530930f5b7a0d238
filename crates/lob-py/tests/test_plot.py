"""lobcore.plot: optional, lazily imported, draws what it says."""

from __future__ import annotations

import math
import pathlib
import subprocess
import sys

import numpy as np
import pytest

import lobcore

mpl = pytest.importorskip("matplotlib")
mpl.use("Agg")


def test_import_lobcore_does_not_import_matplotlib() -> None:
    code = "import sys, lobcore; assert 'matplotlib' not in sys.modules; import lobcore.plot; assert 'matplotlib' in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True)


def test_mission_plot(scenarios_dir: pathlib.Path) -> None:
    import matplotlib.pyplot as plt

    s = lobcore.load_scenario(scenarios_dir / "thesis-single.toml")
    r = lobcore.simulate(s, seed=1)
    fig, (a, b) = plt.subplots(1, 2)
    lobcore.plot.mission(r, s.sensor.epsilon_deg, a, truth=[[0.0, 0.0]])
    # One wedge patch per LOB plus the region polygon.
    assert len(a.patches) == len(r) + 1
    # The final region is the track's, as the mission left it.
    region = lobcore.plot.region_of(r)
    np.testing.assert_array_equal(region, r.regions[0])
    assert lobcore.Region(search_area=region).contains([0.0, 0.0])
    assert lobcore.ellipse(region, "vertex").semi_major == pytest.approx(r.final["semi_major_m"], rel=1e-9)
    with pytest.raises(lobcore.InputError, match="target"):
        lobcore.plot.region_of(r, 1)
    lobcore.plot.semi_major(r, b, goal=10.0)
    line = b.get_lines()[0]
    np.testing.assert_array_equal(line.get_xdata(), np.arange(1, len(r) + 1))
    np.testing.assert_array_equal(line.get_ydata(), r.semi_major)
    plt.close(fig)


def test_primitives() -> None:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    pos = np.array([[-1000.0, 0.0], [0.0, -1000.0]])
    lobcore.plot.wedges(pos, [0.0, 90.0], 3.0, ax)
    reg = lobcore.Region(pos, bearings_deg=np.degrees([0.0, math.pi / 2]), epsilon_deg=3.0)
    lobcore.plot.region(reg, ax)
    lobcore.plot.ellipse(reg.ellipse("enclosing"), ax)
    assert len(ax.patches) == 3 and len(ax.get_lines()) == 2
    track = lobcore.Track()
    track.extend(pos, [0.0, 90.0], 3.0)
    lobcore.plot.region(track, ax)
    np.testing.assert_array_equal(ax.patches[-1].get_xy()[:-1], track.region)
    with pytest.raises(lobcore.InputError):
        lobcore.plot.wedges(pos, [0.0], 3.0, ax)
    plt.close(fig)
