//! The FMI 3.0 hosts: Co-Simulation and Model Exchange instances of the archives
//! `build/fmi3/<Id>.fmu` through `tests/fmu3_common` (the `fmi` crate's
//! import and raw binding `fmi::fmi3::binding`).
//!
//! Model Exchange ([`Fmi3Me`]) for an archive that declares
//! `<ModelExchange>`: `fmi3InstantiateModelExchange`, [`super::MeHost`] over
//! fmi3SetTime, fmi3SetContinuousStates, fmi3GetContinuousStateDerivatives,
//! fmi3GetEventIndicators, fmi3GetNominalsOfContinuousStates,
//! fmi3EnterEventMode, fmi3UpdateDiscreteStates,
//! fmi3EnterContinuousTimeMode and fmi3CompletedIntegratorStep.

use super::{Fmu, Host, Kind, MeHost, Opts, Rec, St, StatePtr, Ty, Var, Version};
use crate::fmu3_common as f3;

pub fn load(name: &str) -> Fmu {
    let f = f3::Fmu3::load(name);
    let doc = roxmltree::Document::parse(&f.xml).expect("modelDescription.xml");
    let declares_me = doc
        .root_element()
        .children()
        .any(|n| n.has_tag_name("ModelExchange"));
    // The value references of the states: each `derivative` attribute.
    let states: Vec<u32> = doc
        .descendants()
        .filter_map(|n| n.attribute("derivative"))
        .map(|d| d.parse().expect("derivative vr"))
        .collect();
    let vars: Vec<Var> = f
        .vars
        .iter()
        .map(|v| Var {
            ty: match v.ty.as_str() {
                "Float64" => Ty::Float,
                "Int32" => Ty::Int,
                _ => Ty::Other,
            },
            name: v.name.clone(),
            vr: v.vr,
            causality: v.causality.clone(),
            variability: v.variability.clone(),
            initial: v.initial.clone(),
            description: v.description.clone(),
            start: v.start.clone(),
            min: v.min,
            max: v.max,
            len: v.len,
            is_state: states.contains(&v.vr),
        })
        .collect();
    // The state vector's order: <ContinuousStateDerivative>s, each the
    // derivative of the variable its `derivative` attribute names.
    let (mut state_vrs, mut state_names, mut derivative_vrs) = (Vec::new(), Vec::new(), Vec::new());
    let mut event_indicators = 0;
    let var_of = |vr: u32| vars.iter().find(|v| v.vr == vr).expect("a variable");
    if let Some(ms) = doc
        .root_element()
        .children()
        .find(|n| n.has_tag_name("ModelStructure"))
    {
        for n in ms.children().filter(|n| n.is_element()) {
            let vr: u32 = n
                .attribute("valueReference")
                .map_or(0, |x| x.parse().expect("vr"));
            match n.tag_name().name() {
                "ContinuousStateDerivative" => {
                    let state: u32 = doc
                        .descendants()
                        .find(|d| {
                            d.attribute("valueReference") == Some(&*vr.to_string())
                                && d.attribute("derivative").is_some()
                        })
                        .and_then(|d| d.attribute("derivative"))
                        .expect("a derivative names its state")
                        .parse()
                        .expect("vr");
                    derivative_vrs.push(vr);
                    state_vrs.push(state);
                    let sv = var_of(state);
                    state_names.extend((0..sv.len).map(|k| sv.element(k)));
                }
                "EventIndicator" => event_indicators += var_of(vr).len,
                _ => {}
            }
        }
    }
    Fmu {
        name: name.to_owned(),
        version: Version::Fmi3,
        vars,
        declares_me,
        state_vrs,
        state_names,
        derivative_vrs,
        event_indicators,
        v2: None,
        v3: Some(f),
    }
}

pub fn v3(fmu: &Fmu) -> &f3::Fmu3 {
    fmu.v3.as_ref().expect("an FMI 3.0 archive")
}

fn records(s: &f3::Slave3) -> Vec<Rec> {
    s.logs()
        .into_iter()
        .map(|r| Rec {
            status: r.status.into(),
            category: Some(r.category),
            message: r.message,
        })
        .collect()
}

/// The calls both FMI 3.0 hosts make the same way, on `self.s`.
macro_rules! common_fmi3 {
    () => {
        fn name(&self) -> &str {
            &self.s.name
        }
        fn logs(&self) -> Vec<Rec> {
            records(&self.s)
        }
        fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> St {
            self.s.set_debug_logging(on, categories).into()
        }
        fn enter_init(&mut self, tol: Option<f64>, start: f64, stop: Option<f64>) -> St {
            self.s.enter_init(tol, start, stop).into()
        }
        fn exit_init(&mut self) -> St {
            self.s.exit_init().into()
        }
        fn terminate(&mut self) -> St {
            self.s.terminate().into()
        }
        fn reset(&mut self) -> St {
            self.s.reset().into()
        }
        fn get_f64(&mut self, vrs: &[u32], n: usize) -> (St, Vec<f64>) {
            let (s, v) = self.s.get_f64(vrs, n);
            (s.into(), v)
        }
        fn get_f64_into(&mut self, vrs: &[u32], out: &mut [f64]) -> St {
            // SAFETY: `out` has room for the `out.len()` values asked for.
            let st = f3::St::from(unsafe {
                self.s.binding().fmi3GetFloat64(
                    self.s.instance(),
                    vrs.as_ptr(),
                    vrs.len(),
                    out.as_mut_ptr(),
                    out.len(),
                )
            });
            st.into()
        }
        fn set_f64(&mut self, vrs: &[u32], v: &[f64]) -> St {
            self.s.set_f64(vrs, v).into()
        }
        fn get_i32(&mut self, vrs: &[u32], n: usize) -> (St, Vec<i32>) {
            let (s, v) = self.s.get_i32(vrs, n);
            (s.into(), v)
        }
        fn set_i32(&mut self, vrs: &[u32], v: &[i32]) -> St {
            self.s.set_i32(vrs, v).into()
        }
        fn get_fmu_state(&mut self) -> (St, StatePtr) {
            let (s, p) = self.s.get_fmu_state();
            (s.into(), StatePtr(p.0))
        }
        fn get_fmu_state_into(&mut self, p: &mut StatePtr) -> St {
            let mut q = p.0;
            // SAFETY: a live instance and a state it handed out.
            let st = f3::St::from(unsafe {
                self.s.binding().fmi3GetFMUState(self.s.instance(), &mut q)
            });
            p.0 = q;
            st.into()
        }
        fn set_fmu_state(&mut self, p: StatePtr) -> St {
            self.s.set_fmu_state(f3::StatePtr(p.0)).into()
        }
        fn free_fmu_state(&mut self, p: &mut StatePtr) -> St {
            let mut q = f3::StatePtr(p.0);
            let st = self.s.free_fmu_state(&mut q).into();
            p.0 = q.0;
            st
        }
        fn serialize(&mut self, p: StatePtr) -> (St, Vec<u8>) {
            let (s, v) = self.s.serialize(f3::StatePtr(p.0));
            (s.into(), v)
        }
        fn deserialize(&mut self, bytes: &[u8]) -> (St, StatePtr) {
            let (s, p) = self.s.deserialize(bytes);
            (s.into(), StatePtr(p.0))
        }
    };
}

/// Raw access to the FMI 3.0 instance, for the checks only FMI 3.0 has
/// (array counts, types, NULL arrays).
pub trait Fmi3Raw: Host {
    fn s3(&mut self) -> &mut f3::Slave3;
}

impl Fmi3Raw for Fmi3Cs {
    fn s3(&mut self) -> &mut f3::Slave3 {
        &mut self.s
    }
}

/// An FMI 3.0 Co-Simulation instance.
pub struct Fmi3Cs {
    pub s: f3::Slave3,
}

impl Host for Fmi3Cs {
    const VERSION: Version = Version::Fmi3;
    const KIND: Kind = Kind::CoSimulation;
    const LABEL: &'static str = "FMI 3.0 Co-Simulation";
    const INSTANTIATED: &'static str = "Instantiated";
    const INIT_MODE: &'static str = "Initialization Mode";
    const TERMINATED: &'static str = "Terminated";
    const AFTER_ERROR: &'static str = "Terminated";
    const PREFIX: &'static str = "fmi3";

    fn instantiate_with(fmu: &Fmu, o: &Opts) -> Option<Self> {
        let f = v3(fmu);
        let mut opts = f3::Options::new(f, "x");
        opts.name = o.name.clone();
        opts.logging_on = o.logging_on;
        f.instantiate_with(&opts).map(|s| Fmi3Cs { s })
    }
    common_fmi3!();
    fn begin_steps(&mut self) -> St {
        St::Ok
    }
    fn event_mode(&mut self) -> Option<St> {
        None
    }
    /// fmi3DoStep; an OK step must also report no event, no termination,
    /// no early return and lastSuccessfulTime = t + h.
    fn step(&mut self, t: f64, h: f64) -> St {
        let (st, o) = self.s.do_step_out(t, h);
        if st == f3::St::Ok {
            assert!(
                !o.event_handling_needed && !o.terminate_simulation && !o.early_return,
                "fmi3DoStep at t = {t}: {o:?}"
            );
            assert_eq!(
                o.last_successful_time.to_bits(),
                (t + h).to_bits(),
                "lastSuccessfulTime"
            );
        }
        st.into()
    }
    fn time(&mut self) -> Option<(St, f64)> {
        let (s, v) = self.s.get_f64(&[0], 1);
        Some((s.into(), v[0]))
    }
}

/// An FMI 3.0 Model Exchange instance (`fmi3InstantiateModelExchange`),
/// stepped by the host's solver.
pub struct Fmi3Me {
    pub s: f3::Slave3,
    nx: usize,
    nz: usize,
    next_event: Option<f64>,
}

impl Fmi3Raw for Fmi3Me {
    fn s3(&mut self) -> &mut f3::Slave3 {
        &mut self.s
    }
}

impl Host for Fmi3Me {
    const VERSION: Version = Version::Fmi3;
    const KIND: Kind = Kind::ModelExchange;
    const LABEL: &'static str = "FMI 3.0 Model Exchange";
    const INSTANTIATED: &'static str = "Instantiated";
    const INIT_MODE: &'static str = "Initialization Mode";
    const TERMINATED: &'static str = "Terminated";
    const AFTER_ERROR: &'static str = "Terminated";
    const PREFIX: &'static str = "fmi3";

    fn instantiate_with(fmu: &Fmu, o: &Opts) -> Option<Self> {
        let f = v3(fmu);
        let mut opts = f3::Options::new(f, "x");
        opts.name = o.name.clone();
        opts.logging_on = o.logging_on;
        f.instantiate_me_with(&opts).map(|s| Fmi3Me {
            s,
            nx: fmu.state_names.len(),
            nz: fmu.event_indicators,
            next_event: None,
        })
    }
    common_fmi3!();
    fn begin_steps(&mut self) -> St {
        self.event_iteration()
    }
    fn event_mode(&mut self) -> Option<St> {
        Some(self.enter_event_mode())
    }
    fn step(&mut self, t: f64, h: f64) -> St {
        self.solver_step(t, h)
    }
    fn time(&mut self) -> Option<(St, f64)> {
        let (s, v) = self.s.get_f64(&[0], 1);
        Some((s.into(), v[0]))
    }
}

macro_rules! raw3 {
    ($self:ident . $f:ident ( $($arg:expr),* )) => {{
        let (bd, inst) = ($self.s.binding(), $self.s.instance());
        // SAFETY: a live instance; every pointer argument points to a live
        // buffer of the length passed beside it.
        St::from(f3::St::from(unsafe { bd.$f(inst $(, $arg)*) }))
    }};
}

impl MeHost for Fmi3Me {
    fn nx(&self) -> usize {
        self.nx
    }
    fn nz(&self) -> usize {
        self.nz
    }
    fn set_time(&mut self, t: f64) -> St {
        raw3!(self.fmi3SetTime(t))
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> St {
        raw3!(self.fmi3SetContinuousStates(x.as_ptr(), x.len()))
    }
    fn get_continuous_states(&mut self, x: &mut [f64]) -> St {
        raw3!(self.fmi3GetContinuousStates(x.as_mut_ptr(), x.len()))
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> St {
        raw3!(self.fmi3GetContinuousStateDerivatives(dx.as_mut_ptr(), dx.len()))
    }
    fn get_event_indicators(&mut self, z: &mut [f64]) -> St {
        raw3!(self.fmi3GetEventIndicators(z.as_mut_ptr(), z.len()))
    }
    fn get_nominals(&mut self, x: &mut [f64]) -> St {
        raw3!(self.fmi3GetNominalsOfContinuousStates(x.as_mut_ptr(), x.len()))
    }
    fn get_directional_derivative(
        &mut self,
        unknown: &[u32],
        known: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> St {
        raw3!(self.fmi3GetDirectionalDerivative(
            unknown.as_ptr(),
            unknown.len(),
            known.as_ptr(),
            known.len(),
            seed.as_ptr(),
            seed.len(),
            out.as_mut_ptr(),
            out.len()
        ))
    }
    fn enter_event_mode(&mut self) -> St {
        raw3!(self.fmi3EnterEventMode())
    }
    fn enter_continuous_time_mode(&mut self) -> St {
        raw3!(self.fmi3EnterContinuousTimeMode())
    }
    fn new_discrete_states(&mut self) -> (St, bool, Option<f64>) {
        let (mut again, mut term, mut nom, mut val, mut def, mut next) =
            (true, true, true, true, true, f64::NAN);
        let st = raw3!(self.fmi3UpdateDiscreteStates(
            &mut again, &mut term, &mut nom, &mut val, &mut def, &mut next
        ));
        (st, again, def.then_some(next))
    }
    fn completed_integrator_step(&mut self) -> (St, bool) {
        let (mut enter, mut term) = (true, true);
        let st = raw3!(self.fmi3CompletedIntegratorStep(true, &mut enter, &mut term));
        (st, enter)
    }
    fn next_event_time(&self) -> Option<f64> {
        self.next_event
    }
    fn set_next_event_time(&mut self, t: Option<f64>) {
        self.next_event = t;
    }
}
