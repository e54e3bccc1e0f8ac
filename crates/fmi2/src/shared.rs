//! What every instance of one model has in common, built once and shared:
//! the variable table (names, descriptions, units: most of an instance's
//! heap before it was shared), the model info, the GUID, the start values,
//! and the per-value-reference rules the hot calls check instead of the
//! table (docs/fmi.md, "Fast paths").
//!
//! Sharing is read-only: [`Consts`] has no interior mutability, so two
//! instances share no mutable state through it. The registry holds one
//! `Arc` per model type while an instance of it lives; the last instance to
//! be freed takes it out, so nothing stays allocated once every instance is
//! freed (a master that dlcloses the library afterwards loses nothing, as
//! the memcheck test of tests/reliability.rs checks).

use super::model::ModelInfo;
use super::state::State;
use super::variables::{Causality, Initial, Table, Values, Variability, Variable};
use std::any::TypeId;
use std::ops::Range;
use std::sync::{Arc, Mutex, MutexGuard};

/// Which standard's rules of setting apply. They differ in one place: FMI
/// 3.0 lets inputs be set in Instantiated ("Inputs u, parameters p and
/// continuous-time states ... are included here", 3.0.2 2_3, state
/// Instantiated), FMI 2.0 from Initialization Mode on (inputs have no
/// initial attribute, 4_2). The FMI 3.0 layer drives this layer's instance
/// with [`SetRules::Fmi3`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SetRules {
    Fmi2,
    Fmi3,
}

/// Whether `v` may be set in `state` under `rules` (the per-variable
/// conditions 1, 3, 6 of the 4_2 state table, and FMI 3.0's inputs in
/// Instantiated; `state` is one of the states in which sets are allowed at
/// all). The one definition used by the precomputed rules and by the
/// refusal messages.
pub fn settable_in(v: &Variable, state: State, rules: SetRules) -> bool {
    if v.variability == Variability::Constant {
        return false;
    }
    match state {
        State::Instantiated => {
            matches!(v.initial, Some(Initial::Exact | Initial::Approx))
                || (rules == SetRules::Fmi3 && v.causality == Causality::Input)
        }
        State::InitializationMode => {
            v.initial == Some(Initial::Exact) || v.causality == Causality::Input
        }
        // 3_2's condition 5: continuous inputs and the continuous states.
        State::ContinuousTimeMode => {
            (v.causality == Causality::Input && v.variability == Variability::Continuous) || v.state
        }
        _ => {
            v.causality == Causality::Input
                || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
    }
}

/// The states a set can be allowed in, with the rules, as bits of
/// [`SetRule::states`]: the rules differ only in Instantiated.
pub const SET_STATES: [(State, SetRules); 6] = [
    (State::Instantiated, SetRules::Fmi2),
    (State::InitializationMode, SetRules::Fmi2),
    (State::StepComplete, SetRules::Fmi2),
    (State::Instantiated, SetRules::Fmi3),
    (State::EventMode, SetRules::Fmi2),
    (State::ContinuousTimeMode, SetRules::Fmi2),
];

/// Every bit of [`SET_STATES`].
const ALL_SET_BITS: u8 = 0b11_1111;

/// The bit of `state` under `rules` in [`SetRule::states`]: `1 << ` its
/// position in [`SET_STATES`]; 0 for states in which no set is allowed
/// (the state check refuses those before any rule is read).
#[inline]
pub fn set_bit(state: State, rules: SetRules) -> u8 {
    set_index(state, rules).map_or(0, |i| 1 << i)
}

/// What a set checks of one variable, without touching its strings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SetRule {
    /// Bit `set_bit(s)` is set when the variable may be set in state `s`.
    pub states: u8,
    /// `lo <= x <= hi` holds exactly when `Variable::check(x)` accepts `x`:
    /// the bounds are min/max clamped to the finite range, so NaN and
    /// +-inf fail the comparisons; an exclusive min becomes the next f64
    /// above it, so that `x >= lo` is `x > min`.
    pub lo: f64,
    pub hi: f64,
}

impl SetRule {
    pub fn of(v: &Variable) -> Self {
        let mut states = 0;
        for (s, rules) in SET_STATES {
            if settable_in(v, s, rules) {
                states |= set_bit(s, rules);
            }
        }
        // A finite x is >= min exactly when it is >= max(min, f64::MIN)
        // (and likewise for max); a NaN bound never refuses in `check`, so
        // it becomes the finite limit too (`f64::max`/`min` return the
        // non-NaN operand). A finite x is > m exactly when it is >=
        // next_up(m) (for m = f64::MAX that is +inf, which `hi` keeps out);
        // x > -inf is every finite x.
        let lo = match v.min {
            Some(m) if v.min_exclusive && m.is_finite() => next_up(m),
            m => m.map_or(f64::MIN, |m| m.max(f64::MIN)),
        };
        SetRule {
            states,
            lo,
            hi: v.max.map_or(f64::MAX, |m| m.min(f64::MAX)),
        }
    }

    /// The rule's verdict for setting `x` in the state of bit `bit`.
    #[inline]
    pub fn accepts(&self, bit: u8, x: f64) -> bool {
        self.states & bit != 0 && x >= self.lo && x <= self.hi
    }
}

/// The least f64 above the finite `x` (`f64::next_up` needs a newer Rust
/// than the workspace's minimum).
pub fn next_up(x: f64) -> f64 {
    if x == 0.0 {
        f64::from_bits(1)
    } else if x > 0.0 {
        f64::from_bits(x.to_bits() + 1)
    } else {
        f64::from_bits(x.to_bits() - 1)
    }
}

/// What a set of one variable in one state must hit: the rule's bounds
/// where the state allows the set, and the empty range [+inf, -inf] (which
/// holds no value, not even +-inf or NaN) where it does not. With one list
/// per state, the per-element check of a set is two comparisons.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SetRange {
    pub lo: f64,
    pub hi: f64,
}

impl SetRange {
    pub fn of(rule: &SetRule, bit: u8) -> Self {
        if rule.states & bit != 0 {
            SetRange {
                lo: rule.lo,
                hi: rule.hi,
            }
        } else {
            SetRange {
                lo: f64::INFINITY,
                hi: f64::NEG_INFINITY,
            }
        }
    }

    /// The same verdict as `rule.accepts(bit, x)` for the rule and bit the
    /// range was made from.
    #[inline]
    pub fn accepts(&self, x: f64) -> bool {
        x >= self.lo && x <= self.hi
    }
}

/// The position of `state` under `rules` in [`SET_STATES`] (and in
/// [`Consts`]' range lists); `None` where no set is allowed.
#[inline]
pub fn set_index(state: State, rules: SetRules) -> Option<usize> {
    match (state, rules) {
        (State::Instantiated, SetRules::Fmi2) => Some(0),
        (State::InitializationMode, _) => Some(1),
        (State::StepComplete, _) => Some(2),
        (State::Instantiated, SetRules::Fmi3) => Some(3),
        (State::EventMode, _) => Some(4),
        (State::ContinuousTimeMode, _) => Some(5),
        _ => None,
    }
}

/// The constants of one model, shared by its instances.
#[derive(Debug)]
pub struct Consts {
    pub info: ModelInfo,
    pub table: Table,
    pub guid: String,
    pub start_values: Values,
    /// Per state of [`SET_STATES`], per Real / Integer value reference.
    pub real_ranges: [Vec<SetRange>; 6],
    pub int_ranges: [Vec<SetRange>; 6],
    /// Value references of the Real outputs, ascending.
    pub outputs: Vec<usize>,
    /// The same as maximal runs of consecutive value references, so that
    /// doStep's snapshot and finiteness check are slice operations.
    pub output_runs: Vec<Range<usize>>,
    /// The continuous states and their derivatives as Real value
    /// references, in state-vector order (Model Exchange; empty otherwise).
    pub states: Vec<usize>,
    pub derivatives: Vec<usize>,
    /// Real value references a directional derivative may seed (inputs
    /// and states) and ask for (outputs and derivatives), as flags per vr.
    pub knowns: Vec<bool>,
    pub unknowns: Vec<bool>,
}

impl Consts {
    pub fn build(info: ModelInfo, table: Table, guid: String) -> Self {
        let ranges = |vrs: &[usize]| -> [Vec<SetRange>; 6] {
            SET_STATES.map(|(st, rules)| {
                vrs.iter()
                    .map(|&i| SetRange::of(&SetRule::of(&table.variables[i]), set_bit(st, rules)))
                    .collect()
            })
        };
        let real_ranges = ranges(&table.reals);
        let int_ranges = ranges(&table.ints);
        let outputs = table.real_outputs();
        let mut output_runs: Vec<Range<usize>> = Vec::new();
        for &vr in &outputs {
            match output_runs.last_mut() {
                Some(r) if r.end == vr => r.end += 1,
                _ => output_runs.push(vr..vr + 1),
            }
        }
        let (states, derivatives) = table.states_and_derivatives();
        let real_var = |vr: usize| &table.variables[table.reals[vr]];
        let knowns = (0..table.reals.len())
            .map(|vr| real_var(vr).causality == Causality::Input || real_var(vr).state)
            .collect();
        let unknowns = (0..table.reals.len())
            .map(|vr| {
                real_var(vr).causality == Causality::Output || real_var(vr).derivative_of.is_some()
            })
            .collect();
        Consts {
            start_values: table.start_values(),
            states,
            derivatives,
            knowns,
            unknowns,
            info,
            guid,
            real_ranges,
            int_ranges,
            outputs,
            output_runs,
            table,
        }
    }
}

/// Models a process can hold at once with shared constants (tests and fuzz
/// targets hold several); past that, an instance builds its own copy.
const SLOTS: usize = 8;
type Slot = Option<(TypeId, Arc<Consts>)>;
const EMPTY: Slot = None;
static REGISTRY: Mutex<[Slot; SLOTS]> = Mutex::new([EMPTY; SLOTS]);

fn registry() -> MutexGuard<'static, [Slot; SLOTS]> {
    // A poisoned lock still holds whole entries (each is written at once).
    REGISTRY.lock().unwrap_or_else(|e| e.into_inner())
}

/// An instance's handle on its model's constants. Dropping it releases the
/// registry's copy when it was the last one.
#[derive(Debug)]
pub struct Shared {
    /// `Some` for the handle's whole life; taken only in `drop`.
    arc: Option<Arc<Consts>>,
    key: TypeId,
}

impl Shared {
    /// The constants of `M`, built by `build` if no live instance of `M`
    /// holds them.
    pub fn of<M: 'static>(build: impl FnOnce() -> Consts) -> Shared {
        let key = TypeId::of::<M>();
        let mut reg = registry();
        if let Some((_, a)) = reg.iter().flatten().find(|(k, _)| *k == key) {
            return Shared {
                arc: Some(Arc::clone(a)),
                key,
            };
        }
        let a = Arc::new(build());
        if let Some(free) = reg.iter_mut().find(|s| s.is_none()) {
            *free = Some((key, Arc::clone(&a)));
        }
        Shared { arc: Some(a), key }
    }

    /// Whether `a` and `b` share one copy (for tests and the memory study).
    pub fn same(a: &Shared, b: &Shared) -> bool {
        match (&a.arc, &b.arc) {
            (Some(x), Some(y)) => Arc::ptr_eq(x, y),
            _ => false,
        }
    }
}

impl std::ops::Deref for Shared {
    type Target = Consts;
    #[inline]
    fn deref(&self) -> &Consts {
        // Always Some outside `drop`.
        self.arc.as_deref().expect("constants released")
    }
}

impl Drop for Shared {
    fn drop(&mut self) {
        // Under the lock, so that an instantiate cannot take a copy between
        // the count and the removal, and two last frees cannot both miss it.
        let mut reg = registry();
        drop(self.arc.take());
        let key = self.key;
        if let Some(slot) = reg
            .iter_mut()
            .find(|s| matches!(s, Some((k, a)) if *k == key && Arc::strong_count(a) == 1))
        {
            *slot = None;
        }
    }
}

/// Checks the set rules of every variable of `table` against the plain
/// rules they are derived from ([`settable_in`], [`Variable::check`]): in
/// every set state, at the edges of f64 and at one ulp either side of each
/// bound and start value (the ulp of the bound's magnitude and the adjacent
/// f64, which is what an exclusive min turns on). The first disagreement, if any, as text. A model
/// crate calls it on its tables in its tests.
pub fn check_set_rules(table: &Table) -> Result<(), String> {
    let t = table;
    for (vrs, kind) in [(&t.reals, "real"), (&t.ints, "int")] {
        for (vr, &i) in vrs.iter().enumerate() {
            let v = &t.variables[i];
            let r = SetRule::of(v);
            for (s, rules) in SET_STATES {
                if (r.states & set_bit(s, rules) != 0) != settable_in(v, s, rules) {
                    return Err(format!(
                        "{kind} vr {vr} {}: state rule in {} ({rules:?})",
                        v.name,
                        s.name()
                    ));
                }
            }
            let mut xs = vec![
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                f64::MAX,
                f64::MIN,
                0.0,
                -0.0,
                1.0,
                -1.0,
                1e300,
                -1e300,
            ];
            for b in [v.min, v.max, v.start].into_iter().flatten() {
                let ulp = b.abs() * f64::EPSILON + f64::MIN_POSITIVE;
                xs.extend([b, b + ulp, b - ulp, next_up(b), -next_up(-b)]);
            }
            // The range part of the rule, whatever the state bits.
            let range = SetRule {
                states: ALL_SET_BITS,
                ..r
            };
            for &x in &xs {
                if range.accepts(ALL_SET_BITS, x) != v.check(x).is_ok() {
                    return Err(format!("{kind} vr {vr} {}: range at {x}", v.name));
                }
            }
            // The per-state ranges the set path reads give the rule's
            // verdict in every state.
            for (st, rules) in SET_STATES {
                let sr = SetRange::of(&r, set_bit(st, rules));
                for &x in &xs {
                    if sr.accepts(x) != r.accepts(set_bit(st, rules), x) {
                        return Err(format!(
                            "{kind} vr {vr} {}: state range in {} at {x}",
                            v.name,
                            st.name()
                        ));
                    }
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tests::Demo;
    use crate::FmuModel;

    #[test]
    fn rules_agree_with_the_table_for_every_model() {
        check_set_rules(&Demo::table()).unwrap();
    }

    #[test]
    fn bounds_at_the_edges_of_f64() {
        let v = Variable::real("x", "dimensionless")
            .parameter(0.0)
            .min(f64::NEG_INFINITY)
            .max(f64::NAN);
        let r = SetRule::of(&v);
        for x in [f64::MIN, f64::MAX, 0.0, f64::NAN, f64::INFINITY] {
            assert_eq!(r.accepts(7, x), v.check(x).is_ok(), "{x}");
        }
    }

    #[test]
    fn exclusive_mins_at_zero_and_the_edges_of_f64() {
        let probes = [
            f64::MIN,
            -next_up(-f64::MIN),
            -1.0,
            -0.0,
            0.0,
            f64::from_bits(1),
            f64::MIN_POSITIVE,
            1.0,
            next_up(1.0),
            -next_up(-f64::MAX),
            f64::MAX,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ];
        let mins = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            f64::MIN,
            f64::MAX,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NAN,
        ];
        for m in mins {
            let v = Variable::real("x", "dimensionless").parameter(0.0).above(m);
            let r = SetRule::of(&v);
            for x in probes {
                assert_eq!(
                    r.accepts(7, x),
                    v.check(x).is_ok(),
                    "min {m} exclusive, x {x}"
                );
            }
        }
        let positive = SetRule::of(
            &Variable::real("x", "dimensionless")
                .parameter(1.0)
                .above(0.0),
        );
        assert!(!positive.accepts(7, 0.0) && !positive.accepts(7, -0.0));
        assert!(positive.accepts(7, f64::from_bits(1)));
    }

    #[test]
    fn instances_share_one_copy_and_the_last_frees_it() {
        struct Key;
        let live = || {
            registry()
                .iter()
                .flatten()
                .any(|(k, _)| *k == TypeId::of::<Key>())
        };
        let build = || Consts::build(Demo::info(), Demo::table(), String::new());
        let a = Shared::of::<Key>(build);
        let b = Shared::of::<Key>(|| unreachable!("a live copy exists"));
        assert!(Shared::same(&a, &b));
        drop(a);
        assert!(live());
        drop(b);
        assert!(!live(), "the last handle must empty the slot");
        let c = Shared::of::<Key>(build);
        assert!(live());
        drop(c);
        assert!(!live());
    }

    #[test]
    fn output_runs_cover_the_outputs() {
        let t = Demo::table();
        let c = Consts::build(Demo::info(), t, String::new());
        let flat: Vec<usize> = c.output_runs.iter().flat_map(|r| r.clone()).collect();
        assert_eq!(flat, c.outputs);
        assert!(!c.outputs.is_empty());
    }
}
