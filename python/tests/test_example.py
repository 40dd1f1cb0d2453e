"""The example script runs (on the small config) and draws its figure."""

import subprocess
import sys

from conftest import ROOT


def test_the_example_writes_its_figure(config, tmp_path):
    script = ROOT / "examples" / "python" / "explore_and_plot.py"
    result = subprocess.run(
        [sys.executable, str(script), "--config", str(config), "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr
    png = tmp_path / "fronts.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 20_000
    assert "72 trials" in result.stdout
