//! Critical loads along the fundamental (pre-buckling) path.
//!
//! The fundamental path `u(p)` is followed by Newton's method in the load parameter (secant
//! predictor, adaptive steps); at every converged state the inertia of the tangent (negative
//! pivots of its `LDL^T`) is the stability index. Where the index rises between two states, the
//! tangent became singular in between: the bracket is narrowed by bisection on the index until
//! it holds one simple crossing, and the critical load is then located by Brent's method
//! (argmin, via `softbeam_model::roots::brent`) on the test function
//! `tau(p) = lambda_0(K(u(p), p))`, the signed eigenvalue of the tangent nearest zero
//! (shift-invert subspace iteration), to a relative tolerance of `rtol` (default `1e-10`).
//!
//! Each critical point is classified with its null vector `phi` and the load vector
//! `f = -dR/dp`: a **bifurcation** when `|phi . f| / (|phi| |f|)` is at round-off level (the
//! mode breaks the symmetry of the loading), a **limit point** otherwise. A point is
//! `localised` when its final bracket is known to be within `rtol |p|` of it: the
//! half-width of a bisection bracket, or Brent's stated bound
//! ([`softbeam_model::roots::brent_error_bound`]) when Brent converged.
//!
//! When Newton fails on the fundamental path at the smallest load step, load control cannot
//! tell a fold of the path from a solver failure. The path is then continued by
//! pseudo-arclength from the last converged state ([`crate::continuation`], fold detection
//! only): a fold (converged states on both sides, `dp/ds` changing sign) is reported as
//! [`CriticalError::LimitPoint`] at its localised load; anything else is
//! [`CriticalError::Solve`] with the last converged state.
//!
//! Cost per test-function evaluation: one Newton solve (a few banded factorisations, `O(N)`)
//! and one subspace iteration (`O(N)` per sweep).
//!
//! **Fast path** (default, [`CriticalOptions::fast_path`]): before the scan, Newton's method on
//! `R = 0, tau = 0` from the linearised estimate, each point confirmed by the inertia of the
//! shifted tangent (module `critical::fast`): 4 assemblies and 5 factorisations for one point
//! of the 200-element pinned column, against 30 of the scan. Its points agree with the scan's to
//! `1e-10` (tests); where it cannot confirm every point (a limit point, an estimate far from the
//! finite-strain load, a multiple eigenvalue ...) the scan runs and [`CriticalReport::method`]
//! carries the reason.

use serde::{Deserialize, Serialize};
use softbeam_incremental::band::BandMatrix;
use softbeam_incremental::newton::norm2;
use softbeam_incremental::{
    solve, Discretisation, Linearisation, LinearisationError, NewtonOptions, SolveError, Stats,
};
use std::cell::RefCell;
use thiserror::Error;

use crate::linear_buckling::{linear_buckling_to, LinearBucklingError, LinearBucklingMode};

mod fast;

/// Options of the critical-load search.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CriticalOptions {
    /// Largest load parameter scanned (default: 100 x the linearised estimate).
    pub max_load: Option<f64>,
    /// First load step (default: the linearised estimate / 8).
    pub initial_step: Option<f64>,
    /// Most load steps on the fundamental path.
    pub max_steps: usize,
    /// Relative tolerance on the located critical load.
    pub rtol: f64,
    /// Newton options for the fundamental path.
    pub newton: NewtonOptions,
    /// Try Newton's method on the critical-point conditions from the linearised estimates
    /// first (`critical::fast`), confirmed by inertia; the scan runs when this is off or the
    /// fast path cannot confirm its points ([`CriticalReport::method`] says which ran).
    #[serde(default = "fast_path_default")]
    pub fast_path: bool,
}

fn fast_path_default() -> bool {
    true
}

impl Default for CriticalOptions {
    fn default() -> Self {
        Self {
            max_load: None,
            initial_step: None,
            max_steps: 400,
            rtol: 1e-10,
            newton: NewtonOptions {
                rtol: 1e-12,
                ..NewtonOptions::default()
            },
            fast_path: true,
        }
    }
}

/// Kind of a critical point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum CriticalKind {
    /// The null vector is orthogonal to the load: a symmetry-breaking bifurcation.
    Bifurcation,
    /// The null vector has a load component: a limit point (fold) of the path.
    LimitPoint,
}

/// A critical point of the fundamental path.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CriticalPoint {
    /// Stability index just past this point (1 for the first critical load, ...).
    pub order: usize,
    /// Critical load parameter.
    pub p: f64,
    /// Classification.
    pub kind: CriticalKind,
    /// Bracket `(p_a, p_b)` that was narrowed.
    pub bracket: (f64, f64),
    /// Whether the location converged to `rtol`.
    pub localised: bool,
    /// `|phi . f| / (|phi| |f|)`: ~0 for a bifurcation.
    pub load_alignment: f64,
    /// Midline stretch `a` at the Gauss point nearest `X = L/2`.
    pub stretch_mid: f64,
    /// `1 - a` there, without cancellation (full relative precision for slender beams).
    pub strain_mid: f64,
    /// Smallest midline stretch along the beam.
    pub stretch_min: f64,
    /// The state `u` at the critical load.
    pub state: Vec<f64>,
    /// The incremental mode (null vector of the tangent), unit 2-norm.
    pub mode: Vec<f64>,
}

/// The result of a critical-load search.
#[derive(Debug, Clone, PartialEq)]
pub struct CriticalReport {
    /// Critical points in increasing load.
    pub points: Vec<CriticalPoint>,
    /// The linearised (`K0 + p KG`) estimate of the first critical load, if it exists.
    pub linear_estimate: Option<f64>,
    /// Work counters (of the fast path's attempt too when the scan ran after it).
    pub stats: Stats,
    /// Which search found the points.
    pub method: SearchMethod,
}

/// How a critical-load search found its points.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SearchMethod {
    /// Newton's method on the critical-point conditions from the linearised estimates, each
    /// point confirmed by the inertia of the shifted tangent (`critical::fast`).
    Newton,
    /// The scan of the fundamental path: inertia brackets, Brent's method on `tau`.
    Scan {
        /// Why the fast path's result was not used (`None`: it was not tried,
        /// [`CriticalOptions::fast_path`] is off).
        fallback: Option<String>,
    },
}

/// Why a critical-load search stopped short. Every variant keeps the points found so far.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum CriticalError {
    /// The scan reached its load bound or step limit.
    #[error("found {} of {wanted} critical points up to p = {searched_to:.6e}", found.len())]
    NotFound {
        /// How many were asked for.
        wanted: usize,
        /// The largest load scanned.
        searched_to: f64,
        /// Points found.
        found: Vec<CriticalPoint>,
    },
    /// The fundamental path has a fold (limit point) at which load control stops: confirmed
    /// by pseudo-arclength continuation (converged states on both sides, `dp/ds` changes sign).
    #[error("the fundamental path has a limit point at p = {p:.6e} (bracket {bracket:?}); load-controlled scanning stops there")]
    LimitPoint {
        /// The fold's load (localised on the continuation's bracket).
        p: f64,
        /// Loads of the converged states on either side of the fold.
        bracket: (f64, f64),
        /// Whether the fold's bracket shrank to the continuation's localisation tolerance.
        localised: bool,
        /// Points found before it.
        found: Vec<CriticalPoint>,
    },
    /// Newton failed on the fundamental path (not at a confirmed fold).
    #[error("fundamental path at p = {p:.6e}: {source}{}", last.as_ref().map_or(String::new(), |l| format!(" (last converged state at p = {:.6e})", l.p)))]
    Solve {
        /// Load.
        p: f64,
        /// Cause.
        source: SolveError,
        /// Points found before.
        found: Vec<CriticalPoint>,
        /// The last converged state of the fundamental path before the failure (`None` when
        /// the start itself failed).
        last: Option<ConvergedState>,
    },
    /// The tangent could not be factored or left the law's domain.
    #[error("linearisation at p = {p:.6e}: {source}")]
    Linearisation {
        /// Load.
        p: f64,
        /// Cause.
        source: LinearisationError,
    },
    /// No scale for the load steps could be found (the scan's first load step comes from the
    /// linearised estimate unless [`CriticalOptions::initial_step`] gives it).
    #[error(
        "no load scale: {0}, so the scan has no first load step (a library caller can give CriticalOptions::initial_step)"
    )]
    NoScale(LinearBucklingError),
}

/// A converged state of the fundamental path.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvergedState {
    /// Load parameter.
    pub p: f64,
    /// Unknowns.
    pub u: Vec<f64>,
}

struct PathState {
    p: f64,
    u: Vec<f64>,
    index: usize,
    /// The tangent at `(u, p)` from the Newton solve that produced the state.
    tangent: Option<BandMatrix>,
}

struct Ctx<'a> {
    d: &'a Discretisation,
    opts: CriticalOptions,
    stats: RefCell<Stats>,
    /// The last eigenvector of the test function: the start of the next subspace iteration.
    last_mode: RefCell<Option<Vec<f64>>>,
}

impl Ctx<'_> {
    fn equilibrium(
        &self,
        guess: &[f64],
        p: f64,
    ) -> Result<(Vec<f64>, Option<BandMatrix>), SolveError> {
        let mut st = self.stats.borrow_mut();
        solve(self.d, guess, p, &self.opts.newton, &mut st).map(|e| (e.u, e.tangent))
    }

    /// The linearisation of a state, reusing the tangent its Newton solve assembled.
    fn linearise(&self, s: &PathState) -> Result<Linearisation, LinearisationError> {
        self.stats.borrow_mut().factorisations += 1;
        match &s.tangent {
            Some(k) => Ok(Linearisation::from_tangent(k.clone())?),
            None => Linearisation::at(self.d, &s.u, s.p),
        }
    }

    fn index(&self, s: &PathState) -> Result<usize, CriticalError> {
        let lin = self
            .linearise(s)
            .map_err(|source| CriticalError::Linearisation { p: s.p, source })?;
        Ok(self.d.stability_index(&lin.factor).unwrap_or(usize::MAX))
    }

    fn state(&self, a: &PathState, b: &PathState, p: f64) -> Result<PathState, SolveError> {
        // Linear interpolation between the bracketing states as the predictor.
        let t = (p - a.p) / (b.p - a.p);
        let guess: Vec<f64> = a.u.iter().zip(&b.u).map(|(x, y)| x + t * (y - x)).collect();
        let (u, tangent) = self.equilibrium(&guess, p)?;
        Ok(PathState {
            p,
            u,
            index: 0,
            tangent,
        })
    }
}

/// The first `count` critical points of a scene's fundamental path: by the Newton fast path
/// when [`CriticalOptions::fast_path`] is on and it confirms all of them (`critical::fast`),
/// by the scan otherwise.
pub fn critical_points(
    d: &Discretisation,
    count: usize,
    opts: &CriticalOptions,
) -> Result<CriticalReport, CriticalError> {
    let mut stats = Stats::default();
    // The scan's linearised estimate (1 mode to 1e-4: it only sets the load steps), computed
    // once: the fast path may need the same one.
    let mut linear_result = None;
    let fallback = if opts.fast_path {
        match fast_search(d, count, opts, &mut linear_result, &mut stats) {
            Ok((points, linear_estimate)) => {
                return Ok(CriticalReport {
                    points,
                    linear_estimate,
                    stats,
                    method: SearchMethod::Newton,
                })
            }
            Err(why) => Some(why),
        }
    } else {
        None
    };
    let linear_result = linear_result.unwrap_or_else(|| linear_buckling_to(d, 1, 1e-4));
    scan(d, count, opts, linear_result, stats, fallback)
}

type LinearResult = Result<Vec<LinearBucklingMode>, LinearBucklingError>;

/// The fast path over the first `count` points (`critical::fast`). One point: Newton from the
/// unloaded state first; when that does not confirm the first critical point, and for more
/// points, one Newton search per linearised estimate (`linear_buckling_to`, `count` modes to
/// `1e-4`; for one point it is the scan's estimate, kept in `linear_cache`), each state
/// predicted from the previous point along its path tangent ([`chain`]); for more points,
/// when that chain fails, again with the first point from the unloaded state. The confirmed orders must be
/// exactly `1..=count` in increasing load. The points and the linearised estimate of the
/// first, or the reasons why not.
fn fast_search(
    d: &Discretisation,
    count: usize,
    opts: &CriticalOptions,
    linear_cache: &mut Option<LinearResult>,
    stats: &mut Stats,
) -> Result<(Vec<CriticalPoint>, Option<f64>), String> {
    if opts.rtol < fast::MIN_RTOL {
        return Err(format!(
            "rtol = {:e} is below the fast path's floor {:e}",
            opts.rtol,
            fast::MIN_RTOL
        ));
    }
    if count == 0 {
        return Err("no critical point asked for".into());
    }
    let unloaded_failure = if count == 1 {
        match unloaded_first_point(d, opts, stats) {
            Ok((pt, _, linear)) => return Ok((fast_records(d, &[pt], opts), linear)),
            Err(e) => e,
        }
    } else {
        String::new()
    };
    let more: LinearResult;
    let estimates: &[LinearBucklingMode] = if count == 1 {
        match linear_cache.get_or_insert_with(|| linear_buckling_to(d, 1, 1e-4)) {
            Ok(m) => m,
            Err(e) => return Err(format!("{unloaded_failure}; no linearised estimate: {e}")),
        }
    } else {
        more = linear_buckling_to(d, count, 1e-4);
        match &more {
            Ok(m) => m,
            Err(e) => return Err(format!("no linearised estimates: {e}")),
        }
    };
    let prefix = if unloaded_failure.is_empty() {
        String::new()
    } else {
        format!("{unloaded_failure}; ")
    };
    if estimates.len() < count {
        return Err(format!(
            "{prefix}{} linearised estimates for {count} critical points",
            estimates.len()
        ));
    }
    let max_load = opts.max_load.unwrap_or(100.0 * estimates[0].p);
    let points = match chain(d, estimates, count, None, max_load, opts, stats) {
        Ok(points) => points,
        Err(e) if count > 1 => {
            // The first estimate's search can fail where the unloaded one converges (the
            // strip at L/H = 20, two points, Q4 16 x 4: no convergence in 12 iterations from
            // the first estimate): the chain again from that point.
            let (pt, t, _) =
                unloaded_first_point(d, opts, stats).map_err(|u| format!("{e}; {u}"))?;
            chain(d, estimates, count, Some((pt, t)), max_load, opts, stats)
                .map_err(|e2| format!("{e}; from the unloaded state's first point: {e2}"))?
        }
        Err(e) => return Err(format!("{prefix}{e}")),
    };
    Ok((fast_records(d, &points, opts), Some(estimates[0].p)))
}

/// The first critical point by Newton from the unloaded state (`fast::Start::Unloaded`), with
/// its path tangent and the linearised estimate of its first step; an error unless it
/// confirms order 1 below the scan's load bound (`max_load`, by default 100 x that estimate).
fn unloaded_first_point(
    d: &Discretisation,
    opts: &CriticalOptions,
    stats: &mut Stats,
) -> Result<(fast::FastPoint, Vec<f64>, Option<f64>), String> {
    let max_load = opts.max_load.unwrap_or(f64::INFINITY);
    let (pt, t, linear) = fast::newton_point(d, fast::Start::Unloaded, max_load, opts, stats)
        .map_err(|e| format!("from the unloaded state: {e}"))?;
    let bound = opts
        .max_load
        .or(linear.map(|l| 100.0 * l))
        .unwrap_or(f64::INFINITY);
    if pt.order == 1 && pt.p <= bound {
        Ok((pt, t, linear))
    } else {
        Err(format!(
            "from the unloaded state: a critical point of order {} at p = {:e}",
            pt.order, pt.p
        ))
    }
}

/// One Newton search per linearised estimate of the first `count`, each start state predicted
/// from the previous point along its path tangent (the first from the zero state), or after
/// `first` (a point of order 1 and its path tangent) for the estimates from the second on.
/// The points sorted by order, which must be exactly `1..=count` in increasing load.
fn chain(
    d: &Discretisation,
    estimates: &[LinearBucklingMode],
    count: usize,
    first: Option<(fast::FastPoint, Vec<f64>)>,
    max_load: f64,
    opts: &CriticalOptions,
    stats: &mut Stats,
) -> Result<Vec<fast::FastPoint>, String> {
    let mut points: Vec<fast::FastPoint> = Vec::with_capacity(count);
    let mut tangent: Option<Vec<f64>> = None;
    let skip = usize::from(first.is_some());
    if let Some((pt, t)) = first {
        tangent = Some(without_mode(t, &pt.mode));
        points.push(pt);
    }
    for est in estimates.iter().take(count).skip(skip) {
        let u = match (points.last(), &tangent) {
            (Some(last), Some(t)) if t.len() == last.u.len() => last
                .u
                .iter()
                .zip(t)
                .map(|(u, t)| u + (est.p - last.p) * t)
                .collect(),
            _ => vec![0.0; d.ndof()],
        };
        let start = fast::Start::Estimate {
            p: est.p,
            mode: &est.mode,
            u,
        };
        let (point, t, _) = fast::newton_point(d, start, max_load, opts, stats)
            .map_err(|e| format!("from the linearised estimate p = {:e}: {e}", est.p))?;
        tangent = Some(without_mode(t, &point.mode));
        points.push(point);
    }
    points.sort_by_key(|a| a.order);
    for (i, pt) in points.iter().enumerate() {
        if pt.order != i + 1 {
            return Err(format!(
                "the points' confirmed orders are {:?}, not 1..={count}",
                points.iter().map(|q| q.order).collect::<Vec<_>>()
            ));
        }
        if i > 0 && pt.p <= points[i - 1].p {
            return Err(format!(
                "critical point {} (p = {:e}) is not above point {i} (p = {:e})",
                i + 1,
                pt.p,
                points[i - 1].p
            ));
        }
    }
    Ok(points)
}

/// The path tangent `t` near a critical point without its component along the point's mode
/// (the predictor of the next point's start state). At a bifurcation the tangent is orthogonal
/// to the mode in exact arithmetic (the fast path requires the mode orthogonal to the load);
/// next to the singular tangent it carries an amplified round-off component along the mode
/// (on the strip predicted stretches of -1e6 were measured).
fn without_mode(t: Vec<f64>, mode: &[f64]) -> Vec<f64> {
    let along: f64 = t.iter().zip(mode).map(|(a, b)| a * b).sum();
    t.iter().zip(mode).map(|(a, b)| a - along * b).collect()
}

/// The records of the fast path's points: bracket `p (1 -+ CONFIRM_WIDTH)` (the loads at which
/// the confirming shifts are reached to first order), localised when the last Newton step in
/// the load is within `rtol p`.
fn fast_records(
    d: &Discretisation,
    points: &[fast::FastPoint],
    opts: &CriticalOptions,
) -> Vec<CriticalPoint> {
    points
        .iter()
        .flat_map(|pt| {
            let half = fast::CONFIRM_WIDTH * pt.p.abs();
            point_records(
                d,
                &pt.u,
                pt.p,
                std::slice::from_ref(&pt.mode),
                pt.order - 1,
                (pt.p - half, pt.p + half),
                pt.last_step.abs() <= opts.rtol * pt.p.abs(),
            )
        })
        .collect()
}

/// The scan (module docs), continuing the counters of a fast-path attempt.
fn scan(
    d: &Discretisation,
    count: usize,
    opts: &CriticalOptions,
    linear_result: Result<Vec<LinearBucklingMode>, LinearBucklingError>,
    stats: Stats,
    fallback: Option<String>,
) -> Result<CriticalReport, CriticalError> {
    let ctx = Ctx {
        d,
        opts: *opts,
        stats: RefCell::new(stats),
        last_mode: RefCell::new(None),
    };
    // An unconverged estimate still gives the steps their scale.
    let linear = match &linear_result {
        Ok(m) => Some(m[0].p),
        Err(LinearBucklingError::NotConverged { estimate, .. }) => *estimate,
        Err(_) => None,
    };
    let step0 = match (opts.initial_step, linear) {
        (Some(s), _) => s,
        (None, Some(l)) => l / 8.0,
        (None, None) => {
            return Err(CriticalError::NoScale(
                linear_result
                    .err()
                    .unwrap_or(LinearBucklingError::NoBuckling),
            ))
        }
    };
    let max_load = opts
        .max_load
        .unwrap_or_else(|| 100.0 * linear.unwrap_or(step0 * 8.0));
    let mut found: Vec<CriticalPoint> = Vec::new();
    let n = d.ndof();
    let (u0, k0) = ctx
        .equilibrium(&vec![0.0; n], 0.0)
        .map_err(|source| CriticalError::Solve {
            p: 0.0,
            source,
            found: Vec::new(),
            last: None,
        })?;
    let mut cur = PathState {
        p: 0.0,
        u: u0,
        index: 0,
        tangent: k0,
    };
    cur.index = ctx.index(&cur)?;
    let mut prev: Option<PathState> = None;
    let mut dp = step0;
    let max_step = max_load / 4.0;
    for _ in 0..opts.max_steps {
        if found.len() >= count {
            break;
        }
        let p1 = (cur.p + dp).min(max_load);
        if p1 <= cur.p {
            break;
        }
        let guess: Vec<f64> = match &prev {
            Some(pv) => {
                let t = (p1 - cur.p) / (cur.p - pv.p);
                cur.u
                    .iter()
                    .zip(&pv.u)
                    .map(|(c, q)| c + t * (c - q))
                    .collect()
            }
            None => cur.u.clone(),
        };
        let it0 = ctx.stats.borrow().iterations;
        let (u1, k1) = match ctx.equilibrium(&guess, p1) {
            Ok(x) => x,
            Err(e) => {
                dp *= 0.5;
                if dp <= 1e-9 * cur.p.abs().max(step0) {
                    // Load control cannot step on: a fold of the path, or a solver failure.
                    return Err(match confirmed_fold(d, &cur, max_load) {
                        Some(fold) => CriticalError::LimitPoint {
                            p: fold.p,
                            bracket: fold.bracket_p,
                            localised: fold.localised,
                            found,
                        },
                        None => CriticalError::Solve {
                            p: p1,
                            source: e,
                            found,
                            last: Some(ConvergedState {
                                p: cur.p,
                                u: cur.u.clone(),
                            }),
                        },
                    });
                }
                continue;
            }
        };
        let iters = ctx.stats.borrow().iterations - it0;
        let mut next = PathState {
            p: p1,
            u: u1,
            index: 0,
            tangent: k1,
        };
        next.index = ctx.index(&next)?;
        if next.index > cur.index {
            locate(&ctx, &cur, &next, &mut found, count)?;
        }
        prev = Some(std::mem::replace(&mut cur, next));
        if iters <= 4 {
            dp = (dp * 1.5).min(max_step);
        } else if iters > 8 {
            dp *= 0.5;
        }
        if p1 >= max_load {
            break;
        }
    }
    if found.len() < count {
        return Err(CriticalError::NotFound {
            wanted: count,
            searched_to: cur.p,
            found,
        });
    }
    found.truncate(count);
    Ok(CriticalReport {
        points: found,
        linear_estimate: linear,
        stats: ctx.stats.into_inner(),
        method: SearchMethod::Scan { fallback },
    })
}

/// Pseudo-arclength continuation from the last converged state `cur` (at most
/// [`FOLD_SEARCH_POINTS`] points, up to `max_load`, fold detection only): the first fold of
/// the path beyond `cur.p`, if there is one. A fold is a sign change of `dp/ds` between two
/// converged points, localised on the step length between them.
fn confirmed_fold(
    d: &Discretisation,
    cur: &PathState,
    max_load: f64,
) -> Option<crate::continuation::SpecialPoint> {
    use crate::continuation::{Continuation, ContinuationOptions, SpecialKind};
    let opts = ContinuationOptions {
        p_max: max_load,
        max_points: FOLD_SEARCH_POINTS,
        detect_branch_points: false,
        detect_convexity_loss: false,
        ..ContinuationOptions::default()
    };
    let cont = Continuation::new(d, &cur.u, cur.p, opts).ok()?;
    cont.filter_map(|pt| pt.special)
        .find(|sp| sp.kind == SpecialKind::Fold)
}

/// Most continuation points spent confirming a fold after load control failed.
pub const FOLD_SEARCH_POINTS: usize = 200;

/// Whether `p_c`, located by bisection on `[lo, hi]` (the midpoint) or by a converged Brent
/// (error bound `brent_bound`), is within `rtol |p_c|` of the crossing.
fn within(p_c: f64, bound: f64, rtol: f64) -> bool {
    bound <= rtol * p_c.abs()
}

/// Locates every index crossing between `a` and `b` (`b.index > a.index`).
fn locate(
    ctx: &Ctx<'_>,
    a: &PathState,
    b: &PathState,
    found: &mut Vec<CriticalPoint>,
    count: usize,
) -> Result<(), CriticalError> {
    let rtol = ctx.opts.rtol;
    let copy = |s: &PathState| PathState {
        p: s.p,
        u: s.u.clone(),
        index: s.index,
        tangent: s.tangent.clone(),
    };
    // A single crossing on the scan bracket: Brent on tau directly when tau changes sign there.
    // tau (a Rayleigh quotient in strain form) stays accurate for very slender beams, where the
    // computed inertia of nearly singular states can be corrupted by round-off.
    if a.index + 1 == b.index {
        if let Some((p_c, bound)) = brent_on_tau(ctx, a, b)? {
            let localised = within(p_c, bound, rtol);
            found.extend(points_at(ctx, a, b, p_c, 1, localised)?);
            return Ok(());
        }
    }
    let mut lo = copy(a);
    while lo.index < b.index && found.len() < count {
        // Narrow [lo, hi] by bisection on the index until it holds exactly one crossing and is
        // short enough for the test function to be monotone, or until it collapses (a
        // multiple eigenvalue crossing at one load).
        let mut hi = copy(b);
        bisect_index(ctx, &mut lo, &mut hi, found, |lo, hi| {
            let width = hi.p - lo.p;
            let single = hi.index == lo.index + 1;
            (single && width <= 1e-3 * hi.p.abs()) || width <= rtol * hi.p.abs()
        })?;
        let multiplicity = hi.index - lo.index;
        let (p_c, localised) = if multiplicity == 1 {
            match brent_on_tau(ctx, &lo, &hi)? {
                Some((p, bound)) => (p, within(p, bound, rtol)),
                None => {
                    // tau did not bracket (another eigenvalue nearer zero) or Brent did not
                    // converge: bisection on the index down to rtol.
                    bisect_index(ctx, &mut lo, &mut hi, found, |lo, hi| {
                        hi.p - lo.p <= rtol * hi.p.abs()
                    })?;
                    let mid = 0.5 * (lo.p + hi.p);
                    (mid, within(mid, 0.5 * (hi.p - lo.p), rtol))
                }
            }
        } else {
            // A multiple crossing: the bisection bracket's half-width bounds the error.
            let mid = 0.5 * (lo.p + hi.p);
            (mid, within(mid, 0.5 * (hi.p - lo.p), rtol))
        };
        found.extend(points_at(ctx, &lo, &hi, p_c, multiplicity, localised)?);
        lo = hi;
    }
    Ok(())
}

/// The test function: the eigenvalue of `K(u(p), p)` nearest zero, evaluated as the strain-form
/// Rayleigh quotient of its eigenvector (see `Discretisation::second_variation`).
fn tau(ctx: &Ctx<'_>, lo: &PathState, hi: &PathState, p: f64) -> Result<f64, CriticalError> {
    let s = ctx
        .state(lo, hi, p)
        .map_err(|source| CriticalError::Solve {
            p,
            source,
            found: Vec::new(),
            last: Some(ConvergedState {
                p: lo.p,
                u: lo.u.clone(),
            }),
        })?;
    let lin = match ctx.linearise(&s) {
        Ok(l) => l,
        // Exactly singular to working precision: p is the critical load itself.
        Err(LinearisationError::Singular(_)) => return Ok(0.0),
        Err(source) => return Err(CriticalError::Linearisation { p, source }),
    };
    // The Rayleigh quotient is second-order in the eigenvector's error, so a residual of
    // 1e-9 ||K|| is plenty; the previous evaluation's vector starts the iteration.
    let start = ctx.last_mode.borrow().clone();
    let e = lin
        .eigenpairs_near_zero(1, 1e-9, start.as_deref())
        .map_err(|e| CriticalError::Linearisation {
            p,
            source: LinearisationError::Singular(e),
        })?;
    if let Some(first) = e.first() {
        *ctx.last_mode.borrow_mut() = Some(first.vector.clone());
    }
    let v = e
        .first()
        .map(|e| &e.vector)
        .ok_or(CriticalError::Linearisation {
            p,
            source: LinearisationError::Singular(softbeam_incremental::linsolve::SingularTangent {
                n: ctx.d.ndof(),
                reason: "no eigenpair".into(),
            }),
        })?;
    ctx.d
        .second_variation(&s.u, p, v)
        .map_err(|e| CriticalError::Linearisation {
            p,
            source: LinearisationError::LawLimit(e),
        })
}

/// Brent's method (argmin) on `tau` over `[lo, hi]`: the root and its error bound
/// ([`softbeam_model::roots::brent_error_bound`]); `None` when `tau` does not change sign or
/// Brent did not converge (the caller then bisects on the index, which bounds its error by
/// the bracket).
fn brent_on_tau(
    ctx: &Ctx<'_>,
    lo: &PathState,
    hi: &PathState,
) -> Result<Option<(f64, f64)>, CriticalError> {
    let (ta, tb) = (tau(ctx, lo, hi, lo.p)?, tau(ctx, lo, hi, hi.p)?);
    if !(ta > 0.0 && tb < 0.0) {
        return Ok(None);
    }
    let failure: RefCell<Option<CriticalError>> = RefCell::new(None);
    let f = |p: f64| match tau(ctx, lo, hi, p) {
        Ok(t) => t,
        Err(e) => {
            *failure.borrow_mut() = Some(e);
            f64::NAN
        }
    };
    let tol = 0.1 * ctx.opts.rtol * hi.p.abs();
    let r = softbeam_model::roots::brent("critical load", &f, lo.p, hi.p, tol);
    if let Some(e) = failure.into_inner() {
        return Err(e);
    }
    Ok(r.ok()
        .map(|p| (p, softbeam_model::roots::brent_error_bound(p, tol))))
}

/// The critical point(s) at `p_c` (state, modes, classification, stretches).
fn points_at(
    ctx: &Ctx<'_>,
    lo: &PathState,
    hi: &PathState,
    p_c: f64,
    multiplicity: usize,
    localised: bool,
) -> Result<Vec<CriticalPoint>, CriticalError> {
    let s = ctx
        .state(lo, hi, p_c)
        .map_err(|source| CriticalError::Solve {
            p: p_c,
            source,
            found: Vec::new(),
            last: Some(ConvergedState {
                p: lo.p,
                u: lo.u.clone(),
            }),
        })?;
    let lin = ctx
        .linearise(&s)
        .map_err(|source| CriticalError::Linearisation { p: p_c, source })?;
    let modes: Vec<Vec<f64>> = lin
        .eigenpairs_near_zero(multiplicity, 1e-12, None)
        .map_err(|e| CriticalError::Linearisation {
            p: p_c,
            source: LinearisationError::Singular(e),
        })?
        .into_iter()
        .map(|e| e.vector)
        .collect();
    Ok(point_records(
        ctx.d,
        &s.u,
        p_c,
        &modes,
        lo.index,
        (lo.p, hi.p),
        localised,
    ))
}

/// The records of the critical point(s) at `(u, p_c)` with null vectors `modes`, of orders
/// `below + 1, ...` (classification, stretches).
fn point_records(
    d: &Discretisation,
    u: &[f64],
    p_c: f64,
    modes: &[Vec<f64>],
    below: usize,
    bracket: (f64, f64),
    localised: bool,
) -> Vec<CriticalPoint> {
    let f = d.load_derivative(u);
    let fnorm = norm2(&f).max(1e-300);
    let strains = d.strains(u);
    let stretch_min = strains
        .iter()
        .map(|(_, e)| e.a())
        .fold(f64::INFINITY, f64::min);
    let mid = strains.iter().min_by(|x, y| {
        (x.0 - 0.5)
            .abs()
            .partial_cmp(&(y.0 - 0.5).abs())
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    let (stretch_mid, strain_mid) = mid
        .map(|(_, e)| (e.a(), -e.ext))
        .unwrap_or((f64::NAN, f64::NAN));
    modes
        .iter()
        .enumerate()
        .map(|(k, m)| {
            let align = m.iter().zip(&f).map(|(a, b)| a * b).sum::<f64>().abs()
                / (norm2(m).max(1e-300) * fnorm);
            CriticalPoint {
                order: below + k + 1,
                p: p_c,
                kind: if align < 1e-6 {
                    CriticalKind::Bifurcation
                } else {
                    CriticalKind::LimitPoint
                },
                bracket,
                localised,
                load_alignment: align,
                stretch_mid,
                strain_mid,
                stretch_min,
                state: u.to_vec(),
                mode: m.clone(),
            }
        })
        .collect()
}

/// Bisection on the stability index: halves `[lo, hi]` (one Newton solve from the bracketing
/// states and one factorisation per step) until `done(lo, hi)` or 200 steps, keeping
/// `index(lo) < index(hi)`.
fn bisect_index(
    ctx: &Ctx<'_>,
    lo: &mut PathState,
    hi: &mut PathState,
    found: &[CriticalPoint],
    done: impl Fn(&PathState, &PathState) -> bool,
) -> Result<(), CriticalError> {
    for _ in 0..200 {
        if done(lo, hi) {
            break;
        }
        let pm = 0.5 * (lo.p + hi.p);
        let mut m = ctx
            .state(lo, hi, pm)
            .map_err(|source| CriticalError::Solve {
                p: pm,
                source,
                found: found.to_vec(),
                last: Some(ConvergedState {
                    p: lo.p,
                    u: lo.u.clone(),
                }),
            })?;
        m.index = ctx.index(&m)?;
        if m.index > lo.index {
            *hi = m;
        } else {
            *lo = m;
        }
    }
    Ok(())
}
