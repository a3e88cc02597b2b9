"""Rates of change of density and velocity: one gather loop per particle over its
neighbour row, written in phases (reset, add each pair, finish).

Pair functions return (s, vx, vz): the pair adds s ∇_iW_ij to the momentum sum and
v·∇_iW_ij to the continuity sum. Because every term is linear in ∇_iW_ij, the CSPM
correction (∇W → L_i⁻¹ ∇W, L_i constant over j) is applied once per particle in the
finish phase: a_i = L_i⁻¹ A_i + B_i and dρ_i/dt = tr(L_i⁻¹ S_i), with A_i = Σ s ∇W over
fluid neighbours, B_i the same over boundary neighbours (uncorrected, paper eq. 10) and
S_i = Σ ∇W ⊗ v over all. Fluid-fluid and fluid-boundary pairs have separate pair
functions; boundary particles gather continuity from fluid neighbours only (paper §1.3).

Divisions are what a pair costs most: the pair functions and the loop divide by ρ_j in
the one form 1/ρ_j (the compiler computes it once per pair), and divide by what is
fixed over a row (ρ_i, c0) through a reciprocal that is hoisted out of the row.
"""
import math
from typing import NamedTuple

from numba import njit, prange

from .kernels import KERNELS, SUPPORT
from .neighbours import separation as separation_part
from .particles import BODY, FLUID
from .specialise import specialise



class PairParams(NamedTuple):
    """The constants the pair functions read: smoothing length h (m), sound speed c0 (m/s),
    rest density ρ0 (kg/m³), gravity g (m/s²), Tait stiffness B (Pa), artificial viscosity α
    and density diffusion δ (classic scheme), the CSPM guard's det L bounds, the Riemann
    dissipation floor β_min, extrapolated (1.0 with the extrapolated wall rule: the wall
    pair carries the Riemann term against the wall's normal) and the laminar kinematic
    viscosity ν (m²/s, fluid/viscosity.py), the period L of a domain periodic in x (m; 0:
    none) and a body acceleration gx along x (m/s², drives a periodic channel)."""

    h: float
    c0: float
    rho0: float
    g: float
    b: float
    alpha: float
    delta: float
    det_lo: float
    det_hi: float
    beta_min: float
    extrapolated: float
    nu: float = 0.0
    period: float = 0.0
    gx: float = 0.0


@njit(cache=True, inline="always")
def riemann_pair(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm):
    """Riemann solver in the pair (paper eq. 8-9, after Gao, Ren et al. 2012 and Zhang,
    Hu & Adams 2017; docs/references.md, Methods). With e = (x_j − x_i)/r, U_L = u_i·e, U_R = u_j·e:
    P* = (p_i + p_j)/2 + ½ ρ̄ β (U_L − U_R), U* = (U_L + U_R)/2 + ½ Δp/(ρ̄ c̄),
    u* = U* e + (ū − Ū e). Momentum: −2 m_j P*/(ρ_i ρ_j) ∇W; continuity:
    2 ρ_i V_j (u_i − u*)·∇W.
    Limiter β = clip(3 max(U_L − U_R, 0), β_min c̄, c̄): β_min = 0 is Zhang's
    low-dissipation solver, β_min = 1 the acoustic one; the floor damps the lattice
    noise of still water that the pure low-dissipation form leaves undamped.
    Well-balanced: Δp = p_i − p_j + ρ̄ g (z_i − z_j) leaves out the hydrostatic jump, so
    the dissipation does not drain a column at rest."""
    inv_r = 1.0 / r
    ex = -dx * inv_r
    ez = -dz * inv_r
    dun = (u[i] - u[j]) * ex + (w[i] - w[j]) * ez  # U_L − U_R
    rb = 0.5 * (rho[i] + rho[j])
    c = prm.c0
    beta = min(max(3.0 * max(dun, 0.0), prm.beta_min * c), c)
    pstar = 0.5 * (p[i] + p[j]) + 0.5 * rb * beta * dun
    q = 0.5 * (p[i] - p[j] + rb * prm.g * (z[i] - z[j])) / (rb * c)  # U* − Ū
    inv_j = 1.0 / rho[j]
    vj = m[j] * inv_j
    k = 2.0 * rho[i] * vj
    s = -2.0 * vj * pstar * (1.0 / rho[i])
    return s, k * (0.5 * (u[i] - u[j]) - q * ex), k * (0.5 * (w[i] - w[j]) - q * ez)


@njit(cache=True, inline="always")
def symmetric_pair(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm):
    """Paper eq. 6-7 (and eq. 10 against a wall): momentum −m_j (p_i/ρ_i² + p_j/ρ_j²) ∇W,
    continuity ρ_i V_j u_ij·∇W."""
    inv_j = 1.0 / rho[j]
    vj = m[j] * inv_j
    k = rho[i] * vj
    s = -(m[j] * (p[i] * (1.0 / (rho[i] * rho[i]))) + vj * p[j] * inv_j)
    return s, k * (u[i] - u[j]), k * (w[i] - w[j])


@njit(cache=True, inline="always")
def wall_pair(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm):
    """Fluid-wall pair, paper eq. 10 (``symmetric_pair``). With prm.extrapolated (the
    extrapolated wall rule) the Riemann problem against the wall is added along its
    normal n_k, the wall side mirroring the fluid's (Zhang, Hu & Adams 2017, as in
    SPHinXsys): a particle in front of the wall ((x_i − x_k)·n_k > 0) approaching it at
    v = −u_ik·n_k > 0 has U_L − U_R = 2v, and P* gains ½ ρ_i β (2v) with their
    low-dissipation limiter β = min(3 (U_L − U_R), c0) = min(6v, c0): momentum
    −2 V_k min(6v, c0) v ∇W. The extrapolated pressure alone is a smooth mean of the water's
    and does not stop water from sinking into a floor (dam break at dx = 0.02 m: 6-7.5 dx
    deep within 1.3 s); this term holds it at the first wall row (the deepest particle
    0.4-0.8 dx past the face there). The acoustic β = c0 also holds it, but damps waves: a
    viscous ρ c0 v on every small approach (the tests' progressive wave 6 % lower,
    docs/fluid.md). Only the normal approach is resisted: along
    the pair direction the term would act on the tangential velocity and brake the flow
    like friction."""
    s, vx, vz = symmetric_pair(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm)
    if prm.extrapolated > 0.0 and dx * nx[j] + dz * nz[j] > 0.0:
        v = (u[j] - u[i]) * nx[j] + (w[j] - w[i]) * nz[j]
        if v > 0.0:
            s -= 2.0 * (m[j] / rho[j]) * min(6.0 * v, prm.c0) * v
    return s, vx, vz


@njit(cache=True, inline="always")
def viscosity(i, j, dx, dz, r, u, w, rho, m, prm):
    """Monaghan's artificial viscosity, the momentum coefficient −m_j Π_ij with
    Π_ij = −α c0 μ_ij/ρ̄ for approaching pairs, μ_ij = h u_ij·x_ij/(r² + 0.01h²)."""
    vr = (u[i] - u[j]) * dx + (w[i] - w[j]) * dz
    if vr >= 0.0:
        return 0.0
    h = prm.h
    return m[j] * prm.alpha * prm.c0 * h * vr / ((r * r + 0.01 * h * h) * (0.5 * (rho[i] + rho[j])))


@njit(cache=True, inline="always")
def laminar_coefficient(i, j, f, r2, rho, m, eta2, prm):
    """The laminar term of Lo & Shao 2002 (fluid/viscosity.py), a_i += c u_ij with
    c = m_j 4ν (x_ij·∇_iW)/((ρ_i + ρ_j)(r² + η²)), x_ij·∇_iW = F r²."""
    return m[j] * 4.0 * prm.nu * f * r2 / ((rho[i] + rho[j]) * (r2 + eta2))


@njit(cache=True, inline="always")
def classic_pair(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm):
    """Standard WCSPH (paper eq. 6-7) with Monaghan's artificial viscosity:
    momentum −m_j (p_i/ρ_i² + p_j/ρ_j² + Π_ij) ∇W, continuity ρ_i V_j u_ij·∇W."""
    s, vx, vz = symmetric_pair(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm)
    return s + viscosity(i, j, dx, dz, r, u, w, rho, m, prm), vx, vz


@njit(cache=True, inline="always")
def classic_wall_pair(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm):
    """The classic scheme against a wall: ``wall_pair`` plus the artificial viscosity."""
    s, vx, vz = wall_pair(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm)
    return s + viscosity(i, j, dx, dz, r, u, w, rho, m, prm), vx, vz


@njit(cache=True, inline="always")
def classic_diffusive_pair(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm):
    """``classic_pair`` plus δ-SPH density diffusion (Molteni & Colagrossi 2009) between
    fluid particles, δ h c0 V_j ψ_ij·∇W with ψ_ij = 2(ρ_j − ρ_i − ρ^H_ji)(x_j − x_i)/r²; the
    hydrostatic part ρ^H_ji = ρ0 g (z_i − z_j)/c0² (linearised Tait) is taken out so that
    a column at rest stays at rest."""
    s, vx, vz = classic_pair(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm)
    rh = (prm.rho0 * prm.g * (1.0 / (prm.c0 * prm.c0))) * (z[i] - z[j])
    d = (2.0 * prm.delta * prm.h * prm.c0) * (m[j] * (1.0 / rho[j])) * (rho[j] - rho[i] - rh) / (r * r)
    return s, vx - d * dx, vz - d * dz


@njit(cache=True, inline="always")
def finish_plain(axx, azz, sxx, sxz, szx, szz, lxx, lxz, lzx, lzz, prm):
    """No correction: a = A, dρ/dt = tr S."""
    return axx, azz, sxx + szz


@njit(cache=True, inline="always")
def finish_cspm(axx, azz, sxx, sxz, szx, szz, lxx, lxz, lzx, lzz, prm):
    """CSPM kernel-gradient correction (paper eq. 8-9 denominators): ∇W → M⁻¹∇W with
    L_ab = Σ_j V_j ∂_aW_ij (x_j − x_i)_b, so that the gradient of a linear field is exact.
    Guard: M = s L + (1 − s) I with s = clip((det L − d_lo)/(d_hi − d_lo), 0, 1), so
    splashed and free-surface particles (det L → 0) fall back to the plain gradient."""
    det = lxx * lzz - lxz * lzx
    s = min(max((det - prm.det_lo) / (prm.det_hi - prm.det_lo), 0.0), 1.0)
    mxx = s * lxx + (1.0 - s)
    mxz = s * lxz
    mzx = s * lzx
    mzz = s * lzz + (1.0 - s)
    dm = mxx * mzz - mxz * mzx
    if dm < 1e-3:
        return axx, azz, sxx + szz
    ixx = mzz / dm
    ixz = -mxz / dm
    izx = -mzx / dm
    izz = mxx / dm
    return (ixx * axx + ixz * azz, izx * axx + izz * azz,
            ixx * sxx + ixz * szx + izx * sxz + izz * szz)


def rates_template(x, z, u, w, rho, p, m, nx, nz, kind, nbr, nn, prm, tau, ug, wg, drho, ax, az, abx, abz):
    """dρ/dt for every particle and the acceleration of every fluid particle (a boundary
    particle's entry, its own acceleration, is the solver's to set); (abx, abz)
    is the part of a fluid particle's acceleration due to BODY particles (what the
    coupler's force balance compares with the force on the bodies).
    Parts: ``kernel``, ``pair_fluid`` (fluid-fluid), ``pair_wall`` (fluid-boundary),
    ``finish`` (the correction of the fluid-fluid sums), ``separation`` (along x: the nearest
    periodic image, or plain), and the constants ``laminar`` (the
    laminar viscous term, prm.nu, with (ug, wg) the velocity a boundary particle presents to
    it) and ``sps`` (the SPS stress, ``tau`` = (τxx, τxz, τzz)/ρ of every particle;
    fluid/viscosity.py). Boundary pairs keep the plain gradient (paper
    eq. 10), so that their forces are pairwise equal and opposite; the viscous terms are
    not corrected (they are not gradients)."""
    h = prm.h
    r2max = (SUPPORT * h) ** 2
    eta2 = 0.01 * h * h
    txx, txz, tzz = tau
    for i in prange(x.size):
        fluid_i = kind[i] == FLUID
        axx = 0.0
        azz = 0.0
        bxx = 0.0
        bzz = 0.0
        cxx = 0.0
        czz = 0.0
        sxx = 0.0
        sxz = 0.0
        szx = 0.0
        szz = 0.0
        lxx = 0.0
        lxz = 0.0
        lzx = 0.0
        lzz = 0.0
        vxx = 0.0                                    # the viscous terms, uncorrected
        vzz = 0.0
        for k in range(nn[i]):
            j = nbr[i, k]
            fluid_j = kind[j] == FLUID
            if not (fluid_i or fluid_j):
                continue
            dx = separation(x[i] - x[j], prm.period)
            dz = z[i] - z[j]
            r2 = dx * dx + dz * dz
            if r2 >= r2max:                         # in the row's skin, beyond the support
                continue
            r = math.sqrt(r2)
            wij, f = kernel(r, h)
            if f == 0.0:
                continue
            gx = f * dx
            gz = f * dz
            if fluid_i and fluid_j:
                s, vx, vz = pair_fluid(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm)
                axx += s * gx
                azz += s * gz
                if sps:
                    ri = 1.0 / rho[i]
                    rj = 1.0 / rho[j]
                    kxx = m[j] * (txx[i] * ri + txx[j] * rj)
                    kxz = m[j] * (txz[i] * ri + txz[j] * rj)
                    kzz = m[j] * (tzz[i] * ri + tzz[j] * rj)
                    vxx += kxx * gx + kxz * gz
                    vzz += kxz * gx + kzz * gz
            else:
                s, vx, vz = pair_wall(i, j, dx, dz, r, z, u, w, rho, p, m, nx, nz, prm)
                bxx += s * gx
                bzz += s * gz
                if kind[j] == BODY:
                    cxx += s * gx
                    czz += s * gz
            if laminar and fluid_i:
                c = laminar_coefficient(i, j, f, r2, rho, m, eta2, prm)
                uj = u[j] if fluid_j else ug[j]
                wj = w[j] if fluid_j else wg[j]
                vxx += c * (u[i] - uj)
                vzz += c * (w[i] - wj)
                if kind[j] == BODY:
                    cxx += c * (u[i] - uj)
                    czz += c * (w[i] - wj)
            sxx += gx * vx
            sxz += gx * vz
            szx += gz * vx
            szz += gz * vz
            vj = m[j] * (1.0 / rho[j])
            lxx -= vj * gx * dx
            lxz -= vj * gx * dz
            lzx -= vj * gz * dx
            lzz -= vj * gz * dz
        if fluid_i:
            a_x, a_z, d = finish(axx, azz, sxx, sxz, szx, szz, lxx, lxz, lzx, lzz, prm)
            ax[i] = a_x + bxx + vxx + prm.gx
            az[i] = a_z + bzz + vzz - prm.g
            drho[i] = d
        else:
            drho[i] = sxx + szz
        abx[i] = cxx
        abz[i] = czz


SCHEMES = {
    "riemann": {"pair_fluid": riemann_pair, "pair_wall": wall_pair},
    "classic": {"pair_fluid": classic_diffusive_pair, "pair_wall": classic_wall_pair},
}
CORRECTIONS = {"cspm": finish_cspm, "none": finish_plain}
_BUILT = {}


def build_rates(scheme: str, correction: str, kernel: str, laminar: bool = False, sps: bool = False,
                periodic: bool = False):
    """The rates kernel specialised for (scheme, correction, kernel), the viscous terms asked
    for and a periodic domain (a kernel without them has no trace of them), compiled once."""
    key = (scheme, correction, kernel) + tuple(k for k, on in (("laminar", laminar), ("sps", sps),
                                                                ("periodic", periodic)) if on)
    if key not in _BUILT:
        _BUILT[key] = specialise(rates_template, "_".join(key), kernel=KERNELS[kernel],
                                 finish=CORRECTIONS[correction], laminar=laminar, sps=sps,
                                 separation=separation_part(periodic), **SCHEMES[scheme])
    return _BUILT[key]
