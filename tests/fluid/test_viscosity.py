"""Viscosity and the SPS turbulence model (fluid/viscosity.py): the stress of a linear shear
against Dalrymple & Rogers' formula, the extra dissipation in a dam break, and a run that asks
for neither computing neither."""
import numpy as np
import pytest

from coupling.runner import Simulation
from coupling.scene import load_scene
from fluid import viscosity
from fluid.neighbours import NeighbourSearch
from fluid.particles import FLUID

from . import reference

DAM_BREAK = "cases/dam_break.toml"


def test_sps_stress_of_a_linear_shear_is_the_formulas():
    """u = γ z on a square lattice (24 × 24 particles, dx = 0.01 m, Wendland h = 2 dx). Where a
    particle has a full kernel the SPH velocity gradient is γ M with the lattice's kernel
    moment M = −Σ_j V_j F_ij z_ij² (M = 0.9992; the other components vanish by symmetry), so
    τ/ρ is the formula's at the shear γM: τxz/ρ = (C_s Δ)² (γM)², τxx/ρ = τzz/ρ =
    −⅔ C_I Δ² (γM)², to round-off. Everywhere, the numpy twin's value to round-off."""
    dx, gamma, n = 0.01, 3.0, 24
    h = 2 * dx
    k = np.arange(n) * dx
    x, z = (a.ravel() for a in np.meshgrid(k, k))
    u, w = gamma * z, np.zeros(x.size)
    rho = np.full(x.size, 1000.0)
    m = rho * dx * dx
    kind = np.full(x.size, FLUID, np.int8)
    s = NeighbourSearch((-0.05, 0.3, -0.05, 0.3), x.size, h, dx, 0.2 * h)
    s.update(x, z, kind)
    tau = tuple(np.zeros(x.size) for _ in range(3))
    viscosity.build_sps("wendland")(x, z, u, w, rho, m, kind, s.nbr, s.nn, h, dx, *tau)
    twin = reference.sps_stress(x, z, u, w, rho, m, kind, h, dx, reference.wendland)
    for fast, slow in zip(tau, twin):
        np.testing.assert_allclose(fast, slow, rtol=1e-10, atol=1e-14)
    offsets = np.arange(-4, 5) * dx
    ox, oz = (a.ravel() for a in np.meshgrid(offsets, offsets))
    r = np.hypot(ox, oz)
    near = (r > 0) & (r < 2 * h)
    moment = -(dx * dx * reference.wendland(r[near], h)[1] / r[near] * oz[near] ** 2).sum()
    assert moment == pytest.approx(1.0, abs=2e-3)
    shear = gamma * moment
    inner = (x >= 2 * h) & (x <= k[-1] - 2 * h) & (z >= 2 * h) & (z <= k[-1] - 2 * h)
    assert inner.sum() == (n - 8) ** 2
    width = dx
    np.testing.assert_allclose(tau[1][inner], (viscosity.C_S * width) ** 2 * shear**2, rtol=1e-9)
    for diagonal in (tau[0], tau[2]):
        np.testing.assert_allclose(diagonal[inner], -2 / 3 * viscosity.C_I * width**2 * shear**2, rtol=1e-9)


def mechanical_energy_lost(turbulence, dx, t_end):
    """Share of the initial kinetic + potential energy of the water lost by t_end."""
    scene = load_scene(DAM_BREAK, [f"fluid.dx={dx}", f'fluid.turbulence="{turbulence}"'])
    sim = Simulation(scene, DAM_BREAK)
    g = scene["run"]["gravity"]

    def energy():
        P = sim.fluid.particles
        f = P.kind == FLUID
        return float((P.m[f] * (0.5 * (P.u[f] ** 2 + P.w[f] ** 2) + g * P.z[f])).sum())

    e0 = energy()
    while sim.t < t_end:
        sim.step(t_end)
    return (e0 - energy()) / e0


def test_sps_dissipates_more_of_a_dam_break_than_none():
    """The SPS stress is dissipative (its eddy viscosity ν_t ≥ 0 acts on the strain rate):
    by the time the surge reaches the far wall the water has lost more of its mechanical
    energy with it than without."""
    without = mechanical_energy_lost("none", 0.02, 0.5)
    with_sps = mechanical_energy_lost("sps", 0.02, 0.5)
    assert with_sps > without


def test_a_run_without_viscosity_or_turbulence_computes_neither():
    """No `viscosity` and no `turbulence` in the scene: the rates kernel is the one
    specialised without either term, and no SPS stress is computed or stored."""
    sim = Simulation(load_scene(DAM_BREAK, ["fluid.dx=0.05"]), DAM_BREAK)
    assert sim.fluid._sps is None and all(t.size == 0 for t in sim.fluid.tau)
    assert sim.fluid._rates.py_func.__qualname__ == "rates_template__riemann_none_wendland"
    sim = Simulation(load_scene(DAM_BREAK, ["fluid.dx=0.05", "fluid.viscosity=1e-6", 'fluid.turbulence="sps"']),
                     DAM_BREAK)
    assert sim.fluid._rates.py_func.__qualname__ == "rates_template__riemann_none_wendland_laminar_sps"
