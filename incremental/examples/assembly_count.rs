//! Repeated beam evaluations for a deterministic instruction count of the assembly (issue 13):
//!
//! `valgrind --tool=callgrind --toggle-collect='*BeamDiscretisation*evaluate*' \
//!   target/release/examples/assembly_count <timoshenko|eb> <elements> <tangent|residual> <reps>`
//!
//! Instructions per element = collected `Ir / (reps * elements)`. Same state as the `assembly`
//! bench (pinned column `L/H = 20`, buckled).

use softbeam_incremental::{BeamDiscretisation, ColumnSupports, Need, Resolution, Scene};
use softbeam_model::LawKind;
use std::hint::black_box;

#[path = "../benches/support/column.rs"]
mod column;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let arg = |i: usize, default: &str| args.get(i).cloned().unwrap_or_else(|| default.into());
    let (law, hermite) = match arg(1, "timoshenko").as_str() {
        "eb" => (LawKind::EulerBernoulli, true),
        _ => (LawKind::Timoshenko, false),
    };
    let ne: usize = arg(2, "5000").parse()?;
    let tangent = arg(3, "tangent") == "tangent";
    let reps: usize = arg(4, "20").parse()?;
    let res = Resolution {
        elements: ne,
        order: 2,
    };
    let d = BeamDiscretisation::new(&Scene::column(law, 20.0, ColumnSupports::Pinned, res))?;
    let u = column::buckled(&d, hermite);
    let need = Need {
        residual: true,
        tangent,
    };
    let mut sum = 0.0;
    for _ in 0..reps {
        sum += black_box(d.evaluate(black_box(&u), 2.0, need)?).energy;
    }
    println!("{sum:.17e}");
    Ok(())
}
