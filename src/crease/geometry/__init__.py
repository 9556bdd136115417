"""Reference domains of the scenarios, one module each, in units of ell (the inclusion gap)."""

from crease.geometry.inclusion import InclusionDomain, inclusion_mesh

__all__ = ["InclusionDomain", "inclusion_mesh"]
