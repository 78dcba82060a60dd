//! Shared independent references for the continuation tests: complete elliptic integrals by
//! the arithmetic-geometric mean, and a shooting solution of the cantilever elastica.
#![allow(dead_code)]

use std::f64::consts::PI;

/// `K(k)` and `E(k)` (modulus `k`, `0 <= k < 1`) by the AGM: `K = pi / (2 M(1, k'))`,
/// `E = K (1 - sum_n 2^(n-1) c_n^2)` with `c_0 = k`, `c_{n+1} = (a_n - b_n)/2` (Abramowitz &
/// Stegun 17.6). Quadratic convergence: exact to round-off after ~6 iterations.
pub fn elliptic_ke(k: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0f64, (1.0 - k * k).sqrt());
    let mut sum = 0.5 * k * k; // n = 0: 2^-1 c_0^2
    let mut pow = 0.5;
    for _ in 0..40 {
        let c = 0.5 * (a - b);
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        pow *= 2.0;
        sum += pow * c * c;
        a = an;
        b = bn;
        if c.abs() < 1e-17 * a {
            break;
        }
    }
    let kk = PI / (2.0 * a);
    (kk, kk * (1.0 - sum))
}

/// The cantilever elastica under a dead tip force normal to the undeformed axis, by shooting:
/// `theta'' = alpha lambda cos(theta)` on `s in [0, 1]` (`alpha = F L^2 / EI`, `theta <= 0`
/// for a downward force), `theta(0) = 0`, `theta'(1) = 0`, with `x' = lambda cos(theta)`,
/// `y' = lambda sin(theta)` and the stretch `lambda = 1 - (F / EA) sin(theta)` (`ea_ratio` =
/// `F / EA`, 0 for the inextensible elastica). Integrated from the tip with RK4 in `steps`
/// steps (error `O(h^4)`, ~1e-14 at 4000 steps) from `theta(1) = theta_1`, which is found by
/// bisection on `theta(0; theta_1) = 0` in `(-pi/2, 0)` to machine precision.
/// Returns `(tip_x - 1, tip_y, theta(1))`: tip displacements `/ L` and the tip rotation.
pub fn cantilever_elastica(alpha: f64, ea_ratio: f64, steps: usize) -> (f64, f64, f64) {
    let shoot = |th1: f64| -> (f64, f64, f64) {
        // state: theta, theta', X = int_s^1 x', Y = int_s^1 y'; integrate s from 1 to 0.
        let f = |y: [f64; 4]| -> [f64; 4] {
            let lam = 1.0 - ea_ratio * y[0].sin();
            // d/ds' with s' = 1 - s
            [
                -y[1],
                -alpha * lam * y[0].cos(),
                lam * y[0].cos(),
                lam * y[0].sin(),
            ]
        };
        let h = 1.0 / steps as f64;
        let mut y = [th1, 0.0, 0.0, 0.0];
        for _ in 0..steps {
            let k1 = f(y);
            let a = |k: &[f64; 4], c: f64| -> [f64; 4] {
                [
                    y[0] + c * k[0],
                    y[1] + c * k[1],
                    y[2] + c * k[2],
                    y[3] + c * k[3],
                ]
            };
            let k2 = f(a(&k1, 0.5 * h));
            let k3 = f(a(&k2, 0.5 * h));
            let k4 = f(a(&k3, h));
            for i in 0..4 {
                y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
        }
        (y[0], y[2], y[3])
    };
    let (mut lo, mut hi) = (-PI / 2.0 + 1e-12, 0.0f64);
    // theta(0) < 0 at lo, > 0 at hi (alpha > 0).
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if shoot(mid).0 > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let th1 = 0.5 * (lo + hi);
    let (_, x, y) = shoot(th1);
    (x - 1.0, y, th1)
}

/// Smallest `k` in `(0, 1)` with `2 E(k) / K(k) = 1`: where the pinned elastica's ends meet
/// (end shortening `2 - 2E/K = 1`), by bisection.
pub fn ends_meet_modulus() -> f64 {
    let (mut lo, mut hi) = (0.5f64, 0.999f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        let (k, e) = elliptic_ke(mid);
        if 2.0 * e / k > 1.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// One equilibrium of a displacement-controlled solve: the controlled value, the load, the
/// state.
#[derive(Debug, Clone)]
pub struct Controlled {
    /// Prescribed transverse displacement `v(X_c) / L`.
    pub w: f64,
    /// Load parameter found.
    pub p: f64,
    /// State.
    pub u: Vec<f64>,
}

/// Natural-parameter continuation in the transverse displacement `v(at)` (displacement
/// control): for each `w` of `targets`, in order, Newton on `R(u, p) = 0`, `v(u; at) = w`
/// from the previous solution (secant predictor), with the bordered system eliminated on the
/// banded factor of `K`. Independent of the pseudo-arclength code (other parametrisation,
/// other corrector, no step control); passes folds in `p` because `w` stays monotone there.
/// `v` is linear in `u` (`Discretisation::field`), so the constraint gradient `c` is exact.
/// Panics when Newton does not reach `||R||_inf <= 1e-10 force_scale(p)` in 30 iterations
/// (a reference that fails must not pass silently).
pub fn displacement_control(
    d: &softbeam_incremental::Discretisation,
    at: f64,
    targets: &[f64],
    u0: &[f64],
    p0: f64,
) -> Vec<Controlled> {
    use softbeam_incremental::linsolve::Factor;
    use softbeam_incremental::newton::norm_inf;
    use softbeam_incremental::Need;
    let n = d.ndof();
    let c: Vec<f64> = (0..n)
        .map(|i| {
            let mut e = vec![0.0; n];
            e[i] = 1.0;
            d.field(&e, at).1
        })
        .collect();
    let vdot = |u: &[f64]| -> f64 { u.iter().zip(&c).map(|(a, b)| a * b).sum() };
    let mut out: Vec<Controlled> = Vec::with_capacity(targets.len());
    let (mut u, mut p) = (u0.to_vec(), p0);
    for (j, &w) in targets.iter().enumerate() {
        // Secant predictor from the last two solutions.
        if j >= 2 {
            let (a, b) = (&out[j - 2], &out[j - 1]);
            let t = (w - b.w) / (b.w - a.w);
            u = b.u.iter().zip(&a.u).map(|(x, y)| x + t * (x - y)).collect();
            p = b.p + t * (b.p - a.p);
        }
        let mut converged = false;
        for _ in 0..30 {
            let ev = d
                .evaluate(
                    &u,
                    p,
                    Need {
                        residual: true,
                        tangent: true,
                    },
                )
                .expect("reference state inside the law's domain");
            let r = ev.residual;
            let g = vdot(&u) - w;
            if norm_inf(&r) <= 1e-10 * d.force_scale(p) && g.abs() <= 1e-13 {
                converged = true;
                break;
            }
            let f = Factor::new(&ev.tangent.expect("tangent requested")).expect("K factors");
            let neg: Vec<f64> = r.iter().map(|x| -x).collect();
            let a = f.solve(&neg).expect("solve");
            let b = f.solve(&d.load_derivative(&u)).expect("solve");
            // c.(a - dp b) = -g
            let dp = (vdot(&a) + g) / vdot(&b);
            u.iter_mut()
                .zip(a.iter().zip(&b))
                .for_each(|(x, (ai, bi))| *x += ai - dp * bi);
            p += dp;
        }
        assert!(
            converged,
            "displacement control did not converge at w = {w}"
        );
        out.push(Controlled { w, p, u: u.clone() });
    }
    out
}

/// Linear interpolation of `y(x)` on a table sorted by increasing `x`; `None` outside it.
pub fn interpolate(table: &[(f64, f64)], x: f64) -> Option<f64> {
    let i = table.partition_point(|e| e.0 < x);
    if i == 0 {
        return (table.first()?.0 == x).then(|| table[0].1);
    }
    if i == table.len() {
        return None;
    }
    let (a, b) = (table[i - 1], table[i]);
    Some(a.1 + (x - a.0) / (b.0 - a.0) * (b.1 - a.1))
}

/// Cubic (Lagrange, 4 points) interpolation of `y(x)` on a table sorted by increasing `x`;
/// `None` outside it.
pub fn interpolate_cubic(table: &[(f64, f64)], x: f64) -> Option<f64> {
    if table.len() < 4 || x < table[0].0 || x > table[table.len() - 1].0 {
        return None;
    }
    let i = table.partition_point(|e| e.0 < x).clamp(2, table.len() - 2);
    let pts = &table[i - 2..i + 2];
    let mut y = 0.0;
    for (j, pj) in pts.iter().enumerate() {
        let mut l = 1.0;
        for (m, pm) in pts.iter().enumerate() {
            if m != j {
                l *= (x - pm.0) / (pj.0 - pm.0);
            }
        }
        y += l * pj.1;
    }
    Some(y)
}
