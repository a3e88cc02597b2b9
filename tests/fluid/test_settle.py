"""The start of the water (fluid/settle.py): water at rest in a tank settles into the
discrete balance before t = 0; a dam-break column, which has a free side, starts as laid."""
import math

import numpy as np
import pytest

from fluid.particles import FLUID
from fluid.settle import can_rest

from ..stability import G, case

pytestmark = pytest.mark.usefixtures("one_thread")


def test_still_water_settles_into_balance():
    """cases/stability/still_tank.toml at dx = 0.04 m: the raw lattice's surface rows start
    at up to 0.2 g out of balance; settled, every particle's acceleration is under 0.5 % of g
    (a residual a drives the surface rows, whose time scale is √(dx/g), at a speed of about
    a √(dx/g), so this keeps them under 0.2 % of √(gH)), the particles are at rest and the
    clock starts at 0."""
    sim = case("stability/still_tank.toml", "fluid.dx=0.04")
    f = sim.fluid
    P = f.particles
    water = P.kind == FLUID
    assert can_rest(f)
    assert np.hypot(f.ax[water], f.az[water]).max() > 0.1 * G
    assert sim.settle() == pytest.approx(16 * math.sqrt(f.dx / G))
    water = P.kind == FLUID
    assert np.hypot(f.ax[water], f.az[water]).max() < 0.005 * G
    assert f.max_speed() == 0.0 and f.t == 0.0 and f.steps == 0
    assert sim.settle() == 0.0                                  # once


def test_a_dam_break_column_starts_as_laid():
    """cases/dam_break.toml: the column's right side is a free face, so it cannot be at rest
    and is not settled: the first step starts from the lattice as laid."""
    sim = case("dam_break.toml", "fluid.dx=0.02")
    f = sim.fluid
    P = f.particles
    assert not can_rest(f)
    assert sim.settle() == 0.0
    assert np.array_equal(P.x, P.xr) and np.array_equal(P.z, P.zr)
