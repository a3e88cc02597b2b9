"""Particle shifting: after each step's drift, every fluid particle is moved a little
down the gradient of the particle concentration, which keeps the particles spread out
evenly where low numerical dissipation lets them crowd or pair under breaking waves
(docs/stability.md). The δ+-SPH form of Sun, Colagrossi, Marrone & Zhang (2017, eq. 13),
after Lind et al. (2012):

  δr_i = −C_s · CFL · Ma · (2h)² Σ_j [1 + R (W_ij / W(dx))^n] ∇_i W_ij V_j,

Ma = max|u| / c0, R = 0.2, n = 4 (the tensile term that keeps pairs apart), the sum
over fluid and boundary neighbours (boundaries repel) and C_s the scene's
``fluid.shifting`` (1 is Sun et al.'s value, 0 switches it off). Near the free surface
the concentration gradient is the surface's own: there the shift keeps only its part
along the surface. A particle counts as near the surface when its kernel sum
Γ_i = Σ_j V_j W_ij (self included) is below 0.99, the whole layer whose kernel the
surface cuts (a thinner layer, Γ_i < 0.9, would shift the rows beneath in full and lift
them into the surface layer: docs/validation/stability.md), and is not shifted at all
below 0.6 (a splash or the surface row itself); the surface normal is −∇Γ/|∇Γ|. A shift
is never longer than 0.1 dx. Each particle's density changes by the volume the shifts
give it, the continuity equation over the displacement (``shift_density_template``), so
the water's volume holds; density and velocity are not re-interpolated to the new
position (the shifts are small and that first-order correction is left out, as in Sun
et al.).
"""
import math

import numpy as np
from numba import njit, prange

from .kernels import KERNELS, SUPPORT
from .neighbours import separation as separation_part
from .particles import FLUID
from .specialise import specialise

R_TENSILE, N_TENSILE = 0.2, 4
SURFACE, SPLASH = 0.99, 0.6
CAP = 0.1          # largest shift, in dx


@njit(cache=True, parallel=True)
def volumes(m, rho, vol):
    """vol: V = m/ρ of every particle, so that the pair loops read V_j rather than divide
    once per pair (the shift and its density change share it: ρ changes only after both)."""
    for i in prange(m.size):
        vol[i] = m[i] / rho[i]


def shift_template(x, z, vol, kind, nbr, nn, h, dx, coef, period, sx, sz):
    """sx, sz: the shift of every fluid particle (0 for the others); ``vol``: each particle's
    volume m/ρ (``volumes``); ``period``: of a domain periodic in x (0: none). Parts:
    ``kernel``, ``separation`` (rates.py)."""
    inv_wdx = 1.0 / kernel(dx, h)[0]
    w_0 = kernel(0.0, h)[0]
    cap = CAP * dx
    r2max = (SUPPORT * h) ** 2
    for i in prange(x.size):
        ox = 0.0
        oz = 0.0
        if kind[i] == FLUID:
            gx = 0.0
            gz = 0.0
            nx = 0.0
            nz = 0.0
            gamma = w_0 * vol[i]
            for s in range(nn[i]):
                j = nbr[i, s]
                rx = separation(x[i] - x[j], period)
                rz = z[i] - z[j]
                r2 = rx * rx + rz * rz
                if r2 >= r2max:                         # in the row's skin, beyond the support
                    continue
                wij, f = kernel(math.sqrt(r2), h)
                v = vol[j]
                gamma += v * wij
                q = wij * inv_wdx
                t = v * f * (1.0 + R_TENSILE * q ** N_TENSILE)
                gx += t * rx
                gz += t * rz
                nx += v * f * rx
                nz += v * f * rz
            if gamma >= SPLASH:
                ox = -coef * gx
                oz = -coef * gz
                if gamma < SURFACE:
                    norm = math.sqrt(nx * nx + nz * nz)
                    if norm > 0.0:
                        ex = -nx / norm        # outward normal, −∇Γ/|∇Γ|, ∇Γ = Σ V F r_ij
                        ez = -nz / norm
                        along = ox * ex + oz * ez
                        ox -= along * ex
                        oz -= along * ez
                size = math.sqrt(ox * ox + oz * oz)
                if size > cap:
                    ox *= cap / size
                    oz *= cap / size
        sx[i] = ox
        sz[i] = oz


def shift_density_template(x, z, rho, vol, kind, nbr, nn, h, period, sx, sz, drho):
    """drho: the density change of every fluid particle that its neighbours' and its own
    shift make, the continuity equation over the displacement, Δρ_i = ρ_i Σ_j V_j (δr_i − δr_j)·∇_iW_ij
    (boundary particles do not shift); ``vol``: as in ``shift_template``. Parts: ``kernel``,
    ``separation``."""
    r2max = (SUPPORT * h) ** 2
    for i in prange(x.size):
        d = 0.0
        if kind[i] == FLUID:
            for s in range(nn[i]):
                j = nbr[i, s]
                rx = separation(x[i] - x[j], period)
                rz = z[i] - z[j]
                r2 = rx * rx + rz * rz
                if r2 >= r2max:
                    continue
                f = kernel(math.sqrt(r2), h)[1]
                d += vol[j] * f * ((sx[i] - sx[j]) * rx + (sz[i] - sz[j]) * rz)
            d *= rho[i]
        drho[i] = d


_BUILT = {}


def build_shift(kernel: str, periodic: bool = False):
    """The shifting kernels (shift, density change) for a smoothing kernel and a domain with
    ends or periodic in x, compiled once."""
    key = (kernel, periodic)
    if key not in _BUILT:
        tag, parts = kernel + ("_periodic" if periodic else ""), dict(kernel=KERNELS[kernel],
                                                                      separation=separation_part(periodic))
        _BUILT[key] = specialise(shift_template, tag, **parts), specialise(shift_density_template, tag, **parts)
    return _BUILT[key]


class Shifting:
    """The shift of a solver's fluid particles, computed (``shifts``) and applied (``apply``)
    once a step."""

    def __init__(self, strength: float, kernel: str, n: int, periodic: bool = False):
        self.strength = strength
        self._shift, self._density = build_shift(kernel, periodic)
        self.sx, self.sz, self.drho, self.vol = np.zeros(n), np.zeros(n), np.zeros(n), np.zeros(n)

    def shifts(self, solver, vmax, dt):
        """The shift (sx, sz) of every particle of ``solver`` for a step dt whose largest
        speed was vmax: coef = C_s · CFL · Ma · (2h)² = 4 C_s h vmax dt, with the step's own
        Courant number CFL = c0 dt / h and Ma = vmax / c0."""
        P, s = solver.particles, solver.search
        coef = 4.0 * self.strength * solver.h * vmax * dt
        volumes(P.m, P.rho, self.vol)
        self._shift(P.x, P.z, self.vol, P.kind, s.nbr, s.nn, solver.h, solver.dx, coef, s.period, self.sx, self.sz)
        return self.sx, self.sz

    def apply(self, solver, vmax, dt):
        """Move the fluid particles of ``solver`` by their shift and change their density by
        the volume the shift gives them."""
        sx, sz = self.shifts(solver, vmax, dt)
        P, s = solver.particles, solver.search
        self._density(P.x, P.z, P.rho, self.vol, P.kind, s.nbr, s.nn, solver.h, s.period, sx, sz, self.drho)
        P.x += sx
        P.z += sz
        P.rho += self.drho
