//! [`export_fmu3!`](crate::export_fmu3): the one macro that writes every
//! `extern "C"` function of `fmi3FunctionTypes.h` (3.0.2) for a model type:
//! the common and Co-Simulation functions, and the Model Exchange and
//! Scheduled Execution ones, which answer fmi3Error with a message (their
//! interfaces are absent; 2_5 asks a binary to export what it declares,
//! and every importer that resolves all names finds them). Each function
//! is a one-line call into [`super::ffi`].
//!
//! `export_fmu3!(Model)` exports them unprefixed (`#[no_mangle]`).
//! `export_fmu3!(Model, check_against = fmi_sys::fmi3)` writes the same
//! functions, not exported, in terms of the given module's C types, and
//! checks each against the standard's function typedef
//! (`const _: fmi3DoStepTYPE = Some(fmi3DoStep);`); `tests/abi_signatures3.rs`
//! does this with the bindgen output of the standard headers.

#[macro_export]
macro_rules! export_fmu3 {
    ($model:ty) => {
        $crate::export_fmu3!(@fns $model, $crate::ctypes, [no_mangle], cs);
    };
    ($model:ty, model_exchange) => {
        $crate::export_fmu3!(@fns $model, $crate::ctypes, [no_mangle], me);
    };
    ($model:ty, check_against = $t:path) => {
        $crate::export_fmu3!(@fns $model, $t, [allow(dead_code)], cs);
        $crate::export_fmu3!(@check $t);
    };
    ($model:ty, model_exchange, check_against = $t:path) => {
        $crate::export_fmu3!(@fns $model, $t, [allow(dead_code)], me);
        $crate::export_fmu3!(@check $t);
    };
    // fmi3InstantiateModelExchange: absent (cs) or an instance (me).
    (@instantiate_me cs $model:ty, $name:ident, $token:ident, $res:ident, $logging:ident, $env:ident, $log:ident) => {
        __ffi::instantiate_absent("fmi3InstantiateModelExchange", $env, $log)
    };
    (@instantiate_me me $model:ty, $name:ident, $token:ident, $res:ident, $logging:ident, $env:ident, $log:ident) => {
        // SAFETY: forwarded; strings are checked in ffi.
        unsafe { __ffi::instantiate_me::<$model>($name, $token, $res, $logging, $env, $log) }
    };
    (@dd cs $model:ty, $i:ident, $($arg:ident),*) => {
        // SAFETY: forwarded; the arrays are not read.
        unsafe { __ffi::unsupported::<$model>($i, __Func::GetDirectionalDerivative, "providesDirectionalDerivatives=false") }
    };
    (@dd me $model:ty, $i:ident, $($arg:ident),*) => {
        // SAFETY: forwarded unchanged; checked in ffi.
        unsafe { __ffi::get_directional_derivative::<$model>($i, $($arg),*) }
    };
    // The Model Exchange functions: absent (cs) or the model's (me).
    (@me_fns cs $model:ty, [$($attr:meta)*]) => {
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3EnterContinuousTimeMode, __NO_ME, ());
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3CompletedIntegratorStep, __NO_ME, (__t::fmi3Boolean, *mut __t::fmi3Boolean, *mut __t::fmi3Boolean));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3SetTime, __NO_ME, (__t::fmi3Float64));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3SetContinuousStates, __NO_ME, (*const __t::fmi3Float64, usize));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetContinuousStateDerivatives, __NO_ME, (*mut __t::fmi3Float64, usize));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetEventIndicators, __NO_ME, (*mut __t::fmi3Float64, usize));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetContinuousStates, __NO_ME, (*mut __t::fmi3Float64, usize));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetNominalsOfContinuousStates, __NO_ME, (*mut __t::fmi3Float64, usize));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetNumberOfEventIndicators, __NO_ME, (*mut usize));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetNumberOfContinuousStates, __NO_ME, (*mut usize));
        /// fmi3UpdateDiscreteStates: no event mode.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
            instance: __t::fmi3Instance,
            _discreteStatesNeedUpdate: *mut __t::fmi3Boolean,
            _terminateSimulation: *mut __t::fmi3Boolean,
            _nominalsOfContinuousStatesChanged: *mut __t::fmi3Boolean,
            _valuesOfContinuousStatesChanged: *mut __t::fmi3Boolean,
            _nextEventTimeDefined: *mut __t::fmi3Boolean,
            _nextEventTime: *mut __t::fmi3Float64,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded; the outputs are not written.
            unsafe { __ffi::unsupported::<$model>(instance, __Func::UpdateDiscreteStates, __NO_EVENT_MODE) }
        }
    };
    (@me_fns me $model:ty, [$($attr:meta)*]) => {
        /// fmi3UpdateDiscreteStates (Model Exchange's event iteration).
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3UpdateDiscreteStates(
            instance: __t::fmi3Instance,
            discreteStatesNeedUpdate: *mut __t::fmi3Boolean,
            terminateSimulation: *mut __t::fmi3Boolean,
            nominalsOfContinuousStatesChanged: *mut __t::fmi3Boolean,
            valuesOfContinuousStatesChanged: *mut __t::fmi3Boolean,
            nextEventTimeDefined: *mut __t::fmi3Boolean,
            nextEventTime: *mut __t::fmi3Float64,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe {
                __ffi::update_discrete_states::<$model>(
                    instance,
                    discreteStatesNeedUpdate,
                    terminateSimulation,
                    nominalsOfContinuousStatesChanged,
                    valuesOfContinuousStatesChanged,
                    nextEventTimeDefined,
                    nextEventTime,
                )
            }
        }
        /// fmi3EnterContinuousTimeMode.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 3_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3EnterContinuousTimeMode(instance: __t::fmi3Instance) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(instance, __Func::EnterContinuousTimeMode) }
        }
        /// fmi3CompletedIntegratorStep.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 3_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3CompletedIntegratorStep(
            instance: __t::fmi3Instance,
            noSetFMUStatePriorToCurrentPoint: __t::fmi3Boolean,
            enterEventMode: *mut __t::fmi3Boolean,
            terminateSimulation: *mut __t::fmi3Boolean,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe {
                __ffi::completed_integrator_step::<$model>(
                    instance,
                    noSetFMUStatePriorToCurrentPoint,
                    enterEventMode,
                    terminateSimulation,
                )
            }
        }
        /// fmi3SetTime.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 3_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3SetTime(instance: __t::fmi3Instance, time: __t::fmi3Float64) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set_time::<$model>(instance, time) }
        }
        /// fmi3SetContinuousStates.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 3_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3SetContinuousStates(
            instance: __t::fmi3Instance,
            continuousStates: *const __t::fmi3Float64,
            nContinuousStates: usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set_continuous_states::<$model>(instance, continuousStates, nContinuousStates) }
        }
        $crate::export_fmu3!(@me_read $model, [$($attr)*], fmi3GetContinuousStateDerivatives, GetContinuousStateDerivatives);
        $crate::export_fmu3!(@me_read $model, [$($attr)*], fmi3GetEventIndicators, GetEventIndicators);
        $crate::export_fmu3!(@me_read $model, [$($attr)*], fmi3GetContinuousStates, GetContinuousStates);
        $crate::export_fmu3!(@me_read $model, [$($attr)*], fmi3GetNominalsOfContinuousStates, GetNominalsOfContinuousStates);
        $crate::export_fmu3!(@me_count $model, [$($attr)*], fmi3GetNumberOfEventIndicators, GetNumberOfEventIndicators);
        $crate::export_fmu3!(@me_count $model, [$($attr)*], fmi3GetNumberOfContinuousStates, GetNumberOfContinuousStates);
    };
    (@me_read $model:ty, [$($attr:meta)*], $name:ident, $func:ident) => {
        #[doc = concat!("`", stringify!($name), "`.")]
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 3_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn $name(
            instance: __t::fmi3Instance,
            values: *mut __t::fmi3Float64,
            n: usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::me_read::<$model>(instance, __Func::$func, values, n) }
        }
    };
    (@me_count $model:ty, [$($attr:meta)*], $name:ident, $func:ident) => {
        #[doc = concat!("`", stringify!($name), "`.")]
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn $name(instance: __t::fmi3Instance, n: *mut usize) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::me_count::<$model>(instance, __Func::$func, n) }
        }
    };

    (@check $t:path) => {
        const _: () = {
            use $t as t;
            const _: t::fmi3GetVersionTYPE = Some(fmi3GetVersion);
            const _: t::fmi3SetDebugLoggingTYPE = Some(fmi3SetDebugLogging);
            const _: t::fmi3InstantiateModelExchangeTYPE = Some(fmi3InstantiateModelExchange);
            const _: t::fmi3InstantiateCoSimulationTYPE = Some(fmi3InstantiateCoSimulation);
            const _: t::fmi3InstantiateScheduledExecutionTYPE = Some(fmi3InstantiateScheduledExecution);
            const _: t::fmi3FreeInstanceTYPE = Some(fmi3FreeInstance);
            const _: t::fmi3EnterInitializationModeTYPE = Some(fmi3EnterInitializationMode);
            const _: t::fmi3ExitInitializationModeTYPE = Some(fmi3ExitInitializationMode);
            const _: t::fmi3EnterEventModeTYPE = Some(fmi3EnterEventMode);
            const _: t::fmi3TerminateTYPE = Some(fmi3Terminate);
            const _: t::fmi3ResetTYPE = Some(fmi3Reset);
            const _: t::fmi3GetFloat32TYPE = Some(fmi3GetFloat32);
            const _: t::fmi3GetFloat64TYPE = Some(fmi3GetFloat64);
            const _: t::fmi3GetInt8TYPE = Some(fmi3GetInt8);
            const _: t::fmi3GetUInt8TYPE = Some(fmi3GetUInt8);
            const _: t::fmi3GetInt16TYPE = Some(fmi3GetInt16);
            const _: t::fmi3GetUInt16TYPE = Some(fmi3GetUInt16);
            const _: t::fmi3GetInt32TYPE = Some(fmi3GetInt32);
            const _: t::fmi3GetUInt32TYPE = Some(fmi3GetUInt32);
            const _: t::fmi3GetInt64TYPE = Some(fmi3GetInt64);
            const _: t::fmi3GetUInt64TYPE = Some(fmi3GetUInt64);
            const _: t::fmi3GetBooleanTYPE = Some(fmi3GetBoolean);
            const _: t::fmi3GetStringTYPE = Some(fmi3GetString);
            const _: t::fmi3GetBinaryTYPE = Some(fmi3GetBinary);
            const _: t::fmi3GetClockTYPE = Some(fmi3GetClock);
            const _: t::fmi3SetFloat32TYPE = Some(fmi3SetFloat32);
            const _: t::fmi3SetFloat64TYPE = Some(fmi3SetFloat64);
            const _: t::fmi3SetInt8TYPE = Some(fmi3SetInt8);
            const _: t::fmi3SetUInt8TYPE = Some(fmi3SetUInt8);
            const _: t::fmi3SetInt16TYPE = Some(fmi3SetInt16);
            const _: t::fmi3SetUInt16TYPE = Some(fmi3SetUInt16);
            const _: t::fmi3SetInt32TYPE = Some(fmi3SetInt32);
            const _: t::fmi3SetUInt32TYPE = Some(fmi3SetUInt32);
            const _: t::fmi3SetInt64TYPE = Some(fmi3SetInt64);
            const _: t::fmi3SetUInt64TYPE = Some(fmi3SetUInt64);
            const _: t::fmi3SetBooleanTYPE = Some(fmi3SetBoolean);
            const _: t::fmi3SetStringTYPE = Some(fmi3SetString);
            const _: t::fmi3SetBinaryTYPE = Some(fmi3SetBinary);
            const _: t::fmi3SetClockTYPE = Some(fmi3SetClock);
            const _: t::fmi3GetNumberOfVariableDependenciesTYPE = Some(fmi3GetNumberOfVariableDependencies);
            const _: t::fmi3GetVariableDependenciesTYPE = Some(fmi3GetVariableDependencies);
            const _: t::fmi3GetFMUStateTYPE = Some(fmi3GetFMUState);
            const _: t::fmi3SetFMUStateTYPE = Some(fmi3SetFMUState);
            const _: t::fmi3FreeFMUStateTYPE = Some(fmi3FreeFMUState);
            const _: t::fmi3SerializedFMUStateSizeTYPE = Some(fmi3SerializedFMUStateSize);
            const _: t::fmi3SerializeFMUStateTYPE = Some(fmi3SerializeFMUState);
            const _: t::fmi3DeserializeFMUStateTYPE = Some(fmi3DeserializeFMUState);
            const _: t::fmi3GetDirectionalDerivativeTYPE = Some(fmi3GetDirectionalDerivative);
            const _: t::fmi3GetAdjointDerivativeTYPE = Some(fmi3GetAdjointDerivative);
            const _: t::fmi3EnterConfigurationModeTYPE = Some(fmi3EnterConfigurationMode);
            const _: t::fmi3ExitConfigurationModeTYPE = Some(fmi3ExitConfigurationMode);
            const _: t::fmi3GetIntervalDecimalTYPE = Some(fmi3GetIntervalDecimal);
            const _: t::fmi3GetIntervalFractionTYPE = Some(fmi3GetIntervalFraction);
            const _: t::fmi3GetShiftDecimalTYPE = Some(fmi3GetShiftDecimal);
            const _: t::fmi3GetShiftFractionTYPE = Some(fmi3GetShiftFraction);
            const _: t::fmi3SetIntervalDecimalTYPE = Some(fmi3SetIntervalDecimal);
            const _: t::fmi3SetIntervalFractionTYPE = Some(fmi3SetIntervalFraction);
            const _: t::fmi3SetShiftDecimalTYPE = Some(fmi3SetShiftDecimal);
            const _: t::fmi3SetShiftFractionTYPE = Some(fmi3SetShiftFraction);
            const _: t::fmi3EvaluateDiscreteStatesTYPE = Some(fmi3EvaluateDiscreteStates);
            const _: t::fmi3UpdateDiscreteStatesTYPE = Some(fmi3UpdateDiscreteStates);
            const _: t::fmi3EnterContinuousTimeModeTYPE = Some(fmi3EnterContinuousTimeMode);
            const _: t::fmi3CompletedIntegratorStepTYPE = Some(fmi3CompletedIntegratorStep);
            const _: t::fmi3SetTimeTYPE = Some(fmi3SetTime);
            const _: t::fmi3SetContinuousStatesTYPE = Some(fmi3SetContinuousStates);
            const _: t::fmi3GetContinuousStateDerivativesTYPE = Some(fmi3GetContinuousStateDerivatives);
            const _: t::fmi3GetEventIndicatorsTYPE = Some(fmi3GetEventIndicators);
            const _: t::fmi3GetContinuousStatesTYPE = Some(fmi3GetContinuousStates);
            const _: t::fmi3GetNominalsOfContinuousStatesTYPE = Some(fmi3GetNominalsOfContinuousStates);
            const _: t::fmi3GetNumberOfEventIndicatorsTYPE = Some(fmi3GetNumberOfEventIndicators);
            const _: t::fmi3GetNumberOfContinuousStatesTYPE = Some(fmi3GetNumberOfContinuousStates);
            const _: t::fmi3EnterStepModeTYPE = Some(fmi3EnterStepMode);
            const _: t::fmi3GetOutputDerivativesTYPE = Some(fmi3GetOutputDerivatives);
            const _: t::fmi3DoStepTYPE = Some(fmi3DoStep);
            const _: t::fmi3ActivateModelPartitionTYPE = Some(fmi3ActivateModelPartition);
        };
    };
    // A get or set of a variable type these FMUs have none of.
    (@none $model:ty, [$($attr:meta)*], $name:ident, $kind:ident, $ty:ident, $values:ty $(, $sizes:ty)?) => {
        #[doc = concat!("`", stringify!($name), "`: this FMU has no ", stringify!($ty), " variables.")]
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn $name(
            instance: __t::fmi3Instance,
            valueReferences: *const __t::fmi3ValueReference,
            nValueReferences: usize,
            $(_valueSizes: $sizes,)?
            values: $values,
            nValues: usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded; `values` is only compared with NULL.
            unsafe {
                __ffi::no_variables::<$model>(
                    instance,
                    __Func::$kind(__Ty::$ty),
                    __Ty::$ty,
                    valueReferences,
                    nValueReferences,
                    values.is_null(),
                    nValues,
                )
            }
        }
    };
    // A function of an absent interface or capability: refused with `$why`
    // before any state check, its other arguments untouched.
    (@absent $model:ty, [$($attr:meta)*], $name:ident, $why:ident, ($($arg:ty),*)) => {
        #[doc = concat!("`", stringify!($name), "`: not provided.")]
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3) for `instance`.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn $name(instance: __t::fmi3Instance, $(_: $arg),*) -> __t::fmi3Status {
            // SAFETY: forwarded; the other arguments are not read.
            unsafe { __ffi::absent::<$model>(instance, stringify!($name), $why) }
        }
    };
    (@fns $model:ty, $t:path, [$($attr:meta)*], $me:ident) => {
        #[allow(unused_imports)]
        use $t as __t;
        use $crate::ffi as __ffi;
        use $crate::instance::Instance as __Instance;
        use $crate::state::{Func as __Func, Ty as __Ty};
        const __NO_CLOCKS: &str = "this FMU declares no clocks";
        const __NO_PER_ELEMENT: &str = "providesPerElementDependencies=false";
        const __NO_EVENT_MODE: &str = "this FMU has no event mode (hasEventMode=false)";
        const __NO_ME: &str = "this FMU implements Co-Simulation only (no <ModelExchange>)";
        const __NO_SE: &str = "this FMU implements Co-Simulation only (no <ScheduledExecution>)";

        /// fmi3GetVersion: "3.0".
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub extern "C" fn fmi3GetVersion() -> *const ::std::ffi::c_char {
            __ffi::get_version()
        }
        /// fmi3SetDebugLogging.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3SetDebugLogging(
            instance: __t::fmi3Instance,
            loggingOn: __t::fmi3Boolean,
            nCategories: usize,
            categories: *const __t::fmi3String,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set_debug_logging::<$model>(instance, loggingOn, nCategories, categories) }
        }
        /// fmi3InstantiateModelExchange: an instance for a model exported
        /// with `model_exchange`; otherwise NULL with a message.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case, unused_variables, unused_unsafe)]
        pub unsafe extern "C" fn fmi3InstantiateModelExchange(
            instanceName: __t::fmi3String,
            instantiationToken: __t::fmi3String,
            resourcePath: __t::fmi3String,
            _visible: __t::fmi3Boolean,
            loggingOn: __t::fmi3Boolean,
            instanceEnvironment: __t::fmi3InstanceEnvironment,
            logMessage: __t::fmi3LogMessageCallback,
        ) -> __t::fmi3Instance {
            $crate::export_fmu3!(@instantiate_me $me $model, instanceName, instantiationToken, resourcePath, loggingOn, instanceEnvironment, logMessage)
        }
        /// fmi3InstantiateCoSimulation.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3InstantiateCoSimulation(
            instanceName: __t::fmi3String,
            instantiationToken: __t::fmi3String,
            resourcePath: __t::fmi3String,
            _visible: __t::fmi3Boolean,
            loggingOn: __t::fmi3Boolean,
            eventModeUsed: __t::fmi3Boolean,
            _earlyReturnAllowed: __t::fmi3Boolean,
            _requiredIntermediateVariables: *const __t::fmi3ValueReference,
            nRequiredIntermediateVariables: usize,
            instanceEnvironment: __t::fmi3InstanceEnvironment,
            logMessage: __t::fmi3LogMessageCallback,
            _intermediateUpdate: __t::fmi3IntermediateUpdateCallback,
        ) -> __t::fmi3Instance {
            // SAFETY: forwarded; strings are checked in ffi (the early-return flag is
            // ignored: this FMU never returns early).
            unsafe { __ffi::instantiate_cs::<$model>(
                    instanceName,
                    instantiationToken,
                    resourcePath,
                    loggingOn,
                    eventModeUsed,
                    nRequiredIntermediateVariables,
                    instanceEnvironment,
                    logMessage,
                ) }
        }
        /// fmi3InstantiateScheduledExecution: absent interface, NULL with a message.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub extern "C" fn fmi3InstantiateScheduledExecution(
            _instanceName: __t::fmi3String,
            _instantiationToken: __t::fmi3String,
            _resourcePath: __t::fmi3String,
            _visible: __t::fmi3Boolean,
            _loggingOn: __t::fmi3Boolean,
            instanceEnvironment: __t::fmi3InstanceEnvironment,
            logMessage: __t::fmi3LogMessageCallback,
            _clockUpdate: __t::fmi3ClockUpdateCallback,
            _lockPreemption: __t::fmi3LockPreemptionCallback,
            _unlockPreemption: __t::fmi3UnlockPreemptionCallback,
        ) -> __t::fmi3Instance {
            __ffi::instantiate_absent("fmi3InstantiateScheduledExecution", instanceEnvironment, logMessage)
        }
        /// fmi3FreeInstance.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3FreeInstance(
            instance: __t::fmi3Instance,
        ) -> () {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::free_instance::<$model>(instance) }
        }
        /// fmi3EnterInitializationMode.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3EnterInitializationMode(
            instance: __t::fmi3Instance,
            toleranceDefined: __t::fmi3Boolean,
            tolerance: __t::fmi3Float64,
            startTime: __t::fmi3Float64,
            stopTimeDefined: __t::fmi3Boolean,
            stopTime: __t::fmi3Float64,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::enter_initialization_mode::<$model>(instance, toleranceDefined, tolerance, startTime, stopTimeDefined, stopTime) }
        }
        /// fmi3ExitInitializationMode.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3ExitInitializationMode(
            instance: __t::fmi3Instance,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(instance, __Func::ExitInitializationMode) }
        }
        /// fmi3EnterEventMode.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3EnterEventMode(
            instance: __t::fmi3Instance,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(instance, __Func::EnterEventMode) }
        }
        /// fmi3Terminate.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3Terminate(
            instance: __t::fmi3Instance,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(instance, __Func::Terminate) }
        }
        /// fmi3Reset.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3Reset(
            instance: __t::fmi3Instance,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(instance, __Func::Reset) }
        }
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetFloat32, Get, Float32, *mut __t::fmi3Float32);
        /// fmi3GetFloat64.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3GetFloat64(
            instance: __t::fmi3Instance,
            valueReferences: *const __t::fmi3ValueReference,
            nValueReferences: usize,
            values: *mut __t::fmi3Float64,
            nValues: usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get::<$model, _>(instance, __Ty::Float64, valueReferences, nValueReferences, values, nValues, __Instance::<$model>::get_float64) }
        }
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetInt8, Get, Int8, *mut __t::fmi3Int8);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetUInt8, Get, UInt8, *mut __t::fmi3UInt8);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetInt16, Get, Int16, *mut __t::fmi3Int16);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetUInt16, Get, UInt16, *mut __t::fmi3UInt16);
        /// fmi3GetInt32.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3GetInt32(
            instance: __t::fmi3Instance,
            valueReferences: *const __t::fmi3ValueReference,
            nValueReferences: usize,
            values: *mut __t::fmi3Int32,
            nValues: usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get::<$model, _>(instance, __Ty::Int32, valueReferences, nValueReferences, values, nValues, __Instance::<$model>::get_int32) }
        }
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetUInt32, Get, UInt32, *mut __t::fmi3UInt32);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetInt64, Get, Int64, *mut __t::fmi3Int64);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetUInt64, Get, UInt64, *mut __t::fmi3UInt64);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetBoolean, Get, Boolean, *mut __t::fmi3Boolean);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetString, Get, String, *mut __t::fmi3String);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3GetBinary, Get, Binary, *mut __t::fmi3Binary, *mut usize);
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetClock, __NO_CLOCKS, (*const __t::fmi3ValueReference, usize, *mut __t::fmi3Clock));
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetFloat32, Set, Float32, *const __t::fmi3Float32);
        /// fmi3SetFloat64.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3SetFloat64(
            instance: __t::fmi3Instance,
            valueReferences: *const __t::fmi3ValueReference,
            nValueReferences: usize,
            values: *const __t::fmi3Float64,
            nValues: usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set::<$model, _>(instance, __Ty::Float64, valueReferences, nValueReferences, values, nValues, __Instance::<$model>::set_float64) }
        }
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetInt8, Set, Int8, *const __t::fmi3Int8);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetUInt8, Set, UInt8, *const __t::fmi3UInt8);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetInt16, Set, Int16, *const __t::fmi3Int16);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetUInt16, Set, UInt16, *const __t::fmi3UInt16);
        /// fmi3SetInt32.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3SetInt32(
            instance: __t::fmi3Instance,
            valueReferences: *const __t::fmi3ValueReference,
            nValueReferences: usize,
            values: *const __t::fmi3Int32,
            nValues: usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set::<$model, _>(instance, __Ty::Int32, valueReferences, nValueReferences, values, nValues, __Instance::<$model>::set_int32) }
        }
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetUInt32, Set, UInt32, *const __t::fmi3UInt32);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetInt64, Set, Int64, *const __t::fmi3Int64);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetUInt64, Set, UInt64, *const __t::fmi3UInt64);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetBoolean, Set, Boolean, *const __t::fmi3Boolean);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetString, Set, String, *const __t::fmi3String);
        $crate::export_fmu3!(@none $model, [$($attr)*], fmi3SetBinary, Set, Binary, *const __t::fmi3Binary, *const usize);
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3SetClock, __NO_CLOCKS, (*const __t::fmi3ValueReference, usize, *const __t::fmi3Clock));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetNumberOfVariableDependencies, __NO_PER_ELEMENT, (__t::fmi3ValueReference, *mut usize));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetVariableDependencies, __NO_PER_ELEMENT, (__t::fmi3ValueReference, *mut usize, *mut __t::fmi3ValueReference, *mut usize, *mut __t::fmi3DependencyKind, usize));
        /// fmi3GetFMUState.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3GetFMUState(
            instance: __t::fmi3Instance,
            FMUState: *mut __t::fmi3FMUState,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::get_fmu_state::<$model>(instance, FMUState) }
        }
        /// fmi3SetFMUState.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3SetFMUState(
            instance: __t::fmi3Instance,
            FMUState: __t::fmi3FMUState,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::set_fmu_state::<$model>(instance, FMUState) }
        }
        /// fmi3FreeFMUState.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3FreeFMUState(
            instance: __t::fmi3Instance,
            FMUState: *mut __t::fmi3FMUState,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::free_fmu_state::<$model>(instance, FMUState) }
        }
        /// fmi3SerializedFMUStateSize.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3SerializedFMUStateSize(
            instance: __t::fmi3Instance,
            FMUState: __t::fmi3FMUState,
            size: *mut usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::serialized_size::<$model>(instance, FMUState, size) }
        }
        /// fmi3SerializeFMUState.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3SerializeFMUState(
            instance: __t::fmi3Instance,
            FMUState: __t::fmi3FMUState,
            serializedState: *mut __t::fmi3Byte,
            size: usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::serialize::<$model>(instance, FMUState, serializedState, size) }
        }
        /// fmi3DeserializeFMUState.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3DeserializeFMUState(
            instance: __t::fmi3Instance,
            serializedState: *const __t::fmi3Byte,
            size: usize,
            FMUState: *mut __t::fmi3FMUState,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::deserialize::<$model>(instance, serializedState, size, FMUState) }
        }
        /// fmi3GetDirectionalDerivative: for Model Exchange instances of a
        /// model exported with `model_exchange`; refused otherwise.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case, unused_variables)]
        pub unsafe extern "C" fn fmi3GetDirectionalDerivative(
            instance: __t::fmi3Instance,
            unknowns: *const __t::fmi3ValueReference,
            nUnknowns: usize,
            knowns: *const __t::fmi3ValueReference,
            nKnowns: usize,
            seed: *const __t::fmi3Float64,
            nSeed: usize,
            sensitivity: *mut __t::fmi3Float64,
            nSensitivity: usize,
        ) -> __t::fmi3Status {
            $crate::export_fmu3!(@dd $me $model, instance, unknowns, nUnknowns, knowns, nKnowns, seed, nSeed, sensitivity, nSensitivity)
        }
        /// fmi3GetAdjointDerivative: not provided.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3GetAdjointDerivative(
            instance: __t::fmi3Instance,
            _unknowns: *const __t::fmi3ValueReference,
            _nUnknowns: usize,
            _knowns: *const __t::fmi3ValueReference,
            _nKnowns: usize,
            _seed: *const __t::fmi3Float64,
            _nSeed: usize,
            _sensitivity: *mut __t::fmi3Float64,
            _nSensitivity: usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded; the arrays are not read.
            unsafe { __ffi::unsupported::<$model>(instance, __Func::GetAdjointDerivative, "providesAdjointDerivatives=false") }
        }
        /// fmi3EnterConfigurationMode: no structural parameters.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3EnterConfigurationMode(
            instance: __t::fmi3Instance,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(instance, __Func::EnterConfigurationMode) }
        }
        /// fmi3ExitConfigurationMode: no structural parameters.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3ExitConfigurationMode(
            instance: __t::fmi3Instance,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(instance, __Func::ExitConfigurationMode) }
        }
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetIntervalDecimal, __NO_CLOCKS, (*const __t::fmi3ValueReference, usize, *mut __t::fmi3Float64, *mut __t::fmi3IntervalQualifier));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetIntervalFraction, __NO_CLOCKS, (*const __t::fmi3ValueReference, usize, *mut __t::fmi3UInt64, *mut __t::fmi3UInt64, *mut __t::fmi3IntervalQualifier));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetShiftDecimal, __NO_CLOCKS, (*const __t::fmi3ValueReference, usize, *mut __t::fmi3Float64));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3GetShiftFraction, __NO_CLOCKS, (*const __t::fmi3ValueReference, usize, *mut __t::fmi3UInt64, *mut __t::fmi3UInt64));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3SetIntervalDecimal, __NO_CLOCKS, (*const __t::fmi3ValueReference, usize, *const __t::fmi3Float64));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3SetIntervalFraction, __NO_CLOCKS, (*const __t::fmi3ValueReference, usize, *const __t::fmi3UInt64, *const __t::fmi3UInt64));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3SetShiftDecimal, __NO_CLOCKS, (*const __t::fmi3ValueReference, usize, *const __t::fmi3Float64));
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3SetShiftFraction, __NO_CLOCKS, (*const __t::fmi3ValueReference, usize, *const __t::fmi3UInt64, *const __t::fmi3UInt64));
        /// fmi3EvaluateDiscreteStates: no event mode.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3EvaluateDiscreteStates(
            instance: __t::fmi3Instance,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(instance, __Func::EvaluateDiscreteStates) }
        }
        $crate::export_fmu3!(@me_fns $me $model, [$($attr)*]);
        /// fmi3EnterStepMode: only from Event Mode, never reached.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3EnterStepMode(
            instance: __t::fmi3Instance,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::simple::<$model>(instance, __Func::EnterStepMode) }
        }
        /// fmi3GetOutputDerivatives: not provided.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3GetOutputDerivatives(
            instance: __t::fmi3Instance,
            valueReferences: *const __t::fmi3ValueReference,
            nValueReferences: usize,
            _orders: *const __t::fmi3Int32,
            _values: *mut __t::fmi3Float64,
            _nValues: usize,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded; the arrays are not touched.
            unsafe { __ffi::unsupported::<$model>(instance, __Func::GetOutputDerivatives, "maxOutputDerivativeOrder=0") }
        }
        /// fmi3DoStep.
        /// # Safety
        /// The FMI 3.0 contract (3.0.2, 2_3 and 4_2) for every argument.
        $(#[$attr])*
        #[allow(non_snake_case)]
        pub unsafe extern "C" fn fmi3DoStep(
            instance: __t::fmi3Instance,
            currentCommunicationPoint: __t::fmi3Float64,
            communicationStepSize: __t::fmi3Float64,
            noSetFMUStatePriorToCurrentPoint: __t::fmi3Boolean,
            eventHandlingNeeded: *mut __t::fmi3Boolean,
            terminateSimulation: *mut __t::fmi3Boolean,
            earlyReturn: *mut __t::fmi3Boolean,
            lastSuccessfulTime: *mut __t::fmi3Float64,
        ) -> __t::fmi3Status {
            // SAFETY: forwarded unchanged; checked in ffi.
            unsafe { __ffi::do_step::<$model>(
                    instance,
                    currentCommunicationPoint,
                    communicationStepSize,
                    noSetFMUStatePriorToCurrentPoint,
                    eventHandlingNeeded,
                    terminateSimulation,
                    earlyReturn,
                    lastSuccessfulTime,
                ) }
        }
        $crate::export_fmu3!(@absent $model, [$($attr)*], fmi3ActivateModelPartition, __NO_SE, (__t::fmi3ValueReference, __t::fmi3Float64));
    };
}
