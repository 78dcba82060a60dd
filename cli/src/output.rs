//! Result records and their table / JSON / CSV renderings.

use crate::args::Model;
use serde::Serialize;
use softbeam_model::analytic::{closed_form, Critical, NoCritical};
use softbeam_model::slab::slab_critical;
use softbeam_model::Support;
use std::io::Write;

/// One critical-point result, as printed (`None` -> JSON null / empty CSV field; never NaN).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Record {
    /// Model name.
    pub model: String,
    /// Support name.
    pub bc: String,
    /// Mode number.
    pub mode: u32,
    /// Slenderness `L/H`.
    pub slenderness: f64,
    /// Critical stretch `a_cr`.
    pub critical_stretch: Option<f64>,
    /// Critical load `P_cr / (mu B H)`.
    pub critical_load: Option<f64>,
    /// Critical strain `1 - a_cr`.
    pub critical_strain: Option<f64>,
    /// `P_model / P_slab - 1` for beam laws where both exist.
    pub error_vs_slab: Option<f64>,
    /// `ok`, or why there is no critical point.
    pub outcome: String,
}

/// Evaluates one (model, support, slenderness, mode) point with the library.
pub fn evaluate(model: Model, bc: Support, slenderness: f64, mode: u32) -> Record {
    let result: Result<Critical, NoCritical> = match model {
        Model::Law(kind) => closed_form(kind, bc, slenderness, mode),
        Model::Slab => slab_critical(bc, slenderness, mode),
    };
    let error_vs_slab = match (model, &result) {
        (Model::Law(_), Ok(c)) => slab_critical(bc, slenderness, mode)
            .ok()
            .map(|s| c.load / s.load - 1.0),
        _ => None,
    };
    let finite = |x: f64| x.is_finite().then_some(x);
    let (stretch, load, strain, outcome) = match &result {
        Ok(c) => (
            finite(c.stretch),
            finite(c.load),
            finite(c.strain),
            "ok".to_string(),
        ),
        Err(e) => (None, None, None, e.to_string()),
    };
    Record {
        model: model.to_string(),
        bc: bc.to_string(),
        mode,
        slenderness,
        critical_stretch: stretch,
        critical_load: load,
        critical_strain: strain,
        error_vs_slab: error_vs_slab.and_then(finite),
        outcome,
    }
}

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
        r.outcome
    )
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
