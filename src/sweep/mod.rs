//! Studies: parameter sweeps and Monte Carlo through the FMUs.
//!
//! A [`Spec`] (TOML, [`spec`]) names a system, bindings for every run
//! (`[fixed]`), a grid (`[grid]`, every combination) and draws
//! (`[random]`, `runs` per grid point). Run `r` is grid point `r / runs`
//! (the first grid key varies slowest) and draw `r % runs`.
//!
//! Reproducibility: the draws of run `r` come from a generator seeded with
//! (`seed`, `r`) alone ([`Rng::for_run`]), never from the order in which
//! threads or workers pick runs, and every run has fresh instances of the
//! FMUs, so a run's row is the same whoever runs it, in whatever order:
//! `afsmc sweep -j 1`, `-j 8` and the Dask executor (python/afsmc) write the
//! same runs.csv apart from the `wall_s` column, and `--only RUN` re-runs
//! one row alone.
//!
//! Each thread imports the FMUs once (unpacks the archives, parses the
//! model descriptions, keeps the libraries loaded: [`Imports`]) and
//! instantiates them afresh for every run.
//!
//! A run that fails (an FMI call refused, a panic) is recorded with the
//! failing call and the FMU's message in `status`, and the study goes on.
//!
//! [`Runner`] runs one run; [`execute`] runs many on N threads. The output
//! files (runs.csv, summary.md, the PNG plots) are [`report`]'s.

pub mod report;
pub mod rng;
pub mod spec;

use std::panic::AssertUnwindSafe;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

use nalgebra::Vector3;

pub use rng::Rng;
pub use spec::{Dist, Key, Scalar, Source, Spec, SpecError};

use crate::experiment::{self, RecordedSample};
use crate::master::{self, Imports, LogOptions, Parameter, Results, SimOptions, System};

/// The metrics of a run, in runs.csv's order.
pub const METRICS: [&str; 8] = [
    "e_max_x", "e_max_y", "e_max_z", "e_rms_x", "e_rms_y", "e_rms_z", "u_max", "sat_frac",
];

/// What one run measured: [`METRICS`], and the command's roughness.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measures {
    /// [`METRICS`], in their order.
    pub metrics: [f64; 8],
    /// The command's roughness: the largest component's total variation
    /// over t >= t_from per second, relative to that component's limit
    /// (`controller.u_max` or `tau_max[i]`), in 1/s. Relative, so that a
    /// voltage loop and a torque loop are measured alike: a smooth command
    /// is well below 1/s; one switching between its limits every step at
    /// 1 kHz is 2000/s.
    pub u_tv: f64,
}

/// One run's row of runs.csv.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRow {
    pub run: usize,
    /// The grid values, then the draws, in the spec's key order.
    pub values: Vec<f64>,
    /// `ok`, or what failed.
    pub status: String,
    /// [`METRICS`], `None` for a failed run.
    pub metrics: Option<[f64; 8]>,
    pub wall_s: f64,
}

/// A spec with its system loaded and checked, ready to run any of its runs.
pub struct Runner {
    pub spec: Spec,
    loaded: spec::Loaded,
    /// The system with the fixed bindings.
    base: System,
    /// `--log`'s categories (`None`: only failing calls' messages).
    log: Option<Vec<String>>,
}

impl Runner {
    /// Loads the spec's system and checks the spec's keys against its FMUs.
    pub fn new(spec: Spec) -> Result<Self, SpecError> {
        for f in spec.files() {
            if !f.is_file() {
                return Err(SpecError {
                    line: 0,
                    message: format!("{}: no such file", f.display()),
                });
            }
        }
        let loaded = spec::load_system(&spec).map_err(|m| SpecError {
            line: 0,
            message: m,
        })?;
        spec.check_variables(&loaded.system)?;
        let mut base = loaded.system.clone();
        base.model_exchange = spec.model_exchange.clone();
        check_model_exchange(&base)?;
        for (k, s) in &spec.fixed {
            base.set_parameter(param(k, s.text()));
        }
        Ok(Self {
            spec,
            loaded,
            base,
            log: None,
        })
    }

    /// Switches these FMU log categories on in every run and prints what
    /// the FMUs log, each line labelled with its run (`afsmc sweep --log`).
    pub fn with_log(mut self, categories: Option<Vec<String>>) -> Self {
        self.log = categories;
        self
    }

    /// The number of runs.
    pub fn len(&self) -> usize {
        self.spec.n_runs()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The varied values of run `r`: the grid point's, then the draws.
    pub fn values(&self, r: usize) -> Vec<f64> {
        let mut v: Vec<f64> = self
            .spec
            .point(r / self.spec.runs)
            .iter()
            .map(|s| s.as_f64())
            .collect();
        let mut rng = Rng::for_run(self.spec.seed, r as u64);
        for (_, d) in &self.spec.random {
            v.push(rng.draw(*d));
        }
        v
    }

    /// The system of run `r`, with its bindings.
    pub fn system(&self, r: usize) -> System {
        let mut s = self.base.clone();
        let point = self.spec.point(r / self.spec.runs);
        for ((k, _), g) in self.spec.grid.iter().zip(&point) {
            s.set_parameter(param(k, g.text()));
        }
        let values = self.values(r);
        for ((k, _), x) in self.spec.random.iter().zip(&values[point.len()..]) {
            s.set_parameter(param(k, format!("{x:?}")));
        }
        s
    }

    fn options(&self, r: usize, record: Option<Vec<String>>) -> SimOptions {
        SimOptions {
            pil: None,
            start: self.spec.start,
            stop: self.spec.stop,
            step: self.spec.step,
            order: self.spec.order,
            record,
            progress: false,
            log: LogOptions {
                categories: self.log.clone(),
                label: Some(format!("run {r}")),
            },
        }
    }

    /// The columns the metrics need.
    fn metric_columns(&self) -> Vec<String> {
        let cmd = if self.loaded.torque { "tau" } else { "u" };
        let mut v = Vec::new();
        for base in ["plant.X", "controller.Xd"] {
            for i in 1..=3 {
                v.push(format!("{base}[{i}]"));
            }
        }
        for i in 1..=3 {
            v.push(format!("controller.{cmd}[{i}]"));
        }
        if self.loaded.torque {
            for i in 1..=3 {
                v.push(format!("controller.tau_max[{i}]"));
            }
        } else {
            v.push("controller.u_max".into());
        }
        v
    }

    /// Runs run `r` and computes its row. Never panics: a failure is the
    /// row's status.
    pub fn run(&self, r: usize) -> RunRow {
        self.run_with(r, &mut Imports::default())
    }

    /// [`Runner::run`] with fresh instances of the FMUs imported once in
    /// `imports` (one per thread: [`execute`]).
    pub fn run_with(&self, r: usize, imports: &mut Imports) -> RunRow {
        let wall = std::time::Instant::now();
        let values = self.values(r);
        let (status, metrics) = match self.measure_with(r, &[], imports) {
            Ok(m) => ("ok".to_owned(), Some(m.metrics)),
            Err(e) => (e, None),
        };
        RunRow {
            run: r,
            values,
            status,
            metrics,
            wall_s: wall.elapsed().as_secs_f64(),
        }
    }

    /// Runs run `r` with `extra` bindings over its own (a tuner's
    /// candidate gains) and measures it. Never panics: a failed call or a
    /// panic is the error, with the FMU's message.
    pub fn measure_with(
        &self,
        r: usize,
        extra: &[Parameter],
        imports: &mut Imports,
    ) -> Result<Measures, String> {
        let mut system = self.system(r);
        for p in extra {
            system.set_parameter(p.clone());
        }
        std::panic::catch_unwind(AssertUnwindSafe(|| {
            let res = master::simulate_with(
                &system,
                &self.options(r, Some(self.metric_columns())),
                imports,
            )
            .map_err(|e| e.to_string())?;
            Ok::<_, String>(self.measures(&res))
        }))
        .unwrap_or_else(|p| {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_default();
            Err(format!("panic: {msg}"))
        })
    }

    /// Run `r` with every Real output recorded (`--only RUN`).
    pub fn trace(&self, r: usize) -> Result<Results, String> {
        master::simulate(&self.system(r), &self.options(r, None)).map_err(|e| e.to_string())
    }

    /// The metrics from the recorded columns: the experiment module's
    /// definition ([`experiment::metrics_of`]), with the controller's own
    /// reference output `Xd` as the reference. The controllers are
    /// sampled-data: the outputs read after the step from t_k (row k+1)
    /// are their command and reference for t_k, paired with the plant's
    /// position at t_k (row k), as `afsmc reproduce` does.
    fn measures(&self, r: &Results) -> Measures {
        let torque = self.loaded.torque;
        let n = r.time.len().saturating_sub(1);
        let at = |row: &[f64], j: usize| Vector3::new(row[j], row[j + 1], row[j + 2]);
        let samples = (0..n).map(|k| {
            let (now, next) = (r.row(k), r.row(k + 1));
            let command = at(next, 6);
            let limit = if torque {
                at(next, 9)
            } else {
                Vector3::repeat(next[9])
            };
            RecordedSample {
                t: r.time[k],
                x: at(now, 0),
                xd: at(next, 3),
                command,
                saturated: (0..3).any(|i| command[i].abs() >= limit[i] * (1.0 - 1e-12)),
                p: Vector3::zeros(),
            }
        });
        let m = experiment::metrics_of(self.spec.t_from, samples);
        // Total variation of each command component over t >= t_from,
        // relative to its limit, per second: chattering is a cost.
        let mut tv = Vector3::zeros();
        let (mut first, mut last) = (None, 0.0);
        for k in (0..n).filter(|&k| r.time[k] >= self.spec.t_from) {
            first.get_or_insert(r.time[k]);
            last = r.time[k];
            if k + 2 <= n && r.time[k + 1] >= self.spec.t_from {
                let (a, b) = (r.row(k + 1), r.row(k + 2));
                let limit = if torque {
                    at(b, 9)
                } else {
                    Vector3::repeat(b[9])
                };
                tv += (at(b, 6) - at(a, 6)).abs().component_div(&limit);
            }
        }
        let span = first.map_or(0.0, |t0| last - t0);
        Measures {
            metrics: [
                m.max_abs_error[0],
                m.max_abs_error[1],
                m.max_abs_error[2],
                m.rms_error[0],
                m.rms_error[1],
                m.rms_error[2],
                m.max_command,
                m.saturated_fraction,
            ],
            u_tv: if span > 0.0 { tv.max() / span } else { 0.0 },
        }
    }

    /// Column names of the varied values: grid keys, then random keys.
    pub fn value_columns(&self) -> Vec<String> {
        self.spec
            .grid
            .iter()
            .map(|(k, _)| k.name.clone())
            .chain(self.spec.random.iter().map(|(k, _)| k.name.clone()))
            .collect()
    }
}

/// `[model_exchange]` checked before any run: the instances it names are
/// components whose FMUs declare Model Exchange (a run would fail on each
/// otherwise).
fn check_model_exchange(system: &System) -> Result<(), SpecError> {
    let whole = |message: String| SpecError { line: 0, message };
    let me = &system.model_exchange;
    me.check_instances(system.components.iter().map(|c| c.name.as_str()))
        .map_err(|e| whole(format!("`[model_exchange]`: {e}")))?;
    for c in &system.components {
        if me.request(&c.name) == master::MeRequest::Required
            && !master::model_exchange::declares_model_exchange(&c.fmu).map_err(&whole)?
        {
            return Err(whole(format!(
                "`[model_exchange]`: {}: {} declares no <ModelExchange> (it is Co-Simulation \
                 only), so it cannot run as Model Exchange",
                c.name,
                c.fmu.display()
            )));
        }
    }
    Ok(())
}

fn param(k: &Key, value: String) -> Parameter {
    Parameter {
        component: k.component.clone(),
        variable: k.variable.clone(),
        value,
    }
}

/// Runs `runs` on `jobs` threads; the rows come back in run order. With
/// `progress`, a bar on stderr counts the runs done and failed and the rate.
pub fn execute(runner: &Runner, runs: &[usize], jobs: usize, progress: bool) -> Vec<RunRow> {
    execute_pooled(runner, runs, jobs, progress, &Mutex::new(Vec::new()))
}

/// [`execute`] with the threads' [`Imports`] taken from `pool` and given
/// back at the end, so that calls one after the other (a Dask worker's
/// chunks) import the FMUs once.
pub fn execute_pooled(
    runner: &Runner,
    runs: &[usize],
    jobs: usize,
    progress: bool,
    pool: &Mutex<Vec<Imports>>,
) -> Vec<RunRow> {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    let bar = if progress {
        let b =
            ProgressBar::with_draw_target(Some(runs.len() as u64), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template(
            "[{bar:40}] {pos}/{len} runs, {msg}, {per_sec} {elapsed_precise} eta {eta}",
        ) {
            b.set_style(style.progress_chars("=> "));
        }
        b.set_message("0 failed");
        b
    } else {
        ProgressBar::hidden()
    };
    let failed = AtomicUsize::new(0);
    let mut rows = parallel_map(runs, jobs, pool, |&r, imports| {
        let row = runner.run_with(r, imports);
        if row.metrics.is_none() {
            let f = failed.fetch_add(1, Ordering::Relaxed) + 1;
            bar.set_message(format!("{f} failed"));
        }
        bar.inc(1);
        row
    });
    bar.finish_and_clear();
    rows.sort_by_key(|r| r.run);
    rows
}

/// `work` on each of `items` on `jobs` threads; the results come back in
/// the items' order. Each thread takes an [`Imports`] from `pool` (or a
/// fresh one), keeps it for all its items, so it imports the FMUs once,
/// and gives it back at the end; no library is shared between threads.
pub fn parallel_map<I: Sync, T: Send>(
    items: &[I],
    jobs: usize,
    pool: &Mutex<Vec<Imports>>,
    work: impl Fn(&I, &mut Imports) -> T + Sync,
) -> Vec<T> {
    let next = AtomicUsize::new(0);
    let done = Mutex::new(Vec::with_capacity(items.len()));
    std::thread::scope(|s| {
        for _ in 0..jobs.max(1).min(items.len().max(1)) {
            s.spawn(|| {
                let mut imports = pool
                    .lock()
                    .unwrap_or_else(|e| e.into_inner())
                    .pop()
                    .unwrap_or_default();
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    let Some(item) = items.get(i) else { break };
                    let out = work(item, &mut imports);
                    done.lock()
                        .unwrap_or_else(|e| e.into_inner())
                        .push((i, out));
                }
                pool.lock().unwrap_or_else(|e| e.into_inner()).push(imports);
            });
        }
    });
    let mut done = done.into_inner().unwrap_or_else(|e| e.into_inner());
    done.sort_by_key(|(i, _)| *i);
    done.into_iter().map(|(_, t)| t).collect()
}

/// Every core, as the default of `-j`.
pub fn default_jobs() -> usize {
    std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1)
}
