"""`sphdem bench`: an unknown target and a missing benchmarks folder exit 2 with a message."""
import pytest

from coupling import cli


def test_bench_refuses_unknown_target_and_missing_folder(tmp_path, monkeypatch, capsys):
    with pytest.raises(SystemExit) as stop:
        cli.main(["bench", "nonesuch"])
    assert stop.value.code == 2
    assert "invalid choice: 'nonesuch'" in capsys.readouterr().err
    assert (cli.BENCHMARKS / cli.BENCH_TARGETS["accuracy"]).is_file()   # the source tree has it
    monkeypatch.setattr(cli, "BENCHMARKS", tmp_path / "benchmarks")   # as in a non-editable install
    assert cli.main(["bench", "accuracy", "--quick"]) == 2
    assert "not there" in capsys.readouterr().err
