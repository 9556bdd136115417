"""The scenarios: each a geometry, a loading and its observables on the shared core (crease.fe).

``furrow``: a gel slab over a deflating liquid inclusion (paper Fig. 2-3); ``block``: a compressed block
with an equilibrium crease (paper Fig. 4).
"""
