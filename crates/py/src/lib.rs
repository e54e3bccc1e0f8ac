//! `afsmc._native`: the project's Rust master and study runner for Python.
//!
//! - `simulate(system=None, *, plant=None, controller=None, torque=False,
//!   params=None, start=None, stop=None, step=1e-3, order="gauss-seidel",
//!   record=None)` runs a loop in the Rust master (as `afsmc simulate`) and
//!   returns a dict of numpy arrays: `time` and one per recorded column.
//! - `Study(spec_path)` or `Study.from_text(text, base, files=None)`: a
//!   checked study spec (as `afsmc sweep`'s); `run(indices)` runs those
//!   runs in this process and returns their rows as tuples `(run, values,
//!   status, metrics or None, wall_s)`; `write(out_dir, rows)` writes
//!   runs.csv, summary.md and the plots from rows gathered anywhere. The
//!   Dask executor (`python -m afsmc.sweep`) is these calls on workers.
//! - `Tuner(spec_path)` or `Tuner.from_text(text, base, files=None)`: a
//!   checked tuning spec (as `afsmc tune`'s) and the search's state.
//!   `next_jobs()` gives the next batch of loop runs as tuples `(eval, set,
//!   run, values)`, set `"training"` or `"heldout"` (empty when done);
//!   `run(jobs)` runs jobs in this process and returns outcomes `(eval,
//!   set, run, status, measures or None, wall_s)`, measures the 8 metrics
//!   of runs.csv then `u_tv`; `tell(outcomes)` moves the search on (any
//!   order); `write(out_dir)` writes history.csv, best.toml, heldout.md
//!   and convergence.png. The Dask executor (`python -m afsmc.tune`) runs
//!   `run` on workers and the rest on the client.
//!
//! The runs release the GIL, so threads of one worker run in parallel.

use std::path::{Path, PathBuf};

use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use afsmc::master::{self, LogOptions, Order, Parameter, SimOptions};
use afsmc::ssp::{self, loops};
use afsmc::sweep::{self, report, Measures, RunRow, Runner, Spec, SpecError};
use afsmc::tune::{self, Evaluation, Job, Outcome, Set, TuneSpec};

fn spec_err(shown: &str, e: SpecError) -> PyErr {
    PyValueError::new_err(e.at(shown))
}

/// Runs a closed loop in the Rust master and returns `{"time": array,
/// "<instance>.<variable>": array, ...}`.
#[pyfunction]
#[pyo3(signature = (system=None, *, plant=None, controller=None, torque=false, params=None,
                    start=None, stop=None, step=1e-3, order="gauss-seidel", record=None))]
#[allow(clippy::too_many_arguments)]
fn simulate<'py>(
    py: Python<'py>,
    system: Option<PathBuf>,
    plant: Option<PathBuf>,
    controller: Option<PathBuf>,
    torque: bool,
    params: Option<Vec<(String, String)>>,
    start: Option<f64>,
    stop: Option<f64>,
    step: f64,
    order: &str,
    record: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    let order: Order = order.parse().map_err(PyValueError::new_err)?;
    let _keep;
    let mut sys = match (system, plant, controller) {
        (Some(p), None, None) => {
            let l = ssp::load(&p)
                .map_err(|e| PyValueError::new_err(format!("{}: {e}", p.display())))?;
            let s = l.system.clone();
            _keep = Some(l);
            s
        }
        (None, Some(p), Some(c)) => {
            _keep = None;
            let kind = if torque {
                loops::LoopKind::Torque
            } else {
                loops::LoopKind::Voltage
            };
            loops::master_system(kind, p, c)
        }
        _ => {
            return Err(PyValueError::new_err(
                "give a system (.ssp) or plant= and controller=",
            ))
        }
    };
    for (k, v) in params.unwrap_or_default() {
        sys.set_parameter(Parameter::parse(&format!("{k}={v}")).map_err(PyValueError::new_err)?);
    }
    let opts = SimOptions {
        pil: None,
        start: start.or(sys.start_time).unwrap_or(0.0),
        stop: stop.or(sys.stop_time).unwrap_or(10.0),
        step,
        order,
        record,
        progress: false,
        log: LogOptions::default(),
    };
    let res = py
        .allow_threads(|| master::simulate(&sys, &opts))
        .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
    let out = PyDict::new(py);
    let n = res.columns.len();
    out.set_item("time", res.time.clone().into_pyarray(py))?;
    for (j, c) in res.columns.iter().enumerate() {
        let col: Vec<f64> = res
            .values
            .iter()
            .skip(j)
            .step_by(n.max(1))
            .copied()
            .collect();
        out.set_item(c, PyArray1::from_vec(py, col))?;
    }
    Ok(out)
}

type Row = (usize, Vec<f64>, String, Option<Vec<f64>>, f64);

fn to_py(r: RunRow) -> Row {
    (
        r.run,
        r.values,
        r.status,
        r.metrics.map(|m| m.to_vec()),
        r.wall_s,
    )
}

fn from_py(r: Row) -> PyResult<RunRow> {
    let metrics = match r.3 {
        None => None,
        Some(m) => Some(
            <[f64; 8]>::try_from(m.as_slice())
                .map_err(|_| PyValueError::new_err("a row has 8 metrics"))?,
        ),
    };
    Ok(RunRow {
        run: r.0,
        values: r.1,
        status: r.2,
        metrics,
        wall_s: r.4,
    })
}

/// A checked study spec, ready to run any of its runs.
#[pyclass(frozen)]
struct Study {
    runner: Runner,
    /// The FMUs imported by earlier `run` calls (a worker's chunks).
    imports: std::sync::Mutex<Vec<afsmc::master::Imports>>,
}

impl Study {
    fn of(runner: Runner) -> Self {
        Self {
            runner,
            imports: std::sync::Mutex::new(Vec::new()),
        }
    }
}

#[pymethods]
impl Study {
    /// Reads and checks the spec at `path` (relative paths from its folder).
    #[new]
    fn new(path: PathBuf) -> PyResult<Self> {
        let shown = path.display().to_string();
        let spec = Spec::read(&path).map_err(|e| spec_err(&shown, e))?;
        let runner = Runner::new(spec).map_err(|e| spec_err(&shown, e))?;
        Ok(Self::of(runner))
    }

    /// A spec from its text; relative paths from `base`; `files` replaces
    /// the system's files (the copies a worker received), in the order of
    /// `files()`.
    #[staticmethod]
    #[pyo3(signature = (text, base, files=None))]
    fn from_text(text: &str, base: PathBuf, files: Option<Vec<PathBuf>>) -> PyResult<Self> {
        let mut spec = Spec::parse(text, &base).map_err(|e| spec_err("spec", e))?;
        if let Some(f) = files {
            spec = spec.with_files(&f).map_err(PyValueError::new_err)?;
        }
        let runner = Runner::new(spec).map_err(|e| spec_err("spec", e))?;
        Ok(Self::of(runner))
    }

    /// The number of runs.
    #[getter]
    fn n_runs(&self) -> usize {
        self.runner.len()
    }

    /// The files the system needs (an SSP, or the plant and controller FMUs).
    fn files(&self) -> Vec<PathBuf> {
        self.runner.spec.files()
    }

    /// The varied values' column names (grid keys, then random keys).
    fn value_columns(&self) -> Vec<String> {
        self.runner.value_columns()
    }

    /// Runs `indices` on `jobs` threads of this process (GIL released);
    /// rows in run order.
    #[pyo3(signature = (indices, jobs=1))]
    fn run(&self, py: Python<'_>, indices: Vec<usize>, jobs: usize) -> PyResult<Vec<Row>> {
        if let Some(&bad) = indices.iter().find(|&&r| r >= self.runner.len()) {
            return Err(PyValueError::new_err(format!(
                "run {bad}: the study has {} runs",
                self.runner.len()
            )));
        }
        let rows = py.allow_threads(|| {
            sweep::execute_pooled(&self.runner, &indices, jobs, false, &self.imports)
        });
        Ok(rows.into_iter().map(to_py).collect())
    }

    /// The header of runs.csv.
    fn header(&self) -> String {
        report::header(&self.runner)
    }

    /// Writes runs.csv, summary.md and (unless `no_plots`) the plots from
    /// `rows` (any order); returns the summary table.
    #[pyo3(signature = (out_dir, rows, no_plots=false))]
    fn write(
        &self,
        py: Python<'_>,
        out_dir: PathBuf,
        rows: Vec<Row>,
        no_plots: bool,
    ) -> PyResult<String> {
        let mut rows: Vec<RunRow> = rows.into_iter().map(from_py).collect::<PyResult<_>>()?;
        rows.sort_by_key(|r| r.run);
        py.allow_threads(|| report::write_all(&self.runner, &rows, Path::new(&out_dir), no_plots))
            .map_err(PyRuntimeError::new_err)
    }
}

type JobTuple = (usize, String, usize, Vec<f64>);
type OutcomeTuple = (usize, String, usize, String, Option<Vec<f64>>, f64);
/// (eval, generation, values, objective, error, sat_frac, u_tv, failed,
/// status, wall_s): a line of history.csv.
type EvalTuple = (
    usize,
    usize,
    Vec<f64>,
    f64,
    Option<f64>,
    Option<f64>,
    Option<f64>,
    usize,
    String,
    f64,
);

fn set_name(s: Set) -> String {
    match s {
        Set::Training => "training",
        Set::Heldout => "heldout",
    }
    .into()
}

fn set_of(s: &str) -> PyResult<Set> {
    match s {
        "training" => Ok(Set::Training),
        "heldout" => Ok(Set::Heldout),
        other => Err(PyValueError::new_err(format!(
            "set {other:?}: \"training\" or \"heldout\""
        ))),
    }
}

fn job_of(j: JobTuple) -> PyResult<Job> {
    Ok(Job {
        eval: j.0,
        set: set_of(&j.1)?,
        run: j.2,
        values: j.3,
    })
}

fn outcome_to_py(o: Outcome) -> OutcomeTuple {
    let (status, measures) = match o.result {
        Ok(m) => {
            let mut v = m.metrics.to_vec();
            v.push(m.u_tv);
            ("ok".to_owned(), Some(v))
        }
        Err(e) => (e, None),
    };
    (o.eval, set_name(o.set), o.run, status, measures, o.wall_s)
}

fn outcome_of(o: OutcomeTuple) -> PyResult<Outcome> {
    let result = match o.4 {
        // A failed run's status is the FMU's message.
        None => Err(o.3),
        Some(m) => {
            let [metrics @ .., u_tv] = <[f64; 9]>::try_from(m.as_slice()).map_err(|_| {
                PyValueError::new_err(format!(
                    "evaluation {} run {}: an outcome has 9 measures (8 metrics, u_tv), not {}",
                    o.0,
                    o.2,
                    m.len()
                ))
            })?;
            Ok(Measures { metrics, u_tv })
        }
    };
    Ok(Outcome {
        eval: o.0,
        set: set_of(&o.1)?,
        run: o.2,
        result,
        wall_s: o.5,
    })
}

fn eval_to_py(e: &Evaluation) -> EvalTuple {
    (
        e.eval,
        e.generation,
        e.values.clone(),
        e.objective,
        e.error,
        e.sat_frac,
        e.u_tv,
        e.failed,
        e.status.clone(),
        e.wall_s,
    )
}

/// A checked tuning spec and the search's state. Not frozen: `next_jobs`
/// and `tell` move the state; `run` only reads the spec, so a worker's
/// copy runs any client's jobs whatever its own state.
#[pyclass]
struct Tuner {
    tuner: tune::Tuner,
    /// The FMUs imported by earlier `run` calls (a worker's chunks).
    imports: std::sync::Mutex<Vec<afsmc::master::Imports>>,
}

impl Tuner {
    fn of(spec: TuneSpec, shown: &str) -> PyResult<Self> {
        Ok(Self {
            tuner: tune::Tuner::new(spec).map_err(|e| spec_err(shown, e))?,
            imports: std::sync::Mutex::new(Vec::new()),
        })
    }
}

#[pymethods]
impl Tuner {
    /// Reads and checks the spec at `path` (relative paths from its folder).
    #[new]
    fn new(path: PathBuf) -> PyResult<Self> {
        let shown = path.display().to_string();
        let spec = TuneSpec::read(&path).map_err(|e| spec_err(&shown, e))?;
        Self::of(spec, &shown)
    }

    /// A spec from its text; relative paths from `base`; `files` are the
    /// copies a worker received of the files of `files()`, in that order
    /// (the loop's, then the included file's), read in their place.
    #[staticmethod]
    #[pyo3(signature = (text, base, files=None))]
    fn from_text(text: &str, base: PathBuf, files: Option<Vec<PathBuf>>) -> PyResult<Self> {
        let spec = match files {
            Some(f) => TuneSpec::parse_with_copies(text, &base, &f),
            None => TuneSpec::parse(text, &base),
        }
        .map_err(|e| spec_err("spec", e))?;
        Self::of(spec, "spec")
    }

    /// The files the spec reads: the loop's (an SSP, or the plant and
    /// controller FMUs), then the included file if there is one.
    fn files(&self) -> Vec<PathBuf> {
        self.tuner.spec.files()
    }

    /// The tuned keys, in the spec's order (a job's values).
    #[getter]
    fn keys(&self) -> Vec<String> {
        self.tuner.keys()
    }

    /// The evaluations the search will make, the defaults' included.
    #[getter]
    fn evaluations(&self) -> usize {
        self.tuner.spec.evaluations()
    }

    /// The runs of the training set (one evaluation's jobs).
    #[getter]
    fn n_training(&self) -> usize {
        self.tuner.training().len()
    }

    /// The runs of the held-out set.
    #[getter]
    fn n_heldout(&self) -> usize {
        self.tuner.heldout().len()
    }

    /// The next batch as `(eval, set, run, values)`; the same batch until
    /// it is told; empty when done.
    fn next_jobs(&mut self) -> Vec<JobTuple> {
        self.tuner
            .next_jobs()
            .into_iter()
            .map(|j| (j.eval, set_name(j.set), j.run, j.values))
            .collect()
    }

    /// Runs `jobs` on `threads` threads of this process (GIL released);
    /// outcomes in the jobs' order.
    #[pyo3(signature = (jobs, threads=1))]
    fn run(
        &self,
        py: Python<'_>,
        jobs: Vec<JobTuple>,
        threads: usize,
    ) -> PyResult<Vec<OutcomeTuple>> {
        let jobs: Vec<Job> = jobs.into_iter().map(job_of).collect::<PyResult<_>>()?;
        let outcomes =
            py.allow_threads(|| self.tuner.run_jobs(&jobs, threads, &self.imports, &|_| {}));
        Ok(outcomes.into_iter().map(outcome_to_py).collect())
    }

    /// Takes the pending batch's outcomes, in any order; ValueError, and
    /// nothing changed, when they are not exactly that batch's.
    fn tell(&mut self, outcomes: Vec<OutcomeTuple>) -> PyResult<()> {
        let outcomes: Vec<Outcome> = outcomes
            .into_iter()
            .map(outcome_of)
            .collect::<PyResult<_>>()?;
        self.tuner.tell(outcomes).map_err(PyValueError::new_err)
    }

    /// Whether every batch, the held-out runs' included, has been told.
    fn is_done(&self) -> bool {
        self.tuner.is_done()
    }

    /// The evaluations so far, as history.csv's lines: `(eval, generation,
    /// values, objective, error, sat_frac, u_tv, failed, status, wall_s)`.
    fn history(&self) -> Vec<EvalTuple> {
        self.tuner.history.iter().map(eval_to_py).collect()
    }

    /// The best evaluation so far, as the Rust tuner picks it (the one
    /// best.toml gives), as a line of `history()`; None before any.
    fn best(&self) -> Option<EvalTuple> {
        self.tuner.best().map(eval_to_py)
    }

    /// Writes history.csv, best.toml, heldout.md and (unless `no_plots`)
    /// convergence.png into `out_dir`; returns heldout.md's text.
    #[pyo3(signature = (out_dir, no_plots=false))]
    fn write(&self, py: Python<'_>, out_dir: PathBuf, no_plots: bool) -> PyResult<String> {
        py.allow_threads(|| tune::report::write_all(&self.tuner, &out_dir, no_plots))
            .map_err(PyRuntimeError::new_err)
    }
}

#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(simulate, m)?)?;
    m.add_class::<Study>()?;
    m.add_class::<Tuner>()?;
    Ok(())
}
