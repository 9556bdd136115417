"""Does the plane-strain furrow crease before the inclusion drains? The table and figure of docs/study.md.

Reads the study directory of examples/wall_tension_threshold.toml only (study.nc, the points' branch.nc,
summary.json and config.toml; nothing is solved):

    crease study examples/wall_tension_threshold.toml --out runs/wall-tension-threshold
    python examples/wall_tension_threshold.py runs/wall-tension-threshold docs/figures/wall-tension-threshold.png
"""

import sys

from crease.plots.wall_tension import threshold_figure, threshold_rows, threshold_table

study = sys.argv[1] if len(sys.argv) > 1 else "runs/wall-tension-threshold"
figure = sys.argv[2] if len(sys.argv) > 2 else f"{study}/wall-tension-threshold.png"
rows = threshold_rows(study)
print(threshold_table(rows))
print(f"figure: {threshold_figure(rows, figure)}")
