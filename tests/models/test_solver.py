"""Tests of the batched Newton (trackcalc.models.solver) and of the wheeled solve's parts.

The first group runs :func:`batched_newton` and :func:`fd_jacobian` on small
systems with known roots (coupled quadratics, one per "slip"), written
here, independently of the track models: convergence to the root, the
damped step where plain Newton diverges, backward differences at the edge
of the domain, a supplied Jacobian, and the errors.

The second group takes :class:`WheeledProblem` apart: its validity masks,
the load-centre and wheel-load formulas of MODEL-NOTES written out here,
the start, each residual method at a state returned by the solver, fixed
against free tilt, and the error messages (which slip, which equation).

Tolerances.  The solver stops at a relative residual of 1e-12 and refuses
above 1e-9: residuals of solved states are held to 1e-9, roots of the
made-up systems (residuals of order one) to 1e-10.  Formulas evaluated on
the same numbers are round-off: 1e-12.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from trackcalc import InputError, SolverError
from trackcalc.equations.profiles import flexible_geometry_valid
from trackcalc.models import wheeled
from trackcalc.models.solver import batched_newton, fd_jacobian, newton_steps
from trackcalc.models.wheeled import (
    EQUATIONS,
    WheeledProblem,
    solve_fixed_tilt,
    solve_free_tilt,
    solve_wheeled,
)

SLIPS = np.array([0.0, 0.05, 0.1, 0.2, 0.4, 0.7, 1.0])


# ------------------------------------------------------------------ made-up systems

class Quadratics:
    """Per system k, unknowns (a, b, F) with the root (a_k, b_k, a_k + b_k):

    ``a^2 + b = a_k^2 + b_k``, ``a b = a_k b_k`` (``integrate`` sees only a, b)
    and ``F = a + b`` (``residuals`` alone).  ``bound`` limits the domain to
    ``a < bound``; the calls of ``integrate`` are counted.
    """

    def __init__(self, a, b, bound=np.inf):
        self.a, self.b, self.bound = np.asarray(a, float), np.asarray(b, float), bound
        self.calls = 0
        self.rows = 0

    def root(self):
        return np.column_stack([self.a, self.b, self.a + self.b])

    def integrate(self, z, idx):
        assert z.shape == (len(idx), 2)  # never the last unknown
        self.calls += 1
        self.rows += len(z)
        ok = z[:, 0] < self.bound
        E = np.column_stack([z[:, 0] ** 2 + z[:, 1], z[:, 0] * z[:, 1]])
        return np.where(ok[:, None], E, np.nan), ok

    def residuals(self, E, y, idx):
        a, b = self.a[idx], self.b[idx]
        return np.column_stack([E[:, 0] - (a**2 + b), E[:, 1] - a * b,
                                y[:, 2] - (y[:, 0] + y[:, 1])])

    def jacobian(self, y):
        a, b = y[:, 0], y[:, 1]
        J = np.zeros((len(y), 3, 3))
        J[:, 0, 0], J[:, 0, 1] = 2 * a, 1.0
        J[:, 1, 0], J[:, 1, 1] = b, a
        J[:, 2, 0], J[:, 2, 1], J[:, 2, 2] = -1.0, -1.0, 1.0
        return J

    def solve(self, y0, **kw):
        return batched_newton(self.integrate, self.residuals, y0, np.ones(3), "test system",
                              np.linspace(0.0, 1.0, len(y0)), **kw)


def test_newton_finds_the_roots_of_batched_quadratics():
    sys = Quadratics(a=[1.0, 2.0, 0.5, 3.0, 1.5], b=[0.5, 1.0, 2.0, 0.2, 1.5])
    y0 = sys.root() * 1.2 + 0.1
    y, J = batched_newton(sys.integrate, sys.residuals, y0, np.ones(3), "test system",
                          np.linspace(0.0, 1.0, 5))
    np.testing.assert_allclose(y, sys.root(), rtol=1e-10)
    R = sys.residuals(sys.integrate(y[:, :2], np.arange(5))[0], y, np.arange(5))
    assert np.max(np.abs(R)) <= 1e-12
    # the Jacobian kept (chord steps) is the difference quotient at an
    # iterate near the root
    np.testing.assert_allclose(J, sys.jacobian(y), rtol=0.05, atol=1e-6)
    # the start is not modified: the same expression on the same numbers, exact
    np.testing.assert_array_equal(y0, sys.root() * 1.2 + 0.1)


def test_newton_leaves_converged_systems_alone():
    sys = Quadratics(a=[1.0, 2.0], b=[0.5, 1.0])
    y0 = sys.root()
    y0[1] += 0.05
    y, J = sys.solve(y0)
    np.testing.assert_array_equal(y[0], sys.root()[0])  # left alone: the start's own bits
    assert np.isnan(J[0]).all() and np.isfinite(J[1]).all()
    np.testing.assert_allclose(y[1], sys.root()[1], rtol=1e-10)


def test_fd_jacobian_columns():
    # sinkage columns from one stacked call of integrate (2 k states), the
    # last column from residuals alone
    sys = Quadratics(a=[1.0, 2.0, 3.0], b=[0.5, 1.0, 2.0])
    y = sys.root() + 0.01
    idx = np.arange(3)
    E, _ = sys.integrate(y[:, :2], idx)
    R = sys.residuals(E, y, idx)
    sys.calls = sys.rows = 0
    J = fd_jacobian(sys.integrate, sys.residuals, y, E, R, idx, 1e-7 * np.ones(3), "t", SLIPS)
    assert (sys.calls, sys.rows) == (1, 6)
    np.testing.assert_allclose(J, sys.jacobian(y), rtol=1e-6, atol=1e-6)


def test_fd_jacobian_steps_back_at_the_edge_of_the_domain():
    # a within 1e-8 below the edge of the domain: the forward step 1e-7
    # leaves it, the backward one gives the same derivative
    sys = Quadratics(a=[1.0], b=[0.5], bound=1.0 + 1e-8)
    y = sys.root()
    idx = np.arange(1)
    E, _ = sys.integrate(y[:, :2], idx)
    R = sys.residuals(E, y, idx)
    sys.calls = 0
    J = fd_jacobian(sys.integrate, sys.residuals, y, E, R, idx, 1e-7 * np.ones(3), "t", SLIPS)
    np.testing.assert_allclose(J, sys.jacobian(y), rtol=1e-6, atol=1e-6)
    assert sys.calls == 2  # the stacked forward states, then the one backward


def test_newton_converges_at_the_edge_of_the_domain():
    # (a regular root: the Jacobian's determinant 2 a^2 - b is not zero)
    sys = Quadratics(a=[1.0, 1.0], b=[0.5, 0.3], bound=1.0 + 1e-8)
    y0 = sys.root() - 0.05
    y, _ = sys.solve(y0)
    np.testing.assert_allclose(y, sys.root(), rtol=1e-10)


def test_newton_damps_a_diverging_step():
    # arctan(a) = 0 from a = 3: the plain Newton step overshoots to -28 and
    # diverges; halved steps converge to 0
    def integrate(z, idx):
        return np.arctan(z), np.ones(len(z), dtype=bool)

    def residuals(E, y, idx):
        return np.column_stack([E[:, 0], y[:, 1] - 1.0])

    y, _ = batched_newton(integrate, residuals, np.array([[3.0, 0.0], [-2.0, 5.0]]),
                          np.ones(2), "arctan", np.array([0.1, 0.2]))
    np.testing.assert_allclose(y, [[0.0, 1.0], [0.0, 1.0]], atol=1e-12)


def test_newton_takes_a_supplied_jacobian():
    sys = Quadratics(a=[1.0, 2.0, 0.5], b=[0.5, 1.0, 2.0])
    y0 = sys.root() * 1.05
    y_fd, _ = sys.solve(y0.copy())
    calls_fd = sys.calls
    sys.calls = 0
    y_jac, _ = sys.solve(y0.copy(), jac=sys.jacobian(sys.root()))
    np.testing.assert_allclose(y_jac, sys.root(), rtol=1e-10)
    np.testing.assert_allclose(y_jac, y_fd, rtol=1e-10)
    assert sys.calls < calls_fd  # chord steps on the given Jacobian


def test_newton_error_for_an_invalid_start():
    sys = Quadratics(a=[1.0, 1.0], b=[0.5, 0.5], bound=1.5)
    y0 = sys.root()
    y0[1, 0] = 2.0
    with pytest.raises(SolverError, match=r"^test system: no valid starting state at slip = 1$"):
        sys.solve(y0)


def test_newton_error_names_the_slip_and_the_equation():
    # the first system has no root (a^2 = -1; its residual a^2 + 1 is at
    # least 1), the second has one (a^2 = 2)
    def integrate(z, idx):
        return z[:, :1] ** 2, np.ones(len(z), dtype=bool)

    def residuals(E, y, idx):
        target = np.array([-1.0, 2.0])[idx]
        return np.column_stack([E[:, 0] - target, y[:, 1] - y[:, 0]])

    with pytest.raises(SolverError, match=r"^squares: no equilibrium found at slip = 0\.3: "
                       r"the square stays out of balance \(relative residual 1"):
        batched_newton(integrate, residuals, np.array([[1.0, 0.0], [1.0, 0.0]]), np.ones(2),
                       "squares", np.array([0.3, 0.6]), equations=("the square", "the pull"))
    with pytest.raises(SolverError, match=r"slip = 0\.3: residual 0 stays out of balance") as info:
        batched_newton(integrate, residuals, np.array([[1.0, 0.0], [1.0, 0.0]]), np.ones(2),
                       "squares", np.array([0.3, 0.6]))
    assert info.value.slips == (0.3,)  # the slips that failed, for sweep_models


def test_a_singular_jacobian_is_a_named_error_not_a_linalg_error():
    # issue 17: c_a = 1e30 made the rigid track's Jacobian singular and numpy's LinAlgError
    # reached the user.  Here a system whose residual does not depend on its unknown (J = 0)
    # beside one that solves: the first ends as a SolverError naming its slip
    def integrate(z, idx):
        return z[:, :1] ** 2, np.ones(len(z), dtype=bool)

    def residuals(E, y, idx):
        flat = np.where(idx == 0, 1.0, E[:, 0] - 4.0)  # slip 0.1: no dependence on a at all
        return np.column_stack([flat, y[:, 1]])

    with pytest.raises(SolverError, match=r"^flat: no equilibrium found at slip = 0\.1") as info:
        batched_newton(integrate, residuals, np.array([[1.0, 0.0], [1.0, 0.0]]), np.ones(2),
                       "flat", np.array([0.1, 0.2]))
    assert info.value.slips == (0.1,)


def test_newton_steps_of_a_singular_system_are_nan_and_the_others_solved():
    J = np.array([[[2.0, 1.0], [0.0, 4.0]], [[1.0, 2.0], [2.0, 4.0]], [[1.0, 0.0], [0.0, 1.0]]])
    R = np.array([[3.0, 4.0], [1.0, 1.0], [5.0, 6.0]])
    steps = newton_steps(J, R)
    assert np.isnan(steps[1]).all()
    # the regular ones as numpy solves them one by one (the same LAPACK call: round-off)
    for k in (0, 2):
        np.testing.assert_allclose(steps[k], np.linalg.solve(J[k], R[k]), rtol=1e-15)


def test_fd_jacobian_error_where_no_step_stays_in_the_geometry():
    # a domain that is a single value of a: both the forward and the
    # backward step leave it
    def integrate(z, idx):
        ok = np.abs(z[:, 0] - 1.0) < 1e-9
        return np.where(ok[:, None], z[:, :1], np.nan), ok

    def residuals(E, y, idx):
        return np.column_stack([E[:, 0] - 1.0, y[:, 1] - 3.0])

    with pytest.raises(SolverError, match=r"^pin: the solution leaves the model's geometry "
                       r"at slip = 0\.7$"):
        batched_newton(integrate, residuals, np.array([[1.0, 0.0]]), np.ones(2), "pin",
                       np.array([0.7]))


# ------------------------------------------------------------------ WheeledProblem: parts

REAR_HEAVY = {"vehicle__cg_ahead": -0.1, "vehicle__drawbar_height": 0.4}
FRONT_HEAVY = {"vehicle__cg_ahead": 0.3, "vehicle__drawbar_height": 0.0}


def test_the_problem_holds_its_case(case):
    p = WheeledProblem(case, SLIPS, "rigid")
    assert p.rigid and p.mode == "equilibrium" and p.tilt_is_free
    # the case's numbers, held without arithmetic: exact
    assert p.lever == case.track.contact_length
    np.testing.assert_array_equal(p.slip, SLIPS)
    np.testing.assert_array_equal(p.scale, [p.zs, p.zs, case.track_load])
    q = WheeledProblem(case.replace(track__tilt="2 deg"), [0.1], "flexible", "equilibrium")
    assert not q.rigid and not q.tilt_is_free and q.lever == case.track.wheel_spacing
    assert q.fixed_tilt == pytest.approx(math.sin(math.radians(2.0)), rel=1e-15)
    assert not WheeledProblem(case, [0.1], "rigid", "chapter").tilt_is_free
    assert WheeledProblem(case, 0.3, "rigid").slip.shape == (1,)


def test_problem_input_errors(case):
    with pytest.raises(InputError, match="sinkage = 'wet' is not one of"):
        WheeledProblem(case, SLIPS, "rigid", "wet")
    with pytest.raises(InputError, match="model = 'tank' is not one of rigid, flexible"):
        WheeledProblem(case, SLIPS, "tank")
    with pytest.raises(InputError, match="slip"):
        WheeledProblem(case, [0.1, 1.5], "rigid")
    with pytest.raises(InputError, match="too close"):
        WheeledProblem(case.replace(track__wheel_spacing=0.5), SLIPS, "flexible")
    with pytest.raises(InputError, match="cg_ahead = 0.7 m puts the centre of gravity beyond"):
        WheeledProblem(case.replace(vehicle__cg_ahead=0.7), SLIPS, "rigid")


def test_rigid_validity_mask(case):
    p = WheeledProblem(case, SLIPS, "rigid")
    L = case.track.contact_length
    z = np.array([
        [0.01, 0.02],       # tilted, in the soil
        [-0.01, 0.02],      # front end lifted: still a contact
        [0.01, 0.0],        # rear end on the surface: no contact
        [0.01, -0.01],
        [0.0, L],           # |z_r - z_f| = L: no such tilt
        [-L, 0.001],
        [np.nan, 0.02],
        [0.01, np.inf],
    ])
    assert p.valid(z).tolist() == [True, True, False, False, False, False, False, False]


def test_flexible_validity_mask(case):
    p = WheeledProblem(case, SLIPS, "flexible")
    tr = case.track
    r = tr.wheel_radius
    z = np.array([[0.01, 0.02], [0.02, 0.01], [0.0, 0.02], [0.01, r], [0.5 * r, 0.9 * r],
                  [np.nan, 0.01], [1e-4, 0.2]])
    expected = flexible_geometry_valid(z[:, 0], z[:, 1], r, tr.wheel_spacing, tr.exit_rule,
                                       tr.exit_ratio, tr.okello_C) & np.isfinite(z).all(axis=1)
    np.testing.assert_array_equal(p.valid(z), expected)
    assert p.valid(z)[:4].tolist() == [True, True, False, False]
    assert not p.valid(z)[5]


def test_integrate_marks_invalid_states(case):
    p = WheeledProblem(case, SLIPS, "rigid")
    z = np.array([[0.001, 0.004], [0.01, -0.01], [0.002, 0.002]])
    E, ok = p.integrate(z, np.array([1, 2, 3]))
    assert ok.tolist() == [True, False, True]
    assert np.isnan(E[1]).all() and np.isfinite(E[[0, 2]]).all()
    out = p.state(z[[0, 2]], np.array([1, 3]))[0]
    # integrate calls state on exactly these rows and slips: the same call, exact
    np.testing.assert_array_equal(E[[0, 2]], np.column_stack(
        [out["drawbar_pull"], out["vertical_force"], out["centre_of_pressure"]]))


@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_load_centre_formula(case, model):
    # MODEL-NOTES: (L/2 - e) cos(beta) + F h / W_t behind the reference point
    c = case.replace(**REAR_HEAVY)
    p = WheeledProblem(c, [0.1, 0.2], model)
    L = p.lever
    e, h, Wt = c.vehicle.cg_ahead, c.vehicle.drawbar_height, c.track_load
    beta = math.radians(3.0)
    y = np.array([[0.01, 0.01 + L * math.sin(beta), 5000.0], [0.02, 0.02, -800.0]])
    expected = [(L / 2 - e) * math.cos(beta) + 5000.0 * h / Wt, L / 2 - e - 800.0 * h / Wt]
    np.testing.assert_allclose(p.load_centre(y), expected, rtol=1e-12)


def test_wheel_loads_formula(case):
    c = case.replace(**REAR_HEAVY)
    p = WheeledProblem(c, [0.1], "flexible")
    e, h, lw, Wt = c.vehicle.cg_ahead, c.vehicle.drawbar_height, c.track.wheel_spacing, \
        c.track_load
    F = np.array([0.0, 3000.0])
    Wf, Wr = p.wheel_loads(F)
    np.testing.assert_allclose(Wf, Wt * (0.5 + e / lw) - F * h / lw, rtol=1e-12)
    np.testing.assert_allclose(Wr, Wt * (0.5 - e / lw) + F * h / lw, rtol=1e-12)
    np.testing.assert_allclose(Wf + Wr, Wt, rtol=1e-12)


def test_chapter_targets(case):
    flex = WheeledProblem(case, [0.1], "flexible", "chapter")
    rigid = WheeledProblem(case, [0.1], "rigid", "chapter")
    F = np.array([0.0, 4000.0])
    zf, zr = flex.chapter_wheel_sinkages(F)
    # front-heavy at F = 0: the rear sinks like the front (np.maximum hands the rear the
    # front's load, in the same place of the same call, so the same bits)
    assert zf[0] == zr[0]
    assert zr[1] > zf[1]  # the weight transfer makes the rear the heavier
    # chapter_targets is chapter_wheel_sinkages on the same F, and the rigid front target
    # the same call for the same case: exact
    np.testing.assert_array_equal(flex.chapter_targets(F), (zf, zr))
    # the rigid plate follows the line of wheel centres
    z1, z2 = rigid.chapter_targets(F)
    np.testing.assert_array_equal(z1, zf)
    np.testing.assert_allclose(z2, zf + case.track.contact_length * (zr - zf)
                               / case.track.wheel_spacing, rtol=1e-12)
    # a fixed tilt replaces eq. 4.20
    fixed = WheeledProblem(case.replace(track__tilt="2 deg"), [0.1], "flexible", "chapter")
    z1, z2 = fixed.chapter_targets(F)
    np.testing.assert_allclose(z2 - z1, case.track.wheel_spacing * math.sin(math.radians(2)),
                               rtol=1e-12)
    # a pull that would unload the front wheels gives no target
    assert np.isnan(flex.chapter_targets(np.array([1e6]))).all()


def test_rigid_start_carries_the_load(case):
    # the level rigid track at Bekker's sinkage under W_t/(b L) carries W_t
    p = WheeledProblem(case, SLIPS, "rigid")
    y0 = p.start()
    assert y0.shape == (SLIPS.size, 3)
    # z0 copied into the start, and an exact zero pull
    np.testing.assert_array_equal(y0[:, 0], p.z0)
    np.testing.assert_array_equal(y0[:, 1], p.z0)
    np.testing.assert_array_equal(y0[:, 2], 0.0)
    E, ok = p.integrate(y0[:, :2], np.arange(SLIPS.size))
    assert ok.all()
    np.testing.assert_allclose(p.vertical_residual(E), 0.0, atol=1e-12)


def test_flexible_start_carries_the_load_at_zero_slip(case):
    p = WheeledProblem(case, SLIPS, "flexible")
    y0 = p.start()
    E, _ = p.integrate(y0[:1, :2], np.array([0]))
    np.testing.assert_allclose(p.vertical_residual(E), 0.0, atol=1e-9)


def test_chapter_start_is_eq_4_19_at_zero_pull(case):
    p = WheeledProblem(case, SLIPS, "flexible", "chapter")
    zf, _ = p.chapter_wheel_sinkages(np.zeros(1))
    # start() makes this very call (F = np.zeros(1)) and copies its result: exact
    np.testing.assert_array_equal(p.start()[:, :2], zf[0])


# ------------------------------------------------------------------ residuals at solutions

def solved(problem):
    y = solve_free_tilt(problem) if problem.tilt_is_free else solve_fixed_tilt(problem)
    idx = np.arange(problem.slip.size)
    return y, problem.integrate(y[:, :2], idx)[0], idx


@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_residual_methods_vanish_at_the_free_tilt_solution(case, model):
    p = WheeledProblem(case.replace(**REAR_HEAVY), SLIPS, model)
    y, E, idx = solved(p)
    assert np.all(np.abs(p.vertical_residual(E)) <= 1e-9)
    assert np.all(np.abs(p.weight_transfer_residual(E, y)) <= 1e-9)
    tilted = y[:, 1] > y[:, 0]
    assert tilted.any()
    assert np.all(np.abs(p.moment_residual(E, y)[tilted]) <= 1e-9)
    assert np.all(np.abs(p.tilt_residual(y)[~tilted]) <= 1e-9)
    assert not p.wrong_tilt(y, tilted).any()
    # the residuals the solver used, column by column: residuals() calls these very
    # methods on the same arrays, so exact
    R = p.residuals(E, y, idx)
    np.testing.assert_array_equal(R[:, 0], p.vertical_residual(E))
    np.testing.assert_array_equal(R[:, 1], p.moment_residual(E, y))
    np.testing.assert_array_equal(R[:, 2], p.weight_transfer_residual(E, y))
    np.testing.assert_array_equal(p.residuals(E, y, idx, level=True)[:, 1], p.tilt_residual(y))


@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_front_heavy_stays_level_and_leaves_the_moment(case, model):
    p = WheeledProblem(case.replace(**FRONT_HEAVY), SLIPS[:3], model)
    y, E, _ = solved(p)
    # level to the solver's tolerance: the tilt residual (z_2 - z_1)/z_s is solved to 1e-12
    np.testing.assert_allclose(y[:, 1], y[:, 0], rtol=0, atol=1e-12 * p.zs)
    assert np.all(p.rear_heaviness(y, np.arange(3)) <= 0)
    assert np.all(np.abs(p.moment_residual(E, y)) > 1e-3)  # the moment stays unbalanced
    assert np.all(np.abs(p.vertical_residual(E)) <= 1e-9)
    # a freed tilt there would come out nose down: wrong_tilt says so
    assert p.wrong_tilt(y, np.zeros(3, dtype=bool)).sum() == 0
    nose_down = y.copy()
    nose_down[:, 1] -= 1e-4
    assert p.wrong_tilt(nose_down, np.ones(3, dtype=bool)).all()


def test_wrong_tilt_flags_a_rear_heavy_level_track(case):
    p = WheeledProblem(case.replace(**REAR_HEAVY), SLIPS[:2], "rigid")
    y = p.solve_batch(p.start(), level=True)  # held level although rear-heavy
    assert np.all(p.rear_heaviness(y, np.arange(2)) > 0)
    assert p.wrong_tilt(y, np.zeros(2, dtype=bool)).all()


@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_chapter_residuals_vanish_at_the_solution(case, model):
    p = WheeledProblem(case, SLIPS[:4], model, "chapter")
    y, E, idx = solved(p)
    assert np.all(np.abs(p.chapter_residuals(y)) <= 1e-9)
    assert np.all(np.abs(p.weight_transfer_residual(E, y)) <= 1e-9)
    # residuals() calls chapter_residuals on the same y: exact
    np.testing.assert_array_equal(p.residuals(E, y, idx)[:, :2], p.chapter_residuals(y))
    z1, z2 = p.chapter_targets(y[:, 2])
    np.testing.assert_allclose(y[:, 0], z1, rtol=1e-9)
    np.testing.assert_allclose(y[:, 1], z2, rtol=1e-9)


@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_fixed_tilt_at_the_free_solution_gives_the_free_solution(case, model):
    # free tilt first; then the tilt it found, fixed by the case: only the
    # level is solved, and the moment balances by itself
    c = case.replace(**REAR_HEAVY)
    free = WheeledProblem(c, [0.3], model)
    y_free, _, _ = solved(free)
    tilt = math.degrees(math.asin((y_free[0, 1] - y_free[0, 0]) / free.lever))
    assert tilt > 0
    fixed = WheeledProblem(c.replace(track__tilt=tilt), [0.3], model)
    assert not fixed.tilt_is_free
    y, E, idx = solved(fixed)
    np.testing.assert_allclose(y, y_free, rtol=1e-7)
    assert np.all(np.abs(fixed.tilt_residual(y, fixed.fixed_tilt)) <= 1e-9)
    assert np.all(np.abs(fixed.moment_residual(E, y)) <= 1e-6)
    # residuals() calls tilt_residual on the same y and tilt: exact
    np.testing.assert_array_equal(fixed.residuals(E, y, idx)[:, 1],
                                  fixed.tilt_residual(y, fixed.fixed_tilt))


def test_solve_batch_solves_only_the_selection(case):
    p = WheeledProblem(case, SLIPS, "rigid")
    y0 = p.start()
    sel = np.zeros(SLIPS.size, dtype=bool)
    sel[[1, 4]] = True
    y = p.solve_batch(y0, sel=sel, level=True)
    np.testing.assert_array_equal(y[~sel], y0[~sel])  # not touched: the start's own bits
    E, _ = p.integrate(y[sel, :2], np.flatnonzero(sel))
    assert np.all(np.abs(p.residuals(E, y[sel], np.flatnonzero(sel), level=True)) <= 1e-9)


@pytest.mark.parametrize("model", ["rigid", "flexible"])
def test_solve_wheeled_is_the_problem_solved(case, model):
    c = case.replace(**REAR_HEAVY)
    out, prof, pressure = solve_wheeled(c, SLIPS, model)
    p = WheeledProblem(c, SLIPS, model)
    y, _, _ = solved(p)
    ref, _, ref_p = p.result(y)
    # solve_wheeled runs these very steps (the problem, its solve, result) on sorted slips
    # in this process: bit-identical by construction
    assert set(out) == set(ref)
    for key in out:
        np.testing.assert_array_equal(out[key], ref[key], err_msg=key)
    np.testing.assert_array_equal(pressure, ref_p)
    np.testing.assert_array_equal(out["front_sinkage"], y[:, 0])
    np.testing.assert_allclose(out["vertical_residual"], out["vertical_force"] - c.track_load,
                               rtol=1e-12)


# ------------------------------------------------------------------ named failures

def test_fixed_tilt_without_equilibrium_names_slip_and_equation(case):
    # test_wheeled_models.test_fixed_tilt_without_equilibrium: the flexible
    # track held 2 deg rear-down carries more than its load at any sinkage
    with pytest.raises(SolverError, match=r"^flexible track \(equilibrium sinkage\): no "
                       r"equilibrium found at slip = 0: the vertical force or the front "
                       r"sinkage stays out of balance \(relative residual [0-9.]+\); the load, "
                       r"the weight transfer or the geometry may be outside what the model "
                       r"can carry$"):
        solve_wheeled(case.replace(track__tilt="2 deg"), np.array([0.0, 0.2]), "flexible")


def test_chapter_tipping_names_the_moment(case):
    # test_wheeled_models.test_chapter_mode_tipping: the pull would unload
    # the front wheels, the rear sinkage target is NaN
    with pytest.raises(SolverError, match=r"^rigid track \(chapter sinkage\): no equilibrium "
                       r"found at slip = 0\.05: the moment or the tilt stays out of balance"):
        solve_wheeled(case.replace(track__pretension=9219.0), np.array([0.0, 0.05]), "rigid",
                      "chapter")


def test_equation_names_follow_the_residual_columns():
    assert EQUATIONS == ("the vertical force or the front sinkage", "the moment or the tilt",
                         "the weight transfer")


def test_a_tilt_choice_refuted_twice_is_a_named_error(case, monkeypatch):
    p = WheeledProblem(case.replace(**REAR_HEAVY), SLIPS[:3], "rigid")
    rounds = []

    def refute_slip_one(y, tilt):
        rounds.append(tilt.copy())
        wrong = np.zeros(tilt.size, dtype=bool)
        wrong[1] = True
        return wrong

    monkeypatch.setattr(p, "wrong_tilt", refute_slip_one)
    with pytest.raises(SolverError, match=r"^rigid track \(equilibrium sinkage\): no consistent "
                       r"tilt \(level or rear-down\) at slip = 0\.05$"):
        solve_free_tilt(p)
    # two rounds, the second with slip 1's choice switched
    assert len(rounds) == 2
    np.testing.assert_array_equal(rounds[1], rounds[0] ^ [False, True, False])


def test_a_wrong_prediction_is_corrected_in_the_second_round(case, monkeypatch):
    # the prediction from the nine level slips is made to say "stay level"
    # on a rear-heavy case: the first round solves every slip level, the
    # check finds them rear-heavy, and the second round frees their tilt,
    # reaching the solution of the right prediction
    c = case.replace(**REAR_HEAVY)
    right = solve_free_tilt(WheeledProblem(c, SLIPS[:4], "rigid"))
    assert np.all(right[:, 1] > right[:, 0])
    p = WheeledProblem(c, SLIPS[:4], "rigid")
    real_heaviness, real_wrong = p.rear_heaviness, p.wrong_tilt
    calls, rounds = [], []

    def front_heavy_at_first(y, idx):
        calls.append(idx)
        gap = real_heaviness(y, idx)
        return -np.abs(gap) if len(calls) == 1 else gap

    def wrong_tilt(y, tilt):
        rounds.append(tilt.copy())
        return real_wrong(y, tilt)

    monkeypatch.setattr(p, "rear_heaviness", front_heavy_at_first)
    monkeypatch.setattr(p, "wrong_tilt", wrong_tilt)
    y = solve_free_tilt(p)
    assert [r.tolist() for r in rounds] == [[False] * 4, [True] * 4]
    np.testing.assert_allclose(y, right, rtol=1e-8)


def test_an_invalid_start_lets_the_geometry_speak(case, monkeypatch):
    # a start the model has no geometry for: the geometry's own error first
    # (here: sinkage deeper than the wheel), else a SolverError
    p = WheeledProblem(case, SLIPS[:2], "flexible")
    p.z0 = 2.0 * case.track.wheel_radius
    with pytest.raises(InputError, match="deeper than the wheel radius"):
        p.start()
    monkeypatch.setattr(p, "state", lambda z, idx: None)
    with pytest.raises(SolverError, match=r"no valid starting state \(sinkage 0\.6 m\)"):
        p.start()


def test_the_rule_is_looked_up_when_the_problem_is_built(case, monkeypatch):
    # test_wheeled_models.test_refined_discretisation_changes_nothing
    # replaces wheeled._profile_rule: the problem must use the module's name
    seen = []
    real = wheeled._profile_rule

    def spy(c, length, both=False):
        seen.append((length, both))
        return real(c, length, both)

    monkeypatch.setattr(wheeled, "_profile_rule", spy)
    WheeledProblem(case, [0.1], "rigid")
    WheeledProblem(case, [0.1], "flexible")
    assert seen == [(case.track.contact_length, False),
                    (0.5 * math.pi * case.track.wheel_radius, True)]
