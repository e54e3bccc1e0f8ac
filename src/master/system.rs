//! A system of FMU instances with connections and parameters, and the
//! fixed-step run loop.

use std::path::PathBuf;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use super::slave::{Causality, Element, Imports, Slave, Value, VarType};
use super::{LogOptions, MasterError, ModelExchange, PilTarget, Results, Timing};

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
    /// Which components run as Model Exchange and the master's integrator
    /// for them (none by default: every FMU that declares Co-Simulation
    /// runs as one). Part of the system, as the parameter bindings are, so
    /// that a study's spec carries it and every [`SimOptions`] stays as it
    /// was.
    pub model_exchange: ModelExchange,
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
    /// Processor-in-the-loop: the controllers' laws run on this target
    /// (docs/embedded.md), the other FMUs on the host.
    pub pil: Option<PilTarget>,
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
            pil: None,
        }
    }
}

/// Per-slave batch of the variables read at each communication point
/// (one get of `vrs`, every element of each variable, in order); their
/// latest values are the slave's range of one buffer shared by all slaves
/// (`latest` in `simulate`), so that a connection source or a recorded
/// column is one index into it.
#[derive(Default)]
struct Batch {
    /// Positions in the slave's variable list.
    vars: Vec<usize>,
    vrs: Vec<u32>,
    /// Where each variable's first element is in the batch's values.
    offsets: Vec<usize>,
    /// Number of values (elements) in the batch.
    len: usize,
}

impl Batch {
    /// The position of element `e` in the batch's values, the variable
    /// added to the batch if it is not in it yet. With FMI 2.0 scalars
    /// (one element each) this is the position of the value reference.
    fn pos(&mut self, slave: &Slave, e: Element) -> usize {
        let i = match self.vars.iter().position(|&v| v == e.var) {
            Some(i) => i,
            None => {
                let v = &slave.variables()[e.var];
                self.vars.push(e.var);
                self.vrs.push(v.vr);
                self.offsets.push(self.len);
                self.len += v.len;
                self.vars.len() - 1
            }
        };
        self.offsets[i] + e.index
    }
}

/// A connection resolved to its source's position in the source slave's
/// batch and, once every batch is known, in the shared buffer; `dst` is
/// the position of the driven element in its slave's input values.
struct Link {
    src_slave: usize,
    src_pos: usize,
    flat: usize,
    dst: usize,
}

/// Per-slave input batch: one set of `batch.vrs` from `vals`.
#[derive(Default)]
struct Inputs {
    batch: Batch,
    links: Vec<Link>,
    vals: Vec<f64>,
    /// Whether each value is driven by a connection. An FMI 3.0 array is
    /// set whole: its elements that no connection drives keep the values
    /// read from the FMU in Initialization Mode.
    driven: Vec<bool>,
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

    let me = &system.model_exchange;
    me.check_instances(system.components.iter().map(|c| c.name.as_str()))
        .map_err(MasterError::System)?;
    let t_load = std::time::Instant::now();
    let mut slaves = Vec::with_capacity(system.components.len());
    for c in &system.components {
        if slaves.iter().any(|s: &Slave| s.name() == c.name) {
            return Err(MasterError::System(format!(
                "two components named {}",
                c.name
            )));
        }
        let request = me.request(&c.name);
        slaves.push(match &opts.pil {
            Some(target) => {
                Slave::load_pil(imports, &c.fmu, &c.name, target, request, &me.integrator)?
            }
            None => Slave::load_with(imports, &c.fmu, &c.name, request, &me.integrator)?,
        });
    }
    if me.instances.iter().any(|i| i == "all") && !slaves.iter().any(Slave::is_model_exchange) {
        return Err(MasterError::System(
            "Model Exchange asked for `all`, but no FMU of the system declares <ModelExchange>"
                .into(),
        ));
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

    // Parameters, in the Instantiated state. A name may address several
    // elements (an FMI 3.0 array, FMI 2.0's `base[1..n]`): one value each.
    for p in &system.parameters {
        let k = index(&p.component)?;
        let port = slaves[k].port(&p.variable)?;
        let values = Value::parse_list(port.ty, port.elements.len(), &p.value)
            .map_err(|e| MasterError::Type(format!("{}.{}: {e}", p.component, p.variable)))?;
        slaves[k].set(&port, &values)?;
    }

    let mut reads: Vec<Batch> = slaves.iter().map(|_| Batch::default()).collect();
    let mut inputs: Vec<Inputs> = slaves.iter().map(|_| Inputs::default()).collect();
    for c in &system.connections {
        let (ks, kd) = (index(&c.from_component)?, index(&c.to_component)?);
        let src = slaves[ks].port(&c.from_var)?;
        let dst = slaves[kd].port(&c.to_var)?;
        if src.ty != VarType::Real || dst.ty != VarType::Real {
            return Err(MasterError::Type(format!(
                "{}.{} -> {}.{}: only Real connections are supported",
                c.from_component, c.from_var, c.to_component, c.to_var
            )));
        }
        if src.elements.len() != dst.elements.len() {
            return Err(MasterError::Type(format!(
                "{}.{} -> {}.{}: {} elements to {}",
                c.from_component,
                c.from_var,
                c.to_component,
                c.to_var,
                src.elements.len(),
                dst.elements.len()
            )));
        }
        for (&s, &d) in src.elements.iter().zip(&dst.elements) {
            let inp = &mut inputs[kd];
            let dpos = inp.batch.pos(&slaves[kd], d);
            if inp.vals.len() < inp.batch.len {
                inp.vals.resize(inp.batch.len, 0.0);
                inp.driven.resize(inp.batch.len, false);
            }
            if inp.driven[dpos] {
                return Err(MasterError::System(format!(
                    "{}.{} is driven by two connections",
                    c.to_component,
                    slaves[kd].element_name(d)
                )));
            }
            inp.driven[dpos] = true;
            let pos = reads[ks].pos(&slaves[ks], s);
            inp.links.push(Link {
                src_slave: ks,
                src_pos: pos,
                flat: 0,
                dst: dpos,
            });
        }
    }
    // Inputs whose batch has elements no connection drives (part of an
    // FMI 3.0 array): read in Initialization Mode, before the first set.
    let partial: Vec<bool> = inputs.iter().map(|i| i.driven.iter().any(|d| !d)).collect();

    // Recorded columns: (slave, position in its read buffer), one per
    // element, named `<instance>.<element>` (`plant.X[1]`, whatever the
    // FMU's version).
    let mut names = Vec::new();
    let mut columns = Vec::new();
    match &opts.record {
        Some(r) => {
            for n in r {
                let (comp, var) = n.split_once('.').ok_or_else(|| {
                    MasterError::System(format!("`{n}`: expected instance.variable"))
                })?;
                let k = index(comp)?;
                let port = slaves[k].port(var)?;
                if port.ty != VarType::Real {
                    return Err(MasterError::Type(format!(
                        "{n}: only Real variables are recorded"
                    )));
                }
                for &e in &port.elements {
                    names.push(format!("{comp}.{}", slaves[k].element_name(e)));
                    columns.push((k, reads[k].pos(&slaves[k], e)));
                }
            }
        }
        None => {
            for (k, s) in slaves.iter().enumerate() {
                let outputs = s
                    .variables()
                    .iter()
                    .enumerate()
                    .filter(|(_, v)| v.causality == Causality::Output && v.ty == VarType::Real);
                for (i, v) in outputs {
                    for index in 0..v.len {
                        let e = Element { var: i, index };
                        names.push(format!("{}.{}", s.name(), s.element_name(e)));
                        columns.push((k, reads[k].pos(s, e)));
                    }
                }
            }
        }
    }

    // The latest values read, slave after slave.
    let mut offset = Vec::with_capacity(reads.len());
    let mut total = 0;
    for r in &reads {
        offset.push(total);
        total += r.len;
    }
    let mut latest = vec![0.0; total];
    for l in inputs.iter_mut().flat_map(|i| i.links.iter_mut()) {
        l.flat = offset[l.src_slave] + l.src_pos;
    }
    let columns: Vec<usize> = columns.iter().map(|&(k, p)| offset[k] + p).collect();

    let read_all = |k: usize, slave: &mut Slave, latest: &mut [f64]| -> Result<(), MasterError> {
        let r = &reads[k];
        if r.vrs.is_empty() {
            Ok(())
        } else {
            slave.get_reals(&r.vrs, &mut latest[offset[k]..offset[k] + r.len])
        }
    };
    let set_inputs = |k: usize,
                      slaves: &mut [Slave],
                      latest: &[f64],
                      inp: &mut Inputs|
     -> Result<(), MasterError> {
        if inp.batch.vrs.is_empty() {
            return Ok(());
        }
        for l in &inp.links {
            inp.vals[l.dst] = latest[l.flat];
        }
        slaves[k].set_reals(&inp.batch.vrs, &inp.vals)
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
        if partial[k] {
            let inp = &mut inputs[k];
            s.get_reals(&inp.batch.vrs, &mut inp.vals)?;
        }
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
    results.pil = slaves.iter().filter_map(Slave::pil_cost).collect();
    results.model_exchange = slaves
        .iter()
        .filter_map(|s| s.me_stats().cloned())
        .collect();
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
