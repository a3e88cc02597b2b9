"""Particle shifting (fluid/shifting.py): on an even lattice nothing moves; a particle
pushed towards a neighbour is shifted back away from it, by the δ+-SPH amount, once it is
closer to it than 0.95 dx; at the free surface the shift keeps only its part along the
surface; and with shifting on, breaking waves no longer crowd the particles
(tests/test_stability.py, docs/stability.md)."""
import math

import numpy as np
import pytest

from coupling.runner import Simulation
from coupling.scene import load_scene
from fluid.particles import FLUID
from fluid.kernels import KERNELS
from fluid.shifting import CAP, CROWDED, N_TENSILE, R_TENSILE, SPLASH, SPREAD, SURFACE

from ..conftest import write_tank


@pytest.fixture
def tank(tmp_path):
    """A 0.6 m × 0.3 m still tank at dx = 0.02 m, Wendland h = 2 dx, shifting on."""
    path = write_tank(tmp_path, dx=0.02, width=0.6, depth=0.3,
                      fluid_extra='kernel = "wendland"\nh_factor = 2.0\nshifting = 1.0')
    return Simulation(load_scene(path), str(path))


def shifts(sim, vmax=1.0, dt=1e-4):
    """The shift the rates pass in the middle of a step would give the particles as they lie."""
    f = sim.fluid
    f.search.update(f.particles.x, f.particles.z, f.particles.kind)
    f._evaluate_rates(f.shifting.coefficient(f.h, vmax, dt))
    return f.shifting.sx.copy(), f.shifting.sz.copy()


def delta_plus(f, i, vmax, dt):
    """Particle i's kernel sum Γ and its shift as Sun et al. (2017) give it, ungated and
    unprojected, −C_s · 4h · vmax · dt · Σ_j V_j [1 + R (W_ij/W(dx))^n] ∇_iW_ij (C_s = 1 in
    ``tank``), summed here from the kernel over the particle's neighbours."""
    P, dx, h = f.particles, f.dx, f.h
    kernel = KERNELS[f.kernel]
    w_dx = kernel(dx, h)[0]
    grad, gamma = np.zeros(2), kernel(0.0, h)[0] * P.m[i] / P.rho[i]
    for j in f.search.nbr[i, :f.search.nn[i]]:
        r = np.array([P.x[i] - P.x[j], P.z[i] - P.z[j]])
        w, F = kernel(float(np.hypot(*r)), h)
        grad += P.m[j] / P.rho[j] * F * (1 + R_TENSILE * (w / w_dx) ** N_TENSILE) * r
        gamma += P.m[j] / P.rho[j] * w
    return gamma, -4.0 * h * vmax * dt * grad


def interior(P, dx, margin=5):
    fl = P.kind == FLUID
    return fl & (P.x > margin * dx) & (P.x < P.x[fl].max() - margin * dx) & (P.z > margin * dx) & \
        (P.z < P.z[fl].max() - margin * dx)


def test_even_lattice_is_left_alone_and_a_pushed_particle_moves_back(tank):
    """Away from surface and walls the lattice's shifts vanish to round-off (relative to a
    cap-sized shift); a particle moved 0.2 dx towards its right neighbour is shifted back
    to the left, along x, by a fraction of its displacement."""
    P, dx = tank.fluid.particles, tank.fluid.dx
    sx, sz = shifts(tank)
    inner = interior(P, dx)
    assert np.hypot(sx[inner], sz[inner]).max() < 1e-9 * CAP * dx
    i = int(np.flatnonzero(inner)[len(np.flatnonzero(inner)) // 2])
    P.x[i] += 0.2 * dx
    sx, sz = shifts(tank, vmax=10.0, dt=1e-3)
    assert sx[i] < 0.0 and abs(sz[i]) < 1e-6 * abs(sx[i])
    assert abs(sx[i]) < 0.2 * dx


def test_only_particles_crowding_a_neighbour_shift(tank):
    """A particle moved towards its right neighbour shifts by none of Sun et al.'s amount
    while it stays farther than 0.95 dx from it, by all of it once closer than 0.85 dx, and
    by the straight line between the two in between (half, midway)."""
    f = tank.fluid
    P, dx = f.particles, f.dx
    inner = np.flatnonzero(interior(P, dx))
    i = int(inner[inner.size // 2])
    x0, vmax, dt = P.x[i], 1.0, 1e-4
    for near, part in ((SPREAD + 0.02, 0.0), (0.5 * (CROWDED + SPREAD), 0.5), (CROWDED - 0.05, 1.0)):
        P.x[i] = x0 + (1.0 - near) * dx
        sx, sz = shifts(tank, vmax, dt)
        gamma, full = delta_plus(f, i, vmax, dt)
        assert gamma >= SURFACE and np.hypot(*full) < CAP * dx and full[0] < 0.0
        assert sx[i] == pytest.approx(part * full[0], rel=1e-9, abs=1e-12 * dx)


def test_free_surface_particles_shift_only_along_the_surface(tank):
    """Under a flat free surface the concentration gradient points straight into the water:
    unprojected, the shift would lift the top row out of it (computed here for one top
    particle, from the kernel); the top row's shift is zero to round-off, and so is the
    next row's. The top row is lowered by a quarter spacing, so that both rows are crowded
    and their shift is not gated off."""
    f = tank.fluid
    P, dx = f.particles, f.dx
    fl = P.kind == FLUID
    surface = P.z[fl].max()
    top = fl & (P.z > surface - 0.5 * dx) & (P.x > 5 * dx) & (P.x < 0.6 - 5 * dx)
    P.z[fl & (P.z > surface - 0.5 * dx)] -= 0.25 * dx
    vmax, dt = 10.0, 1e-3
    sx, sz = shifts(tank, vmax, dt)
    i = int(np.flatnonzero(top)[0])
    gamma, unprojected = delta_plus(f, i, vmax, dt)
    assert SPLASH <= gamma < SURFACE                   # a near-surface particle, not a splash
    assert unprojected[1] > 0.1 * CAP * dx and abs(unprojected[0]) < 1e-9 * unprojected[1]
    assert np.hypot(sx[top], sz[top]).max() < 1e-9 * unprojected[1]
    # nor is the row beneath it (a thinner surface layer lifted it by the cap, and the
    # breakwater's still-water pressure rose 11 %: docs/validation/stability.md)
    second = fl & (np.abs(P.z - (surface - dx)) < 0.1 * dx) & (P.x > 5 * dx) & (P.x < 0.6 - 5 * dx)
    assert second.sum() > 10 and np.abs(sz[second]).max() < 1e-9 * unprojected[1]


def test_shift_is_the_delta_plus_amount_and_capped(tank):
    """On an uneven patch the shift is proportional to 4 h max|u| dt (Sun et al. 2017:
    CFL·Ma·(2h)²) until it reaches the cap of 0.1 dx."""
    P, dx = tank.fluid.particles, tank.fluid.dx
    rng = np.random.default_rng(1)
    inner = interior(P, dx)
    P.x[inner] += 0.05 * dx * rng.standard_normal(inner.sum())
    small = np.hypot(*shifts(tank, vmax=1.0, dt=1e-5))[inner]
    double = np.hypot(*shifts(tank, vmax=2.0, dt=1e-5))[inner]
    assert double == pytest.approx(2 * small, rel=1e-9)
    huge = np.hypot(*shifts(tank, vmax=100.0, dt=1.0))[inner]
    assert huge.max() == pytest.approx(CAP * dx, rel=1e-12)
    assert math.isfinite(small.max()) and small.max() < CAP * dx
