//! The C API's refusals, called as C calls them (the `extern "C"`
//! functions themselves): bad parameters named as the FMUs name them,
//! NULL pointers, uninitialized memory, wrong state lengths and
//! non-finite states and inputs; and the calls do what the laws do.

use afsmc_capi::*;
use std::ffi::CStr;
use std::ptr::{null, null_mut};

fn text(buf: &[std::ffi::c_char]) -> String {
    // SAFETY: the API writes NUL-terminated text into these buffers.
    unsafe { CStr::from_ptr(buf.as_ptr()) }
        .to_string_lossy()
        .into_owned()
}

fn error() -> AfsmcError {
    AfsmcError {
        status: AfsmcStatus::Ok,
        name: [0; AFSMC_NAME_LEN],
        message: [0; AFSMC_MESSAGE_LEN],
    }
}

fn voltage() -> Box<AfsmcVoltage> {
    Box::new(AfsmcVoltage {
        opaque: [0; AFSMC_VOLTAGE_WORDS],
    })
}

fn defaults() -> AfsmcVoltageParams {
    let mut p = std::mem::MaybeUninit::<AfsmcVoltageParams>::uninit();
    // SAFETY: a valid pointer to writable memory of the struct's size.
    unsafe {
        afsmc_voltage_params_default(p.as_mut_ptr());
        p.assume_init()
    }
}

#[test]
fn a_bad_parameter_is_refused_by_its_fmi_name() {
    let mut c = voltage();
    let mut e = error();
    // (the change, the parameter's name, the words of the refusal)
    type Case = (fn(&mut AfsmcVoltageParams), &'static str, &'static str);
    let cases: [Case; 4] = [
        (
            |p| p.alpha[1] = -1.0,
            "alpha[2]",
            "must be finite and >= 0, got -1",
        ),
        (
            |p| p.P0[0] = 1.0,
            "P0[1]",
            "must not exceed P_max[1] = 0.2, got 1",
        ),
        (|p| p.variant = 7, "variant", "unknown code 7"),
        (
            |p| p.gamma = f64::NAN,
            "gamma",
            "must be finite and > 0, got NaN",
        ),
    ];
    for (change, name, words) in cases {
        let mut p = defaults();
        change(&mut p);
        // SAFETY: valid pointers for the call.
        let s = unsafe { afsmc_voltage_init(&mut *c, &p, &mut e) };
        assert_eq!(s, AfsmcStatus::BadParameter, "{name}");
        assert_eq!(e.status, s);
        assert_eq!(text(&e.name), name);
        assert_eq!(text(&e.message), words, "{name}");
        // A failed init leaves the memory refused.
        let i = AfsmcVoltageInputs::default();
        let mut o = AfsmcVoltageOutputs::default();
        // SAFETY: as above.
        let s = unsafe { afsmc_voltage_step(&mut *c, 0.0, 1e-3, &i, &mut o, null_mut()) };
        assert_eq!(s, AfsmcStatus::NotInitialized);
    }
}

#[test]
fn null_pointers_and_uninitialized_memory_are_refused() {
    let mut c = voltage();
    let p = defaults();
    let i = AfsmcVoltageInputs::default();
    let mut o = AfsmcVoltageOutputs::default();
    let mut e = error();
    // SAFETY: every pointer is NULL or valid; refusing NULL is the test.
    unsafe {
        assert_eq!(
            afsmc_voltage_init(null_mut(), &p, &mut e),
            AfsmcStatus::NullPointer
        );
        assert_eq!(
            afsmc_voltage_init(&mut *c, null(), &mut e),
            AfsmcStatus::NullPointer
        );
        assert_eq!(text(&e.message), "params is NULL");
        assert_eq!(
            afsmc_voltage_step(&mut *c, 0.0, 1e-3, &i, &mut o, &mut e),
            AfsmcStatus::NotInitialized
        );
        assert_eq!(afsmc_voltage_init(&mut *c, &p, null_mut()), AfsmcStatus::Ok);
        assert_eq!(
            afsmc_voltage_step(&mut *c, 0.0, 1e-3, null(), &mut o, &mut e),
            AfsmcStatus::NullPointer
        );
        assert_eq!(
            afsmc_voltage_step(&mut *c, 0.0, 1e-3, &i, null_mut(), &mut e),
            AfsmcStatus::NullPointer
        );
        assert_eq!(afsmc_voltage_reset(null_mut()), AfsmcStatus::NullPointer);
        assert_eq!(
            afsmc_voltage_save(&*c, null_mut(), AFSMC_VOLTAGE_STATE_LEN),
            AfsmcStatus::NullPointer
        );
        afsmc_voltage_params_default(null_mut()); // writes nothing
    }
}

#[test]
fn inputs_states_and_lengths_are_checked() {
    let mut c = voltage();
    let p = defaults();
    let mut e = error();
    let mut o = AfsmcVoltageOutputs::default();
    // SAFETY: valid pointers throughout.
    unsafe {
        assert_eq!(afsmc_voltage_init(&mut *c, &p, &mut e), AfsmcStatus::Ok);
        let mut i = AfsmcVoltageInputs::default();
        i.X[2] = f64::INFINITY;
        assert_eq!(
            afsmc_voltage_step(&mut *c, 0.0, 1e-3, &i, &mut o, &mut e),
            AfsmcStatus::BadInput
        );
        assert_eq!(text(&e.name), "X[3]");
        i.X[2] = 0.0;
        assert_eq!(
            afsmc_voltage_step(&mut *c, 0.0, -1e-3, &i, &mut o, &mut e),
            AfsmcStatus::BadInput
        );
        let mut s = vec![0.0; AFSMC_VOLTAGE_STATE_LEN];
        assert_eq!(
            afsmc_voltage_save(&*c, s.as_mut_ptr(), s.len() - 1),
            AfsmcStatus::BadLength
        );
        assert_eq!(
            afsmc_voltage_save(&*c, s.as_mut_ptr(), s.len()),
            AfsmcStatus::Ok
        );
        let before = s.clone();
        s[5] = f64::NAN;
        assert_eq!(
            afsmc_voltage_load(&mut *c, s.as_ptr(), s.len(), &mut e),
            AfsmcStatus::BadState
        );
        // Refused and unchanged.
        let mut after = vec![0.0; AFSMC_VOLTAGE_STATE_LEN];
        assert_eq!(
            afsmc_voltage_save(&*c, after.as_mut_ptr(), after.len()),
            AfsmcStatus::Ok
        );
        assert_eq!(after, before);
        let name = CStr::from_ptr(afsmc_status_name(AfsmcStatus::BadState as i32));
        assert_eq!(name.to_str().unwrap(), "AFSMC_STATUS_BAD_STATE");
        assert_eq!(
            CStr::from_ptr(afsmc_status_name(99)).to_str().unwrap(),
            "AFSMC_STATUS_UNKNOWN"
        );
    }
}

/// The calls are the law's: init, steps, save, a reset, a load of the
/// saved state, and the same steps again give the same bits.
#[test]
fn steps_reset_save_and_load_are_the_laws() {
    use afsmc_model::control::{Afsmc, AfsmcInputs, AfsmcParams};
    let mut c = voltage();
    let p = defaults();
    let mut direct = Afsmc::new(AfsmcParams::default()).unwrap();
    let x0 = afsmc_model::physics::default_x0();
    let q0 = afsmc_model::physics::default_q0();
    let inputs = |k: usize| {
        let d = 1e-3 * (k as f64 * 0.37).sin();
        AfsmcVoltageInputs {
            X: [x0[0] + d, x0[1] - d, x0[2]],
            q: [q0[0], q0[1], q0[2]],
            I: [d, 0.0, -d],
            ..Default::default()
        }
    };
    let mut o = AfsmcVoltageOutputs::default();
    let mut saved = vec![0.0; AFSMC_VOLTAGE_STATE_LEN];
    let mut first = Vec::new();
    // SAFETY: valid pointers throughout.
    unsafe {
        assert_eq!(afsmc_voltage_init(&mut *c, &p, null_mut()), AfsmcStatus::Ok);
        for k in 0..40 {
            let t = k as f64 * 1e-3;
            let i = inputs(k);
            assert_eq!(
                afsmc_voltage_step(&mut *c, t, 1e-3, &i, &mut o, null_mut()),
                AfsmcStatus::Ok
            );
            let want = direct
                .step(
                    t,
                    1e-3,
                    &AfsmcInputs {
                        x: i.X.into(),
                        q: i.q.into(),
                        i: i.I.into(),
                        ..Default::default()
                    },
                )
                .unwrap();
            assert_eq!(o.u, [want.u[0], want.u[1], want.u[2]], "step {k}");
            if k == 19 {
                afsmc_voltage_save(&*c, saved.as_mut_ptr(), saved.len());
            }
            if k >= 20 {
                first.push(o.u);
            }
        }
        assert_eq!(afsmc_voltage_reset(&mut *c), AfsmcStatus::Ok);
        assert_eq!(
            afsmc_voltage_load(&mut *c, saved.as_ptr(), saved.len(), null_mut()),
            AfsmcStatus::Ok
        );
        for (n, k) in (20..40).enumerate() {
            let i = inputs(k);
            afsmc_voltage_step(&mut *c, k as f64 * 1e-3, 1e-3, &i, &mut o, null_mut());
            assert_eq!(o.u, first[n], "step {k} after the load");
        }
    }
}

/// Every law's init accepts its defaults, and each refuses a bad
/// parameter by the FMU's name (the computed-torque model's with `_hat`).
#[test]
fn every_law_takes_its_defaults_and_names_a_refusal() {
    let mut e = error();
    // SAFETY: valid pointers throughout; the structs are sized by the header.
    unsafe {
        let mut p = std::mem::zeroed::<AfsmcTorqueParams>();
        afsmc_torque_params_default(&mut p);
        let mut c = Box::new(AfsmcTorque {
            opaque: [0; AFSMC_TORQUE_WORDS],
        });
        assert_eq!(afsmc_torque_init(&mut *c, &p, &mut e), AfsmcStatus::Ok);
        p.elbow = 0;
        assert_eq!(
            afsmc_torque_init(&mut *c, &p, &mut e),
            AfsmcStatus::BadParameter
        );
        assert_eq!(text(&e.name), "elbow");

        let mut p = std::mem::zeroed::<AfsmcJointPidParams>();
        afsmc_joint_pid_params_default(&mut p);
        let mut c = Box::new(AfsmcJointPid {
            opaque: [0; AFSMC_JOINT_PID_WORDS],
        });
        assert_eq!(afsmc_joint_pid_init(&mut *c, &p, &mut e), AfsmcStatus::Ok);
        p.Kd[2] = -2.0;
        assert_eq!(
            afsmc_joint_pid_init(&mut *c, &p, &mut e),
            AfsmcStatus::BadParameter
        );
        assert_eq!(text(&e.name), "Kd[3]");

        let mut p = std::mem::zeroed::<AfsmcComputedTorqueParams>();
        afsmc_computed_torque_params_default(&mut p);
        let mut c = Box::new(AfsmcComputedTorque {
            opaque: [0; AFSMC_COMPUTED_TORQUE_WORDS],
        });
        assert_eq!(
            afsmc_computed_torque_init(&mut *c, &p, &mut e),
            AfsmcStatus::Ok
        );
        p.model.m[1] = 0.0;
        assert_eq!(
            afsmc_computed_torque_init(&mut *c, &p, &mut e),
            AfsmcStatus::BadParameter
        );
        assert_eq!(text(&e.name), "m_hat[2]");
    }
}
