"""``crease fold``: bad input is a one-line error and leaves no complete-looking run directory."""


import pytest

@pytest.mark.parametrize("args, name", [
    (["--stretch", "1.5"], "--stretch"),
    (["--stretch", "0"], "--stretch"),
    (["--stretch", "-0.2"], "--stretch"),
    (["--fold-length", "0"], "--fold-length"),
    (["--fold-length", "-1e-3"], "--fold-length"),
    (["--fold-length", "0.2"], "--fold-length"),
    (["--stretch-range", "0.7", "1.2", "5"], "--stretch-range"),
    (["--stretch", "0.6", "--fold-length", "0.01"], "--fold-length"),
    # no equilibrium crease exists above the stretch lambda_0 = 0.6474 at which it vanishes
    (["--stretch", "0.66"], "lambda_0"),
    (["--stretch-range", "0.63", "0.65", "3"], "lambda_0"),
    (["--adhesion", "-1e-3"], "--adhesion"),
    (["--adhesion", "2"], "--adhesion"),
    (["--threads", "0"], "--threads must be an integer in [1, 256] (got 0)"),
    (["--threads", "-1"], "--threads must be an integer in [1, 256] (got -1)"),
    (["--stretch", "x"], "error: Invalid value for '--stretch'"),
    # each material's parameter with it, and only with it, in its range
    (["--material", "rubber"], "--material"),
    (["--material", "compressible-neo-hookean"], "--bulk-modulus"),
    (["--material", "compressible-neo-hookean", "--bulk-modulus", "0.5"], "--bulk-modulus"),
    (["--bulk-modulus", "10"], "--bulk-modulus"),
    (["--material", "mooney-rivlin", "--mooney-fraction", "1"], "--mooney-fraction"),
    (["--mooney-fraction", "0.2"], "--mooney-fraction"),
    (["--material", "gent"], "--gent-jm"),
])
def test_bad_input_is_one_line_error(usage_error, args, name):
    usage_error("fold", args, name)
