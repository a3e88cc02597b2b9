"""Particle packing statistics, the signs of clumping and voids.

Weakly-compressible SPH can go wrong without any density or speed leaving its band:
particles pair up or crowd closer than their volumes m/ρ say (clumping: the kernel sum
Σ_j V_j W_ij climbs above 1 while ρ stays at ρ0), or open holes (voids). Both show in the
distance from each fluid particle to its nearest fluid neighbour, which is dx on the
starting lattice.
"""
import math

import numpy as np
from numba import njit, prange

from .particles import FLUID


@njit(cache=True, parallel=True)
def nearest_fluid_distance(x, z, kind, nbr, nn, out):
    """out[i] = distance from fluid particle i to its nearest fluid neighbour in the
    neighbour table (inf for a particle with none in reach, NaN for non-fluid ones)."""
    for i in prange(x.size):
        best = np.inf if kind[i] == FLUID else np.nan
        if kind[i] == FLUID:
            for k in range(nn[i]):
                j = nbr[i, k]
                if kind[j] == FLUID:
                    r = math.hypot(x[j] - x[i], z[j] - z[i])
                    if r < best:
                        best = r
        out[i] = best


def spacing(solver, select=None) -> dict:
    """Nearest-neighbour spacing of the fluid particles over dx: its 1st percentile ``q01``,
    median ``median`` and 99th percentile ``q99``, its smallest ``min``, and ``isolated``,
    the number of fluid particles with no fluid neighbour within the kernel's reach (drops).
    ``select``: a boolean array over all particles restricting the statistics to some of
    the fluid ones (e.g. the interior, away from walls and free surface). Clumping shows as
    q01 (pairing) or the median (crowding) well below 1, voids as q99 well above it."""
    P, s = solver.particles, solver.search
    d = np.empty(P.n)
    nearest_fluid_distance(P.x, P.z, P.kind, s.nbr, s.nn, d)
    mine = P.kind == FLUID if select is None else (P.kind == FLUID) & select
    d = d[mine] / solver.dx
    inner = d[np.isfinite(d)]
    q01, median, q99 = np.percentile(inner, [1, 50, 99]) if inner.size else (np.nan,) * 3
    return {"q01": float(q01), "median": float(median), "q99": float(q99),
            "min": float(inner.min()) if inner.size else math.nan, "isolated": int(d.size - inner.size)}
