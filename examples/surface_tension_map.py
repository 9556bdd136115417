"""The end of the stable furrow, d_b, against the surface tension: the table and figure of docs/study.md.

Reads the study directory of examples/surface_tension_map.toml only (study.nc, the points' branch.nc and
summary.json; nothing is solved), prints one Markdown row per point and draws d_b/ell and kappa ell at
d_b against gamma/(mu ell):

    crease study examples/surface_tension_map.toml --out runs/surface-tension-map
    python examples/surface_tension_map.py runs/surface-tension-map docs/figures/surface-tension.png
"""

import sys

from crease.plots.surface_tension import furrow_end_rows, furrow_end_table, surface_tension_figure

#: crease cycle's default at gamma = 0, the same furrow mesh and path (docs/cycle.md): d_b/ell, kappa ell
CYCLE_AT_ZERO = (1.2709, 6.37)

study = sys.argv[1] if len(sys.argv) > 1 else "runs/surface-tension-map"
figure = sys.argv[2] if len(sys.argv) > 2 else f"{study}/surface-tension.png"
rows = furrow_end_rows(study)
print(furrow_end_table(rows))
for r in rows:
    if r.get("criterion") == "volume_minimum":
        print(f"gamma/(mu ell) = {r['gamma_over_mu_ell']:g}: between the steps (parabola in the tip stretch) "
              f"d_b/ell = {r['d_over_ell_vertex']:.5f}, V_b/V0 = {r['volume_fraction_vertex']:.5f}")
print(f"figure: {surface_tension_figure(rows, figure, reference=CYCLE_AT_ZERO)}")
