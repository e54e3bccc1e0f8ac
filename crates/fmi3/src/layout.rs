//! The FMI 3.0 view of an FMI 2.0 variable table: one source, two XMLs.
//!
//! - Three consecutive rows `base[1]`, `base[2]`, `base[3]` of one kind,
//!   causality, variability, initial, unit, bounds and nominal become one
//!   array variable `base` of dimension 3 (`<Dimension start="3"/>`),
//!   with the three start values; every other row stays a scalar. A
//!   vector whose rows differ in anything but start value and description
//!   is a table error ([`Layout::of`] returns it): an FMI 3.0 array has one
//!   unit, one range, one description.
//! - Reals become `Float64`, Integers `Int32` (mode parameters stay
//!   integers, as in FMI 2.0, not Enumerations).
//! - FMI 3.0 value references are one space over all types and name a
//!   whole array: `time`, the independent variable the standard requires
//!   ("exactly one variable of an FMU must be defined as independent",
//!   2_4), is 0, the k-th variable of the layout (0-based) is k + 1.
//! - Each variable keeps the FMI 2.0 value references of its elements, so
//!   a get or set of an array is a copy from or into the same
//!   [`afsmc_fmi2::Values`] the FMI 2.0 layer uses.
//! - An array depends on every variable that one of its elements depends
//!   on (`providesPerElementDependencies="false"`): `q[k]` on `q0[k]`
//!   makes `q` depend on `q0`.
//! - An array's description is its rows' common text: "Joint position,
//!   joint 1" .. "joint 3" becomes "Joint position, per joint".

use afsmc_fmi2::variables::{Kind, Variable};
use afsmc_fmi2::Table;

/// One FMI 3.0 variable: a scalar row or a vector of three.
#[derive(Clone, Debug, PartialEq)]
pub struct Var3 {
    /// The FMI 3.0 name (the base name of a vector).
    pub name: String,
    pub description: String,
    /// FMI 3.0 value reference.
    pub vr: u32,
    /// Positions in the FMI 2.0 table's `variables` of the elements, in
    /// order (one for a scalar, three for a vector).
    pub rows: Vec<usize>,
    /// FMI 2.0 value references (per kind) of the elements, in order.
    pub vr2: Vec<usize>,
    /// `Some(3)` for a vector.
    pub dimension: Option<usize>,
}

/// The FMI 3.0 variables of a table, in the table's order.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    pub vars: Vec<Var3>,
}

/// The value reference of the independent variable `time`.
pub const TIME_VR: u32 = 0;

/// The array name of element `k` (1-based): `base` of `base[k]`, and
/// `der(base)` of a derivative `der(base[k])` (FMI 3.0 names the
/// derivative of an array as an array, 2_4).
fn element(name: &str, k: usize) -> Option<String> {
    if let Some(inner) = name.strip_prefix("der(").and_then(|s| s.strip_suffix(')')) {
        return element(inner, k).map(|base| format!("der({base})"));
    }
    name.strip_suffix(&format!("[{k}]")).map(str::to_owned)
}

/// Two rows that may be elements of one FMI 3.0 array.
fn same_but_start(a: &Variable, b: &Variable) -> bool {
    a.kind == b.kind
        && a.causality == b.causality
        && a.variability == b.variability
        && a.initial == b.initial
        && a.unit.map(|u| u.name) == b.unit.map(|u| u.name)
        && a.display_unit == b.display_unit
        && a.min == b.min
        && a.min_exclusive == b.min_exclusive
        && a.max == b.max
        && a.nominal == b.nominal
        && a.initial_dependencies.is_some() == b.initial_dependencies.is_some()
        && a.start.is_some() == b.start.is_some()
}

/// The common description of a vector's rows. Equal texts stay. Rows that
/// differ only in the element's number keep their common text around it:
/// "Joint position, joint 1" .. "joint 3" becomes "Joint position, per
/// joint" (the number after ", <word> "), "Mass of link 1; must be > 0"
/// becomes "Mass of link 1, 2, 3; must be > 0" (any other place).
pub fn array_description(texts: &[&str]) -> String {
    let first = texts[0];
    if texts.iter().all(|t| *t == first) {
        return first.to_string();
    }
    let common_prefix = |a: &str, b: &str| {
        a.char_indices()
            .zip(b.chars())
            .find(|((_, x), y)| x != y)
            .map_or(a.len().min(b.len()), |((i, _), _)| i)
    };
    let mut p = first.len();
    let mut q = first.len();
    for t in &texts[1..] {
        p = p.min(common_prefix(first, t));
        let rev_a: String = first.chars().rev().collect();
        let rev_b: String = t.chars().rev().collect();
        q = q.min(common_prefix(&rev_a, &rev_b));
    }
    let q = q.min(first.len() - p);
    let (prefix, suffix) = (&first[..p], &first[first.len() - q..]);
    let numbered = prefix
        .rfind(", ")
        .map(|i| (i, &prefix[i + 2..]))
        .filter(|(_, w)| w.ends_with(' ') && !w.trim_end().contains(' ') && !w.trim().is_empty());
    match numbered {
        Some((i, w)) => format!("{}, per {}{suffix}", &prefix[..i], w.trim_end()),
        None => {
            let middles: Vec<&str> = texts.iter().map(|t| &t[p..t.len() - q]).collect();
            format!("{prefix}{}{suffix}", middles.join(", "))
        }
    }
}

impl Layout {
    /// The FMI 3.0 variables of `table`, or the rows that cannot form an
    /// array.
    pub fn of(table: &Table) -> Result<Layout, String> {
        let vr2 = |i: usize| -> usize {
            let v = &table.variables[i];
            let list = match v.kind {
                Kind::Real => &table.reals,
                Kind::Integer => &table.ints,
            };
            list.iter()
                .position(|&p| p == i)
                .expect("every row has a value reference")
        };
        let mut vars = Vec::new();
        let vs = &table.variables;
        let mut i = 0;
        while i < vs.len() {
            let vr = vars.len() as u32 + 1;
            let base = element(&vs[i].name, 1);
            match base {
                Some(base) => {
                    let rows = [i, i + 1, i + 2];
                    for (k, &r) in rows.iter().enumerate().skip(1) {
                        let ok = vs.get(r).is_some_and(|v| {
                            element(&v.name, k + 1).as_ref() == Some(&base)
                                && same_but_start(&vs[i], v)
                        });
                        if !ok {
                            return Err(format!(
                                "{}: not followed by {base}[{}] of the same kind, causality, \
                                 variability, initial, unit and bounds",
                                vs[i].name,
                                k + 1
                            ));
                        }
                    }
                    let texts: Vec<&str> =
                        rows.iter().map(|&r| vs[r].description.as_str()).collect();
                    vars.push(Var3 {
                        name: base,
                        description: array_description(&texts),
                        vr,
                        rows: rows.to_vec(),
                        vr2: rows.iter().map(|&r| vr2(r)).collect(),
                        dimension: Some(3),
                    });
                    i += 3;
                }
                None => {
                    if vs[i].name.ends_with(']') || vs[i].name.ends_with("])") {
                        return Err(format!(
                            "{}: an indexed row that does not start a vector of three",
                            vs[i].name
                        ));
                    }
                    vars.push(Var3 {
                        name: vs[i].name.clone(),
                        description: vs[i].description.clone(),
                        vr,
                        rows: vec![i],
                        vr2: vec![vr2(i)],
                        dimension: None,
                    });
                    i += 1;
                }
            }
        }
        Ok(Layout { vars })
    }

    /// The FMI 3.0 variable with value reference `vr` (not `time`).
    pub fn get(&self, vr: u32) -> Option<&Var3> {
        (vr as usize).checked_sub(1).and_then(|k| self.vars.get(k))
    }

    /// The FMI 3.0 variable that holds the FMI 2.0 row named `name` (a
    /// scalar's name or an element's `base[k]`).
    pub fn holding(&self, table: &Table, name: &str) -> Option<&Var3> {
        let (row, _) = table.by_name(name)?;
        self.vars.iter().find(|v| v.rows.contains(&row))
    }

    /// The first row of a variable: kind, causality, unit, bounds.
    pub fn row<'t>(&self, table: &'t Table, v: &Var3) -> &'t Variable {
        &table.variables[v.rows[0]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use afsmc_fmi2::units;
    use afsmc_fmi2::variables::indexed;

    fn table() -> Table {
        let mut t = Table::new();
        t.push(Variable::real("k", "gain, dimensionless").parameter(2.0));
        t.push3(1, |i| {
            Variable::real(indexed("u", i), format!("Voltage, motor {}", i + 1))
                .unit(&units::VOLT)
                .input(i as f64)
        });
        t.push(
            Variable::integer("mode", "1 = a, 2 = b")
                .parameter(1.0)
                .min(1.0)
                .max(2.0),
        );
        t.push3(4, |i| {
            Variable::real(indexed("y", i), "output").output(["k", "u[1]"])
        });
        t
    }

    #[test]
    fn vectors_become_arrays_with_one_value_reference() {
        let t = table();
        let l = Layout::of(&t).unwrap();
        let names: Vec<&str> = l.vars.iter().map(|v| v.name.as_str()).collect();
        assert_eq!(names, ["k", "u", "mode", "y"]);
        assert_eq!(
            l.vars.iter().map(|v| v.vr).collect::<Vec<_>>(),
            [1, 2, 3, 4]
        );
        assert_eq!(l.vars[1].vr2, [1, 2, 3]);
        assert_eq!(l.vars[1].dimension, Some(3));
        assert_eq!(l.vars[1].description, "Voltage, per motor");
        assert_eq!(l.vars[2].vr2, [0], "Integer vr 0");
        assert_eq!(l.vars[3].vr2, [4, 5, 6]);
        assert_eq!(l.vars[3].description, "output");
        assert_eq!(l.get(2).unwrap().name, "u");
        assert!(l.get(TIME_VR).is_none() && l.get(5).is_none());
        assert_eq!(l.holding(&t, "u[3]").unwrap().name, "u");
    }

    #[test]
    fn a_vector_whose_rows_differ_is_refused() {
        let mut t = table();
        t.variables[2].max = Some(1.0);
        let e = Layout::of(&t).unwrap_err();
        assert!(e.contains("u[1]"), "{e}");
        let mut t = table();
        t.variables[3].name = "u[4]".into();
        assert!(Layout::of(&t).is_err());
    }

    #[test]
    fn descriptions() {
        assert_eq!(
            array_description(&[
                "Joint position, joint 1",
                "Joint position, joint 2",
                "Joint position, joint 3"
            ]),
            "Joint position, per joint"
        );
        assert_eq!(array_description(&["same", "same", "same"]), "same");
        assert_eq!(
            array_description(&[
                "Mass of link 1; must be > 0",
                "Mass of link 2; must be > 0",
                "Mass of link 3; must be > 0"
            ]),
            "Mass of link 1, 2, 3; must be > 0"
        );
        assert_eq!(
            array_description(&[
                "R, motor 1; must be > 0",
                "R, motor 2; must be > 0",
                "R, motor 3; must be > 0"
            ]),
            "R, per motor; must be > 0"
        );
    }
}
