//! The study spec (TOML): what to run, what to vary, how to judge it.
//!
//! ```toml
//! system = "build/AfsmcLoop.ssp"   # or plant = "...fmu", controller = "...fmu" (torque = true)
//! stop = 10.0
//! step = 1e-3
//! seed = 1
//! runs = 1000                       # Monte Carlo draws per grid point (1 when absent)
//! [fixed]                           # bindings for every run
//! "plant.dist_profile" = 2
//! [grid]                            # every combination
//! "controller.alpha[1]" = [10.0, 20.0, 40.0]
//! [random]                          # drawn per run
//! "plant.m[3]" = { uniform = [1.6, 2.4] }
//! "plant.R[1]" = { normal = [2.03, 0.1] }
//! [metrics]
//! t_from = 2.0
//! [model_exchange]                  # optional: components the master integrates
//! instances = ["plant"]             # or "all"
//! integrator = "tsit5"              # tsit5, dopri45, bs23, rk4, rosw
//! rtol = 1e-8                       # atol, h_max, max_steps, rk4_substeps too
//! ```
//!
//! [`Spec::parse`] checks everything it can before a run starts: the keys
//! and their types, the times, the distributions; [`Spec::check_variables`]
//! then checks every `instance.variable` against the FMUs' model
//! descriptions (a variable that exists, is a parameter or an input, has a
//! value of its type, and a value or a range inside the declared min and
//! max). Every refusal names the key and its line in the spec.
//!
//! A normal draw is unbounded, so it is not checked against min and max: a
//! draw the FMU refuses is a failed run, recorded in runs.csv.

use std::collections::HashMap;
use std::io::Read;
use std::path::{Path, PathBuf};

use toml::de::{DeTable, DeValue};
use toml::Spanned;

use crate::master::model_exchange as me;
use crate::master::{ModelExchange, Order, System};
use crate::ssp::{self, loops};

/// Where the system comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum Source {
    Ssp(PathBuf),
    Pair {
        plant: PathBuf,
        controller: PathBuf,
        torque: bool,
    },
}

/// One varied or fixed binding: `instance.variable` as the spec names it.
#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    /// The key as written in the spec (`controller.alpha[1]`): the column name.
    pub name: String,
    pub component: String,
    pub variable: String,
    /// 1-based line of the key in the spec.
    pub line: usize,
}

/// A value given in the spec.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Scalar {
    Int(i64),
    Float(f64),
    Bool(bool),
}

impl Scalar {
    pub fn as_f64(self) -> f64 {
        match self {
            Scalar::Int(i) => i as f64,
            Scalar::Float(x) => x,
            Scalar::Bool(b) => f64::from(u8::from(b)),
        }
    }

    /// The text the master parses with the variable's declared type: the
    /// shortest round-trip decimal for a float.
    pub fn text(self) -> String {
        match self {
            Scalar::Int(i) => i.to_string(),
            Scalar::Float(x) => format!("{x:?}"),
            Scalar::Bool(b) => b.to_string(),
        }
    }
}

/// A distribution of a `[random]` key.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Dist {
    /// Uniform on [lo, hi].
    Uniform(f64, f64),
    /// Normal with mean and standard deviation.
    Normal(f64, f64),
}

/// A parsed and checked study.
#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub source: Source,
    pub start: f64,
    pub stop: f64,
    pub step: f64,
    pub order: Order,
    pub seed: u64,
    /// Draws per grid point.
    pub runs: usize,
    pub fixed: Vec<(Key, Scalar)>,
    pub grid: Vec<(Key, Vec<Scalar>)>,
    pub random: Vec<(Key, Dist)>,
    pub t_from: f64,
    /// `[model_exchange]`: the components the master integrates itself and
    /// its integrator, for every run.
    pub model_exchange: ModelExchange,
}

/// A refusal: the line (1-based, 0 for the spec as a whole) and the text.
#[derive(Debug, Clone, PartialEq)]
pub struct SpecError {
    pub line: usize,
    pub message: String,
}

impl std::fmt::Display for SpecError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.line == 0 {
            f.write_str(&self.message)
        } else {
            write!(f, "line {}: {}", self.line, self.message)
        }
    }
}

impl std::error::Error for SpecError {}

impl SpecError {
    /// The refusal as a command line prints it: `file:line: message`, or
    /// the message alone when it is about the whole file.
    pub fn at(&self, file: &str) -> String {
        if self.line == 0 {
            self.message.clone()
        } else {
            format!("{file}:{}: {}", self.line, self.message)
        }
    }
}

pub(crate) fn line_of(text: &str, offset: usize) -> usize {
    text[..offset.min(text.len())]
        .bytes()
        .filter(|&b| b == b'\n')
        .count()
        + 1
}

/// A top-level key's handler for [`Spec::parse_with`].
pub(crate) type Hook<'h> = dyn FnMut(
        &Ctx,
        &Spanned<std::borrow::Cow<'_, str>>,
        &Spanned<DeValue<'_>>,
    ) -> Result<bool, SpecError>
    + 'h;

pub(crate) struct Ctx<'a> {
    pub(crate) text: &'a str,
}

impl Ctx<'_> {
    pub(crate) fn err<T>(
        &self,
        span: std::ops::Range<usize>,
        msg: impl Into<String>,
    ) -> Result<T, SpecError> {
        Err(SpecError {
            line: line_of(self.text, span.start),
            message: msg.into(),
        })
    }

    pub(crate) fn line(&self, span: std::ops::Range<usize>) -> usize {
        line_of(self.text, span.start)
    }
}

pub(crate) fn type_name(v: &DeValue) -> &'static str {
    match v {
        DeValue::String(_) => "a string",
        DeValue::Integer(_) => "an integer",
        DeValue::Float(_) => "a float",
        DeValue::Boolean(_) => "a boolean",
        DeValue::Datetime(_) => "a date",
        DeValue::Array(_) => "an array",
        DeValue::Table(_) => "a table",
    }
}

pub(crate) fn scalar(v: &DeValue) -> Option<Scalar> {
    match v {
        DeValue::Integer(i) => i64::from_str_radix(i.as_str(), i.radix())
            .ok()
            .map(Scalar::Int),
        DeValue::Float(x) => x.as_str().parse::<f64>().ok().map(Scalar::Float),
        DeValue::Boolean(b) => Some(Scalar::Bool(*b)),
        _ => None,
    }
}

pub(crate) fn number(v: &DeValue) -> Option<f64> {
    match scalar(v)? {
        Scalar::Bool(_) => None,
        s => Some(s.as_f64()),
    }
}

pub(crate) fn table<'t, 'i>(
    ctx: &Ctx,
    key: &Spanned<std::borrow::Cow<'i, str>>,
    v: &'t Spanned<DeValue<'i>>,
) -> Result<&'t DeTable<'i>, SpecError> {
    match v.get_ref() {
        DeValue::Table(t) => Ok(t),
        other => ctx.err(
            key.span(),
            format!(
                "`{}` must be a table, not {}",
                key.get_ref(),
                type_name(other)
            ),
        ),
    }
}

/// `[model_exchange]`: `instances` (a component's name, `"all"`, or an
/// array of names), `integrator`, `rtol`, `atol`, `h_max`, `max_steps`,
/// `rk4_substeps`; what is not given is `afsmc simulate`'s default.
fn parse_model_exchange(
    ctx: &Ctx,
    key: &Spanned<std::borrow::Cow<'_, str>>,
    v: &Spanned<DeValue<'_>>,
) -> Result<ModelExchange, SpecError> {
    let d = me::DEFAULT_INTEGRATOR;
    let (mut rtol, mut atol) = d.method.tolerances().unwrap_or((1e-8, 1e-8));
    let (mut h_max, mut max_steps, mut substeps) = (d.h_max, d.max_steps, me::DEFAULT_RK4_SUBSTEPS);
    let mut method = "tsit5".to_owned();
    let mut instances = Vec::new();
    for (k, x) in table(ctx, key, v)?.iter() {
        let name = k.get_ref().as_ref();
        let num = || match number(x.get_ref()) {
            Some(n) => finite(ctx, k.span(), &format!("`model_exchange.{name}`"), n),
            None => ctx.err(
                k.span(),
                format!(
                    "`model_exchange.{name}` must be a number, not {}",
                    type_name(x.get_ref())
                ),
            ),
        };
        let count = || match x.get_ref() {
            DeValue::Integer(_) => match scalar(x.get_ref()) {
                Some(Scalar::Int(i)) if (1..=i64::from(u32::MAX)).contains(&i) => Ok(i as u32),
                _ => ctx.err(
                    k.span(),
                    format!("`model_exchange.{name}` must be in [1, {}]", u32::MAX),
                ),
            },
            other => ctx.err(
                k.span(),
                format!(
                    "`model_exchange.{name}` must be an integer, not {}",
                    type_name(other)
                ),
            ),
        };
        match name {
            "instances" => {
                let names = match x.get_ref() {
                    DeValue::String(s) => Some(vec![s.to_string()]),
                    DeValue::Array(a) => a
                        .iter()
                        .map(|e| match e.get_ref() {
                            DeValue::String(s) => Some(s.to_string()),
                            _ => None,
                        })
                        .collect(),
                    _ => None,
                };
                let Some(names) = names else {
                    return ctx.err(
                        k.span(),
                        format!(
                            "`model_exchange.instances` is a component's name, \"all\" or an \
                             array of names, not {}",
                            type_name(x.get_ref())
                        ),
                    );
                };
                instances = names;
            }
            "integrator" => match x.get_ref() {
                DeValue::String(s) => method = s.to_string(),
                other => {
                    return ctx.err(
                        k.span(),
                        format!(
                            "`model_exchange.integrator` must be a string, not {}",
                            type_name(other)
                        ),
                    )
                }
            },
            "rtol" => rtol = num()?,
            "atol" => atol = num()?,
            "h_max" => h_max = num()?,
            "max_steps" => max_steps = count()?,
            "rk4_substeps" => substeps = count()?,
            other => {
                return ctx.err(
                    k.span(),
                    format!(
                        "unknown key `model_exchange.{other}` (known: instances, integrator, \
                         rtol, atol, h_max, max_steps, rk4_substeps)"
                    ),
                )
            }
        }
    }
    let integrator = ModelExchange::integrator_named(
        &method, rtol, atol, h_max, max_steps, substeps,
    )
    .map_err(|e| SpecError {
        line: ctx.line(key.span()),
        message: format!("`[model_exchange]`: {e}"),
    })?;
    Ok(ModelExchange {
        instances,
        integrator,
    })
}

pub(crate) fn parse_key(
    ctx: &Ctx,
    key: &Spanned<std::borrow::Cow<'_, str>>,
) -> Result<Key, SpecError> {
    let name = key.get_ref().to_string();
    match name.split_once('.') {
        Some((c, v)) if !c.is_empty() && !v.is_empty() => Ok(Key {
            component: c.to_owned(),
            variable: v.to_owned(),
            line: ctx.line(key.span()),
            name,
        }),
        _ => ctx.err(
            key.span(),
            format!("`{name}`: expected \"instance.variable\" (quoted, e.g. \"plant.m[3]\")"),
        ),
    }
}

pub(crate) fn finite(
    ctx: &Ctx,
    span: std::ops::Range<usize>,
    what: &str,
    x: f64,
) -> Result<f64, SpecError> {
    if x.is_finite() {
        Ok(x)
    } else {
        ctx.err(span, format!("{what} must be finite, not {x}"))
    }
}

pub(crate) fn pair(
    ctx: &Ctx,
    key: &str,
    kind: &str,
    v: &Spanned<DeValue>,
) -> Result<(f64, f64), SpecError> {
    if let DeValue::Array(a) = v.get_ref() {
        if a.len() == 2 {
            if let (Some(x), Some(y)) = (number(a[0].get_ref()), number(a[1].get_ref())) {
                let what = format!("`{key}`: {kind}");
                return Ok((
                    finite(ctx, v.span(), &what, x)?,
                    finite(ctx, v.span(), &what, y)?,
                ));
            }
        }
    }
    ctx.err(
        v.span(),
        format!("`{key}`: {kind} takes two numbers, [a, b]"),
    )
}

/// `[fixed]` (or a set's `fixed` table): its entries in the spec's order.
pub(crate) fn parse_fixed(
    ctx: &Ctx,
    key: &Spanned<std::borrow::Cow<'_, str>>,
    v: &Spanned<DeValue<'_>>,
) -> Result<Vec<(Key, Scalar)>, SpecError> {
    let mut out = Vec::new();
    for (k, x) in table(ctx, key, v)?.iter() {
        let key = parse_key(ctx, k)?;
        let s = match scalar(x.get_ref()) {
            Some(s) => s,
            None => {
                return ctx.err(
                    k.span(),
                    format!(
                        "`{}`: a fixed value is a number or a boolean, not {}",
                        key.name,
                        type_name(x.get_ref())
                    ),
                )
            }
        };
        out.push((key, s));
    }
    Ok(out)
}

/// `[grid]` (or a set's `grid` table): its entries in the spec's order.
pub(crate) fn parse_grid(
    ctx: &Ctx,
    key: &Spanned<std::borrow::Cow<'_, str>>,
    v: &Spanned<DeValue<'_>>,
) -> Result<Vec<(Key, Vec<Scalar>)>, SpecError> {
    let mut out = Vec::new();
    for (k, x) in table(ctx, key, v)?.iter() {
        let key = parse_key(ctx, k)?;
        let values = match x.get_ref() {
            DeValue::Array(a) if !a.is_empty() => a
                .iter()
                .map(|e| scalar(e.get_ref()))
                .collect::<Option<Vec<_>>>(),
            _ => None,
        };
        let Some(values) = values else {
            return ctx.err(
                k.span(),
                format!(
                    "`{}`: a grid is a non-empty array of numbers or booleans, not {}",
                    key.name,
                    type_name(x.get_ref())
                ),
            );
        };
        for s in &values {
            if let Scalar::Float(f) = s {
                finite(ctx, k.span(), &format!("`{}`", key.name), *f)?;
            }
        }
        out.push((key, values));
    }
    Ok(out)
}

/// `[random]` (or a set's `random` table): its entries in the spec's order.
pub(crate) fn parse_random(
    ctx: &Ctx,
    key: &Spanned<std::borrow::Cow<'_, str>>,
    v: &Spanned<DeValue<'_>>,
) -> Result<Vec<(Key, Dist)>, SpecError> {
    let mut out = Vec::new();
    for (k, x) in table(ctx, key, v)?.iter() {
        let key = parse_key(ctx, k)?;
        let dist = match x.get_ref() {
            DeValue::Table(t) if t.len() == 1 => {
                let (kind, args) = t.iter().next().expect("one entry");
                match kind.get_ref().as_ref() {
                    "uniform" => {
                        let (lo, hi) = pair(ctx, &key.name, "uniform", args)?;
                        if lo > hi {
                            return ctx.err(
                                k.span(),
                                format!(
                                    "`{}`: uniform = [{lo}, {hi}] is empty (the lower bound is above the upper)",
                                    key.name
                                ),
                            );
                        }
                        Dist::Uniform(lo, hi)
                    }
                    "normal" => {
                        let (m, sd) = pair(ctx, &key.name, "normal", args)?;
                        if sd < 0.0 {
                            return ctx.err(
                                k.span(),
                                format!(
                                    "`{}`: normal = [{m}, {sd}]: the standard deviation must be >= 0",
                                    key.name
                                ),
                            );
                        }
                        Dist::Normal(m, sd)
                    }
                    other => {
                        return ctx.err(
                            kind.span(),
                            format!(
                                "`{}`: unknown distribution `{other}` (uniform = [lo, hi] or normal = [mean, sd])",
                                key.name
                            ),
                        )
                    }
                }
            }
            other => {
                return ctx.err(
                    k.span(),
                    format!(
                        "`{}`: a draw is one of {{ uniform = [lo, hi] }} or {{ normal = [mean, sd] }}, not {}",
                        key.name,
                        match other {
                            DeValue::Table(_) => "a table of another shape",
                            o => type_name(o),
                        }
                    ),
                )
            }
        };
        out.push((key, dist));
    }
    Ok(out)
}

/// Reads the spec file at `path` and parses it with `parse`, relative
/// paths taken from its folder; a refusal of the whole file names it.
pub(crate) fn read_file<T>(
    path: &Path,
    parse: impl FnOnce(&str, &Path) -> Result<T, SpecError>,
) -> Result<T, SpecError> {
    let text = std::fs::read_to_string(path).map_err(|e| SpecError {
        line: 0,
        message: format!("cannot read {}: {e}", path.display()),
    })?;
    let base = path.parent().unwrap_or(Path::new(""));
    parse(&text, base).map_err(|e| SpecError {
        line: e.line,
        message: if e.line == 0 {
            format!("{}: {}", path.display(), e.message)
        } else {
            e.message
        },
    })
}

impl Spec {
    /// Reads and parses a spec file; relative paths are taken from the
    /// spec's folder.
    pub fn read(path: &Path) -> Result<Self, SpecError> {
        read_file(path, Self::parse)
    }

    /// Parses `text`; relative paths are resolved against `base`.
    pub fn parse(text: &str, base: &Path) -> Result<Self, SpecError> {
        Self::parse_with(text, base, &mut |_, _, _| Ok(false))
    }

    /// [`Spec::parse`] with `hook` offered every top-level key first: a
    /// spec that extends this one (the tuner's) takes its own keys there
    /// (returning `true`) and refuses the ones it does not take.
    pub(crate) fn parse_with(text: &str, base: &Path, hook: &mut Hook) -> Result<Self, SpecError> {
        let ctx = Ctx { text };
        let doc = DeTable::parse(text).map_err(|e| SpecError {
            line: e.span().map(|s| line_of(text, s.start)).unwrap_or(0),
            message: format!("not TOML: {}", e.message()),
        })?;
        let doc = doc.get_ref();
        let path = |v: &Spanned<DeValue>, key: &Spanned<std::borrow::Cow<str>>| match v.get_ref() {
            DeValue::String(s) => Ok(base.join(s.as_ref())),
            other => ctx.err(
                key.span(),
                format!(
                    "`{}` must be a path (a string), not {}",
                    key.get_ref(),
                    type_name(other)
                ),
            ),
        };
        let mut spec = Spec {
            source: Source::Ssp(PathBuf::new()),
            start: 0.0,
            stop: 10.0,
            step: 1e-3,
            order: Order::GaussSeidel,
            seed: 0,
            runs: 1,
            fixed: Vec::new(),
            grid: Vec::new(),
            random: Vec::new(),
            t_from: 2.0,
            model_exchange: ModelExchange::default(),
        };
        let (mut system, mut plant, mut controller, mut torque) = (None, None, None, None);
        let mut seen_stop = false;
        let mut seen_t_from: Option<usize> = None;
        let mut names: HashMap<String, usize> = HashMap::new();
        let mut enrol = |k: &Key| -> Result<(), SpecError> {
            if let Some(first) = names.insert(k.name.clone(), k.line) {
                return Err(SpecError {
                    line: k.line,
                    message: format!("`{}` is bound twice (first on line {first})", k.name),
                });
            }
            Ok(())
        };
        for (key, v) in doc.iter() {
            if hook(&ctx, key, v)? {
                continue;
            }
            let name = key.get_ref().as_ref();
            let num = |what: &str| -> Result<f64, SpecError> {
                match number(v.get_ref()) {
                    Some(x) => finite(&ctx, key.span(), &format!("`{what}`"), x),
                    None => ctx.err(
                        key.span(),
                        format!("`{what}` must be a number, not {}", type_name(v.get_ref())),
                    ),
                }
            };
            let count = |what: &str| -> Result<i64, SpecError> {
                match v.get_ref() {
                    DeValue::Integer(_) => match scalar(v.get_ref()) {
                        Some(Scalar::Int(i)) => Ok(i),
                        _ => ctx.err(key.span(), format!("`{what}` is out of range")),
                    },
                    other => ctx.err(
                        key.span(),
                        format!("`{what}` must be an integer, not {}", type_name(other)),
                    ),
                }
            };
            match name {
                "system" => system = Some(path(v, key)?),
                "plant" => plant = Some(path(v, key)?),
                "controller" => controller = Some(path(v, key)?),
                "torque" => match v.get_ref() {
                    DeValue::Boolean(b) => torque = Some((*b, ctx.line(key.span()))),
                    other => {
                        return ctx.err(
                            key.span(),
                            format!("`torque` must be true or false, not {}", type_name(other)),
                        )
                    }
                },
                "start" => spec.start = num("start")?,
                "stop" => {
                    spec.stop = num("stop")?;
                    seen_stop = true;
                }
                "step" => spec.step = num("step")?,
                "order" => match v.get_ref() {
                    DeValue::String(s) => {
                        spec.order = s.parse().map_err(|e: String| SpecError {
                            line: ctx.line(key.span()),
                            message: format!("`order`: {e}"),
                        })?
                    }
                    other => {
                        return ctx.err(
                            key.span(),
                            format!("`order` must be a string, not {}", type_name(other)),
                        )
                    }
                },
                "seed" => {
                    let s = count("seed")?;
                    if s < 0 {
                        return ctx.err(key.span(), format!("`seed` must be >= 0, not {s}"));
                    }
                    spec.seed = s as u64;
                }
                "runs" => {
                    let n = count("runs")?;
                    if n < 1 {
                        return ctx.err(key.span(), format!("`runs` must be >= 1, not {n}"));
                    }
                    spec.runs = n as usize;
                }
                "fixed" => {
                    for (k, x) in parse_fixed(&ctx, key, v)? {
                        enrol(&k)?;
                        spec.fixed.push((k, x));
                    }
                }
                "grid" => {
                    for (k, x) in parse_grid(&ctx, key, v)? {
                        enrol(&k)?;
                        spec.grid.push((k, x));
                    }
                }
                "random" => {
                    for (k, x) in parse_random(&ctx, key, v)? {
                        enrol(&k)?;
                        spec.random.push((k, x));
                    }
                }
                "metrics" => {
                    for (k, x) in table(&ctx, key, v)?.iter() {
                        match k.get_ref().as_ref() {
                            "t_from" => match number(x.get_ref()) {
                                Some(t) => {
                                    spec.t_from = finite(&ctx, k.span(), "`t_from`", t)?;
                                    seen_t_from = Some(ctx.line(k.span()));
                                }
                                None => {
                                    return ctx.err(
                                        k.span(),
                                        format!(
                                            "`t_from` must be a number, not {}",
                                            type_name(x.get_ref())
                                        ),
                                    )
                                }
                            },
                            other => {
                                return ctx.err(
                                    k.span(),
                                    format!("unknown key `metrics.{other}` (known: t_from)"),
                                )
                            }
                        }
                    }
                }
                "model_exchange" => {
                    spec.model_exchange = parse_model_exchange(&ctx, key, v)?;
                }
                other => {
                    return ctx.err(
                        key.span(),
                        format!(
                            "unknown key `{other}` (known: system, plant, controller, torque, start, stop, step, order, seed, runs, [fixed], [grid], [random], [metrics], [model_exchange])"
                        ),
                    )
                }
            }
        }
        let whole = |m: String| SpecError {
            line: 0,
            message: m,
        };
        spec.source = match (system, plant, controller) {
            (Some(s), None, None) => {
                if let Some((_, line)) = torque {
                    return Err(SpecError {
                        line,
                        message: "`torque` goes with plant and controller, not with system (the SSP has its connections)".into(),
                    });
                }
                Source::Ssp(s)
            }
            (None, Some(p), Some(c)) => Source::Pair {
                plant: p,
                controller: c,
                torque: torque.map(|t| t.0).unwrap_or(false),
            },
            (None, None, None) => {
                return Err(whole(
                    "no system: give `system = \"....ssp\"` or `plant` and `controller`".into(),
                ))
            }
            _ => {
                return Err(whole(
                    "give either `system` or both `plant` and `controller`".into(),
                ))
            }
        };
        let line_of_key = |k: &str| {
            doc.iter()
                .find(|(key, _)| key.get_ref().as_ref() == k)
                .map(|(key, _)| ctx.line(key.span()))
                .unwrap_or(0)
        };
        if spec.step <= 0.0 {
            return Err(SpecError {
                line: line_of_key("step"),
                message: format!("`step` must be > 0, not {}", spec.step),
            });
        }
        if spec.stop <= spec.start {
            return Err(SpecError {
                line: line_of_key(if seen_stop { "stop" } else { "start" }),
                message: format!(
                    "`stop` ({}) must be after `start` ({})",
                    spec.stop, spec.start
                ),
            });
        }
        let n = ((spec.stop - spec.start) / spec.step).round();
        if (spec.start + n * spec.step - spec.stop).abs() > 1e-9 * spec.stop.abs().max(1.0) {
            let step_line = line_of_key("step");
            return Err(SpecError {
                line: if step_line > 0 {
                    step_line
                } else {
                    line_of_key("stop")
                },
                message: format!(
                    "`stop` ({}) is not a whole number of steps ({}) from `start` ({})",
                    spec.stop, spec.step, spec.start
                ),
            });
        }
        if spec.t_from < spec.start || spec.t_from >= spec.stop {
            return Err(SpecError {
                line: seen_t_from.unwrap_or(0),
                message: format!(
                    "`t_from` ({}) must be in [start, stop) = [{}, {})",
                    spec.t_from, spec.start, spec.stop
                ),
            });
        }
        let points = spec
            .grid
            .iter()
            .try_fold(1usize, |acc, (_, v)| acc.checked_mul(v.len()))
            .and_then(|p| p.checked_mul(spec.runs));
        match points {
            Some(n) if n <= 100_000_000 => {}
            _ => {
                return Err(whole(
                    "the study has more than 1e8 runs (grid points times `runs`)".into(),
                ))
            }
        }
        Ok(spec)
    }

    /// Grid points times draws.
    pub fn n_runs(&self) -> usize {
        self.n_points() * self.runs
    }

    pub fn n_points(&self) -> usize {
        self.grid.iter().map(|(_, v)| v.len()).product()
    }

    /// The grid values of point `p` (the first key varies slowest).
    pub fn point(&self, mut p: usize) -> Vec<Scalar> {
        let mut out = vec![Scalar::Int(0); self.grid.len()];
        for (k, (_, values)) in self.grid.iter().enumerate().rev() {
            out[k] = values[p % values.len()];
            p /= values.len();
        }
        out
    }

    /// The files the system needs (an SSP, or the two FMUs).
    pub fn files(&self) -> Vec<PathBuf> {
        match &self.source {
            Source::Ssp(p) => vec![p.clone()],
            Source::Pair {
                plant, controller, ..
            } => vec![plant.clone(), controller.clone()],
        }
    }

    /// The same spec with its files at other places (the workers' copies).
    pub fn with_files(&self, files: &[PathBuf]) -> Result<Self, String> {
        let mut s = self.clone();
        match (&mut s.source, files) {
            (Source::Ssp(p), [f]) => *p = f.clone(),
            (
                Source::Pair {
                    plant, controller, ..
                },
                [a, b],
            ) => {
                *plant = a.clone();
                *controller = b.clone();
            }
            _ => return Err(format!("the system needs {} files", self.files().len())),
        }
        Ok(s)
    }

    /// Every key the spec binds, in the order fixed, grid, random.
    pub fn keys(&self) -> impl Iterator<Item = &Key> {
        self.fixed
            .iter()
            .map(|(k, _)| k)
            .chain(self.grid.iter().map(|(k, _)| k))
            .chain(self.random.iter().map(|(k, _)| k))
    }
}

/// A loaded system with what keeps its files alive.
pub struct Loaded {
    pub system: System,
    /// The loop's command output (`u` or `tau`) and its limit's variable.
    pub torque: bool,
    _ssp: Option<ssp::LoadedSsp>,
}

/// Loads the spec's system (unpacks an SSP).
pub fn load_system(spec: &Spec) -> Result<Loaded, String> {
    match &spec.source {
        Source::Ssp(p) => {
            let l = ssp::load(p).map_err(|e| format!("{}: {e}", p.display()))?;
            let system = l.system.clone();
            let torque = system
                .connections
                .iter()
                .any(|c| c.from_var.starts_with("tau["));
            Ok(Loaded {
                system,
                torque,
                _ssp: Some(l),
            })
        }
        Source::Pair {
            plant,
            controller,
            torque,
        } => {
            let kind = if *torque {
                loops::LoopKind::Torque
            } else {
                loops::LoopKind::Voltage
            };
            Ok(Loaded {
                system: loops::master_system(kind, plant.clone(), controller.clone()),
                torque: *torque,
                _ssp: None,
            })
        }
    }
}

/// What a model description declares of one variable.
#[derive(Debug, Clone, PartialEq)]
pub struct Declared {
    pub causality: String,
    pub variability: String,
    /// `Real`, `Integer`, `Boolean`, `String` or `Enumeration`.
    pub ty: String,
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// The start value, where it is a number (an element's, for an FMI
    /// 3.0 array).
    pub start: Option<f64>,
}

/// The master's type name of an FMI 3.0 variable element (`Float64` ->
/// `Real`, `Int32` -> `Integer`, ...), if the tag is one.
fn fmi3_type(tag: &[u8]) -> Option<&'static str> {
    Some(match tag {
        b"Float64" | b"Float32" => "Real",
        b"Int8" | b"UInt8" | b"Int16" | b"UInt16" | b"Int32" | b"UInt32" | b"Int64" | b"UInt64" => {
            "Integer"
        }
        b"Boolean" => "Boolean",
        b"String" => "String",
        b"Binary" => "Binary",
        b"Clock" => "Clock",
        _ => return None,
    })
}

/// The variables of the model description inside `fmu`. FMI 2.0: every
/// `ScalarVariable`. FMI 3.0: every scalar variable, and every element
/// `name[k]` of an array of fixed size (`name[i,j]` row-major), typed
/// `Real` (Float64, Float32), `Integer` (the integer types), `Boolean`
/// ..., as the master addresses them (src/master/slave.rs); the default
/// variability of FMI 3.0 is `continuous` for floats, `discrete` for the
/// others. A whole array is not listed: a study sets scalars.
pub fn declared_variables(fmu: &Path) -> Result<HashMap<String, Declared>, String> {
    use quick_xml::events::Event;
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| format!("{}: {e}", fmu.display()))?
        .read_to_string(&mut xml)
        .map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut reader = quick_xml::Reader::from_str(&xml);
    let mut out = HashMap::new();
    let mut current: Option<(String, Declared)> = None;
    // Whether the description is FMI 3.0 (its variable elements are
    // named by type; FMI 2.0's `Boolean` and the like are children of a
    // ScalarVariable or a SimpleType).
    let mut is3 = false;
    // An FMI 3.0 variable being read, with its dimensions so far.
    // (name, what is declared, dimensions, element tag, start attribute).
    type Reading = (String, Declared, Vec<usize>, Vec<u8>, String);
    let mut fmi3: Option<Reading> = None;
    let finish3 = |out: &mut HashMap<String, Declared>, (name, mut d, dims, _, start): Reading| {
        // An array's start lists its elements in row-major order.
        let starts: Vec<Option<f64>> = start.split_whitespace().map(|t| t.parse().ok()).collect();
        if dims.is_empty() {
            d.start = starts.first().copied().flatten();
            out.insert(name, d);
            return;
        }
        let n: usize = dims.iter().product();
        for flat in 0..n {
            d.start = starts.get(flat).copied().flatten();
            let mut rest = flat;
            let mut ks = vec![0; dims.len()];
            for (k, m) in ks.iter_mut().zip(&dims).rev() {
                *k = rest % m + 1;
                rest /= m;
            }
            let ks: Vec<String> = ks.iter().map(usize::to_string).collect();
            out.insert(format!("{name}[{}]", ks.join(",")), d.clone());
        }
    };
    let attr = |e: &quick_xml::events::BytesStart, k: &str| -> Option<String> {
        e.attributes()
            .flatten()
            .find(|a| a.key.local_name().as_ref() == k.as_bytes())
            .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
    };
    loop {
        match reader.read_event() {
            Err(e) => return Err(format!("{}: modelDescription.xml: {e}", fmu.display())),
            Ok(Event::Eof) => break,
            Ok(ev @ (Event::Start(_) | Event::Empty(_))) => {
                let (e, empty) = match ev {
                    Event::Start(e) => (e, false),
                    Event::Empty(e) => (e, true),
                    _ => unreachable!(),
                };
                let tag = e.local_name().as_ref().to_vec();
                if tag == b"fmiModelDescription" {
                    is3 = attr(&e, "fmiVersion").is_some_and(|v| v.starts_with('3'));
                }
                if let (Some(ty), true) = (fmi3_type(&tag), is3) {
                    let name = attr(&e, "name").unwrap_or_default();
                    let default_variability = if ty == "Real" {
                        "continuous"
                    } else {
                        "discrete"
                    };
                    let d = Declared {
                        causality: attr(&e, "causality").unwrap_or("local".into()),
                        variability: attr(&e, "variability").unwrap_or(default_variability.into()),
                        ty: ty.into(),
                        min: attr(&e, "min").and_then(|s| s.parse().ok()),
                        max: attr(&e, "max").and_then(|s| s.parse().ok()),
                        start: None,
                    };
                    let start = attr(&e, "start").unwrap_or_default();
                    if empty {
                        finish3(&mut out, (name, d, Vec::new(), tag, start));
                    } else {
                        fmi3 = Some((name, d, Vec::new(), tag, start));
                    }
                    continue;
                }
                if tag == b"Dimension" {
                    if let Some((name, d, dims, _, _)) = fmi3.as_mut() {
                        match attr(&e, "start").and_then(|s| s.parse().ok()) {
                            Some(n) => dims.push(n),
                            // Sized by a structural parameter: the master
                            // does not set such arrays.
                            None => d.ty = format!("array of variable size ({name})"),
                        }
                    }
                    continue;
                }
                if tag == b"ScalarVariable" {
                    if let Some((n, d)) = current.take() {
                        out.insert(n, d);
                    }
                    let name = attr(&e, "name").unwrap_or_default();
                    current = Some((
                        name,
                        Declared {
                            causality: attr(&e, "causality").unwrap_or("local".into()),
                            variability: attr(&e, "variability").unwrap_or("continuous".into()),
                            ty: String::new(),
                            min: None,
                            max: None,
                            start: None,
                        },
                    ));
                } else if let Some((_, d)) = current.as_mut() {
                    if d.ty.is_empty()
                        && matches!(
                            tag.as_slice(),
                            b"Real" | b"Integer" | b"Boolean" | b"String" | b"Enumeration"
                        )
                    {
                        d.ty = String::from_utf8_lossy(&tag).into_owned();
                        d.min = attr(&e, "min").and_then(|s| s.parse().ok());
                        d.max = attr(&e, "max").and_then(|s| s.parse().ok());
                        d.start = attr(&e, "start").and_then(|s| s.parse().ok());
                    }
                }
            }
            Ok(Event::End(e)) if e.local_name().as_ref() == b"ScalarVariable" => {
                if let Some((n, d)) = current.take() {
                    out.insert(n, d);
                }
            }
            Ok(Event::End(e))
                if fmi3
                    .as_ref()
                    .is_some_and(|v| v.3 == e.local_name().as_ref()) =>
            {
                if let Some(v) = fmi3.take() {
                    finish3(&mut out, v);
                }
            }
            Ok(_) => {}
        }
    }
    Ok(out)
}

impl Spec {
    /// Checks every key against the model descriptions of `system`'s FMUs.
    pub fn check_variables(&self, system: &System) -> Result<(), SpecError> {
        let mut tables: HashMap<&str, HashMap<String, Declared>> = HashMap::new();
        for c in &system.components {
            let t = declared_variables(&c.fmu).map_err(|m| SpecError {
                line: 0,
                message: m,
            })?;
            tables.insert(c.name.as_str(), t);
        }
        let err = |k: &Key, m: String| SpecError {
            line: k.line,
            message: format!("`{}`: {m}", k.name),
        };
        let check = |k: &Key| -> Result<&Declared, SpecError> {
            let Some(t) = tables.get(k.component.as_str()) else {
                let mut names: Vec<&str> = tables.keys().copied().collect();
                names.sort();
                return Err(err(
                    k,
                    format!(
                        "the system has no instance `{}` (it has {})",
                        k.component,
                        names.join(", ")
                    ),
                ));
            };
            let Some(d) = t.get(&k.variable) else {
                return Err(err(
                    k,
                    format!("`{}` declares no variable `{}`", k.component, k.variable),
                ));
            };
            if !(d.causality == "parameter" || d.causality == "input") {
                return Err(err(
                    k,
                    format!(
                        "`{}` is an {} ({}), not a parameter or an input",
                        k.variable, d.causality, d.variability
                    ),
                ));
            }
            if !matches!(d.ty.as_str(), "Real" | "Integer" | "Boolean") {
                return Err(err(k, format!("a {} variable cannot be set", d.ty)));
            }
            Ok(d)
        };
        let in_range = |k: &Key, d: &Declared, x: f64, what: &str| -> Result<(), SpecError> {
            let below = d.min.is_some_and(|m| x < m);
            let above = d.max.is_some_and(|m| x > m);
            if below || above {
                let b = |v: Option<f64>, inf: &str| v.map(|v| v.to_string()).unwrap_or(inf.into());
                return Err(err(
                    k,
                    format!(
                        "{what} {x} is outside the declared range [{}, {}]",
                        b(d.min, "-inf"),
                        b(d.max, "inf")
                    ),
                ));
            }
            Ok(())
        };
        let typed = |k: &Key, d: &Declared, s: Scalar| -> Result<(), SpecError> {
            match (d.ty.as_str(), s) {
                ("Real", Scalar::Bool(_)) => {
                    Err(err(k, "a Real takes a number, not a boolean".into()))
                }
                ("Integer", Scalar::Float(x)) if x.fract() != 0.0 || x.abs() >= 2.0e9 => {
                    Err(err(k, format!("an Integer takes an integer, not {x}")))
                }
                ("Integer", Scalar::Int(i)) if i32::try_from(i).is_err() => {
                    Err(err(k, format!("{i} does not fit an Integer (32 bits)")))
                }
                ("Integer", Scalar::Bool(_)) => {
                    Err(err(k, "an Integer takes an integer, not a boolean".into()))
                }
                ("Boolean", Scalar::Bool(_)) => Ok(()),
                ("Boolean", _) => Err(err(k, "a Boolean takes true or false".into())),
                _ => in_range(k, d, s.as_f64(), "value"),
            }
        };
        for (k, s) in &self.fixed {
            let d = check(k)?;
            typed(k, d, *s)?;
        }
        for (k, values) in &self.grid {
            let d = check(k)?;
            for s in values {
                typed(k, d, *s)?;
            }
        }
        for (k, dist) in &self.random {
            let d = check(k)?;
            if d.ty != "Real" {
                return Err(err(
                    k,
                    format!("draws are real numbers; `{}` is a {}", k.variable, d.ty),
                ));
            }
            if let Dist::Uniform(lo, hi) = dist {
                in_range(k, d, *lo, "the uniform range's lower bound")?;
                in_range(k, d, *hi, "the uniform range's upper bound")?;
            }
        }
        Ok(())
    }
}
