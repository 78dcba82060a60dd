#!/usr/bin/env python3
"""PyElastica on softbeam's cantilever tip-load benchmark (issue 14).

A cantilever of length L, clamped at s = 0, carries a dead tip force F along -y (perpendicular
to the undeformed axis, fixed direction), F L^2/EI = --load-ei (2 and 10 in the README table).
Rectangular section B x H, L/H = 100 (--slenderness).

PyElastica is a dynamic code: the static answer is reached by damping (AnalyticalLinearDamper,
the damper its documentation recommends) and time stepping (PositionVerlet) until the tip stops
moving. The script prints the tip values at the end, their error against the inextensible,
unshearable elastica (elliptic integrals, docs/scripts/mattiasson_elastica.py) and, with --ref-v,
against a converged value of the same (extensible, shearable) rod, and the wall time.

Material: the same beam as softbeam's laws at small strain, the incompressible neo-Hookean
strip in plane strain (docs/theory.md Sec. 4.3):
    EA = 4 mu B H   (plane-strain modulus 4 mu = E/(1 - nu^2), nu = 1/2)
    GA = mu B H     (shear correction factor 1, not PyElastica's default 27/28)
    EI = mu B H^3/3 (in-plane bending)
i.e. exactly softbeam's `linear` law (the Reissner rod). PyElastica's straight_rod builds a
circular section from a radius, so the section is given the rod's area B H through the radius
and its stiffness and mass-inertia matrices are then overwritten with the rectangle's values
(documented public arrays of CosseratRod). --stiff-factor K multiplies EA and GA by K (K large:
towards the inextensible, unshearable elastica, at the price of a smaller stable time step).

Units: L = 1 m, H = B = 1 cm, mu = 1 MPa, rho = 1000 kg/m^3 (a soft rubber); times in s.
The first bending mode has omega_1 = 3.516 sqrt(EI/(rho A L^4)) = 0.64 rad/s; the time step
is limited by the shear mode sqrt(GA/(rho I)) = 1.1e4 rad/s (independent of the mesh), so the
explicit scheme needs ~1e5 steps per period of the mode that settles last.

The defaults are the README row for F L^2/EI = 2; the row for 10 is
    --load-ei 10 --elements 80 --dt 1e-4 --damping 2.5 --tol 3e-5
(settings and their tuning: docs/scripts/pyelastica_results.md). --clamp node is the set-up of
PyElastica's documentation (first-order accurate, see build()).

Run (not in CI; needs `pip install pyelastica mpmath`), single-threaded:
    NUMBA_NUM_THREADS=1 OMP_NUM_THREADS=1 python3 docs/scripts/pyelastica_cantilever.py
"""
import argparse
import os
import sys
import time

T_START = time.perf_counter()
import numpy as np  # noqa: E402
import elastica as ea  # noqa: E402  (numba-compiled kernels load here, from cache after a first run)

import numba  # noqa: E402
from elastica.version import VERSION  # noqa: E402

T_IMPORT = time.perf_counter() - T_START

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))


def elastica_reference(load_ei):
    """(u/L, v/L, theta_tip) of the inextensible, unshearable elastica (mpmath, elliptic
    integrals), from the repository's own script."""
    from mattiasson_elastica import tip

    u, v, th = tip(load_ei)
    return float(u), float(v), float(th)


class CantileverSimulator(
    ea.BaseSystemCollection, ea.Constraints, ea.Forcing, ea.Damping, ea.CallBacks
):
    pass


def build(args):
    L = 1.0
    H = L / args.slenderness
    B = H  # square section: out-of-plane bending as stiff as in-plane (irrelevant to the 2-D answer)
    mu, rho = 1.0e6, 1.0e3
    A = B * H
    I_in = B * H**3 / 12.0  # bending in the x-y plane (thickness H along d1 = y)
    I_out = H * B**3 / 12.0
    J = 0.1406 * B**4  # Saint-Venant torsion of a square (irrelevant here)
    E = 4.0 * mu  # plane-strain modulus of an incompressible solid
    G = mu
    K = args.stiff_factor
    EI = E * I_in  # = mu B H^3 / 3, the reference's EI

    n = args.elements
    # OneEndFixedBC holds node 0 and the directors of element 0, i.e. the section rotation at
    # the centre of element 0. With the rod starting at the clamp (--clamp node, the documented
    # set-up) the discrete beam is effectively clamped h/2 further out: a first-order error
    # ~ 1.5 h/L in v. --clamp centre starts the rod h/2 behind the clamp, so that the centre of
    # the held element is at x = 0 and the free length is L (n elements of h = L/(n - 1/2)).
    if args.clamp == "centre":
        dl = L / (n - 0.5)
        length, start = L + 0.5 * dl, np.array([-0.5 * dl, 0.0, 0.0])
    else:
        dl = L / n
        length, start = L, np.zeros(3)
    rod = ea.CosseratRod.straight_rod(
        n,
        start=start,
        direction=np.array([1.0, 0.0, 0.0]),  # d3: the rod axis along x
        normal=np.array([0.0, 1.0, 0.0]),  # d1: the thickness direction, y
        base_length=length,
        base_radius=np.sqrt(A / np.pi),  # a disc of the rectangle's area: mass = rho B H L
        density=rho,
        youngs_modulus=E,
        shear_modulus=G,
    )
    # Rectangle instead of disc: stiffness (what the equilibrium depends on) and rotary inertia.
    # shear_matrix: diag(S1, S2, S3) = (G A, G A, E A) in the element frame (d1, d2, d3).
    rod.shear_matrix[0, 0, :] = K * G * A
    rod.shear_matrix[1, 1, :] = K * G * A
    rod.shear_matrix[2, 2, :] = K * E * A
    # bend_matrix: diag(B1, B2, B3), B2 = bending about d2 = z, i.e. in the x-y plane.
    rod.bend_matrix[0, 0, :] = E * I_out
    rod.bend_matrix[1, 1, :] = E * I_in
    rod.bend_matrix[2, 2, :] = G * J
    for i in range(n):
        rod.mass_second_moment_of_inertia[..., i] = np.diag([I_out, I_in, I_in + I_out]) * rho * dl
        rod.inv_mass_second_moment_of_inertia[..., i] = np.linalg.inv(
            rod.mass_second_moment_of_inertia[..., i]
        )

    sim = CantileverSimulator()
    sim.append(rod)
    sim.constrain(rod).using(
        ea.OneEndFixedBC, constrained_position_idx=(0,), constrained_director_idx=(0,)
    )
    F = args.load_ei * EI / L**2
    end_force = np.array([0.0, -F, 0.0])  # dead: fixed direction and magnitude
    sim.add_forcing_to(rod).using(
        ea.EndpointForces,
        0.0 * end_force,
        end_force,
        ramp_up_time=max(args.ramp_time, args.dt),
    )
    sim.dampen(rod).using(
        ea.AnalyticalLinearDamper,
        uniform_damping_constant=args.damping,  # 1/s, on velocities and angular velocities
        time_step=args.dt,
    )
    sim.finalize()
    return sim, rod, L


def tip_values(rod, L):
    x, y = rod.position_collection[0, -1], rod.position_collection[1, -1]
    d3 = rod.director_collection[2, :, -1]  # tangent director of the last element
    theta = np.arctan2(-d3[1], d3[0])  # tip rotation, positive towards the load
    return (L - x) / L, -y / L, theta


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--load-ei", type=float, default=2.0, help="F L^2 / EI (default 2)")
    p.add_argument("--slenderness", type=float, default=100.0, help="L/H (default 100)")
    p.add_argument("--elements", type=int, default=64, help="number of rod elements (default 64)")
    p.add_argument("--dt", type=float, default=1.1e-4,
                   help="time step, s (default 1.1e-4; PositionVerlet blows up at 1.5e-4 with 64)")
    p.add_argument("--damping", type=float, default=1.3, help="uniform_damping_constant, 1/s")
    p.add_argument("--final-time", type=float, default=60.0, help="largest simulated time, s")
    p.add_argument("--ramp-time", type=float, default=0.0,
                   help="EndpointForces ramp_up_time, s (0: a step load; at least one dt)")
    p.add_argument("--tol", type=float, default=1.0e-5,
                   help="stop when |v(t) - v(t - check)| <= tol |v(t)|, check = --check-every "
                        "(0: run to --final-time)")
    p.add_argument("--stop-checks", type=int, default=2,
                   help="consecutive quiet check intervals needed to stop (default 2)")
    p.add_argument("--check-every", type=float, default=1.0,
                   help="s between stop checks (default 1)")
    p.add_argument("--clamp", choices=("node", "centre"), default="centre",
                   help="node: rod from x = 0, OneEndFixedBC on node 0 / element 0 (documented); "
                        "centre: rod from x = -h/2, the held element centred on the clamp")
    p.add_argument("--stiff-factor", type=float, default=1.0,
                   help="multiply EA and GA (1: the plane-strain strip; large: near-inextensible)")
    p.add_argument("--ref-v", type=float, default=None,
                   help="converged v/L of this rod (e.g. softbeam's `linear` law) for a second error")
    p.add_argument("--history", default=None,
                   help="write t, u/L, v/L, theta at every check to this CSV (for tuning)")
    p.add_argument("--no-elastica", action="store_true", help="skip the mpmath reference")
    args = p.parse_args()

    t0 = time.perf_counter()
    sim, rod, L = build(args)
    stepper = ea.PositionVerlet()
    t_build = time.perf_counter() - t0

    # JIT warm-up: the first step compiles (or loads from numba's cache) whatever the import did
    # not; timed separately, then the state is rebuilt so the timed run starts from rest.
    t0 = time.perf_counter()
    stepper.step(sim, np.float64(0.0), np.float64(args.dt))
    t_first = time.perf_counter() - t0
    sim, rod, L = build(args)
    stepper = ea.PositionVerlet()

    check_every = args.check_every
    steps_per_check = max(1, int(round(check_every / args.dt)))
    n_max = int(round(args.final_time / args.dt))

    t0, c0 = time.perf_counter(), time.process_time()
    t = np.float64(0.0)
    dt = np.float64(args.dt)
    v_prev = None
    step = 0
    hist = open(args.history, "w") if args.history else None
    if hist:
        hist.write("t,u,v,theta\n")
    converged = False
    unstable = False
    quiet = 0
    while step < n_max:
        chunk = min(steps_per_check, n_max - step)
        for _ in range(chunk):
            t = stepper.step(sim, t, dt)
        step += chunk
        u, v, th = tip_values(rod, L)
        if hist:
            hist.write(f"{float(t):.6f},{u:.12f},{v:.12f},{th:.12f}\n")
        if not (np.isfinite(v) and abs(v) <= 1.0 and abs(u) <= 2.0):
            unstable = True  # the explicit scheme blew up: dt above its stability limit
            break
        # Stop rule: the tip moved less than tol |v| over each of the last --stop-checks check
        # intervals (one small change alone can be a turning point of the damped oscillation).
        if v_prev is not None and abs(v - v_prev) <= args.tol * abs(v):
            quiet += 1
        else:
            quiet = 0
        if args.tol > 0 and quiet >= args.stop_checks:
            converged = True
            break
        v_prev = v
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    u, v, th = tip_values(rod, L)

    print(f"pyelastica {VERSION}, numpy {np.__version__}, numba {numba.__version__}")
    print(f"F L^2/EI = {args.load_ei}, L/H = {args.slenderness}, elements = {args.elements}, "
          f"dt = {args.dt:g} s, damping = {args.damping:g} 1/s, stiff_factor = {args.stiff_factor:g}, "
          f"clamp = {args.clamp}")
    print(f"stopped at t = {float(t):.4g} s after {step} steps: "
          f"{'converged' if converged else 'UNSTABLE (dt too large)' if unstable else 'NOT converged'} "
          f"(tol {args.tol:g} per {check_every:g} s, {args.stop_checks} checks in a row)")
    print(f"tip: u/L = {u:.10f}  v/L = {v:.10f}  theta = {th:.10f} rad")
    if not args.no_elastica:
        ur, vr, thr = elastica_reference(args.load_ei)
        print(f"elastica: u/L = {ur:.10f}  v/L = {vr:.10f}  theta = {thr:.10f} rad")
        print(f"error vs elastica: v {abs(v - vr) / abs(vr):.3e}  u {abs(u - ur) / abs(ur):.3e}"
              f"  theta {abs(th - thr) / abs(thr):.3e}")
    if args.ref_v is not None:
        print(f"error vs ref v/L = {args.ref_v:.10f}: {abs(v - args.ref_v) / abs(args.ref_v):.3e}")
    print(f"wall time: import {T_IMPORT:.2f} s, build {t_build:.2f} s, first step (JIT) "
          f"{t_first:.2f} s, time stepping {wall:.2f} s wall, {cpu:.2f} s CPU ({step} steps, "
          f"{1e6 * wall / max(step, 1):.1f} us/step)")
    print(f"RESULT load={args.load_ei} n={args.elements} dt={args.dt:g} damping={args.damping:g} "
          f"K={args.stiff_factor:g} clamp={args.clamp} check={check_every:g} tol={args.tol:g} "
          f"m={args.stop_checks} t={float(t):.5g} steps={step} conv={int(converged)} unstable={int(unstable)} "
          f"u={u:.12f} v={v:.12f} theta={th:.12f} wall={wall:.3f} cpu={cpu:.3f}")


if __name__ == "__main__":
    main()
