//! The units the FMUs use, each with its SI base-unit exponents (FMI 2.0
//! `BaseUnit`) and one display unit, so that every dimensioned Real carries
//! both `unit` and `displayUnit`. Immutable statics: no instance state.

/// A display unit: `value_display = factor * value + offset`.
#[derive(Debug, PartialEq)]
pub struct DisplayUnit {
    pub name: &'static str,
    pub factor: f64,
    pub offset: f64,
}

/// A unit and its exponents of kg, m, s, A, K, mol, cd, rad.
#[derive(Debug, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub exponents: [i8; 8],
    pub display: &'static [DisplayUnit],
}

/// Names of the exponents in `Unit::exponents`, as FMI's BaseUnit attributes.
pub const BASE_NAMES: [&str; 8] = ["kg", "m", "s", "A", "K", "mol", "cd", "rad"];

const fn unit(name: &'static str, e: [i8; 8], display: &'static [DisplayUnit]) -> Unit {
    Unit {
        name,
        exponents: e,
        display,
    }
}
const fn du(name: &'static str, factor: f64) -> DisplayUnit {
    DisplayUnit {
        name,
        factor,
        offset: 0.0,
    }
}

const DEG: f64 = 180.0 / std::f64::consts::PI;

//                                      kg  m   s   A  K mol cd rad
pub static METRE: Unit = unit("m", [0, 1, 0, 0, 0, 0, 0, 0], &[du("mm", 1e3)]);
pub static METRE_PER_SECOND: Unit = unit("m/s", [0, 1, -1, 0, 0, 0, 0, 0], &[du("mm/s", 1e3)]);
pub static METRE_PER_SECOND2: Unit = unit("m/s2", [0, 1, -2, 0, 0, 0, 0, 0], &[du("mm/s2", 1e3)]);
pub static RAD: Unit = unit("rad", [0, 0, 0, 0, 0, 0, 0, 1], &[du("deg", DEG)]);
pub static RAD_PER_SECOND: Unit = unit("rad/s", [0, 0, -1, 0, 0, 0, 0, 1], &[du("deg/s", DEG)]);
pub static PER_SECOND: Unit = unit("1/s", [0, 0, -1, 0, 0, 0, 0, 0], &[du("1/ms", 1e-3)]);
pub static HERTZ: Unit = unit("Hz", [0, 0, -1, 0, 0, 0, 0, 0], &[du("kHz", 1e-3)]);
pub static PER_SECOND2: Unit = unit("1/s2", [0, 0, -2, 0, 0, 0, 0, 0], &[du("1/ms2", 1e-6)]);
/// The integral gain of a computed-torque controller's error dynamics.
pub static PER_SECOND3: Unit = unit("1/s3", [0, 0, -3, 0, 0, 0, 0, 0], &[du("1/ms3", 1e-9)]);
pub static PER_METRE: Unit = unit("1/m", [0, -1, 0, 0, 0, 0, 0, 0], &[du("1/mm", 1e-3)]);
/// Torque per joint angle (an adaptation rate of the torque baseline).
pub static NM_PER_RAD: Unit = unit(
    "N.m/rad",
    [1, 2, -2, 0, 0, 0, 0, -1],
    &[du("N.mm/rad", 1e3)],
);
pub static SECOND: Unit = unit("s", [0, 0, 1, 0, 0, 0, 0, 0], &[du("ms", 1e3)]);
pub static KG: Unit = unit("kg", [1, 0, 0, 0, 0, 0, 0, 0], &[du("g", 1e3)]);
pub static KG_M2: Unit = unit("kg.m2", [1, 2, 0, 0, 0, 0, 0, 0], &[du("g.cm2", 1e7)]);
pub static AMPERE: Unit = unit("A", [0, 0, 0, 1, 0, 0, 0, 0], &[du("mA", 1e3)]);
pub static VOLT: Unit = unit("V", [1, 2, -3, -1, 0, 0, 0, 0], &[du("mV", 1e3)]);
pub static OHM: Unit = unit("Ohm", [1, 2, -3, -2, 0, 0, 0, 0], &[du("mOhm", 1e3)]);
pub static HENRY: Unit = unit("H", [1, 2, -2, -2, 0, 0, 0, 0], &[du("mH", 1e3)]);
pub static NEWTON_METRE: Unit = unit("N.m", [1, 2, -2, 0, 0, 0, 0, 0], &[du("N.mm", 1e3)]);
/// Torque per angular speed (friction and rotor damping coefficients).
pub static NM_S_PER_RAD: Unit = unit(
    "N.m.s/rad",
    [1, 2, -1, 0, 0, 0, 0, -1],
    &[du("N.mm.s/rad", 1e3)],
);
/// Back-EMF constant.
pub static V_S_PER_RAD: Unit = unit(
    "V.s/rad",
    [1, 2, -2, -1, 0, 0, 0, -1],
    &[du("mV.s/rad", 1e3)],
);
/// Proportional gain of a voltage-output joint controller.
pub static V_PER_RAD: Unit = unit("V/rad", [1, 2, -3, -1, 0, 0, 0, -1], &[du("mV/rad", 1e3)]);
/// Integral gain of a voltage-output joint controller.
pub static V_PER_RAD_S: Unit = unit(
    "V/(rad.s)",
    [1, 2, -4, -1, 0, 0, 0, -1],
    &[du("mV/(rad.s)", 1e3)],
);
/// Torque constant.
pub static NM_PER_A: Unit = unit("N.m/A", [1, 2, -2, -1, 0, 0, 0, 0], &[du("mN.m/A", 1e3)]);
/// A current mapped to workspace velocity per ohm, `J(q) (r/Kb) I` (an
/// input of the voltage AFSMC's fuzzy approximator).
pub static M_PER_S_OHM: Unit = unit(
    "m/(s.Ohm)",
    [-1, -1, 2, 2, 0, 0, 0, 0],
    &[du("mm/(s.Ohm)", 1e3)],
);
/// The units of the Model Exchange derivatives.
pub static RAD_PER_SECOND2: Unit = unit("rad/s2", [0, 0, -2, 0, 0, 0, 0, 1], &[du("deg/s2", DEG)]);
pub static AMPERE_PER_SECOND: Unit = unit("A/s", [0, 0, -1, 1, 0, 0, 0, 0], &[du("mA/s", 1e3)]);
pub static VOLT_PER_SECOND: Unit = unit("V/s", [1, 2, -4, -1, 0, 0, 0, 0], &[du("mV/s", 1e3)]);
/// The catalog the XML writer draws from (only the units a table uses are
/// written).
pub static ALL: &[&Unit] = &[
    &METRE,
    &METRE_PER_SECOND,
    &METRE_PER_SECOND2,
    &RAD,
    &RAD_PER_SECOND,
    &PER_SECOND,
    &HERTZ,
    &PER_SECOND2,
    &PER_METRE,
    &NM_PER_RAD,
    &SECOND,
    &KG,
    &KG_M2,
    &AMPERE,
    &VOLT,
    &OHM,
    &HENRY,
    &NEWTON_METRE,
    &NM_S_PER_RAD,
    &V_S_PER_RAD,
    &NM_PER_A,
    &V_PER_RAD,
    &V_PER_RAD_S,
    &M_PER_S_OHM,
    &PER_SECOND3,
    &RAD_PER_SECOND2,
    &AMPERE_PER_SECOND,
    &VOLT_PER_SECOND,
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_and_volt_is_si() {
        for (i, u) in ALL.iter().enumerate() {
            assert!(ALL[..i].iter().all(|w| w.name != u.name), "{}", u.name);
            assert_eq!(u.display.len(), 1, "{}", u.name);
        }
        // V = W/A = kg m2 s-3 A-1; Ohm = V/A; H = Ohm s; V s/rad * A = N m.
        assert_eq!(VOLT.exponents, [1, 2, -3, -1, 0, 0, 0, 0]);
        let add = |a: [i8; 8], b: [i8; 8]| std::array::from_fn::<i8, 8, _>(|k| a[k] + b[k]);
        assert_eq!(add(OHM.exponents, AMPERE.exponents), VOLT.exponents);
        assert_eq!(add(OHM.exponents, SECOND.exponents), HENRY.exponents);
        assert_eq!(
            add(NM_PER_A.exponents, AMPERE.exponents),
            NEWTON_METRE.exponents
        );
        assert_eq!(
            add(NM_S_PER_RAD.exponents, RAD_PER_SECOND.exponents),
            NEWTON_METRE.exponents
        );
        assert_eq!(add(V_PER_RAD.exponents, RAD.exponents), VOLT.exponents);
        assert_eq!(
            add(V_PER_RAD_S.exponents, SECOND.exponents),
            V_PER_RAD.exponents
        );
        assert_eq!(
            add(PER_SECOND3.exponents, SECOND.exponents),
            PER_SECOND2.exponents
        );
        // Power balance of a motor: V.s/rad * rad/s = V.
        assert_eq!(
            add(V_S_PER_RAD.exponents, RAD_PER_SECOND.exponents),
            VOLT.exponents
        );
    }
}
