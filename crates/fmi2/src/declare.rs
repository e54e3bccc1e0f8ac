//! One declaration per variable: [`variables!`](crate::variables) turns a
//! list of rows `NAME: Shape = declaration;` into
//! - a typed handle per row (`pub const NAME: Handle<Shape>`), whose value
//!   reference is the row's position among the rows of its base type, so
//!   that the references are sequential by construction;
//! - the table function, which pushes the rows in declaration order.
//!
//! The shape is in the handle's type: [`Values`] is indexed by
//! `Handle<Real>` (an `f64`), `Handle<Real3>` (an `[f64; 3]`) or
//! `Handle<Int>` (an `i32`), so that reading a scalar as a 3-vector, or an
//! Integer as a Real, does not compile. A block of variables that several
//! FMUs share is a shape of its own (a type implementing [`Shape`] whose
//! declaration is a [`Decl`] of several variables, declared once with this
//! same macro), read back through [`Handle::field`].
//!
//! ```
//! use afsmc_fmi2::declare::{var, Handle, Int, Real, Real3};
//! use afsmc_fmi2::units::{METRE, PER_SECOND};
//! afsmc_fmi2::variables! {
//!     pub fn table() {
//!         let gain = 2.0;
//!     }
//!     POSITION: Real3 = var("x", "Measured position, axis").unit(&METRE).input([0.0; 3]);
//!     GAIN: Real = var("k", "Feedback gain").unit(&PER_SECOND).above(0.0).parameter(gain);
//!     MODE: Int = var("mode", "1 = on, 2 = off").min(1.0).max(2.0).parameter(1);
//! }
//! let t = table();
//! assert_eq!(t.real(GAIN.vr()).unwrap().name, "k");
//! assert_eq!(POSITION.element(2).vr(), 2);
//! assert_eq!((REAL_COUNT, INTEGER_COUNT), (4, 1));
//! let mut v = t.start_values();
//! v[GAIN] = 3.0;
//! assert_eq!(v[POSITION], [0.0; 3]);
//! // let wrong: [f64; 3] = v[GAIN]; // does not compile
//! ```

use super::units::Unit;
use super::variables::{indexed, Kind, Table, Values, Variable};
use std::marker::PhantomData;
use std::ops::{Index, IndexMut};

/// What a row declares: its base type and how many consecutive value
/// references of that type it takes. A block of rows that several FMUs
/// share implements this (and nothing else) and is declared with
/// [`Decl::of`].
pub trait Shape: Sized {
    const KIND: Kind;
    const LEN: usize;
}

/// A shape of one variable or a vector of them: what [`var`] declares.
pub trait Element: Shape {
    /// The start values a declaration of this shape takes.
    type Start;
    /// The variables of a row named `name` described as `description`
    /// (a vector's elements get `name[i]` and `description i`).
    fn declare(name: &str, description: &str) -> Vec<Variable>;
    /// `start` element by element.
    fn starts(start: Self::Start) -> Vec<f64>;
}

/// A scalar Real.
pub enum Real {}
/// Three Reals `name[1..3]`: a vector of the model.
pub enum Real3 {}
/// A scalar Integer (a mode code or a count).
pub enum Int {}

impl Shape for Real {
    const KIND: Kind = Kind::Real;
    const LEN: usize = 1;
}

impl Element for Real {
    type Start = f64;
    fn declare(name: &str, description: &str) -> Vec<Variable> {
        vec![Variable::real(name, description)]
    }
    fn starts(start: f64) -> Vec<f64> {
        vec![start]
    }
}

impl Shape for Real3 {
    const KIND: Kind = Kind::Real;
    const LEN: usize = 3;
}

impl Element for Real3 {
    type Start = [f64; 3];
    fn declare(name: &str, description: &str) -> Vec<Variable> {
        (0..3)
            .map(|i| Variable::real(indexed(name, i), format!("{description} {}", i + 1)))
            .collect()
    }
    fn starts(start: [f64; 3]) -> Vec<f64> {
        start.to_vec()
    }
}

impl Shape for Int {
    const KIND: Kind = Kind::Integer;
    const LEN: usize = 1;
}

impl Element for Int {
    type Start = i32;
    fn declare(name: &str, description: &str) -> Vec<Variable> {
        vec![Variable::integer(name, description)]
    }
    fn starts(start: i32) -> Vec<f64> {
        vec![f64::from(start)]
    }
}

/// The value reference of one row, typed by its shape.
pub struct Handle<S> {
    vr: usize,
    shape: PhantomData<fn() -> S>,
}

impl<S> Clone for Handle<S> {
    fn clone(&self) -> Self {
        *self
    }
}
impl<S> Copy for Handle<S> {}
impl<S> PartialEq for Handle<S> {
    fn eq(&self, other: &Self) -> bool {
        self.vr == other.vr
    }
}
impl<S> std::fmt::Debug for Handle<S> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Handle({})", self.vr)
    }
}

impl<S> Handle<S> {
    /// The handle of value reference `vr` (written by [`variables!`](crate::variables)).
    pub const fn at(vr: usize) -> Self {
        Handle {
            vr,
            shape: PhantomData,
        }
    }
    /// The first value reference of the row.
    pub const fn vr(self) -> usize {
        self.vr
    }
    /// A row of the block this handle points at: `inner` is a handle of
    /// the block's own declaration (relative to the block's start).
    pub const fn field<T>(self, inner: Handle<T>) -> Handle<T> {
        Handle::at(self.vr + inner.vr)
    }
}

impl<S: Shape> Handle<S> {
    /// The row's value references, as a master sends them.
    pub fn vrs(self) -> std::ops::Range<u32> {
        self.vr as u32..(self.vr + S::LEN) as u32
    }
}

impl Handle<Real3> {
    /// Element `i` (0-based) of the vector.
    pub const fn element(self, i: usize) -> Handle<Real> {
        assert!(i < 3, "a Real3 has three elements");
        Handle::at(self.vr + i)
    }
}

/// The value reference of row `row` in a declaration whose rows have the
/// shapes `shapes` (base type, length): the number of earlier rows' values
/// of the same base type.
pub const fn value_reference(shapes: &[(Kind, usize)], row: usize) -> usize {
    let mut vr = 0;
    let mut k = 0;
    while k < row {
        if shapes[k].0 as u8 == shapes[row].0 as u8 {
            vr += shapes[k].1;
        }
        k += 1;
    }
    vr
}

/// How many values of base type `kind` the rows `shapes` take.
pub const fn count(shapes: &[(Kind, usize)], kind: Kind) -> usize {
    let mut n = 0;
    let mut k = 0;
    while k < shapes.len() {
        if shapes[k].0 as u8 == kind as u8 {
            n += shapes[k].1;
        }
        k += 1;
    }
    n
}

/// The declaration of one row: its variables (one, or three for a vector,
/// or a block's), finished by the builder methods below, each of which
/// applies to every element.
#[derive(Clone, Debug, PartialEq)]
pub struct Decl<S> {
    variables: Vec<Variable>,
    shape: PhantomData<fn() -> S>,
}

/// A row named `name` described as `description`; its shape is the one the
/// row declares (`NAME: Real3 = var(...)`).
pub fn var<S: Element>(name: &str, description: &str) -> Decl<S> {
    Decl::of(S::declare(name, description))
}

/// The derivatives of the row of states named `state`: `der(x)`, or
/// `der(x[i])` for a vector (structured naming, 2_2), each
/// [`Variable::derivative_of`] its state.
pub fn der<S: Element>(state: &str, description: &str) -> Decl<S> {
    let variables = S::declare(state, description)
        .into_iter()
        .map(|v| {
            let mut d = Variable::real(format!("der({})", v.name), v.description);
            d.kind = v.kind;
            d.derivative_of(v.name)
        })
        .collect();
    Decl::of(variables)
}

impl<S: Shape> Decl<S> {
    /// A row of ready variables (a block's), `S::LEN` of them of base
    /// type `S::KIND`.
    pub fn of(variables: Vec<Variable>) -> Self {
        assert_eq!(variables.len(), S::LEN, "a declaration of the wrong length");
        assert!(variables.iter().all(|v| v.kind == S::KIND));
        Decl {
            variables,
            shape: PhantomData,
        }
    }
    fn map(mut self, f: impl Fn(Variable) -> Variable) -> Self {
        self.variables = self.variables.into_iter().map(f).collect();
        self
    }
    fn map_indexed(mut self, f: impl Fn(usize, Variable) -> Variable) -> Self {
        self.variables = self
            .variables
            .into_iter()
            .enumerate()
            .map(|(i, v)| f(i, v))
            .collect();
        self
    }
    /// An output, calculated in Initialization Mode; its dependencies are
    /// set by [`initial_dependencies`](Self::initial_dependencies) (none
    /// otherwise).
    pub fn output(self) -> Self {
        self.map(|v| v.output(std::iter::empty::<String>()))
    }
    /// A calculated parameter, element `i` computed from `dependencies(i)`.
    pub fn calculated_parameter(self, dependencies: impl Fn(usize) -> Vec<String>) -> Self {
        self.map_indexed(|i, v| v.calculated_parameter(dependencies(i)))
    }
    /// The knowns element `i` depends on in Initialization Mode.
    pub fn initial_dependencies(self, dependencies: impl Fn(usize) -> Vec<String>) -> Self {
        self.map_indexed(|i, mut v| {
            v.initial_dependencies = Some(dependencies(i));
            v
        })
    }
    pub fn unit(self, unit: &'static Unit) -> Self {
        self.map(|v| v.unit(unit))
    }
    /// An inclusive lower bound.
    pub fn min(self, bound: f64) -> Self {
        self.map(|v| v.min(bound))
    }
    /// An exclusive lower bound (see [`Variable::above`]).
    pub fn above(self, bound: f64) -> Self {
        self.map(|v| v.above(bound))
    }
    pub fn max(self, bound: f64) -> Self {
        self.map(|v| v.max(bound))
    }
    pub fn nominal(self, nominal: f64) -> Self {
        self.map(|v| v.nominal(nominal))
    }
    pub fn tunable(self) -> Self {
        self.map(Variable::tunable)
    }
    /// Continuous-time states (see [`Variable::state`]).
    pub fn state(self) -> Self {
        self.map(Variable::state)
    }
    /// Event indicators ([`Variable::event_indicator`]).
    pub fn event_indicator(self) -> Self {
        self.map(Variable::event_indicator)
    }
    /// Local variables calculated from the knowns ([`Variable::local`]).
    pub fn local(self) -> Self {
        self.map(Variable::local)
    }
    /// Element `i` depends on the knowns `dependencies(i)` in Event and
    /// Continuous-Time Mode ([`Variable::depends_on`]).
    pub fn depends_on(self, dependencies: impl Fn(usize) -> Vec<String>) -> Self {
        self.map_indexed(|i, v| v.depends_on(dependencies(i)))
    }
    /// Pushes the row into `t` at `at`, which must be where the table has
    /// got to (it is, when the table is written by [`variables!`](crate::variables)).
    pub fn push(self, t: &mut Table, at: Handle<S>) {
        for (k, v) in self.variables.into_iter().enumerate() {
            t.push_at(at.vr() + k, v);
        }
    }
    /// The row's variables.
    pub fn into_variables(self) -> Vec<Variable> {
        self.variables
    }
}

impl<S: Element> Decl<S> {
    /// A fixed parameter (initial="exact") starting at `start`.
    pub fn parameter(self, start: impl Into<S::Start>) -> Self {
        let starts = S::starts(start.into());
        self.map_indexed(|i, v| v.parameter(starts[i]))
    }
    /// An input starting at `start`.
    pub fn input(self, start: impl Into<S::Start>) -> Self {
        let starts = S::starts(start.into());
        self.map_indexed(|i, v| v.input(starts[i]))
    }
}

impl Index<Handle<Real>> for Values {
    type Output = f64;
    #[inline]
    fn index(&self, h: Handle<Real>) -> &f64 {
        &self.real[h.vr]
    }
}
impl IndexMut<Handle<Real>> for Values {
    #[inline]
    fn index_mut(&mut self, h: Handle<Real>) -> &mut f64 {
        &mut self.real[h.vr]
    }
}
impl Index<Handle<Real3>> for Values {
    type Output = [f64; 3];
    // Inline: the adapters' generic code is instantiated in the FMU crates,
    // which do not inline across crates otherwise. One range check for the
    // three (a step reads ten of these).
    #[inline]
    fn index(&self, h: Handle<Real3>) -> &[f64; 3] {
        self.real[h.vr..h.vr + 3]
            .try_into()
            .expect("a range of three")
    }
}
impl IndexMut<Handle<Real3>> for Values {
    #[inline]
    fn index_mut(&mut self, h: Handle<Real3>) -> &mut [f64; 3] {
        (&mut self.real[h.vr..h.vr + 3])
            .try_into()
            .expect("a range of three")
    }
}
impl Index<Handle<Int>> for Values {
    type Output = i32;
    #[inline]
    fn index(&self, h: Handle<Int>) -> &i32 {
        &self.int[h.vr]
    }
}
impl IndexMut<Handle<Int>> for Values {
    #[inline]
    fn index_mut(&mut self, h: Handle<Int>) -> &mut i32 {
        &mut self.int[h.vr]
    }
}

/// Declares the variables of one FMU (or of one shared block), one row
/// each, in ScalarVariable order:
///
/// ```text
/// variables! {
///     pub fn table() {
///         let d = Params::default();     // what the rows' start values read
///     }
///     NAME: Shape = var("name", "description").unit(&U).min(0.0).parameter(d.x);
///     ...
/// }
/// ```
///
/// writes `pub const NAME: Handle<Shape>` for each row, `REAL_COUNT` and
/// `INTEGER_COUNT`, and `pub fn table() -> Table`. One invocation per
/// module (it also writes two private items, `DeclaredRow` and
/// `DECLARED_SHAPES`).
#[macro_export]
macro_rules! variables {
    (
        $vis:vis fn $table:ident() { $($setup:stmt;)* }
        $($name:ident : $shape:ty = $decl:expr;)+
    ) => {
        #[allow(non_camel_case_types, clippy::upper_case_acronyms, dead_code)]
        #[repr(usize)]
        enum DeclaredRow { $($name),+ }
        const DECLARED_SHAPES: &[($crate::variables::Kind, usize)] = &[
            $((<$shape as $crate::declare::Shape>::KIND, <$shape as $crate::declare::Shape>::LEN)),+
        ];
        $(
            pub const $name: $crate::declare::Handle<$shape> = $crate::declare::Handle::at(
                $crate::declare::value_reference(DECLARED_SHAPES, DeclaredRow::$name as usize),
            );
        )+
        /// Number of Real value references.
        #[allow(dead_code)]
        pub const REAL_COUNT: usize =
            $crate::declare::count(DECLARED_SHAPES, $crate::variables::Kind::Real);
        /// Number of Integer value references.
        #[allow(dead_code)]
        pub const INTEGER_COUNT: usize =
            $crate::declare::count(DECLARED_SHAPES, $crate::variables::Kind::Integer);
        /// The variables in ScalarVariable order.
        #[allow(redundant_semicolons)]
        $vis fn $table() -> $crate::Table {
            $($setup;)*
            let mut table = $crate::Table::new();
            $(
                let row: $crate::declare::Decl<$shape> = $decl;
                row.push(&mut table, $name);
            )+
            table
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{METRE, VOLT};

    mod block {
        use crate::declare::{var, Real, Real3};
        use crate::units::METRE;
        crate::variables! {
            pub fn variables() {}
            CENTRE: Real3 = var("c", "Centre, axis").unit(&METRE).parameter([1.0, 2.0, 3.0]);
            RADIUS: Real = var("r_c", "Radius").unit(&METRE).above(0.0).parameter(0.5);
        }
    }

    /// A block of four Reals declared by the macro.
    pub enum Circle {}
    impl Shape for Circle {
        const KIND: Kind = Kind::Real;
        const LEN: usize = block::REAL_COUNT;
    }

    crate::variables! {
        fn demo() {
            let half = 0.5;
        }
        VOLTAGE: Real3 = var("u", "Voltage, motor").unit(&VOLT).input([0.0; 3]);
        MODE: Int = var("mode", "1 or 2").min(1.0).max(2.0).parameter(2);
        GAIN: Real = var("k", "Gain, dimensionless").min(0.0).parameter(half);
        CIRCLE: Circle = Decl::of(block::variables().variables);
        LEVEL: Int = var("level", "A count").min(0.0).max(9.0).parameter(3);
        POSITION: Real3 = var("X", "Position, axis").unit(&METRE).output();
    }

    #[test]
    fn value_references_follow_the_rows() {
        assert_eq!(
            (VOLTAGE.vr(), GAIN.vr(), CIRCLE.vr(), POSITION.vr()),
            (0, 3, 4, 8),
            "Reals in row order"
        );
        assert_eq!((MODE.vr(), LEVEL.vr()), (0, 1), "Integers apart");
        assert_eq!((REAL_COUNT, INTEGER_COUNT), (11, 2));
        let t = demo();
        assert!(t.lint().is_empty(), "{:?}", t.lint());
        assert_eq!(t.reals.len(), REAL_COUNT);
        assert_eq!(t.real(VOLTAGE.element(2).vr()).unwrap().name, "u[3]");
        assert_eq!(
            t.real(VOLTAGE.element(2).vr()).unwrap().description,
            "Voltage, motor 3"
        );
        assert_eq!(
            t.real(CIRCLE.field(block::RADIUS).vr()).unwrap().name,
            "r_c"
        );
        assert_eq!(
            t.real(GAIN.vr()).unwrap().description,
            "Gain, dimensionless"
        );
        assert_eq!(t.int(LEVEL.vr()).unwrap().name, "level");
        let v = t.start_values();
        assert_eq!(v[CIRCLE.field(block::CENTRE)], [1.0, 2.0, 3.0]);
        assert_eq!((v[GAIN], v[MODE], v[LEVEL]), (0.5, 2, 3));
        assert_eq!(VOLTAGE.vrs(), 0..3);
    }

    #[test]
    fn handles_write_their_values() {
        let mut v = demo().start_values();
        v[POSITION] = [4.0, 5.0, 6.0];
        v[POSITION.element(0)] = -1.0;
        v[MODE] = 1;
        assert_eq!(&v.real[8..11], &[-1.0, 5.0, 6.0]);
        assert_eq!(v.int, vec![1, 3]);
    }

    #[test]
    #[should_panic(expected = "wrong length")]
    fn a_block_of_the_wrong_length_is_refused() {
        let _ = Decl::<Real3>::of(vec![Variable::real("a", "dimensionless")]);
    }
}
