//! The FMI layer's C entry points driven in process (the same `ffi`
//! functions the FMU libraries export), for the harnesses that need no
//! library: tests/layer_step_alloc.rs, benches/fmi.rs and
//! examples/instance_memory.rs (by `#[path]`). tests/fmi_host is the
//! dlopen counterpart for the packaged libraries.

use afsmc::fmi::ctypes as c;
use afsmc::fmi::state::Func;
use afsmc::fmi::{ffi, xml, FmuModel};
use std::ffi::{CStr, CString};

// The C test logger (a real variadic function, crates/fmi2/c/capture_logger.c).
#[link(name = "afsmc_capture_logger", kind = "static")]
extern "C" {
    fn afsmc_capture_logger(
        env: c::fmi2ComponentEnvironment,
        instance: c::fmi2String,
        status: c::fmi2Status,
        category: c::fmi2String,
        message: c::fmi2String,
        ...
    );
}

/// What fmi2Instantiate of model `M` needs: callbacks whose logger writes
/// into a buffer owned here, and the model's GUID. Instances made with it
/// must be freed before it is dropped.
pub struct Host {
    /// The logger's record (`componentEnvironment`); a heap buffer, so its
    /// address survives moves of the host.
    _record: Vec<u8>,
    callbacks: c::fmi2CallbackFunctions,
    guid: CString,
}

impl Host {
    pub fn new<M: FmuModel>() -> Host {
        let mut record = vec![0u8; 8192];
        let callbacks = c::fmi2CallbackFunctions {
            logger: Some(afsmc_capture_logger),
            allocateMemory: None,
            freeMemory: None,
            stepFinished: None,
            componentEnvironment: record.as_mut_ptr().cast(),
        };
        let guid = CString::new(xml::guid(&M::info(), &M::table())).unwrap();
        Host {
            _record: record,
            callbacks,
            guid,
        }
    }

    /// A Co-Simulation instance of `M` named `name`, asserted non-NULL.
    ///
    /// # Safety
    /// `M` is the model this host was made for; the instance is freed with
    /// `ffi::free_instance::<M>` before the host is dropped.
    pub unsafe fn instantiate<M: FmuModel>(&self, name: &CStr) -> c::fmi2Component {
        // SAFETY: valid strings and callbacks that outlive the instance
        // (the caller's contract).
        let comp = unsafe {
            ffi::instantiate::<M>(
                name.as_ptr(),
                c::fmi2CoSimulation,
                self.guid.as_ptr(),
                std::ptr::null(),
                &self.callbacks,
                0,
                0,
                None,
            )
        };
        assert!(!comp.is_null(), "fmi2Instantiate returned NULL");
        comp
    }
}

/// Setup and initialization of an instantiated component, asserting fmi2OK.
///
/// # Safety
/// `comp` is a live instance of `M` from [`Host::instantiate`].
pub unsafe fn initialize<M: FmuModel>(comp: c::fmi2Component) {
    // SAFETY: the caller's contract.
    unsafe {
        assert_eq!(
            ffi::setup_experiment::<M>(comp, 0, 0.0, 0.0, 0, 0.0),
            c::fmi2OK
        );
        assert_eq!(
            ffi::simple::<M>(comp, Func::EnterInitializationMode),
            c::fmi2OK
        );
        assert_eq!(
            ffi::simple::<M>(comp, Func::ExitInitializationMode),
            c::fmi2OK
        );
    }
}
