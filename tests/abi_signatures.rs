//! Compile-time check of the exported C signatures against the standard's
//! typedefs as bindgen generates them from fmi2FunctionTypes.h (fmi-sys):
//! the export macro is expanded here with fmi-sys's types and every
//! function is coerced to its `fmi2XxxTYPE`. The bodies call the same
//! `afsmc::fmi::ffi` functions as the FMU libraries, typed with
//! `afsmc::fmi::ctypes`, so the build also fails if any alias of ctypes
//! differs from the standard's. (Not a normal dependency: see Cargo.toml.)

/// Every FMU of the one list, each in a module of its name.
macro_rules! checked {
    ($($fmu:ident),+) => {$(
        #[allow(non_snake_case)]
        mod $fmu {
            afsmc::export_fmu!(afsmc::fmus::$fmu, check_against = fmi_sys::fmi2);
        }
    )+};
}
afsmc::fmus::for_each_fmu!(checked);

/// The plant's Model Exchange functions too (`export_fmu!(M,
/// model_exchange)`, which its library uses).
mod arm_plant_model_exchange {
    afsmc::export_fmu!(
        afsmc::fmus::ArmPlant,
        model_exchange,
        check_against = fmi_sys::fmi2
    );
}

use afsmc::fmi::ctypes as ours;
use fmi_sys::fmi2 as std_h;
use std::mem::{align_of, offset_of, size_of};

#[test]
fn callback_struct_has_the_standard_layout() {
    assert_eq!(
        size_of::<ours::fmi2CallbackFunctions>(),
        size_of::<std_h::fmi2CallbackFunctions>()
    );
    assert_eq!(
        align_of::<ours::fmi2CallbackFunctions>(),
        align_of::<std_h::fmi2CallbackFunctions>()
    );
    macro_rules! same_offset {
        ($($f:ident),*) => {$(
            assert_eq!(
                offset_of!(ours::fmi2CallbackFunctions, $f),
                offset_of!(std_h::fmi2CallbackFunctions, $f),
                stringify!($f)
            );
        )*};
    }
    same_offset!(
        logger,
        allocateMemory,
        freeMemory,
        stepFinished,
        componentEnvironment
    );
    // The callback pointer types are the same types.
    let _: std_h::fmi2CallbackLogger = None::<unsafe extern "C" fn(_, _, _, _, _, ...)>;
    let l: ours::fmi2CallbackLogger = None;
    let _: std_h::fmi2CallbackLogger = l;
    let s: ours::fmi2StepFinished = None;
    let _: std_h::fmi2StepFinished = s;
}

#[test]
fn event_info_has_the_standard_layout() {
    assert_eq!(
        size_of::<ours::fmi2EventInfo>(),
        size_of::<std_h::fmi2EventInfo>()
    );
    assert_eq!(
        align_of::<ours::fmi2EventInfo>(),
        align_of::<std_h::fmi2EventInfo>()
    );
    macro_rules! same_offset {
        ($($f:ident),*) => {$(
            assert_eq!(
                offset_of!(ours::fmi2EventInfo, $f),
                offset_of!(std_h::fmi2EventInfo, $f),
                stringify!($f)
            );
        )*};
    }
    same_offset!(
        newDiscreteStatesNeeded,
        terminateSimulation,
        nominalsOfContinuousStatesChanged,
        valuesOfContinuousStatesChanged,
        nextEventTimeDefined,
        nextEventTime
    );
}

#[test]
fn constants_match_the_standard_header() {
    assert_eq!(ours::fmi2OK, std_h::fmi2Status_fmi2OK);
    assert_eq!(ours::fmi2Warning, std_h::fmi2Status_fmi2Warning);
    assert_eq!(ours::fmi2Discard, std_h::fmi2Status_fmi2Discard);
    assert_eq!(ours::fmi2Error, std_h::fmi2Status_fmi2Error);
    assert_eq!(ours::fmi2Fatal, std_h::fmi2Status_fmi2Fatal);
    assert_eq!(ours::fmi2Pending, std_h::fmi2Status_fmi2Pending);
    assert_eq!(ours::fmi2CoSimulation, std_h::fmi2Type_fmi2CoSimulation);
    assert_eq!(ours::fmi2ModelExchange, std_h::fmi2Type_fmi2ModelExchange);
    assert_eq!(
        ours::fmi2LastSuccessfulTime,
        std_h::fmi2StatusKind_fmi2LastSuccessfulTime
    );
    assert_eq!(ours::fmi2Terminated, std_h::fmi2StatusKind_fmi2Terminated);
    assert_eq!(
        ours::fmi2DoStepStatus,
        std_h::fmi2StatusKind_fmi2DoStepStatus
    );
    assert_eq!(
        ours::fmi2PendingStatus,
        std_h::fmi2StatusKind_fmi2PendingStatus
    );
    assert_eq!(
        ours::TYPES_PLATFORM.to_bytes_with_nul(),
        std_h::fmi2TypesPlatform
    );
    assert_eq!(ours::VERSION.to_bytes_with_nul(), std_h::fmi2Version);
    assert_eq!(ours::fmi2True as u32, std_h::fmi2True);
}
