"""``crease theory exponents`` and ``crease theory similarity``."""

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from crease.theory.cli import app

runner = CliRunner()


def _run(*args):
    return runner.invoke(app, [str(a) for a in args])


@pytest.mark.parametrize("stretch", [0.8, 1.5])
def test_exponents_writes_summary_and_figure(tmp_path, stretch):
    out = tmp_path / "run"
    result = _run("exponents", "--stretch", stretch, "--out", out)
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    np.testing.assert_allclose(summary["exponents"], np.arange(1, 9) / 2, atol=1e-8)
    assert summary["dominant_regular"] == pytest.approx(2.5, abs=1e-8)
    assert summary["i1_identity_max_residual"] < 1e-10
    assert summary["trivial_exponents"] == [2.0]
    assert summary["signorini_exponents"] == pytest.approx([2.5], abs=1e-8)
    assert (out / summary["figures"][0]).stat().st_size > 1000
    assert sorted(p.name for p in out.iterdir()) == ["figures", "summary.json"]  # no temp files left


def test_exponents_respects_alpha_max_and_convention(tmp_path):
    result = _run("exponents", "--stretch", 0.7, "--alpha-max", 1.6, "--convention", "map",
                  "--out", tmp_path)
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "summary.json").read_text())
    np.testing.assert_allclose(summary["exponents"], [0.5, 1.0, 1.5], atol=1e-8)
    assert summary["stretch_paper"] == pytest.approx(1 / 0.7)
    assert summary["dominant_regular"] == pytest.approx(2.5, abs=1e-8)


@pytest.mark.parametrize(
    "args, option",
    [
        (["exponents", "--stretch", "0", "--out", "x"], "--stretch"),
        (["exponents", "--stretch", "-1.5", "--out", "x"], "--stretch"),
        (["exponents", "--stretch", "1.2", "--alpha-max", "0", "--out", "x"], "--alpha-max"),
        (["exponents", "--stretch", "1.2", "--convention", "other", "--out", "x"], "--convention"),
        (["similarity", "--a", "0", "--out", "x"], "--a"),
        (["similarity", "--a", "-2", "--out", "x"], "--a"),
    ],
)
def test_bad_options_give_one_line_errors(tmp_path, args, option):
    args = [str(tmp_path / a) if a == "x" else a for a in args]
    result = runner.invoke(app, args)
    assert result.exit_code == 2
    lines = [ln for ln in result.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and option in lines[0] and "must be" in lines[0], result.stderr
    assert not (tmp_path / "x").exists()


def test_biot_stretch_is_refused(tmp_path):
    from crease.theory.exponents import biot_stretch

    result = _run("exponents", "--stretch", repr(biot_stretch()), "--out", tmp_path)
    assert result.exit_code == 2 and "Biot" in result.stderr


def test_similarity_draws_phi_and_curves(tmp_path):
    result = _run("similarity", "--a", 1.3, "--eps", 0.2, "--eps", 0.7, "--out", tmp_path)
    assert result.exit_code == 0, result.output
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["a"] == 1.3
    assert summary["kappa"] == pytest.approx([0.2**-2, 0.7**-2])
    assert summary["max_relative_residual"] < 1e-14
    assert (tmp_path / "figures" / "similarity.png").stat().st_size > 1000


def test_registered_in_the_main_command():
    try:
        from crease.cli import app as main_app
    except Exception as exc:  # another part of the package under construction
        pytest.skip(f"crease.cli not importable: {exc}")
    result = runner.invoke(main_app, ["theory", "--help"])
    assert result.exit_code == 0
    assert "exponents" in result.output and "similarity" in result.output


def test_figures_are_lettered_labelled_and_files_get_the_umask(tmp_path):
    import importlib.util
    import os
    from pathlib import Path

    from crease.theory.cli import build_determinant_figure, build_similarity_figure

    spec = importlib.util.spec_from_file_location("_figure_checks", Path(__file__).parent / "plots" / "figure_checks.py")
    checks = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(checks)
    checks.check_layout(build_determinant_figure(1.5, 2.0))
    fig = build_similarity_figure(1.3, [0.2, 0.7])
    checks.check_layout(fig)
    assert "epsilon = 0.7" in " ".join(checks.legend_texts(fig))
    mask = os.umask(0)
    os.umask(mask)
    result = _run("similarity", "--a", 1.3, "--out", tmp_path)
    assert result.exit_code == 0, result.output
    for name in ("summary.json", "figures/similarity.png"):
        assert (tmp_path / name).stat().st_mode & 0o777 == 0o666 & ~mask, name
