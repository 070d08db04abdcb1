//! The native part of the `hashi` Python package (`hashi._hashi`): PyO3 bindings of Hashi's
//! engine layer. The Python package `hashi` (python/hashi/__init__.py) re-exports everything
//! here and adds the picklable shard tasks and the Dask runner.
//!
//! Every long call releases the GIL, reports to an optional progress callback (at most every
//! [`REPORT_INTERVAL`], reacquiring the GIL for it) and checks for Ctrl-C at the same moments:
//! a pending signal cancels the engine's work ([`Control::Cancel`]) and is raised in Python
//! (KeyboardInterrupt).

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::time::{Duration, Instant};

use hashi_engine::core::eigen::{EigenMethod, MethodUsed, ModeSelection, relative_residuals};
use hashi_engine::core::montecarlo::{RunnerError, Shard};
use hashi_engine::core::road::{IsoClass, TrackCorrelation};
use hashi_engine::core::signal::FrequencyWeighting;
use hashi_engine::core::vehicle::PRESETS;
use hashi_engine::influence::InfluenceError;
use hashi_engine::input::error::InputError as EngineInputError;
use hashi_engine::input::model_file::{ValidatedModel, load_model_file};
use hashi_engine::input::scenario::{Scenario, parse_scenario};
use hashi_engine::modes::{ModesError, ModesRequest, ModesResult, assemble_model, solve_modes};
use hashi_engine::progress::{Control, Observer, Phase, Progress};
use hashi_engine::road::{GenerateRequest, ProfileSpectrum, analyse_samples};
use hashi_engine::spectra::analyse_signal;
use hashi_engine::study::{Study, StudyError, load_study};
use hashi_engine::study_design::StudyDesignEffects;
use hashi_engine::transit_run::{PreparedBridge, RunError, RunOutcome, prepare_bridge_observed, run_transit};
use hashi_engine::vehicle::{VehicleDescribeError, VehicleDescription, VehicleSource, describe_vehicle};
use numpy::{PyArray1, PyArray2, PyArrayMethods, PyReadonlyArray1};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyKeyboardInterrupt, PyOSError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

create_exception!(hashi, HashiError, PyException, "The base of every error Hashi raises.");
create_exception!(
    hashi,
    InputError,
    HashiError,
    "An error in an input file: attributes `file` (str), `line` and `column` (1-based int or None), \
     `field` (dotted path of the field at fault, or None) and `message` (what is wrong); str() is \
     the command line's message `file:line:column: field `...`: message`."
);
create_exception!(
    hashi,
    ModelError,
    HashiError,
    "The bridge or vehicle model cannot be analysed (not connected, unstable, no modes, a vehicle \
     that stops, ...)."
);
create_exception!(
    hashi,
    SolverError,
    HashiError,
    "A numerical failure: the eigen-analysis, a factorisation, the time stepping, or a result that is \
     not a finite number."
);

/// How often a long call reports to the progress callback and checks for Ctrl-C.
pub const REPORT_INTERVAL: Duration = Duration::from_millis(100);

// ---------------------------------------------------------------------------------------------
// Errors

/// `hashi.InputError` with its location.
fn input_error(py: Python<'_>, error: &EngineInputError) -> PyErr {
    let raised = InputError::new_err(error.to_string());
    let value = raised.value(py);
    let set = || -> PyResult<()> {
        value.setattr("file", error.file.display().to_string())?;
        value.setattr("line", error.line)?;
        value.setattr("column", error.column)?;
        value.setattr("field", error.field.clone())?;
        value.setattr("message", error.message.clone())?;
        Ok(())
    };
    match set() {
        Ok(()) => raised,
        Err(error) => error,
    }
}

/// The exception of a failed run; `context` (the scenario file) is put before messages that do
/// not name it, as the command line does. `cancel` is what the observer caught (a signal's
/// exception or the callback's); a cancellation without one is a KeyboardInterrupt.
fn run_error(py: Python<'_>, error: RunError, context: &Path, cancel: Option<PyErr>) -> PyErr {
    let message = |error: &RunError| format!("{}: {error}", context.display());
    match error {
        RunError::Input(error) => input_error(py, &error),
        RunError::Cancelled { phase } => {
            cancel.unwrap_or_else(|| PyKeyboardInterrupt::new_err(format!("cancelled during the {}", phase.label())))
        }
        error @ (RunError::Model(_)
        | RunError::NoModes
        | RunError::NoSectionElement { .. }
        | RunError::VehicleStops(_)) => ModelError::new_err(message(&error)),
        error @ (RunError::Eigen(_) | RunError::Linalg(_) | RunError::Transit(_) | RunError::NonFinite { .. }) => {
            SolverError::new_err(message(&error))
        }
    }
}

/// The exception of a failed study job.
fn study_error(py: Python<'_>, error: StudyError, context: &Path, cancel: Option<PyErr>) -> PyErr {
    match error {
        StudyError::Run { sample, variant, error } => {
            let inner = run_error(py, *error, context, cancel);
            if inner.is_instance_of::<InputError>(py) || inner.is_instance_of::<PyKeyboardInterrupt>(py) {
                return inner;
            }
            let kind = inner.get_type(py);
            let text = inner.value(py).str().map(|s| s.to_string()).unwrap_or_default();
            PyErr::from_type(kind, format!("sample {sample}, variant `{variant}`: {text}"))
        }
        error @ StudyError::Value { .. } => InputError::new_err(format!("{}: {error}", context.display())),
        // The design loads' static solutions fail (or are cancelled) as a run does.
        StudyError::DesignLoads(error) => {
            let hashi_engine::study_design::DesignLoadsError { output, error } = *error;
            match *error {
                InfluenceError::Run(run) => run_error(py, run, context, cancel),
                other => {
                    HashiError::new_err(format!("{}: design loads on output `{output}`: {other}", context.display()))
                }
            }
        }
        error @ (StudyError::Rows { .. } | StudyError::NoDesignEffects | StudyError::OtherDesignEffects(_)) => {
            HashiError::new_err(format!("{}: {error}", context.display()))
        }
    }
}

fn os_error(error: impl std::fmt::Display) -> PyErr {
    PyOSError::new_err(error.to_string())
}

// ---------------------------------------------------------------------------------------------
// Progress and Ctrl-C

/// The phase's name as the callback receives it.
fn phase_name(phase: Phase) -> &'static str {
    match phase {
        Phase::Assembly => "assembly",
        Phase::EigenAnalysis => "eigen_analysis",
        Phase::StaticSolutions => "static_solutions",
        Phase::Transit => "transit",
        Phase::Samples => "samples",
        Phase::Cases => "cases",
    }
}

/// An engine observer that, at most every [`REPORT_INTERVAL`] (and at the start and end of each
/// phase), takes the GIL, checks for a pending signal and calls the Python callback
/// `progress(phase, done, total)`. A signal's exception or one raised by the callback cancels
/// the work and is kept in `error`, to be raised once the engine has returned.
struct PyObserver {
    callback: Option<Py<PyAny>>,
    last: Option<Instant>,
    phase: Option<Phase>,
    error: Option<PyErr>,
}

impl PyObserver {
    fn new(callback: Option<Py<PyAny>>) -> PyObserver {
        PyObserver { callback, last: None, phase: None, error: None }
    }
}

impl Observer for PyObserver {
    fn report(&mut self, progress: Progress) -> Control {
        if self.error.is_some() {
            return Control::Cancel;
        }
        let boundary = self.phase != Some(progress.phase) || progress.total == Some(progress.done);
        if !boundary && self.last.is_some_and(|last| last.elapsed() < REPORT_INTERVAL) {
            return Control::Continue;
        }
        self.last = Some(Instant::now());
        self.phase = Some(progress.phase);
        Python::attach(|py| {
            if let Err(error) = py.check_signals() {
                self.error = Some(error);
                return Control::Cancel;
            }
            if let Some(callback) = &self.callback
                && let Err(error) = callback.call1(py, (phase_name(progress.phase), progress.done, progress.total))
            {
                self.error = Some(error);
                return Control::Cancel;
            }
            Control::Continue
        })
    }
}

// ---------------------------------------------------------------------------------------------
// Inputs

/// A validated scenario (a TOML file of `hashi run`): the bridge, its modes and damping, the
/// vehicles, the road, the time stepping and the outputs.
#[pyclass(module = "hashi", name = "Scenario", frozen)]
struct PyScenario {
    inner: Arc<Scenario>,
    /// The file exists on disk and holds this scenario (copied into a run folder's inputs/).
    on_disk: bool,
    /// The text it was validated from (for `with_values`).
    source: Arc<String>,
}

/// A Python value as a TOML value (bool, int, float or str).
fn toml_value(value: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    if let Ok(flag) = value.cast::<pyo3::types::PyBool>() {
        return Ok(toml::Value::Boolean(flag.is_true()));
    }
    if let Ok(integer) = value.extract::<i64>() {
        return Ok(toml::Value::Integer(integer));
    }
    if let Ok(number) = value.extract::<f64>() {
        return Ok(toml::Value::Float(number));
    }
    if let Ok(text) = value.extract::<String>() {
        return Ok(toml::Value::String(text));
    }
    Err(pyo3::exceptions::PyTypeError::new_err(format!(
        "a scenario value must be a bool, int, float or str, not {}",
        value.get_type().name()?
    )))
}

#[pymethods]
impl PyScenario {
    /// Reads and validates a scenario file (TOML). Relative paths in it (vehicle files, meshes,
    /// measured profiles) are resolved from the file's folder. Raises `hashi.InputError` with
    /// the file, line, column and field at fault.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyScenario> {
        let loaded = py.detach(|| {
            let source = hashi_engine::input::error::read_input(&path)?;
            parse_scenario(&path, &source).map(|scenario| (scenario, source))
        });
        let (scenario, source) = loaded.map_err(|error| input_error(py, &error))?;
        Ok(PyScenario { inner: Arc::new(scenario), on_disk: true, source: Arc::new(source) })
    }

    /// Validates scenario text. `base_dir` (default: the current folder) resolves relative
    /// paths in it; `name` is the file name used in error messages (`base_dir/name`).
    #[staticmethod]
    #[pyo3(signature = (text, base_dir = None, name = "<string>.toml"))]
    fn from_toml(py: Python<'_>, text: &str, base_dir: Option<PathBuf>, name: &str) -> PyResult<PyScenario> {
        let path = base_dir.unwrap_or_else(|| PathBuf::from(".")).join(name);
        let scenario = py.detach(|| parse_scenario(&path, text)).map_err(|error| input_error(py, &error))?;
        Ok(PyScenario { inner: Arc::new(scenario), on_disk: false, source: Arc::new(text.to_string()) })
    }

    /// A copy with fields changed by path, the paths that studies and comparisons use
    /// (`{"vehicles[0].speed_kmh": 80.0, "road.bumps[0].height_m": 0.02}`), validated again;
    /// an int written over a float becomes a float. Raises `hashi.InputError` naming the field
    /// (its line and column are None: the changed text is not a file).
    fn with_values(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<PyScenario> {
        let path = self.inner.path.clone();
        let located = |field: Option<String>, message: String| EngineInputError {
            file: path.clone(),
            line: None,
            column: None,
            field,
            message,
        };
        let mut table: toml::Table = toml::from_str(&self.source)
            .map_err(|error| input_error(py, &located(None, error.message().to_string())))?;
        for (key, value) in values.iter() {
            let field: String = key.extract()?;
            let value = toml_value(&value)?;
            hashi_engine::input::toml_path::set_field(&mut table, &field, value)
                .map_err(|error| input_error(py, &located(Some(field.clone()), error.to_string())))?;
        }
        let text = toml::to_string(&table).map_err(|error| HashiError::new_err(error.to_string()))?;
        let scenario = py.detach(|| parse_scenario(&path, &text)).map_err(|mut error| {
            error.line = None;
            error.column = None;
            input_error(py, &error)
        })?;
        Ok(PyScenario { inner: Arc::new(scenario), on_disk: false, source: Arc::new(text) })
    }

    /// The scenario file (or `base_dir/name` of text).
    #[getter]
    fn path(&self) -> PathBuf {
        self.inner.path.clone()
    }

    /// The scenario's title.
    #[getter]
    fn title(&self) -> String {
        self.inner.title.clone()
    }

    /// The vehicles' names, in the order of `[[vehicles]]`.
    #[getter]
    fn vehicles(&self) -> Vec<String> {
        self.inner.vehicles.iter().map(|vehicle| vehicle.name.clone()).collect()
    }

    /// The outputs' names, in the order of `[[outputs]]`.
    #[getter]
    fn outputs(&self) -> Vec<String> {
        self.inner.outputs.iter().map(|output| output.name.clone()).collect()
    }

    fn __repr__(&self) -> String {
        format!("Scenario({:?}, title={:?})", self.inner.path.display().to_string(), self.inner.title)
    }
}

/// A validated model file (a TOML file of `hashi modes`): a bridge, optionally its `[modes]` and
/// `[damping]`.
#[pyclass(module = "hashi", name = "Model", frozen)]
struct PyModel {
    inner: Arc<ValidatedModel>,
    path: PathBuf,
}

#[pymethods]
impl PyModel {
    /// Reads and validates a model file (TOML); raises `hashi.InputError` with its location.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyModel> {
        let model = py.detach(|| load_model_file(&path)).map_err(|error| input_error(py, &error))?;
        Ok(PyModel { inner: Arc::new(model), path })
    }

    /// The model file.
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The model's title.
    #[getter]
    fn title(&self) -> String {
        self.inner.title.clone()
    }

    fn __repr__(&self) -> String {
        format!("Model({:?}, title={:?})", self.path.display().to_string(), self.inner.title)
    }
}

// ---------------------------------------------------------------------------------------------
// Modes

/// The modes of a model or scenario (`hashi.modes`).
#[pyclass(module = "hashi", name = "Modes", frozen)]
struct PyModes {
    /// Natural frequencies (Hz), increasing; float64 array of shape (modes,).
    #[pyo3(get)]
    frequencies_hz: Py<PyArray1<f64>>,
    /// Eigenvalues λ = ω² (rad²/s²); float64 array of shape (modes,).
    #[pyo3(get)]
    eigenvalues: Py<PyArray1<f64>>,
    /// M-orthonormal mode shapes over the model's equations (m, rad per unit modal coordinate);
    /// float64 array of shape (equations, modes).
    #[pyo3(get)]
    shapes: Py<PyArray2<f64>>,
    /// Each mode's motion in words (`vertical bending 1`, `torsion 1`, ...).
    #[pyo3(get)]
    labels: Vec<String>,
    /// Each mode's damping ratio (-) from the file's `[damping]`, or None.
    #[pyo3(get)]
    damping_ratios: Option<Py<PyArray1<f64>>>,
    /// Each mode's relative residual |K φ - λ M φ| / |K φ| (Euclidean norms over the
    /// equations, λ = ω² in rad²/s², φ the M-orthonormal shape; dimensionless): float64 array
    /// of shape (modes,).
    #[pyo3(get)]
    residuals: Py<PyArray1<f64>>,
    /// Largest relative residual |K φ - λ M φ| / |K φ| over the modes.
    #[pyo3(get)]
    max_relative_residual: f64,
    /// Largest |(Φᵀ M Φ - I)ij|.
    #[pyo3(get)]
    max_orthonormality_error: f64,
    /// `dense` or `lanczos`.
    #[pyo3(get)]
    method: &'static str,
    /// Equations of the model (rows of `shapes`).
    #[pyo3(get)]
    equations: usize,
    /// Sylvester check: eigenvalues below the shift (by the inertia of K - σ M) and modes
    /// computed below it; equal when no mode was missed.
    #[pyo3(get)]
    sturm_check: (f64, usize, usize),
}

#[pymethods]
impl PyModes {
    /// Number of modes.
    fn __len__(&self) -> usize {
        self.labels.len()
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        let frequencies: Vec<f64> = self.frequencies_hz.bind(py).to_vec().unwrap_or_default();
        let shown: Vec<String> = frequencies.iter().take(6).map(|f| format!("{f:.4}")).collect();
        format!(
            "Modes({} modes, {} equations, {}: {} Hz{})",
            frequencies.len(),
            self.equations,
            self.method,
            shown.join(", "),
            if frequencies.len() > 6 { ", ..." } else { "" }
        )
    }
}

fn modes_error(error: ModesError, context: &Path, cancel: Option<PyErr>) -> PyErr {
    let message = format!("{}: {error}", context.display());
    match error {
        ModesError::Cancelled => cancel.unwrap_or_else(|| PyKeyboardInterrupt::new_err(message)),
        ModesError::Model(_) | ModesError::NoMasters(_) | ModesError::Damping(_) => ModelError::new_err(message),
        ModesError::Eigen(_) | ModesError::Reduction { .. } => SolverError::new_err(message),
    }
}

/// The modes of a `Model` or a `Scenario`'s bridge, as `hashi modes` computes them: the lowest
/// `count` modes, or all below `up_to_hz` (Hz); by default the file's `[modes]` (a model file
/// without one: the lowest 10). `method` is `automatic`, `dense` or `lanczos` (default: the
/// file's). `progress(phase, done, total)` is called now and then; Ctrl-C stops the
/// eigen-analysis (KeyboardInterrupt). The GIL is released meanwhile.
#[pyfunction]
#[pyo3(signature = (model_or_scenario, count = None, up_to_hz = None, method = None, progress = None))]
fn modes(
    py: Python<'_>,
    model_or_scenario: &Bound<'_, PyAny>,
    count: Option<usize>,
    up_to_hz: Option<f64>,
    method: Option<&str>,
    progress: Option<Py<PyAny>>,
) -> PyResult<PyModes> {
    let (model, path, default_selection): (Arc<ValidatedModel>, PathBuf, ModeSelection) =
        if let Ok(model) = model_or_scenario.cast::<PyModel>() {
            let model = model.get();
            (model.inner.clone(), model.path.clone(), model.inner.selection.unwrap_or(ModeSelection::Lowest(10)))
        } else if let Ok(scenario) = model_or_scenario.cast::<PyScenario>() {
            let scenario = &scenario.get().inner;
            let model = ValidatedModel {
                title: scenario.title.clone(),
                bridge: scenario.bridge.clone(),
                selection: Some(scenario.selection),
                method: scenario.method,
                damping: Some(scenario.damping.clone()),
            };
            (Arc::new(model), scenario.path.clone(), scenario.selection)
        } else {
            return Err(pyo3::exceptions::PyTypeError::new_err("modes() takes a hashi.Model or a hashi.Scenario"));
        };
    let selection = match (count, up_to_hz) {
        (Some(_), Some(_)) => return Err(PyValueError::new_err("give count or up_to_hz, not both")),
        (Some(0), _) => return Err(PyValueError::new_err("count must be at least 1")),
        (Some(count), None) => ModeSelection::Lowest(count),
        (None, Some(frequency)) if !(frequency.is_finite() && frequency > 0.0) => {
            return Err(PyValueError::new_err("up_to_hz must be a positive frequency in Hz"));
        }
        (None, Some(frequency)) => ModeSelection::UpToFrequency(frequency),
        (None, None) => default_selection,
    };
    let method = match method {
        None => model.method,
        Some("automatic") => EigenMethod::Automatic,
        Some("dense") => EigenMethod::Dense,
        Some("lanczos") => EigenMethod::Lanczos,
        Some(other) => {
            return Err(PyValueError::new_err(format!("method `{other}`: expected `automatic`, `dense` or `lanczos`")));
        }
    };
    let request = ModesRequest { selection, method, threads: None, reduce: None };
    let mut observer = PyObserver::new(progress);
    let outcome = py.detach(|| -> Result<(ModesResult, usize, Vec<f64>), ModesError> {
        let system = assemble_model(&model)?;
        let result = solve_modes(&model, &system, &request, &mut observer)?;
        let solution = &result.solution;
        let residuals = relative_residuals(
            system.stiffness.as_ref(),
            system.mass.as_ref(),
            &solution.eigenvalues,
            solution.shapes.as_ref(),
        );
        Ok((result, system.dofs.equation_count(), residuals))
    });
    let (result, equations, residuals) = outcome.map_err(|error| modes_error(error, &path, observer.error.take()))?;
    let solution = &result.solution;
    let shapes = &solution.shapes;
    let array = numpy::ndarray::Array2::from_shape_fn((shapes.nrows(), shapes.ncols()), |(i, j)| shapes[(i, j)]);
    let report = &solution.report;
    Ok(PyModes {
        frequencies_hz: PyArray1::from_vec(py, solution.frequencies_hz()).unbind(),
        eigenvalues: PyArray1::from_vec(py, solution.eigenvalues.clone()).unbind(),
        shapes: PyArray2::from_owned_array(py, array).unbind(),
        labels: result.labels.clone(),
        damping_ratios: result.damping_ratios.clone().map(|ratios| PyArray1::from_vec(py, ratios).unbind()),
        residuals: PyArray1::from_vec(py, residuals).unbind(),
        max_relative_residual: report.max_relative_residual,
        max_orthonormality_error: report.max_orthonormality_error,
        method: match report.method {
            MethodUsed::Dense => "dense",
            MethodUsed::Lanczos => "lanczos",
        },
        equations,
        sturm_check: (report.sturm.shift, report.sturm.count_below, report.sturm.computed_below),
    })
}

// ---------------------------------------------------------------------------------------------
// Transits

/// The results of a transit (`hashi.run`).
#[pyclass(module = "hashi", name = "TransitResult")]
struct PyTransitResult {
    scenario: Arc<Scenario>,
    on_disk: bool,
    /// What the mode-shape plots of a run folder need from the prepared bridge (which is not
    /// `Send`, its deck being a `Box<dyn Deck>`, so it cannot be kept in a Python object).
    plot_modes: PlotModes,
    /// The engine's outcome; its times and columns live in the numpy arrays below (moved there
    /// without a copy) and are copied back only to write a folder.
    outcome: RunOutcome,
    time: Py<PyArray1<f64>>,
    histories: Vec<(String, Py<PyArray1<f64>>)>,
}

/// A read-only numpy array owning `values` (no copy).
fn read_only(py: Python<'_>, values: Vec<f64>) -> PyResult<Py<PyArray1<f64>>> {
    let array = PyArray1::from_vec(py, values);
    array.call_method1("setflags", (false,))?;
    Ok(array.unbind())
}

fn json_to_python<'py>(py: Python<'py>, value: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(value).map_err(|error| HashiError::new_err(error.to_string()))?;
    py.import("json")?.call_method1("loads", (text,))
}

#[pymethods]
impl PyTransitResult {
    /// Times of the steps (s); read-only float64 array of shape (steps + 1,).
    #[getter]
    fn time_s(&self, py: Python<'_>) -> Py<PyArray1<f64>> {
        self.time.clone_ref(py)
    }

    /// The histories by column name of `histories.csv` (`midspan`, `midspan_static`, ...; SI
    /// units: m, m/s, m/s², N, N m): read-only float64 arrays of the length of `time_s`.
    #[getter]
    fn histories<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let dict = PyDict::new(py);
        for (name, values) in &self.histories {
            dict.set_item(name, values.clone_ref(py))?;
        }
        Ok(dict)
    }

    /// The summary as a dict, the same as `summary.json` of `hashi run` (outputs with their
    /// extremes, DIF and impact factors, levels; wheels; warnings; the time stepping).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_python(py, &self.outcome.summary)
    }

    /// Per tyre (list of dicts): vehicle, tyre, static load W (N), largest and smallest load
    /// (N), dynamic load coefficient, tension and airborne steps.
    #[getter]
    fn wheels<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_to_python(py, &self.outcome.summary.wheels)
    }

    /// The run's warnings (the time step, tyre tension, ...).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.outcome.summary.warnings.iter().map(ToString::to_string).collect()
    }

    /// Retained modes and highest retained frequency (Hz).
    #[getter]
    fn modes(&self) -> (usize, f64) {
        (self.outcome.summary.modes, self.outcome.summary.highest_mode_hz)
    }

    /// The histories as a pandas DataFrame indexed by `time_s` (needs pandas).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas")?;
        let columns = self.histories(py)?;
        let kwargs = PyDict::new(py);
        let index = pandas.call_method1("Index", (self.time.clone_ref(py),))?;
        index.setattr("name", "time_s")?;
        kwargs.set_item("index", index)?;
        pandas.call_method("DataFrame", (columns,), Some(&kwargs))
    }

    /// Writes the folder `hashi run --out DIR` writes: histories.csv, summary.json, inputs/
    /// (the scenario file, when it came from one) and, with `plots`, plots/ (PNG and SVG, with
    /// the first 4 mode shapes). What an earlier run left there is replaced.
    #[pyo3(signature = (directory, plots = true))]
    fn write(&mut self, py: Python<'_>, directory: PathBuf, plots: bool) -> PyResult<()> {
        self.outcome.times = self.time.bind(py).to_vec()?;
        let mut columns = Vec::with_capacity(self.histories.len());
        for (name, values) in &self.histories {
            columns.push((name.clone(), values.bind(py).to_vec()?));
        }
        self.outcome.columns = columns;
        let (outcome, scenario, modes, on_disk) = (&self.outcome, &self.scenario, &self.plot_modes, self.on_disk);
        let written = py.detach(|| write_run(&directory, outcome, scenario, modes, on_disk, plots));
        self.outcome.times = Vec::new();
        self.outcome.columns = Vec::new();
        written.map_err(os_error)
    }

    fn __repr__(&self) -> String {
        let summary = &self.outcome.summary;
        format!(
            "TransitResult({:?}: {} modes, {} steps of {:.3e} s, outputs {:?})",
            summary.title,
            summary.modes,
            summary.steps,
            summary.time_step_s,
            summary.outputs.keys().collect::<Vec<_>>()
        )
    }
}

/// Mode shapes drawn into a run's plots, as `hashi run` does.
const MODE_PLOTS: usize = 4;

/// The first [`MODE_PLOTS`] modes of a prepared bridge, labelled, for a run folder's plots.
struct PlotModes {
    dofs: hashi_engine::core::fem::DofMap,
    modes: hashi_engine::core::eigen::EigenSolution,
    labels: Vec<String>,
}

impl PlotModes {
    fn new(bridge: PreparedBridge) -> PlotModes {
        let count = bridge.modes.count().min(MODE_PLOTS);
        let labels = hashi_engine::core::modal::label_modes(&bridge.system, bridge.modes.shapes.as_ref(), count)
            .iter()
            .map(ToString::to_string)
            .collect();
        PlotModes { dofs: bridge.system.dofs, modes: bridge.modes, labels }
    }
}

fn write_run(
    directory: &Path,
    outcome: &RunOutcome,
    scenario: &Scenario,
    plot_modes: &PlotModes,
    on_disk: bool,
    plots: bool,
) -> Result<(), WriteError> {
    let _lock = hashi_output::output_folder::FolderLock::acquire(directory)?;
    let inputs: Vec<&Path> = if on_disk { vec![scenario.path.as_path()] } else { Vec::new() };
    hashi_output::run_folder::write_run_folder(directory, outcome, &inputs, plots)?;
    if plots {
        let modes = &plot_modes.modes;
        hashi_output::plots::write_mode_shape_plots(
            &scenario.bridge,
            &plot_modes.dofs,
            modes.shapes.as_ref(),
            &modes.frequencies_hz(),
            &plot_modes.labels,
            plot_modes.labels.len(),
            &directory.join("plots"),
            &[hashi_output::plots::PlotFormat::Png, hashi_output::plots::PlotFormat::Svg],
        )?;
    }
    Ok(())
}

/// Runs the scenario's transit as `hashi run` does (the same engine calls: the bridge prepared,
/// then the transit) and returns its results. `progress(phase, done, total)` is called about
/// every 0.1 s (`phase`: `assembly`, `eigen_analysis`, `static_solutions`, `transit`); Ctrl-C
/// stops the run (KeyboardInterrupt). The GIL is released meanwhile.
#[pyfunction]
#[pyo3(signature = (scenario, progress = None))]
fn run(py: Python<'_>, scenario: &PyScenario, progress: Option<Py<PyAny>>) -> PyResult<PyTransitResult> {
    let inner = scenario.inner.clone();
    let mut observer = PyObserver::new(progress);
    let result = py.detach(|| -> Result<(PlotModes, RunOutcome), RunError> {
        let bridge = prepare_bridge_observed(&inner, &mut observer)?;
        let outcome = run_transit(&bridge, &inner, &mut observer)?;
        Ok((PlotModes::new(bridge), outcome))
    });
    if result.is_ok()
        && let Some(error) = observer.error.take()
    {
        return Err(error);
    }
    let (plot_modes, mut outcome) = result.map_err(|error| run_error(py, error, &inner.path, observer.error.take()))?;
    let time = read_only(py, std::mem::take(&mut outcome.times))?;
    let mut histories = Vec::with_capacity(outcome.columns.len());
    for (name, values) in std::mem::take(&mut outcome.columns) {
        histories.push((name, read_only(py, values)?));
    }
    Ok(PyTransitResult { scenario: inner, on_disk: scenario.on_disk, plot_modes, outcome, time, histories })
}

// ---------------------------------------------------------------------------------------------
// Spectra

/// The spectrum and levels of a signal (`hashi.spectrum`), as `hashi spectrum` computes them.
#[pyclass(module = "hashi", name = "Spectrum", frozen)]
struct PySpectrum {
    /// Bin frequencies of the periodogram (Hz).
    #[pyo3(get)]
    frequencies_hz: Py<PyArray1<f64>>,
    /// Power spectral density (signal unit² / Hz; (m/s²)²/Hz for an acceleration).
    #[pyo3(get)]
    psd: Py<PyArray1<f64>>,
    /// Bin width (Hz).
    #[pyo3(get)]
    resolution_hz: f64,
    /// Frequency of the largest PSD bin (Hz), or None.
    #[pyo3(get)]
    dominant_frequency_hz: Option<f64>,
    /// RMS of the (weighted) signal, mean removed, from the PSD.
    #[pyo3(get)]
    rms: f64,
    /// Vibration level VL = 20 log10(rms / 1e-5) (dB re 1e-5 m/s²).
    #[pyo3(get)]
    vl_db: f64,
    /// Overall level of the non-empty 1/3-octave bands (dB).
    #[pyo3(get)]
    oal_db: f64,
    /// Centre frequencies of the 1/3-octave bands 1-100 Hz (Hz).
    #[pyo3(get)]
    band_centres_hz: Py<PyArray1<f64>>,
    /// RMS in each band (signal unit).
    #[pyo3(get)]
    band_rms: Py<PyArray1<f64>>,
    /// Level of each band VAL (dB re 1e-5; NaN for an empty band).
    #[pyo3(get)]
    band_levels_db: Py<PyArray1<f64>>,
    /// The weighting applied: `none`, `wk` or `wd`.
    #[pyo3(get)]
    weighting: String,
}

#[pymethods]
impl PySpectrum {
    fn __repr__(&self) -> String {
        format!(
            "Spectrum(weighting={:?}, rms={:.6e}, vl_db={:.2}, oal_db={:.2}, dominant_frequency_hz={:?})",
            self.weighting, self.rms, self.vl_db, self.oal_db, self.dominant_frequency_hz
        )
    }
}

/// The periodogram, RMS, vibration level VL and 1/3-octave band levels (1-100 Hz) with their
/// overall level OAL of `signal` (a 1-D sequence of floats; an acceleration in m/s² for the
/// levels to be dB re 1e-5 m/s²) sampled every `dt` seconds, optionally weighted (`none`, `wk`:
/// ISO 2631-1 vertical, `wd`: horizontal, `jis_vertical`: JIS C 1510 vertical characteristic).
/// The same numbers as `hashi spectrum`.
#[pyfunction]
#[pyo3(signature = (signal, dt, weighting = "none"))]
fn spectrum(py: Python<'_>, signal: Vec<f64>, dt: f64, weighting: &str) -> PyResult<PySpectrum> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(PyValueError::new_err("dt must be a positive time step in s"));
    }
    let kind = FrequencyWeighting::from_name(weighting).ok_or_else(|| {
        PyValueError::new_err(format!("weighting `{weighting}`: expected `none`, `wk`, `wd` or `jis_vertical`"))
    })?;
    let fs = 1.0 / dt;
    let analysed = py.detach(|| analyse_signal(&signal, fs, kind)).map_err(|e| SolverError::new_err(e.to_string()))?;
    let (spectrum, bands) = (analysed.spectrum, analysed.bands);
    Ok(PySpectrum {
        dominant_frequency_hz: analysed.dominant_frequency_hz,
        resolution_hz: spectrum.resolution_hz,
        rms: analysed.rms,
        vl_db: analysed.vl_db,
        oal_db: analysed.oal_db,
        band_centres_hz: PyArray1::from_vec(py, bands.iter().map(|b| b.centre_hz).collect()).unbind(),
        band_rms: PyArray1::from_vec(py, bands.iter().map(|b| b.rms).collect()).unbind(),
        band_levels_db: PyArray1::from_vec(
            py,
            bands.iter().map(|b| if b.rms > 0.0 { b.level_db } else { f64::NAN }).collect(),
        )
        .unbind(),
        frequencies_hz: PyArray1::from_vec(py, spectrum.frequencies_hz).unbind(),
        psd: PyArray1::from_vec(py, spectrum.density).unbind(),
        weighting: weighting.to_string(),
    })
}

// ---------------------------------------------------------------------------------------------
// Vehicles

/// A vehicle on its own (`hashi.vehicle`), as `hashi vehicle` describes it: its DOFs, tyres and
/// static tyre loads, and its modes on a rigid road (tyre springs and dampers to the ground).
#[pyclass(module = "hashi", name = "Vehicle", frozen)]
struct PyVehicle {
    /// The vehicle's name.
    #[pyo3(get)]
    name: String,
    /// Its description (may be empty).
    #[pyo3(get)]
    description: String,
    /// Names of the DOFs (bounce in m, roll and pitch in rad), the rows of the matrices.
    #[pyo3(get)]
    dofs: Vec<String>,
    /// Names of the tyres (wheel positions).
    #[pyo3(get)]
    tyres: Vec<String>,
    /// Static load of each tyre (N, compression positive), float64 array.
    #[pyo3(get)]
    static_loads_n: Py<PyArray1<f64>>,
    /// Gross weight (N).
    #[pyo3(get)]
    gross_weight_n: f64,
    /// Undamped natural frequencies on a rigid road (Hz), ascending, float64 array.
    #[pyo3(get)]
    frequencies_hz: Py<PyArray1<f64>>,
    /// Each mode's damping ratio (dimensionless), float64 array.
    #[pyo3(get)]
    damping_ratios: Py<PyArray1<f64>>,
    /// Each mode's damped natural frequency (Hz; 0 when overdamped), float64 array.
    #[pyo3(get)]
    damped_frequencies_hz: Py<PyArray1<f64>>,
    /// Each mode's motion in words (`bounce`, `pitch`, `front axle hop`, ...).
    #[pyo3(get)]
    mode_labels: Vec<String>,
    /// Mass matrix M (kg, kg m² on rotations) over `dofs`, float64 array (dofs, dofs).
    #[pyo3(get)]
    mass: Py<PyArray2<f64>>,
    /// Stiffness on a rigid road K_v + Σ k_j g_j g_jᵀ (N/m, N m/rad), suspensions and tyres,
    /// float64 array (dofs, dofs): the matrix of the modes.
    #[pyo3(get)]
    stiffness: Py<PyArray2<f64>>,
    /// Damping on a rigid road C_v + Σ c_j g_j g_jᵀ (N s/m, N m s/rad), float64 array
    /// (dofs, dofs).
    #[pyo3(get)]
    damping: Py<PyArray2<f64>>,
}

#[pymethods]
impl PyVehicle {
    fn __repr__(&self, py: Python<'_>) -> String {
        let frequencies: Vec<f64> = self.frequencies_hz.bind(py).to_vec().unwrap_or_default();
        let shown: Vec<String> = frequencies.iter().map(|f| format!("{f:.3}")).collect();
        format!("Vehicle({:?}, {} DOFs, {} Hz)", self.name, self.dofs.len(), shown.join(", "))
    }
}

/// A (rows, columns) float64 array of `value(i, j)`.
fn matrix(py: Python<'_>, rows: usize, columns: usize, value: impl Fn(usize, usize) -> f64) -> Py<PyArray2<f64>> {
    let array = numpy::ndarray::Array2::from_shape_fn((rows, columns), |(i, j)| value(i, j));
    PyArray2::from_owned_array(py, array).unbind()
}

/// A vehicle from a preset name (`hashi vehicle --list`, the names scenarios use in
/// `model = { kind = "preset", name = ... }`, e.g. `kim2003-veh-ex`) or a vehicle file (TOML;
/// str or os.PathLike): its DOFs, tyres and static tyre loads (N), and its natural frequencies
/// (Hz), damping ratios and mode labels on a rigid road, with M, K and C as numpy arrays; the
/// numbers `hashi vehicle --json` prints. Raises `hashi.InputError` for a bad file, ValueError
/// for a name that is neither a preset nor a file, `hashi.ModelError` when the vehicle cannot
/// be analysed.
#[pyfunction]
fn vehicle(py: Python<'_>, preset_or_path: &Bound<'_, PyAny>) -> PyResult<PyVehicle> {
    let name: Option<String> = preset_or_path.extract().ok();
    let path: PathBuf = preset_or_path.extract()?;
    let is_preset = name.as_deref().is_some_and(|name| PRESETS.iter().any(|preset| preset.name == name));
    let source = match &name {
        Some(name) if is_preset => VehicleSource::Preset(name),
        Some(name) if !path.exists() => {
            let known: Vec<&str> = PRESETS.iter().map(|preset| preset.name).collect();
            return Err(PyValueError::new_err(format!(
                "`{name}` is neither a preset nor a file; presets: {}",
                known.join(", ")
            )));
        }
        _ => VehicleSource::File(&path),
    };
    let described = py.detach(|| describe_vehicle(source)).map_err(|error| match error {
        VehicleDescribeError::Input(error) => input_error(py, &error),
        VehicleDescribeError::Preset(error) => PyValueError::new_err(error.to_string()),
        error @ VehicleDescribeError::Analysis { .. } => ModelError::new_err(error.to_string()),
    })?;
    let VehicleDescription { vehicle, assembled, modes } = described;
    let (n, stiffness, damping) =
        (assembled.dof_count(), assembled.rigid_road_stiffness(), assembled.rigid_road_damping());
    Ok(PyVehicle {
        name: vehicle.name.clone(),
        description: vehicle.description.clone(),
        dofs: assembled.dofs.iter().map(|dof| dof.name.clone()).collect(),
        tyres: assembled.tyres.iter().map(|tyre| tyre.name.clone()).collect(),
        static_loads_n: PyArray1::from_vec(py, assembled.static_wheel_loads_n()).unbind(),
        gross_weight_n: assembled.gross_weight_n,
        frequencies_hz: PyArray1::from_vec(py, modes.frequencies_hz.clone()).unbind(),
        damping_ratios: PyArray1::from_vec(py, modes.damping_ratios.clone()).unbind(),
        damped_frequencies_hz: PyArray1::from_vec(py, modes.damped_frequencies_hz.clone()).unbind(),
        mode_labels: modes.labels.iter().map(|label| label.text.clone()).collect(),
        mass: matrix(py, n, n, |i, j| assembled.mass[(i, j)]),
        stiffness: matrix(py, n, n, |i, j| stiffness[(i, j)]),
        damping: matrix(py, n, n, |i, j| damping[(i, j)]),
    })
}

// ---------------------------------------------------------------------------------------------
// Road profiles (the native half of `hashi.road`)

/// A generated profile as numpy arrays: x (m) and the tracks (m), shape (2, samples).
type GeneratedProfile<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray2<f64>>);

/// `hashi.road.generate`'s native call: (x (m), tracks (m) as a (2, samples) array).
#[pyfunction]
#[pyo3(signature = (iso_class, power_law, length_m, spacing_m, seed, tracks))]
fn road_generate<'py>(
    py: Python<'py>,
    iso_class: Option<&str>,
    power_law: Option<(f64, f64, f64)>,
    length_m: f64,
    spacing_m: f64,
    seed: u64,
    tracks: &str,
) -> PyResult<GeneratedProfile<'py>> {
    let spectrum = match (iso_class, power_law) {
        (Some(letter), None) => {
            let class = IsoClass::ALL
                .into_iter()
                .find(|class| class.letter().to_string().eq_ignore_ascii_case(letter))
                .ok_or_else(|| PyValueError::new_err(format!("iso_class `{letter}`: expected A to H")))?;
            ProfileSpectrum::Iso(class)
        }
        (None, Some((alpha_cm2_per_cycle_per_m, beta_cycles_per_m, exponent))) => {
            ProfileSpectrum::PowerLaw { alpha_cm2_per_cycle_per_m, beta_cycles_per_m, exponent }
        }
        _ => return Err(PyValueError::new_err("give iso_class or power_law, not both")),
    };
    let tracks = match tracks {
        "independent" => TrackCorrelation::Independent,
        "identical" => TrackCorrelation::Identical,
        other => {
            return Err(PyValueError::new_err(format!("tracks `{other}`: expected `independent` or `identical`")));
        }
    };
    let request = GenerateRequest { spectrum, length_m, spacing_m, seed, tracks };
    let profile =
        py.detach(|| hashi_engine::road::generate(&request)).map_err(|e| PyValueError::new_err(e.to_string()))?;
    let x: Vec<f64> = (0..profile.sample_count()).map(|index| profile.x_m(index)).collect();
    let elevations = profile.tracks();
    let array =
        numpy::ndarray::Array2::from_shape_fn((elevations.len(), profile.sample_count()), |(t, i)| elevations[t][i]);
    Ok((PyArray1::from_vec(py, x), PyArray2::from_owned_array(py, array)))
}

/// `hashi.road.analyse`'s native call: (samples, spacing (m), per track a dict).
#[pyfunction]
fn road_analyse<'py>(
    py: Python<'py>,
    x_m: PyReadonlyArray1<'py, f64>,
    tracks: Vec<(String, PyReadonlyArray1<'py, f64>)>,
    spacing_m: f64,
    max_gap_m: f64,
) -> PyResult<(usize, f64, Bound<'py, PyAny>)> {
    let x_m = x_m.as_array().to_vec();
    let tracks: Vec<(String, Vec<f64>)> =
        tracks.into_iter().map(|(name, values)| (name, values.as_array().to_vec())).collect();
    let analysis = py
        .detach(|| analyse_samples(x_m, tracks, spacing_m, max_gap_m))
        .map_err(|e| PyValueError::new_err(e.to_string()))?;
    Ok((analysis.samples, analysis.spacing_m, json_to_python(py, &analysis.tracks)?))
}

// ---------------------------------------------------------------------------------------------
// Monte Carlo studies

/// A validated Monte Carlo study (a TOML file of `hashi mcs`).
#[pyclass(module = "hashi", name = "Study", frozen)]
struct PyStudy {
    inner: Arc<Study>,
    /// The study file, absolute (shard tasks load it again on the workers).
    path: PathBuf,
}

/// The jobs `range` of a study run on `threads` worker threads (None or 0: one per core), the
/// rows of `samples.csv` in job order (without the header).
fn run_jobs(
    py: Python<'_>,
    study: &Study,
    range: std::ops::Range<u64>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
    with_design: bool,
) -> PyResult<(String, Option<StudyDesignEffects>)> {
    if range.is_empty() && !(with_design && study.design_loads.is_some()) {
        return Ok((String::new(), None));
    }
    let mut observer = PyObserver::new(progress);
    // The engine's own run (the same as `hashi mcs`): rows in job order, `Samples` progress;
    // the design effects (when asked for) before the jobs, as `hashi mcs` computes them.
    let outcome = py.detach(|| -> Result<(String, Option<StudyDesignEffects>), JobsFailure> {
        let bridge = prepare_bridge_observed(&study.scenario, &mut observer).map_err(JobsFailure::Run)?;
        let design = if with_design {
            study.design_effects_observed(&bridge, &mut observer).map_err(JobsFailure::Study)?
        } else {
            None
        };
        if range.is_empty() {
            return Ok((String::new(), design));
        }
        let mut rows = String::new();
        let result = study.run_rows(&bridge, range, 0, threads.unwrap_or(0), &mut observer, |_, row| {
            rows.push_str(&row);
            Ok::<(), std::convert::Infallible>(())
        });
        match result {
            Ok(report) if report.stopped => Err(JobsFailure::Run(RunError::Cancelled { phase: Phase::Samples })),
            Ok(_) => Ok((rows, design)),
            Err(RunnerError::Job { error, .. }) => Err(JobsFailure::Study(error)),
            Err(RunnerError::Sink { error, .. }) => match error {},
            Err(error @ RunnerError::ThreadPool { .. }) => Err(JobsFailure::Pool(error.to_string())),
        }
    });
    // A Ctrl-C (or a failing callback) seen at the last report, when every row was already
    // delivered, must not be lost: it is raised even though the rows are complete.
    if outcome.is_ok()
        && let Some(error) = observer.error.take()
    {
        return Err(error);
    }
    outcome.map_err(|error| jobs_error(py, study, error, observer.error.take()))
}

/// The exception of a study's jobs that did not all run.
fn jobs_error(py: Python<'_>, study: &Study, error: JobsFailure, cancel: Option<PyErr>) -> PyErr {
    match error {
        JobsFailure::Study(error) => study_error(py, error, &study.path, cancel),
        JobsFailure::Run(error) => run_error(py, error, &study.scenario.path, cancel),
        JobsFailure::Pool(message) => SolverError::new_err(message),
    }
}

/// Why a study could not be resumed in its folder.
enum ResumeFailure {
    /// The jobs (or the bridge's preparation) failed.
    Jobs(JobsFailure),
    /// The folder is not this study's, or its rows are refused (the message).
    Refused(String),
    /// A file could not be read or written.
    Io(WriteError),
}

/// A failed read or write as a [`ResumeFailure`].
fn io_failure(error: impl Into<WriteError>) -> ResumeFailure {
    ResumeFailure::Io(error.into())
}

/// Continues the study in `directory` as `hashi mcs --resume --out DIR` does: the folder
/// locked for the whole call; shard.json must be this study's (the fingerprint) and of the
/// whole study; the kept rows of samples.csv are checked (`check_rows`), three of them run
/// again (`rows_to_recompute`, `recompute_rows`), a torn last line dropped; the remaining jobs'
/// rows are appended as they finish; then the summary, tables and plots are written. A folder
/// without samples.csv starts afresh. Returns the whole samples.csv text.
fn resume_study(
    study: &Study,
    directory: &Path,
    threads: usize,
    plots: bool,
    observer: &mut PyObserver,
) -> Result<(String, Option<StudyDesignEffects>), ResumeFailure> {
    use hashi_output::study_folder::write_study_results;
    use hashi_output::study_run::{Existing, StudyFolder, StudyRunError};
    let failure = |error: StudyRunError| match error {
        StudyRunError::Prepare { source, .. } => ResumeFailure::Jobs(JobsFailure::Run(*source)),
        StudyRunError::Job { source, .. } | StudyRunError::DesignLoads { source, .. } => {
            ResumeFailure::Jobs(JobsFailure::Study(source))
        }
        StudyRunError::Threads(message) => ResumeFailure::Jobs(JobsFailure::Pool(message)),
        StudyRunError::Cancelled { .. } => {
            ResumeFailure::Jobs(JobsFailure::Run(RunError::Cancelled { phase: Phase::Samples }))
        }
        error @ (StudyRunError::Io { .. } | StudyRunError::Lock(_) | StudyRunError::Clear(_)) => io_failure(error),
        refused => ResumeFailure::Refused(refused.to_string()),
    };
    let mut folder = StudyFolder::claim(directory, study, Shard::WHOLE, Existing::Resume, observer).map_err(failure)?;
    folder.run_remaining(study, |_| threads, observer).map_err(failure)?;
    let design = folder.design_effects(study, observer).map_err(failure)?;
    let text = folder.rows().map_err(failure)?;
    write_study_results(directory, study, &text, design.as_ref(), plots).map_err(io_failure)?;
    Ok((text, design))
}

/// Why a study's jobs did not all run.
enum JobsFailure {
    /// A job failed.
    Study(StudyError),
    /// The bridge's preparation failed, or the run was cancelled.
    Run(RunError),
    /// The worker threads could not be started.
    Pool(String),
}

#[pymethods]
impl PyStudy {
    /// Reads and validates a study file and its scenario; raises `hashi.InputError` with the
    /// location.
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<PyStudy> {
        let study = py.detach(|| load_study(&path)).map_err(|error| input_error(py, &error))?;
        let path = std::fs::canonicalize(&path).unwrap_or(path);
        Ok(PyStudy { inner: Arc::new(study), path })
    }

    /// The study file (absolute).
    #[getter]
    fn path(&self) -> PathBuf {
        self.path.clone()
    }

    /// The study's title.
    #[getter]
    fn title(&self) -> String {
        self.inner.title.clone()
    }

    /// Jobs of the study: samples × variants.
    #[getter]
    fn job_count(&self) -> u64 {
        self.inner.job_count()
    }

    /// The fingerprint of everything the rows depend on (16 hex digits, as in shard.json).
    #[getter]
    fn fingerprint(&self) -> String {
        format!("{:016x}", self.inner.fingerprint)
    }

    /// The header line of `samples.csv` (with its line break).
    fn csv_header(&self) -> String {
        self.inner.csv_header()
    }

    /// Runs every job of the study on `threads` worker threads (default: one per core; the
    /// rows do not depend on it) and returns the `StudyResult`, whose samples.csv is the one
    /// `hashi mcs` writes. `progress(phase, done, total)` is called about every 0.1 s; Ctrl-C
    /// stops the study (KeyboardInterrupt). The GIL is released meanwhile.
    ///
    /// With `resume_dir`, continues the study folder `hashi mcs --out DIR` (or
    /// `StudyResult.write(DIR)`) wrote, as `hashi mcs --resume` does: shard.json must be this
    /// study's as it is now (its fingerprint) and of the whole study, the kept rows are checked
    /// (header, sample, variant and inputs; the first, last and one other row are run again and
    /// must be byte for byte the same), a torn last line is dropped, and the remaining rows are
    /// appended to samples.csv as the jobs finish (a kill loses none); then the summary, the
    /// tables and, with `plots`, the plots are written. A folder without samples.csv starts
    /// afresh. Refused rows or folders raise `hashi.HashiError`.
    #[pyo3(signature = (threads = None, progress = None, resume_dir = None, plots = true))]
    fn run(
        &self,
        py: Python<'_>,
        threads: Option<usize>,
        progress: Option<Py<PyAny>>,
        resume_dir: Option<PathBuf>,
        plots: bool,
    ) -> PyResult<PyStudyResult> {
        let Some(directory) = resume_dir else {
            let (rows, design) = run_jobs(py, &self.inner, 0..self.inner.job_count(), threads, progress, true)?;
            let text = self.inner.csv_header() + &rows;
            return Ok(PyStudyResult { study: self.inner.clone(), text, design });
        };
        let mut observer = PyObserver::new(progress);
        let study = &self.inner;
        let outcome = py.detach(|| resume_study(study, &directory, threads.unwrap_or(0), plots, &mut observer));
        if outcome.is_ok()
            && let Some(error) = observer.error.take()
        {
            return Err(error);
        }
        let (text, design) = outcome.map_err(|error| match error {
            ResumeFailure::Jobs(error) => jobs_error(py, study, error, observer.error.take()),
            ResumeFailure::Refused(message) => HashiError::new_err(message),
            ResumeFailure::Io(error) => os_error(error),
        })?;
        Ok(PyStudyResult { study: self.inner.clone(), text, design })
    }

    /// Runs shard `index` of `count` (1-based; the jobs `hashi mcs --shard index/count` runs)
    /// and returns (fingerprint, samples_text): the shard's samples.csv with its header.
    #[pyo3(signature = (index, count, threads = None, progress = None))]
    fn run_shard(
        &self,
        py: Python<'_>,
        index: u64,
        count: u64,
        threads: Option<usize>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<(String, String)> {
        if count == 0 || index == 0 || index > count {
            return Err(PyValueError::new_err(format!("shard {index}/{count}: expected 1 <= index <= count")));
        }
        let jobs = Shard { index, count }.jobs(self.inner.job_count());
        let (rows, _) = run_jobs(py, &self.inner, jobs, threads, progress, false)?;
        Ok((self.fingerprint(), self.inner.csv_header() + &rows))
    }

    /// The study split into `count` picklable shard tasks (`hashi.ShardTask`, jobs as
    /// `hashi mcs --shard i/count` splits them); call each (anywhere the study's files are
    /// at the same path) and combine their results with `Study.merge`.
    #[pyo3(signature = (count, threads = 1))]
    fn shards<'py>(&self, py: Python<'py>, count: u64, threads: Option<usize>) -> PyResult<Bound<'py, PyList>> {
        if count == 0 {
            return Err(PyValueError::new_err("count must be at least 1"));
        }
        let task = py.import("hashi")?.getattr("ShardTask")?;
        let path = self.path.display().to_string();
        let tasks =
            (1..=count).map(|index| task.call1((path.clone(), index, count, threads))).collect::<PyResult<Vec<_>>>()?;
        PyList::new(py, tasks)
    }

    /// Combines the results of every shard of one study (`hashi.ShardResult`, in any order) as
    /// `hashi mcs merge` does: they must be of this study as it is now (the fingerprint), of
    /// one split, each shard once and complete.
    #[staticmethod]
    fn merge(py: Python<'_>, results: Vec<Bound<'_, PyAny>>) -> PyResult<PyStudyResult> {
        let Some(first) = results.first() else {
            return Err(PyValueError::new_err("merge needs the results of every shard"));
        };
        let path: PathBuf = first.getattr("study_path")?.extract()?;
        let study = py.detach(|| load_study(&path)).map_err(|error| input_error(py, &error))?;
        let fingerprint = format!("{:016x}", study.fingerprint);
        let count: u64 = first.getattr("count")?.extract()?;
        let mut parts: Vec<(u64, String)> = Vec::new();
        for result in &results {
            let found: String = result.getattr("fingerprint")?.extract()?;
            let index: u64 = result.getattr("index")?.extract()?;
            if found != fingerprint {
                return Err(HashiError::new_err(format!(
                    "shard {index} is not a shard of {} as it is now (fingerprint {found}, expected {fingerprint})",
                    path.display()
                )));
            }
            if result.getattr("count")?.extract::<u64>()? != count {
                return Err(HashiError::new_err(format!("shard {index} is of another split than {count} shards")));
            }
            let text: String = result.getattr("samples_text")?.extract()?;
            parts.push((index, text));
        }
        let merged = study.merge_shard_rows(count, &parts).map_err(|error| HashiError::new_err(error.to_string()))?;
        // A study with [design_loads]: its design effects on the bridge, prepared here once.
        let (_, design) = run_jobs(py, &study, 0..0, None, None, true)?;
        Ok(PyStudyResult { study: Arc::new(study), text: merged, design })
    }

    fn __repr__(&self) -> String {
        format!(
            "Study({:?}, {} samples x {} variants)",
            self.path.display().to_string(),
            self.inner.samples,
            self.inner.variants.len()
        )
    }
}

/// The results of a Monte Carlo study: its `samples.csv` and what is computed from it.
#[pyclass(module = "hashi", name = "StudyResult", frozen)]
struct PyStudyResult {
    study: Arc<Study>,
    text: String,
    /// The study's design effects (`None` without `[design_loads]`).
    design: Option<StudyDesignEffects>,
}

#[pymethods]
impl PyStudyResult {
    /// The text of `samples.csv`, byte for byte what `hashi mcs` writes.
    fn csv(&self) -> String {
        self.text.clone()
    }

    /// Rows (jobs) of the study.
    fn __len__(&self) -> usize {
        self.text.lines().count().saturating_sub(1)
    }

    /// The columns of `samples.csv` by name: `sample` (int64), `variant` (list of str), road
    /// seeds (uint64, or a list with None where a variant does not use it), every other column
    /// float64 (NaN for an empty field). Units: those of the targets (km/h, m, -), DIF and
    /// impact factors dimensionless, extremes in m, DLC dimensionless.
    #[getter]
    fn samples<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        // Split by the `csv` crate: a variant's name may hold a comma or a quote (quoted).
        let (header_fields, row_fields) = hashi_engine::study::table_fields(&self.text);
        let header: Vec<&str> = header_fields.iter().map(String::as_str).collect();
        let rows: Vec<Vec<&str>> = row_fields.iter().map(|row| row.iter().map(String::as_str).collect()).collect();
        let seeds: Vec<&str> = self
            .study
            .variables
            .iter()
            .filter(|variable| variable.distribution.is_none())
            .map(|variable| variable.name.as_str())
            .collect();
        let dict = PyDict::new(py);
        for (column, name) in header.iter().enumerate() {
            let fields = rows.iter().map(|row| row.get(column).copied().unwrap_or(""));
            if *name == "variant" {
                dict.set_item(name, fields.collect::<Vec<_>>())?;
            } else if *name == "sample" {
                let values: Vec<i64> = fields.map(|field| field.parse().unwrap_or(-1)).collect();
                dict.set_item(name, PyArray1::from_vec(py, values))?;
            } else if seeds.contains(name) {
                let values: Vec<Option<u64>> = fields.map(|field| field.parse().ok()).collect();
                if values.iter().all(Option::is_some) {
                    dict.set_item(name, PyArray1::from_vec(py, values.into_iter().flatten().collect()))?;
                } else {
                    dict.set_item(name, values)?;
                }
            } else {
                let values: Vec<f64> = fields.map(|field| field.parse().unwrap_or(f64::NAN)).collect();
                dict.set_item(name, PyArray1::from_vec(py, values))?;
            }
        }
        Ok(dict)
    }

    /// The summary as a dict, the same as `summary.json` of `hashi mcs` (per variant and output
    /// the statistics, fits, code exceedance probabilities and reliability indices).
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let summary = self
            .study
            .summarize(&self.text, self.design.as_ref())
            .map_err(|error| HashiError::new_err(error.to_string()))?;
        json_to_python(py, &summary)
    }

    /// The samples as a pandas DataFrame (needs pandas), read from `csv()`.
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let pandas = py.import("pandas")?;
        let buffer = py.import("io")?.call_method1("StringIO", (self.text.clone(),))?;
        pandas.call_method1("read_csv", (buffer,))
    }

    /// Writes the folder `hashi mcs --out DIR` writes for a whole study: samples.csv,
    /// shard.json, summary.json, convergence.csv, probability_papers.csv, inputs/ and, with
    /// `plots`, plots/. What an earlier study left there is replaced.
    #[pyo3(signature = (directory, plots = true))]
    fn write(&self, py: Python<'_>, directory: PathBuf, plots: bool) -> PyResult<()> {
        py.detach(|| write_study(&directory, &self.study, &self.text, self.design.as_ref(), plots)).map_err(os_error)
    }

    fn __repr__(&self) -> String {
        format!("StudyResult({:?}, {} rows)", self.study.title, self.__len__())
    }
}

/// Why a result folder could not be written: the writer's own typed error, boxed (the lock,
/// the run or study folder, a plot, a file), shown to Python as an `OSError` with its message.
type WriteError = Box<dyn std::error::Error + Send + Sync>;

/// A file that could not be written, with its path.
fn cannot_write(path: &Path, error: std::io::Error) -> WriteError {
    Box::new(std::io::Error::new(error.kind(), format!("cannot write {}: {error}", path.display())))
}

fn write_study(
    directory: &Path,
    study: &Study,
    text: &str,
    design: Option<&StudyDesignEffects>,
    plots: bool,
) -> Result<(), WriteError> {
    use hashi_output::study_folder::{STUDY_OWNED, shard_record, write_study_results};
    use hashi_output::writers::write_atomically;
    let _lock = hashi_output::output_folder::FolderLock::acquire(directory)?;
    hashi_output::output_folder::clear_owned(directory, &STUDY_OWNED)?;
    let path = directory.join("samples.csv");
    write_atomically(&path, text.as_bytes()).map_err(|error| cannot_write(&path, error))?;
    let record = shard_record(study, Shard::WHOLE);
    let path = directory.join("shard.json");
    let rendered = serde_json::to_string_pretty(&record)?;
    write_atomically(&path, rendered.as_bytes()).map_err(|error| cannot_write(&path, error))?;
    write_study_results(directory, study, text, design, plots)?;
    Ok(())
}

// ---------------------------------------------------------------------------------------------
// The module

/// Hashi's engine: scenarios, modes, transits, spectra and Monte Carlo studies.
#[pymodule]
fn _hashi(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("HashiError", py.get_type::<HashiError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("ModelError", py.get_type::<ModelError>())?;
    m.add("SolverError", py.get_type::<SolverError>())?;
    m.add_class::<PyScenario>()?;
    m.add_class::<PyModel>()?;
    m.add_class::<PyModes>()?;
    m.add_class::<PyTransitResult>()?;
    m.add_class::<PySpectrum>()?;
    m.add_class::<PyStudy>()?;
    m.add_class::<PyStudyResult>()?;
    m.add_class::<PyVehicle>()?;
    m.add_function(wrap_pyfunction!(modes, m)?)?;
    m.add_function(wrap_pyfunction!(vehicle, m)?)?;
    m.add_function(wrap_pyfunction!(road_generate, m)?)?;
    m.add_function(wrap_pyfunction!(road_analyse, m)?)?;
    m.add_function(wrap_pyfunction!(run, m)?)?;
    m.add_function(wrap_pyfunction!(spectrum, m)?)?;
    Ok(())
}
