//! Renderings of the closed-form critical records: the `critical` table and the CSV rows.

use softbeam_scene::critical::{Record, SweepRecord};
use std::io::Write;

fn opt(x: Option<f64>) -> String {
    x.map_or_else(|| "-".to_string(), |v| format!("{v:.10}"))
}

/// Human-readable rendering.
pub fn table(r: &Record) -> String {
    let err = r
        .error_vs_slab
        .map_or_else(|| "-".to_string(), |e| format!("{:+.4}%", 100.0 * e));
    format!(
        "model            {}\nbc               {}\nmode             {}\nslenderness L/H  {}\n\
         critical stretch {}\ncritical strain  {}\ncritical load    {}  (P / mu B H)\n\
         error vs slab    {}\noutcome          {}\n",
        r.model,
        r.bc,
        r.mode,
        r.slenderness,
        opt(r.critical_stretch),
        r.critical_strain
            .map_or_else(|| "-".to_string(), |v| format!("{v:.10e}")),
        opt(r.critical_load),
        err,
        r.outcome,
    ) + &format!(
        "method           {}{}\n",
        r.method,
        match (r.elements, r.thickness_elements) {
            (Some(n), Some(ny)) => format!(
                " ({n} x {ny} {}elements, along x across)",
                family_words(r.strip_element)
            ),
            (Some(n), None) => format!(" ({n} elements)"),
            _ => String::new(),
        }
    )
}

/// The words a table puts before "elements" for a strip element family: the quadrilaterals
/// are the default and go unnamed.
pub fn family_words(strip_element: Option<&str>) -> &'static str {
    if strip_element == Some("scott-vogelius") {
        "Scott-Vogelius "
    } else {
        ""
    }
}

/// Writes records as CSV (header + one row each) to `w`.
pub fn write_csv<W: Write>(w: W, records: &[Record]) -> Result<(), csv::Error> {
    let mut wr = csv::Writer::from_writer(w);
    for r in records {
        wr.serialize(r)?;
    }
    wr.flush()?;
    Ok(())
}

/// Writes records with the closed-form sweep's columns.
pub fn write_sweep_csv<W: Write>(w: W, records: &[Record]) -> Result<(), csv::Error> {
    let mut wr = csv::Writer::from_writer(w);
    for r in records {
        wr.serialize(SweepRecord::from(r))?;
    }
    wr.flush()?;
    Ok(())
}
