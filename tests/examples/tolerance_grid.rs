//! The test grid of issue 15 (`docs/tolerance.md`): the `--tolerance` chooser
//! (`softbeam_scene::choose`) checked independently of itself on three scenes at
//! `L/H = 5, 10, 20` and `T = 1e-2, 3e-3, 1e-3`.
//!
//! ```text
//! cargo run --release -p softbeam-tests --example tolerance_grid
//! ```
//!
//! Scenes (the chooser's three kinds of reported quantities):
//!
//! 1. `cantilever`: bonded root (`clamped`), free tip, a dead transverse tip force up to
//!    `F L^2/EI = 10` (a path);
//! 2. `platen post-buckling`: the column between two frictionless platens post-buckled in its
//!    first (sway) mode up to the sway `|v(L)|` of the inextensible elastica at 45 degrees
//!    (`analysis.max_end_deflection`, the scene of `docs/strip.md` Sec. 2);
//! 3. `platen critical`: the same column's first critical load.
//!
//! For each case the generator
//!
//! 1. runs the chooser (`choose` with the default options: what `--tolerance T` runs) and
//!    records the choice, its estimates and its wall time;
//! 2. computes the converged strip itself, on its own ladder `ny = 4, 8, 12` elements across
//!    (`nx = ny ceil(L/H)`, graded [`STRIP_GRADING`]:1 towards bonded faces; the chooser's finest
//!    level is `ny = 8`), the `ny = 12` value with the error estimate `2 |Q_12 - Q_8|` (a bound
//!    on the error of `Q_12` wherever the meshes converge at order 1 or better; the observed
//!    order from the three levels is printed), and the chosen result's actual error against it;
//! 3. brute force: runs every candidate of the chooser's family (each law of
//!    [`CANDIDATE_LAWS`], orders 1-4 or cubic Hermite, elements 2, 4, ..., 256; the strip at
//!    `ny = 2, 4, 8`) with fewer unknowns than the chosen one and computes its actual error
//!    against the converged strip; a candidate within `T` is classified: `split` (its law's own
//!    model error against the strip, the law at 256 elements, or its discretisation error
//!    against that, is above `T/2`: outside the rule `T/2 + T/2` that the README states) or
//!    `conservative` (both true errors within `T/2`, but the chooser's upper estimates are not).
//!
//! The error measure is the chooser's (module docs of `softbeam_scene::choose`): critical loads
//! `|P / P_ref - 1|`; paths: each quantity as a function of the path parameter (the load
//! `F L^2/EI`; the sway `|v(L)|` after buckling, quantities in absolute value), its largest
//! deviation divided by the largest `|value|` on the reference path, the worst quantity. Here it
//! is evaluated at 20 fixed stations of the parameter (`k/20` of the bound, the last one the bound
//! itself, which every path hits exactly; 4-point interpolation in between), so it does not
//! depend on where the continuation puts its points.
//!
//! Exit 1 (naming the case) if a tolerance reported met is more than `T` off the converged strip,
//! if one is reported met where the strip has no converged value, if a cheaper candidate meets
//! the stated rule with a margin of 2 (true model and discretisation errors both within `T/4`:
//! not explained by upper estimates; judged only where the reference's bound holds, observed
//! order >= 1, and is within `T/10`; elsewhere the class says `reference > T/10`), or if the
//! chooser fails.

use softbeam_incremental::Discretisation;
use softbeam_model::slab::slab_critical;
use softbeam_model::{LawKind, Support as Column};
use softbeam_scene::choose::{choose, Choice, ChooseOptions, CANDIDATE_LAWS, STRIP_GRADING};
use softbeam_scene::{RunResult, SceneFile, TraceRecord};
use std::collections::{HashMap, VecDeque};
use std::sync::Mutex;
use std::time::Instant;

const SLENDERNESS: [f64; 3] = [5.0, 10.0, 20.0];
const TOLERANCES: [f64; 3] = [1e-2, 3e-3, 1e-3];
/// Cantilever load bound `F L^2/EI`.
const LOAD_EI: f64 = 10.0;
/// Elements across the thickness of the reference ladder (the last is the reference; 12, not
/// 16: a 320 x 16 strip path at L/H = 20 alone takes about 90 s, the generator's budget is 6
/// minutes).
const REF_NY: [usize; 3] = [4, 8, 12];
/// Elements across of the chooser's strip levels (its family).
const FAMILY_NY: [usize; 3] = [2, 4, 8];
/// Beam elements of the family (the chooser's default ladder 2..=256).
const ELEMENTS: [usize; 8] = [2, 4, 8, 16, 32, 64, 128, 256];
/// Stations of the path parameter.
const STATIONS: usize = 20;
/// Post-buckling paths: largest continuation step (denser points: the 4-point interpolation
/// at the stations stays far below the tolerances).
const POST_STEP: f64 = 0.1;

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum SceneKind {
    Cantilever,
    PostBuckling,
    Critical,
}

const SCENES: [SceneKind; 3] = [
    SceneKind::Cantilever,
    SceneKind::PostBuckling,
    SceneKind::Critical,
];

impl SceneKind {
    fn name(self) -> &'static str {
        match self {
            SceneKind::Cantilever => "cantilever",
            SceneKind::PostBuckling => "platen post-buckling",
            SceneKind::Critical => "platen critical",
        }
    }
}

/// The elastica's sway `2 k / K(k)` at rotation `alpha` of the inflection section
/// (`docs/strip.md`, scene 2).
fn elastica_sway(alpha: f64) -> f64 {
    let k = (alpha / 2.0).sin();
    let (mut a, mut b) = (1.0_f64, (1.0 - k * k).sqrt());
    for _ in 0..40 {
        (a, b) = (0.5 * (a + b), (a * b).sqrt());
    }
    2.0 * k * 2.0 * a / std::f64::consts::PI
}

fn sway() -> f64 {
    elastica_sway(std::f64::consts::FRAC_PI_4)
}

/// A member of the chooser's family.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Cand {
    /// A beam law at `n` elements of order `p` (`p` is ignored by the cubic Hermite laws).
    Beam { law: LawKind, n: usize, p: usize },
    /// The strip at `nx x ny` Q2 elements.
    Strip { nx: usize, ny: usize },
}

impl Cand {
    fn label(self, hermite: bool) -> String {
        match self {
            Cand::Beam { law, n, .. } if hermite => format!("{} {n}H", law.name()),
            Cand::Beam { law, n, p } => format!("{} {n}x{p}", law.name()),
            Cand::Strip { nx, ny } => format!("plane-strain {nx}x{ny}"),
        }
    }
}

/// The scene as TOML with a law and resolution.
fn scene_toml(kind: SceneKind, s: f64, cand: Option<Cand>) -> String {
    let (supports, load, analysis) = match kind {
        SceneKind::Cantilever => (
            ("clamped", "free"),
            "direction = [0.0, -1.0]",
            // 300 points: the beams and the converging strips need 20-60; a strip past the
            // corner's fold (L/H = 5) would otherwise follow its folded branch for minutes.
            format!("kind = \"path\"\nmax_load_ei = {LOAD_EI:?}\nmax_points = 300"),
        ),
        SceneKind::PostBuckling => (
            ("platen", "platen"),
            "direction = [-1.0, 0.0]",
            format!(
                "kind = \"post-buckling\"\nmode = 1\nmax_end_deflection = {:?}\nmax_points = 2000\nmax_step = {POST_STEP:?}",
                sway()
            ),
        ),
        SceneKind::Critical => (
            ("platen", "platen"),
            "direction = [-1.0, 0.0]",
            "kind = \"critical\"".to_string(),
        ),
    };
    let (law, res) = match cand {
        None => ("timoshenko".to_string(), String::new()),
        Some(Cand::Beam { law, n, p }) => (
            law.name().to_string(),
            format!("[resolution]\nelements = {n}\norder = {p}\n"),
        ),
        Some(Cand::Strip { nx, ny }) => (
            "plane-strain".to_string(),
            format!(
                "[resolution]\nelements = {nx}\norder = 2\nthickness_elements = {ny}\ngrading = {STRIP_GRADING:?}\n"
            ),
        ),
    };
    let method = if kind == SceneKind::Critical && cand.is_some() {
        "method = \"discrete\"\n"
    } else {
        ""
    };
    format!(
        "[beam]\nlaw = \"{law}\"\nslenderness = {s:?}\n[supports]\nleft = \"{}\"\nright = \"{}\"\n\
         [[load]]\nkind = \"end-force\"\nat = \"right\"\n{load}\n[analysis]\n{analysis}\n{method}{res}",
        supports.0, supports.1
    )
}

/// The reported quantities at the stations: `[quantity][station]` (paths), or the critical
/// loads.
#[derive(Debug, Clone, PartialEq)]
enum Q {
    Critical(f64),
    Path(Vec<Vec<f64>>),
}

/// Four-point Lagrange interpolation of `ys(xs)` at `x` (`xs` increasing, `x` in range).
fn interpolate(xs: &[f64], ys: &[f64], x: f64) -> f64 {
    let n = xs.len();
    let i = xs.partition_point(|&v| v < x).clamp(1, n - 1);
    let lo = i.saturating_sub(2).min(n.saturating_sub(4));
    let hi = (lo + 4).min(n);
    let mut y = 0.0;
    for j in lo..hi {
        let mut w = 1.0;
        for k in lo..hi {
            if k != j {
                w *= (x - xs[k]) / (xs[j] - xs[k]);
            }
        }
        y += w * ys[j];
    }
    y
}

/// The path's quantities at the stations, or why it has none (it does not reach the bound).
fn stations(kind: SceneKind, records: &[TraceRecord]) -> Result<Q, String> {
    let (bound, param, values): (f64, Vec<f64>, Vec<[f64; 5]>) = match kind {
        SceneKind::Cantilever => (
            LOAD_EI,
            records.iter().map(|r| r.load_ei).collect(),
            records
                .iter()
                .map(|r| {
                    [
                        r.tip_x,
                        r.tip_y,
                        r.tip_rotation,
                        r.mid_deflection,
                        r.end_shortening,
                    ]
                })
                .collect(),
        ),
        SceneKind::PostBuckling => (
            sway(),
            records.iter().map(|r| r.tip_y.abs()).collect(),
            records
                .iter()
                .map(|r| {
                    [
                        r.load.abs(),
                        r.tip_x.abs(),
                        r.tip_rotation.abs(),
                        r.mid_deflection.abs(),
                        r.end_shortening.abs(),
                    ]
                })
                .collect(),
        ),
        SceneKind::Critical => return Err("not a path".into()),
    };
    // The monotone prefix of the parameter; it must end at the bound.
    let mut n = 1;
    while n < param.len() && param[n] > param[n - 1] {
        n += 1;
    }
    let end = param.get(n - 1).copied().unwrap_or(0.0);
    if n < 4 || (end - bound).abs() > 1e-6 * bound {
        let fold = records.iter().find(|r| r.special == Some("fold"));
        return Err(match fold {
            Some(f) if kind == SceneKind::Cantilever => {
                format!("fold at F L^2/EI = {:.2}", f.load_ei)
            }
            _ => format!("stops at {end:.4} of {bound:.4}"),
        });
    }
    let xs = &param[..n];
    Ok(Q::Path(
        (0..5)
            .map(|q| {
                let ys: Vec<f64> = values[..n].iter().map(|v| v[q]).collect();
                (1..=STATIONS)
                    .map(|k| {
                        if k == STATIONS {
                            ys[n - 1]
                        } else {
                            interpolate(xs, &ys, bound * k as f64 / STATIONS as f64)
                        }
                    })
                    .collect()
            })
            .collect(),
    ))
}

fn quantities(kind: SceneKind, r: &RunResult) -> Result<Q, String> {
    match r {
        RunResult::Critical(c) => c
            .points
            .first()
            .map(|p| Q::Critical(p.load))
            .ok_or_else(|| "no critical load".into()),
        RunResult::Path(p) => stations(kind, &p.records),
    }
}

/// The relative error of `a` against the reference `r` (module docs).
fn error(a: &Q, r: &Q) -> f64 {
    match (a, r) {
        (Q::Critical(a), Q::Critical(r)) => (a / r - 1.0).abs(),
        (Q::Path(a), Q::Path(r)) => {
            let mut worst = 0.0f64;
            for (qa, qr) in a.iter().zip(r) {
                let scale = qr.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if scale < 1e-12 {
                    continue;
                }
                for (x, y) in qa.iter().zip(qr) {
                    let d = (x - y).abs() / scale;
                    worst = worst.max(if d.is_finite() { d } else { f64::INFINITY });
                }
            }
            worst
        }
        _ => f64::INFINITY,
    }
}

/// One run of a candidate.
#[derive(Debug, Clone)]
struct Sample {
    unknowns: usize,
    q: Result<Q, String>,
    seconds: f64,
}

fn unknowns(sf: &SceneFile) -> Result<usize, String> {
    let plan = sf.plan().map_err(|e| e.to_string())?;
    let sc = plan.scene.as_ref().ok_or("no discretisation")?;
    let d = match plan.strip {
        Some(res) => Discretisation::plane_strain(sc, res),
        None => Discretisation::new(sc),
    };
    d.map(|d| d.ndof()).map_err(|e| e.to_string())
}

fn run_cand(kind: SceneKind, s: f64, cand: Cand) -> Sample {
    let smp = run_cand_quiet(kind, s, cand);
    if smp.seconds > 1.0 {
        eprintln!(
            "tolerance_grid: {} L/H {s} {cand:?}: {:.1} s",
            kind.name(),
            smp.seconds
        );
    }
    smp
}

fn run_cand_quiet(kind: SceneKind, s: f64, cand: Cand) -> Sample {
    let t = Instant::now();
    let sf = match SceneFile::from_toml(&scene_toml(kind, s, Some(cand))) {
        Ok(sf) => sf,
        Err(e) => {
            return Sample {
                unknowns: 0,
                q: Err(e.to_string()),
                seconds: 0.0,
            }
        }
    };
    let n = unknowns(&sf).unwrap_or(0);
    let q = sf
        .run()
        .map_err(|e| e.to_string())
        .and_then(|r| quantities(kind, &r));
    Sample {
        unknowns: n,
        q,
        seconds: t.elapsed().as_secs_f64(),
    }
}

/// Unknowns of a beam candidate without running it.
fn cand_unknowns(kind: SceneKind, s: f64, cand: Cand) -> usize {
    SceneFile::from_toml(&scene_toml(kind, s, Some(cand)))
        .ok()
        .and_then(|sf| unknowns(&sf).ok())
        .unwrap_or(usize::MAX)
}

fn is_hermite(kind: SceneKind, s: f64, law: LawKind) -> bool {
    let a = cand_unknowns(kind, s, Cand::Beam { law, n: 2, p: 1 });
    let b = cand_unknowns(kind, s, Cand::Beam { law, n: 2, p: 2 });
    a == b
}

fn orders(hermite: bool) -> Vec<usize> {
    if hermite {
        vec![1]
    } else {
        vec![1, 2, 3, 4]
    }
}

/// Runs the jobs on `threads` threads, longest (first) first; results in job order.
fn pool<T: Send>(jobs: Vec<Box<dyn FnOnce() -> T + Send + '_>>, threads: usize) -> Vec<T> {
    let n = jobs.len();
    let queue = Mutex::new(jobs.into_iter().enumerate().collect::<VecDeque<_>>());
    let results: Mutex<Vec<Option<T>>> = Mutex::new((0..n).map(|_| None).collect());
    std::thread::scope(|sc| {
        for _ in 0..threads {
            sc.spawn(|| loop {
                let job = queue.lock().expect("job queue").pop_front();
                let Some((i, job)) = job else { break };
                let r = job();
                results.lock().expect("results")[i] = Some(r);
            });
        }
    });
    results
        .into_inner()
        .expect("results")
        .into_iter()
        .map(|r| r.expect("every job ran"))
        .collect()
}

/// The converged strip of one scene and `L/H`.
#[derive(Debug, Clone)]
struct Reference {
    /// `Ok((value, error estimate, observed order))`, or why there is none.
    value: Result<(Q, f64, f64), String>,
    /// A one-number summary of the reference (the end value of the main quantity).
    summary: String,
}

fn reference(kind: SceneKind, s: f64, strips: &HashMap<usize, Sample>) -> Reference {
    let qs: Vec<Result<&Q, String>> = REF_NY
        .iter()
        .map(|ny| match strips.get(ny).map(|smp| &smp.q) {
            Some(Ok(q)) => Ok(q),
            Some(Err(e)) => Err(format!("ny {ny}: {e}")),
            None => Err(format!("ny {ny}: not run")),
        })
        .collect();
    let fails: Vec<String> = qs.iter().filter_map(|q| q.clone().err()).collect();
    if !fails.is_empty() {
        return Reference {
            value: Err(fails.join("; ")),
            summary: "-".into(),
        };
    }
    let [Ok(a), Ok(b), Ok(c)] = [&qs[0], &qs[1], &qs[2]] else {
        unreachable!("checked above")
    };
    let d01 = error(a, b);
    let d12 = error(b, c);
    // The error of the finest level, bounded for any order r >= 1 of convergence: with mesh
    // ratio rho = 12/8, e_12 <= |Q_12 - Q_8| / (rho^r - 1) <= |Q_12 - Q_8| / (rho - 1).
    let rho = REF_NY[2] as f64 / REF_NY[1] as f64;
    let est = d12 / (rho - 1.0);
    let order = observed_order(d01, d12);
    let summary = match c {
        Q::Critical(p) => {
            let slab = slab_critical(Column::Pinned, s, 1)
                .map(|c| format!("{:+.1e}", c.load / p - 1.0))
                .unwrap_or_else(|e| e.to_string());
            format!("P/(mu B H) = {p:.7} (slab's closed form: {slab})")
        }
        Q::Path(v) => match kind {
            SceneKind::Cantilever => format!("-v(L)/L = {:.6}", -v[1][STATIONS - 1]),
            _ => format!(
                "F L^2/EI = {:.5}, end shortening {:.6}",
                v[0][STATIONS - 1] * 3.0 * s * s,
                v[4][STATIONS - 1]
            ),
        },
    };
    Reference {
        value: Ok(((*c).clone(), est, order)),
        summary,
    }
}

/// The order `r` with `(h_0^r - h_1^r) / (h_1^r - h_2^r) = d01 / d12` on the reference
/// ladder (`h = 1 / ny`; NaN where the differences do not shrink).
fn observed_order(d01: f64, d12: f64) -> f64 {
    let h = REF_NY.map(|n| 1.0 / n as f64);
    let ratio = |r: f64| (h[0].powf(r) - h[1].powf(r)) / (h[1].powf(r) - h[2].powf(r));
    let target = d01 / d12;
    if !(target.is_finite() && target > ratio(0.01)) {
        return f64::NAN;
    }
    let (mut lo, mut hi) = (0.01, 12.0);
    if ratio(hi) < target {
        return hi;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) < target {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// A brute-force job: one law's candidates of one scene and `L/H`, run.
type BruteJob = Box<dyn FnOnce() -> Vec<(SceneKind, f64, Cand, Sample)> + Send>;

/// One case's findings.
struct Case {
    kind: SceneKind,
    s: f64,
    t: f64,
    choice: Result<Choice, String>,
    /// The chosen candidate (`None`: the chooser failed).
    chosen: Option<Cand>,
    chosen_sample: Option<Sample>,
    actual: Option<f64>,
    /// Cheapest candidate of the family within `T` of the reference (brute force), with its
    /// unknowns and error.
    cheapest: Option<(String, usize, f64)>,
    /// Cheaper candidates than the chosen within `T`: label, error, class.
    cheaper: Vec<(String, f64, &'static str)>,
    strip_alone: Option<(String, f64)>,
    failures: Vec<String>,
}

fn chosen_cand(c: &Choice) -> Option<Cand> {
    let n = c.elements?;
    if c.law == "plane-strain" {
        return Some(Cand::Strip {
            nx: n,
            ny: c.thickness_elements?,
        });
    }
    let law: LawKind = c.law.parse().ok()?;
    Some(Cand::Beam {
        law,
        n,
        p: c.order.unwrap_or(1),
    })
}

fn main() {
    let start = Instant::now();
    let groups: Vec<(SceneKind, f64)> = SCENES
        .iter()
        .flat_map(|&k| SLENDERNESS.iter().map(move |&s| (k, s)))
        .collect();
    let sx = |s: f64| (s.ceil() as usize).max(1);

    // Phase 1: the strip levels (reference and family) and the chooser runs, in parallel,
    // the longest first.
    enum Out {
        Strip(SceneKind, f64, usize, Sample),
        Choice(SceneKind, f64, f64, Box<Result<Choice, String>>),
    }
    let mut jobs: Vec<(f64, Box<dyn FnOnce() -> Out + Send>)> = Vec::new();
    for &(kind, s) in &groups {
        let mut nys: Vec<usize> = REF_NY.iter().chain(&FAMILY_NY).copied().collect();
        nys.sort_unstable();
        nys.dedup();
        for ny in nys {
            let cost = (ny * ny * ny * ny) as f64
                * s
                * if kind == SceneKind::Critical {
                    0.1
                } else {
                    1.0
                };
            jobs.push((
                cost,
                Box::new(move || {
                    let cand = Cand::Strip { nx: ny * sx(s), ny };
                    Out::Strip(kind, s, ny, run_cand(kind, s, cand))
                }),
            ));
        }
        for t in TOLERANCES {
            let cost = if kind == SceneKind::Critical {
                1.0
            } else {
                4096.0 * s
            };
            jobs.push((
                cost,
                Box::new(move || {
                    let r = SceneFile::from_toml(&scene_toml(kind, s, None))
                        .map_err(|e| e.to_string())
                        .and_then(|sf| sf.to_table().map_err(|e| e.to_string()))
                        .and_then(|table| {
                            choose(&table, t, &ChooseOptions::default()).map_err(|e| e.to_string())
                        });
                    if let Ok(c) = &r {
                        eprintln!(
                            "tolerance_grid: {} L/H {s} T {t:e}: {:.1} s, {}",
                            kind.name(),
                            c.seconds,
                            c.line()
                        );
                    }
                    Out::Choice(kind, s, t, Box::new(r))
                }),
            ));
        }
    }
    jobs.sort_by(|a, b| b.0.total_cmp(&a.0));
    let outs = pool(jobs.into_iter().map(|(_, j)| j).collect(), 2);
    let mut strips: HashMap<(SceneKind, u64), HashMap<usize, Sample>> = HashMap::new();
    let mut choices: HashMap<(SceneKind, u64, u64), Result<Choice, String>> = HashMap::new();
    for o in outs {
        match o {
            Out::Strip(k, s, ny, smp) => {
                strips.entry((k, s.to_bits())).or_default().insert(ny, smp);
            }
            Out::Choice(k, s, t, c) => {
                choices.insert((k, s.to_bits(), t.to_bits()), *c);
            }
        }
    }
    eprintln!(
        "tolerance_grid: strips and choices done at {:.0} s",
        start.elapsed().as_secs_f64()
    );

    // Phase 2: the brute force over the beam family, per (scene, L/H, law), up to the largest
    // chosen number of unknowns of the three T (all of the family where a choice is a strip
    // or failed), plus the chosen candidates themselves (timed alone) and each law at 256
    // elements (its converged value).
    let mut refs: HashMap<(SceneKind, u64), Reference> = HashMap::new();
    for &(kind, s) in &groups {
        refs.insert(
            (kind, s.to_bits()),
            reference(kind, s, &strips[&(kind, s.to_bits())]),
        );
    }
    let mut jobs2: Vec<BruteJob> = Vec::new();
    for &(kind, s) in &groups {
        // Cheaper than a met choice: fewer unknowns; an unmet one: the whole family (is
        // there a member within T after all?); no converged strip: nothing to compare with.
        let converged = refs[&(kind, s.to_bits())].value.is_ok();
        let bound = TOLERANCES
            .iter()
            .map(|t| match &choices[&(kind, s.to_bits(), t.to_bits())] {
                _ if !converged => 0,
                Ok(c) if c.met => c.unknowns,
                _ => usize::MAX,
            })
            .max()
            .unwrap_or(usize::MAX);
        let chosen: Vec<Cand> = TOLERANCES
            .iter()
            .filter_map(|t| match &choices[&(kind, s.to_bits(), t.to_bits())] {
                Ok(c) => chosen_cand(c),
                Err(_) => None,
            })
            .collect();
        for law in CANDIDATE_LAWS {
            let chosen = chosen.clone();
            jobs2.push(Box::new(move || {
                let herm = is_hermite(kind, s, law);
                let mut todo: Vec<Cand> = Vec::new();
                for p in orders(herm) {
                    for n in ELEMENTS {
                        let c = Cand::Beam { law, n, p };
                        if cand_unknowns(kind, s, c) >= bound {
                            break;
                        }
                        todo.push(c);
                    }
                }
                todo.push(Cand::Beam {
                    law,
                    n: 256,
                    p: if herm { 1 } else { 4 },
                });
                for c in chosen {
                    if matches!(c, Cand::Beam { law: l, .. } if l == law) {
                        todo.push(c);
                    }
                }
                todo.sort_by_key(|c| format!("{c:?}"));
                todo.dedup();
                todo.into_iter()
                    .map(|c| (kind, s, c, run_cand(kind, s, c)))
                    .collect()
            }));
        }
    }
    let mut beams: HashMap<(SceneKind, u64), HashMap<Cand, Sample>> = HashMap::new();
    for v in pool(jobs2, 2) {
        for (k, s, c, smp) in v {
            beams.entry((k, s.to_bits())).or_default().insert(c, smp);
        }
    }
    eprintln!(
        "tolerance_grid: brute force done at {:.0} s",
        start.elapsed().as_secs_f64()
    );

    // Assemble the cases.
    let mut cases: Vec<Case> = Vec::new();
    for &(kind, s) in &groups {
        let key = (kind, s.to_bits());
        let rf = &refs[&key];
        let st = &strips[&key];
        let bm = &beams[&key];
        // Every family member run, with its error against the reference.
        let mut family: Vec<(Cand, usize, f64, f64)> = Vec::new(); // cand, unknowns, error, s
        let herm: HashMap<LawKind, bool> = CANDIDATE_LAWS
            .iter()
            .map(|&l| (l, is_hermite(kind, s, l)))
            .collect();
        if let Ok((rq, _, _)) = &rf.value {
            for ny in FAMILY_NY {
                if let Some(smp) = st.get(&ny) {
                    let e = smp.q.as_ref().map_or(f64::INFINITY, |q| error(q, rq));
                    family.push((
                        Cand::Strip { nx: ny * sx(s), ny },
                        smp.unknowns,
                        e,
                        smp.seconds,
                    ));
                }
            }
            for (c, smp) in bm {
                let e = smp.q.as_ref().map_or(f64::INFINITY, |q| error(q, rq));
                family.push((*c, smp.unknowns, e, smp.seconds));
            }
        }
        family.sort_by(|a, b| (a.1, format!("{:?}", a.0)).cmp(&(b.1, format!("{:?}", b.0))));
        let label = |c: Cand| match c {
            Cand::Beam { law, .. } => c.label(herm[&law]),
            Cand::Strip { .. } => c.label(false),
        };
        for t in TOLERANCES {
            let choice = choices[&(kind, s.to_bits(), t.to_bits())].clone();
            let mut case = Case {
                kind,
                s,
                t,
                choice: choice.clone(),
                chosen: None,
                chosen_sample: None,
                actual: None,
                cheapest: None,
                cheaper: Vec::new(),
                strip_alone: None,
                failures: Vec::new(),
            };
            let name = format!("{} L/H = {s} T = {t:e}", kind.name());
            let c = match choice {
                Ok(c) => c,
                Err(e) => {
                    case.failures
                        .push(format!("{name}: the chooser failed: {e}"));
                    cases.push(case);
                    continue;
                }
            };
            case.chosen = chosen_cand(&c);
            case.chosen_sample = case.chosen.and_then(|cc| match cc {
                Cand::Strip { ny, .. } => st.get(&ny).cloned(),
                Cand::Beam { .. } => bm.get(&cc).cloned(),
            });
            // The strip alone: the cheapest strip level within T of the reference.
            let strip_levels: Vec<&(Cand, usize, f64, f64)> = family
                .iter()
                .filter(|f| matches!(f.0, Cand::Strip { .. }))
                .collect();
            case.strip_alone = strip_levels
                .iter()
                .find(|f| f.2 <= t)
                .or(strip_levels.last())
                .map(|f| (label(f.0), f.3));
            match &rf.value {
                Err(why) => {
                    if c.met {
                        case.failures.push(format!(
                            "{name}: reported met, but the strip has no converged value ({why})"
                        ));
                    }
                }
                Ok((rq, est, order)) => {
                    // The reference decides a miss only where its error bound holds (observed
                    // order >= 1) and is within T/10.
                    let sound = *order >= 1.0 && *est <= 0.1 * t;
                    // 2. The chosen result against the converged strip.
                    match quantities(kind, &c.result) {
                        Ok(q) => {
                            let e = error(&q, rq);
                            case.actual = Some(e);
                            if c.met && e > t {
                                case.failures.push(format!(
                                    "{name}: reported met with {} but {e:.2e} > T off the converged strip",
                                    c.line()
                                ));
                            }
                        }
                        Err(why) => {
                            if c.met {
                                case.failures.push(format!(
                                    "{name}: reported met but its result has no comparable quantities: {why}"
                                ));
                            }
                        }
                    }
                    // 3. Brute force.
                    case.cheapest = family
                        .iter()
                        .find(|f| f.2 <= t)
                        .map(|f| (label(f.0), f.1, f.2));
                    let chosen_n = if c.met { c.unknowns } else { usize::MAX };
                    for f in family.iter().filter(|f| f.1 < chosen_n && f.2 <= t) {
                        let class = match f.0 {
                            // The strip has no model error: its actual error is its
                            // discretisation error.
                            Cand::Strip { .. } if f.2 > 0.5 * t => "split",
                            Cand::Strip { .. } if f.2 <= 0.25 * t => "MISS",
                            Cand::Strip { .. } => "conservative",
                            Cand::Beam { law, .. } => {
                                let conv = bm.get(&Cand::Beam {
                                    law,
                                    n: 256,
                                    p: if herm[&law] { 1 } else { 4 },
                                });
                                let cand_q = bm.get(&f.0).and_then(|smp| smp.q.as_ref().ok());
                                match (conv.and_then(|smp| smp.q.as_ref().ok()), cand_q) {
                                    (Some(cq), Some(q)) => {
                                        let model = error(cq, rq);
                                        let disc = error(q, cq);
                                        if model > 0.5 * t || disc > 0.5 * t {
                                            "split"
                                        } else if model <= 0.25 * t && disc <= 0.25 * t {
                                            "MISS"
                                        } else {
                                            "conservative"
                                        }
                                    }
                                    _ => "split",
                                }
                            }
                        };
                        let class = if sound { class } else { "reference > T/10" };
                        if class == "MISS" {
                            case.failures.push(format!(
                                "{name}: chooser miss: {} ({} unknowns) is {:.2e} off the converged strip, \
                                 within T/4 for both model and discretisation error, cheaper than the chosen {}",
                                label(f.0),
                                f.1,
                                f.2,
                                c.line()
                            ));
                        }
                        case.cheaper.push((label(f.0), f.2, class));
                    }
                    if !c.met && case.cheapest.is_some() {
                        // Not met although a family member is within T: only a split or an
                        // estimate can explain it (classified above); nothing more to check.
                    }
                }
            }
            cases.push(case);
        }
    }

    // Output.
    println!(
        "Each case: the chooser's choice (`choose` with the default options, what `--tolerance T` \
         runs), its estimates, its actual error against the converged strip computed here \
         (`ny = 12`), and the brute force over the family.\n"
    );
    println!("## The converged strip (references)\n");
    println!("| scene | L/H | strip ny = 12, at the bound | error est. 2 \\|Q_12 - Q_8\\| | observed order |");
    println!("|---|---|---|---|---|");
    for &(kind, s) in &groups {
        let r = &refs[&(kind, s.to_bits())];
        match &r.value {
            Ok((_, e, o)) => println!(
                "| {} | {s} | {} | {e:.1e} | {o:.2} |",
                kind.name(),
                r.summary
            ),
            Err(why) => println!(
                "| {} | {s} | no converged value: {why} | - | - |",
                kind.name()
            ),
        }
    }
    println!("\n## The grid\n");
    println!(
        "| scene | L/H | T | chosen | unknowns | met | est. model + disc. | actual error | cheaper within T (brute force) | cheapest within T |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    for c in &cases {
        let (chosen, n, met, est) = match &c.choice {
            Ok(ch) => (
                c.chosen.map_or_else(
                    || format!("{} closed form", ch.law),
                    |cc| match cc {
                        Cand::Beam { n, .. } if ch.order.is_none() => format!("{} {n}H", ch.law),
                        other => other.label(false),
                    },
                ),
                ch.unknowns.to_string(),
                if ch.met {
                    "yes".to_string()
                } else if ch.outcome.contains("NOT verified") {
                    "NOT verified".to_string()
                } else {
                    "NOT met".to_string()
                },
                format!("{:.1e} + {:.1e}", ch.model_error, ch.discretisation_error),
            ),
            Err(e) => (
                format!("chooser failed: {e}"),
                "-".into(),
                "-".into(),
                "-".into(),
            ),
        };
        let actual = c
            .actual
            .map_or_else(|| "-".to_string(), |e| format!("{e:.1e}"));
        let cheaper = if c.cheaper.is_empty() {
            if c.actual.is_some() || c.cheapest.is_some() {
                "none".to_string()
            } else {
                "-".to_string()
            }
        } else {
            let mut v: Vec<String> = c
                .cheaper
                .iter()
                .take(3)
                .map(|(l, e, class)| format!("{l} {e:.1e} ({class})"))
                .collect();
            if c.cheaper.len() > 3 {
                v.push(format!("{} more", c.cheaper.len() - 3));
            }
            v.join(", ")
        };
        let cheapest = c.cheapest.as_ref().map_or_else(
            || "none".to_string(),
            |(l, n, e)| format!("{l} ({n}) {e:.1e}"),
        );
        println!(
            "| {} | {} | {:e} | {chosen} | {n} | {met} | {est} | {actual} | {cheaper} | {cheapest} |",
            c.kind.name(),
            c.s,
            c.t
        );
    }
    println!("\n## Cost of choosing (wall time, s)\n");
    println!("<!-- timing -->");
    println!(
        "| scene | L/H | T | --tolerance | chosen alone | strip alone (level within T) | runs |"
    );
    println!("|---|---|---|---|---|---|---|");
    for c in &cases {
        let (tol, runs) = match &c.choice {
            Ok(ch) => (format!("{:.2}", ch.seconds), ch.runs.to_string()),
            Err(_) => ("-".into(), "-".into()),
        };
        let alone = c
            .chosen_sample
            .as_ref()
            .map_or_else(|| "-".to_string(), |smp| format!("{:.3}", smp.seconds));
        let strip = c
            .strip_alone
            .as_ref()
            .map_or_else(|| "-".to_string(), |(l, t)| format!("{t:.2} ({l})"));
        println!(
            "| {} | {} | {:e} | {tol} | {alone} | {strip} | {runs} |",
            c.kind.name(),
            c.s,
            c.t
        );
    }
    println!(
        "\nGenerator wall time: {:.0} s (2 threads).",
        start.elapsed().as_secs_f64()
    );
    println!("<!-- end timing -->");
    let failures: Vec<&String> = cases.iter().flat_map(|c| &c.failures).collect();
    if !failures.is_empty() {
        for f in &failures {
            eprintln!("tolerance_grid: FAIL {f}");
        }
        std::process::exit(1);
    }
}
