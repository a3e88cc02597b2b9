"""Hydrostatic tank (cases/hydrostatic_tank.toml): p = ρ g (H − z) at the bottom probe
within 1.5 %, the water at rest (largest speed below 1 % of √(gH)) at its level."""
import math

import numpy as np
import pytest

from coupling.runner import Simulation
from coupling.scene import load_scene

CASE = "cases/hydrostatic_tank.toml"


def test_still_tank_holds_hydrostatic_pressure_at_rest():
    """The defaults, H/dx = 25: over 1.0-1.5 s (after the start-up acoustics) probes in the
    water, on the side wall's face at mid-depth, on the floor's face and in the corner read
    ρ0 g (H − z) within 1.5 % (the paper's rule read 2.5-3.5 % low on the faces), and a force
    probe over the side wall's face the ½ ρ0 g H² its pressure integrates to; the largest
    speed stays under 1 % of √(gH); and the level the water's volume gives, Σ m/ρ over the
    tank's width, stays within 0.1 dx of H (its density neither drains nor gathers)."""
    from fluid.probes import Probe

    scene = load_scene(CASE)
    sim = Simulation(scene, CASE)
    f = sim.fluid
    H, g, rho0 = 0.5, scene["run"]["gravity"], scene["fluid"]["rho0"]
    probes = [next(p for p in sim.probes if p.name == "bottom"), Probe("side", "pressure", 0.0, 0.25),
              Probe("floor", "pressure", 0.5, 0.0), Probe("corner", "pressure", 0.0, 0.0)]
    wall = Probe("wall", "force", 0.0, 0.0, z_top=0.6)
    speeds, pressures, force = [], [], []
    while sim.t < 1.5:
        sim.step()
        if sim.t > 1.0:
            speeds.append(f.max_speed())
            pressures.append([p.sample(f) for p in probes])
            force.append(wall.sample(f))
    read = np.mean(pressures, axis=0)
    expected = np.array([rho0 * g * (H - p.z) for p in probes])
    np.testing.assert_allclose(read, expected, rtol=0.015)
    assert np.mean(force) == pytest.approx(0.5 * rho0 * g * H * H, rel=0.015)     # the side wall's ½ ρ g H²
    assert max(speeds) < 0.01 * math.sqrt(g * H)
    P = f.particles
    water = P.kind == 0
    level = float((P.m[water] / P.rho[water]).sum()) / 1.0          # the tank is 1.0 m wide
    assert abs(level - H) < 0.1 * f.dx, (level - H) / f.dx


def test_pressure_probe_wet_share_on_a_face_on_the_surface_and_above():
    """The probe's wet share (the fluid's kernel share plus the boundary particles' the water
    presses on) is 1 in the water and on a submerged wall face, ½ on the free surface; a
    point 1.5 h above the surface, where only the top rows are in reach, reads 0 by default
    and the top rows' pressure with wet_min = 0."""
    from fluid.probes import Probe

    scene = load_scene(CASE)
    sim = Simulation(scene, CASE)
    f = sim.fluid
    H = 0.5
    wet = {(x, z): Probe("p", "pressure", x, z).wet_share(f) for x, z in ((0.5, 0.25), (0.0, 0.25), (0.5, H))}
    assert wet[0.5, 0.25] == pytest.approx(1.0, abs=0.01)
    assert wet[0.0, 0.25] == pytest.approx(1.0, abs=0.02)
    assert wet[0.5, H] == pytest.approx(0.5, abs=0.05)
    z_dry = H + 1.5 * f.h
    assert Probe("dry", "pressure", 0.5, z_dry).sample(f) == 0.0
    assert Probe("any", "pressure", 0.5, z_dry, wet_min=0.0).sample(f) > 0.0


def test_extrapolated_wall_pressure_continues_the_hydrostatic_column():
    """The wall rule (Adami et al. 2012, eq. 27): a wall particle's pressure is the fluid's,
    interpolated to it, plus ρ g times the drop to it; in the tank at rest, after 1,000 steps
    (0.36 s: the rule evaluated on the moving water, not only on the built state), every floor
    particle under the water and within its reach reads the pressure of the column continued
    to its depth within 0.5 % (0.11 % measured): dp/dz = −ρ g with the Tait law, p = B[(1 + (6/7) ρ0 g (H − z)/B)^(7/6) − 1]
    (0.4 % above ρ0 g (H − z) at the floor here; the paper's mean-density rule,
    ``wall_rule = "mean"``, reads about 2 % low there: it has no hydrostatic step)."""
    scene = load_scene(CASE)
    sim = Simulation(scene, CASE)
    while sim.steps < 1000:
        sim.step()
    P = sim.fluid.particles
    H, g, rho0 = 0.5, scene["run"]["gravity"], scene["fluid"]["rho0"]
    reach = 0.5 * sim.fluid.dx - 2 * sim.fluid.h          # the rows the water's first row reaches
    floor = (P.kind != 0) & (P.z < 0.0) & (P.x > 0.1) & (P.x < 0.9) & (P.z > reach + 1e-9)
    assert floor.sum() > 50
    b = sim.fluid.b
    column = b * ((1 + 6 / 7 * rho0 * g * (H - P.z[floor]) / b) ** (7 / 6) - 1)
    assert np.allclose(P.p[floor], column, rtol=0.005)
