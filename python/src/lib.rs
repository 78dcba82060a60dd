//! Python bindings of softbeam (`softbeam._softbeam`, wrapped by the pure-Python package
//! `softbeam`): critical loads, scene runs and sweeps, with results as Python dicts whose trace
//! columns are NumPy `float64` arrays.
//!
//! Every computation runs with the GIL released; the calling thread re-attaches every
//! [`SIGNAL_CHECK`] to ask Python for pending signals, so Ctrl-C stops a long run cleanly (a
//! `KeyboardInterrupt` is raised, the points computed so far are attached to it as `.points`).
//!
//! Errors: bad input raises `softbeam.SceneError` (a `ValueError`, its message names the key or
//! argument); a solver failure raises `softbeam.SolverError` (a `RuntimeError`) whose
//! attribute `partial` holds the records computed before the failure.

use numpy::IntoPyArray;
use pyo3::create_exception;
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};
use serde_json::Value;
use softbeam_incremental::Resolution;
use softbeam_model::Support;
use softbeam_scene::critical::{self as output, DiscreteError, Model};
use softbeam_scene::range::Vary;
use softbeam_scene::run::{RunError, RunResult, TraceRecord};
use softbeam_scene::scene_file::{AnalysisPlan, SceneFile};
use softbeam_scene::sweep as sweeps;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Mutex;
use std::time::{Duration, Instant};

create_exception!(
    _softbeam,
    SceneError,
    PyValueError,
    "Bad input: the message names the scene key or argument and its valid range."
);
create_exception!(
    _softbeam,
    SolverError,
    PyRuntimeError,
    "A solver failure; `partial` holds what was computed before it."
);

/// How often a long computation asks Python for pending signals (Ctrl-C).
const SIGNAL_CHECK: Duration = Duration::from_millis(50);

fn scene_error(msg: impl Into<String>) -> PyErr {
    SceneError::new_err(msg.into())
}

/// A JSON value as a Python object (`null` -> `None`, numbers -> `float`/`int`).
fn json_to_py(py: Python<'_>, v: &Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Null => py.None(),
        Value::Bool(b) => PyBool::new(py, *b).to_owned().into_any().unbind(),
        Value::Number(n) => match (n.as_i64(), n.as_f64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any().unbind(),
            (None, Some(f)) => PyFloat::new(py, f).into_any().unbind(),
            (None, None) => py.None(),
        },
        Value::String(s) => PyString::new(py, s).into_any().unbind(),
        Value::Array(a) => {
            let items = a
                .iter()
                .map(|x| json_to_py(py, x))
                .collect::<PyResult<Vec<_>>>()?;
            PyList::new(py, items)?.into_any().unbind()
        }
        Value::Object(m) => {
            let d = PyDict::new(py);
            for (k, x) in m {
                d.set_item(k, json_to_py(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}

/// A Python scalar, list or dict as a TOML value; `key` names it in errors.
fn py_to_toml(obj: &Bound<'_, PyAny>, key: &str) -> PyResult<toml::Value> {
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        let i: i64 = obj
            .extract()
            .map_err(|_| scene_error(format!("{key}: integer out of the 64-bit range")))?;
        return Ok(toml::Value::Integer(i));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if !obj.is_instance_of::<PyString>() {
        // NumPy scalars and other numbers: integers through __index__, reals through __float__.
        if let Ok(i) = obj.extract::<i64>() {
            return Ok(toml::Value::Integer(i));
        }
        if let Ok(f) = obj.extract::<f64>() {
            return Ok(toml::Value::Float(f));
        }
    }
    if let Ok(s) = obj.cast::<PyString>() {
        return Ok(toml::Value::String(s.extract::<String>()?));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        return Ok(toml::Value::Table(dict_to_table(d, key)?));
    }
    if let Ok(l) = obj.cast::<PyList>() {
        return l
            .iter()
            .enumerate()
            .map(|(i, x)| py_to_toml(&x, &format!("{key}.{i}")))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    if let Ok(t) = obj.cast::<PyTuple>() {
        return t
            .iter()
            .enumerate()
            .map(|(i, x)| py_to_toml(&x, &format!("{key}.{i}")))
            .collect::<PyResult<Vec<_>>>()
            .map(toml::Value::Array);
    }
    let ty = obj.get_type().name()?.to_string();
    Err(scene_error(format!(
        "{key}: a value of type {ty} is not a scene value (expected bool, int, float, str, list or dict)"
    )))
}

fn dict_to_table(d: &Bound<'_, PyDict>, prefix: &str) -> PyResult<toml::Table> {
    let mut t = toml::Table::new();
    for (k, v) in d.iter() {
        let k: String = k
            .extract()
            .map_err(|_| scene_error(format!("{prefix}: scene keys must be strings")))?;
        let name = if prefix.is_empty() {
            k.clone()
        } else {
            format!("{prefix}.{k}")
        };
        t.insert(k, py_to_toml(&v, &name)?);
    }
    Ok(t)
}

/// Runs `work` with the GIL released while the calling thread polls Python for signals; sets
/// `stop` when a signal handler raised, and returns that exception after `work` has ended.
fn run_interruptible<T: Send>(
    py: Python<'_>,
    stop: &AtomicBool,
    work: impl FnOnce() -> T + Send,
) -> (T, Option<PyErr>) {
    let pending: Mutex<Option<PyErr>> = Mutex::new(None);
    let out = py.detach(|| {
        std::thread::scope(|s| {
            let h = s.spawn(work);
            let mut last = Instant::now();
            while !h.is_finished() {
                std::thread::sleep(Duration::from_millis(1));
                if stop.load(Ordering::Relaxed) || last.elapsed() < SIGNAL_CHECK {
                    continue;
                }
                last = Instant::now();
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    stop.store(true, Ordering::Relaxed);
                    *pending.lock().unwrap_or_else(|e| e.into_inner()) = Some(e);
                }
            }
            h.join()
        })
    });
    let interrupt = pending.into_inner().unwrap_or_else(|e| e.into_inner());
    match out {
        Ok(v) => (v, interrupt),
        // A panic in the library is a bug; report it instead of aborting the interpreter.
        Err(_) => std::panic::resume_unwind(Box::new("softbeam: internal error (panic)")),
    }
}

/// Trace records as columns (the fields of `softbeam trace`, in order): integer columns as
/// int64 arrays, numeric columns as float64 arrays, the others (optional, text) as lists.
fn records_to_columns<'py>(py: Python<'py>, recs: &[TraceRecord]) -> PyResult<Bound<'py, PyDict>> {
    let rows: Vec<Value> = recs
        .iter()
        .map(serde_json::to_value)
        .collect::<Result<_, _>>()
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    // The field names, in the record's order (serde_json keeps it: `preserve_order`).
    let names: Vec<String> = match rows.first() {
        Some(Value::Object(m)) => m.keys().cloned().collect(),
        _ => Vec::new(),
    };
    let cells: Vec<Vec<Value>> = rows
        .iter()
        .map(|r| {
            names
                .iter()
                .map(|n| r.get(n).cloned().unwrap_or(Value::Null))
                .collect()
        })
        .collect();
    columns_to_py(py, &names, &cells)
}

/// A run result as a dict: the JSON fields of `softbeam run --format json`, with a path's
/// `records` replaced by columns (`records` -> dict of arrays).
fn result_to_py(py: Python<'_>, r: &RunResult) -> PyResult<Py<PyAny>> {
    let v = serde_json::to_value(r).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let obj = json_to_py(py, &v)?;
    if let RunResult::Path(p) = r {
        let d = obj.bind(py).cast::<PyDict>()?;
        d.set_item("records", records_to_columns(py, &p.records)?)?;
    }
    Ok(obj)
}

fn scene_from(obj: &Bound<'_, PyAny>) -> PyResult<SceneFile> {
    if let Ok(s) = obj.cast::<PyString>() {
        return SceneFile::from_toml(&s.extract::<String>()?)
            .map_err(|e| scene_error(e.to_string()));
    }
    if let Ok(d) = obj.cast::<PyDict>() {
        let t = dict_to_table(d, "")?;
        return SceneFile::from_table(&t).map_err(|e| scene_error(e.to_string()));
    }
    Err(scene_error(
        "scene: expected a TOML string, a path or a dict of scene keys",
    ))
}

/// `critical(model, bc, slenderness, mode, method, elements, order, thickness_elements,
/// strip_element)`: the fields of `softbeam critical --format json` (`thickness_elements` and
/// `strip_element` = `"quadrilateral"` or `"scott-vogelius"`: plane-strain only, like
/// `--thickness-elements` and `--strip-element`).
#[pyfunction]
#[pyo3(signature = (model, bc, slenderness, mode=1, method="analytic", elements=None, order=None, thickness_elements=None, strip_element=None))]
#[allow(clippy::too_many_arguments)] // the Python signature: keyword arguments with defaults
fn critical(
    py: Python<'_>,
    model: &str,
    bc: &str,
    slenderness: f64,
    mode: u32,
    method: &str,
    elements: Option<usize>,
    order: Option<usize>,
    thickness_elements: Option<usize>,
    strip_element: Option<&str>,
) -> PyResult<Py<PyAny>> {
    let model: Model = model
        .parse()
        .map_err(|e: String| scene_error(format!("model: {e}")))?;
    use softbeam_incremental::strip::StripElement;
    let strip_element = match strip_element.map(|e| e.trim().to_ascii_lowercase()) {
        None => None,
        Some(e) if model != Model::PlaneStrain => {
            return Err(scene_error(format!(
                "strip_element: {e:?} applies only to model=\"plane-strain\""
            )))
        }
        Some(e) => match e.as_str() {
            "quadrilateral" => Some(StripElement::Quadrilateral),
            "scott-vogelius" => {
                if order.is_some_and(|k| k != 2) {
                    return Err(scene_error(
                        "order: the Scott-Vogelius element is of order 2 only (P2 / P1-disc)",
                    ));
                }
                Some(StripElement::ScottVogelius)
            }
            _ => {
                return Err(scene_error(format!(
                    "strip_element: {e:?} is not one of \"quadrilateral\", \"scott-vogelius\""
                )))
            }
        },
    };
    if let Some(ny) = thickness_elements {
        if model != Model::PlaneStrain {
            return Err(scene_error(
                "thickness_elements: applies only to model=\"plane-strain\"",
            ));
        }
        let most = softbeam_incremental::strip_problem::MAX_THICKNESS_ELEMENTS;
        if !(1..=most).contains(&ny) {
            return Err(scene_error(format!(
                "thickness_elements: {ny} is outside 1..={most}"
            )));
        }
    }
    let bc: Support = bc
        .parse()
        .map_err(|e: <Support as std::str::FromStr>::Err| scene_error(format!("bc: {e}")))?;
    let s = output::check_slenderness(slenderness)
        .map_err(|e| scene_error(format!("slenderness: {e}")))?;
    if !(1..=output::MAX_MODE).contains(&mode) {
        return Err(scene_error(format!(
            "mode: {mode} is not a mode number (expected 1 ..= {})",
            output::MAX_MODE
        )));
    }
    let record = match method.trim().to_ascii_lowercase().as_str() {
        "analytic" => {
            if elements.is_some() || order.is_some() {
                return Err(scene_error(
                    "elements, order: apply only to method=\"discrete\"",
                ));
            }
            output::evaluate(model, bc, s, mode)
        }
        "discrete" => {
            let d = Resolution::default();
            // The CLI's default meshes: the strip's along-axis count follows L/H.
            let along = if model == Model::PlaneStrain {
                softbeam_scene::scene_file::plane_strain_elements(s)
            } else {
                d.elements
            };
            let res = Resolution {
                elements: elements.unwrap_or(along),
                order: order.unwrap_or(d.order),
            };
            let stop = AtomicBool::new(false);
            let (r, interrupted) = run_interruptible(py, &stop, || match model {
                Model::PlaneStrain => output::evaluate_plane_strain_as_asked(
                    bc,
                    s,
                    mode,
                    res,
                    thickness_elements,
                    strip_element,
                ),
                _ => output::evaluate_discrete(model, bc, s, mode, res),
            });
            if let Some(e) = interrupted {
                return Err(e);
            }
            match r {
                Ok(r) => r,
                Err(DiscreteError::Input(m)) => return Err(scene_error(m)),
                Err(DiscreteError::Solver(m)) => return Err(SolverError::new_err(m)),
            }
        }
        other => {
            return Err(scene_error(format!(
                "method: `{other}` is not a method (expected \"analytic\" or \"discrete\")"
            )))
        }
    };
    let v = serde_json::to_value(&record).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    json_to_py(py, &v)
}

/// `run(scene)`: runs a scene given as a TOML string or a dict of scene keys.
#[pyfunction]
fn run(py: Python<'_>, scene: &Bound<'_, PyAny>) -> PyResult<Py<PyAny>> {
    let sf = scene_from(scene)?;
    if sf.analysis.tolerance.is_some() {
        return run_tolerance(py, &sf);
    }
    let plan = sf.plan().map_err(|e| scene_error(e.to_string()))?;
    let stop = AtomicBool::new(false);
    let seen: Mutex<Vec<TraceRecord>> = Mutex::new(Vec::new());
    let (result, interrupted) = run_interruptible(py, &stop, || {
        if !matches!(plan.analysis, AnalysisPlan::Critical { .. }) {
            plan.path_with(|r| {
                seen.lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .push(r.clone());
                if stop.load(Ordering::Relaxed) {
                    ControlFlow::Break(())
                } else {
                    ControlFlow::Continue(())
                }
            })
            .map(RunResult::Path)
        } else {
            plan.run()
        }
    });
    let partial = seen.into_inner().unwrap_or_else(|e| e.into_inner());
    if let Some(e) = interrupted {
        let cols = records_to_columns(py, &partial)?;
        if e.is_instance_of::<PyKeyboardInterrupt>(py) {
            e.value(py).setattr("partial", cols)?;
        }
        return Err(e);
    }
    match result {
        Ok(r) => result_to_py(py, &r),
        Err(RunError::Input(e)) => Err(scene_error(e.to_string())),
        Err(RunError::Cancelled(_)) => Err(SolverError::new_err("cancelled")),
        Err(RunError::Runtime(msg)) => {
            let err = SolverError::new_err(msg);
            err.value(py)
                .setattr("partial", records_to_columns(py, &partial)?)?;
            Err(err)
        }
    }
}

/// `run(scene)` with `analysis.tolerance`: the chooser's result (as `softbeam run
/// --tolerance`), with the choice (law, resolution, the two error estimates, reference,
/// outcome) under `"choice"`; an unmet tolerance raises `SolverError` with the reason. The
/// chooser is not interrupted (Ctrl-C takes effect when it returns).
fn run_tolerance(py: Python<'_>, sf: &SceneFile) -> PyResult<Py<PyAny>> {
    let stop = AtomicBool::new(false);
    let (result, interrupted) = run_interruptible(py, &stop, || sf.run_with_choice());
    if let Some(e) = interrupted {
        return Err(e);
    }
    match result {
        Ok((_, Some(c))) if !c.met => Err(SolverError::new_err(format!(
            "tolerance {:e} NOT met: {}",
            c.tolerance, c.outcome
        ))),
        Ok((r, choice)) => {
            let obj = result_to_py(py, &r)?;
            if let Some(c) = choice {
                let v =
                    serde_json::to_value(&c).map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
                obj.bind(py).set_item("choice", json_to_py(py, &v)?)?;
            }
            Ok(obj)
        }
        Err(RunError::Input(e)) => Err(scene_error(e.to_string())),
        Err(RunError::Cancelled(_)) => Err(SolverError::new_err("cancelled")),
        Err(RunError::Runtime(msg)) => Err(SolverError::new_err(msg)),
    }
}

/// `sweep(scene, vary)`: runs the scene at every point of the product of `vary`
/// (`[(key, [values...]), ...]`, first key slowest), in parallel; returns the columns of
/// `softbeam sweep` as a dict (numbers as float64 arrays, text as lists).
#[pyfunction]
fn sweep(
    py: Python<'_>,
    scene: &Bound<'_, PyAny>,
    vary: Vec<(String, Bound<'_, PyAny>)>,
) -> PyResult<Py<PyAny>> {
    let base = if let Ok(s) = scene.cast::<PyString>() {
        let text = &s.extract::<String>()?;
        // Validate the base scene itself first, so its errors name the key.
        SceneFile::from_toml(text).map_err(|e| scene_error(e.to_string()))?;
        text.parse::<toml::Table>()
            .map_err(|e| scene_error(format!("scene: {e}")))?
    } else if let Ok(d) = scene.cast::<PyDict>() {
        let t = dict_to_table(d, "")?;
        SceneFile::from_table(&t).map_err(|e| scene_error(e.to_string()))?;
        t
    } else {
        return Err(scene_error(
            "scene: expected a TOML string, a path or a dict",
        ));
    };
    if vary.is_empty() {
        return Err(scene_error("vary: give at least one key and its values"));
    }
    let mut vs = Vec::with_capacity(vary.len());
    for (key, values) in &vary {
        let values = match py_to_toml(values, key)? {
            toml::Value::Array(a) if !a.is_empty() => a,
            _ => {
                return Err(scene_error(format!(
                    "vary: `{key}` needs a non-empty list of values"
                )))
            }
        };
        if values.len() > softbeam_scene::range::MAX_VALUES {
            return Err(scene_error(format!(
                "vary: `{key}` has more than {} values",
                softbeam_scene::range::MAX_VALUES
            )));
        }
        vs.push(Vary {
            key: key.clone(),
            values,
        });
    }
    let pts = sweeps::points(&vs, (1, 1)).map_err(scene_error)?;
    // Every varied key must be a scene key: check at the first point, naming it.
    if let Some(p) = pts.first() {
        sweeps::scene_at(&base, &vs, p).map_err(|e| scene_error(e.to_string()))?;
    }
    let kinds = sweeps::kinds(&base, &vs, &pts);
    // With `analysis.tolerance`: the CLI's `sweep --tolerance` (sampled choice, the choice
    // columns `law, elements, ..., tolerance_met` in every row).
    let tolerance = sweeps::scene_tolerance(&base).map(sweeps::Tolerance::new);
    if let Some(t) = &tolerance {
        // A chosen key (beam.law, resolution.*, analysis.tolerance) cannot also be varied.
        sweeps::check_tolerance(&vs, t).map_err(scene_error)?;
    }
    let names = match &tolerance {
        Some(_) => sweeps::tolerance_columns(&vs, kinds),
        None => sweeps::columns(&vs, kinds),
    };
    let stop = AtomicBool::new(false);
    let rows: Mutex<Vec<Vec<Value>>> = Mutex::new(Vec::with_capacity(pts.len()));
    let (res, interrupted) = run_interruptible(py, &stop, || {
        let sink = |_: &sweeps::Point, r: Vec<Value>| {
            rows.lock().unwrap_or_else(|e| e.into_inner()).push(r);
            Ok(())
        };
        match &tolerance {
            Some(t) => sweeps::run_points_tolerance(&base, &vs, &pts, kinds, t, &stop, sink)
                .map(|(complete, _)| complete),
            None => sweeps::run_points(&base, &vs, &pts, kinds, &stop, sink),
        }
    });
    let rows = rows.into_inner().unwrap_or_else(|e| e.into_inner());
    let cols = columns_to_py(py, &names, &rows)?;
    if let Some(e) = interrupted {
        if e.is_instance_of::<PyKeyboardInterrupt>(py) {
            e.value(py).setattr("partial", cols)?;
        }
        return Err(e);
    }
    res.map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    Ok(cols.into_any().unbind())
}

/// Rows of JSON cells as named columns: all-number (or null) columns become float64 arrays
/// (null -> NaN is NOT used: such a column stays a list with `None`), others lists.
fn columns_to_py<'py>(
    py: Python<'py>,
    names: &[String],
    rows: &[Vec<Value>],
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (j, name) in names.iter().enumerate() {
        let cells: Vec<&Value> = rows
            .iter()
            .map(|r| r.get(j).unwrap_or(&Value::Null))
            .collect();
        let ints: Option<Vec<i64>> = cells.iter().map(|c| c.as_i64()).collect();
        if let (Some(v), false) = (ints, cells.is_empty()) {
            d.set_item(name, v.into_pyarray(py))?;
            continue;
        }
        let numeric: Option<Vec<f64>> = cells.iter().map(|c| c.as_f64()).collect();
        match numeric {
            Some(v) if !cells.iter().any(|c| c.is_boolean()) => {
                d.set_item(name, v.into_pyarray(py))?;
            }
            _ => {
                let items = cells
                    .iter()
                    .map(|c| json_to_py(py, c))
                    .collect::<PyResult<Vec<_>>>()?;
                d.set_item(name, PyList::new(py, items)?)?;
            }
        }
    }
    Ok(d)
}

/// Benchmark helper (not public API): seconds per native `critical(model, bc, s)` evaluation
/// (closed form plus the slab's error estimate), timed over `n` calls inside Rust, so that the
/// Python call overhead is the difference to a call timed from Python.
#[pyfunction]
fn _native_critical_seconds(model: &str, bc: &str, slenderness: f64, n: usize) -> PyResult<f64> {
    let model: Model = model
        .parse()
        .map_err(|e: String| scene_error(format!("model: {e}")))?;
    let bc: Support = bc
        .parse()
        .map_err(|e: <Support as std::str::FromStr>::Err| scene_error(format!("bc: {e}")))?;
    let n = n.clamp(1, 10_000_000);
    let t0 = Instant::now();
    for _ in 0..n {
        std::hint::black_box(output::evaluate(
            model,
            bc,
            std::hint::black_box(slenderness),
            1,
        ));
    }
    Ok(t0.elapsed().as_secs_f64() / n as f64)
}

/// The compiled part of the `softbeam` package.
#[pymodule]
fn _softbeam(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(critical, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(sweep, m)?)?;
    m.add_function(wrap_pyfunction!(_native_critical_seconds, m)?)?;
    m.add("SceneError", m.py().get_type::<SceneError>())?;
    m.add("SolverError", m.py().get_type::<SolverError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
