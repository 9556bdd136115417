"""``crease stability``: bad input is a one-line error naming the option, exit 2, no summary."""


import pytest

@pytest.mark.parametrize("args, name", [
    (["--wavenumbers", "0", "1", "5"], "--wavenumbers START"),
    (["--wavenumbers", "0.1", "100", "5"], "--wavenumbers STOP"),
    (["--wavenumbers", "2", "1", "5"], "--wavenumbers START"),
    (["--wavenumbers", "0.1", "1", "1"], "--wavenumbers N"),
    (["--elements", "1"], "--elements"),
    (["--base", "axisym"], "--base"),
])
def test_bad_input_is_one_line_error(usage_error, args, name):
    usage_error("stability", args, name)
