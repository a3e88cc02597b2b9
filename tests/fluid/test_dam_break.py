"""Dam break (cases/dam_break.toml) against Martin & Moyce (1952), targets.md §3:
front speed dZ/dT over 1.5 ≤ T ≤ 3 within 10 % and Z within 15 % for T ≤ 3, both schemes."""
import math

import numpy as np
import pytest

from coupling.runner import Simulation
from coupling.scene import load_scene
from fluid import eos

T_EXP = np.array([0.849, 1.212, 1.602, 2.283, 2.950, 3.598, 3.905, 4.592, 4.961, 5.316])
Z_EXP = np.array([1.245, 1.443, 1.884, 2.689, 3.728, 4.528, 4.999, 5.841, 6.271, 6.717])


def front_curve(scheme, dx, t_end):
    case = "cases/dam_break.toml"
    scene = load_scene(case, [f'fluid.scheme="{scheme}"', f"fluid.dx={dx}"])
    sim = Simulation(scene, case)
    a = scene["fluid"]["block"][0]["x1"]
    front = next(p for p in sim.probes if p.kind == "front")
    t, x = [0.0], [front.sample(sim.fluid)]
    while sim.t < t_end:
        sim.step()
        if sim.fluid.steps % 10 == 0:
            t.append(sim.t)
            x.append(front.sample(sim.fluid))
    g = scene["run"]["gravity"]
    return np.array(t) * math.sqrt(2 * g / a), np.array(x) / a


@pytest.mark.parametrize("scheme", ["riemann", "classic"])
def test_dam_break_front_follows_martin_moyce(scheme):
    T, Z = front_curve(scheme, dx=0.0125, t_end=3.1 / math.sqrt(2 * 9.81 / 0.25))
    early = T_EXP <= 3.0
    z_sim = np.interp(T_EXP[early], T, Z)
    assert np.all(np.abs(z_sim / Z_EXP[early] - 1) < 0.15), z_sim
    window = (T >= 1.5) & (T <= 3.0)
    speed = np.polyfit(T[window], Z[window], 1)[0]
    exp_window = (T_EXP >= 1.5) & (T_EXP <= 3.0)
    speed_exp = np.polyfit(T_EXP[exp_window], Z_EXP[exp_window], 1)[0]
    assert speed == pytest.approx(speed_exp, rel=0.10)


def test_extrapolated_wall_keeps_the_collapsing_column_out_of_the_floor():
    """The wall pressure extrapolated from the water (fluid.wall_rule = "extrapolated") with
    the breakwater's scheme (Riemann, beta_min = 0, no CSPM, Wendland) without shifting (the
    scene refuses the two together) at dx = 0.02 m: over the collapse, the surge and the
    run-up on the far wall (1.5 s) no water particle gets deeper than dx/2 into the floor or
    the side walls (measured: none past a wall's face). Without the wall's Riemann term
    (rates.wall_pair) the bottom layer sank into the floor under the falling column, 7.5 dx
    deep, and a particle fell out of the domain at 1.28 s.
    The wall particles the water reaches are no denser than its pressure gives, ρ0 ≤ ρ_k ≤
    ρ0 (1 + p_top/B)^(1/7) with p_top = max p_i + max ρ_i g 2h (the hydrostatic step across
    the kernel); by continuity alone (with shifting) they had drifted to 391-1428 kg/m³."""
    case = "cases/dam_break.toml"
    dx = 0.02
    sets = [f"fluid.dx={dx}", 'fluid.wall_rule="extrapolated"', "fluid.beta_min=0", 'fluid.correction="none"',
            'fluid.kernel="wendland"', "fluid.h_factor=2"]
    scene = load_scene(case, sets)
    sim = Simulation(scene, case)
    wall = scene["wall"][0]
    P = sim.fluid.particles
    F = sim.fluid
    deepest, densest, lightest = 0.0, 0.0, np.inf
    while sim.t < 1.5:
        sim.step()
        f = P.kind == 0
        deepest = max(deepest, wall["z0"] - P.z[f].min(), wall["x0"] - P.x[f].min(), P.x[f].max() - wall["x1"])
        listed = np.arange(F.search.nbr.shape[1]) < F.search.nn[:, None]
        nbr = np.where(listed, F.search.nbr, 0)
        near = listed & f[nbr] & (np.hypot(P.x[nbr] - P.x[:, None], P.z[nbr] - P.z[:, None]) < 2 * F.h)
        wet = ~f & near.any(axis=1)                     # wall particles the water reaches
        p_top = P.p[f].max() + P.rho[f].max() * F.g * 2 * F.h
        densest = max(densest, P.rho[wet].max() / eos.tait_density(p_top, F.rho0, F.b))
        lightest = min(lightest, P.rho[wet].min() / F.rho0)
    assert deepest < 0.5 * dx, deepest / dx
    assert lightest >= 1.0 - 1e-9 and densest <= 1.0 + 1e-9, (lightest, densest)
