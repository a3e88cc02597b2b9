"""Coulomb friction (paper eq. 18) on the breakwater's 1:1.75 slope, tan theta = 0.5714:
a block sticks if tan theta <= mu, else slides with a = g (sin theta - mu cos theta)."""

import numpy as np
import pytest

from solids import shapes
from solids.contact import G, ContactLaw
from solids.world import DemWorld

RHO = 2400.0
SLOPE = np.arctan(1 / 1.75)
BLOCK = shapes.box(0.04, 0.02, spacing=0.004)


def on_slope(mu, t_end, dt=None):
    """Box resting on the slope (bottom face on it) from rest, stepped by dt (default: one
    DEM step per call); returns times and the distance travelled down the slope."""
    m = BLOCK.mass(RHO)
    law = ContactLaw.from_restitution(0.5, overlap=0.01, radius=BLOCK.radii[0], mass=m, mu=mu)
    tangent = np.array([np.cos(SLOPE), np.sin(SLOPE)])
    normal = np.array([-np.sin(SLOPE), np.cos(SLOPE)])
    start = 0.3 * tangent + 0.01 * normal          # centre 0.3 m up the slope, half-height above it
    with DemWorld(law) as world:
        world.add_wall("slope", [(0.0, 0.0), (1.75 * 0.4, 0.4)])
        world.add_block("b", BLOCK, RHO, (start[0], start[1], SLOPE))
        dt = dt or world.dt
        t, s = [], []
        for i in range(int(round(t_end / dt))):
            world.step(dt)
            state = world.state()
            t.append((i + 1) * dt)
            s.append(-(np.array([state.x[0], state.z[0]]) - start) @ tangent)
        assert abs(state.theta[0] - SLOPE) < 1e-3           # slides flat, does not tip
    return np.array(t), np.array(s)


def test_block_sticks_for_mu_above_tan_slope():
    """mu = 0.6 > 0.5714: displacement below 0.1 mm over 2 s."""
    _, s = on_slope(0.6, 2.0)
    assert np.max(np.abs(s)) < 1e-4


def test_block_rests_for_5_s_when_stepped_as_the_coupler_does():
    """mu = 0.6, stepped by 2e-4 s as in the coupled breakwater at dx = 0.01 m (each call
    several DEM substeps): Coulomb friction holds the block, so it moves less than 1 mm in
    5 s, the coupler's own slope test's bound."""
    _, s = on_slope(0.6, 5.0, dt=2e-4)
    assert np.max(np.abs(s)) < 1e-3


def test_block_slides_for_mu_below_tan_slope():
    """mu = 0.4: a from a parabola fitted over 0.05-0.5 s within 2 % of g (sin - mu cos).
    The slope is ten wall boxes (world.PIECE_REACH), so the block slides over their joints:
    measured 0.4 % under g (sin - mu cos), where one box gives it to round-off."""
    t, s = on_slope(0.4, 0.5)
    fit = t > 0.05
    a = 2.0 * np.polyfit(t[fit], s[fit], 2)[0]
    assert a == pytest.approx(G * (np.sin(SLOPE) - 0.4 * np.cos(SLOPE)), rel=0.02)
