"""Contact law of the DEM: linear spring-dashpot normal force without tension
(paper eq. 17) and a Coulomb-limited tangential force (eq. 18).

Normal force between two touching spheres, overlap delta = r_i + r_j - d_ij:
    F_n = max(0, k_n delta + c_n v_n)                                    (eq. 17)
The force never pulls, so a contact ends when F_n returns to zero, before the
overlap does. For a pair of effective mass m (m = m_1 m_2 / (m_1 + m_2)), with
beta = c_n / (2 m), w0^2 = k_n / m, w = sqrt(w0^2 - beta^2), this law gives
(Schwager & Poeschel 2007, Granular Matter 9, 465):
    t_c = (pi - atan2(2 beta w, w^2 - beta^2)) / w,    e = exp(-beta t_c).
Tangential force (eq. 18, F_t = min(k_t v_t, mu F_n)) in the limit k_t -> oo:
the solver holds v_t = 0 while |F_t| < mu F_n, and slides with |F_t| = mu F_n.
"""

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

G = 9.81


def _beta_omega(kn, cn, m):
    beta = cn / (2.0 * m)
    w2 = kn / m - beta * beta
    if w2 <= 0.0:
        raise ValueError(f"contact is overdamped for effective mass {m:g} kg/m (c_n^2 >= 4 k_n m)")
    return beta, np.sqrt(w2)


def _restitution_of_zeta(zeta):
    """e of the no-tension law as a function of zeta = c / (2 sqrt(k m)) < 1."""
    w = np.sqrt(1.0 - zeta * zeta)
    return np.exp(-zeta * (np.pi - np.arctan2(2.0 * zeta * w, w * w - zeta * zeta)) / w)


def _peak_factor(zeta):
    """delta_max w0 / v for an impact at speed v: exp(-zeta / sqrt(1 - zeta^2) atan(sqrt(1 - zeta^2) / zeta))."""
    w = np.sqrt(1.0 - zeta * zeta)
    return np.exp(-zeta / w * np.arctan2(w, zeta))


E_MIN = float(_restitution_of_zeta(1.0 - 1e-12))
"""Smallest restitution an underdamped no-tension contact reaches (e^-2 = 0.135)."""


@dataclass(frozen=True)
class ContactLaw:
    """Pair contact parameters, per metre of width (2D convention).

    kn: normal stiffness (N/m per m), cn: normal damping (N s/m per m), mu: pair
    friction coefficient, overlap: the overlap allowed, as a fraction of the sphere
    radius (the paper keeps delta_n < 0.01 r); blocks may start overlapping by at
    most this much.
    """

    kn: float
    cn: float
    mu: float
    overlap: float = 0.01

    def __post_init__(self):
        for name in ("kn", "overlap"):
            value = getattr(self, name)
            if not np.isfinite(value) or value <= 0.0:
                raise ValueError(f"contact: {name} must be positive, got {value!r}")
        for name in ("cn", "mu"):
            value = getattr(self, name)
            if not np.isfinite(value) or value < 0.0:
                raise ValueError(f"contact: {name} must be zero or positive, got {value!r}")

    @classmethod
    def from_restitution(cls, e, overlap, radius, mass, mu, speed=0.0, load=1.0, g=G):
        """k_n and c_n that give restitution e for a block of mass m against a wall
        while keeping the overlap below overlap * radius:

            zeta from e = exp(-beta t_c) (no-tension law, solved numerically),
            k_n = max(load m g / delta,  m (v f(zeta) / delta)^2),  delta = overlap radius,
            c_n = 2 zeta sqrt(k_n m),

        where the first term holds ``load`` block weights on one contact and the
        second stops an impact at ``speed`` v within delta (delta_max = v f / w0,
        f = exp(-zeta / sqrt(1 - zeta^2) atan(sqrt(1 - zeta^2) / zeta))).
        """
        if not E_MIN < e <= 1.0:
            raise ValueError(f"contact: restitution must lie in ({E_MIN:.3f}, 1], got {e!r}")
        for name, value in (("overlap", overlap), ("radius", radius), ("mass", mass), ("load", load)):
            if not np.isfinite(value) or value <= 0.0:
                raise ValueError(f"contact: {name} must be positive, got {value!r}")
        zeta = 0.0 if e == 1.0 else brentq(lambda z: _restitution_of_zeta(z) - e, 0.0, 1.0 - 1e-12, xtol=1e-14)
        delta = overlap * radius
        kn = max(load * mass * g / delta, mass * (speed * _peak_factor(zeta) / delta) ** 2)
        return cls(kn=kn, cn=2.0 * zeta * np.sqrt(kn * mass), mu=mu, overlap=overlap)

    def contact_time(self, m):
        """Duration of the normal force, t_c = (pi - atan2(2 beta w, w^2 - beta^2)) / w."""
        beta, w = _beta_omega(self.kn, self.cn, m)
        return (np.pi - np.arctan2(2.0 * beta * w, w * w - beta * beta)) / w

    def restitution(self, m):
        """Rebound e = exp(-beta t_c) of a pair of effective mass m."""
        return np.exp(-self.cn / (2.0 * m) * self.contact_time(m))

    def damped_period(self, m):
        """Half period of the damped spring, pi / w_d, w_d = sqrt(k/m - (c/2m)^2)."""
        return np.pi / _beta_omega(self.kn, self.cn, m)[1]

    def peak_overlap(self, m, speed):
        """Largest overlap of an impact at ``speed``: delta_max = v f(zeta) / w0."""
        zeta = self.cn / (2.0 * np.sqrt(self.kn * m))
        return speed * _peak_factor(zeta) * np.sqrt(m / self.kn)


def discrete_rebound(kn, c_set, m, h, speed, gap, speculative=True):
    """Rebound e and force duration of one normal impact as pybullet integrates it.

    pybullet's compliant contact (erp = h k / (h k + c), cfm = 1 / (h k + c)) is a
    backward-Euler spring-dashpot on the overlap delta and approach speed v:
        overlapping:  F = k delta_n + (c + k h) v_{n+1}  = k delta_{n+1} + c v_{n+1},
        apart by gap: F = (c + k h) (v_{n+1} - gap / h)   (speculative),
    F >= 0, m (v_{n+1} - v_n) = -h F, delta_{n+1} = delta_n + h v_{n+1}. A sphere on a
    wall box has the speculative force (pybullet's sphere-box test reports a gap within
    its breaking threshold); two spheres have not (its sphere-sphere test reports only an
    overlap), so between blocks the force starts in the first step that begins
    overlapping: ``speculative=False``. Both reproduce pybullet's rebound to round-off
    (tests/solids). ``gap`` (< speed h) is the distance left at the start of the step in
    which the spheres meet.
    """
    a = 1.0 + h * (h * kn + c_set) / m
    v, delta, steps = speed, -gap, 0
    while delta > -gap - speed * h:
        if delta >= 0.0:
            v_new = (v - h * kn * delta / m) / a
        elif speculative:
            v_new = (v - (h * kn + c_set) * delta / m) / a
        else:
            v_new = v
        v_new = min(v_new, v)               # the force never pulls
        steps += v_new != v
        v, delta = v_new, delta + h * v_new
    return -v / speed, steps * h


def damping_offset(law, m, h, phases=4, speculative=True):
    """gamma such that c_set = c_n - gamma k_n h gives the law's e = exp(-beta t_c)
    for effective mass m at step h, averaged over ``phases`` contact-start phases
    (``speculative``: as for ``discrete_rebound``, True against a wall, False between
    blocks). Backward Euler damps by about k h (gamma 1.1-1.4 against a wall, 0.4-1
    between blocks); the rest comes from where in a step the force starts and ends.
    Returns the largest gamma (c_set = 0) if even an undamped contact rebounds below e
    at this step."""
    target = law.restitution(m)
    starts = (np.arange(phases) + 0.5) / phases * h

    def error(gamma):
        c_set = law.cn - gamma * law.kn * h
        return np.mean([discrete_rebound(law.kn, c_set, m, h, 1.0, s, speculative)[0] for s in starts]) - target

    top = law.cn / (law.kn * h)
    if error(top) <= 0.0:
        return top
    return 0.0 if error(0.0) >= 0.0 else brentq(error, 0.0, top, xtol=1e-6)
