//! The Python package `fullcircle` (docs/python.md): the core's functions for numpy, with
//! the command line's JSON shapes (`fullcircle_core::json`, the same builders `--json`
//! uses) and its one-line error messages in `fullcircle.Error`. Long calls run with the GIL
//! released on a worker thread while the calling thread watches for Ctrl+C (which cancels
//! the work where the core can stop, and raises `KeyboardInterrupt`).

use fullcircle_core::analysis::allocation::{self, Problem, ga, optimum};
use fullcircle_core::analysis::correlation::Correlation;
use fullcircle_core::analysis::distributions::Distribution;
use fullcircle_core::analysis::montecarlo::{self as mc, MonteCarloSettings};
use fullcircle_core::analysis::sensitivity::{GlobalIndices, N_KINDS};
use fullcircle_core::analysis::workspace::GridSize;
use fullcircle_core::calibration::{self, Measurement, Prior, Settings, io};
use fullcircle_core::design::{self, Design as CoreDesign};
use fullcircle_core::error_model::ErrorMaps;
use fullcircle_core::error_model::sources::{self, KINDS};
use fullcircle_core::json;
use fullcircle_core::kinematics::{self, Pose};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use serde_json::Value;
use std::path::PathBuf;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

pyo3::create_exception!(
    _native,
    Error,
    PyValueError,
    "Bad input: the command line's one-line message (a ValueError)."
);

fn err(message: impl std::fmt::Display) -> PyErr {
    Error::new_err(message.to_string())
}

/// Runs `f` with the GIL released on a worker thread; the calling thread checks for
/// signals every 20 ms and, on Ctrl+C, sets the cancel flag, waits for the worker and
/// raises the signal's exception.
fn detached<T: Send>(py: Python<'_>, f: impl FnOnce(&AtomicBool) -> T + Send) -> PyResult<T> {
    let cancel = AtomicBool::new(false);
    py.detach(|| {
        std::thread::scope(|s| {
            let (tx, rx) = std::sync::mpsc::channel();
            let cancel = &cancel;
            s.spawn(move || {
                let _ = tx.send(f(cancel));
            });
            loop {
                match rx.recv_timeout(Duration::from_millis(20)) {
                    Ok(v) => return Ok(v),
                    Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {
                        if let Err(e) = Python::attach(|py| py.check_signals()) {
                            cancel.store(true, Ordering::SeqCst);
                            return Err(e);
                        }
                    }
                    Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => {
                        return Err(pyo3::exceptions::PyRuntimeError::new_err(
                            "the computation stopped without a result",
                        ));
                    }
                }
            }
        })
    })
}

/// A JSON value as Python objects (dict, list, float, int, bool, str, None).
fn to_py(py: Python<'_>, v: &Value) -> PyResult<Py<PyAny>> {
    Ok(match v {
        Value::Null => py.None(),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any().unbind(),
        Value::Number(n) => match (n.as_i64(), n.as_u64(), n.as_f64()) {
            (Some(i), _, _) => i.into_pyobject(py)?.into_any().unbind(),
            (None, Some(u), _) => u.into_pyobject(py)?.into_any().unbind(),
            (_, _, Some(f)) => f.into_pyobject(py)?.into_any().unbind(),
            _ => py.None(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        Value::Array(a) => {
            let list = PyList::empty(py);
            for x in a {
                list.append(to_py(py, x)?)?;
            }
            list.into_any().unbind()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_py(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}

/// A result as a dict, refused as the command line refuses it when a number is not finite.
fn to_dict<'py>(py: Python<'py>, v: &Value) -> PyResult<Bound<'py, PyDict>> {
    json::check_finite(v).map_err(err)?;
    Ok(to_py(py, v)?.into_bound(py).cast_into::<PyDict>()?)
}

/// Any array-like (a numpy array of any number type, nested lists) as a 2-D float64 array
/// of `cols` columns; `what` names it in the message.
fn matrix<'py>(
    obj: &Bound<'py, PyAny>,
    cols: usize,
    what: &str,
) -> PyResult<numpy::ndarray::Array2<f64>> {
    let np = obj.py().import("numpy")?;
    let a = np
        .call_method1("asarray", (obj, "float64"))
        .map_err(|e| err(format!("{what}: not an array of numbers ({e})")))?;
    let a: PyReadonlyArray2<'py, f64> = a
        .extract()
        .map_err(|_| err(format!("{what}: expected an (N, {cols}) array")))?;
    let a = a.as_array().to_owned();
    if a.ncols() != cols {
        return Err(err(format!(
            "{what}: expected an (N, {cols}) array, got {:?}",
            a.shape()
        )));
    }
    Ok(a)
}

/// A grid as `(NR, NZ)` or `"NRxNZ"`; errors as `--grid`'s.
fn grid_of(grid: &Bound<'_, PyAny>) -> PyResult<GridSize> {
    let text = match grid.extract::<(i64, i64)>() {
        Ok((nr, nz)) => format!("{nr}x{nz}"),
        Err(_) => grid.extract::<String>()?,
    };
    GridSize::parse(&text).map_err(|e| err(format!("--grid {e}")))
}

/// A pose `(x, y, z)` in mm, as `--pose x,y,z` would name it in a message.
fn pose_text(p: [f64; 3]) -> String {
    format!("{},{},{}", p[0], p[1], p[2])
}

fn pose_config(d: &CoreDesign, p: [f64; 3]) -> PyResult<kinematics::Configuration> {
    let text = pose_text(p);
    if let Some(bad) = p.iter().find(|v| !v.is_finite()) {
        return Err(err(format!(
            "--pose '{text}': '{bad}' is not a finite number"
        )));
    }
    let pose = Pose::from_xyz(p[0], p[1], p[2]).map_err(|e| err(format!("--pose {text}: {e}")))?;
    kinematics::inverse(d, pose).map_err(|e| err(format!("--pose {text}: {e}")))
}

/// A design: the dimensions of docs/cli.md "Design file", validated.
#[pyclass(module = "fullcircle", name = "Design", frozen)]
#[derive(Clone)]
struct Design {
    inner: CoreDesign,
}

#[pymethods]
impl Design {
    /// The embedded default design (assets/default-design.toml).
    #[staticmethod]
    fn default() -> Self {
        Self {
            inner: CoreDesign::embedded(),
        }
    }

    /// A design file (TOML); errors as `--design FILE`'s.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let inner = CoreDesign::from_file(&path).map_err(|e| err(format!("--design: {e}")))?;
        Ok(Self { inner })
    }

    /// A design from the text of a design file.
    #[staticmethod]
    fn loads(text: &str) -> PyResult<Self> {
        let mut inner =
            CoreDesign::from_toml_str(text).map_err(|e| err(format!("--design: {e}")))?;
        inner
            .validate()
            .map_err(|e| err(format!("--design: {e}")))?;
        // Mesh files relative to the working directory, held absolute (as a design read
        // from a file holds them), so a save elsewhere names them rightly.
        let cwd = fullcircle_core::paths::real_folder(std::path::Path::new("."));
        inner
            .meshes
            .map_paths(&|p| fullcircle_core::paths::resolved(&cwd, p));
        inner
            .load_meshes(&cwd)
            .map_err(|e| err(format!("--design: {e}")))?;
        Ok(Self { inner })
    }

    /// A validated copy with the dimensions of `values` (`{"chain12.active_length": 330.0}`)
    /// changed.
    fn replace(&self, values: std::collections::HashMap<String, f64>) -> PyResult<Self> {
        let mut d = self.inner.clone();
        for (name, v) in &values {
            let f = design::FIELDS
                .iter()
                .find(|f| f.name == name.as_str())
                .ok_or_else(|| err(format!("{name}: unknown dimension (see Design.keys())")))?;
            *(f.get_mut)(&mut d) = *v;
        }
        d.validate().map_err(|e| err(format!("--design: {e}")))?;
        Ok(Self { inner: d })
    }

    /// The names of the dimensions, in the design file's order.
    fn keys(&self) -> Vec<&'static str> {
        design::FIELDS.iter().map(|f| f.name).collect()
    }

    fn __getitem__(&self, name: &str) -> PyResult<f64> {
        let f = design::FIELDS
            .iter()
            .find(|f| f.name == name)
            .ok_or_else(|| pyo3::exceptions::PyKeyError::new_err(name.to_string()))?;
        Ok((f.get)(&self.inner))
    }

    /// The design's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The design file's TOML text.
    fn dumps(&self) -> String {
        self.inner.to_toml_string()
    }

    /// Writes the design file (atomically).
    fn save(&self, path: PathBuf) -> PyResult<()> {
        // The meshes' paths relative to the file written.
        let folder =
            fullcircle_core::paths::absolute(path.parent().unwrap_or(std::path::Path::new(".")));
        fullcircle_core::files::write_atomic(&path, self.inner.to_toml_in(&folder).as_bytes())
            .map_err(|e| err(format!("{}: {e}", path.display())))
    }

    fn __eq__(&self, other: &Self) -> bool {
        self.inner == other.inner
    }

    fn __repr__(&self) -> String {
        format!("fullcircle.Design({:?})", self.inner.name)
    }
}

/// Inverse kinematics of a pose `(x, y, z)` mm: `ik --json`'s keys, the angles as arrays,
/// and `angles_deg` (the motor angles φ1..φ3, as `phi_deg`).
#[pyfunction]
fn ik<'py>(py: Python<'py>, design: &Design, pose: [f64; 3]) -> PyResult<Bound<'py, PyDict>> {
    let c = pose_config(&design.inner, pose)?;
    let v = json::configuration(&design.inner, &c);
    let d = to_dict(py, &v)?;
    for key in ["phi_deg", "theta_deg", "beta_deg"] {
        let a: Vec<f64> = serde_json::from_value(v[key].clone()).unwrap_or_default();
        d.set_item(key, PyArray1::from_vec(py, a))?;
    }
    d.set_item("angles_deg", d.get_item("phi_deg")?)?;
    Ok(d)
}

/// Motor angles (N, 3) and whether each pose is reachable (N,).
type AnglesAndReach<'py> = (Bound<'py, PyArray2<f64>>, Bound<'py, PyArray1<bool>>);

/// Inverse kinematics of many poses: `poses` (N, 3) mm → `(angles (N, 3) φ in degrees,
/// reachable (N,) bool)`; an unreachable pose's angles are NaN. In parallel, the GIL
/// released.
#[pyfunction]
fn ik_many<'py>(
    py: Python<'py>,
    design: &Design,
    poses: &Bound<'py, PyAny>,
) -> PyResult<AnglesAndReach<'py>> {
    let flat: Vec<f64> = matrix(poses, 3, "poses")?.iter().copied().collect();
    let d = design.inner.clone();
    let (angles, ok) = detached(py, move |_| {
        use rayon::prelude::*;
        let out: Vec<([f64; 3], bool)> = flat
            .par_chunks(3)
            .with_min_len(1024)
            .map(|p| {
                let c = Pose::from_xyz(p[0], p[1], p[2])
                    .ok()
                    .and_then(|pose| kinematics::inverse(&d, pose).ok());
                match c {
                    Some(c) => (c.motors().0.map(json::wrapped_deg), true),
                    None => ([f64::NAN; 3], false),
                }
            })
            .collect();
        let angles: Vec<f64> = out.iter().flat_map(|(a, _)| *a).collect();
        let ok: Vec<bool> = out.iter().map(|(_, r)| *r).collect();
        (angles, ok)
    })?;
    let n = ok.len();
    let angles = PyArray1::from_vec(py, angles).reshape([n, 3])?;
    Ok((angles, PyArray1::from_vec(py, ok)))
}

/// The first-order error maps at a pose: `errmap --json`'s keys with `j_theta` (3, 15) and
/// `j_r` (3, 48) as arrays (rows r̂, t̂, ẑ; µrad or µm per µm or µrad).
#[pyfunction]
fn errmap<'py>(py: Python<'py>, design: &Design, pose: [f64; 3]) -> PyResult<Bound<'py, PyDict>> {
    let c = pose_config(&design.inner, pose)?;
    let maps = ErrorMaps::new(&design.inner, &c)
        .map_err(|e| err(format!("--pose {}: {e}", pose_text(pose))))?;
    let d = to_dict(py, &json::error_maps(&c, &maps))?;
    let rows = |m: &dyn Fn(usize, usize) -> f64, n: usize| -> Vec<Vec<f64>> {
        (0..3).map(|r| (0..n).map(|k| m(r, k)).collect()).collect()
    };
    let jt = rows(&|r, k| maps.orientation[(r, k)], sources::N_ORIENTATION);
    let jr = rows(&|r, k| maps.position[(r, k)], sources::N_SOURCES);
    d.set_item("j_theta", PyArray2::from_vec2(py, &jt).map_err(err)?)?;
    d.set_item("j_r", PyArray2::from_vec2(py, &jr).map_err(err)?)?;
    Ok(d)
}

/// The global sensitivity indices over the task section: `sensitivity --json`.
#[pyfunction]
#[pyo3(signature = (design, grid = None))]
fn sensitivity<'py>(
    py: Python<'py>,
    design: &Design,
    grid: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let size = match grid {
        Some(g) => grid_of(g)?,
        None => fullcircle_core::analysis::workspace::DEFAULT_GRID,
    };
    let d = design.inner.clone();
    let g = detached(py, move |_| GlobalIndices::compute(&d, size))?;
    if g.reachable() == 0 {
        return Err(err(format!(
            "--grid {size}: no node of the task section is reachable"
        )));
    }
    to_dict(py, &json::sensitivity(size, &g))
}

fn problem(design: &CoreDesign, size: GridSize) -> Result<Problem, String> {
    if size.nodes() > allocation::MAX_ALLOCATION_NODES {
        return Err(format!(
            "--grid {size}: {} nodes is more than the {} an allocation accepts (memory)",
            size.nodes(),
            allocation::MAX_ALLOCATION_NODES
        ));
    }
    let p = Problem::compute_with(design, size, &Correlation::default());
    if p.alpha.is_empty() {
        return Err(format!(
            "--grid {size}: no node of the task section is reachable"
        ));
    }
    Ok(p)
}

/// Tolerance allocation: `allocate --json` — `method` "optimum" (the certified optimum),
/// "ga" (the article's genetic algorithm) or "both" (the GA with the optimum beside it).
#[pyfunction]
#[pyo3(signature = (design, method = "optimum", grid = None, seed = 0, population = None, generations = None, cp = None))]
#[allow(clippy::too_many_arguments)]
fn allocate<'py>(
    py: Python<'py>,
    design: &Design,
    method: &str,
    grid: Option<&Bound<'py, PyAny>>,
    seed: u64,
    population: Option<usize>,
    generations: Option<usize>,
    cp: Option<f64>,
) -> PyResult<Bound<'py, PyDict>> {
    if !["optimum", "ga", "both"].contains(&method) {
        return Err(err(format!(
            "--method '{method}': expected optimum, ga or both"
        )));
    }
    let size = match grid {
        Some(g) => grid_of(g)?,
        None => fullcircle_core::analysis::workspace::DEFAULT_GRID,
    };
    let in_range = |flag: &str, v: Option<usize>, lo: usize, hi: usize| match v {
        Some(v) if !(lo..=hi).contains(&v) => Err(err(format!(
            "invalid value '{v}' for '--{flag} <{}>': {v} is not in {lo}..={hi}",
            flag.to_uppercase()
        ))),
        _ => Ok(()),
    };
    in_range("population", population, 2, 100_000)?;
    in_range("generations", generations, 1, 1_000_000)?;
    let cp = allocation::check_cp(cp.unwrap_or(1.0)).map_err(|m| err(format!("--cp: {m}")))?;
    let d = design.inner.clone();
    let method = method.to_string();
    let defaults = ga::GaSettings::default();
    let settings = ga::GaSettings {
        seed,
        population: population.unwrap_or(defaults.population),
        generations: generations.unwrap_or(defaults.generations),
        ..defaults
    };
    let v = detached(py, move |cancel| -> Result<Value, String> {
        let problem = problem(&d, size)?;
        let t0 = Instant::now();
        let opt = optimum::solve(&problem).map_err(|e| format!("certified optimum: {e}"))?;
        let opt_json = json::optimum(cp, &d, &problem, &opt, t0.elapsed().as_secs_f64());
        if method == "optimum" {
            return Ok(opt_json);
        }
        let t0 = Instant::now();
        let r = ga::run(&problem, &settings, &mut |_| {}, cancel).map_err(|e| match e {
            ga::GaError::Cancelled { .. } => "cancelled".to_string(),
            e => format!("GA: {e}"),
        })?;
        let seconds = t0.elapsed().as_secs_f64();
        let mut v = json::evaluation(
            cp,
            "ga",
            &problem,
            &r.best,
            opt.evaluation.cost,
            seconds,
            &r.convergence,
        );
        v["seed"] = seed.into();
        if method == "both" {
            v["optimum"] = opt_json;
        }
        Ok(v)
    })?
    .map_err(err)?;
    to_dict(py, &v)
}

/// A number as TOML writes it (`nan`, `inf` included, so the tolerances parser's own checks
/// name it).
fn toml_number(v: f64) -> String {
    toml::Value::from(v).to_string()
}

/// σ of the nine kinds from a dict `{kind: σ}` (every kind, as a tolerances file's
/// `[sigma]`) or a sequence of nine numbers; errors as a tolerances file's.
fn sigma_of(sigma: &Bound<'_, PyAny>) -> PyResult<[f64; N_KINDS]> {
    if let Ok(map) = sigma.cast::<PyDict>() {
        let mut text = String::from("[sigma]\n");
        for (k, v) in map.iter() {
            let k: String = k.extract()?;
            let v: f64 = v.extract()?;
            text.push_str(&format!(
                "{} = {}\n",
                toml::Value::from(k.as_str()),
                toml_number(v)
            ));
        }
        return allocation::parse_tolerances(&text, "sigma")
            .map_err(|e| err(format!("--tolerances: {e}")));
    }
    let v: Vec<f64> = sigma.extract()?;
    let a: [f64; N_KINDS] = v.try_into().map_err(|v: Vec<f64>| {
        err(format!(
            "sigma: expected {N_KINDS} numbers, got {}",
            v.len()
        ))
    })?;
    let mut text = String::from("[sigma]\n");
    for (k, s) in KINDS.iter().zip(a) {
        text.push_str(&format!("{k} = {}\n", toml_number(s)));
    }
    allocation::parse_tolerances(&text, "sigma").map_err(|e| err(format!("--tolerances: {e}")))
}

/// A Monte Carlo check of a tolerance set through the exact model: `montecarlo --json`.
/// `sigma` is a dict `{kind: σ}` or nine numbers (µm, µrad); None: the certified optimum.
#[pyfunction]
#[pyo3(signature = (design, sigma = None, samples = 2000, seed = 0, grid = None, distribution = "normal"))]
fn montecarlo<'py>(
    py: Python<'py>,
    design: &Design,
    sigma: Option<&Bound<'py, PyAny>>,
    samples: usize,
    seed: u64,
    grid: Option<&Bound<'py, PyAny>>,
    distribution: &str,
) -> PyResult<Bound<'py, PyDict>> {
    let size = match grid {
        Some(g) => grid_of(g)?,
        None => GridSize::parse("15x9").expect("a grid"),
    };
    let flag = Distribution::parse(distribution).ok_or_else(|| {
        err(format!(
            "--distribution '{distribution}': expected normal, uniform, triangular or truncnormal"
        ))
    })?;
    let given = sigma.map(sigma_of).transpose()?;
    let d = design.inner.clone();
    let v = detached(py, move |cancel| -> Result<Value, String> {
        let (sigma, source) = match given {
            Some(s) => (s, "sigma".to_string()),
            None => (
                optimum::default_sigma(&d).map_err(|e| format!("certified optimum: {e}"))?,
                "the certified optimum".to_string(),
            ),
        };
        let settings = MonteCarloSettings {
            samples,
            seed,
            grid: size,
            distribution: [flag; N_KINDS],
            ..MonteCarloSettings::default()
        };
        let t0 = Instant::now();
        let r = mc::run(&d, &sigma, &settings, &|_| {}, cancel).map_err(|e| match e {
            mc::MonteCarloError::Cancelled => "cancelled".to_string(),
            e @ mc::MonteCarloError::Samples(_) => format!("--samples: {e}"),
            e @ mc::MonteCarloError::Memory { samples, grid, .. } => {
                format!("--samples {samples} on --grid {grid}: {e}")
            }
            e => e.to_string(),
        })?;
        Ok(json::montecarlo(
            &r,
            &json::MonteCarloInputs {
                seed,
                grid: size,
                source: &source,
                sigma: &sigma,
                distribution: &settings.distribution,
                flag,
                shift: &settings.shift,
                correlation: &settings.correlation,
                parts: &settings.parts,
                seconds: t0.elapsed().as_secs_f64(),
            },
        ))
    })?
    .map_err(err)?;
    to_dict(py, &v)
}

/// Calibration from measured poses: `calibrate --measurements FILE --json`. `measurements`
/// is a measurements file's path or an (N, 6) array of `phi1_deg, phi2_deg, phi3_deg, x_mm,
/// y_mm, z_mm` rows; `prior` "none", "auto" or "UM,URAD".
#[pyfunction]
#[pyo3(signature = (design, measurements, robust = true, prior = "none", register = false))]
fn calibrate<'py>(
    py: Python<'py>,
    design: &Design,
    measurements: &Bound<'py, PyAny>,
    robust: bool,
    prior: &str,
    register: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let prior = Prior::parse(prior).map_err(|e| err(format!("--prior {e}")))?;
    let is_path = measurements.is_instance_of::<pyo3::types::PyString>()
        || measurements.hasattr("__fspath__")?;
    let read = if !is_path {
        let a = matrix(measurements, 6, "measurements")?;
        let mut text = String::from("phi1_deg,phi2_deg,phi3_deg,x_mm,y_mm,z_mm\n");
        for row in a.rows() {
            let cells: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
            text.push_str(&cells.join(","));
            text.push('\n');
        }
        io::parse_measurements(&text, &io::Layout::default())
            .map_err(|e| err(format!("--measurements <array>: {e}")))?
    } else {
        let path: PathBuf = measurements.extract()?;
        let text = io::read_file(&path)
            .map_err(|e| err(format!("--measurements {}: {e}", path.display())))?;
        io::parse_measurements(&text, &io::Layout::default())
            .map_err(|e| err(format!("--measurements {}: {e}", path.display())))?
    };
    let d = design.inner.clone();
    let settings = Settings {
        register,
        robust,
        prior,
    };
    let v = detached(py, move |cancel| -> Result<Value, String> {
        let rows: Vec<Measurement> = read.rows.clone();
        let study = calibration::study(&d, &rows, settings, None, &|_, _| {
            !cancel.load(Ordering::SeqCst)
        })
        .map_err(|e| format!("--measurements: {e}"))?;
        Ok(json::study(&study, &read, robust))
    })?
    .map_err(err)?;
    to_dict(py, &v)
}

/// Whether a design works over its task section on a grid, as the design search counts it
/// (`optimize-design`; not `check-design --json`'s shape): `{"nodes", "reachable",
/// "beta_violations", "collisions", "feasible"}` — feasible when every node is reachable and
/// every β within its limits.
#[pyfunction]
#[pyo3(signature = (design, grid = None, clearance_mm = 0.0))]
fn check_design<'py>(
    py: Python<'py>,
    design: &Design,
    grid: Option<&Bound<'py, PyAny>>,
    clearance_mm: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let size = match grid {
        Some(g) => grid_of(g)?,
        None => fullcircle_core::analysis::workspace::DEFAULT_GRID,
    };
    if !(clearance_mm.is_finite() && clearance_mm >= 0.0) {
        return Err(err(format!(
            "--clearance {clearance_mm}: must be a number ≥ 0 (mm)"
        )));
    }
    let d = design.inner.clone();
    let c = detached(py, move |_| {
        fullcircle_core::analysis::design_opt::evaluate(&d, size, clearance_mm).check
    })?;
    let v = serde_json::json!({
        "nodes": c.nodes,
        "reachable": c.reachable,
        "beta_violations": c.beta_violations,
        "collisions": c.collisions,
        "feasible": c.reachable == c.nodes && c.beta_violations == 0,
    });
    to_dict(py, &v)
}

/// A review file (docs/cli.md "Review file"): its design, tolerance set and configurations.
#[pyclass(module = "fullcircle", name = "Review", frozen)]
struct Review {
    inner: fullcircle_core::review::Review,
}

#[pymethods]
impl Review {
    /// Reads a review file; errors as `--review FILE`'s.
    #[staticmethod]
    fn load(path: PathBuf) -> PyResult<Self> {
        let inner = fullcircle_core::review::Review::read(&path)
            .map_err(|e| err(format!("--review: {e}")))?;
        Ok(Self { inner })
    }

    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The review's design.
    #[getter]
    fn design(&self) -> Design {
        Design {
            inner: self.inner.design.design(),
        }
    }

    /// The review's tolerance set (nine σ in the order of `KINDS`), or None.
    #[getter]
    fn sigma<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner.sigma.map(|s| PyArray1::from_vec(py, s.to_vec()))
    }

    /// The named configurations: `[{"name", "angles_deg"}]` (the motor angles φ, degrees;
    /// a configuration given by its pose is solved for them).
    #[getter]
    fn configurations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let design = self.inner.design.design();
        let list = PyList::empty(py);
        for c in &self.inner.configurations {
            let d = PyDict::new(py);
            d.set_item("name", &c.name)?;
            match c.solve(&design) {
                Ok(config) => {
                    let a: Vec<f64> = config.motors().0.map(json::wrapped_deg).to_vec();
                    d.set_item("angles_deg", PyArray1::from_vec(py, a))?;
                }
                Err(_) => d.set_item("angles_deg", py.None())?,
            }
            list.append(d)?;
        }
        Ok(list)
    }

    fn __repr__(&self) -> String {
        format!("fullcircle.Review({:?})", self.inner.name)
    }
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("Error", m.py().get_type::<Error>())?;
    m.add_class::<Design>()?;
    m.add_class::<Review>()?;
    m.add_function(wrap_pyfunction!(ik, m)?)?;
    m.add_function(wrap_pyfunction!(ik_many, m)?)?;
    m.add_function(wrap_pyfunction!(errmap, m)?)?;
    m.add_function(wrap_pyfunction!(sensitivity, m)?)?;
    m.add_function(wrap_pyfunction!(allocate, m)?)?;
    m.add_function(wrap_pyfunction!(montecarlo, m)?)?;
    m.add_function(wrap_pyfunction!(calibrate, m)?)?;
    m.add_function(wrap_pyfunction!(check_design, m)?)?;
    m.add("SOURCES", sources::all_sources().collect::<Vec<_>>())?;
    m.add("KINDS", KINDS.to_vec())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
