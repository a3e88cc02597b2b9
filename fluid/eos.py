"""Tait equation of state, p = B[(ρ/ρ0)^γ − 1], B = ρ0 c0²/γ, γ = 7 (methods.md)."""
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
    """Density that holds the column at rest: ρ = ρ0 [1 + ρ0 g (H − z)/B]^(1/7) (targets.md §3)."""
    return tait_density(rho0 * g * (surface - np.asarray(z)), rho0, b)


@njit(cache=True, parallel=True)
def update_fluid_pressure(rho, kind, p, rho0, b):
    """p_i from ρ_i for every fluid particle (boundary pressure is set by the wall rule)."""
    for i in prange(rho.size):
        if kind[i] == 0:
            p[i] = tait_pressure(rho[i], rho0, b)
