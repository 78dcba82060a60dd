//! The buckled pinned-column state shared by the assembly bench and the instruction count
//! (`examples/assembly_count.rs`).

use softbeam_incremental::BeamDiscretisation;
use std::f64::consts::PI;

/// Axial compression `a - 1` and buckle amplitude `A` of the benchmark state.
const EXT: f64 = -0.01;
const AMP: f64 = 0.02;

/// `(u, v, phi, u', v')` of the buckled state at `X`.
fn state(x: f64) -> [f64; 5] {
    let (u, du) = (EXT * x, EXT);
    let (v, dv) = (AMP * (PI * x).sin(), AMP * PI * (PI * x).cos());
    [u, v, dv.atan2(1.0 + du), du, dv]
}

/// The benchmark state in the dof layout of the pinned column (hinge + axial roller):
/// Lagrange nodes `(u, v, phi)`, left `(phi)`, right `(u, phi)`; Hermite nodes
/// `(u, u', v, v')`, left `(u', v')`, right `(u, u', v')`.
pub fn buckled(d: &BeamDiscretisation, hermite: bool) -> Vec<f64> {
    let nodes = d.nodes();
    let last = nodes.len() - 1;
    let mut u = Vec::with_capacity(d.ndof());
    for (i, &x) in nodes.iter().enumerate() {
        let [uu, vv, phi, du, dv] = state(x);
        let node: &[f64] = match (hermite, i) {
            (false, 0) => &[phi],
            (false, i) if i == last => &[uu, phi],
            (false, _) => &[uu, vv, phi],
            (true, 0) => &[du, dv],
            (true, i) if i == last => &[uu, du, dv],
            (true, _) => &[uu, du, vv, dv],
        };
        u.extend_from_slice(node);
    }
    assert_eq!(u.len(), d.ndof(), "dof layout of the pinned column");
    u
}
