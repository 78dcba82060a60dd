//! Structured mesh of the strip: node coordinates with optional geometric grading along `X`.

/// Element boundaries along `X / L` (`nx + 1` values in `[0, 1]`).
///
/// `grading = g >= 1` is the ratio of the longest to the shortest element length. With
/// `(left, right)` the faces the mesh is graded towards, the lengths grow geometrically away
/// from each such face: `h_i = h_0 r^i` with `r = g^(1 / (m - 1))` over the `m` elements of a
/// graded run (the whole length for one face, each half for two). `g = 1` or no graded face:
/// uniform.
pub fn boundaries(nx: usize, grading: f64, left: bool, right: bool) -> Vec<f64> {
    let lengths: Vec<f64> = match (left, right) {
        _ if grading == 1.0 || nx < 2 => vec![1.0; nx],
        (false, false) => vec![1.0; nx],
        (true, false) => geometric(nx, grading),
        (false, true) => {
            let mut v = geometric(nx, grading);
            v.reverse();
            v
        }
        (true, true) => {
            let m = nx.div_ceil(2);
            let half = geometric(m, grading);
            let mut v = half.clone();
            let rest: Vec<f64> = half.iter().rev().skip(nx % 2).cloned().collect();
            v.extend(rest);
            v
        }
    };
    let total: f64 = lengths.iter().sum();
    let mut x = Vec::with_capacity(nx + 1);
    let mut acc = 0.0;
    x.push(0.0);
    for (i, h) in lengths.iter().enumerate() {
        acc += h;
        x.push(if i + 1 == nx { 1.0 } else { acc / total });
    }
    x
}

fn geometric(m: usize, g: f64) -> Vec<f64> {
    if m < 2 {
        return vec![1.0; m];
    }
    let r = g.powf(1.0 / (m - 1) as f64);
    (0..m).map(|i| r.powi(i as i32)).collect()
}

/// Node coordinates of the degree-`k` Lagrange mesh from element boundaries: each boundary
/// and `k - 1` equally spaced interior nodes per element (`k = 2`: the midpoints).
pub fn lagrange_nodes(b: &[f64], k: usize) -> Vec<f64> {
    let mut x = Vec::with_capacity(k * b.len().saturating_sub(1) + 1);
    for w in b.windows(2) {
        x.push(w[0]);
        // ((k - i) X_a + i X_b) / k: at k = 2 the midpoint (X_a + X_b) / 2, to the bit.
        for i in 1..k {
            x.push(((k - i) as f64 * w[0] + i as f64 * w[1]) / k as f64);
        }
    }
    if let Some(last) = b.last() {
        x.push(*last);
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grading_ratio_and_symmetry() {
        let b = boundaries(8, 10.0, true, true);
        let h: Vec<f64> = b.windows(2).map(|w| w[1] - w[0]).collect();
        // symmetric, longest / shortest = grading (round-off)
        for i in 0..8 {
            assert!((h[i] - h[7 - i]).abs() < 1e-15);
        }
        let (mx, mn) = h
            .iter()
            .fold((0.0f64, 1.0f64), |(a, b), &v| (a.max(v), b.min(v)));
        assert!((mx / mn - 10.0).abs() < 1e-12);
        let b = boundaries(5, 4.0, true, false);
        let h: Vec<f64> = b.windows(2).map(|w| w[1] - w[0]).collect();
        assert!((h[4] / h[0] - 4.0).abs() < 1e-12);
        assert_eq!(b[5], 1.0);
        let b = boundaries(7, 3.0, true, true);
        let h: Vec<f64> = b.windows(2).map(|w| w[1] - w[0]).collect();
        assert!((h[0] - h[6]).abs() < 1e-15 && (h[3] / h[0] - 3.0).abs() < 1e-12);
    }
}
