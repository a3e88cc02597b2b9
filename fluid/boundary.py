"""Fixed wall particles (paper §1.3, eq. 10-11): they keep their position and velocity,
take part in continuity with their fluid neighbours, and get their pressure by one of two
rules: ``mean`` (the paper's), the equation of state at α times the mean of their own
density and that of their fluid neighbours; ``extrapolated`` (Adami, Hu & Adams 2012),
the fluid's pressure interpolated to the wall particle plus the hydrostatic step to it,
and the density that pressure gives (continuity's density is then overwritten)."""
from numba import njit, prange

from .eos import tait_density, tait_pressure
from .kernels import KERNELS
from .neighbours import image, separation as separation_part
from .particles import FLUID
from .specialise import specialise


@njit(cache=True, parallel=True)
def wall_pressure(x, z, rho, kind, nbr, nn, p, rho0, b, alpha, support, period):
    """p_k = p(α (ρ_k + ρ̄_i)/2), ρ̄_i = (1/n) Σ_i ρ_i over the n fluid neighbours of k
    closer than ``support`` (paper eq. 11; α = 1.0002 in the paper). A boundary particle
    with no fluid neighbour is dry: p_k = 0 (no fluid particle sees it; the probes read it
    as dry). ``period``: of a domain periodic in x (0: none)."""
    r2max = support * support
    for k in prange(rho.size):
        if kind[k] == FLUID:
            continue
        total = 0.0
        count = 0
        for s in range(nn[k]):
            j = nbr[k, s]
            if kind[j] == FLUID and image(x[j] - x[k], period) ** 2 + (z[j] - z[k]) ** 2 < r2max:
                total += rho[j]
                count += 1
        if count > 0:
            p[k] = tait_pressure(alpha * 0.5 * (rho[k] + total / count), rho0, b)
        else:
            p[k] = 0.0


# A wall particle has a normal where the gradient of its wall's particle volume is at least
# this many 1/h: a sixth of what the first row of a flat wall reads (0.68/h with the
# Wendland kernel at h = 2 dx, 0.59/h with the cubic spline at h = 1.3 dx); none deep inside
# a wall, where the sum cancels (the middle row of three, cubic).
NORMAL_MIN = 0.1


def extrapolated_template(x, z, u, w, rho, m, kind, nbr, nn, p, nx, nz, ax, az, h, g, rho0, b, period, ug, wg):
    """p_k = max(Σ_i W_ki (p_i + ρ_i (g − a_k)·(r_k − r_i)) / Σ_i W_ki, 0) over the fluid
    neighbours i of k, g = (0, −g) and a_k = (ax_k, az_k) the boundary particle's own
    acceleration (Adami, Hu & Adams 2012, eq. 27): the fluid's pressure interpolated to the
    wall particle plus the step that the hydrostatic and the wall's accelerating push put
    between them. Not below zero: a wall pushes, never pulls (unclamped, the wall above a
    run-up reads tension and draws water into itself). A boundary particle with no fluid
    neighbour is dry: it keeps its density and p_k = 0, as in ``wall_pressure``, which this
    replaces. Otherwise its density is the one its pressure gives, ρ_k = ρ0 (1 + p_k/B)^(1/7),
    as Adami et al. set it: continuity's density, which this pressure does not use, drifts
    far from ρ0, and V_k = m_k/ρ_k weighs the wall in the pair force, the shifting and the
    probes (docs/validation/fluid_defaults.md).
    Also the wall's normal toward the fluid, n_k = −Σ_j V⁰_j ∇_k W_kj / |…| over the
    boundary neighbours j with their rest volumes V⁰_j = m_j/ρ0 (away from the wall's mass;
    zero where |…| < NORMAL_MIN/h), for the wall pair's Riemann term (rates.wall_pair).
    And the velocity the wall presents to the laminar viscous term, (ug, wg)_k = 2 u_k − ũ_k
    with ũ_k = Σ_i W_ki u_i / Σ_i W_ki the fluid's velocity interpolated to it (Adami et al.
    2012, eq. 22-23: no slip at the wall's face), u_k where it has no fluid neighbour, if the
    constant ``noslip`` (a laminar viscosity is on; else ug, wg are not touched).
    ``period``: of a domain periodic in x (0: none). Parts: ``kernel``, ``separation``
    (rates.py)."""
    for k in prange(rho.size):
        if kind[k] == FLUID:
            continue
        wsum = 0.0
        psum = 0.0
        usum = 0.0
        wvsum = 0.0
        gx = 0.0
        gz = 0.0
        for s in range(nn[k]):
            j = nbr[k, s]
            dx = separation(x[k] - x[j], period)
            dz = z[k] - z[j]
            wkj, f = kernel((dx * dx + dz * dz) ** 0.5, h)
            if kind[j] == FLUID:
                wsum += wkj
                psum += wkj * (p[j] + rho[j] * ((g + az[k]) * (-dz) + ax[k] * (-dx)))
                if noslip:
                    usum += wkj * u[j]
                    wvsum += wkj * w[j]
            else:
                vf = f * m[j] / rho0
                gx -= vf * dx
                gz -= vf * dz
        if wsum > 0.0:
            p[k] = max(psum / wsum, 0.0)
            rho[k] = tait_density(p[k], rho0, b)
            if noslip:
                ug[k] = 2.0 * u[k] - usum / wsum
                wg[k] = 2.0 * w[k] - wvsum / wsum
        else:
            p[k] = 0.0
            if noslip:
                ug[k] = u[k]
                wg[k] = w[k]
        norm = (gx * gx + gz * gz) ** 0.5
        if norm * h > NORMAL_MIN:
            nx[k] = gx / norm
            nz[k] = gz / norm
        else:
            nx[k] = 0.0
            nz[k] = 0.0


_BUILT = {}


def extrapolated_pressure(kernel: str, noslip: bool = False, periodic: bool = False):
    """``extrapolated_template`` specialised for the solver's smoothing kernel, the no-slip
    image velocity and a periodic domain, compiled once."""
    key = (kernel, noslip, periodic)
    if key not in _BUILT:
        tag = kernel + ("_noslip" if noslip else "") + ("_periodic" if periodic else "")
        _BUILT[key] = specialise(extrapolated_template, tag, kernel=KERNELS[kernel], noslip=noslip,
                                 separation=separation_part(periodic))
    return _BUILT[key]
