"""Tait equation of state, p = B[(ρ/ρ0)^γ − 1], B = ρ0 c0²/γ, γ = 7 (docs/references.md, Methods)."""
import numpy as np
from numba import njit, prange

GAMMA = 7.0


def tait_b(rho0: float, c0: float) -> float:
    """The Tait stiffness B = ρ0 c0² / γ (Pa)."""
    return rho0 * c0 * c0 / GAMMA


@njit(cache=True, inline="always")
def tait_pressure(rho, rho0, b):
    """p = B[(ρ/ρ0)^7 − 1]."""
    r = rho / rho0
    r2 = r * r
    return b * (r2 * r2 * r2 * r - 1.0)


@njit(cache=True, inline="always")
def tait_density(p, rho0, b):
    """Inverse of the Tait law: ρ = ρ0 (1 + p/B)^(1/7) (a number or an array)."""
    return rho0 * (1.0 + p / b) ** (1.0 / GAMMA)


def hydrostatic_density(z, surface: float, rho0: float, b: float, g: float):
    """Density that holds the column at rest, dp/dz = −ρ g with the Tait law (docs/references.md
    §3): with y = (ρ/ρ0)^7, B dy/dz = −ρ0 g y^(1/7) integrates to
    ρ = ρ0 [1 + (6/7) ρ0 g (H − z)/B]^(1/6). The linear ρ0 [1 + ρ0 g (H − z)/B]^(1/7) balances
    the column only to first order: it leaves ρ/ρ0 − 1 ≈ p/(7B) of g unbalanced at depth, 0.06 m/s²
    at 0.3 m with c0 = 10 √(g 0.5 m)."""
    return rho0 * (1.0 + (6.0 / 7.0) * rho0 * g * (surface - np.asarray(z)) / b) ** (1.0 / 6.0)


@njit(cache=True, parallel=True)
def update_fluid_pressure(rho, kind, p, rho0, b):
    """p_i from ρ_i for every fluid particle (boundary pressure is set by the wall rule)."""
    for i in prange(rho.size):
        if kind[i] == 0:
            p[i] = tait_pressure(rho[i], rho0, b)
