"""The stable furrow over R/ell with the surface tension of PDMS: the table and figure of docs/study.md.

Reads the study directory of examples/furrow_map_pdms.toml only (study.nc, the points' branch.nc,
summary.json and config.toml; nothing is solved) and marks d_b and kappa ell at d_b of the parameter
map's `crease cycle` without surface tension (docs/study.md) beside them:

    crease study examples/furrow_map_pdms.toml --out runs/furrow-map-pdms
    python examples/furrow_map_pdms.py runs/furrow-map-pdms docs/figures/furrow-map-pdms.png
"""

import sys

from crease.plots.furrow_map import furrow_map_figure, furrow_map_rows, furrow_map_table

#: the parameter map's cycle without surface tension (docs/study.md): R/ell -> (d_b/ell, kappa ell at d_b)
CYCLE_WITHOUT_GAMMA = {1.5: (1.105, 5.31), 2.0: (1.417, 5.52), 3.0: (2.032, 4.53), 4.0: (2.775, 3.08)}

study = sys.argv[1] if len(sys.argv) > 1 else "runs/furrow-map-pdms"
figure = sys.argv[2] if len(sys.argv) > 2 else f"{study}/furrow-map-pdms.png"
rows = furrow_map_rows(study)
print(furrow_map_table(rows))
print(f"figure: {furrow_map_figure(rows, figure, reference=CYCLE_WITHOUT_GAMMA, reference_label='crease cycle, gamma = 0')}")
