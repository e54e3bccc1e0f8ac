//! The FMI 2.0 hosts: Co-Simulation and Model Exchange instances of the
//! archives `build/<Id>.fmu`, through `tests/fmu_common` (the `fmi`
//! crate's import and raw binding `fmi::fmi2::binding`).

use super::{Fmu, Host, Kind, MeHost, Opts, Rec, St, StatePtr, Ty, Var, Version};
use crate::fmu_common as f2;
use fmi::fmi2::binding as b;

/// The archive, loaded by `tests/fmu_common`, its variables read from the
/// packaged XML.
pub fn load(name: &str) -> Fmu {
    let f = f2::Fmu::load(name);
    let doc = roxmltree::Document::parse(&f.xml).expect("modelDescription.xml");
    let root = doc.root_element();
    let declares_me = root.children().any(|n| n.has_tag_name("ModelExchange"));
    let svs: Vec<roxmltree::Node> = root
        .children()
        .find(|n| n.has_tag_name("ModelVariables"))
        .expect("<ModelVariables>")
        .children()
        .filter(|n| n.has_tag_name("ScalarVariable"))
        .collect();
    // The 1-based indices of the states: each `derivative` attribute.
    let states: Vec<usize> = svs
        .iter()
        .filter_map(|n| {
            n.children()
                .find(|c| c.has_tag_name("Real"))
                .and_then(|r| r.attribute("derivative"))
                .map(|d| d.parse().expect("derivative index"))
        })
        .collect();
    let num = |s: Option<&str>| s.map(|x| x.trim().parse::<f64>().expect("number"));
    let vars: Vec<Var> = svs
        .iter()
        .enumerate()
        .map(|(i, n)| {
            let t = n
                .children()
                .find(|c| c.is_element())
                .expect("a type element");
            let ty = match t.tag_name().name() {
                "Real" => Ty::Float,
                "Integer" => Ty::Int,
                _ => Ty::Other,
            };
            let causality = n.attribute("causality").unwrap_or("local").to_owned();
            let variability = n
                .attribute("variability")
                .unwrap_or("continuous")
                .to_owned();
            Var {
                ty,
                name: n.attribute("name").expect("name").to_owned(),
                vr: n
                    .attribute("valueReference")
                    .expect("valueReference")
                    .parse()
                    .expect("vr"),
                causality,
                variability,
                initial: n.attribute("initial").map(str::to_owned),
                description: n.attribute("description").unwrap_or("").to_owned(),
                start: num(t.attribute("start")).into_iter().collect(),
                min: num(t.attribute("min")),
                max: num(t.attribute("max")),
                len: 1,
                is_state: states.contains(&(i + 1)),
            }
        })
        .collect();
    // The state vector's order: <Derivatives>' unknowns, each the
    // derivative of the variable its `derivative` attribute names.
    let mut state_vrs = Vec::new();
    let mut state_names = Vec::new();
    let mut derivative_vrs = Vec::new();
    let derivatives = root
        .children()
        .find(|n| n.has_tag_name("ModelStructure"))
        .and_then(|m| m.children().find(|n| n.has_tag_name("Derivatives")));
    for u in derivatives
        .iter()
        .flat_map(|d| d.children().filter(|n| n.has_tag_name("Unknown")))
    {
        let i: usize = u.attribute("index").expect("index").parse().expect("index");
        let d: &Var = &vars[i - 1];
        let si: usize = svs[i - 1]
            .children()
            .find(|c| c.has_tag_name("Real"))
            .and_then(|r| r.attribute("derivative"))
            .expect("a derivative names its state")
            .parse()
            .expect("index");
        derivative_vrs.push(d.vr);
        state_vrs.push(vars[si - 1].vr);
        state_names.push(vars[si - 1].name.clone());
    }
    Fmu {
        name: name.to_owned(),
        version: Version::Fmi2,
        vars,
        declares_me,
        state_vrs,
        state_names,
        derivative_vrs,
        event_indicators: root
            .attribute("numberOfEventIndicators")
            .map_or(0, |n| n.parse().expect("numberOfEventIndicators")),
        v2: Some(f),
        v3: None,
    }
}

fn v2(fmu: &Fmu) -> &f2::Fmu {
    fmu.v2.as_ref().expect("an FMI 2.0 archive")
}

fn instantiate(fmu: &Fmu, o: &Opts, ty: b::fmi2Type) -> Option<f2::Slave> {
    let f = v2(fmu);
    let mut opts = f2::Options::new(f, "x");
    opts.name = o.name.clone();
    opts.fmu_type = ty;
    opts.logging_on = o.logging_on;
    f.instantiate_with(&opts)
}

fn records(s: &f2::Slave) -> Vec<Rec> {
    s.logs()
        .into_iter()
        .map(|r| Rec {
            status: match r.level {
                log::Level::Info | log::Level::Debug => St::Ok,
                log::Level::Warn => St::Warning,
                log::Level::Trace => St::Discard,
                log::Level::Error => St::Error,
            },
            category: None,
            message: r.message,
        })
        .collect()
}

/// The calls both FMI 2.0 hosts make the same way, on `self.s`.
macro_rules! common_fmi2 {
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
            match St::from(self.s.setup_experiment(tol, start, stop)) {
                St::Ok => self.s.enter_init().into(),
                other => other,
            }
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
            assert_eq!(vrs.len(), n, "FMI 2.0: one value per reference");
            let (s, v) = self.s.get_real(vrs);
            (s.into(), v)
        }
        fn get_f64_into(&mut self, vrs: &[u32], out: &mut [f64]) -> St {
            assert_eq!(vrs.len(), out.len(), "FMI 2.0: one value per reference");
            // SAFETY: `out` has one slot per value reference.
            St::from(f2::St::from(unsafe {
                self.s.binding().fmi2GetReal(
                    self.s.component(),
                    vrs.as_ptr(),
                    vrs.len(),
                    out.as_mut_ptr(),
                )
            }))
        }
        fn set_f64(&mut self, vrs: &[u32], v: &[f64]) -> St {
            if vrs.len() != v.len() {
                panic!("FMI 2.0: one value per reference");
            }
            self.s.set_real(vrs, v).into()
        }
        fn get_i32(&mut self, vrs: &[u32], n: usize) -> (St, Vec<i32>) {
            assert_eq!(vrs.len(), n, "FMI 2.0: one value per reference");
            let (s, v) = self.s.get_integer(vrs);
            (s.into(), v)
        }
        fn set_i32(&mut self, vrs: &[u32], v: &[i32]) -> St {
            self.s.set_integer(vrs, v).into()
        }
        fn get_fmu_state(&mut self) -> (St, StatePtr) {
            let (s, p) = self.s.get_fmu_state();
            (s.into(), StatePtr(p.0))
        }
        fn get_fmu_state_into(&mut self, p: &mut StatePtr) -> St {
            let mut q: b::fmi2FMUstate = p.0;
            // SAFETY: a live instance and a state it handed out.
            let st = St::from(f2::St::from(unsafe {
                self.s.binding().fmi2GetFMUstate(self.s.component(), &mut q)
            }));
            p.0 = q;
            st
        }
        fn set_fmu_state(&mut self, p: StatePtr) -> St {
            self.s.set_fmu_state(f2::StatePtr(p.0)).into()
        }
        fn free_fmu_state(&mut self, p: &mut StatePtr) -> St {
            let mut q = f2::StatePtr(p.0);
            let st = self.s.free_fmu_state(&mut q).into();
            p.0 = q.0;
            st
        }
        fn serialize(&mut self, p: StatePtr) -> (St, Vec<u8>) {
            let (s, v) = self.s.serialize(f2::StatePtr(p.0));
            (s.into(), v)
        }
        fn deserialize(&mut self, bytes: &[u8]) -> (St, StatePtr) {
            let (s, p) = self.s.deserialize(bytes);
            (s.into(), StatePtr(p.0))
        }
    };
}

/// Raw access to the FMI 2.0 instance, for the calls only FMI 2.0 has.
pub trait Fmi2Raw: Host {
    fn s2(&mut self) -> &mut f2::Slave;
}

impl Fmi2Raw for Fmi2Cs {
    fn s2(&mut self) -> &mut f2::Slave {
        &mut self.s
    }
}

impl Fmi2Raw for Fmi2Me {
    fn s2(&mut self) -> &mut f2::Slave {
        &mut self.s
    }
}

// ---------------------------------------------------------- Co-Simulation

/// An FMI 2.0 Co-Simulation instance.
pub struct Fmi2Cs {
    pub s: f2::Slave,
}

impl Host for Fmi2Cs {
    const VERSION: Version = Version::Fmi2;
    const KIND: Kind = Kind::CoSimulation;
    const LABEL: &'static str = "FMI 2.0 Co-Simulation";
    const INSTANTIATED: &'static str = "instantiated";
    const INIT_MODE: &'static str = "Initialization Mode";
    const TERMINATED: &'static str = "terminated";
    const AFTER_ERROR: &'static str = "error";
    const PREFIX: &'static str = "fmi2";

    fn instantiate_with(fmu: &Fmu, o: &Opts) -> Option<Self> {
        instantiate(fmu, o, b::fmi2Type_fmi2CoSimulation).map(|s| Fmi2Cs { s })
    }
    common_fmi2!();
    fn begin_steps(&mut self) -> St {
        St::Ok
    }
    fn event_mode(&mut self) -> Option<St> {
        None
    }
    fn step(&mut self, t: f64, h: f64) -> St {
        self.s.do_step(t, h).into()
    }
    fn time(&mut self) -> Option<(St, f64)> {
        let (s, t) = self
            .s
            .get_real_status(b::fmi2StatusKind_fmi2LastSuccessfulTime);
        Some((s.into(), t))
    }
}

// ---------------------------------------------------------- Model Exchange

/// An FMI 2.0 Model Exchange instance, stepped by the host's solver.
pub struct Fmi2Me {
    pub s: f2::Slave,
    nx: usize,
    nz: usize,
    next_event: Option<f64>,
}

impl Fmi2Me {
    fn raw(&self) -> (&b::Fmi2Binding, b::fmi2Component) {
        (self.s.binding(), self.s.component())
    }
}

impl Host for Fmi2Me {
    const VERSION: Version = Version::Fmi2;
    const KIND: Kind = Kind::ModelExchange;
    const LABEL: &'static str = "FMI 2.0 Model Exchange";
    const INSTANTIATED: &'static str = "instantiated";
    const INIT_MODE: &'static str = "Initialization Mode";
    const TERMINATED: &'static str = "terminated";
    const AFTER_ERROR: &'static str = "error";
    const PREFIX: &'static str = "fmi2";

    fn instantiate_with(fmu: &Fmu, o: &Opts) -> Option<Self> {
        let nx = fmu.vars.iter().filter(|v| v.is_state).count();
        let doc = roxmltree::Document::parse(&v2(fmu).xml).expect("XML");
        let nz = doc
            .root_element()
            .attribute("numberOfEventIndicators")
            .map_or(0, |n| n.parse().expect("numberOfEventIndicators"));
        instantiate(fmu, o, b::fmi2Type_fmi2ModelExchange).map(|s| Fmi2Me {
            s,
            nx,
            nz,
            next_event: None,
        })
    }
    common_fmi2!();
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
        None
    }
}

impl MeHost for Fmi2Me {
    fn nx(&self) -> usize {
        self.nx
    }
    fn nz(&self) -> usize {
        self.nz
    }
    fn set_time(&mut self, t: f64) -> St {
        let (bd, c) = self.raw();
        // SAFETY: a live instance.
        St::from(f2::St::from(unsafe { bd.fmi2SetTime(c, t) }))
    }
    fn set_continuous_states(&mut self, x: &[f64]) -> St {
        let (bd, c) = self.raw();
        // SAFETY: `x` holds the `x.len()` values passed.
        St::from(f2::St::from(unsafe {
            bd.fmi2SetContinuousStates(c, x.as_ptr(), x.len())
        }))
    }
    fn get_continuous_states(&mut self, x: &mut [f64]) -> St {
        let (bd, c) = self.raw();
        // SAFETY: `x` has room for the `x.len()` values asked for.
        St::from(f2::St::from(unsafe {
            bd.fmi2GetContinuousStates(c, x.as_mut_ptr(), x.len())
        }))
    }
    fn get_derivatives(&mut self, dx: &mut [f64]) -> St {
        let (bd, c) = self.raw();
        // SAFETY: as above.
        St::from(f2::St::from(unsafe {
            bd.fmi2GetDerivatives(c, dx.as_mut_ptr(), dx.len())
        }))
    }
    fn get_event_indicators(&mut self, z: &mut [f64]) -> St {
        let (bd, c) = self.raw();
        // SAFETY: as above.
        St::from(f2::St::from(unsafe {
            bd.fmi2GetEventIndicators(c, z.as_mut_ptr(), z.len())
        }))
    }
    fn get_nominals(&mut self, x: &mut [f64]) -> St {
        let (bd, c) = self.raw();
        // SAFETY: as above.
        St::from(f2::St::from(unsafe {
            bd.fmi2GetNominalsOfContinuousStates(c, x.as_mut_ptr(), x.len())
        }))
    }
    fn get_directional_derivative(
        &mut self,
        unknown: &[u32],
        known: &[u32],
        seed: &[f64],
        out: &mut [f64],
    ) -> St {
        assert_eq!(known.len(), seed.len());
        assert_eq!(unknown.len(), out.len());
        let (bd, c) = self.raw();
        // SAFETY: each array has the length passed beside it.
        St::from(f2::St::from(unsafe {
            bd.fmi2GetDirectionalDerivative(
                c,
                unknown.as_ptr(),
                unknown.len(),
                known.as_ptr(),
                known.len(),
                seed.as_ptr(),
                out.as_mut_ptr(),
            )
        }))
    }
    fn enter_event_mode(&mut self) -> St {
        let (bd, c) = self.raw();
        // SAFETY: a live instance.
        St::from(f2::St::from(unsafe { bd.fmi2EnterEventMode(c) }))
    }
    fn enter_continuous_time_mode(&mut self) -> St {
        let (bd, c) = self.raw();
        // SAFETY: a live instance.
        St::from(f2::St::from(unsafe { bd.fmi2EnterContinuousTimeMode(c) }))
    }
    fn new_discrete_states(&mut self) -> (St, bool, Option<f64>) {
        let mut e = b::fmi2EventInfo {
            newDiscreteStatesNeeded: 1,
            terminateSimulation: 1,
            nominalsOfContinuousStatesChanged: 1,
            valuesOfContinuousStatesChanged: 1,
            nextEventTimeDefined: 1,
            nextEventTime: f64::NAN,
        };
        let (bd, c) = self.raw();
        // SAFETY: `e` is a live event-info struct.
        let st = St::from(f2::St::from(unsafe { bd.fmi2NewDiscreteStates(c, &mut e) }));
        let next = (e.nextEventTimeDefined != 0).then_some(e.nextEventTime);
        (st, e.newDiscreteStatesNeeded != 0, next)
    }
    fn completed_integrator_step(&mut self) -> (St, bool) {
        let (mut enter, mut term) = (1, 1);
        let (bd, c) = self.raw();
        // SAFETY: the out-pointers are live locals.
        let st = St::from(f2::St::from(unsafe {
            bd.fmi2CompletedIntegratorStep(c, 1, &mut enter, &mut term)
        }));
        (st, enter != 0)
    }
    fn next_event_time(&self) -> Option<f64> {
        self.next_event
    }
    fn set_next_event_time(&mut self, t: Option<f64>) {
        self.next_event = t;
    }
}
