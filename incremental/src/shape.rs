//! One-dimensional shape functions on the parent element `xi in [-1, 1]`.
//!
//! - [`lagrange`]: degree-`p` Lagrange polynomials on `p + 1` equally spaced nodes (C0);
//! - [`hermite`]: cubic Hermite polynomials (C1), dofs `(w, w')` at both ends, slopes per unit
//!   physical length.

/// Values and first derivatives (w.r.t. `xi`) of the `p + 1` Lagrange polynomials of degree `p`
/// on equally spaced nodes `xi_k = -1 + 2k/p`, at `xi`.
pub fn lagrange(p: usize, xi: f64) -> (Vec<f64>, Vec<f64>) {
    let nodes: Vec<f64> = (0..=p).map(|k| -1.0 + 2.0 * k as f64 / p as f64).collect();
    let mut n = vec![0.0; p + 1];
    let mut dn = vec![0.0; p + 1];
    for i in 0..=p {
        let mut val = 1.0;
        for (m, &xm) in nodes.iter().enumerate() {
            if m != i {
                val *= (xi - xm) / (nodes[i] - xm);
            }
        }
        n[i] = val;
        let mut der = 0.0;
        for (j, &xj) in nodes.iter().enumerate() {
            if j == i {
                continue;
            }
            let mut term = 1.0 / (nodes[i] - xj);
            for (m, &xm) in nodes.iter().enumerate() {
                if m != i && m != j {
                    term *= (xi - xm) / (nodes[i] - xm);
                }
            }
            der += term;
        }
        dn[i] = der;
    }
    (n, dn)
}

/// Cubic Hermite basis on an element of physical length `h`, at `xi`: returns `(N, dN/dX,
/// d2N/dX2)` for the dofs `[w_a, w'_a, w_b, w'_b]` (slopes `dw/dX`).
pub fn hermite(h: f64, xi: f64) -> ([f64; 4], [f64; 4], [f64; 4]) {
    let j = h / 2.0; // dX/dxi
    let n = [
        (1.0 - xi).powi(2) * (2.0 + xi) / 4.0,
        j * (1.0 - xi).powi(2) * (1.0 + xi) / 4.0,
        (1.0 + xi).powi(2) * (2.0 - xi) / 4.0,
        j * (1.0 + xi).powi(2) * (xi - 1.0) / 4.0,
    ];
    let dxi = [
        -3.0 * (1.0 - xi * xi) / 4.0,
        j * (1.0 - xi) * (-1.0 - 3.0 * xi) / 4.0,
        3.0 * (1.0 - xi * xi) / 4.0,
        j * (1.0 + xi) * (3.0 * xi - 1.0) / 4.0,
    ];
    let d2xi = [
        1.5 * xi,
        j * (6.0 * xi - 2.0) / 4.0,
        -1.5 * xi,
        j * (6.0 * xi + 2.0) / 4.0,
    ];
    let mut d1 = [0.0; 4];
    let mut d2 = [0.0; 4];
    for k in 0..4 {
        d1[k] = dxi[k] / j;
        d2[k] = d2xi[k] / (j * j);
    }
    (n, d1, d2)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lagrange_reproduces_polynomials_of_its_degree() {
        for p in 1..=4 {
            let nodes: Vec<f64> = (0..=p).map(|k| -1.0 + 2.0 * k as f64 / p as f64).collect();
            let f = |x: f64| {
                (0..=p)
                    .map(|k| (k as f64 + 1.0) * x.powi(k as i32))
                    .sum::<f64>()
            };
            let df = |x: f64| {
                (1..=p)
                    .map(|k| (k as f64 + 1.0) * k as f64 * x.powi(k as i32 - 1))
                    .sum::<f64>()
            };
            for xi in [-0.9, -0.3, 0.1, 0.77] {
                let (n, dn) = lagrange(p, xi);
                let v: f64 = n.iter().zip(&nodes).map(|(n, x)| n * f(*x)).sum();
                let d: f64 = dn.iter().zip(&nodes).map(|(n, x)| n * f(*x)).sum();
                assert!((v - f(xi)).abs() < 1e-12);
                assert!((d - df(xi)).abs() < 1e-11);
            }
        }
    }

    #[test]
    fn hermite_reproduces_cubics() {
        let h = 0.7;
        let (xa, xb) = (0.2, 0.2 + h);
        let f = |x: f64| 1.0 - 2.0 * x + 0.5 * x * x + 3.0 * x * x * x;
        let df = |x: f64| -2.0 + x + 9.0 * x * x;
        let d2f = |x: f64| 1.0 + 18.0 * x;
        let dofs = [f(xa), df(xa), f(xb), df(xb)];
        for xi in [-1.0, -0.4, 0.3, 1.0] {
            let x = xa + (xi + 1.0) * h / 2.0;
            let (n, d1, d2) = hermite(h, xi);
            let v: f64 = (0..4).map(|k| n[k] * dofs[k]).sum();
            let d: f64 = (0..4).map(|k| d1[k] * dofs[k]).sum();
            let dd: f64 = (0..4).map(|k| d2[k] * dofs[k]).sum();
            assert!((v - f(x)).abs() < 1e-13);
            assert!((d - df(x)).abs() < 1e-12);
            assert!((dd - d2f(x)).abs() < 1e-11);
        }
    }
}
