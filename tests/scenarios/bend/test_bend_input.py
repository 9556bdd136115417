"""``crease bend``: bad input is a one-line error and a non-zero exit, and leaves no summary."""


import pytest

@pytest.mark.parametrize("args, name", [
    (["--fold-lengths", "0.01", "0.2", "4"], "--fold-lengths STOP"),
    (["--fold-lengths", "0", "0.01", "4"], "--fold-lengths START"),
    (["--fold-lengths", "0.01", "0.005", "1"], "--fold-lengths N"),
    (["--fold-lengths", "0.01", "0.01", "4"], "--fold-lengths START and STOP"),
    (["--half-length", "0.1"], "--half-length"),
    (["--cusp-size", "0.5"], "--cusp-size"),
    (["--material", "gent"], "--gent-jm"),
    (["--bulk-modulus", "10"], "--bulk-modulus"),
    (["--half-length", "x"], "error: Invalid value for '--half-length'"),
])
def test_bad_input_is_one_line_error(usage_error, args, name):
    usage_error("bend", args, name)
