"""Benchmark: trackcalc's slip sweeps against a plain scipy reference.

Run from the repository root::

    /tmp/venv/bin/python bench/bench_sweep.py [--slips 200] [--repeats 7] [--K 0.001] [--profile]

Trapezoidal model.  trackcalc solves the weight transfer at every slip, all
slips at once (vectorised bracketing and Chandrupatla root finding on a
Gauss-Legendre stress integrator).  The reference does what one would write
by hand: for each slip, ``scipy.optimize.brentq`` on the drawbar-pull
residual ``G(F) = F_h(x_cp(F)) - F``, every evaluation of which integrates
the thrust with ``scipy.integrate.quad``.

Uniform model.  trackcalc's sweep against ``quad`` of the thrust at each slip.

Multi-peak model (``--road-wheels``, default 2: the default case's).  trackcalc's
sweep against ``quad`` of the thrust under p̄[1 + cos(2Nπx/L)] at each slip
(breakpoints at the half periods), the compaction at the peak pressure 2p̄.

Both references are written here from MODEL-NOTES (weight transfer, the
straight-line / triangular pressure, eq. 4.2 friction, the compaction of the
largest pressure, the drive limit and the 3 % internal loss); they take only
the input numbers from the case.  Timings are the best of several repeats
(``time.perf_counter``).
"""

from __future__ import annotations

import argparse
import cProfile
import math
import pstats
import sys
import time

import numpy as np
from scipy.integrate import quad
from scipy.optimize import brentq

import trackcalc
from trackcalc.models import (
    flexible_track,
    multipeak_track,
    rigid_track,
    trapezoidal_track,
    uniform_track,
)

# --------------------------------------------------------------------------- reference

class Reference:
    """One track of a case, written out with scipy only."""

    def __init__(self, case):
        s, v, tr = case.soil, case.vehicle, case.track
        self.b, self.L, self.K = tr.width, tr.contact_length, s.K
        self.c_a, self.tan_d = s.c_a, math.tan(math.radians(s.delta))
        self.Wt = case.track_load
        self.n = s.n
        self.k = s.k_c / tr.width + s.k_phi
        self.x0 = 0.5 * tr.contact_length - v.cg_ahead
        self.alpha = v.drawbar_height / self.Wt  # m of x_cp per N of pull per track
        self.limit = tr.pretension * math.expm1(tr.drive_friction * math.radians(tr.wrap_angle))
        self.loss = tr.internal_loss
        self.N = tr.road_wheels - 1
        self.evaluations = 0

    def line(self, x_cp):
        """Loaded part (start, length) and its end pressures for a centre x_cp."""
        L, pbar = self.L, self.Wt / (self.b * self.L)
        u = x_cp / L
        if u > 2 / 3:  # rear triangle
            c = 3 * (L - x_cp)
            return L - c, c, 0.0, 2 * self.Wt / (self.b * c)
        if u < 1 / 3:  # front triangle
            c = 3 * x_cp
            return 0.0, c, 2 * self.Wt / (self.b * c), 0.0
        return 0.0, L, 2 * pbar * (2 - 3 * u), 2 * pbar * (3 * u - 1)

    def thrust(self, slip, c, p1, p2):
        """b * int_0^c (c_a + p tan d)(1 - exp(-i s/K)) ds by quad."""
        self.evaluations += 1
        if slip == 0.0:
            return 0.0

        def tau(s):
            p = p1 + (p2 - p1) * s / c
            return (self.c_a + p * self.tan_d) * -math.expm1(-slip * s / self.K)

        val, _ = quad(tau, 0.0, c, limit=200)
        return self.b * val

    def state(self, slip, x_cp):
        _, c, p1, p2 = self.line(x_cp)
        soil = self.thrust(slip, c, p1, p2)
        thrust = min(soil, self.limit)
        p_max = max(p1, p2)
        external = self.b * p_max ** ((self.n + 1) / self.n) / (
            (self.n + 1) * self.k ** (1 / self.n))
        return thrust - external - self.loss * thrust

    def trapezoidal(self, slip):
        """Drawbar pull of one track at one slip, weight transfer by brentq."""
        def G(F):
            return self.state(slip, self.x0 + self.alpha * F) - F

        if self.alpha == 0.0:
            return self.state(slip, self.x0)
        # the pull lies between a small push and the friction limit A c_a + W tan d
        lo = -0.1 * self.Wt
        hi = self.b * self.L * self.c_a + self.Wt * self.tan_d
        return brentq(G, lo, hi)

    def uniform(self, slip):
        return self.state(slip, 0.5 * self.L)

    def multipeak(self, slip):
        """Drawbar pull per track under Wong's cosine: quad of the thrust, compaction at 2p̄."""
        L, N, pbar = self.L, self.N, self.Wt / (self.b * self.L)
        thrust = 0.0
        if slip > 0.0:
            def tau(s):
                p = pbar * (1.0 + math.cos(2.0 * N * math.pi * s / L))
                return (self.c_a + p * self.tan_d) * -math.expm1(-slip * s / self.K)

            thrust = self.b * quad(tau, 0.0, L, limit=400,
                                   points=[k * L / (2 * N) for k in range(1, 2 * N)])[0]
        z = (2.0 * pbar / self.k) ** (1.0 / self.n)
        Rc = self.b * self.k * z ** (self.n + 1) / (self.n + 1)
        Ft = min(thrust, self.limit)
        return Ft - Rc - self.loss * Ft


# ----------------------------------------------------------------------------- timing

def best_of(fn, repeats):
    best, out = math.inf, None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t0)
    return best, out


def compare(name, package_fn, reference_fn, slips, repeats, ref_repeats):
    # interleave the two so that a burst of load from other processes does
    # not fall on one side only; keep the best of each
    t_pkg = t_ref = math.inf
    for r in range(max(repeats, ref_repeats)):
        if r < repeats:
            t, pkg = best_of(package_fn, 1)
            t_pkg = min(t_pkg, t)
        if r < ref_repeats:
            t, ref = best_of(reference_fn, 1)
            t_ref = min(t_ref, t)
    rel = np.abs(pkg - ref) / np.maximum(np.abs(ref), 1e-300)
    print(f"{name}: {slips.size} slips")
    print(f"  trackcalc  best of {repeats:2d}: {t_pkg * 1e3:9.2f} ms")
    print(f"  reference  best of {ref_repeats:2d}: {t_ref * 1e3:9.2f} ms")
    print(f"  speed-up: {t_ref / t_pkg:7.1f}x")
    print(f"  largest drawbar-pull difference: {np.max(np.abs(pkg - ref)):.3e} N, "
          f"{np.max(rel):.3e} relative")
    return t_ref / t_pkg, float(np.max(rel))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--slips", type=int, default=200)
    ap.add_argument("--repeats", type=int, default=15)
    ap.add_argument("--ref-repeats", type=int, default=7)
    ap.add_argument("--K", type=float, default=None,
                    help="override the soil's deformation modulus K [m] (default case: 0.025)")
    ap.add_argument("--road-wheels", type=int, default=None,
                    help="road wheels of the multipeak sweep (default: the case's, 2)")
    ap.add_argument("--profile", action="store_true",
                    help="profile the trackcalc trapezoidal sweep with cProfile")
    args = ap.parse_args(argv)

    case = trackcalc.default_case()
    if args.K is not None:
        case = case.replace(soil__K=args.K)
    if args.road_wheels is not None:
        case = case.replace(track__road_wheels=args.road_wheels)
    slips = np.linspace(case.run.slip_start, case.run.slip_stop, args.slips)
    nt = case.vehicle.tracks
    ref = Reference(case)
    print(f"trackcalc {trackcalc.__version__}, numpy {np.__version__}, Python "
          f"{sys.version.split()[0]}; default case with K = {case.soil.K:g} m "
          f"(L/K = {case.track.contact_length / case.soil.K:g}), slips {slips[0]:g} to "
          f"{slips[-1]:g}")

    def pkg_trap():
        return trackcalc.sweep(case, "trapezoidal", slips)["drawbar_pull_N"].to_numpy()

    def ref_trap():
        return nt * np.array([ref.trapezoidal(float(i)) for i in slips])

    def pkg_unif():
        return trackcalc.sweep(case, "uniform", slips)["drawbar_pull_N"].to_numpy()

    def ref_unif():
        return nt * np.array([ref.uniform(float(i)) for i in slips])

    ref.evaluations = 0
    ref_trap()
    print(f"(reference: {ref.evaluations / slips.size:.1f} quad integrations per slip)")
    speed, err = compare("trapezoidal sweep (sweep())", pkg_trap, ref_trap, slips,
                         args.repeats, args.ref_repeats)
    t_model, _ = best_of(lambda: trapezoidal_track(case, slips), args.repeats)
    print(f"  trapezoidal_track() alone: {t_model * 1e3:.2f} ms")
    compare("uniform sweep (sweep())", pkg_unif, ref_unif, slips, args.repeats,
            args.ref_repeats)
    t_model, _ = best_of(lambda: uniform_track(case, slips), args.repeats)
    print(f"  uniform_track() alone: {t_model * 1e3:.2f} ms")

    def pkg_multi():
        return trackcalc.sweep(case, "multipeak", slips)["drawbar_pull_N"].to_numpy()

    def ref_multi():
        return nt * np.array([ref.multipeak(float(i)) for i in slips])

    compare(f"multipeak sweep (sweep(), {case.track.road_wheels} road wheels)", pkg_multi,
            ref_multi, slips, args.repeats, args.ref_repeats)
    t_model, _ = best_of(lambda: multipeak_track(case, slips), args.repeats)
    print(f"  multipeak_track() alone: {t_model * 1e3:.2f} ms")
    verdict = "met" if speed >= 50 and err <= 1e-6 else "NOT met"
    print(f"goal >= 50x and <= 1e-6: trapezoidal {verdict} ({speed:.1f}x, {err:.1e})")

    # the wheeled models: a flexible curve should cost no more than 10x a trapezoidal one
    t_trap, _ = best_of(lambda: trapezoidal_track(case, slips), args.repeats)
    for name, fn in (("rigid", rigid_track), ("flexible", flexible_track)):
        for mode in ("equilibrium", "chapter"):
            t, _ = best_of(lambda fn=fn, mode=mode: fn(case, slips, sinkage=mode),
                           max(3, args.repeats // 3))
            print(f"{name}_track({mode}): {t * 1e3:8.2f} ms = {t / t_trap:5.1f}x the "
                  f"trapezoidal model")

    if args.profile:
        prof = cProfile.Profile()
        prof.enable()
        for _ in range(20):
            trapezoidal_track(case, slips)
        prof.disable()
        pstats.Stats(prof).sort_stats("cumulative").print_stats(25)


if __name__ == "__main__":
    main()
