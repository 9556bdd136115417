"""Bad input to ``crease analyze``, ``crease synth`` and ``crease theory``: a table of cases, as a new
user would try them (non-finite numbers, zero, negative and huge values, bad paths).

Each case must end in exactly one line on stderr, ``error: ...`` naming the option (and, for a number,
its allowed range), a non-zero exit, no traceback, and no ``summary.json`` or output folder written.
The commands run in-process (typer's CliRunner); one case runs as a subprocess to check the exit status
and stderr of the real program.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest
from typer.testing import CliRunner

from crease.cli import app
from crease.experiment.images import write_image

runner = CliRunner()

# (command, arguments, text the one line must contain); OUT is replaced by the output folder, IMG by a
# readable image, FILE by a regular file (a folder cannot be made under it).
ANALYZE_SG = ["analyze", "shadowgraph", "IMG", "--scale", "10", "--out", "OUT"]
ANALYZE_P = ["analyze", "particles", "IMG", "--scale", "10", "--out", "OUT"]
SYNTH_SG = ["synth", "shadowgraph", "--out", "OUT", "--frames", "2", "--size", "64"]
SYNTH_P = ["synth", "particles", "--out", "OUT", "--size", "64", "--ramp", "1", "--steps", "1"]
EXPONENTS = ["theory", "exponents", "--stretch", "1.5", "--out", "OUT"]
SIMILARITY = ["theory", "similarity", "--a", "1.2", "--out", "OUT"]

CASES = [
    # crease analyze particles
    (ANALYZE_P + ["--minmass", "nan"], "--minmass must be a finite number in [0, 1e+15] (got nan)"),
    (ANALYZE_P + ["--axis", "inf"], "--axis must be a finite number in [0, 1e+06] px (got inf)"),
    (ANALYZE_P + ["--axis", "-inf"], "--axis must be"),
    (ANALYZE_P + ["--separation", "-3"], "--separation must be in (0, 1000] px (got -3.0)"),
    (ANALYZE_P + ["--separation", "0"], "--separation must be"),
    (ANALYZE_P + ["--search-range", "1e300"], "--search-range must be"),
    (ANALYZE_P + ["--diameter", "4"], "--diameter must be an odd number of pixels in [3, 101] (got 4)"),
    (ANALYZE_P + ["--diameter", "0"], "--diameter must be"),
    (ANALYZE_P + ["--memory", "-1"], "--memory must be"),
    (ANALYZE_P + ["--reference-frame", "-1"], "--reference-frame must be"),
    (ANALYZE_P + ["--ell", "0"], "--ell must be in (0, 1e+06] mm (got 0.0)"),
    (ANALYZE_P[:4] + ["nan", "--out", "OUT"], "--scale must be"),
    # crease analyze shadowgraph
    (ANALYZE_SG[:4] + ["inf", "--out", "OUT"], "--scale must be a finite number in (0, 1e+06] um/px (got inf)"),
    (ANALYZE_SG[:4] + ["-10", "--out", "OUT"], "--scale must be"),
    (ANALYZE_SG + ["--smooth", "nan"], "--smooth must be a finite number in [0, 20] px (got nan)"),
    (ANALYZE_SG + ["--smooth", "1e300"], "--smooth must be"),
    (ANALYZE_SG + ["--blur", "-1"], "--blur must be"),
    (ANALYZE_SG + ["--window", "0"], "--window must be"),
    (ANALYZE_SG + ["--workers", "0"], "--workers must be an integer in [1, 64] (got 0)"),
    (ANALYZE_SG + ["--ell", "-inf"], "--ell must be"),
    (["analyze", "shadowgraph", "MISSING", "--scale", "10", "--out", "OUT"], "no such file or folder"),
    (ANALYZE_SG[:-1] + ["FILE/run"], "--out: 'FILE' is a file, not a folder"),
    (ANALYZE_SG[:-1] + ["NOPARENT"], "--out: the parent folder"),
    # crease synth shadowgraph
    (SYNTH_SG + ["--snr", "nan"], "--snr must be a finite number in (0, 1e+06] (got nan)"),
    (SYNTH_SG + ["--snr", "0"], "--snr must be"),
    (SYNTH_SG + ["--snr", "inf"], "--snr must be"),
    (SYNTH_SG + ["--blur", "-1.5"], "--blur must be in [0, 20] px (got -1.5)"),
    (SYNTH_SG + ["--blur", "nan"], "--blur must be"),
    (SYNTH_SG[:-1] + ["0"], "--size must be an integer in [32, 8192] px (got 0)"),
    (SYNTH_SG[:-1] + ["100000000000"], "--size must be"),
    (SYNTH_SG[:-3] + ["0", "--size", "64"], "--frames must be an integer in [1, 10000] (got 0)"),
    (SYNTH_SG[:-3] + ["nan", "--size", "64"], "--frames"),
    (SYNTH_SG + ["--scale", "0"], "--scale must be"),
    (SYNTH_SG + ["--ell", "inf"], "--ell must be"),
    (SYNTH_SG + ["--k", "-0.05"], "--k must be"),
    (SYNTH_SG + ["--d-min", "0.7"], "--d-min, --d-max, --d-c: need"),
    (SYNTH_SG + ["--seed", "-1"], "--seed must be an integer in [0, 9223372036854775807] (got -1)"),
    (SYNTH_SG[:3] + ["FILE/x"] + SYNTH_SG[4:], "--out: 'FILE' is a file, not a folder"),
    (SYNTH_SG[:3] + ["NOPARENT"] + SYNTH_SG[4:], "--out: the parent folder"),
    (SYNTH_SG[:3] + ["/proc/crease-test"] + SYNTH_SG[4:], "--out: cannot write to '/proc'"),
    # crease synth particles
    (SYNTH_P + ["--spacing", "0"], "--spacing must be in [2, 1000] px (got 0.0)"),
    (SYNTH_P + ["--spacing", "nan"], "--spacing must be"),
    (SYNTH_P[:5] + ["0"] + SYNTH_P[6:], "--size must be"),
    (SYNTH_P + ["--L-min", "0"], "--L-min must be"),
    (SYNTH_P + ["--L-max", "1e300"], "--L-max must be"),
    (SYNTH_P + ["--L-min", "30", "--L-max", "20"], "--L-min, --L-max: need"),
    (SYNTH_P + ["--snr", "-20"], "--snr must be"),
    (SYNTH_P[:3] + ["NOPARENT"] + SYNTH_P[4:], "--out: the parent folder"),
    # crease theory
    (EXPONENTS[:3] + ["1e-300"] + EXPONENTS[4:], "--stretch must be in [0.2, 5] (got 1e-300)"),
    (EXPONENTS[:3] + ["1e300"] + EXPONENTS[4:], "--stretch must be in [0.2, 5] (got 1e+300)"),
    (EXPONENTS[:3] + ["nan"] + EXPONENTS[4:], "--stretch must be"),
    (EXPONENTS[:3] + ["0"] + EXPONENTS[4:], "--stretch must be"),
    (EXPONENTS + ["--alpha-max", "1e300"], "--alpha-max must be in (0, 20] (got 1e+300)"),
    (EXPONENTS + ["--alpha-max", "-1"], "--alpha-max must be"),
    (EXPONENTS[:-1] + ["NOPARENT"], "--out: the parent folder"),
    (EXPONENTS[:-1] + ["FILE/x"], "--out: 'FILE' is a file"),
    (EXPONENTS[:-1] + ["/proc/crease-test"], "--out: cannot write to '/proc'"),
    (SIMILARITY[:3] + ["nan"] + SIMILARITY[4:], "--a must be"),
    (SIMILARITY[:3] + ["-2"] + SIMILARITY[4:], "--a must be"),
    (SIMILARITY + ["--eps", "nan"], "--eps must be a finite number in [0, 100] (got nan)"),
    (SIMILARITY + ["--eps", "-1"], "--eps must be"),
    (SIMILARITY[:-1] + ["NOPARENT"], "--out: the parent folder"),
    (["theory", "exponents", "--stretch", "1.5"], "Missing option '--out'"),
    # click's own usage errors at every level of the command
    (["nonsense"], "No such command 'nonsense'"),
    (["--bogus"], "No such option: --bogus"),
    (["analyze", "nonsense"], "No such command 'nonsense'"),
    (["synth", "nonsense"], "No such command 'nonsense'"),
    (["theory", "nope"], "No such command 'nope'"),
    (SYNTH_SG + ["--bogus"], "No such option: --bogus"),
    (SYNTH_SG + ["--format", "gif"], "--format must be one of tiff-stack, png, tiff (got 'gif')"),
    (SYNTH_SG + ["--bits", "12"], "--bits must be one of 8, 16 (got 12)"),
    (ANALYZE_SG + ["--down", "sideways"], "--down must be one of down, up, left, right (got 'sideways')"),
    (ANALYZE_SG + ["--reference", "last"], "--reference must be one of auto, far-field, first (got 'last')"),
    (ANALYZE_P + ["--geometry", "sphere"], "--geometry must be one of plane, axisym (got 'sphere')"),
    (EXPONENTS + ["--convention", "other"], "--convention must be one of paper, map (got 'other')"),
]


def _args(tmp_path, args):
    img = tmp_path / "img.png"
    if not img.exists():
        write_image(img, np.full((64, 64), 100, dtype=np.uint8))
        (tmp_path / "file").write_text("not a folder")
    table = {"OUT": str(tmp_path / "out"), "IMG": str(img), "MISSING": str(tmp_path / "missing.tif"),
             "NOPARENT": str(tmp_path / "no" / "such" / "out")}
    out = []
    for a in args:
        a = table.get(a, a)
        out.append(a.replace("FILE", str(tmp_path / "file")))
    return out


def _check_one_line(stderr: str, expected: str, tmp_path) -> None:
    lines = [ln for ln in stderr.splitlines() if ln.strip()]
    assert len(lines) == 1, stderr
    assert lines[0].startswith("error: ") and expected.replace("FILE", str(tmp_path / "file")) in lines[0], \
        lines[0]
    assert "Traceback" not in stderr
    assert not list(tmp_path.rglob("summary.json"))
    assert not (tmp_path / "out").exists() and not (tmp_path / "no").exists()


@pytest.mark.parametrize("args, expected", CASES, ids=[" ".join(c[0][:2] + c[0][-2:]) for c in CASES])
def test_bad_input_is_one_line(tmp_path, args, expected):
    result = runner.invoke(app, _args(tmp_path, args))
    assert result.exit_code == 2, (result.output, result.exception)
    assert not isinstance(result.exception, Exception) or isinstance(result.exception, SystemExit)
    _check_one_line(result.stderr, expected, tmp_path)


def test_bad_input_in_a_real_process(tmp_path):
    """The installed program, not the in-process runner: status 2 and the one line on stderr."""
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
    args = _args(tmp_path, ANALYZE_P + ["--separation", "-3"])
    proc = subprocess.run([sys.executable, "-m", "crease", *args], capture_output=True, text=True,
                          timeout=120, env=env)
    assert proc.returncode == 2
    _check_one_line(proc.stderr, "--separation must be in (0, 1000] px (got -3.0)", tmp_path)
    # an error the analysis finds after it has opened the sequence: still the only line (no progress bar)
    args = _args(tmp_path, ANALYZE_SG + ["--reference", "first", "--reference-frame", "3"])
    proc = subprocess.run([sys.executable, "-m", "crease", *args], capture_output=True, text=True,
                          timeout=120, env=env)
    assert proc.returncode == 2
    _check_one_line(proc.stderr, "--reference-frame must be in [0, 0], the frames of", tmp_path)


@pytest.mark.parametrize("command", ["shadowgraph", "particles"])
def test_the_analysis_options_are_declared_once(command):
    """The options of an analysis are the command-line fields of its options class (crease.params),
    and the library refuses a bad value with the same line as the command."""
    import re

    import typer.main

    from crease.errors import ConfigError
    from crease.experiment.particles import ParticleOptions
    from crease.experiment.shadowgraph import ShadowgraphOptions
    from crease.params import option_name, specs

    cls = {"shadowgraph": ShadowgraphOptions, "particles": ParticleOptions}[command]
    cli = {o for p in typer.main.get_command(app).commands["analyze"].commands[command].params for o in p.opts}
    for name, (spec, _, _) in specs(cls).items():
        assert (option_name(name, spec) in cli) == spec.cli, name
    field, option, value = {"shadowgraph": ("window_radii", "--window", 0.0),
                            "particles": ("separation", "--separation", -3.0)}[command]
    with pytest.raises(ConfigError, match=re.escape(f"{option} must be in ")):
        cls(**{field: value})
    result = runner.invoke(app, ["analyze", command, "img.png", "--scale", "10", "--out", "out", option, str(value)])
    with pytest.raises(ConfigError) as exc:
        cls(**{field: value})
    assert result.stderr.strip() == f"error: {exc.value}"
