//! Pseudo-arclength continuation (PALC) with a bordered solve on the banded factorisation.
//!
//! ## Scaled arclength
//! Unknowns `u` (displacements `/ L`, rotations in rad, Hermite slopes) and the load parameter
//! `p` (in `mu B H`, tiny for slender beams: `P_E = pi^2 / (3 s^2)`) are made commensurate by
//! the weighted inner product
//! `<(a, alpha), (b, beta)>_W = (a . b) / n + alpha beta / p_ref^2`,
//! `n` = number of unknowns (so the `u` part is an RMS, independent of the mesh) and
//! `p_ref` = [`ContinuationOptions::load_scale`], by default `EI / L^2 = 1 / (3 s^2)`: a unit
//! step in `p` alone is a unit step in `F L^2 / EI` (resp. `q L^3 / EI`). This is
//! BifurcationKit's theta-weighted norm with `theta / (1 - theta) = p_ref^2 / n`.
//!
//! ## Predictor
//! From the last point `x_A = (u_A, p_A)` with unit tangent `t_A = (t_u, t_p)`, the predictor
//! is the second-order Taylor step `x_A + ds t_A + ds^2 / 2 kappa_A`, with the branch
//! curvature `kappa_A ~ (t_A - t_prev) / h` from the tangents at `A` and at the previous point
//! (a step `h` back), made `W`-orthogonal to `t_A` (see `curvature`); the first step of a
//! run (no previous tangent), and the corrections inside a step's bracket that localise
//! special points, use the tangent predictor `x_A + ds t_A`. The predictor misses the branch
//! by `O(ds^3)` instead of `O(ds^2)`, which saves Newton iterations at the same step.
//!
//! With the third-order [`ContinuationOptions::predictor`] (the default on beams) the predictor
//! is instead the cubic Hermite extrapolation through the last two points and their tangents
//! (`TaylorTerms`): `x_A + tau t_A + tau^2 / 2 x''_A + tau^3 / 6 x'''_A`, `tau` chosen so
//! that it lies on the PALC hyperplane; it misses the branch by `O(ds^4)`. Its distance from
//! the second-order prediction estimates its own error, and a step whose corrected point lies
//! more than 4 times that estimate from the prediction (and more than `1e-3 ds`) is halved:
//! the expansion no longer holds at that step, or the corrector went to another branch (from
//! a lagged base the base is verified first, see below). On the plane-strain strip the
//! default keeps the second-order predictor ([`super::Predictor::Auto`]).
//!
//! ## Corrector
//! From the predictor, Newton solves
//! `R(u, p) = 0`, `N(u, p) = <t_A, x - x_A>_W - ds = 0`
//! by the bordered system
//! ```text
//! [ K            R_p      ] [du]     [R]
//! [ t_u^T / n    t_p/p_ref^2 ] [dp] = -[N]
//! ```
//! solved with the factorisation of `K` only (two solves): `K a = -R`, `K b = R_p`, then
//! `dp = -(N + <t_u, a>/n) / (t_p/p_ref^2 - <t_u, b>/n)`, `du = a - dp b`. Exact while `K` and
//! the bordered matrix are non-singular, which holds at folds (the bordered matrix is regular
//! there) and everywhere but exactly at branch points. A correction that leaves the law's domain
//! (or reverses an unshearable element's tangent) is halved, up to 10 times. Converged when
//! `||R||_inf <= tol = rtol * force_scale(p)`; or, from the third iterate on, stagnated at the
//! attainable accuracy (`||R||_inf <= 1e-14 ||K||_max ||u||_inf` with less than a factor 4
//! gained in the last iteration; at the third iterate only after a full correction of at most
//! `CONVERGED_STEP`); or, after a full correction of at most
//! `1e-9 ||u||_inf` and `1e-9 |p|` (`CONVERGED_STEP`), where every entry meets Newton's criterion
//! `|R_i| <= tol + 64 eps (|K| |u|)_i` (`softbeam_incremental::newton`). Nothing else is
//! called converged; each point records its `||R||_inf` ([`BranchPoint::residual`]).
//! `N = 0` holds after every full step because `N` is linear.
//!
//! ## Tangent
//! At the converged point, the same bordered matrix with right-hand side `(0, 1)`:
//! `K b = R_p`, `t_p = 1 / (t_{A,p}/p_ref^2 - <t_{A,u}, b>/n)`, `t_u = -t_p b`, normalised in
//! `W`. This is regular through folds and orients the new tangent along the old one
//! (`<t, t_A>_W > 0`), so `dp/ds = t_p` changes sign exactly at folds. One extra solve.
//!
//! ## Lagged tangents
//! The factorisation at the converged point is wanted only for its tangent (the next
//! predictor) and its stability index; the corrector's last full Newton step is usually tiny
//! (`<= 1e-7` of the state at 499 of 505 such steps of a 500-point trace), so after a full
//! step of at most [`ContinuationOptions::lagged_tangent_step`] only the residual is
//! assembled, and a converged point keeps the previous iterate's factorisation, tangent and
//! index (`lagged`), if that index is the base's and its `dp/ds` shows no fold against the
//! base. A lagged point is exact except where an eigenvalue of `K` crosses zero inside its
//! lag window (between the iterate and the point); the next step then shows the change, and
//! before it is scanned `K` is factored at the lagged point: if its index or fold sign differ,
//! the step that ended there is computed again with exact tangents and scanned (its points,
//! held back until then, are replaced; [`Branch::lag`] counts these). If they agree, the point
//! takes the tangent of its own factorisation (and the predictor's terms from it), and the
//! step from it is computed again before it is scanned: near a branch point a lagged
//! tangent's component along the null vector is wrong by the ratio of two tiny eigenvalues,
//! and the localisation's correctors, which start along the base's tangent, cannot remove
//! it. The same verification replaces halving after a third-order predictor misses from a
//! lagged base. Every special point is thus located by the exact correctors of its own step,
//! as without the lag. The 500-point trace at 200 elements: 1430 -> 981 factorisations.
//!
//! ## Step control
//! A step is rejected and halved when the corrector fails (domain left, no convergence within
//! `max_corrector_iterations`, or, from the third iteration on, a residual above the
//! predictor's: the step is shrunk before Newton wanders off), when the tangent turns by more than
//! `max_angle`, or when a fold or branch point inside the step cannot be localised because the
//! corrector fails inside its bracket (the step jumped to another branch; `events::scan`). After an accepted step with `k` iterations and tangent turn `alpha`,
//! `ds <- ds * min(sqrt(target / k) in [1/2, max_growth], max_angle / (2 alpha))`, clamped to
//! `[ds_min, ds_max]`, and bounded by the plotted measures: at most `max_rotation_step /
//! |dphi/ds|` and `max_load_step / |dp/ds / p_ref|` (rates from the base tangent; `phi` the
//! end-section rotations), a step whose actual change exceeds its bound by more than a
//! quarter being rejected and retried at `0.9` of the bounded length. A failure at `ds_min` stops the run ([`StopReason::StepTooSmall`], or
//! [`StopReason::LawLimit`] when the cause was the law's domain).
//!
//! ## Natural parameter
//! [`Method::Natural`]: `p = p_A + ds p_ref` (sign from the initial direction), predictor
//! `u_A + (dp / t_p) t_u`, Newton in `u` at fixed `p` with the same factorisation; stops at a
//! fold with `StepTooSmall`.

use super::events;
use super::options::{ContinuationOptions, Direction, Method, OptionsError};
use super::{first_non_convex, BranchPoint, SpecialKind, SpecialPoint, StepFailure, StopReason};
use softbeam_incremental::band::BandMatrix;
use softbeam_incremental::linsolve::{Factor, SingularTangent};
use softbeam_incremental::newton::{criterion, norm_inf, solve as newton_solve, NewtonOptions};
use softbeam_incremental::{Discretisation, EvalError, Measures, Need, SolveError, Stats};
use std::collections::VecDeque;
use std::ops::ControlFlow;
use thiserror::Error;

/// A unit tangent `(du/ds, dp/ds)` in the scaled norm.
#[derive(Debug, Clone, PartialEq)]
pub struct Tangent {
    /// `du/ds`.
    pub u: Vec<f64>,
    /// `dp/ds`.
    pub p: f64,
}

/// Why a run could not start.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ContinuationError {
    /// Invalid options.
    #[error(transparent)]
    Options(#[from] OptionsError),
    /// The start state has the wrong length.
    #[error("start state has {got} unknowns, the discretisation has {expected}")]
    StateLength {
        /// Length given.
        got: usize,
        /// Length expected.
        expected: usize,
    },
    /// The start load is not finite.
    #[error("start load p = {0} is not finite")]
    StartLoad(f64),
    /// No equilibrium at the start load.
    #[error("no equilibrium at the start: {0}")]
    Start(#[from] SolveError),
    /// The start tangent could not be formed.
    #[error("start tangent: {0}")]
    StartTangent(StepFailure),
}

/// The weighted inner product of the scaled arclength.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Metric {
    pub wu: f64,
    pub wp: f64,
}

pub(crate) fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

impl Metric {
    /// The metric of the scaled arclength for `disc` under `opts`.
    pub fn new(disc: &Discretisation, opts: &ContinuationOptions) -> Self {
        let s = disc.slenderness();
        let p_ref = opts.load_scale.unwrap_or(1.0 / (3.0 * s * s));
        Metric {
            wu: 1.0 / disc.ndof() as f64,
            wp: 1.0 / (p_ref * p_ref),
        }
    }
    pub fn inner(&self, au: &[f64], ap: f64, bu: &[f64], bp: f64) -> f64 {
        self.wu * dot(au, bu) + self.wp * ap * bp
    }
    /// `||a - b||_W` between the points `a = (au, ap)` and `b = (bu, bp)`.
    pub fn distance(&self, au: &[f64], ap: f64, bu: &[f64], bp: f64) -> f64 {
        let du2: f64 = au.iter().zip(bu).map(|(x, y)| (x - y) * (x - y)).sum();
        (self.wu * du2 + self.wp * (ap - bp) * (ap - bp)).sqrt()
    }
    pub fn normalise(&self, t: &mut Tangent) -> Option<()> {
        let n = self.inner(&t.u, t.p, &t.u, t.p).sqrt();
        if !(n.is_finite() && n > 0.0) {
            return None;
        }
        t.u.iter_mut().for_each(|v| *v /= n);
        t.p /= n;
        Some(())
    }
}

/// A corrected equilibrium on the branch.
#[derive(Debug, Clone)]
pub(crate) struct State {
    pub u: Vec<f64>,
    pub p: f64,
    pub residual: f64,
    pub iterations: usize,
    pub tangent: Tangent,
    pub index: Option<usize>,
    /// The tangent and index are the previous Newton iterate's (see
    /// [`ContinuationOptions::lagged_tangent_step`]), consistent with the base's.
    pub lagged: bool,
    /// The law convex at every Gauss point ([`super::first_non_convex`] finds none): set by
    /// the step's scan where convexity loss is detected, which needs it anyway (`None`
    /// before, and without detection).
    pub convex: Option<bool>,
}

/// A corrected equilibrium with its tangent matrix and factorisation.
pub(crate) struct Solved {
    pub st: State,
    pub k: BandMatrix,
    pub factor: Factor,
    /// The corrected point's distance from the third-order predictor over that predictor's
    /// error estimate (its distance from the second-order one); `0` when not measured (no
    /// third-order term) or when the distance is below `MISS_FLOOR` of the step. Above 1 the
    /// higher-order term made the prediction no better (the expansion no longer converges at
    /// this step); above `MISS_RATIO` the step is halved (it, or the corrector, left the
    /// branch).
    pub predictor_miss: f64,
}

/// The point the next step starts from.
#[derive(Debug, Clone)]
pub(crate) struct Base {
    pub u: Vec<f64>,
    pub p: f64,
    pub t: Tangent,
    pub s: f64,
    /// Index used for branch-point detection (`None`: skip detection on the next step, e.g.
    /// when starting on a branch point).
    pub index: Option<usize>,
    pub convex: bool,
    /// Higher-order terms of the predictor at the base (`None` at the start of a run):
    /// see [`TaylorTerms`].
    pub taylor: Option<TaylorTerms>,
    /// `t` and `index` are those of the last Newton iterate before the base, not yet verified
    /// at the base itself ([`ContinuationOptions::lagged_tangent_step`]).
    pub lagged: bool,
}

/// What a step may have to undo: the base it started from, the step length it was given and
/// the number of special points before it.
#[derive(Debug, Clone)]
struct StepStart {
    base: Base,
    ds: f64,
    specials: usize,
}

/// Counters of the lagged tangents ([`ContinuationOptions::lagged_tangent_step`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LagStats {
    /// Accepted points whose tangent and index were the last Newton iterate's.
    pub lagged_points: usize,
    /// Such points verified by a factorisation at the point itself, because the next step
    /// showed a stability change or a fold.
    pub verified: usize,
    /// Verifications that found the point's own index or fold sign different: the step that
    /// ended there was computed again with exact tangents.
    pub rollbacks: usize,
}

/// A continuation run: an iterator of [`BranchPoint`]s.
pub struct Continuation<'a> {
    pub(crate) disc: &'a Discretisation,
    pub(crate) opts: ContinuationOptions,
    pub(crate) metric: Metric,
    /// Sign of the natural-parameter steps.
    natural_sign: f64,
    base: Base,
    ds: f64,
    pending: VecDeque<BranchPoint>,
    stop: Option<StopReason>,
    delivered: usize,
    specials: Vec<SpecialPoint>,
    pub(crate) stats: Stats,
    rejected: usize,
    /// The start of the last step, while its end is lagged (undone if that end fails its
    /// verification).
    last_step: Option<StepStart>,
    /// Points at the back of `pending` that belong to the last step while its end is lagged:
    /// held back until the next step has verified or undone it.
    held: usize,
    /// The next step uses exact tangents (the redo of an undone step).
    force_exact: bool,
    lag: LagStats,
}

/// A finished run: every delivered point, the special points, the stop reason, work counters.
#[derive(Debug, Clone)]
pub struct Branch {
    /// Delivered points in order (special points included, each with its `special`).
    pub points: Vec<BranchPoint>,
    /// All special points, including a law-domain stop that has no point of its own.
    pub special_points: Vec<SpecialPoint>,
    /// Why the run stopped.
    pub stop: StopReason,
    /// Work counters (assemblies, factorisations, corrector iterations).
    pub stats: Stats,
    /// Rejected (halved) steps.
    pub rejected_steps: usize,
    /// Lagged-tangent counters.
    pub lag: LagStats,
}

impl Branch {
    /// Points that are special, with their kind.
    pub fn specials(&self) -> impl Iterator<Item = (&BranchPoint, &SpecialPoint)> {
        self.points
            .iter()
            .filter_map(|p| p.special.as_ref().map(|s| (p, s)))
    }
}

impl<'a> Continuation<'a> {
    /// Starts at an equilibrium near `(u0, p0)` (Newton at `p0` from `u0`), in the direction
    /// [`ContinuationOptions::direction`].
    pub fn new(
        disc: &'a Discretisation,
        u0: &[f64],
        p0: f64,
        opts: ContinuationOptions,
    ) -> Result<Self, ContinuationError> {
        let sign = match opts.direction {
            Direction::IncreasingLoad => 1.0,
            Direction::DecreasingLoad => -1.0,
        };
        let border = Tangent {
            u: vec![0.0; disc.ndof()],
            p: sign,
        };
        Self::start(disc, u0, p0, border, true, None, opts)
    }

    /// Starts at an equilibrium near `(u0, p0)` with the given initial tangent (normalised
    /// here; its orientation is kept). Branch-point detection is skipped on the first step, and
    /// `start_special` (e.g. the branch point switched at) is attached to the start point.
    pub fn with_tangent(
        disc: &'a Discretisation,
        u0: &[f64],
        p0: f64,
        tangent: Tangent,
        start_special: Option<SpecialPoint>,
        opts: ContinuationOptions,
    ) -> Result<Self, ContinuationError> {
        Self::start(disc, u0, p0, tangent, false, start_special, opts)
    }

    fn start(
        disc: &'a Discretisation,
        u0: &[f64],
        p0: f64,
        tangent: Tangent,
        border: bool,
        start_special: Option<SpecialPoint>,
        opts: ContinuationOptions,
    ) -> Result<Self, ContinuationError> {
        opts.validate()?;
        let n = disc.ndof();
        if u0.len() != n || tangent.u.len() != n {
            return Err(ContinuationError::StateLength {
                got: if u0.len() != n {
                    u0.len()
                } else {
                    tangent.u.len()
                },
                expected: n,
            });
        }
        if !p0.is_finite() {
            return Err(ContinuationError::StartLoad(p0));
        }
        let metric = Metric::new(disc, &opts);
        let mut stats = Stats::default();
        let newton = NewtonOptions {
            max_iterations: opts.max_corrector_iterations.max(40),
            rtol: opts.rtol,
            ..NewtonOptions::default()
        };
        let eq = newton_solve(disc, u0, p0, &newton, &mut stats)?;
        let ev = disc
            .evaluate(
                &eq.u,
                p0,
                Need {
                    residual: false,
                    tangent: true,
                },
            )
            .map_err(|e| ContinuationError::StartTangent(StepFailure::LawLimit(e)))?;
        stats.tangents += 1;
        let k = ev.tangent.ok_or_else(|| {
            ContinuationError::StartTangent(StepFailure::Singular(SingularTangent {
                n,
                reason: "no tangent".into(),
            }))
        })?;
        let factor = Factor::new(&k)
            .map_err(|e| ContinuationError::StartTangent(StepFailure::Singular(e)))?;
        stats.factorisations += 1;
        let index = disc.stability_index(&factor);
        let mut t = tangent;
        let t = if border {
            // Tangent from the bordered system with border (0, +-1): dp/ds has that sign.
            bordered_tangent(disc, &metric, &factor, &eq.u, &t)
                .map_err(ContinuationError::StartTangent)?
        } else {
            metric.normalise(&mut t).ok_or_else(|| {
                ContinuationError::StartTangent(StepFailure::Singular(SingularTangent {
                    n,
                    reason: "zero start tangent".into(),
                }))
            })?;
            t
        };
        let natural_sign = if t.p >= 0.0 { 1.0 } else { -1.0 };
        let convex = first_non_convex(disc, &eq.u).is_none();
        let start = BranchPoint {
            step: 0,
            p: p0,
            u: eq.u.clone(),
            s: 0.0,
            dp_ds: t.p,
            stability_index: index,
            residual: eq.residual,
            newton_iterations: eq.iterations,
            ds: 0.0,
            special: start_special.clone(),
        };
        let mut specials = Vec::new();
        if let Some(sp) = start_special {
            specials.push(sp);
        }
        let ds = opts.ds0;
        Ok(Self {
            disc,
            metric,
            natural_sign,
            base: Base {
                u: eq.u,
                p: p0,
                t,
                s: 0.0,
                index: if border { index } else { None },
                convex,
                taylor: None,
                lagged: false,
            },
            ds,
            pending: VecDeque::from([start]),
            stop: None,
            delivered: 0,
            specials,
            stats,
            rejected: 0,
            last_step: None,
            held: 0,
            force_exact: false,
            lag: LagStats::default(),
            opts,
        })
    }

    /// The options in force.
    pub fn options(&self) -> &ContinuationOptions {
        &self.opts
    }

    /// Why the run stopped (`None` while it goes on).
    pub fn stop_reason(&self) -> Option<&StopReason> {
        self.stop.as_ref()
    }

    /// Special points found so far.
    pub fn special_points(&self) -> &[SpecialPoint] {
        &self.specials
    }

    /// Work counters so far.
    pub fn stats(&self) -> Stats {
        self.stats
    }

    /// Runs to the end and collects everything.
    pub fn run(self) -> Branch {
        self.run_with(|_| ControlFlow::Continue(()))
    }

    /// Runs to the end, showing each point to `observer` as it is computed; `Break` stops the
    /// run ([`StopReason::Observer`]) after that point.
    pub fn run_with(mut self, mut observer: impl FnMut(&BranchPoint) -> ControlFlow<()>) -> Branch {
        let mut points = Vec::new();
        while let Some(pt) = self.next() {
            let brk = observer(&pt).is_break();
            points.push(pt);
            if brk {
                if self.stop.is_none() || !self.pending.is_empty() {
                    self.stop = Some(StopReason::Observer);
                }
                break;
            }
        }
        Branch {
            points,
            special_points: self.specials,
            stop: self.stop.unwrap_or(StopReason::Observer),
            stats: self.stats,
            rejected_steps: self.rejected,
            lag: self.lag,
        }
    }

    /// The point `x_A + sigma t_A` corrected (PALC hyperplane or fixed load), from the tangent
    /// predictor: used inside a step's bracket by the localisation of special points
    /// ([`events`]), which keeps the first-order predictor. Near a branch point `K` is nearly
    /// singular and the corrected point's component along the null vector depends on where
    /// Newton starts; the localised points stay those of the tangent predictor.
    pub(crate) fn correct(&mut self, sigma: f64) -> Result<Solved, StepFailure> {
        let mut base = self.base.clone();
        base.taylor = None;
        correct(
            self.disc,
            &self.opts,
            &self.metric,
            &base,
            sigma,
            self.natural_sign,
            0.0,
            &mut self.stats,
        )
    }

    /// The step `sigma` from the base with the step's predictor (see the module
    /// documentation), corrected; lagged tangents allowed unless this is the redo of an
    /// undone step.
    fn correct_step(&mut self, sigma: f64) -> Result<Solved, StepFailure> {
        let lag = if self.force_exact {
            0.0
        } else {
            self.opts.lagged_tangent_step
        };
        correct(
            self.disc,
            &self.opts,
            &self.metric,
            &self.base,
            sigma,
            self.natural_sign,
            lag,
            &mut self.stats,
        )
    }

    /// True when the step from the base to `b` shows a fold or a stability change, the events
    /// [`events::scan`] locates from the end points' tangents and indices.
    fn shows_tangent_event(&self, b: &State) -> bool {
        let (fold, index) = events::tangent_events(&self.opts, self.metric.wp, &self.base, b);
        fold || index
    }

    /// Factors `K` at the (lagged) base itself: true when its index and the sign of its
    /// tangent's `dp/ds` are the lagged ones. The base is then verified and takes its own
    /// tangent and the predictor's terms from it (the caller computes its step again); if
    /// not, and the step that ended there cannot be undone, it takes the exact index (a
    /// failed evaluation keeps the lagged values).
    fn verify_base(&mut self) -> bool {
        self.lag.verified += 1;
        let b = &self.base;
        let Ok((_, k)) = evaluate(self.disc, &b.u, b.p, None, &mut self.stats) else {
            return false;
        };
        let Ok(f) = Factor::new(&k) else {
            return false;
        };
        self.stats.factorisations += 1;
        let Ok(t) = bordered_tangent(self.disc, &self.metric, &f, &b.u, &b.t) else {
            return false;
        };
        let index = self.disc.stability_index(&f);
        let same = index == b.index && (t.p >= 0.0) == (b.t.p >= 0.0);
        if same || self.last_step.is_none() {
            self.base.index = index;
        }
        if same {
            // The base's own tangent replaces the lagged one, and the predictor's terms are
            // estimated again with it. Near a branch point the lagged tangent's component
            // along the null vector, `phi . R_p / lambda` with the previous iterate's
            // `lambda`, is wrong by the ratio of the two eigenvalues, and the corrector cannot
            // remove a start's error along `phi` there (its residual is `lambda` times it):
            // the localisation's correctors, started from this base along its tangent, then
            // sampled a test function shifted by it. Measured on the pinned elastica at
            // L/H = 1e3 (`tests/lagged_tangents.rs`, third-order predictor, before the
            // stagnation condition of `correct`, which alone also fixes this case): the branch
            // point 4.6e-7 of its load from the exact-tangent run with the lagged tangent,
            // 1e-8 with this one (the localisation's floor there). After a predictor miss it
            // is what the step needs: on the mode-2 elastica (L/H 1e3, 64 elements) the lagged
            // tangent was 3e-3 rad off, and halving the step to 1e-7 did not help
            // (`continuation_column`: 89 points and 39 rejected steps, against 40 and 4).
            if let Some(prev) = self.last_step.as_ref().map(|s| &s.base) {
                let b = &self.base;
                let h = b.s - prev.s;
                let taylor = self.predictor_terms((&prev.u, prev.p, &prev.t), (&b.u, b.p, &t), h);
                self.base.taylor = taylor;
            }
            self.base.t = t;
        }
        same
    }

    /// Undoes the last step (its end failed [`Self::verify_base`]): drops its held points and
    /// special points and restarts it from its base with exact tangents.
    fn undo_last_step(&mut self) -> bool {
        let Some(start) = self.last_step.take() else {
            return false;
        };
        self.lag.rollbacks += 1;
        let keep = self.pending.len().saturating_sub(self.held);
        self.pending.truncate(keep);
        self.held = 0;
        self.specials.truncate(start.specials);
        self.base = start.base;
        self.ds = start.ds;
        self.force_exact = true;
        true
    }

    pub(crate) fn base(&self) -> &Base {
        &self.base
    }

    fn point(&self, sol: &State, sigma: f64, special: Option<SpecialPoint>) -> BranchPoint {
        BranchPoint {
            step: 0,
            p: sol.p,
            u: sol.u.clone(),
            s: self.base.s + sigma,
            dp_ds: sol.tangent.p,
            stability_index: sol.index,
            residual: sol.residual,
            newton_iterations: sol.iterations,
            ds: sigma,
            special,
        }
    }

    /// One accepted step: fills `pending` (special points, then the new point) or sets `stop`.
    fn advance(&mut self) {
        let o = self.opts.clone();
        // (The step's start, kept below only if its end is lagged.)
        let (start_ds, start_specials) = (self.ds, self.specials.len());
        // The base's measures, once per step, only when a measure bound is set.
        let base_measures = (o.max_rotation_step.is_finite() || o.max_load_step.is_finite())
            .then(|| self.disc.measures(&self.base.u));
        let mut ds = self.ds;
        if let Some(m) = &base_measures {
            ds = ds.min(self.measure_bounded_step(m)).max(o.ds_min);
        }
        let (found, sol, angle) = loop {
            match self.correct_step(ds) {
                Ok(sol) => {
                    // A lagged base whose step shows a fold or a stability change is checked
                    // first: if its own index or fold sign differ, the event lies in its lag
                    // window and its step is computed again exactly.
                    // So is a lagged base whose predictor missed the step's point by more
                    // than its error estimate (`Solved::predictor_miss`): the lagged tangent
                    // is the likely cause (for slender members its error is the lag times the
                    // membrane-to-bending stiffness ratio), not the step.
                    let missed = sol.predictor_miss > MISS_RATIO;
                    if self.base.lagged && (missed || self.shows_tangent_event(&sol.st)) {
                        let verified = self.verify_base();
                        if !verified && self.undo_last_step() {
                            return;
                        }
                        self.base.lagged = false;
                        if verified {
                            // The base now carries its own tangent: the step again from it,
                            // so that the step and the scan of its events share one family
                            // of hyperplanes (see `verify_base`).
                            continue;
                        }
                    }
                    let over = base_measures.as_ref().map_or(0.0, |m| {
                        let (dphi, dload) = self.measure_change(m, &sol.st.u, sol.st.p);
                        (dphi / o.max_rotation_step).max(dload / o.max_load_step)
                    });
                    if over > 1.25 && ds > o.ds_min {
                        self.rejected += 1;
                        ds = (ds * 0.9 / over).max(o.ds_min);
                        continue;
                    }
                    let t = &sol.st.tangent;
                    let c = self
                        .metric
                        .inner(&self.base.t.u, self.base.t.p, &t.u, t.p)
                        .clamp(-1.0, 1.0);
                    let angle = c.acos();
                    let sep = events::needs_separation(
                        self.disc,
                        &self.opts,
                        self.metric.wp,
                        &self.base,
                        &sol.st,
                    );
                    if (angle > o.max_angle || sep || sol.predictor_miss > MISS_RATIO)
                        && ds > o.ds_min
                    {
                        self.rejected += 1;
                        ds = (ds * 0.5).max(o.ds_min);
                        continue;
                    }
                    // Special points and stop events between the base and the new point; a
                    // step that jumped to another branch (see `events::scan`) is halved.
                    let (found, sol, suspect) = events::scan(self, sol, ds);
                    if suspect && ds > o.ds_min {
                        self.rejected += 1;
                        ds = (ds * 0.5).max(o.ds_min);
                        continue;
                    }
                    break (found, sol, angle);
                }
                Err(fail) => {
                    self.rejected += 1;
                    if ds <= o.ds_min {
                        self.fail(ds, fail);
                        return;
                    }
                    ds = (ds * 0.5).max(o.ds_min);
                }
            }
        };
        let pending_before = self.pending.len();
        let mut stop_here = None;
        let mut last_sigma = 0.0f64;
        for ev in found {
            last_sigma = last_sigma.max(ev.sigma);
            let pt = self.point(&ev.state, ev.sigma, ev.special.clone());
            if let Some(sp) = ev.special {
                self.specials.push(sp);
            }
            self.pending.push_back(pt);
            if let Some(st) = ev.stop {
                stop_here = Some(st);
                break;
            }
        }
        if let Some(st) = stop_here {
            self.stop = Some(st);
            return;
        }
        if last_sigma < ds {
            // (An event whose localisation stayed at B is B itself, already delivered.)
            let pt = self.point(&sol, ds, None);
            self.pending.push_back(pt);
        }
        // Step control for the next step.
        let iters = sol.iterations.max(1) as f64;
        let mut f = (o.target_iterations as f64 / iters)
            .sqrt()
            .clamp(0.5, o.max_growth);
        if angle > 0.0 {
            f = f.min((0.5 * o.max_angle / angle).max(0.25));
        }
        self.ds = (ds * f).clamp(o.ds_min, o.ds_max);
        // (From the scan, which searched the point's Gauss points once; without convexity-loss
        // detection the base's convexity is not used.)
        let convex = match sol.convex {
            Some(c) => c,
            None if o.detect_convexity_loss => first_non_convex(self.disc, &sol.u).is_none(),
            None => true,
        };
        let taylor = self.predictor_terms(
            (&self.base.u, self.base.p, &self.base.t),
            (&sol.u, sol.p, &sol.tangent),
            ds,
        );
        self.force_exact = false;
        let pushed = self.pending.len() - pending_before;
        let s_next = self.base.s + ds;
        let start_base = std::mem::replace(
            &mut self.base,
            Base {
                u: sol.u,
                p: sol.p,
                t: sol.tangent,
                s: s_next,
                index: sol.index,
                convex,
                taylor,
                lagged: sol.lagged,
            },
        );
        if sol.lagged {
            self.lag.lagged_points += 1;
            self.held = pushed;
            self.last_step = Some(StepStart {
                base: start_base,
                ds: start_ds,
                specials: start_specials,
            });
        } else {
            self.held = 0;
            self.last_step = None;
        }
    }

    /// The predictor's higher-order terms at `b` from the point `a` one step `ds` back: the
    /// cubic Hermite ones with the third-order [`ContinuationOptions::predictor`], else the
    /// difference-quotient curvature.
    fn predictor_terms(
        &self,
        a: (&[f64], f64, &Tangent),
        b: (&[f64], f64, &Tangent),
        ds: f64,
    ) -> Option<TaylorTerms> {
        if self.opts.predictor.is_third_order_on(self.disc) {
            TaylorTerms::estimate(&self.metric, a, b, ds)
        } else {
            curvature(&self.metric, a.2, b.2, ds).map(|curvature| TaylorTerms {
                curvature,
                jerk: None,
                lower: None,
            })
        }
    }

    /// Changes of the plotted measures from the base (measures `a`) to `(u, p)`: the larger
    /// change of the end-section rotations (rad) and `|dp| / p_ref`.
    fn measure_change(&self, a: &Measures, u: &[f64], p: f64) -> (f64, f64) {
        let b = self.disc.measures(u);
        let dphi = (b.tip_rotation - a.tip_rotation)
            .abs()
            .max((b.base_rotation - a.base_rotation).abs());
        (dphi, (p - self.base.p).abs() * self.metric.wp.sqrt())
    }

    /// The largest step whose changes predicted by the base tangent meet
    /// [`ContinuationOptions::max_rotation_step`] and [`ContinuationOptions::max_load_step`]:
    /// `min(max_rotation_step / |dphi/ds|, max_load_step / |dp/ds / p_ref|)`, the rotation
    /// rate by a forward difference along the tangent (`1e-6`, the measures are smooth).
    fn measure_bounded_step(&self, base: &Measures) -> f64 {
        let o = &self.opts;
        const EPS: f64 = 1e-6;
        let t = &self.base.t;
        let probe: Vec<f64> = self
            .base
            .u
            .iter()
            .zip(&t.u)
            .map(|(a, d)| a + EPS * d)
            .collect();
        let (dphi, _) = self.measure_change(base, &probe, self.base.p);
        let rate_phi = dphi / EPS;
        let rate_load = t.p.abs() * self.metric.wp.sqrt();
        let bound = |limit: f64, rate: f64| {
            if rate > 0.0 && rate.is_finite() {
                limit / rate
            } else {
                f64::INFINITY
            }
        };
        bound(o.max_rotation_step, rate_phi).min(bound(o.max_load_step, rate_load))
    }

    fn fail(&mut self, ds: f64, fail: StepFailure) {
        let fail = match fail {
            StepFailure::Discontinuous => crushed_section(self.disc, &self.base.u)
                .map(StepFailure::LawLimit)
                .unwrap_or(StepFailure::Discontinuous),
            f => f,
        };
        if let StepFailure::LawLimit(e) = &fail {
            let b = &self.base;
            self.specials.push(SpecialPoint {
                kind: SpecialKind::LawLimit(super::LawLimitEvent::Domain(e.clone())),
                p: b.p,
                s: b.s,
                bracket_p: (b.p, b.p + ds * b.t.p),
                bracket_s: (b.s, b.s + ds),
                localised: false,
                iterations: 0,
                index_change: (b.index, None),
                eigenvalue: None,
                null_vector: None,
                branch_tangent: None,
            });
            self.stop = Some(StopReason::LawLimit { error: e.clone() });
        } else {
            self.stop = Some(StopReason::StepTooSmall { ds, cause: fail });
        }
    }
}

impl Iterator for Continuation<'_> {
    type Item = BranchPoint;

    fn next(&mut self) -> Option<BranchPoint> {
        loop {
            if self.delivered >= self.opts.max_points {
                if self.stop.is_none() || !self.pending.is_empty() {
                    self.stop = Some(StopReason::MaxPoints);
                    self.pending.clear();
                }
                return None;
            }
            // (The last step's points wait while its end is lagged, unless the run stopped.)
            let ready = self.pending.len() > self.held || self.stop.is_some();
            if let Some(mut pt) = ready.then(|| self.pending.pop_front()).flatten() {
                pt.step = self.delivered;
                self.delivered += 1;
                return Some(pt);
            }
            if self.stop.is_some() {
                return None;
            }
            self.advance();
        }
    }
}

/// Stretch below which a tangent reversal at the smallest step is the law's domain edge.
const CRUSHED_STRETCH: f64 = 1e-2;

/// For unshearable elements `a = |x0'|`, so a path that drives a section's stretch to zero
/// shows as a reversal of the centreline tangent ([`StepFailure::Discontinuous`]) rather than
/// as an evaluation error: at the smallest step this is the law's domain edge `a > 0`. Returns
/// it as the [`EvalError`] the shearable elements would give (`a = 0` at the Gauss point of
/// smallest stretch), when that stretch is below [`CRUSHED_STRETCH`].
fn crushed_section(disc: &Discretisation, u: &[f64]) -> Option<EvalError> {
    let (x, e) = disc
        .strains(u)
        .into_iter()
        .min_by(|a, b| a.1.a().total_cmp(&b.1.a()))?;
    if e.a() >= CRUSHED_STRETCH {
        return None;
    }
    let ne = disc.scene().resolution.elements.max(1);
    Some(EvalError {
        element: ((x * ne as f64) as usize).min(ne - 1),
        x,
        limit: softbeam_model::LawLimit::NonPositiveStretch { a: 0.0 },
    })
}

/// Second-order predictor term: the curvature `kappa = dt/ds ~ (t_B - t_A) / h` of the branch
/// from the unit tangents at two points a step `h` apart, made `W`-orthogonal to `t_B`
/// (`kappa <- kappa - <kappa, t_B>_W t_B`, as `dt/ds` is for a unit tangent), so that the
/// predictor `x_B + sigma t_B + sigma^2 / 2 kappa` lies on the PALC hyperplane `N = 0` and
/// misses the branch by `O(sigma^3)` instead of the tangent predictor's `O(sigma^2)`: Taylor
/// expansion `x(s_B + sigma) = x_B + sigma x' + sigma^2 / 2 x'' + O(sigma^3)` of the branch
/// parametrised by `W`-arclength, with `x' = t` and `x'' = dt/ds`, which is `W`-orthogonal to
/// `t` (differentiate `<t, t>_W = 1`); the difference quotient is `dt/ds` to `O(h)`.
/// `None` when `h` is not positive or the estimate is not finite, or when the tangent turned
/// by more than 0.5 rad (`|kappa| h > 0.5`; the difference quotient is no longer a useful
/// estimate, e.g. right after a branch switch or a fold localisation).
pub(crate) fn curvature(metric: &Metric, ta: &Tangent, tb: &Tangent, h: f64) -> Option<Tangent> {
    if !(h.is_finite() && h > 0.0) {
        return None;
    }
    let mut k = Tangent {
        u: tb.u.iter().zip(&ta.u).map(|(b, a)| (b - a) / h).collect(),
        p: (tb.p - ta.p) / h,
    };
    let along = metric.inner(&k.u, k.p, &tb.u, tb.p);
    k.u.iter_mut().zip(&tb.u).for_each(|(x, t)| *x -= along * t);
    k.p -= along * tb.p;
    let size = metric.inner(&k.u, k.p, &k.u, k.p).sqrt();
    (size.is_finite() && size * h <= 0.5).then_some(k)
}

/// Higher-order terms of the predictor at a point `B` of the branch, from `B` and the previous
/// point `A` (a step back, both with their unit tangents).
///
/// With both end points and tangents, the cubic Hermite interpolant of the branch on
/// `[s_A, s_B]` (arclength step `h`) gives at `B`
/// `x'' = 6 (x_A - x_B) / h^2 + (2 t_A + 4 t_B) / h + O(h^2)` and
/// `x''' = 12 (x_A - x_B) / h^3 + 6 (t_A + t_B) / h^2 + O(h)`
/// (exact for cubics). The arclength comes from the chord's projection on `t_B`:
/// `<t_B, x_B - x_A>_W = h - h^3 |x''|^2 / 6 + O(h^4)` (Taylor expansion back from `B`, with
/// `<t, x''> = 0` and `<t, x'''> = -|x''|^2` for a unit tangent), inverted with the first-order
/// curvature [`curvature`]. The predictor ([`TaylorTerms::predict`]) then misses the branch
/// by `O(sigma^4)` against the second-order one's `O(sigma^3)`. Where the Hermite terms are
/// not usable (`|x''| h > 0.5` or `|x'''| h^2 > 0.5`: the tangent turned too far for the
/// expansion, e.g. right after a branch switch), the difference-quotient curvature alone is
/// kept (the second-order predictor); where that fails too, `None` (the tangent predictor).
#[derive(Debug, Clone)]
pub(crate) struct TaylorTerms {
    /// `x'' = dt/ds` at `B`.
    pub curvature: Tangent,
    /// `x''' = d^2t/ds^2` at `B`, when the Hermite estimate is usable.
    pub jerk: Option<Tangent>,
    /// The difference-quotient curvature, when the Hermite one is used: the second-order
    /// predictor that estimates the third-order one's error.
    pub lower: Option<Tangent>,
}

impl TaylorTerms {
    /// The second-order terms alone (the difference-quotient curvature), when the third-order
    /// ones are used.
    fn lower_order(&self) -> Option<Self> {
        self.lower.as_ref().map(|c| Self {
            curvature: c.clone(),
            jerk: None,
            lower: None,
        })
    }

    /// The terms at `b = (u_B, p_B, t_B)` from `a = (u_A, p_A, t_A)`, one PALC step `ds` back.
    pub(crate) fn estimate(
        metric: &Metric,
        a: (&[f64], f64, &Tangent),
        b: (&[f64], f64, &Tangent),
        ds: f64,
    ) -> Option<Self> {
        let (ua, pa, ta) = a;
        let (ub, pb, tb) = b;
        let first = curvature(metric, ta, tb, ds)?;
        let size = |t: &Tangent| metric.inner(&t.u, t.p, &t.u, t.p).sqrt();
        let hermite = || -> Option<(Tangent, Tangent)> {
            let du: Vec<f64> = ub.iter().zip(ua).map(|(x, y)| x - y).collect();
            let dp = pb - pa;
            let proj = metric.inner(&tb.u, tb.p, &du, dp);
            let k2 = metric.inner(&first.u, first.p, &first.u, first.p);
            let h = proj * (1.0 + proj * proj * k2 / 6.0);
            if !(h.is_finite() && h > 0.0) {
                return None;
            }
            let (h1, h2, h3) = (1.0 / h, 1.0 / (h * h), 1.0 / (h * h * h));
            let second = |d: f64, ta: f64, tb: f64| -6.0 * d * h2 + (2.0 * ta + 4.0 * tb) * h1;
            let third = |d: f64, ta: f64, tb: f64| -12.0 * d * h3 + 6.0 * (ta + tb) * h2;
            let (ku, ju): (Vec<f64>, Vec<f64>) = du
                .iter()
                .zip(ta.u.iter().zip(&tb.u))
                .map(|(&d, (&x, &y))| (second(d, x, y), third(d, x, y)))
                .unzip();
            let kappa = Tangent {
                u: ku,
                p: second(dp, ta.p, tb.p),
            };
            let jerk = Tangent {
                u: ju,
                p: third(dp, ta.p, tb.p),
            };
            let (sk, sj) = (size(&kappa), size(&jerk));
            (sk.is_finite() && sj.is_finite() && sk * h <= 0.5 && sj * h * h <= 0.5)
                .then_some((kappa, jerk))
        };
        Some(match hermite() {
            Some((curvature, jerk)) => Self {
                curvature,
                jerk: Some(jerk),
                lower: Some(first),
            },
            None => Self {
                curvature: first,
                jerk: None,
                lower: None,
            },
        })
    }

    /// The predictor from `base` for a PALC step `sigma`:
    /// `x_B + tau t + tau^2 / 2 x'' + tau^3 / 6 x'''` with `tau` the root near `sigma` of
    /// `<t, x - x_B>_W = sigma` (the PALC hyperplane; three scalar Newton steps on the cubic),
    /// so that the prediction is the branch's point on the hyperplane to `O(sigma^4)`. With
    /// the curvature alone (orthogonal to `t`) `tau = sigma` (taken exactly): the
    /// second-order predictor.
    pub(crate) fn predict(&self, metric: &Metric, base: &Base, sigma: f64) -> (Vec<f64>, f64) {
        let t = &base.t;
        let (c, j) = (&self.curvature, self.jerk.as_ref());
        let a = metric.inner(&t.u, t.p, &c.u, c.p);
        let b = j.map_or(0.0, |j| metric.inner(&t.u, t.p, &j.u, j.p));
        let mut tau = sigma;
        for _ in 0..if j.is_some() { 3 } else { 0 } {
            let g = tau + 0.5 * a * tau * tau + b * tau * tau * tau / 6.0 - sigma;
            let dg = 1.0 + a * tau + 0.5 * b * tau * tau;
            tau -= g / dg;
        }
        if !(tau.is_finite() && (tau - sigma).abs() <= 0.25 * sigma.abs()) {
            tau = sigma;
        }
        let (c1, c2, c3) = (tau, 0.5 * tau * tau, tau * tau * tau / 6.0);
        let mut u: Vec<f64> = base
            .u
            .iter()
            .zip(t.u.iter().zip(&c.u))
            .map(|(x, (ti, ci))| x + c1 * ti + c2 * ci)
            .collect();
        let mut p = base.p + c1 * t.p + c2 * c.p;
        if let Some(j) = j {
            u.iter_mut().zip(&j.u).for_each(|(x, ji)| *x += c3 * ji);
            p += c3 * j.p;
        }
        (u, p)
    }
}

/// The bordered tangent at `u` (factor of `K(u, p)` given), oriented along `border`.
pub(crate) fn bordered_tangent(
    disc: &Discretisation,
    metric: &Metric,
    factor: &Factor,
    u: &[f64],
    border: &Tangent,
) -> Result<Tangent, StepFailure> {
    let rp = disc.load_derivative(u);
    let b = factor.solve(&rp).map_err(StepFailure::Singular)?;
    tangent_from_solve(metric, &b, border)
}

/// The bordered tangent from `b = K^{-1} R_p` (see [`bordered_tangent`]).
fn tangent_from_solve(
    metric: &Metric,
    b: &[f64],
    border: &Tangent,
) -> Result<Tangent, StepFailure> {
    let denom = metric.wp * border.p - metric.wu * dot(&border.u, b);
    let tp = 1.0 / denom;
    let mut t = Tangent {
        u: b.iter().map(|v| -tp * v).collect(),
        p: tp,
    };
    metric.normalise(&mut t).ok_or_else(|| {
        StepFailure::Singular(SingularTangent {
            n: b.len(),
            reason: "bordered tangent system singular".into(),
        })
    })?;
    Ok(t)
}

/// The residual at `(u, p)` and, if `tangent`, `K`, assembled into `spare`'s storage where it
/// fits (counted in `stats`).
fn evaluate_with(
    disc: &Discretisation,
    u: &[f64],
    p: f64,
    tangent: bool,
    spare: Option<BandMatrix>,
    stats: &mut Stats,
) -> Result<(Vec<f64>, Option<BandMatrix>), EvalError> {
    let ev = disc.evaluate_reusing(
        u,
        p,
        Need {
            residual: true,
            tangent,
        },
        spare,
    )?;
    stats.residuals += 1;
    stats.tangents += usize::from(tangent);
    Ok((ev.residual, ev.tangent))
}

/// [`evaluate_with`] with the tangent: the residual and `K`.
fn evaluate(
    disc: &Discretisation,
    u: &[f64],
    p: f64,
    spare: Option<BandMatrix>,
    stats: &mut Stats,
) -> Result<(Vec<f64>, BandMatrix), EvalError> {
    let (r, k) = evaluate_with(disc, u, p, true, spare, stats)?;
    // The tangent was requested, so it is present.
    let k = k.unwrap_or_else(|| BandMatrix::zeros(disc.ndof(), disc.bandwidth()));
    Ok((r, k))
}

/// Relative size of a full Newton step (displacements against `||u||_inf`, the load against
/// `|p|`) after which a residual that meets Newton's criterion (its own round-off,
/// `64 eps (|K| |u|)_i`, above `tol`) is accepted. Quadratic convergence leaves an error of
/// about `C (1e-9)^2` of the state after such a step; the step that used to be required, one
/// of round-off size (`1e-13`), only confirmed it. `C` grows with the membrane-to-bending
/// stiffness ratio: for the pinned elastica at L/H = 1e4 (256 elements) a bound of `1e-8` put
/// P/P_E 2.7e-6 off the elliptic-integral solution (8.9e-7, the discretisation's, with `1e-9`
/// to `1e-13`), so `1e-9` keeps a factor of 100 in that error. At 5000 elements (L/H = 10,
/// post-buckling), where the residual's floor lies 6-7 times above `tol`: 2.21 -> 2.12
/// iterations per point (`1e-8`: 1.84); at 200 elements the same 1442 factorisations.
const CONVERGED_STEP: f64 = 1e-9;

/// Distance between the corrected point and the third-order predictor, relative to the step,
/// below which the predictor is not judged ([`Solved::predictor_miss`]): there the prediction
/// missed by less than `1e-3` of the step, harmless whatever the error estimate says (on a
/// nearly straight branch the estimate is at round-off and the ratio meaningless). Steps
/// that jump to another branch miss by `O(1)` of the step (0.35 for the cantilever at L/H = 5
/// under a tip force that jumped the snap-back before this check).
const MISS_FLOOR: f64 = 1e-3;

/// The [`Solved::predictor_miss`] above which a step is halved.
const MISS_RATIO: f64 = 4.0;

/// The tangent the corrector holds for its current iterate.
enum IterateTangent {
    /// Assembled at the iterate.
    Assembled(BandMatrix),
    /// The previous iterate's, with its factorisation (after a residual-only evaluation, see
    /// [`ContinuationOptions::lagged_tangent_step`]).
    Lagged(BandMatrix, Box<Factor>),
}

impl IterateTangent {
    fn matrix(&self) -> &BandMatrix {
        match self {
            Self::Assembled(k) | Self::Lagged(k, _) => k,
        }
    }
}

/// The corrector from `base` with step `sigma` (see the module documentation). With
/// `lag > 0`, after a full Newton step of at most `lag` of the state only the residual of the
/// new iterate is assembled; if it has converged and the previous iterate's factorisation
/// gives the base's index and no fold against the base, the point is returned with that
/// factorisation, its tangent and index, marked `lagged`
/// ([`ContinuationOptions::lagged_tangent_step`]); otherwise `K` is assembled and factored
/// at the point as usual.
#[allow(clippy::too_many_arguments)]
pub(crate) fn correct(
    disc: &Discretisation,
    opts: &ContinuationOptions,
    metric: &Metric,
    base: &Base,
    sigma: f64,
    natural_sign: f64,
    lag: f64,
    stats: &mut Stats,
) -> Result<Solved, StepFailure> {
    let natural = opts.method == Method::Natural;
    let p_ref = (1.0 / metric.wp).sqrt();
    let (mut u, mut p): (Vec<f64>, f64) = if natural {
        let dp = natural_sign * sigma * p_ref;
        let scale = if base.t.p.abs() > 1e-12 {
            dp / base.t.p
        } else {
            0.0
        };
        (
            base.u
                .iter()
                .zip(&base.t.u)
                .map(|(a, t)| a + scale * t)
                .collect(),
            base.p + dp,
        )
    } else {
        match &base.taylor {
            Some(terms) => terms.predict(metric, base, sigma),
            None => (
                base.u
                    .iter()
                    .zip(&base.t.u)
                    .map(|(a, t)| a + sigma * t)
                    .collect(),
                base.p + sigma * base.t.p,
            ),
        }
    };
    if !disc.step_is_continuous(&base.u, &u) {
        return Err(StepFailure::Discontinuous);
    }
    // The third-order predictor and its error estimate: its distance from the second-order
    // one (see `Solved::predictor_miss`).
    let predicted = base
        .taylor
        .as_ref()
        .and_then(TaylorTerms::lower_order)
        .map(|second| {
            let (u2, p2) = second.predict(metric, base, sigma);
            (u.clone(), p, metric.distance(&u, p, &u2, p2))
        });
    let (mut r, k0) = evaluate(disc, &u, p, None, stats).map_err(StepFailure::LawLimit)?;
    let mut k = IterateTangent::Assembled(k0);
    // Storage of a factor no longer needed, for the next factorisation (no allocation, and no
    // page faults of fresh memory at large `n`; the same for `K` below).
    let mut spare_l: Option<Vec<f64>> = None;
    // The last iteration's `K^{-1} R_p`, kept for a lagged point's tangent.
    let mut last_b: Option<Vec<f64>> = None;
    let mut rn = norm_inf(&r);
    let mut history: Vec<f64> = vec![rn];
    let mut last_step = f64::INFINITY;
    for it in 0..=opts.max_corrector_iterations {
        // Residual test of `softbeam_incremental::newton`; or, once the residual is below the
        // attainable accuracy of a backward-stable solve (`~ 45 eps ||K||_max ||u||_inf`; the
        // membrane stiffness `EA / h` of slender members puts this above `rtol * force_scale`
        // at `L/H >~ 1e3`), stagnation (less than a factor 4 gained in the last iteration).
        // A lagged `K` only scales round-off here. After two steps only where the second was
        // at most `CONVERGED_STEP`: a first step from a close prediction removes the stiff
        // (membrane) part of the error, and a residual that then gains little need not be
        // round-off; the soft (bending) part shows in it only times its small eigenvalue.
        // Measured on the pinned elastica at L/H = 1e4 (256 elements, third-order predictor,
        // default lag; `tests/third_order_predictor.rs`): points accepted after a second step
        // of 2e-6 to 1e-5 of the state, at 25-75 times the residual of their neighbours, put
        // P/P_E 1.1e-6 off the elliptic integrals; with this condition the largest error is
        // the discretisation's, 8.9e-7. At 5000 elements (L/H 10) the second steps of the
        // points that stagnate there are at most 6e-10, so it costs nothing there.
        let tol = opts.rtol.max(disc.attainable_rtol()) * disc.force_scale(p);
        let n_h = history.len();
        let kr = k.matrix();
        let stagnated = n_h >= 3
            && rn <= 1e-14 * kr.max_abs() * norm_inf(&u)
            && rn > 0.25 * history[n_h - 2]
            && (n_h >= 4 || last_step <= CONVERGED_STEP);
        // After a full step of at most `CONVERGED_STEP` of the state: converged only where
        // Newton's criterion (`|R_i| <= tol + 64 eps (|K||u|)_i` for every entry) holds; it was
        // `rn <= 1e3 tol`. (Tested only when the residual test fails: `|K| |u|` costs a pass
        // over `K`.)
        let done = rn <= tol
            || stagnated
            || (last_step <= CONVERGED_STEP && criterion(&r, Some(kr), &u, tol, true).holds());
        // A converged iterate on a lagged factorisation keeps it when it shows no event
        // against the base: its tangent (from the last iteration's `b = K^{-1} R_p`, at the
        // previous iterate's `R_p`: the same for dead loads, within the lag for the end
        // couples of unshearable elements; no solve) and its index.
        let mut lagged_point = None;
        if let (true, IterateTangent::Lagged(_, factor)) = (done, &k) {
            let tangent = match last_b.take() {
                Some(b) => tangent_from_solve(metric, &b, &base.t)?,
                None => bordered_tangent(disc, metric, factor, &u, &base.t)?,
            };
            let index = disc.stability_index(factor);
            let fold = events::base_slope(metric.wp, base, p) * tangent.p < 0.0;
            if index == base.index && !fold {
                lagged_point = Some((tangent, index));
            }
        }
        let (kc, factor) = match k {
            IterateTangent::Lagged(kl, factor) if lagged_point.is_some() => (kl, *factor),
            IterateTangent::Lagged(kl, factor) => {
                // The tangent at `u` after all (not converged, or the lagged one shows an
                // event), in the lagged one's storage.
                spare_l = factor.into_storage();
                let (rr, kk) =
                    evaluate(disc, &u, p, Some(kl), stats).map_err(StepFailure::LawLimit)?;
                r = rr;
                let factor =
                    Factor::new_reusing(&kk, spare_l.take()).map_err(StepFailure::Singular)?;
                stats.factorisations += 1;
                (kk, factor)
            }
            IterateTangent::Assembled(kk) => {
                let factor =
                    Factor::new_reusing(&kk, spare_l.take()).map_err(StepFailure::Singular)?;
                stats.factorisations += 1;
                (kk, factor)
            }
        };
        if done {
            let lagged = lagged_point.is_some();
            let (tangent, index) = match lagged_point {
                Some(point) => point,
                None => (
                    bordered_tangent(disc, metric, &factor, &u, &base.t)?,
                    disc.stability_index(&factor),
                ),
            };
            let predictor_miss = predicted.as_ref().map_or(0.0, |(up, pp, estimate)| {
                let d = metric.distance(&u, p, up, *pp);
                if d > MISS_FLOOR * sigma.abs() {
                    d / estimate.max(1e-300)
                } else {
                    0.0
                }
            });
            return Ok(Solved {
                st: State {
                    u,
                    p,
                    residual: rn,
                    iterations: it,
                    tangent,
                    index,
                    lagged,
                    // (Set by the step's scan, once per point.)
                    convex: None,
                },
                k: kc,
                factor,
                predictor_miss,
            });
        }
        if it == opts.max_corrector_iterations
            || !rn.is_finite()
            || (it >= 2 && rn > history[0] && rn > 1e3 * tol && !stagnated)
        {
            return Err(StepFailure::Diverged {
                iterations: it,
                residual: rn,
            });
        }
        stats.iterations += 1;
        let neg: Vec<f64> = r.iter().map(|v| -v).collect();
        let (du, dp) = if natural {
            (factor.solve(&neg).map_err(StepFailure::Singular)?, 0.0)
        } else {
            // `K a = -R` and `K b = R_p` in one pass over the factor.
            let rp = disc.load_derivative(&u);
            let (a, b) = factor.solve2(&neg, &rp).map_err(StepFailure::Singular)?;
            let du_a: Vec<f64> = u.iter().zip(&base.u).map(|(x, y)| x - y).collect();
            let nres = metric.inner(&base.t.u, base.t.p, &du_a, p - base.p) - sigma;
            let denom = metric.wp * base.t.p - metric.wu * dot(&base.t.u, &b);
            let dp = -(nres + metric.wu * dot(&base.t.u, &a)) / denom;
            if !dp.is_finite() {
                return Err(StepFailure::Singular(SingularTangent {
                    n: u.len(),
                    reason: "bordered system singular".into(),
                }));
            }
            let du = a.iter().zip(&b).map(|(x, y)| x - dp * y).collect();
            last_b = Some(b);
            (du, dp)
        };
        // The full step relative to the state: the displacements' against `||u||_inf`, the
        // load's against `|p|` (a slender column's load is ~1e-8 of `||u||`).
        let full_step = {
            let next_norm = u
                .iter()
                .zip(&du)
                .fold(0.0f64, |m, (x, d)| m.max((x + d).abs()));
            (norm_inf(&du) / next_norm.max(1e-300)).max(dp.abs() / (p + dp).abs().max(1e-300))
        };
        let residual_only = full_step <= lag;
        // `K` and its factor are kept past this point only for a lagged point (the full,
        // residual-only trial); otherwise their storage serves the next evaluation.
        let mut keep = Some((kc, factor));
        let mut spare_k: Option<BandMatrix> = None;
        // Damping only to stay inside the law's domain / keep tangents continuous.
        let mut alpha = 1.0;
        let mut last_err = None;
        let mut accepted = None;
        for _ in 0..=10 {
            let tu: Vec<f64> = u.iter().zip(&du).map(|(x, d)| x + alpha * d).collect();
            let tp = p + alpha * dp;
            if !disc.step_is_continuous(&u, &tu) {
                last_err = Some(StepFailure::Discontinuous);
                alpha *= 0.5;
                stats.backtracks += 1;
                continue;
            }
            let with_tangent = !(residual_only && alpha == 1.0);
            if with_tangent {
                if let Some((kc, factor)) = keep.take() {
                    spare_k = Some(kc);
                    spare_l = factor.into_storage();
                }
            }
            let spare = if with_tangent { spare_k.take() } else { None };
            let trial = evaluate_with(disc, &tu, tp, with_tangent, spare, stats);
            match trial {
                Ok((rr, kk)) => {
                    accepted = Some((tu, tp, rr, kk));
                    break;
                }
                Err(e) => {
                    last_err = Some(StepFailure::LawLimit(e));
                    alpha *= 0.5;
                    stats.backtracks += 1;
                }
            }
        }
        match accepted {
            Some((tu, tp, rr, kk)) => {
                last_step = if alpha == 1.0 {
                    full_step
                } else {
                    f64::INFINITY
                };
                k = match (kk, keep) {
                    (Some(kk), _) => IterateTangent::Assembled(kk),
                    (None, Some((kc, factor))) => IterateTangent::Lagged(kc, Box::new(factor)),
                    // (A residual-only trial is the first one, before `keep` is released.)
                    (None, None) => {
                        let (_, kk) =
                            evaluate(disc, &tu, tp, None, stats).map_err(StepFailure::LawLimit)?;
                        IterateTangent::Assembled(kk)
                    }
                };
                u = tu;
                p = tp;
                r = rr;
                rn = norm_inf(&r);
                history.push(rn);
            }
            None => {
                return Err(last_err.unwrap_or(StepFailure::Diverged {
                    iterations: it + 1,
                    residual: rn,
                }))
            }
        }
    }
    Err(StepFailure::Diverged {
        iterations: opts.max_corrector_iterations,
        residual: rn,
    })
}

#[cfg(test)]
mod lag_tests {
    use super::*;
    use softbeam_incremental::{ColumnSupports, Resolution, Scene};
    use softbeam_model::LawKind;

    /// A stability change hidden in a lagged point's window (simulated: the step over the
    /// pinned column's first critical load, computed exactly, then stripped of its branch
    /// point and given the old index, as a lagged end whose iterate lay before the crossing
    /// would have) is found when the next step shows the change: the point is verified, its
    /// step undone and computed again with exact tangents, and the run delivers the branch
    /// point of the exact run, bit for bit, once, with every point in order.
    #[test]
    fn an_event_hidden_in_a_lag_window_is_found_by_undoing_its_step() {
        let d = Discretisation::new(&Scene::column(
            LawKind::Timoshenko,
            10.0,
            ColumnSupports::Pinned,
            Resolution {
                elements: 16,
                order: 2,
            },
        ))
        .unwrap();
        let p_max = 0.05;
        let opts = ContinuationOptions {
            lagged_tangent_step: 0.0,
            max_points: 100,
            p_max,
            ..Default::default()
        };
        let u0 = vec![0.0; d.ndof()];
        let exact = Continuation::new(&d, &u0, 0.0, opts.clone()).unwrap().run();
        let is_bp = |p: &BranchPoint| {
            matches!(
                p.special.as_ref().map(|s| &s.kind),
                Some(SpecialKind::BranchPoint)
            )
        };
        let k = exact.points.iter().position(is_bp).expect("a branch point");
        assert_eq!(exact.points.iter().filter(|p| is_bp(p)).count(), 1);
        let before = exact.points[k - 1].stability_index;
        // The same run, stopped at the point before the branch point.
        let mut c = Continuation::new(&d, &u0, 0.0, opts).unwrap();
        let mut got: Vec<BranchPoint> = (0..k).map(|_| c.next().unwrap()).collect();
        assert!(c.pending.is_empty());
        let start = StepStart {
            base: c.base.clone(),
            ds: c.ds,
            specials: c.specials.len(),
        };
        c.advance();
        // Its step: the branch point, then the end; now hide the branch point.
        assert_eq!(c.pending.len(), 2);
        assert!(is_bp(&c.pending[0]));
        c.pending.pop_front();
        c.specials.truncate(start.specials);
        c.pending[0].stability_index = before;
        c.base.index = before;
        c.base.lagged = true;
        c.last_step = Some(start);
        c.held = 1;
        got.extend(c.by_ref());
        assert_eq!(c.lag.rollbacks, 1);
        assert_eq!(c.lag.verified, 1);
        assert_eq!(got.len(), exact.points.len());
        for (g, e) in got.iter().zip(&exact.points) {
            assert_eq!(g.step, e.step);
            assert_eq!((g.p, g.s), (e.p, e.s), "point {}", g.step);
            assert_eq!(g.stability_index, e.stability_index, "point {}", g.step);
            assert_eq!(is_bp(g), is_bp(e), "point {}", g.step);
        }
    }
}
