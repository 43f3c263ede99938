"""``heavylift sweep`` and ``heavylift report mass-distribution`` on the command line."""

from __future__ import annotations

import json

import pyarrow.parquet as pq

from tests.sweeps.cli import main
from tests.sweeps.conftest import SMALL


def test_sweep_prints_points_feasible_and_the_front_as_json(tmp_path, capsys):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps(SMALL))
    output = tmp_path / "points.parquet"
    assert main(["sweep", str(spec), "--json", "--workers", "1", "--output", str(output)]) == 0
    captured = capsys.readouterr()
    summary = json.loads(captured.out)
    assert set(summary) == {"points", "feasible", "pareto"} and summary["points"] == 6048
    assert 0 < len(summary["pareto"]) <= summary["feasible"] < 6048
    point = summary["pareto"][0]
    assert {"topology", "setup", "battery", "battery_count", "payload_kg", "tilt_deg", "twr",
            "payload_capacity_kg", "endurance_min", "hover_power_w"} <= set(point)
    assert "100.0 %" in captured.err
    assert pq.read_table(output).num_rows == 6048


def test_sweep_text_summary_and_bad_input(tmp_path, capsys):
    spec = tmp_path / "spec.json"
    spec.write_text(json.dumps({**SMALL, "payload_kg": [0, 5]}))
    assert main(["sweep", str(spec), "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "576 points" in out and "Pareto front over payload_capacity_kg (max)" in out
    spec.write_text(json.dumps({**SMALL, "setup": ["Setup 99"]}))
    assert main(["sweep", str(spec)]) == 2
    assert "setup[0]: unknown setup 'Setup 99'" in capsys.readouterr().err
    assert main(["sweep", "--resume", "3"]) == 2
    assert "resume: a stored sweep needs --database-url" in capsys.readouterr().err


def test_report_mass_distribution(tmp_path, capsys):
    assert main(["report", "mass-distribution"]) == 0
    assert "Setup 2, X4 (TWR 2)" in capsys.readouterr().out
    figure = tmp_path / "figures.svg"
    assert main(["report", "mass-distribution", "--output", str(figure)]) == 0
    assert figure.read_bytes().lstrip().startswith(b"<?xml")
    assert main(["report", "mass-distribution", "--output", str(tmp_path / "figures.gif")]) == 2
