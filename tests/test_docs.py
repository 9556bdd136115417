"""The documentation site builds with no warning (``mkdocs build --strict``, as ``make docs`` runs it), its
option tables come from the code, and the examples it shows are those the suite runs."""

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"

pytest.importorskip("mkdocs", reason="mkdocs is not installed (pip install -e '.[docs]', or make docs)")
pytest.importorskip("mkdocstrings", reason="mkdocstrings is not installed (pip install -e '.[docs]')")


def user_pages() -> list[Path]:
    """The pages of the site: docs/**/*.md but the notes (history, not part of the site)."""
    return [p for p in DOCS.rglob("*.md") if "notes" not in p.relative_to(DOCS).parts]


@pytest.fixture(scope="module")
def site(tmp_path_factory) -> Path:
    out = tmp_path_factory.mktemp("site")
    env = dict(os.environ, NO_MKDOCS_2_WARNING="1")
    # the package may be installed (make test) or only on the path (a plain checkout)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(ROOT / "src"), env.get("PYTHONPATH")]))
    proc = subprocess.run([sys.executable, "-m", "mkdocs", "build", "--strict", "--site-dir", str(out)],
                          cwd=ROOT, env=env, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    warnings = [line for line in proc.stderr.splitlines() if line.startswith(("WARNING", "ERROR"))]
    assert not warnings, "\n".join(warnings)
    return out


def test_docs_build_strict(site):
    for page in ("index.html", "install/index.html", "method/index.html", "run-directory/index.html",
                 "results/index.html", "reports/reproduce-quick.html", "tutorials/reproduce/index.html",
                 "crease/index.html", "furrow/index.html", "cycle/index.html", "stability/index.html",
                 "limits/index.html",
                 "api/fe-newton/index.html"):
        assert (site / page).stat().st_size > 0, page
    assert not (site / "notes").exists()


def test_option_tables_come_from_the_code(site):
    import typer.main

    import crease.cli
    from crease.params import option_name, specs
    from crease.reproduce.config import ReproduceConfig
    from crease.scenarios.block.config import CreaseConfig
    from crease.scenarios.cycle.config import CycleConfig
    from crease.scenarios.furrow.config import FurrowConfig
    from crease.scenarios.stability.config import StabilityConfig
    from crease.scenarios.bend.config import BendConfig

    commands = typer.main.get_command(crease.cli.app).commands
    for command, cls, page in (("furrow", FurrowConfig, "tutorials/furrow"), ("fold", CreaseConfig, "tutorials/fold"),
                               ("cycle", CycleConfig, "tutorials/cycle"),
                               ("reproduce", ReproduceConfig, "tutorials/reproduce"),
                               ("stability", StabilityConfig, "stability"), ("bend", BendConfig, "bend")):
        html = (site / page / "index.html").read_text()
        assert "<!-- options:" not in html and "<!-- command-options:" not in html
        cli = {o for p in commands[command].params for o in p.opts}
        assert {"--out", "--force", "--threads"} <= cli
        for option in cli - {"--help"}:
            assert f"<code>{option}</code>" in html, (command, option)
        for name, (spec, _, _) in specs(cls).items():
            if option_name(name, spec) not in cli:  # declared, but not an option of the command
                assert f"<code>{option_name(name, spec)}</code>" not in html, (command, name)


def test_pages_are_user_documentation():
    for page in user_pages():
        text = page.read_text()
        assert not re.search(r"\bsessions?\b", text, re.IGNORECASE), f"{page} mentions a session"
        assert "../shared" not in text and "shared/" not in text, f"{page} points outside the repository"


def test_rendered_pages_say_no_session(site):
    # the API pages too: they render the docstrings
    for html in site.rglob("*.html"):
        text = re.sub(r"<[^>]+>", " ", html.read_text())
        assert not re.search(r"\bsessions?\b", text, re.IGNORECASE), html
        assert "../shared" not in text and "DESIGN.md" not in text, f"{html} points outside the repository"


def test_examples_shown_are_run_by_the_suite():
    run_by_suite = (ROOT / "tests" / "test_examples.py").read_text()
    shown = {m for page in user_pages() for m in re.findall(r'--8<-- "(examples/[\w./-]+)"', page.read_text())}
    assert shown, "the docs show no example"
    for path in shown:
        assert (ROOT / path).is_file(), path
        assert f'"{Path(path).name}"' in run_by_suite, f"{path} is shown in the docs but not run by tests/test_examples.py"
