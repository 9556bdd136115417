"""Long commands show progress: ``crease fold`` while it seeds, one line per stage, and on a terminal a
status line (rich) with the latest."""

import io
import logging
import os
import subprocess
import sys
import time

from rich.console import Console

from crease.cli.common import ProgressLog, progress_log
from crease.scenarios.block.model import SEED_STEPS


def test_fold_shows_progress_while_it_seeds(tmp_path):
    proc = subprocess.Popen([sys.executable, "-m", "crease", "fold", "--out", str(tmp_path / "run")],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
                            env=dict(os.environ, MPLBACKEND="agg"))
    lines, start = [], time.time()
    try:
        for line in proc.stderr:
            lines.append((time.time() - start, line.strip()))
            if line.startswith("fold path"):
                break
    finally:
        proc.kill()
        proc.wait()
    seeds = [t for t, text in lines if text.startswith("seed:")]
    assert lines[0][1].startswith("seeding the crease"), lines
    assert len(seeds) == SEED_STEPS
    assert f"{SEED_STEPS}/{SEED_STEPS} of the way" in [text for _, text in lines if text.startswith("seed:")][-1]
    # the seeding takes about 10 s here (the whole fold about a minute): no silent stretch of it
    gaps = [b - a for (a, _), (b, _) in zip(lines, lines[1:])]
    assert max(gaps) < 0.5 * (lines[-1][0] - lines[0][0]) + 1.0, lines


def test_on_a_terminal_the_latest_message_is_a_status_line():
    out = io.StringIO()
    handler = ProgressLog(Console(file=out, force_terminal=True, width=100))
    assert handler.progress is not None
    logger = logging.getLogger("crease.test.progress")
    logger.addHandler(handler)
    logger.setLevel(logging.INFO)
    try:
        with handler.progress:
            logger.info("seed: the fold surface %d/%d of the way", 2, 5)
            assert handler.progress.tasks[0].description == "seed: the fold surface 2/5 of the way"
            logger.warning("a warning")
    finally:
        logger.removeHandler(handler)
    text = out.getvalue()
    assert "seed: the fold surface 2/5 of the way" in text and "WARNING crease.test.progress: a warning" in text


def test_without_a_terminal_each_message_is_one_line(capsys):
    with progress_log(("crease.test.plain",)):
        logging.getLogger("crease.test.plain").info("step %d", 1)
        logging.getLogger("crease.test.plain").debug("not shown")
    assert capsys.readouterr().err == "step 1\n"
    assert logging.getLogger("crease.test.plain").propagate
