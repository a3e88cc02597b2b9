"""Two-stage Störmer-Verlet time integration and the time-step rule.

Density is treated like a position and velocity like a momentum, so that the acoustic
pair (ρ, u) is integrated symplectically (an explicit midpoint rule on both amplifies
acoustic modes by about (ω dt)⁴/8 a step). With rates R(x, ρ, u) = (Dρ, a):

  ρ^{n+½} = ρ^n + ½dt Dρ(x^n, u^n),        x^{n+½} = x^n + ½dt u^n
  u^{n+1} = u^n + dt a(x^{n+½}, ρ^{n+½}, ũ)   (ũ = u^n + ½dt a^n, used only by the dissipation)
  x^{n+1} = x^{n+½} + ½dt u^{n+1},          ρ^{n+1} = ρ^{n+½} + ½dt Dρ(x^{n+1}, u^{n+1})

The last rate evaluation is also the first of the next step, so a step costs two.
Only fluid particles move; boundary particles change density only.
"""
import math

from numba import njit, prange

from .particles import FLUID


@njit(cache=True, parallel=True)
def open_step(x, z, u, w, rho, kind, u0, w0, drho, ax, az, dt):
    """Half kick of ρ, half drift of x, and the predicted ũ; u^n is saved in u0, w0."""
    half = 0.5 * dt
    for i in prange(x.size):
        rho[i] += half * drho[i]
        if kind[i] == FLUID:
            u0[i] = u[i]
            w0[i] = w[i]
            x[i] += half * u[i]
            z[i] += half * w[i]
            u[i] += half * ax[i]
            w[i] += half * az[i]


@njit(cache=True, parallel=True)
def kick_drift(x, z, u, w, kind, u0, w0, ax, az, dt):
    """u^{n+1} = u^n + dt a^{n+½}, then the second half drift of x."""
    half = 0.5 * dt
    for i in prange(x.size):
        if kind[i] == FLUID:
            u[i] = u0[i] + dt * ax[i]
            w[i] = w0[i] + dt * az[i]
            x[i] += half * u[i]
            z[i] += half * w[i]


@njit(cache=True, parallel=True)
def wrap(x, kind, x0, period):
    """Put every fluid particle of a domain periodic in x back into [x0, x0 + period)."""
    for i in prange(x.size):
        if kind[i] == FLUID:
            x[i] = x0 + (x[i] - x0) % period


@njit(cache=True, parallel=True)
def close_step(rho, drho, dt):
    """The second half kick of ρ with the rates at the end of the step."""
    half = 0.5 * dt
    for i in prange(rho.size):
        rho[i] += half * drho[i]


@njit(cache=True, parallel=True)
def extremes(u, w, ax, az, kind):
    """Largest fluid speed² and acceleration² (for the time step and the health check)."""
    vmax2 = 0.0
    amax2 = 0.0
    for i in prange(u.size):
        if kind[i] == FLUID:
            vmax2 = max(vmax2, u[i] * u[i] + w[i] * w[i])
            amax2 = max(amax2, ax[i] * ax[i] + az[i] * az[i])
    return vmax2, amax2


def time_step(h, c0, vmax, amax, cfl, force_factor, nu=0.0):
    """dt = min(C h/(c0 + max|u|), C_f √(h/max|a|), 0.125 h²/ν) (docs/references.md, Methods: CFL,
    force and, with a laminar viscosity ν, viscous conditions; the last after Morris et al. 1997)."""
    dt = cfl * h / (c0 + vmax)
    if nu > 0.0:
        dt = min(dt, 0.125 * h * h / nu)
    if amax > 0.0:
        dt = min(dt, force_factor * math.sqrt(h / amax))
    return dt
