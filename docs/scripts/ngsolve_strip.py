#!/usr/bin/env python3
"""Independent NGSolve reference for softbeam's exact level (docs/theory.md Sec. 14).

The bonded cantilever strip of incompressible neo-Hookean material in plane strain:

    X in [0, L], Y in [-H/2, H/2],  H = 1, mu = 1, width B = 1, L = (L/H) H,
    W = (mu/2) (F:F + 1 - 3),  det F = 1 exactly (pressure p as a Lagrange multiplier),
    nominal stress P = mu F - p F^-T,
    X = 0 bonded (u = 0 on the whole face),
    X = L free except a dead uniform shear traction (0, -F/H) on the reference face
    (resultant F per unit width, fixed direction -Y),
    load parameter F L^2/EI with EI = mu B H^3 / 3.

Discretisation: Scott-Vogelius elements, continuous P_k displacements with discontinuous
P_{k-1} pressures on a barycentrically refined (Alfeld-split) triangular mesh (default k = 3:
P3 / P2-disc). On Alfeld-split meshes div V_h = Q_h, so det F = 1 is imposed pointwise in the
L2-projected sense without spurious pressure modes. The mesh is a netgen mesh of the rectangle
with a global size h, a size on the bonded face and a (smaller) size at its two corners (the
compressed one is singular), optionally refined uniformly (nested meshes) before the split.

Solution: load stepping with NGSolve's solvers.Newton (UMFPACK for the indefinite saddle-point
tangent); a failed step is retried with half the load increment.

Reported per load: tip midline point (X = L, Y = 0) displacement u/L, v/L, and the rotation of
the deformed end-face chord (bottom corner -> top corner) from vertical, atan2(-dx, dy) in rad
(counter-clockwise positive, so negative for a downward bending), the same definition as
softbeam's `tip_x`, `tip_y`, `tip_rotation`.

Run by hand (not in CI):  pip install ngsolve;  python3 docs/scripts/ngsolve_strip.py --help
Example (the docs/theory.md check, L/H = 20, F L^2/EI = 10; ~6 s, v/L within 4e-5 of
-0.814137; add --refine 1 or 2 for the nested meshes of docs/scripts/ngsolve_results.md):
    python3 docs/scripts/ngsolve_strip.py --slenderness 20 --load-ei 2 10 --h 0.5 \
        --h-face 0.125 --h-corner 0.03125
"""

import argparse
import json
import math
import os
import sys
import time


def parse_args():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    ap.add_argument("--slenderness", type=float, default=20.0, help="L/H")
    ap.add_argument("--load-ei", type=float, nargs="+", default=[10.0],
                    help="F L^2/EI values to report (followed in increasing order)")
    ap.add_argument("--order", type=int, default=3,
                    help="displacement degree k (pressure: discontinuous k-1)")
    ap.add_argument("--h", type=float, default=0.25, help="global mesh size / H")
    ap.add_argument("--h-face", type=float, default=None,
                    help="mesh size on the bonded face X = 0, / H (default: --h)")
    ap.add_argument("--h-corner", type=float, default=None,
                    help="mesh size at the two corners of the bonded face, / H "
                         "(default: --h-face)")
    ap.add_argument("--grading", type=float, default=0.3,
                    help="netgen's mesh grading (how fast the size grows away from small sizes)")
    ap.add_argument("--refine", type=int, default=0,
                    help="uniform refinements of the base mesh before the Alfeld split "
                         "(nested meshes: every size, the corner's too, halves)")
    ap.add_argument("--no-alfeld", action="store_true",
                    help="skip the Alfeld split (then P_k/P_{k-1}-disc is NOT inf-sup stable; "
                         "for experiments only)")
    ap.add_argument("--step", type=float, default=1.0,
                    help="initial (and largest) load increment in F L^2/EI")
    ap.add_argument("--min-step", type=float, default=1e-3,
                    help="give up when the increment falls below this (F L^2/EI)")
    ap.add_argument("--maxerr", type=float, default=1e-10,
                    help="Newton tolerance on sqrt|w . r| (NGSolve's measure)")
    ap.add_argument("--maxit", type=int, default=25, help="Newton iterations per step")
    ap.add_argument("--threads", type=int, default=1,
                    help="NGSolve threads (1: no TaskManager)")
    ap.add_argument("--json", action="store_true", help="also print one JSON line per run")
    ap.add_argument("--verbose", action="store_true", help="print every load step")
    return ap.parse_args()


def make_mesh(ng, s, h, h_face, h_corner, grading, refine, alfeld):
    """Netgen mesh of [0, L] x [-H/2, H/2] (H = 1), boundaries named left/right/top/bottom."""
    from netgen.geom2d import SplineGeometry
    geo = SplineGeometry()
    L, H = s, 1.0
    p = [geo.AppendPoint(0.0, -H / 2, maxh=h_corner),   # compressed corner (downward load)
         geo.AppendPoint(L, -H / 2),
         geo.AppendPoint(L, H / 2),
         geo.AppendPoint(0.0, H / 2, maxh=h_corner)]    # stretched corner
    geo.Append(["line", p[0], p[1]], bc="bottom")
    geo.Append(["line", p[1], p[2]], bc="right")
    geo.Append(["line", p[2], p[3]], bc="top")
    geo.Append(["line", p[3], p[0]], bc="left", maxh=h_face)
    ngmesh = geo.GenerateMesh(maxh=h, grading=grading)
    for _ in range(refine):
        ngmesh.Refine()            # uniform (red) refinement: nested meshes
    ne_base = len(ngmesh.Elements2D())
    if alfeld:
        ngmesh.SplitAlfeld()       # barycentric refinement, for Scott-Vogelius stability
    return ng.Mesh(ngmesh), ne_base


def main():
    args = parse_args()
    t_total = time.perf_counter()
    # The pip wheel's OpenBLAS (used by UMFPACK) starts its own threads unless told not to:
    # on a shared 2-core machine that made one factorisation 10-20x slower. Set before import.
    for var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = str(args.threads)
    import ngsolve as ng
    from ngsolve import (VectorH1, L2, Id, Grad, Det, InnerProduct, CoefficientFunction,
                         Parameter, BilinearForm, GridFunction, Variation, dx, ds)
    from ngsolve.solvers import Newton

    ng.SetNumThreads(args.threads)
    task_manager = ng.TaskManager() if args.threads > 1 else None
    if task_manager:
        task_manager.__enter__()

    s = args.slenderness
    L, H, mu = s, 1.0, 1.0
    EI = mu * H ** 3 / 3.0                       # per unit width B = 1
    h_face = args.h_face if args.h_face is not None else args.h
    h_corner = args.h_corner if args.h_corner is not None else h_face
    mesh, ne_base = make_mesh(ng, s, args.h, h_face, h_corner, args.grading, args.refine,
                              not args.no_alfeld)
    scale = 0.5 ** args.refine                  # sizes after the uniform refinements

    # Mixed space: displacement u (P_k, bonded face held), pressure p (P_{k-1}, discontinuous).
    k = args.order
    V = VectorH1(mesh, order=k, dirichlet="left")
    Q = L2(mesh, order=k - 1)
    X = V * Q
    (u, p) = X.TrialFunction()

    # Total potential: strain energy with the incompressibility multiplier minus the work of
    # the dead end traction lam * (0, -1/H) (lam = F, the resultant per unit width).
    F = Id(2) + Grad(u)
    W = mu / 2 * (InnerProduct(F, F) + 1 - 3) - p * (Det(F) - 1)
    lam = Parameter(0.0)
    traction = CoefficientFunction((0.0, -1.0 / H))
    a = BilinearForm(X, symmetric=False)   # full storage: UMFPACK is faster on it
    a += Variation(W * dx(bonus_intorder=0))
    a += Variation(-lam * InnerProduct(traction, u) * ds("right"))

    gf = GridFunction(X)
    gf.components[1].Set(mu)                   # stress-free reference state: p = mu at F = I
    backup = gf.vec.CreateVector()

    def measures():
        ux = gf.components[0]
        tip = ux(mesh(L, 0.0))
        bot = ux(mesh(L, -H / 2))
        top = ux(mesh(L, H / 2))
        ddx = top[0] - bot[0]
        ddy = H + top[1] - bot[1]
        return tip[0] / L, tip[1] / L, math.atan2(-ddx, ddy)

    ndof = X.ndof
    nfree = sum(1 for b in X.FreeDofs() if b)
    print(f"# NGSolve {ng.__version__}, threads {args.threads}, "
          f"{'Scott-Vogelius' if not args.no_alfeld else 'UNSPLIT'} P{k}/P{k-1}-disc")
    print(f"# L/H {s:g}; sizes / H: h {args.h * scale:g}, bonded face {h_face * scale:g}, "
          f"corners {h_corner * scale:g} (netgen grading {args.grading}, refine {args.refine})")
    print(f"# triangles {ne_base} (split {mesh.ne}), unknowns {ndof} ({nfree} free)")
    print(f"{'F L^2/EI':>9} {'u/L':>12} {'v/L':>12} {'rotation':>12} {'newton':>7} "
          f"{'steps':>6}")

    t_solve = time.perf_counter()
    targets = sorted(args.load_ei)
    rows, reached, failed_at = [], 0.0, None
    step, total_it = args.step, 0
    for target in targets:
        it_seg, steps_seg = 0, 0
        while reached < target - 1e-12:
            trial = min(reached + step, target)
            backup.data = gf.vec
            lam.Set(trial * EI / L ** 2)
            try:
                status, nit = Newton(a, gf, maxit=args.maxit, maxerr=args.maxerr,
                                     inverse="umfpack", printing=False)
            except Exception:                  # e.g. a singular factorisation
                status, nit = -1, args.maxit
            ok = status == 0 and all(math.isfinite(x) for x in measures())
            it_seg += nit
            if args.verbose:
                print(f"#   step to {trial:.4f}: {'ok' if ok else 'failed'} ({nit} its)",
                      flush=True)
            if ok:
                reached, steps_seg = trial, steps_seg + 1
                step = min(args.step, step * 1.5)
            else:
                gf.vec.data = backup
                step /= 2
                if step < args.min_step:
                    failed_at = trial
                    break
        total_it += it_seg
        if failed_at is not None:
            print(f"# Newton failed: last converged F L^2/EI = {reached:.4f}, "
                  f"no convergence at {failed_at:.4f} (increment < {args.min_step:g})")
            break
        uL, vL, rot = measures()
        rows.append(dict(load_ei=target, u=uL, v=vL, rotation=rot, newton=it_seg,
                         steps=steps_seg))
        print(f"{target:9.4g} {uL:12.8f} {vL:12.8f} {rot:12.8f} {it_seg:7d} {steps_seg:6d}", flush=True)
    t_solve = time.perf_counter() - t_solve
    t_total = time.perf_counter() - t_total
    if task_manager:
        task_manager.__exit__(None, None, None)
    print(f"# wall time: solve {t_solve:.2f} s, total (with mesh and setup) {t_total:.2f} s; "
          f"Newton iterations {total_it}")
    if args.json:
        print(json.dumps(dict(slenderness=s, order=k, h=args.h * scale, h_face=h_face * scale,
                              h_corner=h_corner * scale, grading=args.grading,
                              refine=args.refine, ndof=ndof, rows=rows,
                              reached=reached, failed_at=failed_at,
                              t_solve=t_solve, t_total=t_total, newton=total_it)))
    return 0 if failed_at is None else 1


if __name__ == "__main__":
    sys.exit(main())
