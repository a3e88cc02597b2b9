"""The breakwater. cases/breakwater_quick.toml (the seed paper's breakwater in a short flume)
at coarse spacing until the first waves have struck the crown wall: still water before they
arrive, a wave of the design height at the toe, water on the crown wall, and armour that stays
on the slope. cases/breakwater.toml (the paper's flume) for a few steps."""
import math
from pathlib import Path

import h5py
import numpy as np
import pytest

from coupling.cli import main
from coupling.scene import design_wave, load_scene
from fluid.wavemaker import LinearWave

QUICK = str(Path(__file__).resolve().parents[2] / "cases" / "breakwater_quick.toml")
DX, T_END = 0.04, 5.2            # at dx = 0.04 m the first wave reaches the crown wall at 4.7-4.8 s
SCENE = load_scene(QUICK)
(H, T), D, PADDLE = design_wave(SCENE["wavemaker"]), SCENE["wavemaker"]["depth"], SCENE["wavemaker"]["x0"]
RHO, G = SCENE["fluid"]["rho0"], SCENE["run"]["gravity"]
SLOPE = math.atan2(0.4, 0.7)


@pytest.fixture(scope="module")
def quick(tmp_path_factory):
    out = tmp_path_factory.mktemp("breakwater") / "quick.h5"
    assert main(["run", QUICK, "-o", str(out), "-q", "--set", f"fluid.dx={DX}", "--set", f"run.t_end={T_END}",
                 "--set", "output.dt=1.0"]) == 0
    with h5py.File(out) as f:
        assert f.attrs["status"] == "complete"
        probes = {n: (f["probes"][n]["t"][:], f["probes"][n]["value"][:], dict(f["probes"][n].attrs))
                  for n in f["probes"]}
        bodies = {n: {k: f["bodies"][n][k][:] for k in ("t", "x", "z", "theta")} for n in f["bodies"]}
    return probes, bodies


def first_arrival(x):
    """The earliest time anything the paddle does can reach x: no disturbance travels faster
    than the shallow-water speed sqrt(g d)."""
    return (x - PADDLE) / math.sqrt(G * D)


def test_still_water_before_the_waves_arrive(quick):
    """Until the fastest disturbance from the paddle can arrive, the probe on the armour at the
    toe (p1, 0.3 m deep) reads the hydrostatic rho g |z| within 10 % and the crown wall's
    face (p8) is dry."""
    probes, _ = quick
    t, p, attrs = probes["p1"]
    still = (t > 0.5) & (t < first_arrival(attrs["x"]))
    assert np.mean(p[still]) == pytest.approx(RHO * G * -attrs["z"], rel=0.10)
    t8, p8, a8 = probes["p8"]
    assert np.all(p8[t8 < first_arrival(a8["x"])] == 0.0)


def test_the_first_waves_reach_the_armour_and_the_crown_wall(quick):
    """Over the last wave period the pressure at p1 swings by at least half of what the
    design wave's linear theory gives at its depth over the flat bed in front of the toe,
    rho g H cosh k(d + z) / cosh kd (shoaling on the slope raises it), and the water runs up
    to the crown wall: its face is wet at p8."""
    probes, _ = quick
    t, p, attrs = probes["p1"]
    k = LinearWave(H, T, D).k
    swing = RHO * G * H * math.cosh(k * (D + attrs["z"])) / math.cosh(k * D)
    last = t > T_END - T
    assert np.ptp(p[last]) > 0.5 * swing, (np.ptp(p[last]), swing)
    t8, p8, a8 = probes["p8"]
    assert np.max(p8[t8 > first_arrival(a8["x"])]) > 0.0


def test_the_armour_stays_on_the_slope(quick):
    """The blocks are of the Hudson size for this wave (docs/references.md §2): each block's
    centre stays half a bar length off the slope within 2 mm, moves less than 1 cm and
    turns less than 10 degrees while the row settles and the first waves break on it."""
    _, bodies = quick
    n = np.array([-math.sin(SLOPE), math.cos(SLOPE)])
    assert len(bodies) == 11
    for name, b in bodies.items():
        off_slope = (b["x"] - 8.0) * n[0] + (b["z"] + 0.4) * n[1]
        assert np.all(np.abs(off_slope - 0.03) < 0.002), name
        assert np.hypot(b["x"] - b["x"][0], b["z"] - b["z"][0]).max() < 0.01, name
        assert np.degrees(np.abs(b["theta"] - b["theta"][0])).max() < 10.0, name


def test_the_papers_flume_runs(tmp_path):
    """cases/breakwater.toml, the paper's flume, at twice its spacing for 40 steps: every
    probe and block is written."""
    out = tmp_path / "breakwater.h5"
    assert main(["run", "cases/breakwater.toml", "-o", str(out), "-q", "--set", "fluid.dx=0.02",
                 "--set", "run.t_end=0.016"]) == 0
    with h5py.File(out) as f:
        assert f.attrs["status"] == "complete"
        assert sorted(f["probes"]) == sorted([f"p{k}" for k in range(1, 11)] + ["eta6.0", "eta7.5", "eta8.3", "crown"])
        assert len(f["bodies"]) == 11
        assert all(len(f["probes"][n]["t"]) > 5 for n in f["probes"])
