"""The numerical wave flume at coarse resolution on short flumes: progressive wave
height and period one wavelength from the paddle, active absorption against a reflecting
wall (steady with it, growing without), the standing wave's antinode and node, and a paddle
that never lets water through or behind it (at the largest stroke: tests/test_stability.py).

The test wave keeps the paper's kd = 1.11 (docs/references.md §1) in d = 0.2 m: T = 0.949 s,
L = 1.131 m, H = 0.04 m (H/d = 0.2, a little steeper than the paper's 0.16), at
dx = 0.016 m (d/dx = 12.5, H/dx = 2.5), with the [fluid] defaults.
Every run checks, after every step, that no fluid particle reaches the paddle's first row
of particles (dx/2 behind its face).
"""

import numpy as np
import pytest

from coupling.flume import D, H, T, flume, return_time, standing_flume
from coupling.runner import Simulation
from coupling.scene import load_scene
from coupling.waves import analyse, harmonics, heights_in_windows, node_position
from fluid.particles import FLUID
from fluid.wavemaker import LinearWave

def run_flume(path, every=10):
    """Run a flume scene; return ({gauge: (t, η)}, the paddle, the smallest distance of a
    fluid particle in front of the paddle face over all steps, the largest face excursion)."""
    scene = load_scene(path)
    sim = Simulation(scene, str(path))
    f = sim.fluid
    (paddle,) = f.moving
    t, series = [], {p.name: [] for p in sim.probes}
    series["paddle_x"], series["paddle_eta"] = [], []
    gap, excursion = np.inf, 0.0
    while sim.t < scene["run"]["t_end"]:
        sim.step()
        P = f.particles
        gap = min(gap, float(P.x[P.kind == FLUID].min()) - paddle.x)
        excursion = max(excursion, abs(paddle.x - paddle.x0))
        if f.steps % every == 0:
            t.append(sim.t)
            for p, v in zip(sim.probes, sim.sample()):
                series[p.name].append(v)
            series["paddle_x"].append(paddle.x)
            series["paddle_eta"].append(paddle.eta_m)
    t = np.array(t)
    return {k: (t, np.array(v)) for k, v in series.items()}, paddle, gap, excursion, f.dx


DX = 0.016
WAVE = LinearWave(H, T, D)
L = WAVE.L


def check_paddle(gap, dx):
    """No fluid particle ever reached the paddle's first row of particles, dx/2 behind the face."""
    assert gap > -0.5 * dx, f"fluid reached {-gap / dx:.2f} dx behind the paddle face"


def progressive_flume(folder):
    """2.75 L of flume, a damping zone over the last 1.5 L (with 1 L the sponge's reflection
    moved the heights at the gauges by ±2 %), gauges at 1 and 1.125 L; 8.5 T."""
    path = flume(folder, d=D, H=H, T=T, dx=DX, length=2.75 * L, t_end=8.5 * T,
                 gauges={"g1": L, "g1125": 1.125 * L}, end="sponge", sponge=1.5)
    return run_flume(path)


@pytest.fixture(scope="module", autouse=True)
def one_thread():
    """These flumes hold 1,000-1,500 particles: one numba thread runs them faster than two
    (and much faster when the cores are shared)."""
    import numba

    before = numba.get_num_threads()
    numba.set_num_threads(1)
    yield
    numba.set_num_threads(before)


@pytest.fixture(scope="module")
def progressive(tmp_path_factory):
    return progressive_flume(tmp_path_factory.mktemp("progressive"))


def test_progressive_wave_height_and_period_one_wavelength_from_the_paddle(progressive):
    """Zero-crossing H within 10 % of the target and T within 2 %, over 4.5-8.5 T (the
    wave train established at the gauges)."""
    series, _, gap, _, dx = progressive
    for name in ("g1", "g1125"):
        t, eta = series[name]
        s = analyse(t, eta, 4.5 * T, 8.5 * T)
        assert s.waves >= 3
        assert s.H == pytest.approx(H, rel=0.10), (name, s.H / H)
        assert s.T == pytest.approx(T, rel=0.02), (name, s.T / T)
    check_paddle(gap, dx)


def wall_flume(folder, absorption, periods):
    """One wavelength of flume closed by a vertical wall (a resonant length: with a plain
    paddle the re-reflected wave adds in phase); gauges at the antinode L/2 and the node 3L/4."""
    return run_flume(standing_flume(folder, dx=DX, t_end=periods * T, absorption=absorption))


RETURN = return_time(WAVE, L)


@pytest.fixture(scope="module")
def absorbing(tmp_path_factory):
    return wall_flume(tmp_path_factory.mktemp("absorbing"), True, RETURN / T + 10)


@pytest.fixture(scope="module")
def reflecting(tmp_path_factory):
    return wall_flume(tmp_path_factory.mktemp("reflecting"), False, RETURN / T + 6)


def window_heights(series, name, t_end):
    t, eta = series[name]
    return heights_in_windows(t, eta, RETURN, t_end, 2 * T)[1]


def test_absorption_keeps_the_standing_wave_steady_and_a_plain_paddle_lets_it_grow(absorbing, reflecting):
    """At the antinode, wave heights in 2T windows from the return of the reflected wave:
    with absorption they stay within 10 % of each other over 10 periods; without it they
    grow by more than half within 6 periods (the paddle re-reflects the wave in phase)."""
    on = window_heights(absorbing[0], "antinode", RETURN + 10 * T)
    off = window_heights(reflecting[0], "antinode", RETURN + 6 * T)
    assert on.size == 5 and off.size == 3
    assert on.max() / on.min() < 1.10, on / H
    assert off[-1] / on[0] > 1.5, off / H
    check_paddle(absorbing[2], absorbing[4])
    check_paddle(reflecting[2], reflecting[4])


def test_standing_wave_envelope_at_antinode_and_node(absorbing):
    """Over the last 6 periods: envelope (η max − η min) within 15 % of 2H at the antinode
    and under 0.35 H at the node (second order alone gives about 0.25 H for this wave)."""
    series, *_ = absorbing
    t_end = RETURN + 10 * T
    anti = analyse(*series["antinode"], t_end - 6 * T, t_end)
    node = analyse(*series["node"], t_end - 6 * T, t_end)
    assert anti.range == pytest.approx(2 * H, rel=0.15), anti.range / H
    assert node.range < 0.35 * H, node.range / H


def test_standing_wave_node_lies_where_theory_puts_it(tmp_path):
    """With the wall pressure extrapolated from the fluid (the default wall rule,
    fluid/boundary.py) the node nearest the wall, fitted to the first-harmonic amplitude of
    seven gauges 2 dx apart about 3L/4 over the last 6 periods, is within 0.75 dx (1 % of
    L) of L/4 from the wall, as in linear theory; the a_1 left there is under 0.1 H.
    With the paper's mean-density rule (eq. 11) it was -0.82 dx, toward the paddle, and
    -1.5 dx in the paper's flume at dx = 0.02 m (docs/validation/standing_wave.md)."""
    gauges = {f"n{k}": 0.75 * L + 2 * k * DX for k in range(-3, 4)}
    periods = RETURN / T + 10
    path = flume(tmp_path, d=D, H=H, T=T, dx=DX, length=L, t_end=periods * T, gauges=gauges, end="wall")
    series, _, gap, _, dx = run_flume(path)
    a1 = [harmonics(*series[name], T, 2, (periods - 6) * T)[1][0] for name in gauges]
    x_node, rest = node_position(list(gauges.values()), a1)
    assert abs(x_node - 0.75 * L) < 0.75 * dx, (x_node - 0.75 * L) / dx
    assert rest < 0.1 * H, rest / H
    check_paddle(gap, dx)


@pytest.mark.slow
def test_progressive_wave_two_wavelengths_from_the_paddle_at_finer_spacing(tmp_path):
    """The long version: dx = 0.01 m (d/dx = 20), gauges at 1, 1.5 and 2 L: H within 10 %, T within 2 %."""
    path = flume(tmp_path, d=D, H=H, T=T, dx=0.01, length=3.25 * L, t_end=11 * T,
                 gauges={"g1": L, "g15": 1.5 * L, "g2": 2 * L}, end="sponge")
    series, _, gap, _, dx = run_flume(path)
    for name in ("g1", "g15", "g2"):
        s = analyse(*series[name], 6 * T, 11 * T)
        assert s.H == pytest.approx(H, rel=0.10), (name, s.H / H)
        assert s.T == pytest.approx(T, rel=0.02), (name, s.T / T)
    check_paddle(gap, dx)


@pytest.mark.slow
def test_standing_wave_on_two_and_a_half_wavelengths(tmp_path):
    """The long version: 2.5 L of flume, absorbing paddle, 25 periods; antinodes within 15 %
    of 2H and nodes under 0.35 H over the last 6 periods."""
    length = 2.5 * L
    gauges = {"a1": length - 0.5 * L, "a2": length - 1.5 * L, "n1": length - 0.75 * L, "n2": length - 1.75 * L}
    path = flume(tmp_path, d=D, H=H, T=T, dx=DX, length=length, t_end=25 * T, gauges=gauges, end="wall")
    series, _, gap, _, dx = run_flume(path)
    for name in gauges:
        s = analyse(*series[name], 19 * T, 25 * T)
        if name.startswith("a"):
            assert s.range == pytest.approx(2 * H, rel=0.15), (name, s.range / H)
        else:
            assert s.range < 0.35 * H, (name, s.range / H)
    check_paddle(gap, dx)
