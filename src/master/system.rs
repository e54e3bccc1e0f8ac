//! A system of FMU instances with connections and parameters, and the
//! fixed-step run loop.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::slave::{Imports, Slave, Value, VarType};
use super::{LogOptions, MasterError, Results, Timing};

/// One FMU instance of a system.
#[derive(Debug, Clone, PartialEq)]
pub struct Component {
    /// Instance name (`plant`, `controller`); prefixes the result columns.
    pub name: String,
    pub fmu: PathBuf,
}

/// `from_component.from_var` (an output) drives `to_component.to_var` (an
/// input).
#[derive(Debug, Clone, PartialEq)]
pub struct Connection {
    pub from_component: String,
    pub from_var: String,
    pub to_component: String,
    pub to_var: String,
}

/// A parameter binding; the text is parsed with the variable's declared type
/// when the FMU is loaded, so the same binding serves SSP files and the
/// command line.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    pub component: String,
    pub variable: String,
    pub value: String,
}

impl Parameter {
    /// Parses `instance.variable=value` (the variable may contain `[i]`).
    pub fn parse(text: &str) -> Result<Self, String> {
        let (lhs, value) = text
            .split_once('=')
            .ok_or_else(|| format!("`{text}`: expected instance.variable=value"))?;
        let (component, variable) = lhs
            .trim()
            .split_once('.')
            .ok_or_else(|| format!("`{lhs}`: expected instance.variable"))?;
        Ok(Self {
            component: component.to_owned(),
            variable: variable.to_owned(),
            value: value.trim().to_owned(),
        })
    }
}

/// A co-simulation system. `components` is also the Gauss-Seidel order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct System {
    pub name: String,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub parameters: Vec<Parameter>,
    /// DefaultExperiment of the SSP, if it has one.
    pub start_time: Option<f64>,
    pub stop_time: Option<f64>,
}

impl System {
    /// Sets (or overrides) a parameter binding.
    pub fn set_parameter(&mut self, p: Parameter) {
        match self
            .parameters
            .iter_mut()
            .find(|q| q.component == p.component && q.variable == p.variable)
        {
            Some(q) => q.value = p.value,
            None => self.parameters.push(p),
        }
    }

    pub fn parameter(&self, component: &str, variable: &str) -> Option<&str> {
        self.parameters
            .iter()
            .find(|q| q.component == component && q.variable == variable)
            .map(|q| q.value.as_str())
    }
}

/// Communication order of a fixed-step master.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Order {
    /// Sequential: each component sees the outputs its predecessors produced
    /// in the same step (no delay in the controller -> plant loop).
    #[default]
    GaussSeidel,
    /// Parallel: every component steps from the outputs at t (one step of
    /// delay in the loop), as libcosim does.
    Jacobi,
}

impl std::str::FromStr for Order {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().replace(['-', '_'], "").as_str() {
            "gaussseidel" | "gs" => Ok(Order::GaussSeidel),
            "jacobi" => Ok(Order::Jacobi),
            _ => Err(format!("unknown order `{s}` (gauss-seidel or jacobi)")),
        }
    }
}

impl std::fmt::Display for Order {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Order::GaussSeidel => "gauss-seidel",
            Order::Jacobi => "jacobi",
        })
    }
}

/// How to run a system.
#[derive(Debug, Clone)]
pub struct SimOptions {
    pub start: f64,
    pub stop: f64,
    /// Fixed communication step (s).
    pub step: f64,
    pub order: Order,
    /// Variables to record as `instance.variable`; `None` records every Real
    /// output of every component; `Some(vec![])` records only the time
    /// (the loop then reads just what the connections need).
    pub record: Option<Vec<String>>,
    /// Draw a progress bar on stderr (hidden when stderr is not a terminal).
    pub progress: bool,
    /// The FMUs' log categories to switch on, and whether to print what
    /// they log (`--log`); failing calls carry their messages either way.
    pub log: LogOptions,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            start: 0.0,
            stop: 10.0,
            step: 1e-3,
            order: Order::GaussSeidel,
            record: None,
            progress: false,
            log: LogOptions::default(),
        }
    }
}

/// Per-slave batch of the value references read at each communication
/// point; their latest values are the slave's range of one buffer shared
/// by all slaves (`latest` in `simulate`), so that a connection source or a
/// recorded column is one index into it.
struct Reads {
    vrs: Vec<u32>,
}

/// A connection resolved to its source's position in the slave's batch and,
/// once every batch is known, in the shared buffer.
struct Link {
    src_slave: usize,
    src_pos: usize,
    flat: usize,
}

/// Per-slave input batch.
struct Inputs {
    vrs: Vec<u32>,
    links: Vec<Link>,
    vals: Vec<f64>,
}

fn read_pos(reads: &mut Reads, vr: u32) -> usize {
    match reads.vrs.iter().position(|&v| v == vr) {
        Some(p) => p,
        None => {
            reads.vrs.push(vr);
            reads.vrs.len() - 1
        }
    }
}

/// Loads every FMU of `system`, runs it as `opts` says and returns the
/// recorded trajectories.
pub fn simulate(system: &System, opts: &SimOptions) -> Result<Results, MasterError> {
    simulate_with(system, opts, &mut Imports::default())
}

/// [`simulate`] with fresh instances of FMUs imported once in `imports`
/// (a study's runs, one after the other on one thread).
pub fn simulate_with(
    system: &System,
    opts: &SimOptions,
    imports: &mut Imports,
) -> Result<Results, MasterError> {
    if opts.step.is_nan() || opts.step <= 0.0 || opts.stop.is_nan() || opts.stop <= opts.start {
        return Err(MasterError::System(format!(
            "need step > 0 and stop > start (step {}, start {}, stop {})",
            opts.step, opts.start, opts.stop
        )));
    }
    let n_steps = ((opts.stop - opts.start) / opts.step).round() as usize;
    if (opts.start + n_steps as f64 * opts.step - opts.stop).abs() > 1e-9 * opts.stop.abs().max(1.0)
    {
        return Err(MasterError::System(format!(
            "the stop time {} is not a whole number of steps {} from {}",
            opts.stop, opts.step, opts.start
        )));
    }

    let t_load = std::time::Instant::now();
    let mut slaves = Vec::with_capacity(system.components.len());
    for c in &system.components {
        if slaves.iter().any(|s: &Slave| s.name() == c.name) {
            return Err(MasterError::System(format!(
                "two components named {}",
                c.name
            )));
        }
        slaves.push(Slave::load_from(imports, &c.fmu, &c.name)?);
    }
    // A category no FMU of the system declares is a typo: say so rather
    // than run silently.
    for c in opts.log.categories.iter().flatten() {
        if c != "all" && !slaves.iter().any(|s| s.log_categories().contains(c)) {
            let mut known: Vec<String> = slaves.iter().flat_map(|s| s.log_categories()).collect();
            known.sort();
            known.dedup();
            return Err(MasterError::System(format!(
                "no FMU declares the log category `{c}` (they declare: all, {})",
                known.join(", ")
            )));
        }
    }
    for s in slaves.iter_mut() {
        s.set_logging(&opts.log, opts.start)?;
    }
    let instance_names: Vec<String> = slaves.iter().map(|s| s.name().to_owned()).collect();
    let index = |name: &str| {
        instance_names
            .iter()
            .position(|s| s == name)
            .ok_or_else(|| MasterError::System(format!("no component named {name}")))
    };

    // Parameters, in the Instantiated state.
    for p in &system.parameters {
        let k = index(&p.component)?;
        let var = slaves[k].var(&p.variable)?.clone();
        let value = Value::parse(var.ty, &p.value)
            .map_err(|e| MasterError::Type(format!("{}.{}: {e}", p.component, p.variable)))?;
        slaves[k].set(&var, value)?;
    }

    let mut reads: Vec<Reads> = slaves.iter().map(|_| Reads { vrs: Vec::new() }).collect();
    let mut inputs: Vec<Inputs> = slaves
        .iter()
        .map(|_| Inputs {
            vrs: Vec::new(),
            links: Vec::new(),
            vals: Vec::new(),
        })
        .collect();
    for c in &system.connections {
        let (ks, kd) = (index(&c.from_component)?, index(&c.to_component)?);
        let src = slaves[ks].var(&c.from_var)?.clone();
        let dst = slaves[kd].var(&c.to_var)?.clone();
        if src.ty != VarType::Real || dst.ty != VarType::Real {
            return Err(MasterError::Type(format!(
                "{}.{} -> {}.{}: only Real connections are supported",
                c.from_component, c.from_var, c.to_component, c.to_var
            )));
        }
        if inputs[kd].vrs.contains(&dst.vr) {
            return Err(MasterError::System(format!(
                "{}.{} is driven by two connections",
                c.to_component, c.to_var
            )));
        }
        let pos = read_pos(&mut reads[ks], src.vr);
        inputs[kd].vrs.push(dst.vr);
        inputs[kd].links.push(Link {
            src_slave: ks,
            src_pos: pos,
            flat: 0,
        });
        inputs[kd].vals.push(0.0);
    }

    // Recorded columns: (slave, position in its read buffer).
    let names: Vec<String> = match &opts.record {
        Some(r) => r.clone(),
        None => slaves
            .iter()
            .flat_map(|s| {
                s.real_outputs()
                    .map(move |v| format!("{}.{}", s.name(), v.name))
            })
            .collect(),
    };
    let mut columns = Vec::with_capacity(names.len());
    for n in &names {
        let (comp, var) = n
            .split_once('.')
            .ok_or_else(|| MasterError::System(format!("`{n}`: expected instance.variable")))?;
        let k = index(comp)?;
        let v = slaves[k].var(var)?.clone();
        if v.ty != VarType::Real {
            return Err(MasterError::Type(format!(
                "{n}: only Real variables are recorded"
            )));
        }
        columns.push((k, read_pos(&mut reads[k], v.vr)));
    }

    // The latest values read, slave after slave.
    let mut offset = Vec::with_capacity(reads.len());
    let mut total = 0;
    for r in &reads {
        offset.push(total);
        total += r.vrs.len();
    }
    let mut latest = vec![0.0; total];
    for l in inputs.iter_mut().flat_map(|i| i.links.iter_mut()) {
        l.flat = offset[l.src_slave] + l.src_pos;
    }
    let columns: Vec<usize> = columns.iter().map(|&(k, p)| offset[k] + p).collect();

    let read_all = |k: usize, slave: &mut Slave, latest: &mut [f64]| -> Result<(), MasterError> {
        let vrs = &reads[k].vrs;
        if vrs.is_empty() {
            Ok(())
        } else {
            slave.get_reals(vrs, &mut latest[offset[k]..offset[k] + vrs.len()])
        }
    };
    let set_inputs = |k: usize,
                      slaves: &mut [Slave],
                      latest: &[f64],
                      inp: &mut Inputs|
     -> Result<(), MasterError> {
        if inp.vrs.is_empty() {
            return Ok(());
        }
        for (val, l) in inp.vals.iter_mut().zip(&inp.links) {
            *val = latest[l.flat];
        }
        slaves[k].set_reals(&inp.vrs, &inp.vals)
    };

    // Every sample goes into storage reserved here: the step loop does not
    // allocate.
    let mut results = Results {
        time: Vec::with_capacity(n_steps + 1),
        values: Vec::with_capacity((n_steps + 1) * names.len()),
        columns: names,
        ..Default::default()
    };
    let record = |t: f64, latest: &[f64], results: &mut Results| {
        results.push(t, columns.iter().map(|&i| latest[i]));
    };
    let load = t_load.elapsed().as_secs_f64();

    // Initialization Mode: propagate the connections once in system order.
    let t_init = std::time::Instant::now();
    for s in slaves.iter_mut() {
        s.enter_initialization(opts.start, opts.stop)?;
    }
    for (k, s) in slaves.iter_mut().enumerate() {
        read_all(k, s, &mut latest)?;
    }
    for k in 0..slaves.len() {
        set_inputs(k, &mut slaves, &latest, &mut inputs[k])?;
        read_all(k, &mut slaves[k], &mut latest)?;
    }
    for s in slaves.iter_mut() {
        s.exit_initialization()?;
    }
    for (k, s) in slaves.iter_mut().enumerate() {
        read_all(k, s, &mut latest)?;
    }
    record(opts.start, &latest, &mut results);
    let init = t_init.elapsed().as_secs_f64();

    // The bar would overwrite the printed log lines.
    let bar = if opts.progress && !opts.log.echo() {
        let b = ProgressBar::with_draw_target(Some(n_steps as u64), ProgressDrawTarget::stderr());
        if let Ok(style) = ProgressStyle::with_template(
            "{msg} [{bar:40}] {percent:>3}% {elapsed_precise} eta {eta}",
        ) {
            b.set_style(style.progress_chars("=> "));
        }
        b.set_message(format!("{} ({})", system.name, opts.order));
        b
    } else {
        ProgressBar::hidden()
    };

    let t_steps = std::time::Instant::now();
    for n in 0..n_steps {
        // t from the step count, so that 10 000 steps of 1 ms end at 10 s
        // exactly instead of accumulating rounding.
        let t = opts.start + n as f64 * opts.step;
        match opts.order {
            Order::GaussSeidel => {
                for k in 0..slaves.len() {
                    set_inputs(k, &mut slaves, &latest, &mut inputs[k])?;
                    slaves[k].do_step(t, opts.step)?;
                    read_all(k, &mut slaves[k], &mut latest)?;
                }
            }
            Order::Jacobi => {
                for (k, inp) in inputs.iter_mut().enumerate() {
                    set_inputs(k, &mut slaves, &latest, inp)?;
                }
                for s in slaves.iter_mut() {
                    s.do_step(t, opts.step)?;
                }
                for (k, s) in slaves.iter_mut().enumerate() {
                    read_all(k, s, &mut latest)?;
                }
            }
        }
        let t_next = opts.start + (n + 1) as f64 * opts.step;
        for s in slaves.iter_mut() {
            s.set_time(t_next);
        }
        record(t_next, &latest, &mut results);
        if n % 256 == 0 {
            bar.set_position(n as u64);
        }
    }
    let steps = t_steps.elapsed().as_secs_f64();
    bar.finish_and_clear();
    let t_finish = std::time::Instant::now();
    for s in slaves.iter_mut() {
        s.terminate()?;
    }
    drop(slaves);
    results.timing = Timing {
        load,
        init,
        steps,
        finish: t_finish.elapsed().as_secs_f64(),
    };
    Ok(results)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parameter_syntax() {
        let p = Parameter::parse("controller.alpha[1]=5").unwrap();
        assert_eq!(
            (p.component.as_str(), p.variable.as_str(), p.value.as_str()),
            ("controller", "alpha[1]", "5")
        );
        assert!(Parameter::parse("alpha=5").is_err());
        assert!(Parameter::parse("controller.alpha").is_err());
        assert_eq!("Jacobi".parse::<Order>(), Ok(Order::Jacobi));
        assert_eq!("gauss-seidel".parse::<Order>(), Ok(Order::GaussSeidel));
        assert!("euler".parse::<Order>().is_err());
    }

    #[test]
    fn values_follow_the_declared_type() {
        assert_eq!(Value::parse(VarType::Integer, "2"), Ok(Value::Integer(2)));
        assert_eq!(Value::parse(VarType::Integer, "2.0"), Ok(Value::Integer(2)));
        assert!(Value::parse(VarType::Integer, "2.5").is_err());
        assert_eq!(Value::parse(VarType::Real, "1e-3"), Ok(Value::Real(1e-3)));
        assert_eq!(
            Value::parse(VarType::Boolean, "true"),
            Ok(Value::Boolean(true))
        );
        assert!(Value::parse(VarType::Boolean, "yes").is_err());
    }

    #[test]
    fn bad_options_fail_before_loading() {
        let s = System::default();
        let o = SimOptions {
            stop: 1.0005,
            ..Default::default()
        };
        assert!(matches!(simulate(&s, &o), Err(MasterError::System(_))));
    }
}
