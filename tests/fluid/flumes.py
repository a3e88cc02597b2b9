"""The coarse test flume shared by the wave-flume tests: the test wave keeps the paper's
kd = 1.11 (docs/references.md §1) in d = 0.2 m: T = 0.949 s, L = 1.131 m, H = 0.04 m (H/d =
0.2, a little steeper than the paper's 0.16), at dx = 0.016 m (d/dx = 12.5, H/dx = 2.5),
with the [fluid] defaults. Every run checks, after every step, that no fluid particle
reaches the paddle's first row of particles (dx/2 behind its face)."""
import numpy as np

from coupling.flume import D, H, T, return_time, standing_flume
from coupling.runner import Simulation
from coupling.scene import load_scene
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


def wall_flume(folder, absorption, periods):
    """One wavelength of flume closed by a vertical wall (a resonant length: with a plain
    paddle the re-reflected wave adds in phase); gauges at the antinode L/2 and the node 3L/4."""
    return run_flume(standing_flume(folder, dx=DX, t_end=periods * T, absorption=absorption))


RETURN = return_time(WAVE, L)
