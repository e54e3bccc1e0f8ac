//! [`export_fmu!`](crate::export_fmu): the one macro that writes every
//! `extern "C"` function of the FMI 2.0 common and co-simulation API for a
//! model type. Each function is a one-line call into [`super::ffi`].
//!
//! `export_fmu!(Model)` exports them unprefixed (`#[no_mangle]`), as a
//! shared-library FMU must (2_1, "Header Files and Naming of Functions").
//! `export_fmu!(Model, check_against = fmi_sys::fmi2)` writes the same
//! functions, not exported, in terms of the given module's C types, and
//! checks each against the standard's function typedef
//! (`const _: fmi2DoStepTYPE = Some(fmi2DoStep);`). `tests/abi_signatures.rs`
//! does this with the bindgen output of the standard headers.
//!
//! `export_fmu!(Model, model_exchange)` (for a [`ContinuousModel`] whose
//! info declares `<ModelExchange>`) also writes the Model Exchange
//! functions (fmi2EnterEventMode, fmi2SetTime, ...: 3_2), accepts
//! fmi2ModelExchange in fmi2Instantiate and answers
//! fmi2GetDirectionalDerivative for Model Exchange instances. Without it
//! they are not written: 2_1 asks a shared library to provide the
//! functions of the kinds it declares.
//!
//! [`ContinuousModel`]: crate::ContinuousModel

#[macro_export]
macro_rules! export_fmu {
    ($model:ty) => {
        $crate::export_fmu!(@fns $model, $crate::ctypes, [no_mangle], cs);
    };
    ($model:ty, model_exchange) => {
        $crate::export_fmu!(@fns $model, $crate::ctypes, [no_mangle], me);
        $crate::export_fmu!(@me_fns $model, $crate::ctypes, [no_mangle]);
    };
    ($model:ty, check_against = $t:path) => {
        $crate::export_fmu!(@fns $model, $t, [allow(dead_code)], cs);
        $crate::export_fmu!(@check $t);
    };
    ($model:ty, model_exchange, check_against = $t:path) => {
        $crate::export_fmu!(@fns $model, $t, [allow(dead_code)], me);
        $crate::export_fmu!(@me_fns $model, $t, [allow(dead_code)]);
        $crate::export_fmu!(@check $t);
        $crate::export_fmu!(@me_check $t);
    };
    (@hooks cs $model:ty) => { None };
    (@hooks me $model:ty) => { Some($crate::instance::MeHooks::<$model>::of()) };
    (@dd cs $model:ty, $c:ident, $($arg:ident),*) => {
        // SAFETY: forwarded; the arrays are not read.
        unsafe {
            __ffi::unsupported::<$model>($c, __Func::GetDirectionalDerivative, "providesDirectionalDerivative=false")
        }
    };
    (@dd me $model:ty, $c:ident, $($arg:ident),*) => {
        // SAFETY: forwarded unchanged; checked in ffi.
        unsafe { __ffi::get_directional_derivative::<$model>($c, $($arg),*) }
    };
    (@me_check $t:path) => {
        const _: () = {
            use $t as t;
            const _: t::fmi2EnterEventModeTYPE = Some(fmi2EnterEventMode);
            const _: t::fmi2NewDiscreteStatesTYPE = Some(fmi2NewDiscreteStates);
            const _: t::fmi2EnterContinuousTimeModeTYPE = Some(fmi2EnterContinuousTimeMode);
            const _: t::fmi2CompletedIntegratorStepTYPE = Some(fmi2CompletedIntegratorStep);
            const _: t::fmi2SetTimeTYPE = Some(fmi2SetTime);
            const _: t::fmi2SetContinuousStatesTYPE = Some(fmi2SetContinuousStates);
            const _: t::fmi2GetDerivativesTYPE = Some(fmi2GetDerivatives);
            const _: t::fmi2GetEventIndicatorsTYPE = Some(fmi2GetEventIndicators);
            const _: t::fmi2GetContinuousStatesTYPE = Some(fmi2GetContinuousStates);
            const _: t::fmi2GetNominalsOfContinuousStatesTYPE =
                Some(fmi2GetNominalsOfContinuousStates);
        };
    };
    (@me_fns $model:ty, $t:path, [$($attr:meta)*]) => {
        /// fmi2EnterEventMode.
        /// # Safety
        /// The FMI 2.0 contract (3_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterEventMode(c: __fmi2::fmi2Component) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::me_simple::<$model>(c, __Func::EnterEventMode) }
        }
        /// fmi2NewDiscreteStates.
        /// # Safety
        /// The FMI 2.0 contract (3_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2NewDiscreteStates(
            c: __fmi2::fmi2Component,
            fmi2eventInfo: *mut __fmi2::fmi2EventInfo,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded; the struct has the standard's layout
            // (proven in tests/abi_signatures.rs), so the cast is exact.
            unsafe { __ffi::new_discrete_states::<$model>(c, fmi2eventInfo.cast()) }
        }
        /// fmi2EnterContinuousTimeMode.
        /// # Safety
        /// The FMI 2.0 contract (3_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(
            c: __fmi2::fmi2Component,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::me_simple::<$model>(c, __Func::EnterContinuousTimeMode) }
        }
        /// fmi2CompletedIntegratorStep.
        /// # Safety
        /// The FMI 2.0 contract (3_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
            c: __fmi2::fmi2Component,
            noSetFMUStatePriorToCurrentPoint: __fmi2::fmi2Boolean,
            enterEventMode: *mut __fmi2::fmi2Boolean,
            terminateSimulation: *mut __fmi2::fmi2Boolean,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe {
                __ffi::completed_integrator_step::<$model>(
                    c,
                    noSetFMUStatePriorToCurrentPoint,
                    enterEventMode,
                    terminateSimulation,
                )
            }
        }
        /// fmi2SetTime.
        /// # Safety
        /// The FMI 2.0 contract (3_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetTime(
            c: __fmi2::fmi2Component,
            time: __fmi2::fmi2Real,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set_time::<$model>(c, time) }
        }
        /// fmi2SetContinuousStates.
        /// # Safety
        /// The FMI 2.0 contract (3_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetContinuousStates(
            c: __fmi2::fmi2Component,
            x: *const __fmi2::fmi2Real,
            nx: usize,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set_continuous_states::<$model>(c, x, nx) }
        }
        /// fmi2GetDerivatives.
        /// # Safety
        /// The FMI 2.0 contract (3_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetDerivatives(
            c: __fmi2::fmi2Component,
            derivatives: *mut __fmi2::fmi2Real,
            nx: usize,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::me_read::<$model>(c, __Func::GetDerivatives, derivatives, nx) }
        }
        /// fmi2GetEventIndicators.
        /// # Safety
        /// The FMI 2.0 contract (3_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetEventIndicators(
            c: __fmi2::fmi2Component,
            eventIndicators: *mut __fmi2::fmi2Real,
            ni: usize,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::me_read::<$model>(c, __Func::GetEventIndicators, eventIndicators, ni) }
        }
        /// fmi2GetContinuousStates.
        /// # Safety
        /// The FMI 2.0 contract (3_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetContinuousStates(
            c: __fmi2::fmi2Component,
            x: *mut __fmi2::fmi2Real,
            nx: usize,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::me_read::<$model>(c, __Func::GetContinuousStates, x, nx) }
        }
        /// fmi2GetNominalsOfContinuousStates.
        /// # Safety
        /// The FMI 2.0 contract (3_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
            c: __fmi2::fmi2Component,
            x_nominal: *mut __fmi2::fmi2Real,
            nx: usize,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe {
                __ffi::me_read::<$model>(c, __Func::GetNominalsOfContinuousStates, x_nominal, nx)
            }
        }
    };
    (@check $t:path) => {
        const _: () = {
            use $t as t;
            const _: t::fmi2GetTypesPlatformTYPE = Some(fmi2GetTypesPlatform);
            const _: t::fmi2GetVersionTYPE = Some(fmi2GetVersion);
            const _: t::fmi2SetDebugLoggingTYPE = Some(fmi2SetDebugLogging);
            const _: t::fmi2InstantiateTYPE = Some(fmi2Instantiate);
            const _: t::fmi2FreeInstanceTYPE = Some(fmi2FreeInstance);
            const _: t::fmi2SetupExperimentTYPE = Some(fmi2SetupExperiment);
            const _: t::fmi2EnterInitializationModeTYPE = Some(fmi2EnterInitializationMode);
            const _: t::fmi2ExitInitializationModeTYPE = Some(fmi2ExitInitializationMode);
            const _: t::fmi2TerminateTYPE = Some(fmi2Terminate);
            const _: t::fmi2ResetTYPE = Some(fmi2Reset);
            const _: t::fmi2GetRealTYPE = Some(fmi2GetReal);
            const _: t::fmi2GetIntegerTYPE = Some(fmi2GetInteger);
            const _: t::fmi2GetBooleanTYPE = Some(fmi2GetBoolean);
            const _: t::fmi2GetStringTYPE = Some(fmi2GetString);
            const _: t::fmi2SetRealTYPE = Some(fmi2SetReal);
            const _: t::fmi2SetIntegerTYPE = Some(fmi2SetInteger);
            const _: t::fmi2SetBooleanTYPE = Some(fmi2SetBoolean);
            const _: t::fmi2SetStringTYPE = Some(fmi2SetString);
            const _: t::fmi2GetFMUstateTYPE = Some(fmi2GetFMUstate);
            const _: t::fmi2SetFMUstateTYPE = Some(fmi2SetFMUstate);
            const _: t::fmi2FreeFMUstateTYPE = Some(fmi2FreeFMUstate);
            const _: t::fmi2SerializedFMUstateSizeTYPE = Some(fmi2SerializedFMUstateSize);
            const _: t::fmi2SerializeFMUstateTYPE = Some(fmi2SerializeFMUstate);
            const _: t::fmi2DeSerializeFMUstateTYPE = Some(fmi2DeSerializeFMUstate);
            const _: t::fmi2GetDirectionalDerivativeTYPE = Some(fmi2GetDirectionalDerivative);
            const _: t::fmi2SetRealInputDerivativesTYPE = Some(fmi2SetRealInputDerivatives);
            const _: t::fmi2GetRealOutputDerivativesTYPE = Some(fmi2GetRealOutputDerivatives);
            const _: t::fmi2DoStepTYPE = Some(fmi2DoStep);
            const _: t::fmi2CancelStepTYPE = Some(fmi2CancelStep);
            const _: t::fmi2GetStatusTYPE = Some(fmi2GetStatus);
            const _: t::fmi2GetRealStatusTYPE = Some(fmi2GetRealStatus);
            const _: t::fmi2GetIntegerStatusTYPE = Some(fmi2GetIntegerStatus);
            const _: t::fmi2GetBooleanStatusTYPE = Some(fmi2GetBooleanStatus);
            const _: t::fmi2GetStringStatusTYPE = Some(fmi2GetStringStatus);
        };
    };
    (@fns $model:ty, $t:path, [$($attr:meta)*], $me:ident) => {
        #[allow(unused_imports)]
        use $t as __fmi2;
        use $crate::ffi as __ffi;
        use $crate::state::Func as __Func;

        /// fmi2GetTypesPlatform.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub extern "C" fn fmi2GetTypesPlatform() -> *const ::std::ffi::c_char {
            __ffi::get_types_platform()
        }
        /// fmi2GetVersion.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub extern "C" fn fmi2GetVersion() -> *const ::std::ffi::c_char {
            __ffi::get_version()
        }
        /// fmi2SetDebugLogging.
        /// # Safety
        /// The FMI 2.0 contract (2_1) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: __fmi2::fmi2Component,
            loggingOn: __fmi2::fmi2Boolean,
            nCategories: usize,
            categories: *const __fmi2::fmi2String,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set_debug_logging::<$model>(c, loggingOn, nCategories, categories) }
        }
        /// fmi2Instantiate.
        /// # Safety
        /// The FMI 2.0 contract (2_1) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Instantiate(
            instanceName: __fmi2::fmi2String,
            fmuType: __fmi2::fmi2Type,
            fmuGUID: __fmi2::fmi2String,
            fmuResourceLocation: __fmi2::fmi2String,
            functions: *const __fmi2::fmi2CallbackFunctions,
            visible: __fmi2::fmi2Boolean,
            loggingOn: __fmi2::fmi2Boolean,
        ) -> __fmi2::fmi2Component {
            // SAFETY: forwarded; the struct has the standard's layout
            // (proven in tests/abi_signatures.rs), so the cast is exact.
            unsafe {
                __ffi::instantiate::<$model>(
                    instanceName,
                    fmuType,
                    fmuGUID,
                    fmuResourceLocation,
                    functions.cast(),
                    visible,
                    loggingOn,
                    $crate::export_fmu!(@hooks $me $model),
                )
            }
        }
        /// fmi2FreeInstance.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeInstance(c: __fmi2::fmi2Component) {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::free_instance::<$model>(c) }
        }
        /// fmi2SetupExperiment.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: __fmi2::fmi2Component,
            toleranceDefined: __fmi2::fmi2Boolean,
            tolerance: __fmi2::fmi2Real,
            startTime: __fmi2::fmi2Real,
            stopTimeDefined: __fmi2::fmi2Boolean,
            stopTime: __fmi2::fmi2Real,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe {
                __ffi::setup_experiment::<$model>(c, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime)
            }
        }
        /// fmi2EnterInitializationMode.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(c: __fmi2::fmi2Component) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(c, __Func::EnterInitializationMode) }
        }
        /// fmi2ExitInitializationMode.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(c: __fmi2::fmi2Component) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(c, __Func::ExitInitializationMode) }
        }
        /// fmi2Terminate.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Terminate(c: __fmi2::fmi2Component) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(c, __Func::Terminate) }
        }
        /// fmi2Reset.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2Reset(c: __fmi2::fmi2Component) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(c, __Func::Reset) }
        }
        /// fmi2GetReal.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetReal(
            c: __fmi2::fmi2Component,
            vr: *const __fmi2::fmi2ValueReference,
            nvr: usize,
            value: *mut __fmi2::fmi2Real,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get_real::<$model>(c, vr, nvr, value) }
        }
        /// fmi2GetInteger.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: __fmi2::fmi2Component,
            vr: *const __fmi2::fmi2ValueReference,
            nvr: usize,
            value: *mut __fmi2::fmi2Integer,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get_integer::<$model>(c, vr, nvr, value) }
        }
        /// fmi2GetBoolean.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: __fmi2::fmi2Component,
            vr: *const __fmi2::fmi2ValueReference,
            nvr: usize,
            value: *mut __fmi2::fmi2Boolean,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::no_variables::<$model, _>(c, __Func::GetBoolean, "Boolean", vr, nvr, value.cast_const()) }
        }
        /// fmi2GetString.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetString(
            c: __fmi2::fmi2Component,
            vr: *const __fmi2::fmi2ValueReference,
            nvr: usize,
            value: *mut __fmi2::fmi2String,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::no_variables::<$model, _>(c, __Func::GetString, "String", vr, nvr, value.cast_const()) }
        }
        /// fmi2SetReal.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetReal(
            c: __fmi2::fmi2Component,
            vr: *const __fmi2::fmi2ValueReference,
            nvr: usize,
            value: *const __fmi2::fmi2Real,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set_real::<$model>(c, vr, nvr, value) }
        }
        /// fmi2SetInteger.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: __fmi2::fmi2Component,
            vr: *const __fmi2::fmi2ValueReference,
            nvr: usize,
            value: *const __fmi2::fmi2Integer,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set_integer::<$model>(c, vr, nvr, value) }
        }
        /// fmi2SetBoolean.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: __fmi2::fmi2Component,
            vr: *const __fmi2::fmi2ValueReference,
            nvr: usize,
            value: *const __fmi2::fmi2Boolean,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::no_variables::<$model, _>(c, __Func::SetBoolean, "Boolean", vr, nvr, value) }
        }
        /// fmi2SetString.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetString(
            c: __fmi2::fmi2Component,
            vr: *const __fmi2::fmi2ValueReference,
            nvr: usize,
            value: *const __fmi2::fmi2String,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::no_variables::<$model, _>(c, __Func::SetString, "String", vr, nvr, value) }
        }
        /// fmi2GetFMUstate.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: __fmi2::fmi2Component,
            FMUstate: *mut __fmi2::fmi2FMUstate,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get_fmu_state::<$model>(c, FMUstate) }
        }
        /// fmi2SetFMUstate.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: __fmi2::fmi2Component,
            FMUstate: __fmi2::fmi2FMUstate,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set_fmu_state::<$model>(c, FMUstate) }
        }
        /// fmi2FreeFMUstate.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: __fmi2::fmi2Component,
            FMUstate: *mut __fmi2::fmi2FMUstate,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::free_fmu_state::<$model>(c, FMUstate) }
        }
        /// fmi2SerializedFMUstateSize.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: __fmi2::fmi2Component,
            FMUstate: __fmi2::fmi2FMUstate,
            size: *mut usize,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::serialized_size::<$model>(c, FMUstate, size) }
        }
        /// fmi2SerializeFMUstate.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: __fmi2::fmi2Component,
            FMUstate: __fmi2::fmi2FMUstate,
            serializedState: *mut __fmi2::fmi2Byte,
            size: usize,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::serialize::<$model>(c, FMUstate, serializedState, size) }
        }
        /// fmi2DeSerializeFMUstate.
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: __fmi2::fmi2Component,
            serializedState: *const __fmi2::fmi2Byte,
            size: usize,
            FMUstate: *mut __fmi2::fmi2FMUstate,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::deserialize::<$model>(c, serializedState, size, FMUstate) }
        }
        /// fmi2GetDirectionalDerivative: for Model Exchange instances of a
        /// model exported with `model_exchange`; refused otherwise
        /// (providesDirectionalDerivative = false for Co-Simulation).
        /// # Safety
        /// The FMI 2.0 contract (2_1).
        $(#[$attr])*
        #[allow(non_snake_case, unused_variables)]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: __fmi2::fmi2Component,
            vUnknown_ref: *const __fmi2::fmi2ValueReference,
            nUnknown: usize,
            vKnown_ref: *const __fmi2::fmi2ValueReference,
            nKnown: usize,
            dvKnown: *const __fmi2::fmi2Real,
            dvUnknown: *mut __fmi2::fmi2Real,
        ) -> __fmi2::fmi2Status {
            $crate::export_fmu!(@dd $me $model, c, vUnknown_ref, nUnknown, vKnown_ref, nKnown, dvKnown, dvUnknown)
        }
        /// fmi2SetRealInputDerivatives: not provided (canInterpolateInputs = false).
        /// # Safety
        /// The FMI 2.0 contract (4_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: __fmi2::fmi2Component,
            _vr: *const __fmi2::fmi2ValueReference,
            _nvr: usize,
            _order: *const __fmi2::fmi2Integer,
            _value: *const __fmi2::fmi2Real,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded; the arrays are not read.
            unsafe { __ffi::unsupported::<$model>(c, __Func::SetRealInputDerivatives, "canInterpolateInputs=false") }
        }
        /// fmi2GetRealOutputDerivatives: not provided (maxOutputDerivativeOrder = 0).
        /// # Safety
        /// The FMI 2.0 contract (4_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: __fmi2::fmi2Component,
            _vr: *const __fmi2::fmi2ValueReference,
            _nvr: usize,
            _order: *const __fmi2::fmi2Integer,
            _value: *mut __fmi2::fmi2Real,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded; the arrays are not touched.
            unsafe { __ffi::unsupported::<$model>(c, __Func::GetRealOutputDerivatives, "maxOutputDerivativeOrder=0") }
        }
        /// fmi2DoStep.
        /// # Safety
        /// The FMI 2.0 contract (4_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2DoStep(
            c: __fmi2::fmi2Component,
            currentCommunicationPoint: __fmi2::fmi2Real,
            communicationStepSize: __fmi2::fmi2Real,
            noSetFMUStatePriorToCurrentPoint: __fmi2::fmi2Boolean,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe {
                __ffi::do_step::<$model>(
                    c,
                    currentCommunicationPoint,
                    communicationStepSize,
                    noSetFMUStatePriorToCurrentPoint,
                )
            }
        }
        /// fmi2CancelStep: only allowed in stepInProgress, never reached.
        /// # Safety
        /// The FMI 2.0 contract (4_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2CancelStep(c: __fmi2::fmi2Component) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(c, __Func::CancelStep) }
        }
        /// fmi2GetStatus.
        /// # Safety
        /// The FMI 2.0 contract (4_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: __fmi2::fmi2Component,
            s: __fmi2::fmi2StatusKind,
            value: *mut __fmi2::fmi2Status,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get_status::<$model>(c, s, value) }
        }
        /// fmi2GetRealStatus.
        /// # Safety
        /// The FMI 2.0 contract (4_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: __fmi2::fmi2Component,
            s: __fmi2::fmi2StatusKind,
            value: *mut __fmi2::fmi2Real,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get_real_status::<$model>(c, s, value) }
        }
        /// fmi2GetIntegerStatus.
        /// # Safety
        /// The FMI 2.0 contract (4_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: __fmi2::fmi2Component,
            s: __fmi2::fmi2StatusKind,
            value: *mut __fmi2::fmi2Integer,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get_integer_status::<$model>(c, s, value) }
        }
        /// fmi2GetBooleanStatus.
        /// # Safety
        /// The FMI 2.0 contract (4_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: __fmi2::fmi2Component,
            s: __fmi2::fmi2StatusKind,
            value: *mut __fmi2::fmi2Boolean,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get_boolean_status::<$model>(c, s, value) }
        }
        /// fmi2GetStringStatus.
        /// # Safety
        /// The FMI 2.0 contract (4_2).
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: __fmi2::fmi2Component,
            s: __fmi2::fmi2StatusKind,
            value: *mut __fmi2::fmi2String,
        ) -> __fmi2::fmi2Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get_string_status::<$model>(c, s, value) }
        }
    };
}
