//! Tests of the layer through its C boundary (`ffi`), with a real variadic
//! C logger (c/capture_logger.c): state machine, argument checks, bad
//! values, panics, FMU state, reset, threads. The packaged libraries are
//! exercised by the conformance suite; these run in-process on the same
//! generic functions the exported ones call.

use super::ctypes as c;
use super::ffi;
use super::logging::capture::{afsmc_capture_logger, Capture};
use super::state::{Func, Interface, State};
use super::units;
use super::{FmuModel, ModelError, ModelInfo, Table, Values, Variable};
use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

/// A small model: y' = k u, with a panic on u = 13 to test fmi2Fatal.
pub(crate) struct Demo {
    y: f64,
}

impl FmuModel for Demo {
    const STATE_LEN: usize = 1;
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Demo",
            model_name: "Demo",
            description: "test model",
            author: "",
            version: "0",
            default_experiment: (0.0, 1.0, 0.1),
            documentation: "",
            model_exchange: None,
        }
    }
    fn table() -> Table {
        let mut t = Table::new();
        t.push_at(
            0,
            Variable::real("u", "input").unit(&units::VOLT).input(0.0),
        );
        t.push_at(
            1,
            Variable::real("y", "output")
                .unit(&units::VOLT)
                .output(["u", "k", "y0"]),
        );
        t.push_at(
            2,
            Variable::real("k", "gain, dimensionless")
                .min(0.0)
                .max(10.0)
                .parameter(1.0),
        );
        t.push_at(
            3,
            Variable::real("y0", "initial y")
                .unit(&units::VOLT)
                .parameter(0.0),
        );
        t.push_at(
            4,
            Variable::real("c", "a tunable gain, dimensionless")
                .tunable()
                .parameter(2.0),
        );
        t.push_at(
            0,
            Variable::integer("mode", "1 or 2")
                .min(1.0)
                .max(2.0)
                .parameter(1.0),
        );
        // A constant (legal as causality output, variability constant,
        // initial exact): any set refuses it.
        let mut k0 = Variable::real("k0", "a constant, dimensionless").parameter(7.0);
        k0.causality = super::variables::Causality::Output;
        k0.variability = super::variables::Variability::Constant;
        t.push_at(5, k0);
        t
    }
    fn initial_outputs(v: &mut Values, _t0: f64) -> Result<(), ModelError> {
        v.real[1] = v.real[3];
        Ok(())
    }
    fn start(v: &mut Values, _t0: f64) -> Result<Self, ModelError> {
        if v.real[2] == 0.0 && v.int[0] == 2 {
            return Err(ModelError::on("k", "must not be 0 in mode 2"));
        }
        v.real[1] = v.real[3];
        Ok(Demo { y: v.real[3] })
    }
    fn do_step(&mut self, v: &mut Values, _t: f64, h: f64) -> Result<(), ModelError> {
        if v.real[0] == 13.0 {
            panic!("unlucky input");
        }
        if v.real[0] == 1e300 {
            self.y = f64::INFINITY;
        } else {
            self.y += v.real[2] * v.real[0] * h;
        }
        v.real[1] = self.y;
        Ok(())
    }
    fn save(&self, out: &mut [f64]) {
        out[0] = self.y;
    }
    fn load(&mut self, s: &[f64]) -> Result<(), ModelError> {
        self.y = s[0];
        Ok(())
    }
}

/// No continuous-time form (no states): only to call the Model Exchange
/// functions on a Co-Simulation instance, which refuses them.
impl super::ContinuousModel for Demo {
    fn check_continuous(&self, _: &Values) -> Result<(), ModelError> {
        Ok(())
    }
    fn evaluate(&mut self, _: &mut Values, _: f64) -> Result<(), ModelError> {
        Ok(())
    }
    fn event_indicators(&self, _: &Values, _: f64, _: &mut [f64]) {}
    fn next_time_event(&self, _: &Values, _: f64) -> Option<f64> {
        None
    }
    fn nominals(_: &Values, _: &mut [f64]) {}
    fn tangent(&mut self, _: &Values, _: f64, _: &[f64], _: &mut [f64]) -> Result<(), ModelError> {
        Ok(())
    }
}

/// The same equations under another identifier: a state of one model must
/// not load into the other.
struct Twin(Demo);

impl FmuModel for Twin {
    const STATE_LEN: usize = Demo::STATE_LEN;
    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Twin",
            model_name: "Twin",
            ..Demo::info()
        }
    }
    fn table() -> Table {
        Demo::table()
    }
    fn initial_outputs(v: &mut Values, t0: f64) -> Result<(), ModelError> {
        Demo::initial_outputs(v, t0)
    }
    fn start(v: &mut Values, t0: f64) -> Result<Self, ModelError> {
        Demo::start(v, t0).map(Twin)
    }
    fn do_step(&mut self, v: &mut Values, t: f64, h: f64) -> Result<(), ModelError> {
        self.0.do_step(v, t, h)
    }
    fn save(&self, out: &mut [f64]) {
        self.0.save(out)
    }
    fn load(&mut self, s: &[f64]) -> Result<(), ModelError> {
        self.0.load(s)
    }
}

/// One instance with its own captured logger.
struct Fmu<M: FmuModel> {
    comp: c::fmi2Component,
    cap: Box<Capture>,
    _m: std::marker::PhantomData<M>,
}

// SAFETY (test): each Fmu is used by one thread at a time.
unsafe impl<M: FmuModel> Send for Fmu<M> {}

fn guid<M: FmuModel>() -> CString {
    CString::new(super::xml::guid(&M::info(), &M::table())).unwrap()
}

fn callbacks(cap: &mut Capture) -> c::fmi2CallbackFunctions {
    c::fmi2CallbackFunctions {
        logger: Some(afsmc_capture_logger),
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: cap.env(),
    }
}

impl<M: FmuModel> Fmu<M> {
    fn try_new(
        name: Option<&CStr>,
        ty: c::fmi2Type,
        guid: Option<&CStr>,
        res: Option<&CStr>,
    ) -> (c::fmi2Component, Box<Capture>) {
        let mut cap = Capture::new();
        let cb = callbacks(&mut cap);
        // SAFETY: valid strings or NULL, a valid callback struct.
        let comp = unsafe {
            ffi::instantiate::<M>(
                name.map_or(null(), CStr::as_ptr),
                ty,
                guid.map_or(null(), CStr::as_ptr),
                res.map_or(null(), CStr::as_ptr),
                &cb,
                c::fmi2False,
                c::fmi2False,
                None,
            )
        };
        (comp, cap)
    }
    fn new() -> Self {
        let g = guid::<M>();
        let (comp, cap) = Self::try_new(
            Some(c"inst"),
            c::fmi2CoSimulation,
            Some(&g),
            Some(c"file:///tmp/x/resources"),
        );
        assert!(!comp.is_null(), "{}", cap.text());
        Fmu {
            comp,
            cap,
            _m: std::marker::PhantomData,
        }
    }
    /// fmi2SetDebugLogging(on, all categories).
    fn log_all(&self) {
        // SAFETY: live instance; no categories array with n = 0.
        assert_eq!(
            unsafe { ffi::set_debug_logging::<M>(self.comp, 1, 0, null()) },
            c::fmi2OK
        );
    }
    fn setup(&self, stop: Option<f64>) -> c::fmi2Status {
        // SAFETY: live instance.
        unsafe {
            ffi::setup_experiment::<M>(
                self.comp,
                0,
                0.0,
                0.0,
                stop.is_some() as i32,
                stop.unwrap_or(0.0),
            )
        }
    }
    fn simple(&self, f: Func) -> c::fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::simple::<M>(self.comp, f) }
    }
    fn init(&self, stop: Option<f64>) {
        assert_eq!(self.setup(stop), c::fmi2OK);
        assert_eq!(self.simple(Func::EnterInitializationMode), c::fmi2OK);
        assert_eq!(
            self.simple(Func::ExitInitializationMode),
            c::fmi2OK,
            "{}",
            self.cap.text()
        );
    }
    fn set(&self, vr: &[u32], v: &[f64]) -> c::fmi2Status {
        // SAFETY: live instance, arrays of the same length.
        unsafe { ffi::set_real::<M>(self.comp, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    fn set_int(&self, vr: &[u32], v: &[i32]) -> c::fmi2Status {
        // SAFETY: as above.
        unsafe { ffi::set_integer::<M>(self.comp, vr.as_ptr(), vr.len(), v.as_ptr()) }
    }
    fn get(&self, vr: &[u32]) -> (c::fmi2Status, Vec<f64>) {
        let mut out = vec![f64::NAN; vr.len()];
        // SAFETY: as above.
        let s = unsafe { ffi::get_real::<M>(self.comp, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        (s, out)
    }
    fn step(&self, t: f64, h: f64) -> c::fmi2Status {
        // SAFETY: live instance.
        unsafe { ffi::do_step::<M>(self.comp, t, h, 0) }
    }
    fn get_state(&self) -> c::fmi2FMUstate {
        let mut s: c::fmi2FMUstate = null_mut();
        // SAFETY: live instance, writable slot.
        assert_eq!(
            unsafe { ffi::get_fmu_state::<M>(self.comp, &mut s) },
            c::fmi2OK
        );
        s
    }
    fn set_state(&self, s: c::fmi2FMUstate) -> c::fmi2Status {
        // SAFETY: live instance, our handle.
        unsafe { ffi::set_fmu_state::<M>(self.comp, s) }
    }
    fn free_state(&self, mut s: c::fmi2FMUstate) {
        // SAFETY: live instance, our handle.
        assert_eq!(
            unsafe { ffi::free_fmu_state::<M>(self.comp, &mut s) },
            c::fmi2OK
        );
        assert!(s.is_null());
    }
    fn serialize(&self, s: c::fmi2FMUstate) -> Vec<u8> {
        let mut n = 0usize;
        // SAFETY: live instance, our handle, writable size and buffer.
        unsafe {
            assert_eq!(ffi::serialized_size::<M>(self.comp, s, &mut n), c::fmi2OK);
            let mut b = vec![0u8; n];
            assert_eq!(
                ffi::serialize::<M>(self.comp, s, b.as_mut_ptr().cast(), n),
                c::fmi2OK
            );
            b
        }
    }
    fn deserialize(&self, b: &[u8]) -> (c::fmi2Status, c::fmi2FMUstate) {
        let mut s: c::fmi2FMUstate = null_mut();
        // SAFETY: live instance, readable bytes, writable slot.
        let st = unsafe { ffi::deserialize::<M>(self.comp, b.as_ptr().cast(), b.len(), &mut s) };
        (st, s)
    }
    fn state(&self) -> State {
        // SAFETY: live instance of M (test access to the state machine).
        unsafe { (*(self.comp as *const super::instance::Instance<M>)).state }
    }
}

impl<M: FmuModel> Drop for Fmu<M> {
    fn drop(&mut self) {
        // SAFETY: our instance, freed once.
        unsafe { ffi::free_instance::<M>(self.comp) }
    }
}

#[test]
fn instantiate_refuses_what_the_standard_forbids() {
    let g = guid::<Demo>();
    let cases: [(Option<&CStr>, c::fmi2Type, Option<&CStr>, &str); 7] = [
        (None, c::fmi2CoSimulation, Some(&g), "instanceName is NULL"),
        (
            Some(c""),
            c::fmi2CoSimulation,
            Some(&g),
            "instanceName is empty",
        ),
        (
            Some(c"  \t"),
            c::fmi2CoSimulation,
            Some(&g),
            "instanceName is empty",
        ),
        (
            Some(c"a"),
            c::fmi2ModelExchange,
            Some(&g),
            "fmi2ModelExchange requested; Demo is Co-Simulation only",
        ),
        (Some(c"a"), 7, Some(&g), "fmuType 7 is neither"),
        (
            Some(c"a"),
            c::fmi2CoSimulation,
            Some(c"{00000000-0000-0000-0000-000000000000}"),
            "does not match",
        ),
        (Some(c"a"), c::fmi2CoSimulation, None, "fmuGUID is NULL"),
    ];
    for (name, ty, guid, why) in cases {
        let (comp, cap) = Fmu::<Demo>::try_new(name, ty, guid, None);
        assert!(comp.is_null(), "{why}");
        assert_eq!(cap.count, 1, "{why}");
        assert!(cap.text().contains(why), "{why}: {}", cap.text());
        assert_eq!(cap.status, c::fmi2Error as i32);
    }
    // NULL functions or logger: refused without a way to tell.
    // SAFETY: NULL callback struct is checked first.
    let comp = unsafe {
        ffi::instantiate::<Demo>(
            c"a".as_ptr(),
            c::fmi2CoSimulation,
            g.as_ptr(),
            null(),
            null(),
            0,
            0,
            None,
        )
    };
    assert!(comp.is_null());
    let mut cap = Capture::new();
    let mut cb = callbacks(&mut cap);
    cb.logger = None;
    // SAFETY: valid struct without logger.
    let comp = unsafe {
        ffi::instantiate::<Demo>(
            c"a".as_ptr(),
            c::fmi2CoSimulation,
            g.as_ptr(),
            null(),
            &cb,
            0,
            0,
            None,
        )
    };
    assert!(comp.is_null());
}

#[test]
fn resource_locations_are_parsed_and_bad_ones_only_warned_about() {
    let g = guid::<Demo>();
    for (res, dir) in [
        (
            Some(c"file:///tmp/My%20FMU/resources/"),
            Some("/tmp/My FMU/resources"),
        ),
        (Some(c"file:/tmp/a"), Some("/tmp/a")),
        (Some(c"file://localhost/tmp/a"), Some("/tmp/a")),
        (None, None),
    ] {
        let (comp, cap) = Fmu::<Demo>::try_new(Some(c"r"), c::fmi2CoSimulation, Some(&g), res);
        assert!(!comp.is_null());
        assert_eq!(cap.count, 0);
        // SAFETY: live instance of Demo.
        let inst = unsafe { &*(comp as *const super::instance::Instance<Demo>) };
        assert_eq!(inst.resource_dir.as_deref(), dir.map(std::path::Path::new));
        // SAFETY: freed once.
        unsafe { ffi::free_instance::<Demo>(comp) };
    }
    let mut cap = Capture::new();
    let cb = callbacks(&mut cap);
    // SAFETY: valid strings and callbacks; loggingOn so that warnings show.
    let comp = unsafe {
        ffi::instantiate::<Demo>(
            c"r".as_ptr(),
            c::fmi2CoSimulation,
            g.as_ptr(),
            c"http://host/x".as_ptr(),
            &cb,
            0,
            1,
            None,
        )
    };
    assert!(!comp.is_null());
    assert_eq!(cap.status, c::fmi2Warning as i32);
    assert!(cap.text().contains("not a file: URI"), "{}", cap.text());
    // SAFETY: freed once.
    unsafe { ffi::free_instance::<Demo>(comp) };
}

/// Calls `f` with harmless arguments; returns its status.
fn call(fmu: &Fmu<Demo>, f: Func) -> c::fmi2Status {
    let comp = fmu.comp;
    let vr = [0u32];
    let mut r = [0.0f64];
    let mut i = [0i32];
    let mut st: c::fmi2FMUstate = null_mut();
    // SAFETY: a live instance and valid arrays of length 1 (or 0).
    unsafe {
        match f {
            Func::SetDebugLogging => ffi::set_debug_logging::<Demo>(comp, 1, 0, null()),
            Func::FreeInstance => c::fmi2OK, // tested separately
            Func::SetupExperiment => fmu.setup(None),
            Func::EnterInitializationMode
            | Func::ExitInitializationMode
            | Func::Terminate
            | Func::Reset
            | Func::CancelStep => fmu.simple(f),
            Func::GetReal => ffi::get_real::<Demo>(comp, vr.as_ptr(), 1, r.as_mut_ptr()),
            Func::GetInteger => ffi::get_integer::<Demo>(comp, vr.as_ptr(), 1, i.as_mut_ptr()),
            Func::GetBoolean | Func::GetString | Func::SetBoolean | Func::SetString => {
                ffi::no_variables::<Demo, i32>(comp, f, "x", vr.as_ptr(), 0, null())
            }
            Func::SetReal => fmu.set(&[0], &[1.0]),
            Func::SetInteger => fmu.set_int(&[0], &[1]),
            Func::GetFMUstate => {
                let s = ffi::get_fmu_state::<Demo>(comp, &mut st);
                if !st.is_null() {
                    ffi::free_fmu_state::<Demo>(comp, &mut st);
                }
                s
            }
            Func::SetFMUstate => ffi::set_fmu_state::<Demo>(comp, null_mut()),
            Func::FreeFMUstate => ffi::free_fmu_state::<Demo>(comp, &mut st),
            Func::SerializedFMUstateSize => ffi::serialized_size::<Demo>(comp, null_mut(), &mut 0),
            Func::SerializeFMUstate => ffi::serialize::<Demo>(comp, null_mut(), null_mut(), 0),
            Func::DeSerializeFMUstate => ffi::deserialize::<Demo>(comp, null(), 0, &mut st),
            Func::GetDirectionalDerivative
            | Func::SetRealInputDerivatives
            | Func::GetRealOutputDerivatives => ffi::unsupported::<Demo>(comp, f, "test"),
            Func::DoStep => fmu.step(0.0, 0.1),
            Func::GetStatus => ffi::get_status::<Demo>(comp, c::fmi2DoStepStatus, &mut 0),
            Func::GetRealStatus => {
                ffi::get_real_status::<Demo>(comp, c::fmi2LastSuccessfulTime, r.as_mut_ptr())
            }
            Func::GetIntegerStatus => {
                ffi::get_integer_status::<Demo>(comp, c::fmi2LastSuccessfulTime, i.as_mut_ptr())
            }
            Func::GetBooleanStatus => {
                ffi::get_boolean_status::<Demo>(comp, c::fmi2Terminated, i.as_mut_ptr())
            }
            Func::GetStringStatus => {
                ffi::get_string_status::<Demo>(comp, c::fmi2PendingStatus, &mut null())
            }
            Func::EnterEventMode | Func::EnterContinuousTimeMode => ffi::me_simple::<Demo>(comp, f),
            Func::NewDiscreteStates => {
                let mut info = c::fmi2EventInfo::default();
                ffi::new_discrete_states::<Demo>(comp, &mut info)
            }
            Func::CompletedIntegratorStep => {
                ffi::completed_integrator_step::<Demo>(comp, 0, &mut 0, &mut 0)
            }
            Func::SetTime => ffi::set_time::<Demo>(comp, 0.0),
            Func::SetContinuousStates => ffi::set_continuous_states::<Demo>(comp, null(), 0),
            Func::GetEventIndicators
            | Func::GetContinuousStates
            | Func::GetDerivatives
            | Func::GetNominalsOfContinuousStates => {
                ffi::me_read::<Demo>(comp, f, r.as_mut_ptr(), 0)
            }
        }
    }
}

/// A fresh instance brought into `state`.
fn reach(state: State) -> Fmu<Demo> {
    let f = Fmu::<Demo>::new();
    match state {
        State::Instantiated => {}
        State::InitializationMode => {
            f.setup(None);
            f.simple(Func::EnterInitializationMode);
        }
        State::StepComplete => f.init(None),
        State::Terminated => {
            f.init(None);
            f.simple(Func::Terminate);
        }
        State::Error => {
            f.init(None);
            f.step(5.0, 0.1); // wrong communication point
        }
        State::Fatal => {
            f.init(None);
            f.set(&[0], &[13.0]);
            f.step(0.0, 0.1);
        }
        _ => unreachable!(),
    }
    assert_eq!(f.state(), state);
    f
}

#[test]
fn model_exchange_calls_are_refused_by_a_co_simulation_instance() {
    for s in [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
    ] {
        for f in Func::ALL {
            if f.interface() != Some(Interface::ModelExchange) {
                continue;
            }
            let fmu = reach(s);
            assert_eq!(
                call(&fmu, f),
                c::fmi2Error,
                "{} in {}",
                f.c_name(),
                s.name()
            );
            assert!(
                fmu.cap.text().contains(
                    "belongs to Model Exchange; this instance was instantiated as fmi2CoSimulation"
                ),
                "{}: {}",
                f.c_name(),
                fmu.cap.text()
            );
            assert_eq!(fmu.state(), State::Error);
        }
    }
}

#[test]
fn every_call_the_table_forbids_answers_error_in_every_reachable_state() {
    let reachable = [
        State::Instantiated,
        State::InitializationMode,
        State::StepComplete,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];
    for s in reachable {
        for f in Func::ALL {
            // A Co-Simulation instance refuses them whatever its state
            // (model_exchange_calls_are_refused_by_a_co_simulation_instance).
            if f == Func::FreeInstance || f.interface() == Some(Interface::ModelExchange) {
                continue;
            }
            let fmu = reach(s);
            let before = fmu.cap.count;
            let status = call(&fmu, f);
            let forbidden = fmu.cap.text().contains("is not allowed in state");
            if f.allows(s) {
                assert!(
                    !(forbidden && fmu.cap.count > before),
                    "{} refused in {}: {}",
                    f.c_name(),
                    s.name(),
                    fmu.cap.text()
                );
            } else {
                assert_eq!(status, c::fmi2Error, "{} in {}", f.c_name(), s.name());
                assert!(
                    forbidden,
                    "{} in {}: {}",
                    f.c_name(),
                    s.name(),
                    fmu.cap.text()
                );
                let after = if s == State::Fatal {
                    State::Fatal
                } else {
                    State::Error
                };
                assert_eq!(fmu.state(), after, "{} in {}", f.c_name(), s.name());
            }
        }
    }
}

#[test]
fn happy_path_and_status_queries() {
    let f = Fmu::<Demo>::new();
    assert_eq!(
        f.set(&[2], &[3.0]),
        c::fmi2OK,
        "parameter k in instantiated"
    );
    assert_eq!(
        f.set(&[0], &[1.0]),
        c::fmi2Error,
        "input before Initialization Mode"
    );
    assert!(f.cap.text().contains("u is an input"), "{}", f.cap.text());
    let f = Fmu::<Demo>::new();
    f.setup(Some(1.0));
    f.simple(Func::EnterInitializationMode);
    assert_eq!(f.set(&[3, 0], &[0.5, 2.0]), c::fmi2OK);
    assert_eq!(
        f.get(&[1]),
        (c::fmi2OK, vec![0.5]),
        "initial output follows y0"
    );
    assert_eq!(f.simple(Func::ExitInitializationMode), c::fmi2OK);
    for k in 0..10 {
        assert_eq!(f.step(k as f64 * 0.1, 0.1), c::fmi2OK, "{}", f.cap.text());
    }
    let (s, y) = f.get(&[1, 2]);
    assert_eq!(s, c::fmi2OK);
    assert!((y[0] - 2.5).abs() < 1e-12, "{y:?}");
    let mut t = 0.0;
    let mut b = 7;
    // SAFETY: live instance, writable values.
    unsafe {
        assert_eq!(
            ffi::get_real_status::<Demo>(f.comp, c::fmi2LastSuccessfulTime, &mut t),
            c::fmi2OK
        );
        assert_eq!(
            ffi::get_boolean_status::<Demo>(f.comp, c::fmi2Terminated, &mut b),
            c::fmi2OK
        );
        assert_eq!(
            ffi::get_status::<Demo>(f.comp, c::fmi2DoStepStatus, &mut 0),
            c::fmi2Discard
        );
        assert_eq!(
            ffi::get_real_status::<Demo>(f.comp, c::fmi2Terminated, &mut 0.0),
            c::fmi2Discard
        );
    }
    assert!((t - 1.0).abs() < 1e-12);
    assert_eq!(b, c::fmi2False);
    assert_eq!(f.state(), State::StepComplete, "discard keeps the state");
    assert_eq!(f.step(1.0, 0.1), c::fmi2Error, "past the stop time");
    assert!(f.cap.text().contains("stop time"), "{}", f.cap.text());
}

#[test]
fn bad_values_are_refused_by_name_without_side_effects() {
    let f = reach(State::StepComplete);
    for (vr, v, status, text) in [
        (0u32, f64::NAN, c::fmi2Discard, "u = NaN is not finite"),
        (0, f64::INFINITY, c::fmi2Discard, "u = inf is not finite"),
        (99, 1.0, c::fmi2Error, "unknown value reference 99"),
    ] {
        let f = reach(State::StepComplete);
        f.log_all();
        assert_eq!(f.set(&[0], &[4.0]), c::fmi2OK);
        // Batch with a good value first: nothing of it is stored.
        assert_eq!(f.set(&[0, vr], &[5.0, v]), status);
        assert!(f.cap.text().contains(text), "{}", f.cap.text());
        // SAFETY: read back through the instance (debug values allowed).
        let inst = unsafe { &*(f.comp as *const super::instance::Instance<Demo>) };
        assert_eq!(inst.values.real[0], 4.0, "{text}: not stored");
    }
    assert_eq!(
        f.set(&[2], &[3.0]),
        c::fmi2Error,
        "fixed parameter after init"
    );
    assert!(
        f.cap.text().contains("k is a fixed parameter"),
        "{}",
        f.cap.text()
    );
    let g = reach(State::StepComplete);
    assert_eq!(
        g.set(&[4], &[3.0]),
        c::fmi2OK,
        "tunable parameter after init"
    );
    let g = reach(State::Instantiated);
    g.log_all();
    assert_eq!(g.set(&[2], &[11.0]), c::fmi2Discard);
    assert!(
        g.cap.text().contains("k = 11 is above its max 10"),
        "{}",
        g.cap.text()
    );
    assert_eq!(g.set_int(&[0], &[3]), c::fmi2Discard);
    assert!(g.cap.text().contains("mode = 3"), "{}", g.cap.text());
    assert_eq!(g.state(), State::Instantiated);
    assert_eq!(g.set(&[1], &[1.0]), c::fmi2Error, "output");
    let g = reach(State::Instantiated);
    g.log_all();
    assert_eq!(g.set(&[5], &[7.0]), c::fmi2Error, "constant");
    assert!(
        g.cap.text().contains("k0 is a constant"),
        "{}",
        g.cap.text()
    );
    // NULL arrays with a length.
    let h = reach(State::StepComplete);
    // SAFETY: NULL arrays are checked before use.
    let s = unsafe { ffi::get_real::<Demo>(h.comp, null(), 2, null_mut()) };
    assert_eq!(s, c::fmi2Error);
    assert!(h.cap.text().contains("vr is NULL"), "{}", h.cap.text());
    // NULL arrays with length 0 are fine.
    let h = reach(State::StepComplete);
    // SAFETY: length 0, nothing is read.
    assert_eq!(
        unsafe { ffi::get_real::<Demo>(h.comp, null(), 0, null_mut()) },
        c::fmi2OK
    );
    // SAFETY: a NULL component.
    assert_eq!(
        unsafe { ffi::do_step::<Demo>(null_mut(), 0.0, 0.1, 0) },
        c::fmi2Error
    );
}

#[test]
fn bad_step_arguments_and_impossible_parameter_sets() {
    for (t, h, text) in [
        (0.0, 0.0, "must be finite and > 0"),
        (0.0, -0.1, "must be finite and > 0"),
        (0.0, f64::NAN, "must be finite and > 0"),
        (0.2, 0.1, "does not match the FMU's time 0"),
        (f64::NAN, 0.1, "does not match"),
    ] {
        let f = reach(State::StepComplete);
        assert_eq!(f.step(t, h), c::fmi2Error);
        assert!(f.cap.text().contains(text), "{}", f.cap.text());
    }
    // A rounding-level mismatch is accepted.
    let f = reach(State::StepComplete);
    assert_eq!(f.step(1e-13, 0.1), c::fmi2OK);
    // Parameter set impossible as a whole.
    let f = Fmu::<Demo>::new();
    f.set(&[2], &[0.0]);
    f.set_int(&[0], &[2]);
    f.setup(None);
    f.simple(Func::EnterInitializationMode);
    assert_eq!(f.simple(Func::ExitInitializationMode), c::fmi2Error);
    assert!(
        f.cap.text().contains("k: must not be 0 in mode 2"),
        "{}",
        f.cap.text()
    );
    // EnterInitializationMode without SetupExperiment.
    let f = Fmu::<Demo>::new();
    assert_eq!(f.simple(Func::EnterInitializationMode), c::fmi2Error);
}

#[test]
fn a_non_finite_state_ends_the_step_with_error_and_no_nan_output() {
    let f = reach(State::StepComplete);
    f.set(&[0], &[1.0]);
    f.step(0.0, 0.1);
    let good = f.get(&[1]).1[0];
    let saved = f.get_state();
    f.set(&[0], &[1e300]);
    assert_eq!(f.step(0.1, 0.1), c::fmi2Error);
    assert!(
        f.cap.text().contains("output y became non-finite"),
        "{}",
        f.cap.text()
    );
    assert_eq!(
        f.get(&[1]),
        (c::fmi2OK, vec![good]),
        "outputs of the last good step"
    );
    assert_eq!(f.step(0.1, 0.1), c::fmi2Error, "no step in the error state");
    assert_eq!(f.set_state(saved), c::fmi2OK, "SetFMUstate recovers");
    assert_eq!(f.state(), State::StepComplete);
    f.set(&[0], &[1.0]);
    assert_eq!(f.step(0.1, 0.1), c::fmi2OK);
    f.free_state(saved);
}

#[test]
fn a_panic_becomes_fatal_and_never_unwinds_into_c() {
    let f = reach(State::StepComplete);
    f.set(&[0], &[13.0]);
    assert_eq!(f.step(0.0, 0.1), c::fmi2Fatal);
    assert!(
        f.cap.text().contains("panic: unlucky input"),
        "{}",
        f.cap.text()
    );
    assert_eq!(f.cap.category(), "logStatusFatal");
    assert_eq!(f.state(), State::Fatal);
    assert_eq!(f.simple(Func::Reset), c::fmi2Error);
}

#[test]
fn reset_restores_start_values_and_reruns_identically() {
    let run = |f: &Fmu<Demo>| {
        f.init(None);
        f.set(&[0], &[0.3]);
        for k in 0..5 {
            assert_eq!(f.step(k as f64 * 0.1, 0.1), c::fmi2OK);
        }
        f.get(&[1]).1[0]
    };
    let f = Fmu::<Demo>::new();
    let first = run(&f);
    f.simple(Func::Terminate);
    assert_eq!(f.simple(Func::Reset), c::fmi2OK);
    assert_eq!(f.state(), State::Instantiated);
    let second = run(&f);
    assert_eq!(first.to_bits(), second.to_bits());
    // Parameters go back to their start values too.
    let g = Fmu::<Demo>::new();
    g.set(&[2], &[5.0]);
    g.simple(Func::Reset);
    let third = run(&g);
    assert_eq!(first.to_bits(), third.to_bits());
}

#[test]
fn fmu_state_serialized_in_one_instance_continues_bit_identically_in_another() {
    // Demo: u (vr 0) in, y (vr 1) out, y += k u h; the input changes every
    // step so that the continuation depends on the carried state.
    let u = |k: usize| (k as f64 * 0.37).sin();
    let a = Fmu::<Twin>::new();
    a.init(Some(10.0));
    for k in 0..20 {
        a.set(&[0], &[u(k)]);
        assert_eq!(a.step(k as f64 * 1e-3, 1e-3), c::fmi2OK);
    }
    let s = a.get_state();
    let bytes = a.serialize(s);
    let mut expect = Vec::new();
    for k in 20..40 {
        a.set(&[0], &[u(k)]);
        a.step(k as f64 * 1e-3, 1e-3);
        expect.push(a.get(&[1]).1[0]);
    }
    let b = Fmu::<Twin>::new();
    let (st, h) = b.deserialize(&bytes);
    assert_eq!(st, c::fmi2OK, "{}", b.cap.text());
    assert_eq!(b.set_state(h), c::fmi2OK, "{}", b.cap.text());
    for (k, e) in (20..40).zip(&expect) {
        b.set(&[0], &[u(k)]);
        assert_eq!(b.step(k as f64 * 1e-3, 1e-3), c::fmi2OK, "{}", b.cap.text());
        assert_eq!(b.get(&[1]).1[0].to_bits(), e.to_bits(), "step {k}");
    }
    b.free_state(h);
    a.free_state(s);
    // Corrupt, truncated and foreign bytes are refused with a message.
    let c1 = Fmu::<Twin>::new();
    let mut bad = bytes.clone();
    bad[bytes.len() / 2] ^= 1;
    assert_eq!(c1.deserialize(&bad).0, c::fmi2Error);
    assert!(c1.cap.text().contains("corrupt"), "{}", c1.cap.text());
    let c2 = Fmu::<Twin>::new();
    assert_eq!(c2.deserialize(&bytes[..bytes.len() - 9]).0, c::fmi2Error);
    let d = Fmu::<Demo>::new();
    assert_eq!(d.deserialize(&bytes).0, c::fmi2Error);
    assert!(
        d.cap.text().contains("belongs to model \"Twin\""),
        "{}",
        d.cap.text()
    );
}

/// Regression (fuzz target `deserialize`, issue 7): a non-NULL `*FMUstate`
/// given to fmi2DeSerializeFMUstate is a live state to overwrite, as in
/// fmi2GetFMUstate (the standard's Reference FMUs read it so). The layer
/// allocated a new state and overwrote the handle, so the master's state
/// leaked (LeakSanitizer: 128 bytes per call).
#[test]
fn deserialize_into_an_existing_state_reuses_the_handle() {
    let a = Fmu::<Twin>::new();
    a.init(None);
    for k in 0..5 {
        a.set(&[0], &[k as f64 + 1.0]);
        assert_eq!(a.step(k as f64 * 1e-3, 1e-3), c::fmi2OK);
    }
    let s1 = a.get_state();
    let bytes1 = a.serialize(s1);
    assert_eq!(a.step(5e-3, 1e-3), c::fmi2OK);
    let s2 = a.get_state();
    assert_ne!(a.serialize(s2), bytes1);
    let mut h = s2;
    // SAFETY: live instance, readable bytes, a live handle of this library.
    let st =
        unsafe { ffi::deserialize::<Twin>(a.comp, bytes1.as_ptr().cast(), bytes1.len(), &mut h) };
    assert_eq!(st, c::fmi2OK, "{}", a.cap.text());
    assert_eq!(h, s2, "the given handle was replaced (and leaked)");
    assert_eq!(a.serialize(h), bytes1);
    // A refused deserialize leaves the given handle as it was.
    let mut bad = bytes1.clone();
    bad[10] ^= 1;
    // SAFETY: as above.
    let st = unsafe { ffi::deserialize::<Twin>(a.comp, bad.as_ptr().cast(), bad.len(), &mut h) };
    assert_eq!(st, c::fmi2Error);
    assert_eq!(h, s2);
    assert_eq!(a.serialize(h), bytes1);
    a.free_state(h);
    a.free_state(s1);
}

#[test]
fn instances_in_threads_match_sequential_runs() {
    let run = |u: f64| {
        let f = Fmu::<Demo>::new();
        f.init(None);
        for k in 0..50 {
            f.set(&[0], &[u * (k as f64 * 0.1).cos()]);
            assert_eq!(f.step(k as f64 * 1e-3, 1e-3), c::fmi2OK);
        }
        f.get(&[1]).1
    };
    let seq: Vec<Vec<f64>> = (0..4).map(|k| run(k as f64 + 1.0)).collect();
    let par: Vec<Vec<f64>> = std::thread::scope(|s| {
        let hs: Vec<_> = (0..4)
            .map(|k| s.spawn(move || run(k as f64 + 1.0)))
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(seq, par);
    assert_ne!(seq[0], seq[1]);
}

#[test]
fn debug_logging_categories() {
    let f = reach(State::StepComplete);
    let names = [c"logNope".as_ptr()];
    // SAFETY: one valid string.
    assert_eq!(
        unsafe { ffi::set_debug_logging::<Demo>(f.comp, 1, 1, names.as_ptr()) },
        c::fmi2Error
    );
    assert!(
        f.cap.text().contains("unknown log category \"logNope\""),
        "{}",
        f.cap.text()
    );
    let f = reach(State::StepComplete);
    f.set(&[0], &[f64::NAN]);
    assert_eq!(f.cap.count, 0, "discard messages are off by default");
    let names = [c"logStatusDiscard".as_ptr()];
    // SAFETY: one valid string.
    assert_eq!(
        unsafe { ffi::set_debug_logging::<Demo>(f.comp, 1, 1, names.as_ptr()) },
        c::fmi2OK
    );
    f.set(&[0], &[f64::NAN]);
    assert_eq!(f.cap.count, 1);
    assert_eq!(f.cap.category(), "logStatusDiscard");
    assert_eq!(f.cap.instance(), "inst");
}

#[test]
fn get_after_set_without_do_step_answers_the_current_outputs() {
    let f = Fmu::<Demo>::new();
    f.setup(None);
    f.simple(Func::EnterInitializationMode);
    assert_eq!(f.set(&[0], &[1.0]), c::fmi2OK);
    assert_eq!(
        f.get(&[1]).0,
        c::fmi2OK,
        "set and get interleave in Initialization Mode"
    );
    assert_eq!(f.simple(Func::ExitInitializationMode), c::fmi2OK);
    assert_eq!(f.step(0.0, 0.1), c::fmi2OK);
    let (st, before) = f.get(&[1]);
    assert_eq!(st, c::fmi2OK, "set, doStep, get");
    // Deliberately answered (docs/fmi.md: fmucontainer does this), with the
    // outputs of the communication point: the set changes none of them.
    assert_eq!(f.set(&[0], &[3.0]), c::fmi2OK);
    let (st, after) = f.get(&[1]);
    assert_eq!(st, c::fmi2OK, "set, get");
    assert_eq!(
        before, after,
        "no direct feed-through: the set moved an output"
    );
    assert_eq!(f.cap.count, 0, "{}", f.cap.text());
}

#[test]
fn instances_share_constants_but_no_values() {
    let a = Fmu::<Demo>::new();
    let b = Fmu::<Demo>::new();
    // SAFETY: live instances of Demo (test access to the shared handle).
    let (ia, ib) = unsafe {
        (
            &*(a.comp as *const super::instance::Instance<Demo>),
            &*(b.comp as *const super::instance::Instance<Demo>),
        )
    };
    assert!(ia.shares_constants_with(ib), "one table per model");
    // A parameter set on one instance is not seen by the other, before and
    // after initialization, nor by a reset of the other.
    assert_eq!(a.set(&[2], &[7.0]), c::fmi2OK);
    a.init(None);
    b.init(None);
    assert_eq!(a.get(&[2]).1, vec![7.0]);
    assert_eq!(b.get(&[2]).1, vec![1.0]);
    assert_eq!(b.simple(Func::Reset), c::fmi2OK);
    assert_eq!(a.get(&[2]).1, vec![7.0]);
    // The shared rules still refuse per instance state: a is running, so
    // the fixed parameter k is refused there and b (reset) accepts it.
    assert_eq!(a.set(&[2], &[3.0]), c::fmi2Error);
    assert_eq!(b.set(&[2], &[3.0]), c::fmi2OK);
}

#[test]
fn gets_of_runs_and_of_scattered_references_agree_and_unknown_ones_write_nothing() {
    let f = reach(State::StepComplete);
    f.log_all();
    assert_eq!(f.set(&[0, 4], &[4.0, 2.5]), c::fmi2OK);
    // SAFETY: read back through the instance (debug values allowed).
    let inst = unsafe { &*(f.comp as *const super::instance::Instance<Demo>) };
    let all = inst.values.real.clone();
    assert_eq!(all.len(), 6);
    // Runs (one range check, one slice copy) and every other shape (the
    // element-wise path) must answer the same values.
    let batches: [&[u32]; 9] = [
        &[0, 1, 2, 3, 4, 5],
        &[2, 3, 4],
        &[5],
        &[4, 3],
        &[1, 1, 1],
        &[0, 2, 4],
        &[3, 4, 5, 0],
        &[5, 4, 3, 2, 1, 0],
        &[],
    ];
    for vrs in batches {
        let (s, out) = f.get(vrs);
        assert_eq!(s, c::fmi2OK, "{vrs:?}");
        let want: Vec<f64> = vrs.iter().map(|&vr| all[vr as usize]).collect();
        assert_eq!(out, want, "{vrs:?}");
    }
    // An unknown reference anywhere, also at the end of a run or where a
    // run wraps past u32::MAX, is an error that writes nothing.
    for (vrs, bad) in [
        (&[4u32, 5, 6][..], 6u32),
        (&[6], 6),
        (&[3, 99, 4], 99),
        (&[u32::MAX, 0], u32::MAX),
        (&[0, 1, u32::MAX], u32::MAX),
    ] {
        let f = reach(State::StepComplete);
        f.log_all();
        let (s, out) = f.get(vrs);
        assert_eq!(s, c::fmi2Error, "{vrs:?}");
        assert!(out.iter().all(|x| x.is_nan()), "{vrs:?}: wrote {out:?}");
        let text = format!("unknown value reference {bad} ");
        assert!(f.cap.text().contains(&text), "{vrs:?}: {}", f.cap.text());
    }
    let g = reach(State::StepComplete);
    let mut out = [-1i32; 2];
    // SAFETY: live instance, arrays of length 1 and 2.
    let s = unsafe { ffi::get_integer::<Demo>(g.comp, [0u32].as_ptr(), 1, out.as_mut_ptr()) };
    assert_eq!((s, out[0]), (c::fmi2OK, 1));
    // SAFETY: as above.
    let s = unsafe { ffi::get_integer::<Demo>(g.comp, [0u32, 1].as_ptr(), 2, out.as_mut_ptr()) };
    assert_eq!((s, out), (c::fmi2Error, [1, -1]));
}
