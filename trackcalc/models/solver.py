"""Batched damped Newton for many small independent systems, one per slip.

The rigid and the flexible track (:mod:`.wheeled`) have three unknowns at
every slip, ``y = (z_1, z_2, F)``: two sinkages that shape the contact
[m] and the drawbar pull of one track [N].  Every slip is a separate
system of three equations, and a sweep has tens to hundreds of slips.
scipy has no solver for many independent small systems at once, and
solving them one slip at a time would cost the sweep (and the slider of
the interface) its speed, so :func:`batched_newton` solves all of them
together, each slip with its own step, Jacobian and line search.

The equations are split by cost.  ``integrate(z, idx)`` runs the contact
integration for the sinkages ``z`` (all but the last unknown) at the
slips ``idx``: it is the expensive part, and it is called once per step
for every slip still active.  ``residuals(E, y, idx)`` turns its results
``E`` and the unknowns into the residuals, and is cheap.  The last
unknown (the drawbar pull) enters only ``residuals``, so its column of the
Jacobian costs no integration.

The method, step by step:

- the Jacobian by forward differences, steps ``1e-7 * scale`` (the
  scales of the wheeled models are the starting sinkage ``z_0`` twice and
  the track load ``W_t``), taken backwards where the forward step leaves
  the model's geometry; the sinkage columns of all active slips in one
  stacked call of ``integrate``, the last column from ``residuals`` alone
  (:func:`fd_jacobian`);
- the Newton step, halved until the largest residual decreases (at most
  40 halvings);
- the Jacobian kept (a chord step) while each step shrinks the largest
  residual at least tenfold, and renewed otherwise, or after a step that
  had to be halved;
- convergence when the largest residual of a slip is at most ``tol``
  (``1e-12``; the residuals are relative, see :mod:`.wheeled`); a slip
  above ``max(tol, 1e-9)`` after ``maxiter`` steps raises
  :class:`~trackcalc.core.errors.SolverError` naming the slip and the
  equation that stays out of balance.

How the wheeled models use it (few slips first, interpolated starts, the
level-or-tilted choice) is told in :mod:`.wheeled`.
"""

from __future__ import annotations

import numpy as np

from ..core.errors import SolverError

__all__ = ["batched_newton", "fd_jacobian", "newton_steps"]


def batched_newton(integrate, residuals, y0, scale, what, slip, tol=1e-12, maxiter=60, jac=None,
                   equations=None):
    r"""Solve many small systems ``residuals(integrate(z), y) = 0`` at once, damped Newton.

    Parameters
    ----------
    integrate : callable
        ``integrate(z, idx) -> (E, ok)``: the contact integration for the
        sinkages ``z`` ``(k, q - 1)`` [m] (the first ``q - 1`` unknowns) at
        the systems ``idx`` ``(k,)`` (indices into ``y0``); returns its
        results ``E`` ``(k, e)`` (any units; NaN where not ``ok``) and the
        mask ``ok`` ``(k,)`` of the sinkages that have a geometry.
    residuals : callable
        ``residuals(E, y, idx) -> R``: the residuals ``(k, q)`` [-] of the
        systems ``idx`` from their integrated results ``E`` and their
        unknowns ``y`` ``(k, q)``; cheap, called once per Jacobian column.
        Non-finite residuals count as infinitely large.
    y0 : ndarray
        starting point ``(m, q)``, one row per system (for the wheeled
        models ``(z_1, z_2, F)`` [m, m, N])
    scale : ndarray
        typical size ``(q,)`` of each unknown (same units as ``y0``); the
        difference steps are ``1e-7 * scale``
    what : str
        the model, for error messages (e.g. ``"rigid track (equilibrium
        sinkage)"``)
    slip : ndarray
        the slip of each system ``(m,)`` [-], for error messages
    tol : float, default 1e-12
        a system is converged when its largest residual is at most ``tol``
        [-]
    maxiter : int, default 60
        Newton steps at most
    jac : ndarray, optional
        starting Jacobians ``(m, q, q)``; rows that are not all finite are
        taken by differences
    equations : sequence of str, optional
        what each residual measures, ``q`` names, for the error message of
        a system that does not converge; default ``"residual 0"``, ...

    Returns
    -------
    y : ndarray
        the solution ``(m, q)``
    J : ndarray
        the last Jacobian of each system ``(m, q, q)`` (NaN for a system
        that started converged)

    Raises
    ------
    SolverError
        if ``integrate`` rejects the starting point of a system, if a
        difference step leaves the geometry both ways, or if a system's
        largest residual stays above ``max(tol, 1e-9)``; the message names
        the slip (and the equation out of balance).

    Notes
    -----
    One step for the active systems (largest residual above ``tol``):

    .. math:: \Delta y = -J^{-1} R(y), \qquad
              y \leftarrow y + \lambda \Delta y, \quad
              \lambda = 1, \tfrac12, \tfrac14, \dots

    until :math:`\max|R|` decreases.  ``J`` is kept from step to step (a
    chord method) while each step shrinks :math:`\max|R|` at least tenfold;
    a weaker step, a halved one, or a singular ``J`` renews it by
    :func:`fd_jacobian`.

    Examples
    --------
    Four quadratics :math:`z^2 = c` (and :math:`F = 2z`), one per "slip":

    >>> c = np.array([1.0, 2.0, 4.0, 9.0])
    >>> def integrate(z, idx):
    ...     return z**2, np.ones(len(z), dtype=bool)
    >>> def residuals(E, y, idx):
    ...     return np.column_stack([E[:, 0] - c[idx], y[:, 1] - 2.0 * y[:, 0]])
    >>> y0 = np.ones((4, 2))
    >>> y, J = batched_newton(integrate, residuals, y0, np.ones(2), "squares", c)
    >>> np.round(y[:, 0], 10).tolist()
    [1.0, 1.4142135624, 2.0, 3.0]
    """
    # inf and NaN are part of the method (no geometry, no solution: an infinitely large
    # residual), so the arithmetic on them warns nobody; a system that keeps them fails
    # with a SolverError that names its slip
    with np.errstate(over="ignore", invalid="ignore", divide="ignore", under="ignore"):
        return _batched_newton(integrate, residuals, y0, scale, what, slip, tol, maxiter, jac,
                               equations)


def _batched_newton(integrate, residuals, y0, scale, what, slip, tol, maxiter, jac, equations):
    m = y0.shape[0]
    y = y0.copy()
    every = np.arange(m)
    E, ok = integrate(y[:, :-1], every)
    if not np.all(ok):
        bad = int(np.flatnonzero(~ok)[0])
        raise SolverError(f"{what}: no valid starting state at slip = {slip[bad]:.6g}",
                          slips=np.asarray(slip)[~ok])
    R = residuals(E, y, every)
    h = 1e-7 * scale
    q = y.shape[1]
    J = np.full((m, q, q), np.nan) if jac is None else np.array(jac, dtype=float)
    stale = ~np.isfinite(J).all(axis=(1, 2))  # the systems whose Jacobian must be renewed
    for _ in range(maxiter):
        norm = np.max(np.abs(R), axis=1)
        act = every[norm > tol]
        if act.size == 0:
            break
        fd = act[stale[act]]
        if fd.size:
            J[fd] = fd_jacobian(integrate, residuals, y[fd], E[fd], R[fd], fd, h, what, slip)
            stale[fd] = False
        k = act.size
        dy = -newton_steps(J[act], R[act])
        lam = np.ones(k)
        todo = np.isfinite(dy).all(axis=1)  # the systems still searching along their step
        stale[act[~todo]] = True
        for _halving in range(40):
            if not np.any(todo):
                break
            ii = act[todo]
            cand = y[ii] + lam[todo, None] * dy[todo]
            Ec, okc = integrate(cand[:, :-1], ii)
            Rc = np.full(cand.shape, np.inf)
            if np.any(okc):
                Rc[okc] = residuals(Ec[okc], cand[okc], ii[okc])
            new = np.max(np.abs(Rc), axis=1)
            better = okc & (new < norm[ii])
            good = ii[better]
            # a chord step that shrinks the residual less than tenfold renews J
            stale[good[new[better] > 0.1 * norm[good]]] = True
            y[good], E[good], R[good] = cand[better], Ec[better], Rc[better]
            sub = np.flatnonzero(todo)
            lam[sub[~better]] *= 0.5
            stale[ii[~better]] = True
            todo[sub[better]] = False
    norm = np.max(np.abs(R), axis=1)
    failed = ~(norm <= max(tol, 1e-9))  # NaN fails too
    if np.any(failed):
        bad = int(np.flatnonzero(failed)[0])
        worst = int(np.argmax(np.abs(R[bad])))
        part = f"residual {worst}" if equations is None else equations[worst]
        raise SolverError(f"{what}: no equilibrium found at slip = {slip[bad]:.6g}: "
                          f"{part} stays out of balance (relative residual "
                          f"{norm[bad]:.3g}); the load, the weight transfer or the geometry may "
                          "be outside what the model can carry", slips=np.asarray(slip)[failed])
    return y, J


def fd_jacobian(integrate, residuals, ya, Ea, Ra, idx, h, what, slip):
    """Forward-difference Jacobian of the residuals of the systems ``idx``.

    Parameters
    ----------
    integrate, residuals : callable
        as for :func:`batched_newton`
    ya : ndarray
        the unknowns ``(k, q)`` of the systems ``idx``
    Ea, Ra : ndarray
        ``integrate`` and ``residuals`` at ``ya``: ``(k, e)`` and ``(k, q)``
    idx : ndarray
        the systems ``(k,)`` (indices as passed to ``integrate``)
    h : ndarray
        the difference step of each unknown ``(q,)`` (units of the unknowns)
    what : str
        the model, for error messages
    slip : ndarray
        slip of every system [-], for error messages

    Returns
    -------
    J : ndarray
        ``(k, q, q)``, ``J[:, r, c]`` the derivative of residual r with
        respect to unknown c

    Raises
    ------
    SolverError
        if a sinkage step leaves the geometry both forwards and backwards.

    Notes
    -----
    The sinkage columns (all but the last) of all ``k`` systems in one
    stacked call of ``integrate`` on ``(q - 1) k`` states, each taken
    backwards (step ``-h``) where the forward state has no geometry; the
    last column (the drawbar pull, which ``integrate`` does not see) from
    ``residuals`` alone.
    """
    k = idx.size
    q = ya.shape[1]
    nz = q - 1
    J = np.empty((k, q, q))
    # sinkage columns: forward differences, backward where the step leaves the domain
    steps = np.concatenate([ya[:, :nz] + h[j] * np.eye(nz)[j] for j in range(nz)])
    idx2 = np.tile(idx, nz)
    Es, oks = integrate(steps, idx2)
    sign = np.where(oks, 1.0, -1.0)
    if not np.all(oks):
        back = ~oks
        shift = np.repeat(np.eye(nz) * h[:nz], k, axis=0)
        steps[back] -= 2.0 * shift[back]
        Es[back], okb = integrate(steps[back], idx2[back])
        if not np.all(okb):
            lost = idx[np.flatnonzero(back)[~okb] % k]
            raise SolverError(f"{what}: the solution leaves the model's geometry at slip = "
                              f"{slip[int(lost[0])]:.6g}", slips=np.asarray(slip)[lost])
    for j in range(nz):
        rows = slice(j * k, (j + 1) * k)
        yj = ya.copy()
        yj[:, j] += sign[rows] * h[j]
        J[:, :, j] = (residuals(Es[rows], yj, idx) - Ra) / (sign[rows, None] * h[j])
    yF = ya.copy()
    yF[:, nz] += h[nz]
    J[:, :, nz] = (residuals(Ea, yF, idx) - Ra) / h[nz]
    return J


def newton_steps(J, R):
    """The Newton steps :math:`J^{-1} R` of a stack of systems; NaN for a singular one.

    Parameters
    ----------
    J : ndarray
        Jacobians ``(k, q, q)``
    R : ndarray
        residuals ``(k, q)``

    Returns
    -------
    ndarray
        ``(k, q)``: the solution of each system, all NaN where its Jacobian
        is singular (:func:`batched_newton` then renews it, and a system
        whose Jacobian stays singular ends as one that does not converge)

    Examples
    --------
    >>> J = np.array([[[2.0, 0.0], [0.0, 4.0]], [[1.0, 1.0], [1.0, 1.0]]])
    >>> newton_steps(J, np.ones((2, 2))).tolist()
    [[0.5, 0.25], [nan, nan]]
    """
    try:
        return np.linalg.solve(J, R[..., None])[..., 0]
    except np.linalg.LinAlgError:  # one singular system fails the stack: solve them apart
        out = np.full(R.shape, np.nan)
        for k in range(R.shape[0]):
            try:
                out[k] = np.linalg.solve(J[k], R[k])
            except np.linalg.LinAlgError:
                pass
        return out
