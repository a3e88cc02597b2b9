"""Normal contact: rebound and duration of the no-tension linear spring-dashpot
(paper eq. 17) against its closed form, e = exp(-beta t_c),
t_c = (pi - atan2(2 beta w, w^2 - beta^2)) / w (Schwager & Poeschel 2007)."""

import numpy as np
import pytest

from solids import shapes
from solids.contact import ContactLaw, discrete_rebound
from solids.world import DemWorld

RHO, R, V0 = 2400.0, 0.01, 1.0
BALL = shapes.sphere(R)
M = BALL.mass(RHO)


def law_for(e):
    """Contact law for restitution e against the wall, impact at V0 within 1 % of R."""
    return ContactLaw.from_restitution(e, overlap=0.01, radius=R, mass=M, mu=0.5, speed=V0)


def wall_impact(law, substeps=1):
    """Throw the ball at V0 onto the floor without gravity from 1 um above it, in
    steps of dt / substeps. Returns the step h and the velocity and height after
    each step."""
    with DemWorld(law, gravity=0.0) as world:
        world.add_wall("floor", [(-1, 0), (1, 0)])
        world.add_block("ball", BALL, RHO, (0.0, R + 1e-6, 0.0), (0.0, -V0, 0.0))
        h = world.dt / substeps
        w, z = [], []
        for _ in range(int(3 * law.damped_period(M) / h)):
            world.step(h)
            w.append(world.state().w[0])
            z.append(world.state().z[0])
        assert world.out_of_plane() == (0.0, 0.0)
    return h, np.array(w), np.array(z)


def force_duration(velocity, v_in, h):
    """Steps in which the velocity changed, times h (resolution h)."""
    return np.count_nonzero(np.diff(np.r_[v_in, velocity])) * h


@pytest.mark.parametrize("e", [0.3, 0.5, 0.7, 0.9])
def test_wall_rebound_matches_no_tension_law(e):
    """Rebound within 3 % of e at the default DEM step (for e = 0.9 the step is set by the
    damping, DemWorld.dt); the largest overlap within 3 % of the 1 % of R the law was
    built for."""
    law = law_for(e)
    assert law.restitution(M) == pytest.approx(e, rel=1e-9)
    _, w, z = wall_impact(law)
    assert w[-1] / V0 == pytest.approx(e, rel=0.03)
    assert (R - z.min()) / R == pytest.approx(0.01, rel=0.03)


@pytest.mark.parametrize("e", [0.5, 0.7])
def test_wall_contact_duration(e):
    """Force duration within 5 % of t_c of the no-tension law (steps of dt / 5).
    pi / w_d is the duration of the law with tension: without it the force ends
    earlier, here by 8 % (e = 0.7) and 17 % (e = 0.5), and the measurement follows."""
    law = law_for(e)
    h, w, _ = wall_impact(law, substeps=5)
    t = force_duration(w, -V0, h)
    assert t == pytest.approx(law.contact_time(M), rel=0.05)
    assert t < 0.95 * law.damped_period(M)


def test_pybullet_contact_is_the_discrete_map_we_model():
    """pybullet's rebound equals contact.discrete_rebound to 1e-9: its compliant
    contact is the backward-Euler spring-dashpot we calibrate the damping with."""
    law = law_for(0.5)
    with DemWorld(law, gravity=0.0) as world:
        world.add_wall("floor", [(-1, 0), (1, 0)])
        world.add_block("ball", BALL, RHO, (0.0, R + 1e-6, 0.0), (0.0, -V0, 0.0))
        h = world.dt
        for _ in range(int(2 * law.damped_period(M) / h)):
            world.step(h)
        measured = world.state().w[0] / V0
        c_set = world.pair_damping("wall")
    assert 0.0 < c_set < law.cn
    predicted, _ = discrete_rebound(law.kn, c_set, M, h, V0, 1e-6)
    assert measured == pytest.approx(predicted, rel=1e-9)


def free_pair_impact(law, gap, h=None):
    """Two equal free spheres meeting head-on at +-V0/2, ``gap`` apart; steps of h
    (default the DEM step). Returns the relative rebound speed / V0, h and the
    damping the pair was given."""
    with DemWorld(law, gravity=0.0) as world:
        world.add_block("a", BALL, RHO, (-R - gap / 2, 0.0, 0.0), (0.5 * V0, 0.0, 0.0))
        world.add_block("b", BALL, RHO, (R + gap / 2, 0.0, 0.0), (-0.5 * V0, 0.0, 0.0))
        h = h or world.dt
        for _ in range(int(3 * law.damped_period(M / 2) / h)):
            world.step(h)
        u = world.state().u
        return (u[1] - u[0]) / V0, h, world.pair_damping("blocks")


def test_pybullet_pair_contact_starts_on_overlap():
    """Between two blocks pybullet's sphere-sphere test reports no gap, so the force
    starts in the first step that begins overlapping: the rebound equals
    contact.discrete_rebound without the speculative step to 1e-9, and differs from
    the wall's map (with it) by more than 5 %."""
    law = law_for(0.5)
    measured, h, c_set = free_pair_impact(law, 1e-6)
    assert 0.0 < c_set < law.cn
    without, _ = discrete_rebound(law.kn, c_set, M / 2, h, V0, 1e-6, speculative=False)
    with_it, _ = discrete_rebound(law.kn, c_set, M / 2, h, V0, 1e-6)
    assert measured == pytest.approx(without, rel=1e-9)
    assert abs(with_it / measured - 1.0) > 0.05


@pytest.mark.parametrize("e", [0.3, 0.5, 0.7, 0.9])
def test_free_pair_rebound_at_the_dem_step(e):
    """Two free spheres at the DEM step itself: the rebound, averaged over eight
    phases at which the contact can start (not the four the damping is fitted at),
    within 2 % of the law's e for m_eff = m / 2 (with the damping fitted as for a wall
    the pair rebounded 5-22 % above e for e = 0.7-0.3). One phase alone scatters by up
    to 20 % at e = 0.3: the step is a tenth of the contact time or less."""
    law = law_for(e)
    h = free_pair_impact(law, 1.0)[1]
    rebounds = [free_pair_impact(law, (k + 0.2) / 8 * V0 * h)[0] for k in range(8)]
    assert np.mean(rebounds) == pytest.approx(law.restitution(M / 2), rel=0.02)


@pytest.mark.parametrize("e", [0.5, 0.7])
def test_two_free_spheres_rebound(e):
    """Head-on impact of two equal free spheres at +-V0/2: relative rebound speed
    within 3 % of the law's e for m_eff = m / 2, force duration (steps of dt / 5)
    within 5 % of its t_c, momentum kept to round-off."""
    law = law_for(e)
    m_eff = M / 2
    with DemWorld(law, gravity=0.0) as world:
        world.add_block("a", BALL, RHO, (-R - 1e-6, 0.0, 0.0), (0.5 * V0, 0.0, 0.0))
        world.add_block("b", BALL, RHO, (R + 1e-6, 0.0, 0.0), (-0.5 * V0, 0.0, 0.0))
        h = world.dt / 5
        rel = []
        for _ in range(int(3 * law.damped_period(m_eff) / h)):
            world.step(h)
            u = world.state().u
            rel.append(u[1] - u[0])
        assert abs(np.sum(world.mass * world.state().u)) < 1e-12 * M * V0
    rel = np.array(rel)
    assert rel[-1] / V0 == pytest.approx(law.restitution(m_eff), rel=0.03)
    assert force_duration(rel, -V0, h) == pytest.approx(law.contact_time(m_eff), rel=0.05)


def test_stiffness_from_the_weight():
    """from_restitution at zero speed: k = load m g / (overlap r), so a block resting
    on one contact overlaps exactly the allowed fraction."""
    law = ContactLaw.from_restitution(0.5, overlap=0.01, radius=R, mass=M, mu=0.5, load=3.0)
    assert 3.0 * M * 9.81 / law.kn == pytest.approx(0.01 * R, rel=1e-12)
    with DemWorld(law) as world:
        world.add_wall("floor", [(-1, 0), (1, 0)])
        world.add_block("ball", BALL, RHO, (0.0, R, 0.0))
        for _ in range(2000):
            world.step(world.dt)
        assert world.max_overlap() == pytest.approx(0.01 / 3.0, rel=1e-6)
