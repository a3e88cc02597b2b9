"""Detection of a run going unstable, with a diagnosis (which particle, where, what)."""
import math

import numpy as np
from numba import njit, prange

from .kernels import KERNELS
from .neighbours import image
from .particles import FLUID
from .specialise import specialise

OK, NOT_FINITE, DENSITY, OUTSIDE, SPEED, CLUMPING = range(6)
REASONS = {
    NOT_FINITE: "position, velocity or density is not finite",
    DENSITY: "density left the sane band",
    OUTSIDE: "particle left the domain",
    SPEED: "speed exceeds the sound speed c0",
    CLUMPING: "particles clumped (neighbour table overflowed)",
}


@njit(cache=True, parallel=True)
def scan(x, z, u, w, rho, kind, rho_lo, rho_hi, xmin, xmax, zmin, zmax, c0, codes):
    """codes[i] = the first failed check of fluid particle i (0 if healthy); returns how many failed."""
    bad = 0
    c2 = c0 * c0
    for i in prange(x.size):
        code = OK
        if kind[i] == FLUID:
            v2 = u[i] * u[i] + w[i] * w[i]
            if not (math.isfinite(x[i]) and math.isfinite(z[i]) and math.isfinite(v2) and math.isfinite(rho[i])):
                code = NOT_FINITE
            elif rho[i] < rho_lo or rho[i] > rho_hi:
                code = DENSITY
            elif x[i] < xmin or x[i] > xmax or z[i] < zmin or z[i] > zmax:
                code = OUTSIDE
            elif v2 > c2:
                code = SPEED
        codes[i] = code
        if code != OK:
            bad += 1
    return bad


def describe(codes, x, z, u, w, rho, limit=5) -> str:
    """One line per failure kind with a few of the particles involved."""
    lines = []
    for code in np.unique(codes[codes != OK]):
        idx = np.flatnonzero(codes == code)
        shown = ", ".join(
            f"#{i} at (x={x[i]:.4g}, z={z[i]:.4g}) m, |u|={math.hypot(u[i], w[i]):.3g} m/s, rho={rho[i]:.5g}"
            for i in idx[:limit])
        lines.append(f"{REASONS[int(code)]}: {idx.size} particle(s): {shown}")
    return "; ".join(lines)


def kernel_sums_template(x, z, rho, m, kind, nbr, nn, h, period, gamma, ksum):
    """For every fluid particle its kernel sum Γ_i = Σ_j V_j W_ij and its kernel-sum density
    Σ_j m_j W_ij, self included, over fluid and boundary neighbours. Part: ``kernel``."""
    w0 = kernel(0.0, h)[0]
    for i in prange(x.size):
        g = 0.0
        s = 0.0
        if kind[i] == FLUID:
            g = w0 * m[i] / rho[i]
            s = w0 * m[i]
            for k in range(nn[i]):
                j = nbr[i, k]
                wij = kernel(math.sqrt(image(x[i] - x[j], period) ** 2 + (z[i] - z[j]) ** 2), h)[0]
                g += m[j] / rho[j] * wij
                s += m[j] * wij
        gamma[i] = g
        ksum[i] = s


_BUILT = {}


def density_consistency(solver) -> float:
    """The median over interior fluid particles (Γ_i ≥ 0.99: a full kernel) of
    |Σ_j m_j W_ij / ρ_i − 1|: 0 where the particles are spread as their densities say
    (docs/fluid.md, Particle shifting)."""
    if solver.kernel not in _BUILT:
        _BUILT[solver.kernel] = specialise(kernel_sums_template, solver.kernel, kernel=KERNELS[solver.kernel])
    P, s = solver.particles, solver.search
    gamma, ksum = np.empty(P.n), np.empty(P.n)
    _BUILT[solver.kernel](P.x, P.z, P.rho, P.m, P.kind, s.nbr, s.nn, solver.h, s.period, gamma, ksum)
    inner = (P.kind == FLUID) & (gamma >= 0.99)
    return float(np.median(np.abs(ksum[inner] / P.rho[inner] - 1.0)))
