"""Probes sampled from the particle state: pressure at a point, free-surface elevation
at a given x, and the surge front along the bed."""
import math

import numpy as np
from numba import njit

from .kernels import KERNELS
from .neighbours import columns, image
from .particles import FLUID
from .specialise import specialise


def fluid_sums_template(px, pz, x, z, rho, p, m, kind, h, xmin, zmin, cell, ncx, ncz, period, order, cell_start):
    """Kernel sums near (px, pz): returns (Σ V_j W over the fluid particles, the same over the
    boundary particles that the water presses on (p_k > 0: the wall rule gives them the
    water's pressure, boundary.py), and Σ p_j V_j W over both), through the seam of a domain
    periodic in x (``period`` > 0). Part: ``kernel``."""
    cx = int((px - xmin) / cell)
    cz = int((pz - zmin) / cell)
    lo, hi = columns(cx, ncx, period)
    vol = 0.0
    pressed = 0.0
    pres = 0.0
    for jz in range(max(cz - 1, 0), min(cz + 2, ncz)):
        for jx in range(lo, hi):
            c = jz * ncx + jx % ncx
            for s in range(cell_start[c], cell_start[c + 1]):
                j = order[s]
                r = math.hypot(image(px - x[j], period), pz - z[j])
                wij, f = kernel(r, h)
                v = m[j] / rho[j] * wij
                if kind[j] == FLUID:
                    vol += v
                elif p[j] > 0.0:
                    pressed += v
                else:
                    continue
                pres += p[j] * v
    return vol, pressed, pres


def surface_template(px, ztop, zbot, step, x, z, rho, p, m, kind, h, xmin, zmin, cell, ncx, ncz,
                     period, order, cell_start):
    """Highest z on the vertical x = px where the fluid fraction Σ V_j W reaches ½ (NaN if
    dry): a downward scan in ``step`` then bisection. Part: ``sums``."""
    zz = ztop
    while zz > zbot:
        if sums(px, zz, x, z, rho, p, m, kind, h, xmin, zmin, cell, ncx, ncz, period, order, cell_start)[0] >= 0.5:
            lo = zz
            hi = zz + step
            for _ in range(30):
                mid = 0.5 * (lo + hi)
                if sums(px, mid, x, z, rho, p, m, kind, h, xmin, zmin, cell, ncx, ncz, period, order,
                        cell_start)[0] >= 0.5:
                    lo = mid
                else:
                    hi = mid
            return 0.5 * (lo + hi)
        zz -= step
    return np.nan


def face_force_template(px, z0, z1, points, wet_min, x, z, rho, p, m, kind, h, xmin, zmin, cell, ncx, ncz,
                        period, order, cell_start):
    """∫ p dz along x = px from z0 to z1 by the trapezoid rule over ``points`` equally spaced
    points, p read at each as the pressure probe reads it (wet share at least ``wet_min``,
    else 0): the horizontal force per metre on a vertical face. Part: ``sums``."""
    dz = (z1 - z0) / (points - 1)
    total = 0.0
    for k in range(points):
        vol, pressed, pres = sums(px, z0 + k * dz, x, z, rho, p, m, kind, h, xmin, zmin, cell, ncx, ncz, period,
                                  order, cell_start)
        wet = vol + pressed
        value = pres / wet if wet > 1e-6 and wet >= wet_min else 0.0
        total += value * (0.5 if k == 0 or k == points - 1 else 1.0)
    return total * dz


@njit(cache=True)
def front_position(x, z, kind, nbr, nn, support, zbed, band, min_neighbours, period):
    """Largest x of a fluid particle within ``band`` above the bed that has at least
    ``min_neighbours`` fluid neighbours closer than ``support`` (isolated droplets do not
    count)."""
    best = -np.inf
    r2max = support * support
    for i in range(x.size):
        if kind[i] != FLUID or z[i] > zbed + band or x[i] <= best:
            continue
        count = 0
        for k in range(nn[i]):
            j = nbr[i, k]
            if kind[j] == FLUID and image(x[j] - x[i], period) ** 2 + (z[j] - z[i]) ** 2 < r2max:
                count += 1
        if count >= min_neighbours:
            best = x[i]
    return best


_BUILT = {}


def probe_kernels(kernel: str):
    """(fluid_sums, surface, face_force) specialised for the solver's smoothing kernel."""
    if kernel not in _BUILT:
        sums = specialise(fluid_sums_template, kernel, parallel=False, kernel=KERNELS[kernel])
        _BUILT[kernel] = (sums, specialise(surface_template, kernel, parallel=False, sums=sums),
                          specialise(face_force_template, kernel, parallel=False, sums=sums))
    return _BUILT[kernel]


class Probe:
    """A named probe; ``sample(solver)`` returns its value at the solver's current state.

    kinds: ``pressure`` (Pa, Shepard-normalised kernel interpolation p = Σ p_j V_j W / Σ V_j W
    over the fluid particles and the boundary particles the water presses on, which carry
    the water's pressure extrapolated to them (boundary.py), where that wet share Σ V_j W
    of the kernel is at least ``wet_min``, else 0: ½ on the free surface, 1 under water, on
    a wall's face and in a corner, whatever gap the water leaves at the face; a point the
    water does not cover reads atmospheric pressure, not that of a splash a kernel radius
    away);
    ``elevation`` (m, the z where the fluid fraction Σ V_j W falls to ½ on the vertical
    through x; NaN if dry); ``front`` (m, the leading edge x_max + dx/2 of the fluid
    along the bed at z, ignoring droplets with fewer than 3 fluid neighbours); ``force``
    (N/m, the horizontal force on the vertical face at x from z to z_top, ∫ p dz of the
    pressure read as a pressure probe reads it at points at most dx/2 apart).
    """

    KINDS = ("pressure", "elevation", "front", "force")

    def __init__(self, name, kind, x=None, z=None, wet_min=0.5, z_top=None):
        self.name, self.kind, self.x, self.z, self.wet_min, self.z_top = name, kind, x, z, wet_min, z_top

    @staticmethod
    def _state(solver):
        """The particle arrays and cell lists the probe kernels read."""
        s, g, P = solver.search, solver.search.grid, solver.particles
        return (P.x, P.z, P.rho, P.p, P.m, P.kind, solver.h, g.xmin, g.zmin, g.cell, g.ncx, g.ncz,
                g.period, s.order, s.cell_start)

    def wet_share(self, solver) -> float:
        """The share of a pressure probe's kernel that the water and the boundary particles it
        presses on cover, Σ V_j W over both (compared with ``wet_min``)."""
        vol, pressed, _ = probe_kernels(solver.kernel)[0](self.x, self.z, *self._state(solver))
        return vol + pressed

    def sample(self, solver) -> float:
        s, g, P = solver.search, solver.search.grid, solver.particles
        args = self._state(solver)
        sums, surface, face_force = probe_kernels(solver.kernel)
        if self.kind == "force":
            points = max(2, math.ceil((self.z_top - self.z) / (0.5 * solver.dx)) + 1)
            return face_force(self.x, self.z, self.z_top, points, self.wet_min, *args)
        if self.kind == "pressure":
            vol, pressed, pres = sums(self.x, self.z, *args)
            wet = vol + pressed
            return pres / wet if wet > 1e-6 and wet >= self.wet_min else 0.0
        if self.kind == "elevation":
            ztop = g.zmin + g.ncz * g.cell
            return float(surface(self.x, ztop, g.zmin, 0.5 * solver.h, *args))
        return float(front_position(P.x, P.z, P.kind, s.nbr, s.nn, s.support, self.z, 3.0 * solver.dx, 3,
                                    s.period)) + 0.5 * solver.dx
