"""Where the Riemann solver's density flux acts (rates.riemann_pair): everywhere but in the
outer rows of a free surface at rest.

The flux U* − Ū = ½ Δp/(ρ̄ c̄), Δp = p_i − p_j + ρ̄ g (z_i − z_j), drives the pressure
toward the continuous hydrostatic profile. In the two outer rows of a free surface, whose
kernel the surface cuts, the SPH pressure gradient balances gravity at another state, and the
flux keeps feeding a slow slosh of the surface layer from the difference
(docs/validation/fluid_defaults.md). So each fluid particle carries a weight

  φ_i = max(clip((det L_i − 0.5)/0.3, 0, 1), min(|∇·u|_i h / (0.005 c0), 1)),

L_i = Σ_j V_j ∇_iW_ij ⊗ (x_j − x_i) the renormalisation matrix (det L = 1 in a full kernel;
0.34, 0.65 and 0.94 in the top three rows of a square lattice at h = 2 dx) and
∇·u_i = Σ_j V_j (u_j − u_i)·∇_iW_ij, over fluid and boundary neighbours; a pair's flux is
scaled by min(φ_i, φ_j). The rates pass that uses φ gathers L and ∇·u for the next one
(rates.py), so each evaluation reads the weights of the one before, half a step earlier.
Water that is compressed or stretched (an impact, a front, a
thinning layer: |∇·u| ten times the threshold and more) keeps the flux in full, which holds
its density in the sane band; water at rest has a tenth of the threshold.
"""
from numba import njit

DET_OFF, DET_ON = 0.5, 0.8     # det L over which the flux fades in
DIVERGENCE_ON = 0.005          # |∇·u| (in c0/h) that keeps the flux in full


@njit(cache=True, inline="always")
def flux_weight(det, div, prm):
    """φ of a fluid particle from its det L and ∇·u (prm: rates.PairParams, for h and c0)."""
    shape = min(max((det - DET_OFF) * (1.0 / (DET_ON - DET_OFF)), 0.0), 1.0)
    return max(shape, min(abs(div) * (prm.h / (DIVERGENCE_ON * prm.c0)), 1.0))
