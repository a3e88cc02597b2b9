"""DEM-only scenes through `sphdem run`: the /bodies series, the DEM totals in /run, exit 2
on bad blocks, and no fluid solver built or compiled."""
import subprocess
import sys
import textwrap

import h5py
import numpy as np
import pytest

from coupling.cli import main

G = 9.81                                  # the scenes' gravity, m/s²

BLOCKS = """
[run]
t_end = {t_end}

[solids]
friction = 0.6
restitution = 0.5
overlap = 0.01
impact_speed = 0.35   # the cross drops 5 mm: 0.31 m/s

[[wall]]
kind = "tank"
x0 = 0.0
x1 = 0.3
z0 = 0.0
z1 = 0.3

[[body]]
name = "box"
shape = "box"
density = 2400.0
width = 0.04
height = 0.02
spacing = 0.005
x = 0.08
z = {box_z}

[[body]]
name = "cross"
shape = "cross"
density = 2400.0
length = 0.05
width = 0.0167
spacing = 0.00557
sphere_radius = 0.00835
x = 0.2
z = 0.03
theta = 0.2

[output]
dt = 0.1
body_dt = 0.002
"""


def write(tmp_path, t_end=0.4, box_z=0.0101, edit=None):
    text = textwrap.dedent(BLOCKS.format(t_end=t_end, box_z=box_z))
    if edit:
        assert edit[0] in text
        text = text.replace(edit[0], edit[1], 1)
    path = tmp_path / "blocks.toml"
    path.write_text(text)
    return path


def test_dem_scene_writes_bodies_and_the_floor_carries_the_weight(tmp_path):
    out = tmp_path / "blocks.h5"
    assert main(["run", str(write(tmp_path)), "-o", str(out), "-q"]) == 0
    with h5py.File(out) as f:
        assert f.attrs["status"] == "complete"
        for name in ("box", "cross"):
            g = f["bodies"][name]
            fields = ("t", "x", "z", "theta", "u", "w", "omega", "fx", "fz", "torque")
            assert {len(g[k]) for k in fields} == {len(g["t"])} and len(g["t"]) > 100
        box = f["bodies/box"]
        mass = 2400.0 * 0.04 * 0.02                        # kg per metre of width
        late = box["t"][:] > 0.3
        # at rest on the floor: the contact force carries the weight (1 %), centre at half height
        assert np.mean(box["fz"][late]) == pytest.approx(mass * 9.81, rel=0.01)
        assert np.abs(box["fx"][late]).max() < 1e-3 * mass * 9.81
        assert box["z"][-1] == pytest.approx(0.01, abs=0.01 * 0.0025)  # within 1 % of a sphere radius
        ke, overlap = f["run/kinetic_energy"][:], f["run/max_overlap"][:]
        assert len(ke) == len(f["run/dem_t"]) == len(overlap)
        assert overlap.max() < 0.011                      # the allowed 1 % of a radius (plus round-off)
        assert "000000" in f["frames"] and (f["frames/000000/kind"][:] == 3).all()


@pytest.mark.parametrize("edit,expect", [
    (("density = 2400.0", "density = 0.0"), "[[body]] #1 ('box') density: must be > 0, got 0.0"),
    (('shape = "box"', 'shape = "boxx"'), "[[body]] #1 ('box') shape: must be one of cross, box, disk, custom; got 'boxx'"),
    (("x = 0.2", "x = 0.1"), "block 'cross' overlaps block 'box' at the start"),
    (("z = 0.03", "z = 0.01"), "block 'cross' overlaps wall"),
    (("[solids]", "[solid]"), "unknown section [solid] (did you mean 'solids'?)"),
    (('shape = "box"\ndensity = 2400.0\nwidth = 0.04\nheight = 0.02\nspacing = 0.005',
      'shape = "custom"\ndensity = 2400.0\ncentres = [[-0.01, 0.0], [0.01, 0.0]]\nradii = [0.005]\n'
      'outline = [[-0.02, -0.01], [0.02, -0.01], [0.02, 0.01], [-0.02, 0.01]]'),
     "2 sphere centres but 1 radii: give one radius per centre"),
])
def test_bad_blocks_exit_2_with_message_and_no_file(tmp_path, capsys, edit, expect):
    out = tmp_path / "bad.h5"
    assert main(["run", str(write(tmp_path, edit=edit)), "-o", str(out), "-q"]) == 2
    assert expect in capsys.readouterr().err
    assert not out.exists()


def test_dem_only_scene_builds_no_fluid(tmp_path):
    """A DEM-only scene loads no fluid solver and no numba: of fluid/ only the exception
    type, the walls' geometry (numpy), which the blocks' placement is checked against, and
    the rule that ends a run without a sliver of a step."""
    code = textwrap.dedent(f"""
        import sys
        from coupling.cli import main
        rc = main(['run', {str(write(tmp_path, t_end=0.01))!r}, '-o', {str(tmp_path / 'x.h5')!r}, '-q'])
        loaded = [m for m in sys.modules
                  if m.startswith('fluid.') and m not in ('fluid.errors', 'fluid.geometry', 'fluid.stepping') or m == 'numba']
        assert not loaded, loaded
        sys.exit(rc)
        """)
    assert subprocess.run([sys.executable, "-c", code], cwd=tmp_path).returncode == 0


def test_fluid_keys_set_on_a_dem_only_scene_are_refused(tmp_path, capsys):
    """--set fluid.dx=... on a scene with blocks and no water makes a [fluid] with no water:
    exit 2 naming [[fluid.block]], no traceback (was an IndexError in the coupling)."""
    out = tmp_path / "x.h5"
    assert main(["run", str(write(tmp_path, t_end=0.01)), "-o", str(out), "-q", "--set", "fluid.dx=0.04"]) == 2
    assert "[fluid] needs at least one [[fluid.block]]" in capsys.readouterr().err
    assert not out.exists()


def test_the_dem_pile_case_starts_in_free_fall(tmp_path):
    """cases/dem_pile.toml for its first 0.05 s: its top four rows of blocks (60 of the 120)
    touch nothing yet and fall as Newton says, ½ g t², to within the DEM integrator's first
    order (semi-implicit Euler falls ½ g t (t + dt): at most g t dt further)."""
    out = tmp_path / "pile.h5"
    assert main(["run", "cases/dem_pile.toml", "-o", str(out), "-q", "--set", "run.t_end=0.05"]) == 0
    with h5py.File(out) as f:
        dt, t = float(f["run/dt"][0]), float(f["run/t"][-1])
        for k in range(60, 120):
            z = f[f"bodies/cross{k:03d}/z"][:]
            fall = z[0] - z[-1]
            assert 0.5 * G * t * t <= fall <= 0.5 * G * t * t + G * t * dt, (k, fall / (0.5 * G * t * t) - 1)
