"""The cusp exponents: zeros of the boundary-condition determinant D(alpha, lambda) near C.

The paper finds sin(2 pi alpha) = 0, i.e. alpha = i/2 for every stretch lambda, and alpha = 5/2 as the
dominant exponent with a regular pressure, so that the crease opens as y ~ x^(2/3).
"""

from crease.theory.exponents import cusp_exponents, dominant_regular_exponent

for stretch in (0.6, 0.8, 1.0, 1.5, 2.0):
    zeros = cusp_exponents(stretch, alpha_max=4.0)
    print(f"lambda = {stretch:3.1f}: alpha = {', '.join(f'{z:.10f}' for z in zeros)}; "
          f"dominant regular {dominant_regular_exponent(stretch):.3f}")
