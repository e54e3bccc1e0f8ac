//! The variable table: one list per FMU that drives runtime get/set, the
//! generated `modelDescription.xml` and the GUID.
//!
//! Value references are per base type and equal the variable's position
//! among the variables of that type (Real vr k is `Values::real[k]`), so a
//! lookup is an index check and nothing else.

use super::units::Unit;

/// FMI 2.0 `causality` (the subset these FMUs use).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Causality {
    Parameter,
    CalculatedParameter,
    Input,
    Output,
    Local,
}

/// FMI 2.0 `variability`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variability {
    Constant,
    Fixed,
    Tunable,
    Discrete,
    Continuous,
}

/// FMI 2.0 `initial`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Initial {
    Exact,
    Approx,
    Calculated,
}

/// Base type of a variable. Booleans and strings are not needed by these
/// FMUs; their get/set functions answer "unknown value reference".
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Real,
    Integer,
}

impl Causality {
    pub fn as_str(self) -> &'static str {
        match self {
            Causality::Parameter => "parameter",
            Causality::CalculatedParameter => "calculatedParameter",
            Causality::Input => "input",
            Causality::Output => "output",
            Causality::Local => "local",
        }
    }
}

impl Variability {
    pub fn as_str(self) -> &'static str {
        match self {
            Variability::Constant => "constant",
            Variability::Fixed => "fixed",
            Variability::Tunable => "tunable",
            Variability::Discrete => "discrete",
            Variability::Continuous => "continuous",
        }
    }
}

impl Initial {
    pub fn as_str(self) -> &'static str {
        match self {
            Initial::Exact => "exact",
            Initial::Approx => "approx",
            Initial::Calculated => "calculated",
        }
    }
}

/// One scalar variable. Integers keep their start/min/max in f64 too (every
/// i32 is exact in an f64), which keeps one code path for both kinds.
#[derive(Clone, Debug, PartialEq)]
pub struct Variable {
    pub name: String,
    pub description: String,
    pub kind: Kind,
    pub causality: Causality,
    pub variability: Variability,
    pub initial: Option<Initial>,
    pub start: Option<f64>,
    pub min: Option<f64>,
    /// `min` itself is refused (x > min, not x >= min). FMI 2.0 has no
    /// exclusive bound, so the XML still says `min`; [`Variable::above`]
    /// writes the rule into the description and [`Variable::check`] (and the
    /// set rules built from it) enforces it.
    pub min_exclusive: bool,
    pub max: Option<f64>,
    pub nominal: Option<f64>,
    pub unit: Option<&'static Unit>,
    /// Index into `unit.display` of the display unit shown by tools.
    pub display_unit: Option<&'static str>,
    /// Names of the knowns an InitialUnknown depends on (`None`: the
    /// variable is not an InitialUnknown).
    pub initial_dependencies: Option<Vec<String>>,
    /// Names of the knowns an output or a state derivative depends on in
    /// Event and Continuous-Time Mode and at communication points (2_2,
    /// `<Outputs>` and `<Derivatives>`): inputs and continuous states.
    pub output_dependencies: Vec<String>,
    /// A continuous-time state of the Model Exchange interface (the
    /// `derivative` attribute of its derivative names it).
    pub state: bool,
    /// For a state derivative, the name of its state.
    pub derivative_of: Option<String>,
    /// An event indicator of the Model Exchange interface (FMI 3.0 lists
    /// them by variable; FMI 2.0 only counts them): the order of the
    /// indicator rows in the table is the order of fmi2GetEventIndicators.
    pub event_indicator: bool,
}

impl Variable {
    fn new(kind: Kind, name: impl Into<String>, description: impl Into<String>) -> Self {
        Variable {
            name: name.into(),
            description: description.into(),
            kind,
            causality: Causality::Local,
            variability: Variability::Continuous,
            initial: None,
            start: None,
            min: None,
            min_exclusive: false,
            max: None,
            nominal: None,
            unit: None,
            display_unit: None,
            initial_dependencies: None,
            output_dependencies: Vec::new(),
            state: false,
            derivative_of: None,
            event_indicator: false,
        }
    }

    pub fn real(name: impl Into<String>, description: impl Into<String>) -> Self {
        Self::new(Kind::Real, name, description)
    }
    pub fn integer(name: impl Into<String>, description: impl Into<String>) -> Self {
        Self::new(Kind::Integer, name, description).discrete()
    }

    /// A fixed parameter with a start value (initial="exact").
    pub fn parameter(mut self, start: f64) -> Self {
        self.causality = Causality::Parameter;
        if self.variability == Variability::Continuous || self.variability == Variability::Discrete
        {
            self.variability = Variability::Fixed;
        }
        self.initial = Some(Initial::Exact);
        self.start = Some(start);
        self
    }
    /// A calculated parameter (initial="calculated", no start), computed
    /// from `deps` at the end of initialization.
    pub fn calculated_parameter<S: Into<String>>(
        mut self,
        deps: impl IntoIterator<Item = S>,
    ) -> Self {
        self.causality = Causality::CalculatedParameter;
        self.variability = Variability::Fixed;
        self.initial = Some(Initial::Calculated);
        self.start = None;
        self.initial_dependencies = Some(deps.into_iter().map(Into::into).collect());
        self
    }
    /// An input with a start value; inputs carry no `initial` (2_2).
    pub fn input(mut self, start: f64) -> Self {
        self.causality = Causality::Input;
        self.initial = None;
        self.start = Some(start);
        self
    }
    /// An output, calculated in Initialization Mode from `init_deps`, with
    /// no direct feed-through at communication points (docs/fmi.md, "Co-simulation semantics per FMU").
    pub fn output<S: Into<String>>(mut self, init_deps: impl IntoIterator<Item = S>) -> Self {
        self.causality = Causality::Output;
        self.initial = Some(Initial::Calculated);
        self.start = None;
        self.initial_dependencies = Some(init_deps.into_iter().map(Into::into).collect());
        self
    }
    /// A continuous-time state (Model Exchange): an output or a local
    /// variable whose derivative is declared with [`Variable::derivative_of`].
    pub fn state(mut self) -> Self {
        self.state = true;
        self
    }
    /// An event indicator (see [`Variable::event_indicator`]): a local
    /// calculated variable.
    pub fn event_indicator(mut self) -> Self {
        self = self.local();
        self.event_indicator = true;
        self
    }
    /// A local variable calculated from the knowns (a state of the model
    /// that is not an output).
    pub fn local(mut self) -> Self {
        self.causality = Causality::Local;
        self.variability = Variability::Continuous;
        self.initial = Some(Initial::Calculated);
        self.start = None;
        self
    }
    /// The derivative of the state `state`: local, continuous, calculated;
    /// it depends on the knowns `deps` in Event and Continuous-Time Mode.
    pub fn derivative_of(mut self, state: impl Into<String>) -> Self {
        self = self.local();
        self.derivative_of = Some(state.into());
        self
    }
    /// The knowns (inputs and states) the variable depends on in Event and
    /// Continuous-Time Mode and at communication points.
    pub fn depends_on<S: Into<String>>(mut self, deps: impl IntoIterator<Item = S>) -> Self {
        self.output_dependencies = deps.into_iter().map(Into::into).collect();
        self
    }
    pub fn discrete(mut self) -> Self {
        self.variability = Variability::Discrete;
        self
    }
    pub fn tunable(mut self) -> Self {
        self.variability = Variability::Tunable;
        self
    }
    pub fn unit(mut self, unit: &'static Unit) -> Self {
        self.unit = Some(unit);
        self.display_unit = unit.display.first().map(|d| d.name);
        self
    }
    pub fn min(mut self, v: f64) -> Self {
        self.min = Some(v);
        self.min_exclusive = false;
        self
    }
    /// An exclusive lower bound: values must be > `v` (a strictly positive
    /// quantity: `above(0.0)`). The XML declares `min = v` and the
    /// description ends with "; must be > v", since FMI 2.0 cannot say it
    /// otherwise.
    pub fn above(mut self, v: f64) -> Self {
        self.min = Some(v);
        self.min_exclusive = true;
        self.description.push_str(&format!("; must be > {v}"));
        self
    }
    pub fn max(mut self, v: f64) -> Self {
        self.max = Some(v);
        self
    }
    pub fn nominal(mut self, v: f64) -> Self {
        self.nominal = Some(v);
        self
    }
    /// Whether `v` is a value this variable may hold: finite and inside
    /// [min, max] (or (min, max] with an exclusive min). Returns the reason
    /// otherwise.
    pub fn check(&self, v: f64) -> Result<(), String> {
        if !v.is_finite() {
            return Err(format!("{} = {v} is not finite", self.name));
        }
        if let Some(min) = self.min {
            if self.min_exclusive && v <= min {
                return Err(format!("{} = {v}: must be > {min}", self.name));
            }
            if v < min {
                return Err(format!("{} = {v} is below its min {min}", self.name));
            }
        }
        if let Some(max) = self.max {
            if v > max {
                return Err(format!("{} = {v} is above its max {max}", self.name));
            }
        }
        Ok(())
    }
}

/// The values of every variable of one instance, indexed by value reference
/// (or by the typed handles of [`declare`](crate::declare)).
/// Allocated once at instantiation; nothing in a step resizes it.
#[derive(Clone, Debug, PartialEq)]
pub struct Values {
    pub real: Vec<f64>,
    pub int: Vec<i32>,
}

/// All variables of an FMU in ScalarVariable order (the XML's index order,
/// 1-based there), with each variable's value reference.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Table {
    pub variables: Vec<Variable>,
    /// Position in `variables` of Real vr k.
    pub reals: Vec<usize>,
    /// Position in `variables` of Integer vr k.
    pub ints: Vec<usize>,
}

impl Table {
    pub fn new() -> Self {
        Self::default()
    }

    /// Appends a variable and returns its value reference.
    pub fn push(&mut self, v: Variable) -> usize {
        let list = match v.kind {
            Kind::Real => &mut self.reals,
            Kind::Integer => &mut self.ints,
        };
        list.push(self.variables.len());
        self.variables.push(v);
        list.len() - 1
    }

    /// Appends a variable whose value reference the adapter fixed as a
    /// constant; panics (at table construction, covered by unit tests) when
    /// the constant and the table disagree.
    pub fn push_at(&mut self, vr: usize, v: Variable) {
        let name = v.name.clone();
        let got = self.push(v);
        assert_eq!(
            got, vr,
            "variable {name}: table order and value-reference constant disagree"
        );
    }

    /// Three variables `base[1..3]` with value references `vr..vr+3`.
    pub fn push3(&mut self, vr: usize, make: impl Fn(usize) -> Variable) {
        for i in 0..3 {
            self.push_at(vr + i, make(i));
        }
    }

    pub fn real(&self, vr: usize) -> Option<&Variable> {
        self.reals.get(vr).map(|&i| &self.variables[i])
    }
    pub fn int(&self, vr: usize) -> Option<&Variable> {
        self.ints.get(vr).map(|&i| &self.variables[i])
    }
    pub fn by_name(&self, name: &str) -> Option<(usize, &Variable)> {
        self.variables
            .iter()
            .enumerate()
            .find(|(_, v)| v.name == name)
    }

    /// The start values (0 where a variable has none, such as calculated
    /// outputs before initialization).
    pub fn start_values(&self) -> Values {
        Values {
            real: self
                .reals
                .iter()
                .map(|&i| self.variables[i].start.unwrap_or(0.0))
                .collect(),
            int: self
                .ints
                .iter()
                .map(|&i| self.variables[i].start.unwrap_or(0.0) as i32)
                .collect(),
        }
    }

    /// The continuous states and their derivatives as Real value
    /// references, in the order of the derivatives in the table (which is
    /// the order of `<Derivatives>` and of the state vector of 3_2).
    pub fn states_and_derivatives(&self) -> (Vec<usize>, Vec<usize>) {
        let vr_of = |i: usize| self.reals.iter().position(|&p| p == i);
        let mut states = Vec::new();
        let mut derivatives = Vec::new();
        for (i, v) in self.variables.iter().enumerate() {
            let Some(state) = &v.derivative_of else {
                continue;
            };
            let (Some(s), Some(d)) = (self.by_name(state).and_then(|(k, _)| vr_of(k)), vr_of(i))
            else {
                continue; // lint reports it
            };
            states.push(s);
            derivatives.push(d);
        }
        (states, derivatives)
    }

    /// Value references of the Real outputs, for the finite-output guard.
    pub fn real_outputs(&self) -> Vec<usize> {
        (0..self.reals.len())
            .filter(|&vr| self.variables[self.reals[vr]].causality == Causality::Output)
            .collect()
    }

    /// Checks the table against the rules of 2_2 that a table can break:
    /// unique names, legal causality/variability/initial combinations,
    /// start values where required and within min/max, dependencies that
    /// name existing knowns. Returns every problem found.
    pub fn lint(&self) -> Vec<String> {
        let mut problems = Vec::new();
        for (i, v) in self.variables.iter().enumerate() {
            if self.variables[..i].iter().any(|w| w.name == v.name) {
                problems.push(format!("{}: duplicate name", v.name));
            }
            use Causality as C;
            use Variability as V;
            // The legal combinations of 2_2 (causality x variability x
            // initial) that these FMUs can use.
            let legal = matches!(
                (v.causality, v.variability, v.initial),
                (C::Parameter, V::Fixed | V::Tunable, Some(Initial::Exact))
                    | (
                        C::CalculatedParameter,
                        V::Fixed | V::Tunable,
                        Some(Initial::Calculated | Initial::Approx)
                    )
                    | (C::Input, V::Continuous | V::Discrete, None)
                    | (C::Output, V::Continuous | V::Discrete, Some(_))
                    | (C::Output, V::Constant, Some(Initial::Exact))
                    | (C::Local, _, Some(_))
            );
            if !legal {
                problems.push(format!(
                    "{}: illegal combination causality={} variability={} initial={:?}",
                    v.name,
                    v.causality.as_str(),
                    v.variability.as_str(),
                    v.initial.map(Initial::as_str)
                ));
            }
            let needs_start = matches!(v.causality, C::Parameter | C::Input)
                || matches!(v.initial, Some(Initial::Exact | Initial::Approx));
            let forbids_start = v.initial == Some(Initial::Calculated);
            if needs_start && v.start.is_none() {
                problems.push(format!("{}: needs a start value", v.name));
            }
            if forbids_start && v.start.is_some() {
                problems.push(format!(
                    "{}: calculated variable must not have a start value",
                    v.name
                ));
            }
            if let Some(s) = v.start {
                if let Err(e) = v.check(s) {
                    problems.push(format!("start value: {e}"));
                }
            }
            if v.kind == Kind::Real && v.unit.is_none() && !v.description.contains("dimensionless")
            {
                problems.push(format!(
                    "{}: Real without unit must say it is dimensionless",
                    v.name
                ));
            }
            let deps = v
                .initial_dependencies
                .iter()
                .flatten()
                .chain(v.output_dependencies.iter());
            for d in deps {
                match self.by_name(d) {
                    None => problems.push(format!("{}: dependency {d} does not exist", v.name)),
                    Some((_, k)) => {
                        let known =
                            k.causality == C::Input || k.initial == Some(Initial::Exact) || k.state;
                        if !known {
                            problems.push(format!("{}: dependency {d} is not a known", v.name));
                        }
                    }
                }
            }
            // 2_2: the knowns of <Outputs> and <Derivatives> are the inputs
            // and the continuous states.
            for d in &v.output_dependencies {
                let known = self
                    .by_name(d)
                    .is_some_and(|(_, k)| k.causality == C::Input || k.state);
                if !known {
                    problems.push(format!(
                        "{}: dependency {d} is neither an input nor a state",
                        v.name
                    ));
                }
            }
            if !v.output_dependencies.is_empty()
                && v.causality != C::Output
                && v.derivative_of.is_none()
            {
                problems.push(format!(
                    "{}: only outputs and derivatives have run-time dependencies",
                    v.name
                ));
            }
            if let Some(state) = &v.derivative_of {
                match self.by_name(state) {
                    Some((_, k)) if k.state && k.kind == Kind::Real => {}
                    _ => problems.push(format!(
                        "{}: derivative of {state}, which is not a Real state",
                        v.name
                    )),
                }
            }
            if v.state {
                let n = self
                    .variables
                    .iter()
                    .filter(|w| w.derivative_of.as_deref() == Some(v.name.as_str()))
                    .count();
                if n != 1 || v.kind != Kind::Real || v.variability != V::Continuous {
                    problems.push(format!(
                        "{}: a state must be a continuous Real with one derivative ({n} found)",
                        v.name
                    ));
                }
            }
        }
        problems
    }
}

/// `base[i]` with the 1-based index of FMI's structured naming.
pub fn indexed(base: &str, i: usize) -> String {
    format!("{base}[{}]", i + 1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units;

    #[test]
    fn value_references_are_positions_per_type() {
        let mut t = Table::new();
        t.push_at(0, Variable::real("a", "dimensionless").parameter(1.0));
        t.push_at(
            0,
            Variable::integer("n", "mode")
                .parameter(2.0)
                .min(1.0)
                .max(2.0),
        );
        t.push3(1, |i| {
            Variable::real(indexed("u", i), "voltage")
                .unit(&units::VOLT)
                .input(0.0)
        });
        assert_eq!(t.real(2).unwrap().name, "u[2]");
        assert_eq!(t.int(0).unwrap().name, "n");
        assert!(t.real(4).is_none());
        assert_eq!(t.start_values().real, vec![1.0, 0.0, 0.0, 0.0]);
        assert_eq!(t.start_values().int, vec![2]);
        assert!(t.lint().is_empty(), "{:?}", t.lint());
    }

    #[test]
    #[should_panic(expected = "disagree")]
    fn a_wrong_vr_constant_is_caught() {
        let mut t = Table::new();
        t.push_at(1, Variable::real("a", "dimensionless").parameter(1.0));
    }

    #[test]
    fn lint_finds_illegal_tables() {
        let mut t = Table::new();
        let mut v = Variable::real("x", "dimensionless").input(0.0);
        v.initial = Some(Initial::Exact);
        t.push(v);
        t.push(Variable::real("x", "dimensionless").parameter(5.0).max(1.0));
        t.push(Variable::real("y", "no unit").output(["nope"]));
        let p = t.lint();
        assert!(p.iter().any(|s| s.contains("illegal combination")), "{p:?}");
        assert!(p.iter().any(|s| s.contains("duplicate")), "{p:?}");
        assert!(p.iter().any(|s| s.contains("above its max")), "{p:?}");
        assert!(p.iter().any(|s| s.contains("does not exist")), "{p:?}");
        assert!(p.iter().any(|s| s.contains("dimensionless")), "{p:?}");
    }

    #[test]
    fn check_refuses_nan_inf_and_range() {
        let v = Variable::real("m[1]", "mass")
            .unit(&units::KG)
            .parameter(1.0)
            .min(0.0)
            .max(10.0);
        assert!(v.check(5.0).is_ok());
        for bad in [f64::NAN, f64::INFINITY, -1.0, 11.0] {
            let e = v.check(bad).unwrap_err();
            assert!(e.contains("m[1]"), "{e}");
        }
        assert!(v.check(0.0).is_ok(), "an inclusive min admits itself");
    }

    #[test]
    fn an_exclusive_min_refuses_itself_and_says_so() {
        let v = Variable::real("m[1]", "Mass, link 1")
            .unit(&units::KG)
            .above(0.0)
            .parameter(1.0);
        assert_eq!(v.description, "Mass, link 1; must be > 0");
        assert_eq!(v.min, Some(0.0));
        for bad in [0.0, -0.0, -1.0] {
            let e = v.check(bad).unwrap_err();
            assert!(e.contains("m[1]") && e.contains("must be > 0"), "{e}");
        }
        assert!(v.check(f64::from_bits(1)).is_ok(), "the least positive f64");
        // A start value at the exclusive bound is a table error.
        let mut t = Table::new();
        t.push(
            Variable::real("r", "dimensionless")
                .above(0.0)
                .parameter(0.0),
        );
        assert!(
            t.lint().iter().any(|p| p.contains("must be > 0")),
            "{:?}",
            t.lint()
        );
    }
}
