"""Every example runs at a coarse setting and prints what it promises."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


@pytest.mark.parametrize("script, expect", [
    ("cavity_pressure_volume.py", "rel. error"),
    ("furrow_plane_strain.py", "stop:"),
    ("cusp_exponents.py", "dominant regular 2.500"),
    ("crease_fold_length_law.py", "fold length law"),
    ("furrow_tip_stretch_law.py", "tip-stretch law: (kappa ell)^-1/2"),
])
def test_example_runs(script, expect, tmp_path):
    env = dict(os.environ, CREASE_EXAMPLE_COARSE="1", MPLBACKEND="agg")
    args = [sys.executable, str(EXAMPLES / script)]
    if script in ("furrow_plane_strain.py", "crease_fold_length_law.py", "furrow_tip_stretch_law.py"):
        args.append(str(tmp_path / "run"))
    proc = subprocess.run(args, capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert expect in proc.stdout


@pytest.mark.parametrize("name, scenario, points", [("study_furrow.toml", "furrow", 4),
                                                    ("parameter_map.toml", "cycle", 9),
                                                    ("furrow_map_axisym.toml", "furrow", 9),
                                                    ("adhesion_map.toml", "fold", 12),
                                                    ("surface_tension_map.toml", "furrow", 14),
                                                    ("wall_tension_threshold.toml", "furrow", 12),
                                                    ("furrow_map_pdms.toml", "furrow", 9)])
def test_study_files_are_valid_at_every_point(name, scenario, points):
    """The study files; tests/study run study_furrow.toml itself (a LocalCluster, a killed study, ...)."""
    from crease.study.config import Study

    study = Study.read(EXAMPLES / name)
    assert study.scenario == scenario and len(study.points()) == points
    cfgs = [study.point_config(p) for p in study.points()]
    if name == "parameter_map.toml":  # R/ell from 0.4 to 6, the gap fixed
        ratios = sorted(c.radius / c.gap for c in cfgs)
        assert ratios[0] == pytest.approx(0.4) and ratios[-1] == pytest.approx(6.0) and len(set(ratios)) >= 8
    if name == "surface_tension_map.toml":  # the furrow of crease cycle's default, only gamma differs
        from crease.scenarios.cycle.config import CycleConfig

        cycle = CycleConfig()
        for c in cfgs:
            assert all(getattr(c, k) == getattr(cycle, k) for k in (
                "geometry", "radius", "gap", "modulus", "wall_tension", "half_width", "center_height", "material",
                "refine_width", "max_step"))
            assert c.control == "tip" and c.surface_layer == 0 and c.order == 2
        default = [c for c in cfgs if (c.tip_size, c.surface_size) == (cycle.tip_size, cycle.surface_size)]
        assert sorted(c.surface_tension_nd for c in default) == pytest.approx([0, 0.002, 0.004, 0.008, 0.012, 0.016, 0.02])
    if name == "wall_tension_threshold.toml":  # the parameter map's cycle furrows, only Gamma differs
        from crease.scenarios.cycle.config import CycleConfig
        from crease.scenarios.cycle.job import DRAINED

        cycle = CycleConfig()
        for c in cfgs:  # the map's inclusion (a disc centred 1.5 R up, ell 2.4 mm, 1 kPa) on the cycle's furrow
            assert (c.geometry, c.gap, c.modulus, c.half_width, c.center_height) == (
                "plane", 2.4, 1000.0, 15.0, pytest.approx(1.5 * c.radius))
            assert all(getattr(c, k) == getattr(cycle, k) for k in (
                "material", "tip_size", "surface_size", "refine_width", "max_step", "surface_tension"))
            assert c.control == "tip" and c.final_volume == DRAINED and c.max_curvature == 1e4
        assert sorted({c.wall_tension for c in cfgs}) == [1.0, 2.0, 4.0]
        assert sorted({round(c.radius / c.gap, 6) for c in cfgs}) == [0.6, 0.8, 1.0, 1.25]
    if name == "furrow_map_pdms.toml":  # the parameter map's cycle furrows with gamma/(mu ell) = 0.008
        from crease.scenarios.cycle.config import CycleConfig

        cycle_map = Study.read(EXAMPLES / "parameter_map.toml")
        cycles = sorted(map(cycle_map.point_config, cycle_map.points()), key=lambda c: c.radius)
        for c, cycle in zip(sorted(cfgs, key=lambda c: c.radius), cycles, strict=True):
            assert all(getattr(c, k) == getattr(cycle, k) for k in (
                "geometry", "radius", "gap", "modulus", "wall_tension", "half_width", "center_height", "material",
                "tip_size", "surface_size", "refine_width", "max_step"))
            assert c.control == "tip" and c.surface_tension_nd == pytest.approx(0.008)
        assert CycleConfig().surface_tension == 0.0


COARSE_THRESHOLD_STUDY = """scenario = "furrow"
preset = "fig2-plane"
[parameters]
gap = 2.4
modulus = 1000.0
half-width = 15.0
tip-size = 0.01
surface-size = 0.05
control = "tip"
final-volume = 0.1
max-curvature = 1e4
wall-tension = [2.0]
[[points]]
radius = 1.44
center-height = 2.16
[[points]]
radius = 3.0
center-height = 4.5
"""


@pytest.mark.slow
def test_the_study_examples_read_a_saved_study(tmp_path):
    """examples/wall_tension_threshold.py and furrow_map_pdms.py on a 2-point study of coarse furrows over
    R: one row per point, each with its point's own stop reason and final state."""
    import json

    env = dict(os.environ, MPLBACKEND="agg")
    (tmp_path / "study.toml").write_text(COARSE_THRESHOLD_STUDY)
    crease = [sys.executable, "-m", "crease"]
    run = subprocess.run([*crease, "study", "study.toml", "--out", "study", "--workers", "1", "--no-progress"],
                         capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert run.returncode == 0, run.stderr
    proc = subprocess.run([sys.executable, str(EXAMPLES / "wall_tension_threshold.py"), "study", "fig.png"],
                          capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    rows = [line.split("|")[1:-1] for line in proc.stdout.splitlines() if line.startswith("| 2 |")]
    assert [float(r[2]) for r in rows] == [0.6, 1.25]  # R/ell, ordered
    for row, radius in zip(rows, ("1.44", "3.0")):
        point = next((tmp_path / "study" / "points").glob(f"*radius={radius},*"))
        summary = json.loads((point / "summary.json").read_text())
        assert row[9].strip() == f"`{summary['stop_reason']}`" and int(row[10]) == summary["steps"]
        if row[3].strip() != "crease":  # a crease is read at d_b, anything else at the run's end
            assert float(row[4]) == pytest.approx(summary["final"]["volume_fraction"], abs=5e-5)
            assert float(row[5]) == pytest.approx(summary["final"]["d_over_ell"], abs=5e-4)
    assert (tmp_path / "fig.png").stat().st_size > 0
    proc = subprocess.run([sys.executable, str(EXAMPLES / "furrow_map_pdms.py"), "study", "map.png"],
                          capture_output=True, text=True, timeout=300, env=env, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    rows = [line.split("|")[1:-1] for line in proc.stdout.splitlines() if line.startswith(("| 0.6 |", "| 1.25 |"))]
    assert [r[9].strip() for r in rows] == [f"`{json.loads((p / 'summary.json').read_text())['stop_reason']}`"
                                            for p in sorted((tmp_path / "study" / "points").iterdir(),
                                                            key=lambda p: "radius=3.0" in p.name)]
    assert (tmp_path / "map.png").stat().st_size > 0
