"""Field snapshots for ParaView: one ``.vtu`` per saved step and one ``.pvd`` time series of them.

Written with meshio (errors of a full disk surface as ``WriteError``, each file atomically): the
reference mesh (vertices, straight triangles) with point data ``displacement`` (3 components, z = 0, so
that ParaView's Warp By Vector applies it as is) and ``pressure`` (the solid pressure p), and cell data
``det_F`` (element means: finite on the axis of an axisymmetric body, where the hoop stretch is 0/0 at
the nodes). Units are those of
``branch.nc`` (SI: ``length_scale`` [m] and ``stress_scale`` [Pa] convert the body's units), and are
written into the ``.pvd`` as a comment.
"""

from __future__ import annotations

import html
from pathlib import Path

import numpy as np
import ngsolve as ngs

from crease import io


def _element_means(mesh: ngs.Mesh, cf) -> np.ndarray:
    vol = ngs.Integrate(ngs.CF(1.0), mesh, element_wise=True).NumPy()
    return ngs.Integrate(cf, mesh, element_wise=True).NumPy() / vol


class VtkSeries:
    """Snapshots of one body into ``folder``: ``write(step)`` adds ``<name>_NNNNN.vtu`` to ``<name>.pvd``,
    the step number being ParaView's time."""

    def __init__(self, body, folder: Path, *, name: str = "fields", length_scale: float = 1.0,
                 stress_scale: float = 1.0):
        self.body = body
        self.folder = Path(folder)
        self.name = name
        self.length_scale = float(length_scale)
        self.stress_scale = float(stress_scale)
        mesh = body.mesh
        self._X = np.array([v.point for v in mesh.vertices])
        self._pts = mesh(self._X[:, 0], self._X[:, 1])
        self._cells = np.array([[v.nr for v in el.vertices] for el in mesh.Elements(ngs.VOL)], dtype=int)
        self.entries: list[tuple[float, str]] = self._read_entries()

    def _read_entries(self) -> list[tuple[float, str]]:
        pvd = self.folder / f"{self.name}.pvd"
        if not pvd.exists():
            return []
        import xml.etree.ElementTree as ET

        try:
            root = ET.parse(pvd).getroot()
        except ET.ParseError:
            return []
        return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")
                if (self.folder / d.get("file")).exists()]

    def write(self, step: int) -> Path:
        import meshio

        b = self.body
        ux, uy = b.state.components[0], b.state.components[1]
        u = np.zeros((self._X.shape[0], 3))
        u[:, 0] = np.asarray(ux(self._pts)).ravel()
        u[:, 1] = np.asarray(uy(self._pts)).ravel()
        p = np.asarray(b.solid_pressure(self._pts)).ravel()
        det = _element_means(b.mesh, b.det_F())
        points = np.column_stack([self._X, np.zeros(len(self._X))]) * self.length_scale
        mesh = meshio.Mesh(points, [("triangle", self._cells)],
                           point_data={"displacement": u * self.length_scale, "pressure": p * self.stress_scale},
                           cell_data={"det_F": [det]})
        fname = f"{self.name}_{step:05d}.vtu"
        io.write_atomic(self.folder / fname, lambda tmp: meshio.write(tmp, mesh, file_format="vtu"))
        self.entries = [e for e in self.entries if e[1] != fname] + [(float(step), fname)]
        self._write_pvd()
        return self.folder / fname

    def _write_pvd(self) -> None:
        rows = "\n".join(f'    <DataSet timestep="{t:.12g}" group="" part="0" file="{html.escape(f)}"/>'
                         for t, f in sorted(self.entries, key=lambda e: e[1]))
        text = ('<?xml version="1.0"?>\n'
                f'<!-- crease field snapshots, time = step number; lengths in m, '
                'pressure in Pa, det_F dimensionless -->\n'
                '<VTKFile type="Collection" version="0.1">\n  <Collection>\n'
                f"{rows}\n  </Collection>\n</VTKFile>\n")
        io.write_text_atomic(self.folder / f"{self.name}.pvd", text)
