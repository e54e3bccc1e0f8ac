//! Gain tuning through the FMUs: `afsmc tune` and `python -m afsmc.tune`.
//!
//! A [`TuneSpec`] names a loop, the parameters to tune with their bounds,
//! an objective built from the study metrics, a budget of loop runs and
//! two scenario sets: one to tune on, one held out. The search is CMA-ES
//! ([`cmaes`]) in the unit box of the bounds (log or linear per
//! parameter), each coordinate reflected at the box's faces
//! ([`cmaes::mirror`]).
//!
//! The [`Tuner`] is a state machine over batches of loop runs
//! ([`Job`]s): [`Tuner::next_jobs`] gives the next batch (the defaults
//! first, then one CMA-ES generation at a time, then the held-out runs of
//! the best and of the defaults), whoever runs them hands the
//! [`Outcome`]s back to [`Tuner::tell`], in any order. The threads of
//! `afsmc tune` ([`Tuner::run`]) and the Dask workers of the Python
//! package run the same [`Tuner::run_job`], and the state only moves in
//! `tell`, with the outcomes put in job order first. So the same spec
//! gives the same history, best and held-out table whatever runs the
//! jobs; only the wall times differ.
//!
//! A failed run (an FMU refusing a value, an unstable loop stopped by a
//! corrupt state) makes its evaluation cost `objective.failure`, with the
//! FMU's message in the history; the search goes on.

pub mod cmaes;
pub mod report;
pub mod spec;

use std::collections::HashMap;
use std::sync::Mutex;

pub use spec::{ErrorMetric, Objective, Over, Scale, TuneSpec, Tuned};

use crate::master::{Imports, Parameter};
use crate::sweep::{self, Measures, Runner, SpecError};

/// Which scenario set a job runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Set {
    Training,
    Heldout,
}

/// One loop run: evaluation `eval`'s parameter values on run `run` of a set.
#[derive(Debug, Clone, PartialEq)]
pub struct Job {
    pub eval: usize,
    pub set: Set,
    pub run: usize,
    /// The tuned parameters' values, in the spec's order.
    pub values: Vec<f64>,
}

/// What a job gave.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    pub eval: usize,
    pub set: Set,
    pub run: usize,
    /// The run's measures, or what failed, with the FMU's message.
    pub result: Result<Measures, String>,
    pub wall_s: f64,
}

/// One candidate judged on every run of a set.
#[derive(Debug, Clone, PartialEq)]
pub struct Evaluation {
    pub eval: usize,
    /// 0 for the defaults, then the CMA-ES generation from 1.
    pub generation: usize,
    pub values: Vec<f64>,
    /// J; `objective.failure` when a run failed.
    pub objective: f64,
    /// The error term over the runs that did not fail (m); `None` if none.
    pub error: Option<f64>,
    /// The mean fraction of saturated steps, over the same runs.
    pub sat_frac: Option<f64>,
    /// The mean command total variation per second, over the same runs.
    pub u_tv: Option<f64>,
    pub failed: usize,
    /// `ok`, or the first failed run's message.
    pub status: String,
    /// The runs' wall time, summed.
    pub wall_s: f64,
}

/// The held-out comparison: the defaults and the tuned values on every
/// held-out run.
#[derive(Debug, Clone, PartialEq)]
pub struct Heldout {
    pub defaults: Evaluation,
    pub tuned: Evaluation,
    /// Per held-out run, in run order: the defaults' and the tuned run.
    pub runs: Vec<(Outcome, Outcome)>,
}

enum Phase {
    Defaults,
    Search(usize),
    Heldout,
    Done,
}

/// The search's state: what has been evaluated, what is asked.
pub struct Tuner {
    pub spec: TuneSpec,
    training: Runner,
    heldout: Runner,
    cma: cmaes::Cmaes,
    phase: Phase,
    /// The batch handed out and not yet told.
    pending: Option<Vec<Job>>,
    pub history: Vec<Evaluation>,
    pub result: Option<Heldout>,
}

impl Tuner {
    /// Loads the loop and checks the spec against its FMUs.
    pub fn new(mut spec: TuneSpec) -> Result<Self, SpecError> {
        let training = Runner::new(spec.training.clone())?;
        let heldout = Runner::new(spec.heldout.clone())?;
        let system = training.system(0);
        spec.check_variables(&system)?;
        let x0: Vec<f64> = spec
            .params
            .iter()
            .map(|t| t.unit(t.start.expect("filled in by check_variables")))
            .collect();
        let cma =
            cmaes::Cmaes::new(&x0, spec.sigma, spec.population(), spec.seed).map_err(|m| {
                SpecError {
                    line: 0,
                    message: m,
                }
            })?;
        Ok(Self {
            spec,
            training,
            heldout,
            cma,
            phase: Phase::Defaults,
            pending: None,
            history: Vec::new(),
            result: None,
        })
    }

    /// The tuned keys, in the spec's order (history.csv's columns).
    pub fn keys(&self) -> Vec<String> {
        self.spec
            .params
            .iter()
            .map(|t| t.key.name.clone())
            .collect()
    }

    /// The defaults: every tuned parameter at its start value.
    pub fn defaults(&self) -> Vec<f64> {
        self.spec
            .params
            .iter()
            .map(|t| t.start.unwrap_or(t.lo))
            .collect()
    }

    /// The training set's runner (its runs and their varied values).
    pub fn training(&self) -> &Runner {
        &self.training
    }

    /// The held-out set's runner.
    pub fn heldout(&self) -> &Runner {
        &self.heldout
    }

    /// The best evaluation so far: the lowest objective among those with
    /// no failed run (the earliest on a tie); only if every evaluation
    /// had a failure, the lowest of all. A failure's cost ranks candidates
    /// inside the search, but a failing candidate is never the result,
    /// however low `objective.failure` is set.
    pub fn best(&self) -> Option<&Evaluation> {
        let lowest = |ok_only: bool| {
            self.history
                .iter()
                .filter(|e| !ok_only || e.failed == 0)
                .fold(None, |b: Option<&Evaluation>, e| match b {
                    Some(b) if b.objective <= e.objective => Some(b),
                    _ => Some(e),
                })
        };
        lowest(true).or_else(|| lowest(false))
    }

    /// The next batch of loop runs, or none when the search and the
    /// held-out runs are done. Until the batch is told, the same batch.
    pub fn next_jobs(&mut self) -> Vec<Job> {
        if let Some(p) = &self.pending {
            return p.clone();
        }
        let n_train = self.training.len();
        let batch = |first: usize, candidates: Vec<Vec<f64>>, set: Set, n: usize| -> Vec<Job> {
            candidates
                .into_iter()
                .enumerate()
                .flat_map(|(i, values)| {
                    (0..n).map(move |run| Job {
                        eval: first + i,
                        set,
                        run,
                        values: values.clone(),
                    })
                })
                .collect()
        };
        let jobs = match self.phase {
            Phase::Defaults => batch(0, vec![self.defaults()], Set::Training, n_train),
            Phase::Search(_) => {
                let candidates = self
                    .cma
                    .ask()
                    .iter()
                    .map(|x| {
                        self.spec
                            .params
                            .iter()
                            .zip(x)
                            .map(|(t, &u)| t.value(cmaes::mirror(u)))
                            .collect()
                    })
                    .collect();
                batch(self.history.len(), candidates, Set::Training, n_train)
            }
            Phase::Heldout => {
                let best = self.best().expect("the defaults were evaluated");
                self.heldout_batch(&best.values.clone())
            }
            Phase::Done => Vec::new(),
        };
        if !jobs.is_empty() {
            self.pending = Some(jobs.clone());
        }
        jobs
    }

    /// Runs one job in this thread, with the FMUs imported in `imports`.
    pub fn run_job(&self, job: &Job, imports: &mut Imports) -> Outcome {
        let wall = std::time::Instant::now();
        let runner = match job.set {
            Set::Training => &self.training,
            Set::Heldout => &self.heldout,
        };
        let result = if job.values.len() != self.spec.params.len() {
            Err(format!(
                "the job has {} values for {} tuned parameters",
                job.values.len(),
                self.spec.params.len()
            ))
        } else if job.run >= runner.len() {
            Err(format!("the set has no run {}", job.run))
        } else {
            let extra: Vec<Parameter> = self
                .spec
                .params
                .iter()
                .zip(&job.values)
                .map(|(t, v)| Parameter {
                    component: t.key.component.clone(),
                    variable: t.key.variable.clone(),
                    value: format!("{v:?}"),
                })
                .collect();
            runner.measure_with(job.run, &extra, imports)
        };
        Outcome {
            eval: job.eval,
            set: job.set,
            run: job.run,
            result,
            wall_s: wall.elapsed().as_secs_f64(),
        }
    }

    /// Takes the outcomes of the pending batch, in any order, and moves
    /// the search on. Refused, changing nothing, when they are not exactly
    /// the pending batch's jobs.
    pub fn tell(&mut self, outcomes: Vec<Outcome>) -> Result<(), String> {
        let Some(jobs) = self.pending.as_ref() else {
            return Err("no batch is pending: call next_jobs first".into());
        };
        let mut by_job: HashMap<(usize, Set, usize), Outcome> = HashMap::new();
        for o in outcomes {
            let id = (o.eval, o.set, o.run);
            if !jobs.iter().any(|j| (j.eval, j.set, j.run) == id) {
                return Err(format!(
                    "an outcome for evaluation {} run {} that the pending batch does not have",
                    o.eval, o.run
                ));
            }
            if by_job.insert(id, o).is_some() {
                return Err(format!("two outcomes for evaluation {} run {}", id.0, id.2));
            }
        }
        if by_job.len() != jobs.len() {
            return Err(format!(
                "{} outcomes for a batch of {} jobs",
                by_job.len(),
                jobs.len()
            ));
        }
        let jobs = self.pending.take().expect("checked above");
        // Job order, whatever order the outcomes came in.
        let ordered: Vec<(Job, Outcome)> = jobs
            .into_iter()
            .map(|j| {
                let o = by_job
                    .remove(&(j.eval, j.set, j.run))
                    .expect("checked above");
                (j, o)
            })
            .collect();
        let generation = match self.phase {
            Phase::Search(g) => g + 1,
            _ => 0,
        };
        let evaluations = self.evaluations_of(&ordered, generation);
        match self.phase {
            Phase::Defaults => {
                self.history.extend(evaluations);
                self.phase = self.after(0);
            }
            Phase::Search(g) => {
                let values: Vec<f64> = evaluations.iter().map(|e| e.objective).collect();
                self.cma.tell(&values)?;
                self.history.extend(evaluations);
                self.phase = self.after(g + 1);
            }
            Phase::Heldout => {
                self.result = Some(self.heldout_of(&ordered, evaluations));
                self.phase = Phase::Done;
            }
            Phase::Done => unreachable!("no batch is pending when done"),
        }
        Ok(())
    }

    /// The evaluations of a batch's outcomes in job order: one per
    /// candidate, its runs in run order.
    fn evaluations_of(&self, ordered: &[(Job, Outcome)], generation: usize) -> Vec<Evaluation> {
        let mut evaluations: Vec<Evaluation> = Vec::new();
        for (j, o) in ordered {
            match evaluations.last_mut() {
                Some(e) if e.eval == j.eval => e.add(o),
                _ => {
                    let mut e = Evaluation::empty(j.eval, generation, j.values.clone());
                    e.add(o);
                    evaluations.push(e);
                }
            }
        }
        for e in &mut evaluations {
            let runs: Vec<&Outcome> = ordered
                .iter()
                .map(|(_, o)| o)
                .filter(|o| o.eval == e.eval)
                .collect();
            e.finish(&self.spec.objective, &runs);
        }
        evaluations
    }

    /// The held-out jobs of the defaults, then of `values`. Their
    /// evaluation numbers follow the history's, so that the two are told
    /// apart even when the defaults are the best.
    fn heldout_batch(&self, values: &[f64]) -> Vec<Job> {
        let first = self.history.len();
        [self.defaults(), values.to_vec()]
            .into_iter()
            .enumerate()
            .flat_map(|(i, v)| {
                (0..self.heldout.len()).map(move |run| Job {
                    eval: first + i,
                    set: Set::Heldout,
                    run,
                    values: v.clone(),
                })
            })
            .collect()
    }

    fn heldout_of(&self, ordered: &[(Job, Outcome)], evaluations: Vec<Evaluation>) -> Heldout {
        let mut it = evaluations.into_iter();
        let defaults = it.next().expect("the defaults' held-out runs");
        let tuned = it.next().expect("the tuned values' held-out runs");
        let n = self.heldout.len();
        let runs = ordered[..n]
            .iter()
            .zip(&ordered[n..])
            .map(|((_, a), (_, b))| (a.clone(), b.clone()))
            .collect();
        Heldout {
            defaults,
            tuned,
            runs,
        }
    }

    /// The defaults and `values` on every held-out run, on `jobs` threads,
    /// without touching the search: how given values (committed tuned
    /// gains) do on the held-out set.
    pub fn judge(&self, values: &[f64], jobs: usize) -> Result<Heldout, String> {
        if values.len() != self.spec.params.len() {
            return Err(format!(
                "{} values for {} tuned parameters",
                values.len(),
                self.spec.params.len()
            ));
        }
        let batch = self.heldout_batch(values);
        let outcomes = self.run_jobs(&batch, jobs, &Mutex::new(Vec::new()), &|_| {});
        let ordered: Vec<(Job, Outcome)> = batch.into_iter().zip(outcomes).collect();
        let evaluations = self.evaluations_of(&ordered, 0);
        Ok(self.heldout_of(&ordered, evaluations))
    }

    fn after(&self, generations_done: usize) -> Phase {
        if generations_done < self.spec.generations() {
            Phase::Search(generations_done)
        } else {
            Phase::Heldout
        }
    }

    /// Whether every batch has been told.
    pub fn is_done(&self) -> bool {
        matches!(self.phase, Phase::Done)
    }

    /// Runs the jobs on `jobs` threads, each keeping its imports in `pool`;
    /// `done` is called after each job.
    pub fn run_jobs(
        &self,
        batch: &[Job],
        jobs: usize,
        pool: &Mutex<Vec<Imports>>,
        done: &(dyn Fn(&Outcome) + Sync),
    ) -> Vec<Outcome> {
        sweep::parallel_map(batch, jobs, pool, |j, imports| {
            let o = self.run_job(j, imports);
            done(&o);
            o
        })
    }

    /// The whole search and the held-out runs on `jobs` threads, with a
    /// progress bar (evaluations, the best so far, the rate) unless `quiet`.
    pub fn run(&mut self, jobs: usize, progress: bool) -> Result<(), String> {
        use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
        let total = self.spec.evaluations() as u64;
        let bar = if progress {
            let b = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
            if let Ok(style) = ProgressStyle::with_template(
                "[{bar:40}] {pos}/{len} evaluations, {msg}, {per_sec} {elapsed_precise} eta {eta}",
            ) {
                b.set_style(style.progress_chars("=> "));
            }
            b
        } else {
            ProgressBar::hidden()
        };
        let pool = Mutex::new(Vec::new());
        let n_train = self.training.len();
        loop {
            let batch = self.next_jobs();
            if batch.is_empty() {
                break;
            }
            if matches!(self.phase, Phase::Heldout) {
                bar.set_message("held-out runs");
            }
            let runs_done: Mutex<HashMap<usize, usize>> = Mutex::new(HashMap::new());
            let training = batch[0].set == Set::Training;
            let done = |o: &Outcome| {
                if !training {
                    return;
                }
                let mut m = runs_done.lock().unwrap_or_else(|e| e.into_inner());
                let c = m.entry(o.eval).or_default();
                *c += 1;
                if *c == n_train {
                    bar.inc(1);
                }
            };
            let outcomes = self.run_jobs(&batch, jobs, &pool, &done);
            self.tell(outcomes)?;
            if let Some(b) = self.best() {
                let failed = self.history.iter().filter(|e| e.failed > 0).count();
                bar.set_message(format!(
                    "best {:.4e} (evaluation {}), {failed} failed",
                    b.objective, b.eval
                ));
            }
        }
        bar.finish_and_clear();
        Ok(())
    }
}

impl Evaluation {
    fn empty(eval: usize, generation: usize, values: Vec<f64>) -> Self {
        Self {
            eval,
            generation,
            values,
            objective: f64::NAN,
            error: None,
            sat_frac: None,
            u_tv: None,
            failed: 0,
            status: "ok".into(),
            wall_s: 0.0,
        }
    }

    fn add(&mut self, o: &Outcome) {
        self.wall_s += o.wall_s;
    }

    /// The objective of these runs (in run order).
    fn finish(&mut self, objective: &Objective, runs: &[&Outcome]) {
        let ok: Vec<&Measures> = runs.iter().filter_map(|o| o.result.as_ref().ok()).collect();
        self.failed = runs.len() - ok.len();
        if let Some(first) = runs
            .iter()
            .find_map(|o| o.result.as_ref().err().map(|e| (o.run, e)))
        {
            self.status = format!("run {}: {}", first.0, first.1);
        }
        if !ok.is_empty() {
            let axes = match objective.error {
                ErrorMetric::MaxAbs => 0..3,
                ErrorMetric::Rms => 3..6,
            };
            let errors = ok.iter().map(|m| {
                m.metrics[axes.clone()]
                    .iter()
                    .fold(0.0f64, |a, &b| a.max(b))
            });
            let k = ok.len() as f64;
            self.error = Some(match objective.over {
                Over::Worst => errors.fold(0.0f64, f64::max),
                Over::Mean => errors.sum::<f64>() / k,
            });
            self.sat_frac = Some(ok.iter().map(|m| m.metrics[7]).sum::<f64>() / k);
            self.u_tv = Some(ok.iter().map(|m| m.u_tv).sum::<f64>() / k);
        }
        self.objective = match (self.failed, self.error, self.sat_frac, self.u_tv) {
            (0, Some(e), Some(s), Some(tv)) => {
                let j = e + objective.saturation * s + objective.roughness * tv;
                // A NaN metric would stall the ranking: it is a failure.
                if j.is_finite() {
                    j
                } else {
                    objective.failure
                }
            }
            _ => objective.failure,
        };
    }
}
