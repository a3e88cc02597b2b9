"""`sphdem sweep` on a LocalCluster of two workers: a 2 × 2 product over the still tank of
cases/hydrostatic_tank.toml (gravity 9.81 and 4.905 m/s², spacing 0.05 m and a bad -1 m)."""
import csv
from pathlib import Path

import pytest

from coupling.cli import main

CASE = str(Path(__file__).parents[2] / "cases" / "hydrostatic_tank.toml")
RHO0, DEPTH, Z_PROBE = 1000.0, 0.5, 0.05          # the case's water and its `bottom` probe


def test_sweep_runs_the_product_records_failures_and_skips_what_is_done(tmp_path, capsys):
    """Four members, one table of four rows: the two with dx = -1 failed with exit 2 and the
    scene's message, nothing run; the two others complete, each with its own gravity: the mean
    bottom pressure within 1.5 % of ρ g (H − z) (the still tank's probe tolerance). Run again:
    nothing runs, no output is rewritten."""
    folder = tmp_path / "sweep"
    args = ["sweep", CASE, "--vary", "run.gravity=9.81,4.905", "--vary", "fluid.dx=0.05,-1",
            "--set", "run.t_end=0.2", "-o", str(folder), "--workers", "2"]
    assert main(args) == 1                                  # a member failed
    assert "4 members, 2 run now, 2 complete" in capsys.readouterr().err    # the bad ones never ran
    rows = list(csv.DictReader(open(folder / "sweep.csv")))
    assert len(rows) == 4
    for row in rows:
        if row["fluid.dx"] == "-1":
            assert (row["status"], row["exit_code"]) == ("failed", "2")
            assert "[fluid] dx" in row["message"] and not (folder / f"{row['member']}.h5").exists()
        else:
            assert (row["status"], row["exit_code"]) == ("complete", "0")
            g = float(row["run.gravity"])
            assert float(row["pressures.bottom.mean_Pa"]) == pytest.approx(RHO0 * g * (DEPTH - Z_PROBE), rel=0.015)
    outputs = sorted(folder.glob("*.h5"))
    assert len(outputs) == 2
    before = {p: p.stat().st_mtime_ns for p in outputs}
    assert main(args) == 1
    assert "0 run now" in capsys.readouterr().err
    assert {p: p.stat().st_mtime_ns for p in outputs} == before
    assert len(list(csv.DictReader(open(folder / "sweep.csv")))) == 4


@pytest.mark.parametrize("vary, message", [("fluid.dx", "expected SECTION.KEY=V1,V2"),
                                           ("dx=0.1,0.2", "expected SECTION.KEY=V1,V2"),
                                           ("fluid.dx=0.1,", "expected SECTION.KEY=V1,V2")])
def test_a_malformed_vary_is_refused(tmp_path, capsys, vary, message):
    assert main(["sweep", CASE, "--vary", vary, "-o", str(tmp_path / "s")]) == 2
    assert message in capsys.readouterr().err
    assert not (tmp_path / "s").exists()
