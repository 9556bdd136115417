"""Theory of cusp-shaped creases and furrows (Karpitschka, Eggers, Pandey & Snoeijer, PRL 2017).

* :mod:`crease.theory.similarity`: the parametric cusp curve, the similarity function Phi, rescaling
  and fits of furrow profiles, eqs. (map) and (collapse).
* :mod:`crease.theory.exponents`: the linearised analysis near the cusp tip C, the determinant
  D(alpha, lambda) of its boundary conditions and its zeros, eqs. (bi)-(integral).
* :mod:`crease.theory.fold_solution`: the exact fold solution at T, eq. (SP).
* :mod:`crease.theory.fits`: the scaling-law fits, eqs. (divergence) and (L), and free power laws.
* :mod:`crease.theory.layer`: the flat state's linear instability, Biot's half-space values and the
  bonded layer's determinant (``crease stability``).

See ``docs/theory.md`` and ``docs/theory-cusp-exponents.md``.
"""

from crease.theory.exponents import (
    TRIVIAL_EXPONENTS,
    CuspMode,
    biot_stretch,
    boundary_matrix,
    equibiaxial_biot_stretch,
    closed_form_determinant,
    cusp_exponents,
    cusp_mode,
    determinant,
    dominant_regular_exponent,
    face_traction,
    homogeneous_solutions,
    i1_identity_residual,
    integrals,
    paper_stretch,
    particular_solution,
    polar_hessian,
    radius_ratio,
    raw_determinant,
    reference_angle,
    signorini_exponents,
)
from crease.theory.fits import (
    CurvatureFit,
    FoldLengthFit,
    PowerLawFit,
    TipStretchFit,
    fit_curvature_divergence,
    fit_fold_length,
    fit_power_law,
    fit_tip_stretch_law,
)
from crease.theory.fold_solution import (
    FoldSolution,
    fold_contact_traction,
    fold_deformation_gradient,
    fold_map,
    fold_solution,
)
from crease.theory.similarity import (
    SimilarityFit,
    cusp_curve,
    cusp_curve_curvature,
    fit_similarity_family,
    fit_similarity_profile,
    rescale_profile,
    similarity_far_limit,
    similarity_function,
    similarity_residual,
    similarity_tip_limit,
)

__all__ = [
    "TRIVIAL_EXPONENTS",
    "CurvatureFit",
    "CuspMode",
    "FoldLengthFit",
    "FoldSolution",
    "PowerLawFit",
    "TipStretchFit",
    "SimilarityFit",
    "biot_stretch",
    "equibiaxial_biot_stretch",
    "boundary_matrix",
    "closed_form_determinant",
    "cusp_curve",
    "cusp_curve_curvature",
    "cusp_exponents",
    "cusp_mode",
    "determinant",
    "dominant_regular_exponent",
    "face_traction",
    "fit_curvature_divergence",
    "fit_fold_length",
    "fit_power_law",
    "fit_tip_stretch_law",
    "fit_similarity_family",
    "fit_similarity_profile",
    "fold_contact_traction",
    "fold_deformation_gradient",
    "fold_map",
    "fold_solution",
    "homogeneous_solutions",
    "i1_identity_residual",
    "integrals",
    "paper_stretch",
    "particular_solution",
    "polar_hessian",
    "radius_ratio",
    "raw_determinant",
    "reference_angle",
    "rescale_profile",
    "signorini_exponents",
    "similarity_far_limit",
    "similarity_function",
    "similarity_residual",
    "similarity_tip_limit",
]
