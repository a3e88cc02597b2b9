"""Hydrostatic tank (cases/hydrostatic_tank.toml): p = ρ g (H − z) at the bottom probe
within 2 %, the water at rest (largest speed below 1 % of √(gH)), mass exactly conserved."""
import math

import numpy as np
import pytest

from coupling.runner import Simulation
from coupling.scene import load_scene

CASE = "cases/hydrostatic_tank.toml"


def test_still_tank_holds_hydrostatic_pressure_at_rest():
    """The default scheme (riemann + CSPM). The classic scheme at α = 0.02 keeps about
    2 % of √(gH) of lattice noise and is not held to the 1 % bound (docs/fluid.md)."""
    scene = load_scene(CASE)
    sim = Simulation(scene, CASE)
    f = sim.fluid
    mass0 = f.fluid_mass()
    H, g, rho0 = 0.5, scene["run"]["gravity"], scene["fluid"]["rho0"]
    bottom = next(p for p in sim.probes if p.name == "bottom")
    speeds, pressures = [], []
    while sim.t < 1.5:
        sim.step()
        if sim.t > 1.0:                     # after the start-up acoustics have settled
            speeds.append(f.max_speed())
            pressures.append(bottom.sample(f))
    expected = rho0 * g * (H - bottom.z)
    assert np.mean(pressures) == pytest.approx(expected, rel=0.02)
    assert max(speeds) < 0.01 * math.sqrt(g * H)
    assert f.fluid_mass() == mass0          # particles carry fixed masses: exact


def test_pressure_probe_on_a_wall_face_and_above_the_water():
    """A point on the submerged side wall reads ρ g (H − z) within 1 % (the kernel's half
    inside the wall is left out of the wet fraction, which is 1 there, ½ on the surface);
    a point 1.5 h above the surface, where only the top rows are in reach, reads 0 by
    default and the top rows' pressure with wet_min = 0."""
    from fluid.probes import Probe, probe_kernels, wet_fraction

    scene = load_scene(CASE)
    sim = Simulation(scene, CASE)
    f, P, s = sim.fluid, sim.fluid.particles, sim.fluid.search
    H, g, rho0 = 0.5, scene["run"]["gravity"], scene["fluid"]["rho0"]
    sums = probe_kernels(f.kernel)[0]
    args = (P.x, P.z, P.rho, P.p, P.m, P.kind, f.h, s.grid.xmin, s.grid.zmin, s.grid.cell, s.grid.ncx, s.grid.ncz,
            s.order, s.cell_start)
    wet = {z: wet_fraction(*sums(0.0, z, *args)[::2]) for z in (0.25, H)}
    assert wet[0.25] == pytest.approx(1.0, abs=0.01)
    assert wet[H] == pytest.approx(0.5, abs=0.05)
    face = Probe("face", "pressure", 0.0, 0.25)
    assert face.sample(f) == pytest.approx(rho0 * g * (H - 0.25), rel=0.01)
    z_dry = H + 1.5 * f.h
    assert Probe("dry", "pressure", 0.5, z_dry).sample(f) == 0.0
    assert Probe("any", "pressure", 0.5, z_dry, wet_min=0.0).sample(f) > 0.0


def test_extrapolated_wall_pressure_continues_the_hydrostatic_column():
    """fluid.wall_rule = "extrapolated" (Adami et al. 2012, eq. 27): a wall particle's
    pressure is the fluid's, interpolated to it, plus ρ g times the drop to it; in the tank
    at rest every floor particle under the water reads ρ0 g (H − z) within 0.5 % (the paper's
    mean-density rule reads about 2 % low there: it has no hydrostatic step)."""
    scene = load_scene(CASE, ["fluid.wall_rule=extrapolated"])
    sim = Simulation(scene, CASE)
    P = sim.fluid.particles
    H, g, rho0 = 0.5, scene["run"]["gravity"], scene["fluid"]["rho0"]
    floor = (P.kind != 0) & (P.z < 0.0) & (P.x > 0.1) & (P.x < 0.9) & (P.z > -2 * sim.fluid.h)
    assert floor.sum() > 50
    assert np.allclose(P.p[floor], rho0 * g * (H - P.z[floor]), rtol=0.005)
