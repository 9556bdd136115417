"""``crease cycle``: what it refuses, in one line, before anything is computed."""


import pytest

@pytest.mark.parametrize("args, name", [
    # the crease breaks the axisymmetry (paper: essentially two-dimensional)
    (["--geometry", "axisym"], "--geometry"),
    # the sharp crease (fold tip T, K = 0 at C) exists only without surface tension
    (["--surface-tension", "0.02"], "--surface-tension"),
    (["--radius", "0"], "--radius"),
    (["--radius", "500"], "--radius"),
    (["--min-fold-length", "0.04"], "--min-fold-length"),
    (["--seed-tip-stretch", "0.5"], "--seed-tip-stretch"),
    (["--final-volume", "1.2"], "--final-volume"),
    (["--crease-layer-size", "0"], "--crease-layer-size"),
    (["--material", "gent"], "--gent-jm"),
    (["--material", "compressible-neo-hookean", "--bulk-modulus", "0.5"], "--bulk-modulus"),
    (["--mooney-fraction", "0.2"], "--mooney-fraction"),
    (["--threads", "0"], "--threads"),
])
def test_bad_input_is_one_line_error(usage_error, args, name):
    usage_error("cycle", args, name)
