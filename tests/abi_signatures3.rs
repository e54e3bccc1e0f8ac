//! Compile-time check of the exported FMI 3.0 C signatures against the
//! standard's typedefs as bindgen generates them from fmi3FunctionTypes.h
//! (fmi-sys, feature fmi3): `export_fmu3!` is expanded here with fmi-sys's
//! types and every one of the 75 functions is coerced to its
//! `fmi3XxxTYPE`. The bodies call the same `afsmc::fmi3::ffi` functions as
//! the FMU libraries, typed with `afsmc::fmi3::ctypes`, so the build also
//! fails if an alias of ctypes differs from the standard's.

/// Every FMU of the one list, each in a module of its name.
macro_rules! checked {
    ($($fmu:ident),+) => {$(
        #[allow(non_snake_case)]
        mod $fmu {
            afsmc::export_fmu3!(afsmc::fmus::$fmu, check_against = fmi_sys::fmi3);
        }
    )+};
}
afsmc::fmus::for_each_fmu!(checked);

/// The plant's Model Exchange functions too (`export_fmu3!(M,
/// model_exchange)`, which its library uses).
mod arm_plant_model_exchange {
    afsmc::export_fmu3!(
        afsmc::fmus::ArmPlant,
        model_exchange,
        check_against = fmi_sys::fmi3
    );
}

use afsmc::fmi3::ctypes as ours;
use fmi_sys::fmi3 as std_h;

#[test]
fn status_values_match_the_standard_header() {
    assert_eq!(ours::fmi3OK, std_h::fmi3Status_fmi3OK);
    assert_eq!(ours::fmi3Warning, std_h::fmi3Status_fmi3Warning);
    assert_eq!(ours::fmi3Discard, std_h::fmi3Status_fmi3Discard);
    assert_eq!(ours::fmi3Error, std_h::fmi3Status_fmi3Error);
    assert_eq!(ours::fmi3Fatal, std_h::fmi3Status_fmi3Fatal);
    // The FMI 2.0 layer's statuses, which the FMI 3.0 instance passes on,
    // have the same values.
    assert_eq!(afsmc::fmi::ctypes::fmi2Error, std_h::fmi3Status_fmi3Error);
    assert_eq!(
        afsmc::fmi::ctypes::fmi2Discard,
        std_h::fmi3Status_fmi3Discard
    );
}

#[test]
fn version_is_the_headers() {
    // fmi3Functions.h: #define fmi3Version "3.0"
    assert_eq!(ours::VERSION.to_bytes(), b"3.0");
}
