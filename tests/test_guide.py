"""docs/guide.md's smallest example runs as written: its scene block saved as my_flume.toml,
its command block run line by line in a fresh folder with the installed `sphdem`."""
import json
import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

GUIDE = Path(__file__).parents[1] / "docs" / "guide.md"


def example():
    """The TOML and the shell commands of the section "The smallest example"."""
    text = GUIDE.read_text()
    section = text.split("## The smallest example", 1)[1].split("\n## ", 1)[0]
    (scene,) = re.findall(r"```toml\n(.*?)```", section, re.S)
    (commands,) = re.findall(r"```sh\n(.*?)```", section, re.S)
    return scene, [line for line in commands.splitlines() if line.strip()]


def test_the_guides_smallest_example_runs_as_written(tmp_path):
    """Every command exits 0; the run's wave at the gauge has the paddle's period within 2 %
    (the wave-flume tests' tolerance) and `plot` wrote its figures."""
    scene, commands = example()
    (tmp_path / "my_flume.toml").write_text(scene)
    env = {**os.environ, "PATH": f"{Path(sys.executable).parent}{os.pathsep}{os.environ['PATH']}"}
    for command in commands:
        proc = subprocess.run(["bash", "-c", command], cwd=tmp_path, env=env, capture_output=True, text=True)
        assert proc.returncode == 0, (command, proc.stderr[-2000:])
    proc = subprocess.run(["sphdem", "summary", "my_flume.h5", "--json"], cwd=tmp_path, env=env,
                          capture_output=True, text=True, check=True)
    gauge = json.loads(proc.stdout)["gauges"]["toe_gauge"]
    period = tomllib.loads(scene)["wavemaker"]["T"]
    assert gauge["waves"] >= 2 and abs(gauge["T_s"] / period - 1) < 0.02, gauge
    assert len(list((tmp_path / "figures").glob("my_flume_p_t*.png"))) == 6
