//! The tuning spec (TOML): a study spec's system and times, the
//! parameters to tune with their bounds, the objective, the budget, and
//! two sets of scenarios, one to tune on and one held out.
//!
//! ```toml
//! system = "../../build/AfsmcLoop.ssp"   # as in a study spec: or plant/controller/torque
//! stop = 6.0                             # start, step, order, [fixed], [metrics], [model_exchange]
//! step = 1e-3                            #   mean what they mean in a study spec
//! seed = 1                               # the search's seed
//! budget = 600                           # loop runs the search may spend on the training set
//! population = 8                         # CMA-ES lambda (default 4 + floor(3 ln n))
//! sigma = 0.3                            # initial step, in the unit box of the bounds
//! include = "scenarios.toml"             # optional: [objective], [training], [heldout] from a file
//!                                        #   that several specs share (each table given once)
//!
//! [tune]                                 # what to tune: bounds, scale, start (default: the FMU's start)
//! "controller.alpha[1]" = { bounds = [1.0, 100.0], scale = "log" }
//! "controller.mu[1]" = { bounds = [0.0, 0.2], start = 0.05 }
//!
//! [objective]                            # J = error + saturation * sat_frac + roughness * u_tv
//! error = "e_max"                        # e_max or e_rms: the worst axis's, per run
//! over = "worst"                         # worst or mean over the set's runs
//! saturation = 0.0                       # m per unit of the fraction of saturated steps
//! roughness = 0.0                        # m per 1/s of command total variation relative to its limit
//! failure = 1.0                          # J of an evaluation with a failed run, m
//!
//! [training]                             # a study's variation: grid x runs draws
//! seed = 11
//! runs = 2
//! grid = { "plant.dist_profile" = [1, 2] }
//! random = { "plant.m[3]" = { uniform = [1.6, 2.4] } }
//!
//! [heldout]                              # the same form; never seen by the search. A grid
//! seed = 12                              #   or random it does not give is [training]'s:
//! runs = 4                               #   here, 4 new draws per disturbance
//! ```
//!
//! [`TuneSpec::parse`] refuses, naming the line and the key, whatever the
//! study spec refuses in the shared keys, and: an unknown key, a bound
//! that is not two finite numbers with lo < hi, a log scale whose bounds
//! are not > 0, a start outside the bounds, a budget below one generation,
//! `population` < 2, `sigma` outside (0, 1], a weight < 0, a key tuned
//! and also bound in `[fixed]`, `[training]` or `[heldout]`, a missing
//! `[tune]`, `[training]` or `[heldout]`. [`TuneSpec::check_variables`]
//! then checks every key against the model descriptions: the tuned ones
//! must be Real parameters or inputs whose declared range holds the bounds.

use std::borrow::Cow;
use std::collections::HashMap;
use std::path::Path;

use toml::de::DeValue;
use toml::Spanned;

use crate::master::System;
use crate::sweep::spec::{self as study, Ctx};
use crate::sweep::{Key, Spec, SpecError};

/// How a tuned parameter's bounds map onto the search's unit interval.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scale {
    /// value = lo + u (hi - lo)
    Linear,
    /// value = lo (hi / lo)^u: equal steps are equal ratios.
    Log,
}

/// One parameter to tune.
#[derive(Debug, Clone, PartialEq)]
pub struct Tuned {
    pub key: Key,
    pub lo: f64,
    pub hi: f64,
    pub scale: Scale,
    /// The first evaluation's value; `None`: the FMU's start value, read
    /// by [`TuneSpec::check_variables`].
    pub start: Option<f64>,
}

impl Tuned {
    /// The value at `u` in [0, 1].
    pub fn value(&self, u: f64) -> f64 {
        let v = match self.scale {
            Scale::Linear => self.lo + u * (self.hi - self.lo),
            Scale::Log => self.lo * (self.hi / self.lo).powf(u),
        };
        // Rounding must not step outside the declared bounds.
        v.clamp(self.lo, self.hi)
    }

    /// The inverse of [`Tuned::value`].
    pub fn unit(&self, v: f64) -> f64 {
        match self.scale {
            Scale::Linear => (v - self.lo) / (self.hi - self.lo),
            Scale::Log => (v / self.lo).ln() / (self.hi / self.lo).ln(),
        }
    }
}

/// The per-run error the objective takes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ErrorMetric {
    /// The worst axis's max |X - Xd| over t >= t_from.
    MaxAbs,
    /// The worst axis's RMS of X - Xd over t >= t_from.
    Rms,
}

/// How the runs of a set combine into one number.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Over {
    Worst,
    Mean,
}

/// J = over(error) + saturation * mean(sat_frac) + roughness * mean(u_tv),
/// or `failure` when a run fails.
#[derive(Debug, Clone, PartialEq)]
pub struct Objective {
    pub error: ErrorMetric,
    pub over: Over,
    pub saturation: f64,
    pub roughness: f64,
    pub failure: f64,
}

/// A checked tuning spec.
#[derive(Debug, Clone, PartialEq)]
pub struct TuneSpec {
    /// The search's seed.
    pub seed: u64,
    /// Loop runs the search may spend on the training set.
    pub budget: usize,
    /// CMA-ES lambda; `None`: 4 + floor(3 ln n).
    pub population: Option<usize>,
    /// The initial step in the unit box.
    pub sigma: f64,
    pub params: Vec<Tuned>,
    pub objective: Objective,
    /// The training scenarios as a study: the shared keys, then
    /// `[training]`'s grid, draws and seed.
    pub training: Spec,
    /// The held-out scenarios, the same way.
    pub heldout: Spec,
    /// The file `include` named, as it was read.
    pub include: Option<std::path::PathBuf>,
}

const SHARED: [&str; 11] = [
    "system",
    "plant",
    "controller",
    "torque",
    "start",
    "stop",
    "step",
    "order",
    "fixed",
    "metrics",
    "model_exchange",
];

const KNOWN: &str = "system, plant, controller, torque, start, stop, step, order, seed, budget, \
                     population, sigma, include, [fixed], [metrics], [model_exchange], [tune], \
                     [objective], [training], [heldout]";

/// A set's variation: `[training]` or `[heldout]`.
#[derive(Default)]
struct Variation {
    line: usize,
    seed: u64,
    runs: usize,
    grid: Option<Vec<(Key, Vec<study::Scalar>)>>,
    random: Option<Vec<(Key, study::Dist)>>,
}

impl Variation {
    /// Every line of the set (its keys') becomes `line`.
    fn relocate(&mut self, line: usize) {
        self.line = line;
        for k in self.grid.iter_mut().flatten().map(|(k, _)| k) {
            k.line = line;
        }
        for k in self.random.iter_mut().flatten().map(|(k, _)| k) {
            k.line = line;
        }
    }
}

type KeyRef<'a, 'i> = &'a Spanned<Cow<'i, str>>;
type ValueRef<'a, 'i> = &'a Spanned<DeValue<'i>>;

fn whole_number(
    ctx: &Ctx,
    key: KeyRef,
    v: ValueRef,
    what: &str,
    min: i64,
) -> Result<i64, SpecError> {
    match v.get_ref() {
        DeValue::Integer(_) => match study::scalar(v.get_ref()) {
            Some(study::Scalar::Int(i)) if i >= min => Ok(i),
            Some(study::Scalar::Int(i)) => {
                ctx.err(key.span(), format!("`{what}` must be >= {min}, not {i}"))
            }
            _ => ctx.err(key.span(), format!("`{what}` is out of range")),
        },
        other => ctx.err(
            key.span(),
            format!(
                "`{what}` must be an integer, not {}",
                study::type_name(other)
            ),
        ),
    }
}

fn real(ctx: &Ctx, key: KeyRef, v: ValueRef, what: &str) -> Result<f64, SpecError> {
    match study::number(v.get_ref()) {
        Some(x) => study::finite(ctx, key.span(), &format!("`{what}`"), x),
        None => ctx.err(
            key.span(),
            format!(
                "`{what}` must be a number, not {}",
                study::type_name(v.get_ref())
            ),
        ),
    }
}

fn parse_variation(ctx: &Ctx, key: KeyRef, v: ValueRef) -> Result<Variation, SpecError> {
    let set = key.get_ref().to_string();
    let mut out = Variation {
        line: ctx.line(key.span()),
        runs: 1,
        ..Variation::default()
    };
    for (k, x) in study::table(ctx, key, v)?.iter() {
        let what = format!("{set}.{}", k.get_ref());
        match k.get_ref().as_ref() {
            "seed" => out.seed = whole_number(ctx, k, x, &what, 0)? as u64,
            "runs" => out.runs = whole_number(ctx, k, x, &what, 1)? as usize,
            "grid" => out.grid = Some(study::parse_grid(ctx, k, x)?),
            "random" => out.random = Some(study::parse_random(ctx, k, x)?),
            other => {
                return ctx.err(
                    k.span(),
                    format!("unknown key `{set}.{other}` (known: seed, runs, grid, random)"),
                )
            }
        }
    }
    Ok(out)
}

fn parse_tuned(ctx: &Ctx, key: KeyRef, v: ValueRef) -> Result<Vec<Tuned>, SpecError> {
    let mut out = Vec::new();
    for (k, x) in study::table(ctx, key, v)?.iter() {
        let key = study::parse_key(ctx, k)?;
        let name = key.name.clone();
        let DeValue::Table(t) = x.get_ref() else {
            return ctx.err(
                k.span(),
                format!(
                    "`{name}`: a tuned parameter is {{ bounds = [lo, hi], scale = \"linear\" | \"log\", start = x }}, not {}",
                    study::type_name(x.get_ref())
                ),
            );
        };
        let (mut bounds, mut scale, mut start) = (None, Scale::Linear, None);
        for (f, y) in t.iter() {
            match f.get_ref().as_ref() {
                "bounds" => bounds = Some(study::pair(ctx, &name, "bounds", y)?),
                "scale" => {
                    scale = match y.get_ref() {
                        DeValue::String(s) if s == "linear" => Scale::Linear,
                        DeValue::String(s) if s == "log" => Scale::Log,
                        _ => {
                            return ctx.err(
                                f.span(),
                                format!("`{name}`: scale is \"linear\" or \"log\""),
                            )
                        }
                    }
                }
                "start" => start = Some(real(ctx, f, y, &format!("{name}: start"))?),
                other => {
                    return ctx.err(
                        f.span(),
                        format!("`{name}`: unknown field `{other}` (known: bounds, scale, start)"),
                    )
                }
            }
        }
        let Some((lo, hi)) = bounds else {
            return ctx.err(k.span(), format!("`{name}`: no bounds = [lo, hi]"));
        };
        if lo >= hi {
            return ctx.err(
                k.span(),
                format!("`{name}`: bounds = [{lo}, {hi}] is empty (lo must be below hi)"),
            );
        }
        if scale == Scale::Log && lo <= 0.0 {
            return ctx.err(
                k.span(),
                format!("`{name}`: a log scale needs bounds > 0, not [{lo}, {hi}]"),
            );
        }
        if let Some(s) = start {
            if !(lo..=hi).contains(&s) {
                return ctx.err(
                    k.span(),
                    format!("`{name}`: start {s} is outside the bounds [{lo}, {hi}]"),
                );
            }
        }
        out.push(Tuned {
            key,
            lo,
            hi,
            scale,
            start,
        });
    }
    if out.is_empty() {
        return ctx.err(key.span(), "`[tune]` names no parameter");
    }
    Ok(out)
}

fn parse_objective(ctx: &Ctx, key: KeyRef, v: ValueRef) -> Result<Objective, SpecError> {
    let mut o = Objective {
        error: ErrorMetric::MaxAbs,
        over: Over::Worst,
        saturation: 0.0,
        roughness: 0.0,
        failure: 1.0,
    };
    for (k, x) in study::table(ctx, key, v)?.iter() {
        let name = k.get_ref().as_ref();
        let what = format!("objective.{name}");
        let text = match x.get_ref() {
            DeValue::String(s) => Some(s.as_ref()),
            _ => None,
        };
        let weight = || -> Result<f64, SpecError> {
            let w = real(ctx, k, x, &what)?;
            if w < 0.0 {
                return ctx.err(k.span(), format!("`{what}` must be >= 0, not {w}"));
            }
            Ok(w)
        };
        match name {
            "error" => {
                o.error = match text {
                    Some("e_max") => ErrorMetric::MaxAbs,
                    Some("e_rms") => ErrorMetric::Rms,
                    _ => return ctx.err(k.span(), "`objective.error` is \"e_max\" or \"e_rms\""),
                }
            }
            "over" => {
                o.over = match text {
                    Some("worst") => Over::Worst,
                    Some("mean") => Over::Mean,
                    _ => return ctx.err(k.span(), "`objective.over` is \"worst\" or \"mean\""),
                }
            }
            "saturation" => o.saturation = weight()?,
            "roughness" => o.roughness = weight()?,
            "failure" => {
                o.failure = weight()?;
                if o.failure == 0.0 {
                    return ctx.err(k.span(), "`objective.failure` must be > 0: a failed run must cost");
                }
            }
            other => {
                return ctx.err(
                    k.span(),
                    format!(
                        "unknown key `objective.{other}` (known: error, over, saturation, roughness, failure)"
                    ),
                )
            }
        }
    }
    Ok(o)
}

/// `[objective]`, `[training]` or `[heldout]`, each given once (in the
/// spec or in the file it includes).
fn shared_tables(
    ctx: &Ctx,
    key: KeyRef,
    v: ValueRef,
    objective: &mut Option<Objective>,
    training: &mut Option<Variation>,
    heldout: &mut Option<Variation>,
) -> Result<(), SpecError> {
    let name = key.get_ref().as_ref();
    let twice = || {
        ctx.err(
            key.span(),
            format!("`[{name}]` is given twice (in the spec and in its include)"),
        )
    };
    match name {
        "objective" if objective.is_some() => twice(),
        "training" if training.is_some() => twice(),
        "heldout" if heldout.is_some() => twice(),
        "objective" => {
            *objective = Some(parse_objective(ctx, key, v)?);
            Ok(())
        }
        "training" => {
            *training = Some(parse_variation(ctx, key, v)?);
            Ok(())
        }
        _ => {
            *heldout = Some(parse_variation(ctx, key, v)?);
            Ok(())
        }
    }
}

impl TuneSpec {
    /// Reads and parses a spec file; relative paths are taken from its folder.
    pub fn read(path: &Path) -> Result<Self, SpecError> {
        study::read_file(path, Self::parse)
    }

    /// Parses `text`; relative paths are resolved against `base`.
    pub fn parse(text: &str, base: &Path) -> Result<Self, SpecError> {
        Self::parse_from(text, base, None)
    }

    /// [`TuneSpec::parse`] where the files of [`TuneSpec::files`] are
    /// `copies` (in that order: a Dask worker's copies), the included file
    /// among them: what the spec's paths name is taken from there.
    pub fn parse_with_copies(
        text: &str,
        base: &Path,
        copies: &[std::path::PathBuf],
    ) -> Result<Self, SpecError> {
        let spec = Self::parse_from(text, base, Some(copies))?;
        let system = spec.training.files().len();
        let whole = |message: String| SpecError { line: 0, message };
        if copies.len() != system + usize::from(spec.include.is_some()) {
            return Err(whole(format!(
                "{} copies for the spec's {} files",
                copies.len(),
                system + usize::from(spec.include.is_some())
            )));
        }
        spec.with_files(&copies[..system]).map_err(whole)
    }

    fn parse_from(
        text: &str,
        base: &Path,
        copies: Option<&[std::path::PathBuf]>,
    ) -> Result<Self, SpecError> {
        let mut include_path = None;
        let (mut seed, mut budget, mut population, mut sigma) = (0u64, None, None, 0.3);
        let (mut params, mut objective) = (None, None);
        let (mut training, mut heldout) = (None, None);
        let mut lines: HashMap<&'static str, usize> = HashMap::new();
        let mut hook = |ctx: &Ctx, key: KeyRef, v: ValueRef| -> Result<bool, SpecError> {
            // The keys a study spec has too are the study's to parse.
            let name = key.get_ref().as_ref();
            if SHARED.contains(&name) {
                return Ok(false);
            }
            match name {
                "seed" => seed = whole_number(ctx, key, v, "seed", 0)? as u64,
                "budget" => {
                    budget = Some(whole_number(ctx, key, v, "budget", 1)? as usize);
                    lines.insert("budget", ctx.line(key.span()));
                }
                "population" => population = Some(whole_number(ctx, key, v, "population", 2)? as usize),
                "sigma" => {
                    sigma = real(ctx, key, v, "sigma")?;
                    if !(sigma > 0.0 && sigma <= 1.0) {
                        return ctx.err(key.span(), format!("`sigma` must be in (0, 1], not {sigma}"));
                    }
                }
                "tune" => params = Some(parse_tuned(ctx, key, v)?),
                "objective" | "training" | "heldout" => {
                    shared_tables(ctx, key, v, &mut objective, &mut training, &mut heldout)?
                }
                "include" => {
                    let DeValue::String(file) = v.get_ref() else {
                        return ctx.err(key.span(), "`include` is a path (a string)");
                    };
                    // The include is the last of the files (TuneSpec::files).
                    let path = match copies.and_then(|c| c.last()) {
                        Some(copy) => copy.clone(),
                        None => base.join(file.as_ref()),
                    };
                    let shown = path.display().to_string();
                    include_path = Some(path.clone());
                    let text = std::fs::read_to_string(&path).map_err(|e| SpecError {
                        line: ctx.line(key.span()),
                        message: format!("`include`: cannot read {shown}: {e}"),
                    })?;
                    let before = (training.is_some(), heldout.is_some());
                    // The included file's errors name its own lines.
                    let mut inner = || -> Result<(), SpecError> {
                        let ictx = Ctx { text: &text };
                        let doc = toml::de::DeTable::parse(&text).map_err(|e| SpecError {
                            line: e.span().map(|s| study::line_of(&text, s.start)).unwrap_or(0),
                            message: format!("not TOML: {}", e.message()),
                        })?;
                        for (k, x) in doc.get_ref().iter() {
                            match k.get_ref().as_ref() {
                                "objective" | "training" | "heldout" => shared_tables(
                                    &ictx,
                                    k,
                                    x,
                                    &mut objective,
                                    &mut training,
                                    &mut heldout,
                                )?,
                                other => {
                                    return ictx.err(
                                        k.span(),
                                        format!(
                                            "unknown key `{other}` (an included file holds [objective], [training], [heldout])"
                                        ),
                                    )
                                }
                            }
                        }
                        Ok(())
                    };
                    // Named by the include line, then the included file's own.
                    inner().map_err(|e| SpecError {
                        line: ctx.line(key.span()),
                        message: format!("in {shown}:{}: {}", e.line, e.message),
                    })?;
                    // The model descriptions are checked later, against keys
                    // whose lines are the included file's: they are named by
                    // the spec's include line instead, not by a line of the
                    // spec that says something else.
                    let here = ctx.line(key.span());
                    for (set, had) in [(&mut training, before.0), (&mut heldout, before.1)] {
                        if let (Some(v), false) = (set.as_mut(), had) {
                            v.relocate(here);
                        }
                    }
                }
                "runs" | "grid" | "random" => {
                    return ctx.err(
                        key.span(),
                        format!(
                            "`{name}` goes in `[training]` or `[heldout]` in a tuning spec (the scenarios to tune on, and those held out)"
                        ),
                    )
                }
                other => return ctx.err(key.span(), format!("unknown key `{other}` (known: {KNOWN})")),
            }
            Ok(true)
        };
        let base_spec = Spec::parse_with(text, base, &mut hook)?;
        let whole = |m: &str| SpecError {
            line: 0,
            message: m.into(),
        };
        let params = params.ok_or_else(|| whole("no `[tune]`: name the parameters to tune"))?;
        let training =
            training.ok_or_else(|| whole("no `[training]`: the scenarios to tune on"))?;
        let heldout =
            heldout.ok_or_else(|| whole("no `[heldout]`: the scenarios to judge the result on"))?;
        let budget =
            budget.ok_or_else(|| whole("no `budget`: the loop runs the search may spend"))?;
        // What [heldout] does not give is [training]'s: by default the
        // held-out runs are new draws of the same scenarios.
        let mut heldout = heldout;
        if heldout.grid.is_none() {
            heldout.grid = training.grid.clone();
        }
        if heldout.random.is_none() {
            heldout.random = training.random.clone();
        }
        let set = |v: Variation| {
            let mut s = base_spec.clone();
            s.seed = v.seed;
            s.runs = v.runs;
            s.grid = v.grid.unwrap_or_default();
            s.random = v.random.unwrap_or_default();
            s
        };
        let (training_line, heldout_line) = (training.line, heldout.line);
        let spec = TuneSpec {
            seed,
            budget,
            population,
            sigma,
            params,
            objective: objective.unwrap_or(Objective {
                error: ErrorMetric::MaxAbs,
                over: Over::Worst,
                saturation: 0.0,
                roughness: 0.0,
                failure: 1.0,
            }),
            training: set(training),
            heldout: set(heldout),
            include: include_path,
        };
        // A key is bound once: tuned, fixed, or varied by a set (the two
        // sets may vary the same key: that is their point).
        let mut first: HashMap<&str, (usize, &str)> = HashMap::new();
        for (k, _) in &spec.training.fixed {
            first.insert(&k.name, (k.line, "[fixed]"));
        }
        for t in &spec.params {
            if let Some((line, w)) = first.insert(&t.key.name, (t.key.line, "[tune]")) {
                return Err(SpecError {
                    line: t.key.line,
                    message: format!(
                        "`{}` is tuned and also bound in {w} (line {line})",
                        t.key.name
                    ),
                });
            }
        }
        for (set, what) in [(&spec.training, "[training]"), (&spec.heldout, "[heldout]")] {
            let mut own: HashMap<&str, usize> = HashMap::new();
            for k in set
                .grid
                .iter()
                .map(|(k, _)| k)
                .chain(set.random.iter().map(|(k, _)| k))
            {
                if let Some((line, w)) = first.get(k.name.as_str()) {
                    return Err(SpecError {
                        line: k.line,
                        message: format!(
                            "`{}` is varied by {what} and also bound in {w} (line {line})",
                            k.name
                        ),
                    });
                }
                if let Some(line) = own.insert(&k.name, k.line) {
                    return Err(SpecError {
                        line: k.line,
                        message: format!(
                            "`{}` is bound twice in {what} (first on line {line})",
                            k.name
                        ),
                    });
                }
            }
        }
        let n_train = spec.training.n_runs();
        let evaluations = budget / n_train;
        let needed = 1 + spec.population();
        if evaluations < needed {
            return Err(SpecError {
                line: lines.get("budget").copied().unwrap_or(training_line),
                message: format!(
                    "`budget` = {budget} loop runs is {evaluations} evaluation(s) of the {n_train} training runs; \
                     the defaults and one generation of {} need {} runs",
                    spec.population(),
                    needed * n_train
                ),
            });
        }
        if spec.heldout.n_runs() > 100_000 {
            return Err(SpecError {
                line: heldout_line,
                message: "`[heldout]` has more than 1e5 runs".into(),
            });
        }
        Ok(spec)
    }

    /// The files the loop needs (an SSP, or the two FMUs).
    /// The files the spec reads: the loop's (an SSP, or the two FMUs), then
    /// the included file if there is one.
    pub fn files(&self) -> Vec<std::path::PathBuf> {
        let mut f = self.training.files();
        f.extend(self.include.clone());
        f
    }

    /// The same spec with the loop's files at other places.
    pub fn with_files(&self, files: &[std::path::PathBuf]) -> Result<Self, String> {
        let mut s = self.clone();
        s.training = self.training.with_files(files)?;
        s.heldout = self.heldout.with_files(files)?;
        Ok(s)
    }

    /// CMA-ES lambda.
    pub fn population(&self) -> usize {
        self.population
            .unwrap_or_else(|| super::cmaes::default_population(self.params.len()))
    }

    /// Generations of the search: the budget rounded down to whole
    /// generations after the first evaluation (the defaults).
    pub fn generations(&self) -> usize {
        (self.budget / self.training.n_runs() - 1) / self.population()
    }

    /// Evaluations of the search, the defaults' included.
    pub fn evaluations(&self) -> usize {
        1 + self.generations() * self.population()
    }

    /// Checks every key against the model descriptions of `system`'s FMUs
    /// (the sets' keys as a study's; each tuned key a Real parameter or
    /// input whose declared range holds its bounds) and fills in the start
    /// values not given from the FMUs' own.
    pub fn check_variables(&mut self, system: &System) -> Result<(), SpecError> {
        self.training.check_variables(system)?;
        self.heldout.check_variables(system)?;
        let mut tables = HashMap::new();
        for c in &system.components {
            let t = study::declared_variables(&c.fmu).map_err(|m| SpecError {
                line: 0,
                message: m,
            })?;
            tables.insert(c.name.clone(), t);
        }
        for t in &mut self.params {
            let k = &t.key;
            let err = |m: String| SpecError {
                line: k.line,
                message: format!("`{}`: {m}", k.name),
            };
            let Some(vars) = tables.get(&k.component) else {
                let mut names: Vec<&str> = tables.keys().map(String::as_str).collect();
                names.sort();
                return Err(err(format!(
                    "the system has no instance `{}` (it has {})",
                    k.component,
                    names.join(", ")
                )));
            };
            let Some(d) = vars.get(&k.variable) else {
                return Err(err(format!(
                    "`{}` declares no variable `{}`",
                    k.component, k.variable
                )));
            };
            if !(d.causality == "parameter" || d.causality == "input") {
                return Err(err(format!(
                    "`{}` is an {} ({}), not a parameter or an input",
                    k.variable, d.causality, d.variability
                )));
            }
            if d.ty != "Real" {
                return Err(err(format!(
                    "only Real variables are tuned; `{}` is a {}",
                    k.variable, d.ty
                )));
            }
            for (x, what) in [(t.lo, "lower"), (t.hi, "upper")] {
                if d.min.is_some_and(|m| x < m) || d.max.is_some_and(|m| x > m) {
                    let b =
                        |v: Option<f64>, inf: &str| v.map(|v| v.to_string()).unwrap_or(inf.into());
                    return Err(err(format!(
                        "the {what} bound {x} is outside the declared range [{}, {}]",
                        b(d.min, "-inf"),
                        b(d.max, "inf")
                    )));
                }
            }
            // The loop's default: the system's binding (an SSP's parameter
            // set; [fixed] cannot bind a tuned key), else the FMU's start.
            let bound = system
                .parameters
                .iter()
                .find(|p| p.component == k.component && p.variable == k.variable)
                .and_then(|p| p.value.parse::<f64>().ok());
            let (start, whose) = match (t.start, bound, d.start) {
                (Some(s), _, _) => (s, "the spec's start"),
                (None, Some(s), _) => (s, "the system's binding"),
                (None, None, Some(s)) => (s, "the FMU's start value"),
                (None, None, None) => {
                    return Err(err("the FMU declares no start value: give `start`".into()))
                }
            };
            if !(t.lo..=t.hi).contains(&start) {
                return Err(err(format!(
                    "the default {start} ({whose}) is outside the bounds [{}, {}]: \
                     widen them or give `start`",
                    t.lo, t.hi
                )));
            }
            t.start = Some(start);
        }
        Ok(())
    }
}
