"""Contact profiles of the rigid and flexible track, sampled for the integrator.

Each builder takes arrays of shape ``(m,)`` (one entry per slip or per
trial state of a solver) and returns a :class:`Profile` whose node arrays
have shape ``(m, N)``: arc length ``l`` and horizontal distance ``x`` from the
first point of contact, sinkage ``z``, slope ``theta`` (positive where the
track surface faces forward and down), quadrature weights ``w`` and the
weights ``wp`` for terms proportional to the pressure (Gauss–Jacobi where
the pressure vanishes at an end of contact,
:func:`trackcalc.equations.quadrature.graded_rule`).

Nodes cover only the parts of the track below the undisturbed surface, so
that where the flexible span lifts out of the soil there is neither pressure
nor friction.

Notes
-----
Range of validity.  The rigid track (Figure 4.3) is a flat plate of the
contact length tilted by beta >= 0, rear lower (in radians here, unlike the
degrees of :mod:`trackcalc.equations.geometry`); its front end may be lifted
out of the soil, but not the whole contact.  The flexible track (Figure 4.4)
runs on one front and one rear wheel per track (docs/model.md, D28), both
rigid, with a circular span between them; it needs wheel sinkages
0 < z < r, a non-negative rear entry angle and a positive chord between the
wheels (:func:`flexible_geometry_valid`).  Sinkage is measured from the
undisturbed, level surface; the pressure is Bekker's loading curve at the
local sinkage everywhere, also where the soil unloads behind a wheel bottom
(its rebound enters only through the exit angle), and soil pushed ahead of
the track is not represented [1]_ [2]_ [3]_.

References
----------
.. [1] Chapter IV of the thesis, sections 4.4.2 and 4.4.3: Figures 4.3 and
   4.4, eqs. 4.10–4.18.
.. [2] Yu and du Plessis (1997), as cited in the chapter: the peak pressures
   observed under the front and rear wheels that led to the flexible model.
.. [3] Wong (1993), as cited in the chapter: the model of a steel track on
   road wheels that the segment-wise analysis follows.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core.errors import InputError
from ..core.parameters import EXIT_RULES
from .geometry import (
    entry_angle,
    exit_angle_karafiath,
    exit_angle_okello,
    exit_angle_ratio,
    mid_arc_chord,
    mid_arc_radius,
    rear_entry_angle,
    tilt_angle,
)

__all__ = ["Profile", "rigid_profile", "flexible_profile", "flexible_geometry_valid"]


@dataclass(frozen=True)
class Profile:
    """Nodes of a contact profile, shape ``(m, N)``, and per-state diagnostics ``(m,)``."""

    l: np.ndarray  # noqa: E741 - the chapter's arc length
    x: np.ndarray
    z: np.ndarray
    theta: np.ndarray
    w: np.ndarray
    wp: np.ndarray
    x_origin: np.ndarray  # horizontal position of the first contact in the model's frame [m]
    info: dict = field(default_factory=dict)


def _interval(start, length, rule, sing_start, sing_end):
    """Map the reference rule on [0, 1] to intervals (m,) -> nodes (m, N)."""
    t, w, w0, w1 = rule
    s = start[:, None] + length[:, None] * t
    ww = length[:, None] * w
    wp = length[:, None] * (w + sing_start[:, None] * (w0 - w) + sing_end[:, None] * (w1 - w))
    return s, ww, wp


def rigid_profile(front_sinkage, tilt, length, rule):
    r"""The flat rigid track tilted by beta (Figure 4.3).

    Parameters
    ----------
    front_sinkage : array_like
        sinkage of the front end of the contact, negative if it is lifted
        out of the soil [m]
    tilt : array_like
        tilt angle beta, rear lower, >= 0 [rad]
    length : float
        length of the rigid contact [m]
    rule : tuple
        reference rule ``graded_rule(levels, n)`` [-]

    Returns
    -------
    Profile
        with ``x_origin`` measured from the front end of the track

    Notes
    -----
    A point a distance u behind the front end is at sinkage
    :math:`z = z_{f} + u\sin\beta` and horizontal distance
    :math:`u\cos\beta`; contact starts at :math:`u_0 = \max(0, -z_f/\sin\beta)`.
    """
    zf = np.asarray(front_sinkage, dtype=float)
    b = np.asarray(tilt, dtype=float)
    s, c = np.sin(b), np.cos(b)
    lifted = zf < 0
    with np.errstate(divide="ignore", invalid="ignore"):
        u0 = np.where(lifted, -zf / np.where(s > 0, s, 1.0), 0.0)
    if np.any(lifted & ((s <= 0) | (u0 >= length))):
        raise InputError("rigid track: the whole contact is above the soil surface "
                         f"(front sinkage {float(np.min(zf)):.6g} m)")
    Lc = length - u0
    arc, w, wp = _interval(np.zeros_like(zf), Lc, rule, lifted, np.zeros_like(lifted))
    u = u0[:, None] + arc
    z = np.where(lifted[:, None], s[:, None] * arc, zf[:, None] + s[:, None] * u)
    theta = np.broadcast_to(b[:, None], arc.shape)
    return Profile(l=arc, x=c[:, None] * arc, z=z, theta=theta, w=w, wp=wp, x_origin=u0 * c,
                   info={"contact_length": Lc, "rear_sinkage": zf + length * s})


def flexible_geometry_valid(front_sinkage, rear_sinkage, radius, spacing, exit_rule="ratio",
                            exit_ratio=1.0 / 3.0, okello_C=1.0 / 3.0):
    """Mask of the sinkage pairs for which :func:`flexible_profile` has a geometry.

    Both sinkages in (0, r), a non-negative rear entry angle (eq. 4.18) and a
    positive chord between the wheels (eq. 4.15).
    """
    zf = np.asarray(front_sinkage, dtype=float)
    zr = np.asarray(rear_sinkage, dtype=float)
    r, Lw = float(radius), float(spacing)
    ok = (zf > 0) & (zf < r) & (zr > 0) & (zr < r) & (np.abs(zr - zf) < Lw)
    zf_s, zr_s = np.where(ok, zf, 0.5 * r), np.where(ok, zr, 0.5 * r)
    a1f = entry_angle(zf_s, r)
    a2f, _ = _exit_angles(exit_rule, a1f, a1f, exit_ratio, okello_C)
    beta = tilt_angle(zf_s, zr_s, Lw)
    a1r = rear_entry_angle(a2f, beta)
    X, _ = mid_arc_chord(Lw, beta, r, a1r, a2f)
    return ok & (a1r >= 0) & (X > 0)


def _exit_angles(rule, a1f, a1r, ratio, okello_C):
    """Front and rear exit angles [deg] by the named rule."""
    if rule == "ratio":
        return exit_angle_ratio(a1f, ratio), exit_angle_ratio(a1r, ratio)
    if rule == "okello":
        return exit_angle_ratio(a1f, ratio), exit_angle_okello(a1f, okello_C)
    if rule == "karafiath":
        return exit_angle_karafiath(a1f), exit_angle_karafiath(a1r)
    raise InputError(f"exit_rule = {rule!r} is not one of {', '.join(EXIT_RULES)}")


def flexible_profile(front_sinkage, rear_sinkage, radius, spacing, rule, exit_rule="ratio",
                     exit_ratio=1.0 / 3.0, okello_C=1.0 / 3.0):
    r"""The flexible track on its front and rear wheels (Figure 4.4).

    Parameters
    ----------
    front_sinkage, rear_sinkage : array_like
        sinkages z_f, z_r of the wheel bottoms, 0 < z < r, z_r >= z_f [m]
    radius : float
        wheel radius r [m]
    spacing : float
        distance L between the wheel centres [m]
    rule : tuple
        reference rule ``graded_rule(levels, n, both=True)``, or a pair of
        them: one for the front arc, where j starts from zero and the
        exponential needs the deepest grading, one for the other intervals [-]
    exit_rule : str
        ``"ratio"``, ``"okello"`` or ``"karafiath"`` [-]
    exit_ratio : float
        exit / entry angle for the ratio rule (and the front wheel under
        Okello's) [-]
    okello_C : float
        C of eq. 4.21 [-]

    Returns
    -------
    Profile
        with ``x_origin`` measured from the front wheel centre and ``info``
        holding the angles (deg), R, the segment lengths and the contact length

    Notes
    -----
    Front arc ABC: wheel angle psi from -alpha_1f (eq. 4.13) to alpha_2f;
    span CDEF: arc of radius R (eq. 4.14) whose slope turns from -alpha_2f to
    alpha_1r (eq. 4.18), written with the curvature 1/R so that a straight
    span (R infinite) needs no special case; rear arc FGH from -alpha_1r to
    alpha_2r.  The span lifts out of the soil where its depth
    :math:`z_C - R(\cos\varphi - \cos\alpha_{2f})` is negative, i.e. for
    :math:`|\varphi| < \varphi_0`, :math:`\sin^2(\varphi_0/2) =
    \sin^2(\alpha_{2f}/2) - z_C/(2R)`.
    """
    zf = np.asarray(front_sinkage, dtype=float)
    zr = np.asarray(rear_sinkage, dtype=float)
    r, Lw = float(radius), float(spacing)
    front_rule, inner_rule = rule if len(rule) == 2 else (rule, rule)
    a1f_d = entry_angle(zf, r)
    beta_d = tilt_angle(zf, zr, Lw)
    psi0r_d = entry_angle(zr, r)
    a2f_d, _ = _exit_angles(exit_rule, a1f_d, a1f_d, exit_ratio, okello_C)
    a1r_d = rear_entry_angle(a2f_d, beta_d)
    if np.any(a1r_d < 0):
        bad = int(np.argmin(a1r_d))
        raise InputError(
            f"flexible track: rear entry angle {float(a1r_d[bad]):.6g} deg < 0 (eq. 4.18): the "
            f"rear wheel (sinkage {float(zr[bad]):.6g} m) is too far above the front one "
            f"({float(zf[bad]):.6g} m)")
    _, a2r_d = _exit_angles(exit_rule, a1f_d, a1r_d, exit_ratio, okello_C)
    X, Z = mid_arc_chord(Lw, beta_d, r, a1r_d, a2f_d)
    R = mid_arc_radius(X, Z, a1r_d, a2f_d)
    a1f, a2f, a1r, a2r, beta, psi0r = (np.radians(v) for v in
                                       (a1f_d, a2f_d, a1r_d, a2r_d, beta_d, psi0r_d))
    chord = np.hypot(X, Z)
    kappa = np.where(np.isfinite(R), 1.0 / np.where(np.isfinite(R), R, 1.0), 0.0)
    half = 0.5 * (a1r + a2f)
    S1 = r * (a1f + a2f)
    S2 = np.where(kappa > 0, 2.0 * half / np.where(kappa > 0, kappa, 1.0), chord)
    x_cf, z_cf = r * np.sin(a1f), zf - r
    x_C, z_C = x_cf + r * np.sin(a2f), z_cf + r * np.cos(a2f)
    x_cr, z_cr = x_cf + Lw * np.cos(beta), z_cf + Lw * np.sin(beta)
    # where the span lifts out of the soil
    arg = np.sin(0.5 * a2f) ** 2 - 0.5 * z_C * kappa
    lifted = (arg > 0) & (kappa > 0)
    phi0 = 2.0 * np.arcsin(np.sqrt(np.clip(arg, 0.0, 1.0)))
    k_safe = np.where(kappa > 0, kappa, 1.0)
    # a span in the soil is split at its shallowest point (phi = 0), where the
    # sinkage may come close to zero; a lifted one at the crossings of the surface
    s_top = np.where(kappa > 0, np.clip(a2f / k_safe, 0.0, S2), 0.5 * S2)
    s1 = np.where(lifted, np.clip((a2f - phi0) / k_safe, 0.0, S2), s_top)
    s2 = np.where(lifted, np.clip((a2f + phi0) / k_safe, 0.0, S2), s_top)
    # rear wheel: in the soil where |psi| <= psi0r
    lo, hi = np.maximum(-a1r, -psi0r), np.minimum(a2r, psi0r)
    hi = np.maximum(hi, lo)
    false = np.zeros(zf.shape, dtype=bool)
    true = ~false
    # front arc; its end C is at the surface when the exit angle equals the entry angle
    exit_at_surface = z_C <= 1e-12 * r
    u, w1, p1 = _interval(np.zeros_like(zf), S1, front_rule, true, exit_at_surface)
    psi = u / r - a1f[:, None]
    seg1 = (u, r * np.sin(psi) + x_cf[:, None], np.cos(psi) * r + z_cf[:, None], -psi, w1, p1)
    # span, two pieces
    pieces = []
    for start, length, ss, se in ((np.zeros_like(zf), s1, exit_at_surface, lifted & (s1 < S2)),
                                  (s2, S2 - s2, lifted & (s2 > 0), false)):
        s, ww, wp = _interval(start, length, inner_rule, ss, se)
        ks = kappa[:, None] * s
        sc = s * np.sinc(ks / (2.0 * np.pi))
        mid = -a2f[:, None] + 0.5 * ks
        pieces.append((S1[:, None] + s, x_C[:, None] + sc * np.cos(mid),
                       z_C[:, None] + sc * np.sin(mid), -a2f[:, None] + ks, ww, wp))
    # rear arc
    u, w3, p3 = _interval(r * (lo + a1r), r * (hi - lo), inner_rule, -a1r < -psi0r,
                          a2r >= psi0r)
    psi = u / r - a1r[:, None]
    seg3 = ((S1 + S2)[:, None] + u, x_cr[:, None] + r * np.sin(psi),
            z_cr[:, None] + r * np.cos(psi), -psi, w3, p3)
    cols = [np.concatenate(parts, axis=-1) for parts in zip(seg1, *pieces, seg3, strict=True)]
    contact = S1 + s1 + (S2 - s2) + r * (hi - lo)
    info = {
        "entry_angle_front_deg": a1f_d, "exit_angle_front_deg": a2f_d,
        "entry_angle_rear_deg": a1r_d, "exit_angle_rear_deg": a2r_d, "tilt_deg": beta_d,
        "span_radius": R, "contact_length": contact, "span_lifted": lifted,
        "exit_sinkage": z_cr + r * np.cos(hi),
    }
    return Profile(l=cols[0], x=cols[1], z=cols[2], theta=cols[3], w=cols[4], wp=cols[5],
                   x_origin=-x_cf, info=info)
