"""``crease fold`` on its default, as a user runs it: the command line, twice (--threads 1 and 2).

The default is the paper's Fig. 4 block, L = H/320: seeding at X_C = 0.05 H, the K = 0 solve, the secant
in the fold length with rescaling down to X_C = 0.0036 H, and the refinement of C and T to 1e-6 X_C.
Published numbers it is held against: the crease vanishes at lambda_0 = 0.6474 (the Maxwell stretch of a
small crease, 0.646-0.65: Hong, Zhao & Suo 2009), so L = H/320 sits just below it; the cusp is
y ~ x^(2/3) and the contact traction ~ s^(1/2) (paper, Fig. 4).
"""


import pytest

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def default_runs(fold_default_runs):
    return {threads: summary for threads, (_, summary) in fold_default_runs.items()}


def test_default_fold_converges_to_the_fig4_crease(default_runs):
    s = default_runs[2]
    assert s["fold_length"] == pytest.approx(1.0 / 320.0, rel=1e-3)
    # lambda of the L = H/320 crease: just below lambda_0 = 0.6474 (L^2 ~ lambda_0 - lambda)
    assert s["stretch"] == pytest.approx(0.6473, abs=1e-4)
    assert s["fits"]["cusp"]["exponent"] == pytest.approx(2.0 / 3.0, rel=0.01)
    assert s["fits"]["cusp"]["decades"] >= 5.0
    assert s["fits"]["traction"]["exponent"] == pytest.approx(0.5, rel=0.03)
    assert s["contact"]["max_penetration"] < 1e-12
    # a small surface tension shifts lambda by -A gamma/(mu L), A -> 0.070 on short creases (docs/adhesion.md)
    assert s["surface_tension"]["A"] == pytest.approx(0.070, rel=0.03)


def test_the_last_solve_converged_with_full_newton_steps(default_runs):
    last = default_runs[2]["last_solve"]
    assert last["converged_by"] == "tolerance"
    assert last["history"][-1]["merit"] <= 1e-12
    assert all(h["damping"] == 1.0 for h in last["history"][1:])


def test_results_do_not_depend_on_the_thread_count(default_runs):
    one, two = default_runs[1], default_runs[2]
    assert abs(one["stretch"] - two["stretch"]) < 1e-8
    assert abs(one["fold_length"] - two["fold_length"]) < 1e-8
    assert one["contact"]["active_vertices"] == two["contact"]["active_vertices"]
    assert one["mesh"]["dofs"] == two["mesh"]["dofs"]
