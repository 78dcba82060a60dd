//! The classical linearised buckling eigenproblem `(K0 + p KG) x = 0`.
//!
//! This is the shortcut of commercial codes: `K0 = K(0, 0)` is the tangent of the unloaded
//! beam and `KG = dK/dp` is the geometric stiffness of the *linear* pre-buckling state
//! `u1 = K0^-1 f_ref` (the derivative of the tangent along `(u, p) = t (u1, 1)` at `t = 0`,
//! here by a central difference of step `h = 1e-6`, error `O(h^2) ~ 1e-12` relative). It ignores
//! the pre-buckling change of geometry and of the section stiffnesses, which the finite-strain
//! critical loads of [`crate::critical`] include.
//!
//! Solved by subspace iteration on `K0^-1 (-KG)` for its largest positive eigenvalues
//! `mu = 1/p` with Rayleigh-Ritz in the `K0` inner product (`K0` is positive definite for any
//! scene without a mechanism). Cost per sweep: `m` banded solves and products, `m = count + 4`.
//!
//! # Constrained problems
//! With constraint multipliers (the strip's pressures) `K0` is a saddle-point matrix, so the
//! iteration uses an unsymmetric Rayleigh-Ritz in the Euclidean inner product
//! (`run_unsymmetric`). `KG` couples displacements and multipliers (the change of the
//! linearised constraint `det F = 1` along the pre-buckling state), which makes the pencil
//! non-definite, and on short strips its leading eigenvalues are complex: Q2 4 x 16 at
//! `L/H = 2`, the largest `mu` are `0.517 +- 0.151i` and a cloud of modulus about 0.29
//! (`cargo run --release -p softbeam-bifurcation --example linear_pencil_spectrum`), so no
//! Ritz value converges; the iteration stops after `COMPLEX_SWEEPS` sweeps with a complex
//! wanted value. Then the pencil is taken with the coupling projected out, `P (-KG) P` with
//! `P` zeroing the multipliers ([`DiscreteProblem::constraint_dofs`]; the constraint held at
//! its unloaded linearisation): the images `K0^-1 P (-KG) P x` satisfy the unloaded
//! constraint, on which `K0` is positive definite, so that pencil is definite, its spectrum
//! real (there 1.32, 0.43, 0.29), and the symmetric iteration converges. It ignores the
//! constraint's change, so where the full pencil converges it is less accurate (Q2 20 x 4 at
//! `L/H = 10`: mode 2 `p = 0.1299` against the full pencil's 0.1393 and the finite-strain
//! 0.1390), and the full pencil is tried first.
//!
//! [`DiscreteProblem::constraint_dofs`]: softbeam_incremental::DiscreteProblem::constraint_dofs

use nalgebra::DMatrix;
use softbeam_incremental::band::BandMatrix;
use softbeam_incremental::linsolve::{Factor, SingularTangent};
use softbeam_incremental::newton::norm_inf;
use softbeam_incremental::{Discretisation, EvalError, Need};
use thiserror::Error;

/// Failure of the linearised buckling analysis.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LinearBucklingError {
    /// Evaluation outside the law's domain (should not happen at the reference state).
    #[error("{0}")]
    LawLimit(#[from] EvalError),
    /// `K0` is singular.
    #[error("{0}")]
    Singular(#[from] SingularTangent),
    /// The unloaded tangent is not positive definite.
    #[error("the unloaded tangent K0 has {0} negative eigenvalues")]
    Indefinite(usize),
    /// The loads cause no compression: no positive buckling load.
    #[error("the load pattern has no positive linearised buckling load")]
    NoBuckling,
    /// The tangents at `+h` and `-h` have different sizes or bands (a discretisation whose
    /// band depends on the state; none does).
    #[error("the tangents of the pre-buckling state differ in size or band")]
    Layout,
    /// No Ritz value met the tolerance within the sweep budget.
    #[error(
        "subspace iteration: no linearised buckling load converged to rtol {rtol:e} in \
         {sweeps} sweeps"
    )]
    NotConverged {
        /// Sweeps done, over every pass tried (the full and the projected pencil of a
        /// constrained problem, the shifted second pass).
        sweeps: usize,
        /// The tolerance asked for.
        rtol: f64,
        /// The last sweep's smallest positive load, unconverged (what was computed: enough
        /// for a load scale), if any.
        estimate: Option<f64>,
    },
}

/// A linearised buckling load and its mode.
#[derive(Debug, Clone, PartialEq)]
pub struct LinearBucklingMode {
    /// Load parameter `p` (units of the scene's loads).
    pub p: f64,
    /// Mode, unit 2-norm.
    pub mode: Vec<f64>,
}

fn tangent(d: &Discretisation, u: &[f64], p: f64) -> Result<BandMatrix, EvalError> {
    Ok(d.evaluate(
        u,
        p,
        Need {
            residual: false,
            tangent: true,
        },
    )?
    .tangent
    .expect("tangent requested"))
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

/// The `count` smallest positive linearised buckling loads of a scene (fewer when the sweep
/// budget ran out with only the leading ones converged; none converged is
/// [`LinearBucklingError::NotConverged`]).
pub fn linear_buckling(
    d: &Discretisation,
    count: usize,
) -> Result<Vec<LinearBucklingMode>, LinearBucklingError> {
    linear_buckling_to(d, count, LINEAR_BUCKLING_RTOL)
}

/// [`linear_buckling`]'s tolerance on the change of the loads between sweeps: above the
/// round-off floor of the Ritz values (measured: they jitter by up to 6e-9 relative from
/// sweep to sweep at `L/H = 1000`, linear law, 16 cubic elements, where `1e-11`, the former
/// tolerance, was never met and the iteration ran its 500 sweeps).
pub const LINEAR_BUCKLING_RTOL: f64 = 1e-8;

/// [`linear_buckling`] to a relative tolerance `rtol` on the loads (the change of the Ritz
/// values between sweeps); a loose `rtol` gives a cheap estimate (e.g. a load scale).
pub fn linear_buckling_to(
    d: &Discretisation,
    count: usize,
    rtol: f64,
) -> Result<Vec<LinearBucklingMode>, LinearBucklingError> {
    let n = d.ndof();
    let zero = vec![0.0; n];
    let k0 = tangent(d, &zero, 0.0)?;
    let f0 = Factor::new(&k0)?;
    match d.stability_index(&f0) {
        Some(0) => {}
        Some(neg) => return Err(LinearBucklingError::Indefinite(neg)),
        None => return Err(LinearBucklingError::Indefinite(0)),
    }
    // Linear pre-buckling state per unit p (the fixed load part is ignored: classical analysis
    // scales the whole pattern).
    let f_ref: Vec<f64> = d.load_derivative(&zero).iter().map(|v| -v).collect();
    let u1 = f0.solve(&f_ref)?;
    let h = 1e-6 / norm_inf(&u1).max(1.0);
    let up: Vec<f64> = u1.iter().map(|v| h * v).collect();
    let um: Vec<f64> = u1.iter().map(|v| -h * v).collect();
    let kp = tangent(d, &up, h)?;
    let km = tangent(d, &um, -h)?;
    // -KG = -(kp - km) / (2h), formed once (one band product per application).
    let neg_kg_band = kp
        .scaled_difference(&km, -1.0 / (2.0 * h))
        .ok_or(LinearBucklingError::Layout)?;
    // Products with a whole basis at once (`mul_vecs`: bit for bit one `mul_vec` each, the
    // band read once for all of them).
    let neg_kg_full = |xs: &[Vec<f64>]| -> Vec<Vec<f64>> { neg_kg_band.mul_vecs(xs) };
    // The pencil with the constraint held at its unloaded linearisation: `P (-KG) P`, `P`
    // zeroing the multipliers (module docs, "Constrained problems").
    let multipliers = d.constraint_dofs();
    let neg_kg_projected = |xs: &[Vec<f64>]| -> Vec<Vec<f64>> {
        let mut xs = xs.to_vec();
        for x in &mut xs {
            multipliers.iter().for_each(|&i| x[i] = 0.0);
        }
        let mut ys = neg_kg_band.mul_vecs(&xs);
        for y in &mut ys {
            multipliers.iter().for_each(|&i| y[i] = 0.0);
        }
        ys
    };
    // Subspace iteration converges to the largest |mu + c|. The wanted buckling loads are the
    // largest positive mu, but -KG is indefinite (the finite-strain laws stiffen in
    // compression), so large negative mu can dominate: a first pass with c = 0 finds the most
    // negative Ritz value mu_min and, if it competes, a second pass shifts by c = 1.5 |mu_min|.
    let m = (count + 4).min(n);
    let symmetric = |neg_kg: &Operator, shift: f64| -> Result<Ritz, LinearBucklingError> {
        let mut x: Vec<Vec<f64>> = (0..m).map(|j| start_vector(n, j)).collect();
        let mut mus = vec![0.0; m];
        let mut track = Convergence::new(count.min(m), rtol);
        // (A symmetric projection has real Ritz values only.)
        let real = vec![true; m];
        let k0_inner = |a: &[f64], b: &[f64]| dot(a, &k0.mul_vec(b));
        for sweep in 0..SYMMETRIC_SWEEPS {
            let mut y = shifted_images(&f0, &neg_kg, &x, shift)?;
            // K0-orthonormalise (twice); a vector that vanishes (a direction -KG does not see) is
            // replaced by a fresh one, so the Ritz basis keeps full rank.
            // ky[k] = K0 y[k] of the vectors already done: one K0 product per vector.
            let mut ky: Vec<Vec<f64>> = Vec::with_capacity(m);
            for j in 0..m {
                for _ in 0..2 {
                    for k in 0..j {
                        let c = dot(&y[j], &ky[k]);
                        let (a, b) = y.split_at_mut(j);
                        for (bi, ai) in b[0].iter_mut().zip(&a[k]) {
                            *bi -= c * ai;
                        }
                    }
                }
                let nrm = k0_inner(&y[j], &y[j]).max(0.0).sqrt();
                let scale = norm_inf(&y[j]);
                if nrm.is_nan() || nrm <= 1e-10 * scale.max(1e-300) || !nrm.is_finite() {
                    y[j] = refill_vector(n, j, sweep);
                    let nrm = k0_inner(&y[j], &y[j]).sqrt();
                    y[j].iter_mut().for_each(|v| *v /= nrm);
                } else {
                    y[j].iter_mut().for_each(|v| *v /= nrm);
                }
                ky.push(k0.mul_vec(&y[j]));
            }
            let ay: Vec<Vec<f64>> = neg_kg(&y);
            let a = DMatrix::from_fn(m, m, |i, j| 0.5 * (dot(&y[i], &ay[j]) + dot(&y[j], &ay[i])));
            let eig = a.symmetric_eigen();
            let mut order: Vec<usize> = (0..m).collect();
            order.sort_by(|&i, &j| {
                eig.eigenvalues[j]
                    .partial_cmp(&eig.eigenvalues[i])
                    .unwrap_or(std::cmp::Ordering::Equal)
            });
            let new_mus: Vec<f64> = order.iter().map(|&k| eig.eigenvalues[k]).collect();
            x = order
                .iter()
                .map(|&k| combine(&y, |r| eig.eigenvectors[(r, k)]))
                .collect();
            track.update(&new_mus, &mus, &real);
            mus = new_mus;
            if track.all() && sweep > 2 {
                return Ok((mus, x, count.min(m), sweep + 1));
            }
        }
        Ok((mus, x, track.prefix(), SYMMETRIC_SWEEPS))
    };
    // The sweeps of every pass are summed (what a NotConverged error reports).
    let two_passes = |run: &dyn Fn(f64) -> Result<Ritz, LinearBucklingError>| {
        let (mut mus, mut x, mut done, mut sweeps) = run(0.0)?;
        let mu_min = mus.iter().cloned().fold(f64::INFINITY, f64::min);
        let mu_pos = mus.iter().cloned().fold(0.0f64, f64::max);
        if mu_min < 0.0
            && (mus.iter().filter(|&&v| v > 0.0).count() < count || -mu_min > 0.5 * mu_pos)
        {
            let first = sweeps;
            (mus, x, done, sweeps) = run(1.5 * (-mu_min))?;
            sweeps += first;
        }
        Ok::<Ritz, LinearBucklingError>((mus, x, done, sweeps))
    };
    let constrained = d.constraint_count() > 0;
    let (mus, x, done, sweeps) = if constrained {
        let full = two_passes(&|c| run_unsymmetric(&f0, &neg_kg_full, n, m, count, rtol, c))?;
        if full.2 > 0 || multipliers.is_empty() {
            full
        } else {
            let projected = two_passes(&|c| symmetric(&neg_kg_projected, c))?;
            (projected.0, projected.1, projected.2, full.3 + projected.3)
        }
    } else {
        two_passes(&|c| symmetric(&neg_kg_full, c))?
    };
    if done == 0 {
        return Err(LinearBucklingError::NotConverged {
            sweeps,
            rtol,
            estimate: mus
                .iter()
                .find(|mu| mu.is_finite() && **mu > 0.0)
                .map(|mu| 1.0 / mu),
        });
    }
    let out: Vec<LinearBucklingMode> = mus
        .iter()
        .zip(&x)
        .take(done)
        .filter(|(mu, _)| **mu > 0.0)
        .map(|(mu, v)| {
            let nrm = dot(v, v).sqrt();
            LinearBucklingMode {
                p: 1.0 / mu,
                mode: v.iter().map(|a| a / nrm).collect(),
            }
        })
        .collect();
    if out.is_empty() {
        return Err(LinearBucklingError::NoBuckling);
    }
    Ok(out)
}

/// Subspace iteration for a problem with constraints (a saddle-point `K0`, e.g. the strip's
/// pressure multipliers): `K0` is indefinite, so the `K0` inner product of the symmetric
/// variant is not a norm (measured on the strip, Q4 8 x 8: every image had a non-positive
/// `K0` "norm", so the basis was refilled at random each sweep and 92 sweeps were needed).
/// Here the basis is orthonormal in the Euclidean inner product and the Ritz values are the
/// eigenvalues of the (unsymmetric) `m x m` projection `H = X^T (K0^-1 (-KG) + c I) X`; each
/// Ritz vector is the null vector of `H - lambda I` (smallest singular vector). The physical
/// eigenvalues are real; a complex pair among the wanted ones is not converged yet. Cost per
/// sweep: `m` banded solves and two band products each, plus `O(m^3)`.
/// Returns `(mu, vectors, converged, sweeps)`, `mu` in decreasing order (unshifted),
/// `converged` the number of leading values that met `rtol` (`count` unless the budget ran
/// out or the iteration stopped on complex values, [`COMPLEX_SWEEPS`]), `sweeps` those done.
fn run_unsymmetric(
    f0: &Factor,
    neg_kg: &Operator,
    n: usize,
    m: usize,
    count: usize,
    rtol: f64,
    shift: f64,
) -> Result<Ritz, LinearBucklingError> {
    let orthonormalise = |v: &mut Vec<Vec<f64>>, sweep: usize| {
        for j in 0..v.len() {
            for _ in 0..2 {
                for k in 0..j {
                    let c = dot(&v[j], &v[k]);
                    let (a, b) = v.split_at_mut(j);
                    for (bi, ai) in b[0].iter_mut().zip(&a[k]) {
                        *bi -= c * ai;
                    }
                }
            }
            let nrm = dot(&v[j], &v[j]).sqrt();
            if !(nrm.is_finite() && nrm > 1e-300) {
                v[j] = refill_vector(n, j, sweep);
                let nrm = dot(&v[j], &v[j]).sqrt();
                v[j].iter_mut().for_each(|a| *a /= nrm);
            } else {
                v[j].iter_mut().for_each(|a| *a /= nrm);
            }
        }
    };
    let mut x: Vec<Vec<f64>> = (0..m).map(|j| start_vector(n, j)).collect();
    orthonormalise(&mut x, 0);
    let mut mus = vec![0.0; m];
    // The last sweep's Ritz images `Y s_i`, one per Ritz value (not orthogonalised: the modes).
    let mut ritz: Vec<Vec<f64>> = Vec::new();
    let mut track = Convergence::new(count.min(m), rtol);
    let mut complex_sweeps = 0usize;
    let mut sweeps = 0;
    for sweep in 0..UNSYMMETRIC_SWEEPS {
        sweeps = sweep + 1;
        let y = shifted_images(f0, neg_kg, &x, shift)?;
        let h = DMatrix::from_fn(m, m, |i, j| dot(&x[i], &y[j]));
        let ev = h.complex_eigenvalues();
        let mut lams: Vec<(f64, f64)> = ev.iter().map(|z| (z.re, z.im)).collect();
        lams.sort_by(|a, b| b.0.partial_cmp(&a.0).unwrap_or(std::cmp::Ordering::Equal));
        let scale = lams.iter().fold(0.0f64, |a, l| a.max(l.0.abs()));
        // Ritz vectors (in the basis X) of the real eigenvalues; a complex one keeps its real
        // part's null vector of the real shifted matrix (approximate, refined next sweep).
        let mut next: Vec<Vec<f64>> = Vec::with_capacity(m);
        for &(lam, _) in &lams {
            let mut a = h.clone();
            for i in 0..m {
                a[(i, i)] -= lam;
            }
            let svd = a.svd(false, true);
            let s = match svd.v_t {
                Some(vt) => {
                    let k = (0..m)
                        .min_by(|&i, &j| {
                            svd.singular_values[i]
                                .partial_cmp(&svd.singular_values[j])
                                .unwrap_or(std::cmp::Ordering::Equal)
                        })
                        .unwrap_or(0);
                    vt.row(k).transpose()
                }
                None => nalgebra::DVector::from_element(m, 0.0),
            };
            // The image T (X s) = Y s: one power step further than the Ritz vector X s.
            next.push(combine(&y, |r| s[r]));
        }
        ritz = next.clone();
        orthonormalise(&mut next, sweep + 1);
        x = next;
        let new_mus: Vec<f64> = lams.iter().map(|l| l.0 - shift).collect();
        let real: Vec<bool> = lams
            .iter()
            .map(|l| l.1.abs() <= 1e-8 * scale.max(1e-300))
            .collect();
        track.update(&new_mus, &mus, &real);
        mus = new_mus;
        if track.all() && sweep > 2 {
            return Ok((mus, ritz, count.min(m), sweeps));
        }
        if sweep >= 5 && real.iter().take(count.min(m)).any(|r| !r) {
            complex_sweeps += 1;
            if complex_sweeps >= COMPLEX_SWEEPS {
                break;
            }
        }
    }
    Ok((mus, ritz, track.prefix(), sweeps))
}

/// The `j`-th deterministic start vector of the subspace (length `n`).
fn start_vector(n: usize, j: usize) -> Vec<f64> {
    (0..n)
        .map(|i| ((i as f64 + 1.0) * (j as f64 + 1.0) * 0.618_034).sin())
        .collect()
}

/// A fresh vector for basis slot `j` at `sweep`, replacing one that vanished.
fn refill_vector(n: usize, j: usize, sweep: usize) -> Vec<f64> {
    (0..n)
        .map(|i| ((i as f64 + 3.0) * (j + sweep + 2) as f64 * 0.414_213).sin())
        .collect()
}

/// `-KG` (or its projection) applied to a whole basis.
type Operator<'a> = dyn Fn(&[Vec<f64>]) -> Vec<Vec<f64>> + 'a;

/// The images `K0^-1 (-KG) x + c x` of the basis (shifted operator: same eigenvectors,
/// eigenvalues `mu + c`): one banded solve per vector, in pairs ([`Factor::solve2`]: one pass
/// over the factor for two, bit for bit two solves), and the band products of `-KG` for the
/// whole basis at once.
fn shifted_images(
    f0: &Factor,
    neg_kg: &Operator,
    x: &[Vec<f64>],
    shift: f64,
) -> Result<Vec<Vec<f64>>, LinearBucklingError> {
    let rhs = neg_kg(x);
    let mut y: Vec<Vec<f64>> = Vec::with_capacity(rhs.len());
    for pair in rhs.chunks(2) {
        match pair {
            [a, b] => {
                let (ya, yb) = f0.solve2(a, b)?;
                y.push(ya);
                y.push(yb);
            }
            [a] => y.push(f0.solve(a)?),
            _ => {}
        }
    }
    for (yi, v) in y.iter_mut().zip(x) {
        yi.iter_mut().zip(v).for_each(|(a, b)| *a += shift * b);
    }
    Ok(y)
}

/// `sum_r w(r) y_r`.
fn combine(y: &[Vec<f64>], w: impl Fn(usize) -> f64) -> Vec<f64> {
    let mut v = vec![0.0; y.first().map_or(0, Vec::len)];
    for (r, yr) in y.iter().enumerate() {
        let c = w(r);
        for (vi, yi) in v.iter_mut().zip(yr) {
            *vi += c * yi;
        }
    }
    v
}

/// Ritz values, their vectors, how many leading values converged, and the sweeps done.
type Ritz = (Vec<f64>, Vec<Vec<f64>>, usize, usize);

/// Sweep budget of the symmetric iteration (the beams): the most any test needed was 193
/// (rtol `1e-4`).
const SYMMETRIC_SWEEPS: usize = 500;

/// Sweep budget of the unsymmetric iteration (the strip): the most any test needed was 154
/// (rtol `1e-4`). Where the second value does not converge (Q2 between platens at
/// `L/H = 3`, 12 x 16 elements, two modes: it wanders between 0.28 and 0.64 over 500
/// sweeps while the first is at 2.2768406 from sweep 25 on; the spectrum there is crowded
/// by the elements' spurious modes) the budget bounds the cost: 500 sweeps took 5 s.
const UNSYMMETRIC_SWEEPS: usize = 250;

/// The unsymmetric iteration gives up once a wanted Ritz value has been complex in this many
/// sweeps (from sweep 5 on): the pencil's leading eigenvalues are then a complex cloud, not
/// real buckling loads (module docs, "Constrained problems"). Measured over the test suite
/// (2026-12-24, release, the random starts of [`start_vector`]): the iterations that
/// converged within 80 sweeps had at most 10 such sweeps; two more "converged" after 187 and
/// 233 sweeps with 39 and 31 (Ritz values wandering through the cloud until two sweeps
/// agreed by chance); the five that ran out of the 250 sweeps had 30-66, about one sweep in
/// five.
const COMPLEX_SWEEPS: usize = 12;

/// Per Ritz value: how many sweeps in a row it changed by at most `rtol` (relative) and was
/// real.
struct Convergence {
    steady: Vec<usize>,
    rtol: f64,
}

impl Convergence {
    fn new(count: usize, rtol: f64) -> Self {
        Self {
            steady: vec![0; count],
            rtol,
        }
    }

    fn update(&mut self, new: &[f64], old: &[f64], real: &[bool]) {
        for (i, s) in self.steady.iter_mut().enumerate() {
            let ok = real[i] && (new[i] - old[i]).abs() <= self.rtol * new[i].abs().max(1e-300);
            *s = if ok { *s + 1 } else { 0 };
        }
    }

    /// Every wanted value met the tolerance in the last sweep (the stopping test).
    fn all(&self) -> bool {
        self.steady.iter().all(|&s| s >= 1)
    }

    /// The leading values that met it in each of the last two sweeps (a value that wanders
    /// can meet it once by chance).
    fn prefix(&self) -> usize {
        self.steady.iter().take_while(|&&s| s >= 2).count()
    }
}
