//! Detection and localisation of special points and stop events inside one accepted step.
//!
//! Between the base point `A` (`sigma = 0`) and the new point `B` (`sigma = ds`), every point of
//! the branch is the PALC corrector from `A` with step `sigma` (same tangent `t_A`, hyperplane
//! at distance `sigma`), so an event is the root of a test function `f(sigma)` on `[0, ds]`:
//!
//! | event | detected when | test function |
//! |---|---|---|
//! | fold | `dp/ds` changes sign | `t_p(sigma)` (the bordered tangent's load component) |
//! | branch point | stability index changes, no fold, `B` before the discretisation's spurious onset (`past_spurious_onset`) | `+-|lambda_0|`: the eigenvalue of `K` nearest zero, signed `+` while the index equals `A`'s |
//! | convexity loss | first Gauss point with `is_convex` false | the smallest convexity margin over the Gauss points (`SectionLaw::convexity_margin`); `+1` convex, `-1` not (bisection) where its signs at the ends disagree with `is_convex` |
//! | load bound | `p` passes `p_min` / `p_max` | `p - bound` |
//! | monitor bound | `|q|` reaches the bound | `|q| - bound` |
//!
//! Roots are found by the Illinois variant of regula falsi (bisection for the boolean test),
//! each evaluation one corrector solve (`O(N)`), until the bracket is below
//! `localisation_tol * ds` or `max_localisation_iterations` is reached (then the special point
//! is reported with `localised = false` and its bracket). A fold together with an index change
//! of 2 or more in one step is split by halving the step first (`needs_separation`), unless `B`
//! is past the spurious onset. Past it (the strip's elements under a compressive strain beyond
//! their tabulated onset) index changes are neither located nor separated: on the post-buckled
//! platen column (L/H 10, 80 x 4) they come 2 to 8 at a time, element-scale modes, and locating
//! each took most of a long trace's time. Such a step is still checked for continuity: a few
//! bisection correctors on the index (`SPURIOUS_CONTINUITY_CHECKS`), and one that fails makes
//! the step suspect, as a failed localisation does.

use super::options::ContinuationOptions;
use super::palc::{Continuation, Solved, State};
use super::{
    convexity_margin, first_non_convex, least_convex, past_spurious_onset, SpecialKind,
    SpecialPoint, StopReason,
};
use softbeam_incremental::{Discretisation, Linearisation};

/// Correctors of the continuity check of a step whose index changes past the spurious onset
/// (bisection on the index to `ds / 16`). Measured on the bonded strip cantilever (L/H 5,
/// 40 x 8 graded 8:1, to F L^2/EI = 10): without the check the step from 4.87 to 5.07 was
/// accepted across the fold at 4.9124 onto another branch; 2, 4 or 8 checks all find that
/// fold (the same digits as full localisation). Cost: 40 x 4 platen column, 100 points:
/// 0.84 s unchecked, 1.36 s with 4, 1.72 s with 8 (4.3 s with localisation).
const SPURIOUS_CONTINUITY_CHECKS: usize = 4;

/// One event found inside a step, ready to deliver.
pub(crate) struct Event {
    pub sigma: f64,
    pub state: State,
    pub special: Option<SpecialPoint>,
    pub stop: Option<StopReason>,
}

/// Relative residual tolerance of the eigenpairs used by the branch-point test function
/// (relative to `max |K_ij|`; bending eigenvalues of a slender beam are ~`12 s^2` times smaller
/// than the axial scale, so a loose tolerance would leave a poor null vector).
const EIG_TOL: f64 = 1e-12;

/// `dp/ds` at the base `a` for the fold test of the step to `b`: the tangent's; or, where it
/// vanishes (the start of a pitchfork branch switched onto with the tangent `(phi, 0)`:
/// `|t_p| / p_ref <= 1e-9` of the unit tangent), the direction in which `p` left the base
/// over the step, `p_B - p_A`. A branch that leaves `A` with `dp/ds = 0`, ends below `p_A` and
/// arrives at `B` with `dp/ds > 0` turned in between (a subcritical pitchfork whose fold lies
/// inside the first step); the tangent's zero would hide it.
pub(crate) fn base_slope(wp: f64, a: &super::palc::Base, b_p: f64) -> f64 {
    if a.t.p.abs() * wp.sqrt() > 1e-9 {
        a.t.p
    } else {
        b_p - a.p
    }
}

/// The events a step from the base `a` to `b` shows at its ends, each where its detection is
/// on: a fold (`dp/ds` changes sign against [`base_slope`]) and, without a fold, a change of
/// the stability index.
pub(crate) fn tangent_events(
    opts: &ContinuationOptions,
    wp: f64,
    a: &super::palc::Base,
    b: &State,
) -> (bool, bool) {
    let fold = opts.detect_folds && base_slope(wp, a, b.p) * b.tangent.p < 0.0;
    let index_changed = opts.detect_branch_points
        && !fold
        && matches!((a.index, b.index), (Some(i), Some(j)) if i != j);
    (fold, index_changed)
}

/// True when a fold and a stability change of two or more share one step: halve to separate.
pub(crate) fn needs_separation(
    disc: &Discretisation,
    opts: &ContinuationOptions,
    wp: f64,
    a: &super::palc::Base,
    b: &State,
) -> bool {
    if !opts.detect_folds || base_slope(wp, a, b.p) * b.tangent.p >= 0.0 {
        return false;
    }
    match (a.index, b.index) {
        (Some(i), Some(j)) => i.abs_diff(j) >= 2 && past_spurious_onset(disc, &b.u).is_none(),
        _ => false,
    }
}

/// A probe of the test function at one corrected point.
struct Probe {
    value: f64,
    state: State,
    eig: Option<(f64, Vec<f64>)>,
}

struct Located {
    sigma: f64,
    probe: Probe,
    bracket: (f64, f64),
    bracket_p: (f64, f64),
    localised: bool,
    iterations: usize,
    /// The corrector failed inside the bracket (at the regula-falsi point and at the midpoint):
    /// no continuous branch joins the bracketing points along the hyperplanes of the step.
    broken: bool,
}

/// Illinois regula falsi on `[0, ds]` with `f(0) = fa`, `f(ds) = fb` of opposite signs.
/// `after`: report the end of the final bracket on `B`'s side (first state past the event)
/// rather than the last iterate.
#[allow(clippy::too_many_arguments)]
fn localise(
    c: &mut Continuation<'_>,
    ds: f64,
    a_end: Probe,
    b_end: Probe,
    boolean: bool,
    after: bool,
    ftol: f64,
    test: &mut dyn FnMut(&mut Continuation<'_>, Solved) -> Probe,
) -> Located {
    let tol = c.opts.localisation_tol * ds;
    let max_it = c.opts.max_localisation_iterations;
    let (mut a, mut b) = (0.0, ds);
    let (mut fa, mut fb) = (a_end.value, b_end.value);
    let (mut pa, mut pb) = (a_end.state.p, b_end.state.p);
    let sa = fa.signum();
    let mut best_a = a_end;
    let mut best_b = b_end;
    let mut last_a = true;
    let mut side = 0i32;
    let mut localised = false;
    let mut broken = false;
    let mut iterations = 0;
    for _ in 0..max_it {
        if b - a <= tol {
            localised = true;
            break;
        }
        let mut x = if boolean {
            0.5 * (a + b)
        } else {
            (a * fb - b * fa) / (fb - fa)
        };
        if !(x.is_finite() && x > a && x < b) {
            x = 0.5 * (a + b);
        }
        let sol = match c.correct(x) {
            Ok(s) => s,
            Err(_) => {
                let mid = 0.5 * (a + b);
                if x == mid {
                    broken = true;
                    break;
                }
                x = mid;
                match c.correct(x) {
                    Ok(s) => s,
                    Err(_) => {
                        broken = true;
                        break;
                    }
                }
            }
        };
        iterations += 1;
        let pr = test(c, sol);
        let fx = pr.value;
        if fx.is_nan() {
            break;
        }
        if fx.signum() == sa && fx != 0.0 {
            a = x;
            fa = fx;
            pa = pr.state.p;
            if side == -1 && !boolean {
                fb *= 0.5;
            }
            side = -1;
            best_a = pr;
            last_a = true;
        } else {
            b = x;
            fb = fx;
            pb = pr.state.p;
            if side == 1 && !boolean {
                fa *= 0.5;
            }
            side = 1;
            best_b = pr;
            last_a = false;
        }
        if fx.abs() <= ftol {
            localised = true;
            break;
        }
    }
    if b - a <= tol {
        localised = true;
    }
    let use_b = after || !last_a;
    let (sigma, probe) = if use_b { (b, best_b) } else { (a, best_a) };
    Located {
        sigma,
        probe,
        bracket: (a, b),
        bracket_p: (pa, pb),
        localised,
        iterations,
        broken,
    }
}

fn plain(state: State, value: f64) -> Probe {
    Probe {
        value,
        state,
        eig: None,
    }
}

/// The eigenpair of `K` nearest zero at a corrected point, consuming its factorisation.
fn nearest_eigen(sol: Solved, start: Option<&[f64]>) -> (State, Option<(f64, Vec<f64>)>) {
    let lin = Linearisation {
        tangent: sol.k,
        factor: sol.factor,
    };
    let e = lin
        .eigenpairs_near_zero(1, EIG_TOL, start)
        .ok()
        .and_then(|v| v.into_iter().next())
        .map(|e| (e.value, e.vector));
    (sol.st, e)
}

fn bp_probe(sol: Solved, index_a: Option<usize>, start: Option<&[f64]>) -> Probe {
    let idx = sol.st.index;
    let (state, eig) = nearest_eigen(sol, start);
    let value = match (&eig, idx, index_a) {
        (Some((lam, _)), Some(i), Some(ia)) => {
            if i == ia {
                lam.abs()
            } else {
                -lam.abs()
            }
        }
        _ => f64::NAN,
    };
    Probe { value, state, eig }
}

fn special(
    c: &Continuation<'_>,
    kind: SpecialKind,
    loc: &Located,
    index_change: (Option<usize>, Option<usize>),
) -> SpecialPoint {
    let s0 = c.base().s;
    let (eigenvalue, null_vector, branch_tangent) = match (&kind, &loc.probe.eig) {
        (SpecialKind::BranchPoint, Some((l, v))) => (
            Some(*l),
            Some(v.clone()),
            Some(loc.probe.state.tangent.clone()),
        ),
        (SpecialKind::BranchPoint, None) => (None, None, Some(loc.probe.state.tangent.clone())),
        _ => (None, None, None),
    };
    SpecialPoint {
        kind,
        p: loc.probe.state.p,
        s: s0 + loc.sigma,
        bracket_p: loc.bracket_p,
        bracket_s: (s0 + loc.bracket.0, s0 + loc.bracket.1),
        localised: loc.localised,
        iterations: loc.iterations,
        index_change,
        eigenvalue,
        null_vector,
        branch_tangent,
    }
}

/// All events between the base and the accepted step `b` (step `ds`), sorted by arclength and
/// cut after the first stop event. Returns them, `B`'s state, and whether the step is
/// suspect: a fold or branch point whose localisation found no corrected point inside its
/// bracket (the corrector failed there), i.e. `B` is not joined to `A` by a continuous branch
/// along the step's hyperplanes -- the step jumped, e.g. from the primary path of an imperfect
/// column past its fold onto the complementary path (the index change then looks like a
/// branch point that cannot be localised). The caller halves such a step.
pub(crate) fn scan(c: &mut Continuation<'_>, b: Solved, ds: f64) -> (Vec<Event>, State, bool) {
    let opts = c.opts.clone();
    let base = c.base().clone();
    let disc = c.disc;
    let mut out: Vec<Event> = Vec::new();
    let mut suspect = false;
    let slope_a = base_slope(c.metric.wp, &base, b.st.p);
    let (fold, index_changed) = tangent_events(&opts, c.metric.wp, &base, &b.st);
    // (An `O(N)` pass over the strip's Gauss points: only for a step whose index changed.)
    let spurious = index_changed && past_spurious_onset(disc, &b.st.u).is_some();
    let bp = index_changed && !spurious;
    if spurious {
        // Not located, but the step must still join A to B: bisection on the index, and a
        // corrector that fails inside the bracket makes the step suspect, as in `localise`.
        let (mut lo, mut hi) = (0.0, ds);
        for _ in 0..SPURIOUS_CONTINUITY_CHECKS {
            let x = 0.5 * (lo + hi);
            match c.correct(x) {
                Ok(s) if s.st.index == base.index => lo = x,
                Ok(_) => hi = x,
                Err(_) => {
                    suspect = true;
                    break;
                }
            }
        }
    }
    let mut b_state = if bp {
        // The branch-point test needs K at both ends: A's from a zero step.
        let ia = base.index;
        let pb = bp_probe(b, ia, None);
        let b_state = pb.state.clone();
        if let Ok(sa) = c.correct(0.0) {
            let start = pb.eig.as_ref().map(|e| e.1.clone());
            let pa = bp_probe(sa, ia, start.as_deref());
            if pa.value.is_finite() && pb.value.is_finite() {
                let mut prev = start;
                let mut test = |_: &mut Continuation<'_>, s: Solved| {
                    let pr = bp_probe(s, ia, prev.as_deref());
                    if let Some(e) = &pr.eig {
                        prev = Some(e.1.clone());
                    }
                    pr
                };
                let loc = localise(c, ds, pa, pb, false, false, 0.0, &mut test);
                suspect |= loc.broken && !loc.localised;
                let sp = special(c, SpecialKind::BranchPoint, &loc, (ia, b_state.index));
                out.push(Event {
                    sigma: loc.sigma,
                    state: loc.probe.state,
                    special: Some(sp),
                    stop: None,
                });
            }
        }
        b_state
    } else {
        b.st
    };
    let a_state = || State {
        u: base.u.clone(),
        p: base.p,
        residual: 0.0,
        iterations: 0,
        tangent: base.t.clone(),
        index: base.index,
        lagged: base.lagged,
        convex: Some(base.convex),
    };
    if fold {
        // (A zero slope at A gets the sign of `base_slope` and B's magnitude: the first
        // regula-falsi point is then the midpoint.)
        let fa = if slope_a == base.t.p {
            base.t.p
        } else {
            slope_a.signum() * b_state.tangent.p.abs()
        };
        let pa = plain(a_state(), fa);
        let pb = plain(b_state.clone(), b_state.tangent.p);
        let mut test = |_: &mut Continuation<'_>, s: Solved| {
            let v = s.st.tangent.p;
            plain(s.st, v)
        };
        let loc = localise(c, ds, pa, pb, false, false, 1e-14, &mut test);
        suspect |= loc.broken && !loc.localised;
        let sp = special(c, SpecialKind::Fold, &loc, (base.index, b_state.index));
        out.push(Event {
            sigma: loc.sigma,
            state: loc.probe.state,
            special: Some(sp),
            stop: None,
        });
    }
    // `B`'s Gauss points searched once: for a loss inside the step, and as `B`'s convexity
    // for the next step (`State::convex`).
    let b_non_convex = opts
        .detect_convexity_loss
        .then(|| first_non_convex(disc, &b_state.u));
    b_state.convex = b_non_convex.as_ref().map(Option::is_none);
    if base.convex {
        if let Some(Some((x, strain))) = b_non_convex {
            // Regula falsi on the smallest convexity margin where its signs at A and B agree
            // with the convexity test (30 bisection steps to 1e-9 before, about 8 now);
            // otherwise bisection on the test itself.
            let margins = (
                convexity_margin(disc, &base.u).unwrap_or(f64::NAN),
                convexity_margin(disc, &b_state.u).unwrap_or(f64::NAN),
            );
            let continuous = margins.0 > 0.0 && margins.1 < 0.0;
            let (fa, fb) = if continuous { margins } else { (1.0, -1.0) };
            let pa = plain(a_state(), fa);
            let pb = plain(b_state.clone(), fb);
            let mut test = |c: &mut Continuation<'_>, s: Solved| {
                let v = if continuous {
                    convexity_margin(c.disc, &s.st.u).unwrap_or(f64::NAN)
                } else if first_non_convex(c.disc, &s.st.u).is_none() {
                    1.0
                } else {
                    -1.0
                };
                plain(s.st, v)
            };
            let loc = localise(c, ds, pa, pb, !continuous, true, 0.0, &mut test);
            // The located state's first non-convex point; where round-off leaves every margin
            // there a hair above zero (the localisation stops on a bracket, the convexity test
            // and the margin can differ in the last bits), its least convex one, the point at
            // the loss (not `B`'s, past it).
            let at = &loc.probe.state.u;
            let (x, strain) = first_non_convex(disc, at)
                .or_else(|| least_convex(disc, at))
                .unwrap_or((x, strain));
            let sp = special(
                c,
                SpecialKind::LawLimit(super::LawLimitEvent::NonConvex { x, strain }),
                &loc,
                (base.index, b_state.index),
            );
            out.push(Event {
                sigma: loc.sigma,
                state: loc.probe.state,
                special: Some(sp),
                stop: opts
                    .stop_at_convexity_loss
                    .then_some(StopReason::ConvexityLoss { x, strain }),
            });
        }
    }
    for bound in [opts.p_max, opts.p_min] {
        let crossed = if bound == opts.p_max {
            base.p < bound && b_state.p >= bound
        } else {
            base.p > bound && b_state.p <= bound
        };
        if !crossed {
            continue;
        }
        let pa = plain(a_state(), base.p - bound);
        let pb = plain(b_state.clone(), b_state.p - bound);
        let mut test = |_: &mut Continuation<'_>, s: Solved| {
            let v = s.st.p - bound;
            plain(s.st, v)
        };
        let ftol = 1e-13 * bound.abs().max(f64::MIN_POSITIVE);
        let loc = localise(c, ds, pa, pb, false, false, ftol, &mut test);
        out.push(Event {
            sigma: loc.sigma,
            state: loc.probe.state,
            special: None,
            stop: Some(StopReason::LoadBound { p: bound }),
        });
    }
    if let Some(m) = opts.monitor {
        let qa = m.quantity.value(disc, &base.u).abs();
        let qb = m.quantity.value(disc, &b_state.u).abs();
        if qa < m.bound && qb >= m.bound {
            let pa = plain(a_state(), qa - m.bound);
            let pb = plain(b_state.clone(), qb - m.bound);
            let mut test = |c: &mut Continuation<'_>, s: Solved| {
                let v = m.quantity.value(c.disc, &s.st.u).abs() - m.bound;
                plain(s.st, v)
            };
            let loc = localise(c, ds, pa, pb, false, false, 1e-13 * m.bound, &mut test);
            let value = m.quantity.value(disc, &loc.probe.state.u);
            out.push(Event {
                sigma: loc.sigma,
                state: loc.probe.state,
                special: None,
                stop: Some(StopReason::MonitorBound { value }),
            });
        }
    }
    out.sort_by(|x, y| {
        x.sigma
            .partial_cmp(&y.sigma)
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    if let Some(i) = out.iter().position(|e| e.stop.is_some()) {
        out.truncate(i + 1);
    }
    (out, b_state, suspect)
}
