//! Work and time of one discrete critical-load search, fast path against the scan (issue 13):
//! factorisations, assemblies, Newton iterations and wall time per search.
//!
//! `cargo run --release -p softbeam-bifurcation --example critical_work [elements] [L/H] [law] [bc] [count]`

use softbeam_bifurcation::critical::{critical_points, CriticalOptions};
use softbeam_incremental::{ColumnSupports, Discretisation, Resolution, Scene};
use softbeam_model::LawKind;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let elements: usize = args.get(1).map_or(Ok(200), |a| a.parse())?;
    let s: f64 = args.get(2).map_or(Ok(20.0), |a| a.parse())?;
    let law: LawKind = args.get(3).map_or(Ok(LawKind::Timoshenko), |a| a.parse())?;
    let bc: ColumnSupports = args
        .get(4)
        .map_or(Ok(ColumnSupports::Pinned), |a| a.parse())?;
    let count: usize = args.get(5).map_or(Ok(1), |a| a.parse())?;
    let d = Discretisation::new(&Scene::column(
        law,
        s,
        bc,
        Resolution { elements, order: 2 },
    ))?;
    if std::env::var("PARTS").is_ok() {
        parts(&d);
    }
    println!("method,p,factorisations,tangents,residuals,iterations,ms");
    let modes: &[bool] = if std::env::var_os("ONLY_FAST").is_some() {
        &[true]
    } else {
        &[true, false]
    };
    for &fast in modes {
        let opts = CriticalOptions {
            fast_path: fast,
            ..CriticalOptions::default()
        };
        let reps: usize = std::env::var("REPS")
            .ok()
            .and_then(|r| r.parse().ok())
            .unwrap_or(20);
        let t0 = Instant::now();
        let mut last = None;
        for _ in 0..reps {
            last = Some(critical_points(&d, count, &opts)?);
        }
        let ms = t0.elapsed().as_secs_f64() * 1e3 / reps as f64;
        let r = last.ok_or("no run")?;
        let st = &r.stats;
        let ps: Vec<String> = r.points.iter().map(|c| format!("{:.12e}", c.p)).collect();
        println!(
            "{:?},{},{},{},{},{},{ms:.3}",
            r.method,
            ps.join(" "),
            st.factorisations,
            st.tangents,
            st.residuals,
            st.iterations
        );
    }
    Ok(())
}

#[allow(dead_code)]
fn parts(d: &Discretisation) {
    use softbeam_incremental::linsolve::Factor;
    use softbeam_incremental::Need;
    let reps = 50;
    let time = |name: &str, f: &mut dyn FnMut()| {
        let t0 = Instant::now();
        for _ in 0..reps {
            f();
        }
        println!(
            "{name}: {:.3} ms",
            t0.elapsed().as_secs_f64() * 1e3 / reps as f64
        );
    };
    let lin = softbeam_bifurcation::linear_buckling::linear_buckling_to(d, 1, 1e-4).unwrap();
    let p = lin[0].p;
    let u = vec![0.0; d.ndof()];
    time("linear_buckling_to(1, 1e-4)", &mut || {
        let _ = softbeam_bifurcation::linear_buckling::linear_buckling_to(d, 1, 1e-4);
    });
    let need = Need {
        residual: true,
        tangent: true,
    };
    time("evaluate R+K", &mut || {
        let _ = d.evaluate(&u, p, need);
    });
    let k = d.evaluate(&u, p, need).unwrap().tangent.unwrap();
    time("Factor::new", &mut || {
        let _ = Factor::new(&k);
    });
    let f = Factor::new(&k).unwrap();
    time("solve", &mut || {
        let _ = f.solve(&lin[0].mode);
    });
    time("second_variation", &mut || {
        let _ = d.second_variation(&u, p, &lin[0].mode);
    });
    time("load_derivative", &mut || {
        let _ = d.load_derivative(&u);
    });
    time("strains", &mut || {
        let _ = d.strains(&u);
    });
}
