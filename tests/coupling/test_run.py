"""`sphdem run`: the HDF5 contract (docs/output.md) and a fluid-only scene that never imports
pybullet (exit 3 on an unstable run: tests/test_stability.py)."""
import subprocess
import sys

import h5py
import numpy as np
import pytest

from coupling import checkpoint
from coupling.cli import main
from coupling.scene import load_scene, validate


def test_output_follows_the_contract(tmp_path, tiny_tank):
    out = tmp_path / "tank.h5"
    assert main(["run", str(tiny_tank), "-o", str(out), "-q", "--set", "run.t_end=0.06"]) == 0
    with h5py.File(out) as f:
        assert f.attrs["status"] == "complete" and f.attrs["version"]
        assert f.attrs["code"] == checkpoint.CODE            # the sources that wrote it
        scene = f.attrs["scene"]
        import tomllib
        assert validate(tomllib.loads(scene))["run"]["t_end"] == 0.06    # the resolved scene loads back
        frames = sorted(f["frames"])
        assert len(frames) >= 3 and frames[0] == "000000"
        last = f["frames"][frames[-1]]
        assert last.attrs["t"] >= 0.06 - 1e-12
        for name in ("x", "z", "u", "w", "rho", "p", "kind"):
            assert last[name].shape == last["x"].shape
        for name in ("bottom", "surface"):
            g = f["probes"][name]
            assert g["t"].dtype == np.float64 and g["value"].dtype == np.float64
            assert g["t"].shape == g["value"].shape and g["t"].shape[0] > 10
            assert {"kind", "x", "z"} <= set(g.attrs)
        # the still tank's probes read hydrostatics: 0.2 m deep, probe at z = 0.05 m (coarse: 10 %)
        assert np.mean(f["probes/bottom/value"][-10:]) == __import__("pytest").approx(1000 * 9.81 * 0.15, rel=0.1)
        assert np.mean(f["probes/surface/value"][-10:]) == __import__("pytest").approx(0.2, abs=0.02)
        steps = f["run/step"][:]
        assert np.all(np.diff(steps) == 1) and np.allclose(np.cumsum(f["run/dt"][:]), f["run/t"][:])
    assert out.with_suffix(".xdmf").read_text().count("<Grid Name=\"frame") == len(frames)


def test_fluid_only_scene_runs_without_pybullet(tmp_path, tiny_tank):
    code = ("import sys; sys.modules['pybullet'] = None\n"      # any import of pybullet now fails
            "from coupling.cli import main\n"
            f"rc = main(['run', {str(tiny_tank)!r}, '-o', {str(tmp_path / 'x.h5')!r}, '-q'])\n"
            "assert 'pybullet' not in [m for m, v in sys.modules.items() if v is not None]\n"
            "sys.exit(rc)\n")
    assert subprocess.run([sys.executable, "-c", code], cwd=tmp_path).returncode == 0


def test_set_overrides_scene_keys(tiny_tank):
    scene = load_scene(tiny_tank, ["fluid.dx=0.05", "run.t_end=2"])
    assert scene["fluid"]["dx"] == 0.05 and scene["run"]["t_end"] == 2.0


def test_bad_command_line_is_refused_before_any_work(tmp_path, tiny_tank, capsys):
    """--threads that is not 1..cores, and -o into a folder that does not exist or onto a
    folder: exit 2 with a message naming the option, no traceback, no output file."""
    out = tmp_path / "x.h5"
    for bad in ("-1", "0", "two", str(10_000)):
        with pytest.raises(SystemExit) as stop:
            main(["run", str(tiny_tank), "-o", str(out), "-q", "--threads", bad])
        assert stop.value.code == 2
        assert "--threads" in capsys.readouterr().err
    assert main(["run", str(tiny_tank), "-o", str(tmp_path / "missing" / "x.h5"), "-q"]) == 2
    assert f"the folder {tmp_path / 'missing'} does not exist" in capsys.readouterr().err
    assert main(["run", str(tiny_tank), "-o", str(tmp_path), "-q"]) == 2
    assert "is a folder" in capsys.readouterr().err
    assert not out.exists() and not (tmp_path / "missing").exists()
