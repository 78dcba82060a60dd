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
