"""Slow, obviously-right numpy twins of the fluid kernels (O(N²), no neighbour search),
written from the formulas in the docstrings of fluid/rates.py, fluid/boundary.py,
fluid/kernels.py and the particle shifting of fluid/shifting.py. Tests compare the
fast kernels against them."""
import numpy as np


def cubic(r, h):
    q = r / h
    a = 10 / (7 * np.pi * h * h)
    w = np.where(q < 1, a * (1 - 1.5 * q**2 + 0.75 * q**3), np.where(q < 2, 0.25 * a * (2 - q) ** 3, 0.0))
    dw = np.where(q < 1, a / h * (-3 * q + 2.25 * q**2), np.where(q < 2, -0.75 * a / h * (2 - q) ** 2, 0.0))
    return w, dw


def wendland(r, h):
    q = r / h
    a = 7 / (4 * np.pi * h * h)
    t = np.clip(1 - q / 2, 0, None)
    return a * t**4 * (2 * q + 1), -5 * a * q * t**3 / h


def tait(rho, rho0, b):
    return b * ((rho / rho0) ** 7 - 1)


def wall_pressure(rho, kind, x, z, h, rho0, b, alpha):
    """Paper eq. 10-11: p_k = p(α (ρ_k + mean fluid ρ within 2h)/2); 0 with no fluid within 2h."""
    fluid = kind == 0
    p = np.where(fluid, tait(rho, rho0, b), 0.0)
    for k in np.flatnonzero(~fluid):
        near = fluid & (np.hypot(x - x[k], z - z[k]) < 2 * h)
        if near.any():
            p[k] = tait(alpha * 0.5 * (rho[k] + rho[near].mean()), rho0, b)
    return p


def extrapolated_wall(rho, m, kind, x, z, ax, az, h, g, rho0, b, kern):
    """Adami et al. 2012 eq. 27, clamped at 0: p_k = max(Σ W (p_i + ρ_i (g − a_k)·(r_k − r_i)) / Σ W, 0)
    with g = (0, −g), over fluid within 2h, and then ρ_k = ρ0 (1 + p_k/B)^(1/7); 0 with no fluid
    within 2h (ρ_k kept); normal n_k = −Σ_j (m_j/ρ0)
    ∇_k W_kj over the other boundary particles within 2h, unit where |n_k| h > 0.1, else zero.
    Returns p, ρ (the fluid's unchanged), n_x, n_z."""
    fluid = kind == 0
    p = np.where(fluid, tait(rho, rho0, b), 0.0)
    rho = rho.copy()
    nx, nz = np.zeros(rho.size), np.zeros(rho.size)
    for k in np.flatnonzero(~fluid):
        r = np.hypot(x - x[k], z - z[k])
        near = fluid & (r < 2 * h)
        if near.any():
            wk = kern(r[near], h)[0]
            gx, gz = -ax[k], -g - az[k]
            step = rho[near] * (gx * (x[k] - x[near]) + gz * (z[k] - z[near]))
            p[k] = max((wk * (p[near] + step)).sum() / wk.sum(), 0.0)
            rho[k] = rho0 * (1.0 + p[k] / b) ** (1.0 / 7.0)
        solid = ~fluid & (r < 2 * h) & (r > 0)
        dwdr = kern(r[solid], h)[1]
        n = -(m[solid] / rho0 * dwdr / r[solid] * np.array([x[k] - x[solid], z[k] - z[solid]])).sum(1)
        if np.hypot(*n) * h > 0.1:
            nx[k], nz[k] = n / np.hypot(*n)
    return p, rho, nx, nz


def sps_stress(x, z, u, w, rho, m, kind, h, width, kern):
    """τ/ρ of every fluid particle by Dalrymple & Rogers 2006 (fluid/viscosity.py): the
    velocity gradient G_ab = Σ_j V_j (u_a,j − u_a,i) ∂_bW_ij over every particle within 2h,
    S = (G + Gᵀ)/2, |S| = √(2 S:S), ν_t = (0.12 Δ)² |S|,
    τ/ρ = ν_t (2S − ⅔ tr S I) − ⅔ 0.0066 Δ² |S|² I. Returns (xx, xz, zz)."""
    tau = np.zeros((3, x.size))
    for i in np.flatnonzero(kind == 0):
        rx, rz = x[i] - x, z[i] - z
        r = np.hypot(rx, rz)
        near = (r < 2 * h) & (r > 0)
        grad = kern(r[near], h)[1] / r[near] * np.array([rx[near], rz[near]])   # ∇_i W_ij
        vol = m[near] / rho[near]
        dv = np.array([u[near] - u[i], w[near] - w[i]])
        G = (vol * dv) @ grad.T                                                  # G_ab = Σ V Δu_a ∂_b W
        S = 0.5 * (G + G.T)
        mag = np.sqrt(2 * (S * S).sum())
        t = (0.12 * width) ** 2 * mag * (2 * S - 2 / 3 * np.trace(S) * np.eye(2)) \
            - 2 / 3 * 0.0066 * width**2 * mag**2 * np.eye(2)
        tau[:, i] = t[0, 0], t[0, 1], t[1, 1]
    return tau


def ghost_velocity(u, w, kind, x, z, h, kern):
    """The velocity a boundary particle k presents to the laminar term with the extrapolated
    rule (Adami et al. 2012): 2 u_k − Σ W_ki u_i / Σ W_ki over the fluid within 2h; u_k with
    none. Returns (ug, wg) (the fluid's entries: their own velocity)."""
    ug, wg = u.copy(), w.copy()
    for k in np.flatnonzero(kind != 0):
        r = np.hypot(x - x[k], z - z[k])
        near = (kind == 0) & (r < 2 * h)
        if near.any():
            wk = kern(r[near], h)[0]
            ug[k] = 2 * u[k] - (wk * u[near]).sum() / wk.sum()
            wg[k] = 2 * w[k] - (wk * w[near]).sum() / wk.sum()
    return ug, wg


def rates(x, z, u, w, rho, p, m, kind, h, c0, rho0, g, alpha, delta, beta_min, scheme, cspm, kern,
          normals=None, nu=0.0, tau=None, ghost=None, gate=None):
    """``gate``: the flux weight φ of every particle (fluid/flux_gate.py), the Riemann pair's
    density flux scaled by min(φ_i, φ_j) (1 if None). ``normals`` = (nx, nz) of the boundary
    particles: the wall pair's Riemann term of the extrapolated rule, −2 V_k min(6v, c0) v with v = −u_ik·n_k > 0 for (x_i − x_k)·n_k > 0.
    ``nu``: the laminar term m_j 4ν (x_ij·∇_iW)/((ρ_i + ρ_j)(r² + 0.01h²)) u_ij over every
    neighbour of a fluid particle, a boundary neighbour at its velocity in ``ghost`` = (ug, wg)
    (its own if None); ``tau``: the SPS stress (xx, xz, zz)/ρ, adding
    m_j (τ_i/ρ_i² + τ_j/ρ_j²)·∇_iW over its fluid neighbours (fluid/viscosity.py)."""
    n = x.size
    drho, ax, az, abx, abz = (np.zeros(n) for _ in range(5))
    for i in range(n):
        dx, dz = x[i] - x, z[i] - z
        r = np.hypot(dx, dz)
        near = (r > 0) & (r < 2 * h) & ((kind[i] == 0) | (kind == 0))
        j = np.flatnonzero(near)
        r = r[j]
        grad = (kern(r, h)[1] / r) * np.array([dx[j], dz[j]])   # ∇_i W_ij, shape (2, nj)
        vol = m[j] / rho[j]
        uij = np.array([u[i] - u[j], w[i] - w[j]])
        if scheme == "riemann" and kind[i] == 0:
            wall = kind[j] != 0
            e = -np.array([dx[j], dz[j]]) / r
            dun = (uij * e).sum(0)
            rb = 0.5 * (rho[i] + rho[j])
            beta = np.clip(3 * np.maximum(dun, 0), beta_min * c0, c0)
            pstar = 0.5 * (p[i] + p[j]) + 0.5 * rb * beta * dun
            mom = -2 * m[j] * pstar / (rho[i] * rho[j])
            jump = (p[i] - p[j] + rb * g * (z[i] - z[j])) / (2 * rb * c0)
            if gate is not None:
                jump = jump * np.minimum(gate[i], gate[j])
            cont = 2 * rho[i] * vol * (0.5 * uij - jump * e)
            mom = np.where(wall, -m[j] * (p[i] / rho[i] ** 2 + p[j] / rho[j] ** 2), mom)   # eq. 10
            cont = np.where(wall, rho[i] * vol * uij, cont)
        elif scheme == "riemann":
            mom = np.zeros(j.size)
            cont = rho[i] * vol * uij
        else:
            vr = (uij * np.array([dx[j], dz[j]])).sum(0)
            mu = h * vr / (r**2 + 0.01 * h * h)
            visc = np.where(vr < 0, -alpha * c0 * mu / (0.5 * (rho[i] + rho[j])), 0.0)
            mom = -m[j] * (p[i] / rho[i] ** 2 + p[j] / rho[j] ** 2) - m[j] * visc
            cont = rho[i] * vol * uij
            if kind[i] == 0:
                both = kind[j] == 0
                rh = rho0 * g * (z[i] - z[j]) / c0**2
                psi = 2 * (rho[j] - rho[i] - rh) / r**2 * -np.array([dx[j], dz[j]])
                cont = cont + np.where(both, delta * h * c0 * vol * psi, 0.0)
        if normals is not None and kind[i] == 0:
            side = dx[j] * normals[0][j] + dz[j] * normals[1][j]
            v = -(uij * np.array([normals[0][j], normals[1][j]])).sum(0)
            mom = mom - np.where((kind[j] != 0) & (side > 0) & (v > 0), 2 * vol * np.minimum(6 * v, c0) * v, 0.0)
        fluid_j = kind[j] == 0
        A = (np.where(fluid_j, mom, 0.0) * grad).sum(1)
        Bw = (np.where(fluid_j, 0.0, mom) * grad).sum(1)
        if kind[i] == 0:
            abx[i], abz[i] = (np.where(kind[j] == 3, mom, 0.0) * grad).sum(1)   # from BODY particles
        S = grad @ cont.T                                     # S_ab = Σ ∇_a W v_b
        M = np.eye(2)
        if cspm and kind[i] == 0:
            L = (vol * grad) @ -np.array([dx[j], dz[j]]).T    # L_ab = Σ V ∂_a W (x_j − x_i)_b
            s = np.clip((np.linalg.det(L) - 0.3) / 0.3, 0, 1)
            M = s * L + (1 - s) * np.eye(2)
        Minv = np.linalg.inv(M)
        if kind[i] == 0:
            ax[i], az[i] = Minv @ A + Bw
            az[i] -= g
            xg = (np.array([dx[j], dz[j]]) * grad).sum(0)           # x_ij·∇_iW
            ug, wg = ghost if ghost is not None else (u, w)
            uj = np.where(kind[j] == 0, u[j], ug[j]), np.where(kind[j] == 0, w[j], wg[j])
            lam = m[j] * 4 * nu * xg / ((rho[i] + rho[j]) * (r**2 + 0.01 * h * h)) * np.array([u[i] - uj[0],
                                                                                          w[i] - uj[1]])
            visc = lam.sum(1)
            abx[i] += np.where(kind[j] == 3, lam[0], 0.0).sum()
            abz[i] += np.where(kind[j] == 3, lam[1], 0.0).sum()
            if tau is not None:
                ti = np.array([[tau[0][i], tau[1][i]], [tau[1][i], tau[2][i]]]) / rho[i]
                for jj, gj, fj in zip(j, grad.T, fluid_j):
                    if fj:
                        tj = np.array([[tau[0][jj], tau[1][jj]], [tau[1][jj], tau[2][jj]]]) / rho[jj]
                        visc = visc + m[jj] * (ti + tj) @ gj
            ax[i] += visc[0]
            az[i] += visc[1]
            drho[i] = np.trace(Minv @ S)
        else:
            drho[i] = np.trace(S)
    return drho, ax, az, abx, abz


def flux_gate(x, z, u, w, rho, m, kind, h, c0, kern):
    """The flux weight φ_i = max(clip((det L_i − 0.5)/0.3, 0, 1), min(|∇·u_i| h/(0.005 c0), 1)) of
    every fluid particle (1 for the others), L_i = Σ_j V_j ∇_iW_ij ⊗ (x_j − x_i) and
    ∇·u_i = Σ_j V_j (u_j − u_i)·∇_iW_ij over all its neighbours (fluid/flux_gate.py)."""
    phi = np.ones(x.size)
    for i in np.flatnonzero(kind == 0):
        dx, dz = x[i] - x, z[i] - z
        r = np.hypot(dx, dz)
        j = np.flatnonzero((r > 0) & (r < 2 * h))
        grad = (kern(r[j], h)[1] / r[j]) * np.array([dx[j], dz[j]])
        vol = m[j] / rho[j]
        L = (vol * grad) @ -np.array([dx[j], dz[j]]).T
        div = (vol * ((u[j] - u[i]) * grad[0] + (w[j] - w[i]) * grad[1])).sum()
        phi[i] = max(np.clip((np.linalg.det(L) - 0.5) / 0.3, 0, 1), min(abs(div) * h / (0.005 * c0), 1))
    return phi


def shift(x, z, rho, m, kind, h, dx, coef, kern):
    """Particle shifting's shift (sx, sz) of each fluid particle (0 for the others), over all
    particles j within 2h: δr_i = −coef Σ_j V_j [1 + R (W_ij/W(dx))^n] ∇_iW_ij with
    Γ_i = Σ_j V_j W_ij (self included), times 1 where the nearest neighbour is closer than
    0.85 dx, 0 beyond 0.95 dx and linear between; none below Γ = 0.6; below Γ = 0.99 only
    the part normal to −∇Γ, ∇Γ = Σ_j V_j ∇_iW_ij; at most 0.1 dx long."""
    sx, sz = np.zeros(x.size), np.zeros(x.size)
    w_dx = kern(np.array(dx), h)[0]
    for i in np.flatnonzero(kind == 0):
        rx, rz = x[i] - x, z[i] - z
        r = np.hypot(rx, rz)
        near = (r < 2 * h) & (r > 0)
        w, dwdr = kern(r[near], h)
        grad = dwdr / r[near] * np.array([rx[near], rz[near]])          # ∇_i W_ij
        v = m[near] / rho[near]
        gamma = m[i] / rho[i] * kern(np.array(0.0), h)[0] + (v * w).sum()
        if gamma < 0.6:
            continue
        crowding = np.clip((0.95 - r[near].min() / dx) / 0.1, 0.0, 1.0)
        d = -coef * crowding * (v * (1 + 0.2 * (w / w_dx) ** 4) * grad).sum(axis=1)
        if gamma < 0.99:
            e = -(v * grad).sum(axis=1)
            e /= np.hypot(*e)
            d -= (d @ e) * e
        size = np.hypot(*d)
        if size > 0.1 * dx:
            d *= 0.1 * dx / size
        sx[i], sz[i] = d
    return sx, sz


def shift_density(x, z, rho, m, kind, h, sx, sz, kern):
    """Particle shifting's density change of each fluid particle i from the shifts (sx, sz),
    over all particles j within 2h: ρ_i Σ_j V_j (δr_i − δr_j)·∇_iW_ij (0 for boundary particles)."""
    dsh = np.zeros(x.size)
    for i in np.flatnonzero(kind == 0):
        rx, rz = x[i] - x, z[i] - z
        r = np.hypot(rx, rz)
        near = (r < 2 * h) & (r > 0)
        dwdr = kern(r[near], h)[1]
        grad = dwdr / r[near] * np.array([rx[near], rz[near]])          # ∇_i W_ij
        v = m[near] / rho[near]
        dsh[i] = rho[i] * (v * ((sx[i] - sx[near]) * grad[0] + (sz[i] - sz[near]) * grad[1])).sum()
    return dsh
