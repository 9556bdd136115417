"""``crease reproduce --quick``: the report has every row of the paper's laws filled, the values agree with
the paper's within the tolerances the table states (or say why not), and the page opens in a real
headless browser (Debian's chromium) with no console error, every image decoded and every cell filled.

The end-to-end run (about 5-9 minutes on 2 cores) is made once per module and is marked slow; the suite
(``make test``) runs it.
"""

import json
import math
import os
import re
import shutil
import subprocess
import sys
from html.parser import HTMLParser
from pathlib import Path

import pytest

CREASE = [sys.executable, "-m", "crease"]
ROWS = {"alpha_half", "alpha_five_halves", "eq1_cycle", "eq2", "fold_length_db", "hysteresis", "eq1", "furrow_end",
        "similarity", "opening", "synthetic", "cusp", "traction", "fold_solution", "pressure", "eq2_block",
        "lambda0"}


# --- fast: input and the table's logic -----------------------------------------------------------
@pytest.mark.parametrize("args, name", [
    (["--fold-tip-size", "0.5"], "--fold-tip-size"),
    (["--cycle-refined-size", "0"], "--cycle-refined-size"),
    (["--furrow-surface-size", "1e-4", "--furrow-tip-size", "1e-3"], "--furrow-surface-size"),
    (["--threads", "0"], "--threads"),
])
def test_bad_input_is_one_line_error(tmp_path, args, name):
    out = tmp_path / "run"
    proc = subprocess.run(CREASE + ["reproduce", "--quick", "--out", str(out), "--no-progress", *args],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and name in lines[0], proc.stderr
    assert not (out / "summary.json").exists()


def test_verdict_is_agrees_within_the_tolerance_and_differs_beyond_twice_the_uncertainty():
    from crease.reproduce.laws import verdict

    assert verdict(0.667, 0.001, 2 / 3, 0.005)[0] == "agrees"
    assert verdict(0.70, 0.001, 2 / 3, 0.005)[0] == "differs"
    # outside the tolerance, but not by twice the uncertainty
    assert verdict(0.675, 0.01, 2 / 3, 0.005)[0] == "not determined"
    assert verdict(None, None, 2 / 3, 0.005)[0] == "not determined"
    assert verdict(0.6475, 1e-5, (0.646, 0.650), 0.0)[0] == "agrees"
    assert verdict(0.640, 1e-5, (0.646, 0.650), 0.0)[0] == "differs"


def test_rows_of_missing_stages_are_not_determined_with_their_reason(tmp_path):
    from crease.reproduce.laws import law_rows

    rows = law_rows(tmp_path, {"cycle": {"status": "failed", "reason": "ConvergenceError: no crease"}})
    assert {r.key for r in rows} == ROWS
    for r in rows:
        assert r.verdict == "not determined" and r.value is None
        assert r.reason and r.shown.startswith("not determined")
    assert all("ConvergenceError: no crease" in r.reason for r in rows if r.run.startswith("cycle"))


def test_free_exponent_fit_recovers_a_square_root_law():
    import numpy as np

    from crease.reproduce.laws import free_exponent_fit

    x = np.linspace(0.01, 0.2, 8)
    fit = free_exponent_fit(x + 1.0, 0.3 * x**0.5, 1.0)
    assert fit["beta"] == pytest.approx(0.5, abs=1e-6) and fit["x0"] == pytest.approx(1.0, abs=1e-6)


# --- the end-to-end run ----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def quick_run(tmp_path_factory, fold_default_runs, quick_cycle):
    # CREASE_REPRODUCE_DIR: check a run made before (the command finds it done) instead of a new one
    given = os.environ.get("CREASE_REPRODUCE_DIR")
    out = Path(given) if given else tmp_path_factory.mktemp("reproduce") / "quick"
    if not given:
        # the fold and the cycle of --quick are the runs the suite checks on their own (tests/conftest.py):
        # the command finds those stages finished (the same configuration) and makes the others
        out.mkdir(parents=True)
        shutil.copytree(fold_default_runs[2][0], out / "fold")
        shutil.copytree(quick_cycle["out"], out / "cycle")
    env = dict(os.environ, MPLBACKEND="agg")
    proc = subprocess.run(CREASE + ["reproduce", "--quick", "--out", str(out), "--no-progress"],
                          capture_output=True, text=True, timeout=1800, env=env)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return out, json.loads((out / "summary.json").read_text()), proc


@pytest.mark.slow
def test_quick_run_writes_the_report_with_every_row_filled(quick_run):
    out, summary, proc = quick_run
    assert "report.html" in proc.stdout
    assert (out / "report.html").stat().st_size > 100_000  # the figures are inside
    rows = {r["key"]: r for r in summary["table"]}
    assert set(rows) == ROWS
    for r in rows.values():
        for cell in ("law", "paper", "shown", "tolerance", "verdict", "run"):
            assert r[cell], (r["key"], cell)
        assert r["verdict"] in ("agrees", "differs", "not determined")
        if r["verdict"] == "not determined":
            assert r["reason"], r["key"]  # a value the data cannot determine says why
        assert (out / r["run"]).is_dir(), r["run"]
    for name in ("headline", "fig2", "fig3", "fig4", "theory"):
        for ext in ("png", "pdf"):
            assert (out / "figures" / f"{name}.{ext}").stat().st_size > 0
    for stage in summary["stages"]:
        assert stage["wall_s"] >= 0 and stage["status"] in ("done", "failed")
    # without its summary, the same command finds every stage finished and writes the same table again
    # (with the progress display this time)
    (out / "summary.json").unlink()
    again = subprocess.run(CREASE + ["reproduce", "--quick", "--out", str(out)], capture_output=True, text=True,
                           timeout=600, env=dict(os.environ, MPLBACKEND="agg"))
    assert again.returncode == 0 and "report.html" in again.stdout, again.stderr[-2000:]
    redone = json.loads((out / "summary.json").read_text())
    assert all(s["reused"] and s["status"] == "done" for s in redone["stages"]), redone["stages"]
    assert [r["shown"] for r in redone["table"]] == [r["shown"] for r in summary["table"]]
    assert all(s["name"] in again.stderr for s in redone["stages"])  # one line per stage on the display


@pytest.mark.slow
def test_values_agree_with_the_papers_laws(quick_run):
    """The theory and the crease of Fig. 4 to their stated tolerances; where this project finds something
    other than the paper, the row says so."""
    _, summary, _ = quick_run
    rows = {r["key"]: r for r in summary["table"]}
    # the theory: every zero of D is i/2 to round-off, and 5/2 is selected
    assert rows["alpha_half"]["verdict"] == "agrees" and rows["alpha_half"]["value"] < 1e-8
    assert rows["alpha_five_halves"]["value"] == pytest.approx(2.5, abs=1e-8)
    # Fig. 4: the cusp 2/3 and the traction 1/2 at C, the fold solution and the log pressure at T
    assert abs(rows["cusp"]["value"] - 2 / 3) <= 0.005
    assert abs(rows["traction"]["value"] - 0.5) <= 0.01
    assert rows["fold_solution"]["value"] <= 0.02
    assert abs(rows["pressure"]["value"] + 1.5) <= 0.05
    # the fold-length law on the block, and where the crease vanishes
    assert abs(rows["eq2_block"]["value"] - 0.5) <= 0.05
    assert 0.646 <= rows["lambda0"]["value"] <= 0.650
    for key in ("alpha_half", "alpha_five_halves", "cusp", "traction", "fold_solution", "pressure", "eq2_block",
                "lambda0"):
        assert rows[key]["verdict"] == "agrees", rows[key]
    # Fig. 3: the collapse onto Phi; the pipeline recovers n = 2 from synthetic images
    assert rows["similarity"]["value"] <= 0.05
    assert abs(rows["synthetic"]["value"] - 2.0) <= 0.2
    # where the project finds otherwise: the furrow ends at a finite curvature, with a note and a paragraph
    assert rows["furrow_end"]["verdict"] == "differs" and math.isfinite(rows["furrow_end"]["value"])
    assert rows["furrow_end"]["note"] and rows["furrow_end"]["finding"] == "furrow_end"
    assert rows["opening"]["finding"] == "opening"
    keys = {f["key"] for f in summary["findings"]}
    assert {"furrow_end", "opening", "maxwell"} <= keys
    # Fig. 2: the cycle closes and shows the hysteresis, or its rows say why not
    cycle = json.loads((quick_run[0] / "cycle" / "summary.json").read_text())
    if cycle["stop_reason"] == "complete":
        assert rows["fold_length_db"]["value"] > 0
        assert rows["hysteresis"]["verdict"] == "agrees"
    else:
        assert rows["hysteresis"]["verdict"] == "not determined"
        assert cycle["stop_reason"] in rows["hysteresis"]["reason"]


# --- the report in a real browser ------------------------------------------------------------------
@pytest.fixture(scope="session")
def chromium():
    """Debian's chromium, installed with apt-get when missing (as root); else the test is skipped."""
    exe = shutil.which("chromium")
    if exe is None:
        if os.geteuid() != 0:
            pytest.skip("chromium is not installed and apt-get needs root: apt-get install -y chromium")
        env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
        subprocess.run(["apt-get", "update"], capture_output=True, timeout=900, env=env)
        proc = subprocess.run(["apt-get", "install", "-y", "chromium"], capture_output=True, text=True,
                              timeout=1800, env=env)
        exe = shutil.which("chromium")
        if exe is None:
            pytest.skip(f"chromium could not be installed (apt-get: {proc.stderr.strip()[-300:]})")
    return exe


def _headless(exe, *args, timeout=120):
    return subprocess.run([exe, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                           "--enable-logging=stderr", "--v=1", "--virtual-time-budget=10000", *args],
                          capture_output=True, text=True, timeout=timeout)


# what the copy of the page the browser checks adds before anything else: every script error and
# console error, and each image's decoded size, written into the DOM that --dump-dom prints
PROBE = """<script>
window.__errors = [];
window.addEventListener('error', e => window.__errors.push('error: ' + (e.message || e.target.src || e.type)), true);
const _error = console.error; console.error = (...a) => { window.__errors.push('console: ' + a.join(' ')); _error(...a); };
window.addEventListener('load', () => {
  const imgs = [...document.images].map(i => (i.complete ? 1 : 0) + ':' + i.naturalWidth + 'x' + i.naturalHeight);
  document.body.setAttribute('data-images', imgs.join(','));
  document.body.setAttribute('data-errors', window.__errors.join(' | '));
});
</script>"""


class Cells(HTMLParser):
    """The text of every cell of every table."""

    def __init__(self):
        super().__init__()
        self.cells, self._cell = [], None

    def handle_starttag(self, tag, attrs):
        if tag in ("td", "th"):
            self._cell = []

    def handle_data(self, data):
        if self._cell is not None:
            self._cell.append(data)

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self._cell is not None:
            self.cells.append("".join(self._cell).strip())
            self._cell = None


def check_in_browser(exe: str, page: Path, n_rows: int, min_images: int) -> None:
    """``page`` in headless chromium: no console message, nothing failed to load, every image decoded with
    a non-zero size, every table cell filled, one table row per law; a screenshot beside it."""
    text = page.read_text()
    assert "http://" not in text and "https://" not in text  # no network needed
    # the page as it is: no console message at all (it has no script), nothing failed to load
    plain = _headless(exe, "--dump-dom", page.as_uri())
    assert plain.returncode == 0, plain.stderr[-2000:]
    console = [ln for ln in plain.stderr.splitlines() if ":CONSOLE" in ln or "Failed to load" in ln
               or "ERR_FILE_NOT_FOUND" in ln]
    assert not console, console
    # a copy with the probe: every image decoded with a non-zero size, no script or console error
    probe = page.with_name(".report-probe.html")
    probe.write_text(text.replace("<head>", "<head>" + PROBE, 1))
    try:
        dom = _headless(exe, "--dump-dom", probe.as_uri())
    finally:
        probe.unlink()
    images = re.search(r'data-images="([^"]*)"', dom.stdout).group(1).split(",")
    n_img = text.count("<img ")
    assert len(images) == n_img >= min_images
    for im in images:
        done, size = im.split(":")
        w, h = (int(v) for v in size.split("x"))
        assert done == "1" and w > 0 and h > 0, images
    assert re.search(r'data-errors="([^"]*)"', dom.stdout).group(1) == ""
    # every table cell filled, the table one row per law
    parser = Cells()
    parser.feed(plain.stdout)
    assert parser.cells and all(parser.cells), [i for i, c in enumerate(parser.cells) if not c]
    assert plain.stdout.count('<tr id="row-') == n_rows
    # a screenshot of the page, kept beside it
    shot = page.with_name("report-screenshot.png")
    snap = _headless(exe, f"--screenshot={shot}", "--window-size=1280,3000", page.as_uri())
    assert snap.returncode == 0 and shot.stat().st_size > 10_000, snap.stderr[-2000:]


def test_report_of_failed_stages_opens_in_a_headless_browser(tmp_path, chromium):
    """Every stage failed: the page still has every row (not determined, with the reason) and a figure
    panel saying why for each figure."""
    from crease.reproduce.config import ReproduceConfig
    from crease.reproduce.job import write_report
    from crease.reproduce.stages import STAGES

    records = [{"name": s.name, "title": s.title, "figure": s.figure, "path": s.name, "status": "failed",
                "reason": "ConvergenceError: no equilibrium", "reused": False, "wall_s": 0.0, "cpu_s": 0.0}
               for s in STAGES]
    body = write_report(tmp_path, ReproduceConfig(quick=True), records, 0.0)
    assert {r["key"] for r in body["table"]} == ROWS
    assert all(r["verdict"] == "not determined" and "no equilibrium" in r["reason"] for r in body["table"])
    # the headline, Figs. 2-4, the theory and the Maxwell paragraph's figure, each saying why it is empty
    check_in_browser(chromium, tmp_path / "report.html", len(ROWS), 6)


@pytest.mark.slow
def test_report_opens_in_a_headless_browser(quick_run, chromium):
    out, summary, _ = quick_run
    # with the stages' own theory figures and the paragraphs' figures
    check_in_browser(chromium, out / "report.html", len(summary["table"]), 10)


@pytest.mark.slow
def test_report_figures_are_lettered_with_the_legend_under_the_panels(quick_run, monkeypatch):
    """Every figure the report draws itself: labelled, lettered panels, one legend under them that covers
    no data (the cycle's Fig. 2 is ``crease.plots.cycle``'s, tested with the other scenario figures)."""
    import importlib.util

    from crease.reproduce import figures as rf

    spec = importlib.util.spec_from_file_location("_figure_checks", Path(__file__).parents[2] / "plots" / "figure_checks.py")
    checks = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(checks)
    out, summary, _ = quick_run
    stages = {r["name"]: r for r in summary["stages"]}
    built = {}

    def keep(fig, path, formats):
        built[Path(path).stem] = fig
        return Path(path)

    monkeypatch.setattr(rf, "save", keep)
    copy = out.parent / "figures-check"
    shutil.copytree(out, copy, dirs_exist_ok=True)
    rf.write_figures(copy, stages)
    assert {"headline", "fig3", "fig4", "theory", "finding-fold-law"} <= set(built)
    for name, fig in built.items():
        try:
            checks.check_layout(fig)
        except AssertionError as exc:
            raise AssertionError(f"{name}: {exc}") from None
