"""cases/breakwater.toml at coarse spacing for one wave period: it runs without going
unstable, the force balance holds, the armour stays on the slope in the still water
before the waves arrive, and all ten pressure probes and the gauges are written."""
import math

import h5py
import numpy as np
import pytest

from coupling.cli import main

CASE = "cases/breakwater.toml"
SLOPE = math.atan2(0.4, 0.7)


def test_breakwater_runs_coarse(tmp_path):
    out = tmp_path / "breakwater.h5"
    assert main(["run", CASE, "-o", str(out), "-q", "--set", "fluid.dx=0.02", "--set", "run.t_end=1.2",
                 "--set", "output.dt=0.6"]) == 0
    with h5py.File(out) as f:
        assert f.attrs["status"] == "complete"
        for n in [f"p{k}" for k in range(1, 11)] + ["eta6.0", "eta7.5", "eta8.3"]:
            t = f["probes"][n]["t"][:]
            assert len(t) > 500 and t[-1] >= 1.2 - 1e-9
        still = f["probes/p1/t"][:] > 0.5           # the waves reach the toe after about 5 s
        p1 = f["probes/p1"]
        assert np.mean(p1["value"][:][still]) == pytest.approx(1000 * 9.81 * -p1.attrs["z"], rel=0.10)
        assert np.all(f["probes/p9/value"][:][still] == 0.0)       # the crown wall is dry at rest
        # every armour block stays on the slope: its centre half a bar length off it, moved less
        # than 1 cm and turned less than 10 degrees while the row settles against itself (measured:
        # 3 mm and 4.5 degrees at most)
        n = np.array([-math.sin(SLOPE), math.cos(SLOPE)])
        for name in f["bodies"]:
            b = f["bodies"][name]
            x, z, theta = b["x"][:], b["z"][:], b["theta"][:]
            off_slope = (x - 8.0) * n[0] + (z + 0.4) * n[1]
            assert np.all(np.abs(off_slope - 0.03) < 0.002), name
            assert np.hypot(x - x[0], z - z[0]).max() < 0.01, name
            assert np.degrees(np.abs(theta - theta[0])).max() < 10.0, name
