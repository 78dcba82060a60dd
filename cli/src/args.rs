//! Command-line value parsers: every error names the valid range (clap prefixes the option).

use softbeam_model::Support;
pub use softbeam_scene::critical::{
    check_slenderness, Model, MAX_MODE, MODEL_NAMES, SLENDERNESS_RANGE,
};
use std::str::FromStr;

/// A comma-separated, non-empty list of models.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelList(pub Vec<Model>);

/// Parses `timoshenko,slab,...`.
pub fn parse_models(s: &str) -> Result<ModelList, String> {
    let v = s
        .split(',')
        .filter(|p| !p.trim().is_empty())
        .map(Model::from_str)
        .collect::<Result<Vec<_>, _>>()?;
    if v.is_empty() {
        return Err(format!(
            "expected one or more of {MODEL_NAMES}, comma-separated"
        ));
    }
    Ok(ModelList(v))
}

/// Parses one model name.
pub fn parse_model(s: &str) -> Result<Model, String> {
    s.parse()
}

/// Parses a support name.
pub fn parse_support(s: &str) -> Result<Support, String> {
    s.parse::<Support>().map_err(|e| e.to_string())
}

/// Parses a slenderness `L/H` (see [`SLENDERNESS_RANGE`]).
pub fn parse_slenderness(s: &str) -> Result<f64, String> {
    let v: f64 = s.trim().parse().map_err(|_| {
        format!("`{s}` is not a number; slenderness L/H must be in [1e-100, 1e100]")
    })?;
    check_slenderness(v)
}

/// Parses a mode number: an integer in `1..=MAX_MODE`.
pub fn parse_mode(s: &str) -> Result<u32, String> {
    match s.trim().parse::<u32>() {
        Ok(n) if (1..=MAX_MODE).contains(&n) => Ok(n),
        _ => Err(format!("`{s}`: mode must be an integer in 1..={MAX_MODE}")),
    }
}

/// Parses `--elements`: an integer in `1..=100000`.
pub fn parse_elements(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=softbeam_incremental::scene::MAX_ELEMENTS).contains(&n) => Ok(n),
        _ => Err(format!("`{s}`: elements must be an integer in 1..=100000")),
    }
}

/// Parses `--thickness-elements`: an integer in `1..=512`.
pub fn parse_thickness_elements(s: &str) -> Result<usize, String> {
    match s.parse::<usize>() {
        Ok(n) if (1..=softbeam_incremental::strip_problem::MAX_THICKNESS_ELEMENTS).contains(&n) => {
            Ok(n)
        }
        _ => Err(format!(
            "`{s}`: thickness elements must be an integer in 1..={}",
            softbeam_incremental::strip_problem::MAX_THICKNESS_ELEMENTS
        )),
    }
}

/// Parses `--order`: an integer in `1..=4`.
pub fn parse_order(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=4).contains(&n) => Ok(n),
        _ => Err(format!("`{s}`: order must be 1, 2, 3 or 4")),
    }
}

/// Parses `--shard K/N`: `1 <= K <= N`.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("`{s}`: expected K/N with integers 1 <= K <= N (e.g. 2/8)");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let k: usize = k.trim().parse().map_err(|_| bad())?;
    let n: usize = n.trim().parse().map_err(|_| bad())?;
    if k >= 1 && k <= n {
        Ok((k, n))
    } else {
        Err(bad())
    }
}

/// Parses a relative tolerance: finite and > 0.
pub fn parse_tolerance(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        _ => Err(format!(
            "`{s}`: the tolerance must be a finite number > 0 (relative, e.g. 1e-3)"
        )),
    }
}

/// Parses the sampling interval of a sweep with a tolerance: an integer in
/// `1..=MAX_SAMPLE_EVERY`.
pub fn parse_sample_every(s: &str) -> Result<usize, String> {
    let max = softbeam_scene::sweep::MAX_SAMPLE_EVERY;
    match s.trim().parse::<usize>() {
        Ok(k) if (1..=max).contains(&k) => Ok(k),
        _ => Err(format!(
            "`{s}`: the sampling interval must be an integer in 1..={max} (1: every point is chosen itself)"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use softbeam_model::LawKind;

    #[test]
    fn parsers() {
        assert_eq!(parse_model("slab"), Ok(Model::Slab));
        assert_eq!(
            parse_model("linear-unshearable"),
            Ok(Model::Law(LawKind::LinearUnshearable))
        );
        assert!(parse_model("neo").unwrap_err().contains("timoshenko-exact"));
        assert_eq!(parse_models("eb, slab").unwrap().0.len(), 2);
        assert!(parse_models(",").is_err());
        assert!(parse_slenderness("0").is_err());
        assert!(parse_slenderness("inf").is_err());
        assert!(parse_slenderness("nan").is_err());
        assert_eq!(parse_slenderness("5"), Ok(5.0));
        assert!(parse_mode("0").is_err());
        assert!(parse_mode("1.5").is_err());
        assert_eq!(parse_mode("3"), Ok(3));
        assert_eq!(parse_mode("1000"), Ok(1000));
        assert!(parse_mode("1001").unwrap_err().contains("1..=1000"));
        for bad in ["1e300", "1e101", "1e-101", "1e-300", "5e-324"] {
            assert!(
                parse_slenderness(bad)
                    .unwrap_err()
                    .contains("[1e-100, 1e100]"),
                "{bad}"
            );
        }
        assert_eq!(parse_slenderness("1e100"), Ok(1e100));
        assert_eq!(parse_slenderness("1e-100"), Ok(1e-100));
        assert_eq!(parse_shard("2/8"), Ok((2, 8)));
        for bad in ["0/2", "3/2", "1", "a/b"] {
            assert!(parse_shard(bad).is_err(), "{bad}");
        }
        assert!(parse_elements("0").is_err());
        assert!(parse_elements("1000001").is_err());
        assert_eq!(parse_order("3"), Ok(3));
        assert_eq!(parse_thickness_elements("8"), Ok(8));
        assert!(parse_thickness_elements("0").is_err());
        assert!(parse_thickness_elements("513").is_err());
        assert!(parse_thickness_elements("2.5").is_err());
        assert_eq!(parse_sample_every("4"), Ok(4));
        for bad in ["0", "-1", "x", "1000001"] {
            assert!(parse_sample_every(bad).is_err(), "{bad}");
        }
        assert!(parse_order("5").is_err());
    }
}
