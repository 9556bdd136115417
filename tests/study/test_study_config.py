"""Study files: the smallest one as the issue writes it, the grid, and bad files refused in one line."""

import pytest
from typer.testing import CliRunner

import crease.cli
from crease.errors import ConfigError
from crease.study.config import Study

runner = CliRunner()


def test_smallest_study_file_as_written(tmp_path):
    path = tmp_path / "study.toml"
    path.write_text('scenario = "furrow"\n[parameters]\nradius = [1.5, 2.1]\n')
    study = Study.read(path)
    points = study.points()
    assert [p.name for p in points] == ["radius=1.5", "radius=2.1"]
    cfgs = [study.point_config(p) for p in points]
    # the furrow's own default preset (fig2), the radius in mm as on the command line
    assert [c.radius for c in cfgs] == [1.5, 2.1] and {c.preset for c in cfgs} == {"fig2"}


def test_lists_are_crossed_scalars_fixed_points_listed():
    study = Study.from_dict({"scenario": "furrow", "preset": "fig2-plane",
                             "parameters": {"radius": [1.5, 2.1], "surface-tension": [0.0, 0.02], "gap": 2.4},
                             "points": [{"modulus": 1000.0}, {"modulus": 2000.0, "material": "neo-hookean"}]})
    assert study.shape == (2, 2, 2)
    points = study.points()
    assert len(points) == 8 and all(p.values["gap"] == 2.4 for p in points)
    assert points[1].name == "radius=1.5,surface-tension=0.0,modulus=2000.0,material=neo-hookean"
    # the study as written to DIR reads back the same
    assert Study.from_dict(study.to_dict()) == study


def test_a_long_name_is_cut_and_stays_unique():
    rows = [{"radius": 2.1, "gap": 2.4, "modulus": 1000.0 + i, "surface-tension": 0.0192, "wall-tension": 0.2,
             "half-width": 15.0, "center-height": 0.5, "tip-size": 0.001} for i in range(2)]
    names = [p.name for p in Study.from_dict({"scenario": "furrow", "points": rows}).points()]
    assert len(set(names)) == 2 and all(len(n) <= 120 for n in names)


def test_a_tuple_parameter_is_one_value_a_list_of_them_an_axis():
    one = Study.from_dict({"scenario": "fold", "parameters": {"stretch-range": [0.626, 0.646, 6]}})
    two = Study.from_dict({"scenario": "fold", "parameters": {"stretch-range": [[0.626, 0.646, 6],
                                                                               [0.62, 0.64, 3]]}})
    assert one.shape == () and two.shape == (2,)
    assert two.points()[1].name == "stretch-range=0.62:0.64:3"


def test_a_rule_between_parameters_fails_its_point_only():
    study = Study.from_dict({"scenario": "furrow", "parameters": {"radius": [2.1, 200.0]}})
    good, bad = study.points()
    study.point_config(good)
    with pytest.raises(ConfigError, match="--radius must be between"):
        study.point_config(bad)


@pytest.mark.parametrize("text, message", [
    ('scenario = "wrinkle"\n', "scenario must be one of furrow, fold, cycle (got 'wrinkle')"),
    ('scenario = "furrow"\n[parameters]\nradiu = [1.5]\n', "unknown parameter 'radiu' for furrow (did you mean radius?)"),
    ('scenario = "furrow"\n[parameters]\nradius = [1.5, -2.0]\n', "parameters.radius: --radius must be > 0 mm (got -2.0)"),
    ('scenario = "furrow"\n[parameters]\nradius = []\n', "parameters.radius: an empty list"),
    ('scenario = "furrow"\n[parameters]\ngeometry = ["plane", "sphere"]\n', "--geometry must be one of plane, axisym"),
    ('scenario = "cycle"\npreset = "fig2"\n', "preset is for the furrow only"),
    ('scenario = "furrow"\n[parameters]\nradius = [1.5, 1.5]\n', "a value is repeated"),
    ('scenario = "furrow"\nthreads = 0\n', "threads: must be an integer in [1, 256]"),
    ('scenario = "furrow"\n[parameters\n', "cannot read"),
])
def test_bad_study_files_are_one_line_errors(tmp_path, text, message):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    res = runner.invoke(crease.cli.app, ["study", str(path), "--out", str(tmp_path / "out"), "--no-progress"])
    assert res.exit_code == 2, res.output
    lines = res.output.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith(("error: bad.toml", "error: STUDY")), res.output
    assert message in lines[0], lines[0]
    assert not (tmp_path / "out").exists()  # refused before anything is written


def test_status_of_a_directory_without_a_study(tmp_path):
    res = runner.invoke(crease.cli.app, ["study", "--status", str(tmp_path)])
    assert res.exit_code == 2 and "holds no study" in res.output



@pytest.mark.parametrize("scenario, values, message", [
    ("fold", {"stretch": 0.63, "fold_length": 0.01}, "give only one of --stretch, --fold-length"),
    ("cycle", {"geometry": "axisym"}, "--geometry must be plane"),
])
def test_a_point_refused_on_its_worker_is_a_failed_record(tmp_path, scenario, values, message):
    from crease.study.runner import run_point

    rec = run_point(scenario, values, str(tmp_path / "point"), 1)
    assert rec["status"] == "failed" and rec["reason"].startswith(message) and "\n" not in rec["reason"]
    assert not (tmp_path / "point").exists()


def test_a_summary_number_named_as_a_parameter_is_kept_beside_it(tmp_path):
    """A fold study over fold-length: the requested fold length is the coordinate, the computed one
    (the summary's fold_length, another number) the variable summary_fold_length."""
    from crease.study.dataset import study_dataset
    from crease.study.runner import PointState

    study = Study.from_dict({"scenario": "fold", "parameters": {"fold-length": [0.01, 0.02]}})
    states = [PointState(point=p, path=tmp_path / p.name, status="done") for p in study.points()]
    summaries = {st.point.name: {"fold_length": 1.001 * v, "stretch": 0.64}
                 for st, v in zip(states, (0.01, 0.02))}
    ds = study_dataset(study, states, summaries)
    assert list(ds["fold_length"].values) == [0.01, 0.02]
    assert list(ds["summary_fold_length"].values) == pytest.approx([0.01001, 0.02002])
    assert list(ds["stretch"].values) == [0.64, 0.64]
