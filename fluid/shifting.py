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
surface cuts (with 0.9 the rows beneath were lifted into the surface layer: docs/fluid.md),
and is not shifted at all below 0.6 (a splash or the surface row itself); the surface
normal is −∇Γ/|∇Γ|. A shift is never
longer than 0.1 dx. Each shift changes the particle's density by the continuity equation
over the displacement, Δρ_i = ρ_i Σ_j V_j (δr_i − δr_j)·∇_iW_ij (boundaries do not
shift), so that the density and the volume the particles fill stay consistent; velocity
is not re-interpolated to the new position (a first-order correction left out, as in
Sun et al.).
"""
import math

import numpy as np
from numba import njit, prange

from .particles import FLUID

R_TENSILE, N_TENSILE = 0.2, 4
SURFACE, SPLASH = 0.99, 0.6
CAP = 0.1          # largest shift, in dx


@njit(cache=True, inline="always")
def tensile(wij, w_dx):
    """The tensile factor 1 + R (W_ij / W(dx))^n of a pair's concentration gradient."""
    return 1.0 + R_TENSILE * (wij / w_dx) ** N_TENSILE


@njit(cache=True, inline="always")
def direction(gamma, gx, gz, nx, nz):
    """The shift of a fluid particle per unit coefficient, −(gx, gz), from its kernel sum
    Γ (self included), its tensile-weighted gradient sum g = Σ_j V_j F_ij [1 + R q^n] x_ij
    and its concentration gradient ∇Γ = Σ_j V_j F_ij x_ij = (nx, nz): none for a splash
    (Γ < SPLASH), the part along the surface near it (Γ < SURFACE), all of it inside."""
    if gamma < SPLASH:
        return 0.0, 0.0
    ox = -gx
    oz = -gz
    if gamma < SURFACE:
        norm = math.sqrt(nx * nx + nz * nz)
        if norm > 0.0:
            ex = -nx / norm        # outward normal, −∇Γ/|∇Γ|
            ez = -nz / norm
            along = ox * ex + oz * ez
            ox -= along * ex
            oz -= along * ez
    return ox, oz


@njit(cache=True, parallel=True)
def scale(kind, ox, oz, coef, cap, sx, sz):
    """sx, sz = coef (ox, oz) for every fluid particle, no longer than cap; 0 for the others."""
    for i in prange(kind.size):
        a = 0.0
        b = 0.0
        if kind[i] == FLUID:
            a = coef * ox[i]
            b = coef * oz[i]
            size = math.sqrt(a * a + b * b)
            if size > cap:
                a *= cap / size
                b *= cap / size
        sx[i] = a
        sz[i] = b


class Shifting:
    """The shift of a solver's fluid particles. The sums it needs are gathered in the
    rates pass at the end of each step (fluid/rates.py), at the positions the next step
    starts from; the next step applies the shift after its drift (``apply``), and the
    rates pass that follows adds each particle's density change from its own and its
    neighbours' shifts (``drho``). The shift thus lags the positions by one drift,
    u dt ≪ dx; gathering it there saves two passes over the neighbours a step."""

    def __init__(self, strength: float, n: int):
        self.strength = strength
        self.ox, self.oz = np.zeros(n), np.zeros(n)       # per unit coefficient (``direction``)
        self.sx, self.sz, self.drho = np.zeros(n), np.zeros(n), np.zeros(n)

    def shifts(self, solver, vmax, dt):
        """The shift (sx, sz) of every particle of ``solver`` for a step dt whose largest
        speed was vmax: coef = C_s · CFL · Ma · (2h)² = 4 C_s h vmax dt, with the step's own
        Courant number CFL = c0 dt / h and Ma = vmax / c0."""
        coef = 4.0 * self.strength * solver.h * vmax * dt
        scale(solver.particles.kind, self.ox, self.oz, coef, CAP * solver.dx, self.sx, self.sz)
        return self.sx, self.sz

    def apply(self, solver, vmax, dt):
        """Move the fluid particles of ``solver`` by their shift."""
        sx, sz = self.shifts(solver, vmax, dt)
        solver.particles.x += sx
        solver.particles.z += sz

    def permute(self, order):
        """Follow the particles' reordering (the applied shift is read by the next rates pass)."""
        self.sx, self.sz = self.sx[order], self.sz[order]
