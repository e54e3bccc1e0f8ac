//! Structure of each packaged FMU (FMI 2.0.5 sections 2.2, 2.3, 4.3) and
//! what `fmi2Instantiate` accepts and refuses (2.1.5).
//!
//! Every test loads `build/<Name>.fmu` (run `scripts/package.sh` first).

mod fmu_common;

use std::collections::BTreeSet;
use std::ffi::CStr;
use std::process::Command;

use fmi::fmi2::binding as b;
use fmu_common::*;

/// Functions of the common API (2.1) and of the co-simulation API (4.2):
/// a CS FMU must export every one of them (2.3: "all functions ... are
/// present, even if they are only needed for capabilities that the FMU
/// does not support").
const COMMON_AND_CS: [&str; 34] = [
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

/// Model-Exchange-only functions (3.2): an FMU that declares
/// `<ModelExchange>` exports every one; a CS-only FMU has no business
/// exporting them (a master that finds them may try Model Exchange).
const ME_ONLY: [&str; 10] = [
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
];

fn for_each_fmu(mut f: impl FnMut(&Fmu)) {
    for name in FMUS {
        f(&Fmu::load(name));
    }
}

// ------------------------------------------------------------ the archive

fn archive_layout(fmu: &Fmu) {
    let file = std::fs::File::open(&fmu.path).expect("open .fmu");
    let mut zip = zip::ZipArchive::new(file).expect("the .fmu is a zip archive");
    let names: BTreeSet<String> = (0..zip.len())
        .map(|i| zip.by_index(i).expect("entry").name().to_owned())
        .collect();
    let lib = format!("binaries/linux64/{}.so", fmu.model_identifier);
    for required in [
        "modelDescription.xml",
        lib.as_str(),
        "documentation/index.html",
    ] {
        assert!(
            names.contains(required),
            "{}: no `{required}` in {names:?}",
            fmu.name
        );
    }
    // 2.3: the archive's top level holds only these names.
    let allowed_top = [
        "modelDescription.xml",
        "model.png",
        "documentation",
        "licenses",
        "sources",
        "binaries",
        "resources",
        "extra",
    ];
    for n in &names {
        assert!(
            !n.starts_with('/') && !n.contains('\\') && !n.split('/').any(|p| p == ".."),
            "{}: entry `{n}` is not a relative forward-slash path",
            fmu.name
        );
        let top = n.split('/').next().unwrap_or_default();
        assert!(
            allowed_top.contains(&top),
            "{}: unexpected top-level entry `{n}`",
            fmu.name
        );
    }
    // The model identifier names the library and must be a C identifier
    // (4.3.1); the model name is the FMU's public name.
    assert_eq!(fmu.md.modelName, fmu.name);
    assert!(
        fmu.model_identifier
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_')
            && !fmu
                .model_identifier
                .starts_with(|c: char| c.is_ascii_digit()),
        "modelIdentifier `{}` is no C identifier",
        fmu.model_identifier
    );
    let doc = std::fs::read_to_string(fmu.unpacked_dir().join("documentation/index.html"))
        .expect("documentation/index.html readable");
    assert!(
        doc.contains(&fmu.name),
        "{}: documentation does not name the FMU",
        fmu.name
    );
    // The committed copy of the generated XML is what is packaged (stale
    // copies would mislead reviewers; docs/fmi.md, "Interfaces").
    let committed = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("modelDescription")
        .join(&fmu.name)
        .join("modelDescription.xml");
    let text = std::fs::read_to_string(&committed).unwrap_or_else(|e| {
        panic!(
            "{}: no committed XML {}: {e}",
            fmu.name,
            committed.display()
        )
    });
    assert_eq!(
        text,
        fmu.xml,
        "{}: packaged XML differs from {}",
        fmu.name,
        committed.display()
    );
}

afsmc::fmus::for_each_fmu!(per_fmu, archive_layout);

// -------------------------------------------------------- exported symbols

/// The library's defined dynamic symbols, as `nm -D --defined-only` lists
/// them (the dynamic symbol table is what `dlsym` of a master sees).
fn defined_dynamic_symbols(fmu: &Fmu) -> BTreeSet<String> {
    let lib = fmu
        .unpacked_dir()
        .join(format!("binaries/linux64/{}.so", fmu.model_identifier));
    let out = Command::new("nm")
        .args(["-D", "--defined-only", "--format=posix"])
        .arg(&lib)
        .output()
        .expect("run nm (binutils)");
    assert!(
        out.status.success(),
        "nm failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| {
            let mut it = l.split_whitespace();
            let name = it.next()?;
            let kind = it.next()?;
            // Text, data and BSS symbols; not absolute version markers.
            matches!(
                kind,
                "T" | "t" | "D" | "d" | "B" | "b" | "R" | "r" | "W" | "V"
            )
            .then(|| name.split('@').next().unwrap_or(name).to_owned())
        })
        .collect()
}

fn exported_symbols(fmu: &Fmu) {
    let syms = defined_dynamic_symbols(fmu);
    let missing: Vec<_> = COMMON_AND_CS
        .iter()
        .filter(|s| !syms.contains(**s))
        .collect();
    assert!(
        missing.is_empty(),
        "{}: missing FMI functions {missing:?}",
        fmu.name
    );
    let declares_me = fmu.md.modelExchange.is_some();
    let me: Vec<_> = ME_ONLY.iter().filter(|s| syms.contains(**s)).collect();
    if declares_me {
        assert_eq!(
            me.len(),
            ME_ONLY.len(),
            "{}: declares <ModelExchange> but exports only {me:?}",
            fmu.name
        );
    } else {
        assert!(
            me.is_empty(),
            "{}: exports Model-Exchange-only functions {me:?}",
            fmu.name
        );
    }
    // "Nothing else of note": no other fmi2 symbol (a misspelt or prefixed
    // one), and no Rust-mangled or other public symbol beyond the C
    // runtime's bookkeeping (_init, _fini, ...).
    let extra: Vec<_> = syms
        .iter()
        .filter(|s| !COMMON_AND_CS.contains(&s.as_str()))
        .filter(|s| !(declares_me && ME_ONLY.contains(&s.as_str())))
        .filter(|s| !s.starts_with('_') || s.starts_with("_ZN") || s.starts_with("_R"))
        .collect();
    assert!(
        extra.is_empty(),
        "{}: exports more than the FMI functions: {extra:?}",
        fmu.name
    );
}

afsmc::fmus::for_each_fmu!(per_fmu, exported_symbols);

fn version_and_platform(fmu: &Fmu) {
    // SAFETY: both functions take no argument and return a static string.
    let (v, p) = unsafe {
        (
            CStr::from_ptr(fmu.binding.fmi2GetVersion())
                .to_str()
                .expect("UTF-8"),
            CStr::from_ptr(fmu.binding.fmi2GetTypesPlatform())
                .to_str()
                .expect("UTF-8"),
        )
    };
    assert_eq!(v, "2.0", "{}: fmi2GetVersion", fmu.name);
    assert_eq!(p, "default", "{}: fmi2GetTypesPlatform", fmu.name);
    assert!(
        fmu.xml.contains("fmiVersion=\"2.0\""),
        "{}: fmiVersion attribute",
        fmu.name
    );
}

afsmc::fmus::for_each_fmu!(per_fmu, version_and_platform);

// -------------------------------------------------------- model description

fn model_description_rules(fmu: &Fmu) {
    let md = &fmu.md;
    let problems = md.validate();
    assert!(
        problems.is_empty(),
        "{}: fmi-rs ModelDescription::validate() reports:\n{}",
        fmu.name,
        problems
            .iter()
            .map(|p| p.message.clone())
            .collect::<Vec<_>>()
            .join("\n")
    );
    // The plant is Model Exchange as well; the controllers are sampled-data
    // and Co-Simulation only (docs/fmi.md, "Model Exchange").
    assert_eq!(
        md.modelExchange.is_some(),
        fmu.name == "ArmPlant",
        "{}: declares Model Exchange or not",
        fmu.name
    );
    if let Some(me) = &md.modelExchange {
        assert_eq!(me.modelIdentifier, fmu.model_identifier, "{}", fmu.name);
        assert!(
            me.providesDirectionalDerivative
                && me.canGetAndSetFMUstate
                && me.canSerializeFMUstate
                && me.canNotUseMemoryManagementFunctions
                && !me.canBeInstantiatedOnlyOncePerProcess,
            "{}: Model Exchange capabilities",
            fmu.name
        );
    }
    let cs = md.coSimulation.as_ref().expect("CoSimulation");
    assert!(
        cs.canHandleVariableCommunicationStepSize,
        "{}: canHandleVariableCommunicationStepSize",
        fmu.name
    );
    assert!(
        cs.canGetAndSetFMUstate && cs.canSerializeFMUstate,
        "{}: FMU state capabilities",
        fmu.name
    );
    assert!(
        cs.canNotUseMemoryManagementFunctions,
        "{}: canNotUseMemoryManagementFunctions",
        fmu.name
    );
    assert!(
        !cs.canBeInstantiatedOnlyOncePerProcess,
        "{}: must allow many instances",
        fmu.name
    );
    assert!(
        md.defaultExperiment.is_some(),
        "{}: DefaultExperiment",
        fmu.name
    );
    let cats: BTreeSet<&str> = md.logCategories.iter().map(|c| c.name.as_str()).collect();
    for c in [
        "logStatusWarning",
        "logStatusDiscard",
        "logStatusError",
        "logStatusFatal",
        "logAll",
    ] {
        assert!(
            cats.contains(c),
            "{}: no log category {c} in {cats:?}",
            fmu.name
        );
    }

    // 2.2.7: inputs carry no `initial` attribute (read from the XML text:
    // fmi-rs fills in the default of the causality/variability table);
    // they must have a start value.
    let doc = roxmltree::Document::parse(&fmu.xml).expect("XML");
    let mut inputs = 0;
    for sv in doc
        .descendants()
        .filter(|n| n.has_tag_name("ScalarVariable"))
    {
        if sv.attribute("causality") == Some("input") {
            inputs += 1;
            let name = sv.attribute("name").unwrap_or("?");
            assert!(
                sv.attribute("initial").is_none(),
                "{}: input `{name}` has `initial`",
                fmu.name
            );
            let start = sv
                .children()
                .find(|c| c.is_element())
                .and_then(|t| t.attribute("start"));
            assert!(start.is_some(), "{}: input `{name}` has no start", fmu.name);
        }
    }
    assert!(inputs > 0, "{}: no inputs", fmu.name);

    // 2.2.8: Outputs lists exactly the outputs, InitialUnknowns exactly the
    // outputs with initial approx/calculated, the calculated parameters and
    // the calculated states and derivatives; both in increasing index order.
    let index_of = |v: &ScalarVariable| {
        1 + md
            .modelVariables
            .iter()
            .position(|w| std::ptr::eq(v, w))
            .expect("own variable") as u32
    };
    let out_idx: Vec<u32> = md.outputs.iter().map(|u| u.index).collect();
    let mut sorted = out_idx.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(
        out_idx, sorted,
        "{}: Outputs not in strictly increasing index order",
        fmu.name
    );
    let outputs: Vec<u32> = fmu
        .vars()
        .filter(|v| v.causality == Causality::Output)
        .map(index_of)
        .collect();
    assert_eq!(
        out_idx, outputs,
        "{}: Outputs does not list exactly the outputs",
        fmu.name
    );

    let init_idx: Vec<u32> = md.initialUnknowns.iter().map(|u| u.index).collect();
    let mut sorted = init_idx.clone();
    sorted.sort_unstable();
    sorted.dedup();
    assert_eq!(
        init_idx, sorted,
        "{}: InitialUnknowns not in strictly increasing index order",
        fmu.name
    );
    let derivatives: BTreeSet<u32> = md.derivatives.iter().map(|u| u.index).collect();
    let states: BTreeSet<u32> = fmu
        .vars()
        .filter_map(|v| match &v.variableType {
            VariableType::Real {
                derivative: Some(s),
                ..
            } => Some(*s),
            _ => None,
        })
        .collect();
    let expected: Vec<u32> = fmu
        .vars()
        .filter(|v| {
            let i = index_of(v);
            let calculated = v.initial != Some(Initial::Exact);
            (v.causality == Causality::Output && calculated)
                || v.causality == Causality::CalculatedParameter
                || ((derivatives.contains(&i) || states.contains(&i)) && calculated)
        })
        .map(index_of)
        .collect();
    assert_eq!(
        init_idx, expected,
        "{}: InitialUnknowns is not exactly the required set",
        fmu.name
    );

    // docs/fmi.md, "Co-simulation semantics per FMU": sampled-data outputs, no direct feed-through at a
    // communication point (dependencies present and empty). A Model
    // Exchange FMU's outputs depend on its states (2.2.8: the knowns of
    // <Outputs> are the inputs and the states), and on no input but the
    // plant's terminal voltage u_motor (docs/fmi.md, "Model Exchange").
    for u in &md.outputs {
        let v = &md.modelVariables[u.index as usize - 1];
        let deps = u.dependencies.as_deref();
        if md.modelExchange.is_none() {
            assert_eq!(
                deps,
                Some(&[][..]),
                "{}: output `{}` must declare dependencies=\"\"",
                fmu.name,
                v.name
            );
            continue;
        }
        let deps = deps.unwrap_or_else(|| panic!("{}: `{}` has no dependencies", fmu.name, v.name));
        for &d in deps {
            let k = &md.modelVariables[d as usize - 1];
            let input = k.causality == Causality::Input;
            assert!(
                states.contains(&d) || (input && v.name.starts_with("u_motor[")),
                "{}: output `{}` depends on `{}`",
                fmu.name,
                v.name,
                k.name
            );
        }
    }
    // <Derivatives> lists exactly the variables with a `derivative`
    // attribute, and each depends on inputs and states only.
    let with_attribute: BTreeSet<u32> = fmu
        .vars()
        .filter(|v| {
            matches!(
                v.variableType,
                VariableType::Real {
                    derivative: Some(_),
                    ..
                }
            )
        })
        .map(index_of)
        .collect();
    assert_eq!(derivatives, with_attribute, "{}: <Derivatives>", fmu.name);
    for u in &md.derivatives {
        for &d in u.dependencies.as_deref().unwrap_or(&[]) {
            let k = &md.modelVariables[d as usize - 1];
            assert!(
                states.contains(&d) || k.causality == Causality::Input,
                "{}: derivative {} depends on `{}`, neither input nor state",
                fmu.name,
                u.index,
                k.name
            );
        }
    }
    assert_eq!(
        md.modelExchange.is_some(),
        !derivatives.is_empty(),
        "{}: <ModelExchange> with no states, or states without it",
        fmu.name
    );
    if md.modelExchange.is_some() {
        assert!(
            md.numberOfEventIndicators > 0,
            "{}: numberOfEventIndicators",
            fmu.name
        );
    }
}

afsmc::fmus::for_each_fmu!(per_fmu, model_description_rules);

/// The controllers compute their first command from the initial inputs in
/// Initialization Mode (docs/fmi.md, "Co-simulation semantics per FMU"): the command's InitialUnknown
/// depends on inputs.
fn controller_initial_unknowns_depend_on_inputs(fmu: &Fmu, command: &str) {
    let md = &fmu.md;
    let idx = 1 + md
        .modelVariables
        .iter()
        .position(|v| v.name == command)
        .expect("command") as u32;
    let u = md
        .initialUnknowns
        .iter()
        .find(|u| u.index == idx)
        .unwrap_or_else(|| panic!("{}: `{command}` not under InitialUnknowns", fmu.name));
    let deps = u.dependencies.clone().unwrap_or_default();
    assert!(
        deps.iter()
            .any(|&d| md.modelVariables[d as usize - 1].causality == Causality::Input),
        "{}: InitialUnknown `{command}` lists no input among {deps:?}",
        fmu.name
    );
}

#[test]
fn afsmc_initial_command_depends_on_inputs() {
    controller_initial_unknowns_depend_on_inputs(&Fmu::load("AfsmcController"), "u[1]");
}

#[test]
fn torque_initial_command_depends_on_inputs() {
    controller_initial_unknowns_depend_on_inputs(&Fmu::load("TorqueAfsmcController"), "tau[1]");
}

#[test]
fn joint_pid_initial_command_depends_on_inputs() {
    controller_initial_unknowns_depend_on_inputs(&Fmu::load("JointPidController"), "u[1]");
}

#[test]
fn computed_torque_initial_command_depends_on_inputs() {
    controller_initial_unknowns_depend_on_inputs(&Fmu::load("ComputedTorqueController"), "tau[1]");
}

// ---------------------------------------------------------- instantiation

fn instantiate_rules(fmu: &Fmu) {
    let good = Options::new(fmu, "inst");
    assert!(
        fmu.instantiate_with(&good).is_some(),
        "{}: refuses its own GUID",
        fmu.name
    );

    // A wrong GUID: one character changed.
    let mut o = Options::new(fmu, "guid");
    let mut g: Vec<char> = o.guid.chars().collect();
    let k = g.iter().position(|c| c.is_ascii_hexdigit()).unwrap_or(0);
    g[k] = if g[k] == '0' { '1' } else { '0' };
    o.guid = g.into_iter().collect();
    assert!(
        fmu.instantiate_with(&o).is_none(),
        "{}: accepts the wrong GUID {}",
        fmu.name,
        o.guid
    );
    let logs = logs_of(&o.name);
    assert!(
        logs.iter()
            .any(|r| r.level == log::Level::Error && r.message.to_lowercase().contains("guid")),
        "{}: refusing a wrong GUID logs no error naming the GUID: {logs:?}",
        fmu.name
    );

    // Model Exchange exactly when the FMU declares it.
    let mut o = Options::new(fmu, "me");
    o.fmu_type = b::fmi2Type_fmi2ModelExchange;
    let me = fmu.instantiate_with(&o);
    assert_eq!(
        me.is_some(),
        fmu.md.modelExchange.is_some(),
        "{}: a Model Exchange request is {} though <ModelExchange> is {}",
        fmu.name,
        if me.is_some() { "accepted" } else { "refused" },
        if fmu.md.modelExchange.is_some() {
            "declared"
        } else {
            "absent"
        }
    );
    if let Some(s) = me {
        s.free();
    } else {
        assert!(
            logs_of(&o.name)
                .iter()
                .any(|r| r.message.contains("Co-Simulation only")),
            "{}: the refusal does not say why",
            fmu.name
        );
    }

    let mut o = Options::new(fmu, "empty");
    o.name = String::new();
    assert!(
        fmu.instantiate_with(&o).is_none(),
        "{}: accepts an empty instance name",
        fmu.name
    );

    // canNotUseMemoryManagementFunctions: NULL allocate/free are fine.
    let mut o = Options::new(fmu, "nullmem");
    o.null_memory_callbacks = true;
    let mut s = fmu
        .instantiate_with(&o)
        .unwrap_or_else(|| panic!("{}: refuses NULL memory callbacks", fmu.name));
    s.init(0.0);
    assert_eq!(s.do_step(0.0, 1e-3), St::Ok, "{}", s.log_text());
    s.free();

    // Resource locations in the forms real masters send.
    let dir = fmu.unpacked_dir().join("resources");
    let abs = std::path::absolute(&dir).expect("absolute");
    let p = abs.to_str().expect("UTF-8 path").to_owned();
    let escaped = p.replace('%', "%25").replace(' ', "%20");
    // A percent-escape of an ordinary character ('r' = %72) must decode.
    let hexed = escaped.replacen("/resources", "/%72esources", 1);
    let forms = [
        Some(format!("file://{escaped}")),
        Some(format!("file://{escaped}/")),
        Some(format!("file:{escaped}")),
        Some(format!("file:{escaped}/")),
        Some(format!("file://{hexed}/")),
        None,
    ];
    for r in forms {
        let mut o = Options::new(fmu, "res");
        o.resource = r.clone();
        let s = fmu.instantiate_with(&o);
        assert!(
            s.is_some(),
            "{}: refuses resource location {r:?}: {:?}",
            fmu.name,
            logs_of(&o.name)
        );
    }
}

afsmc::fmus::for_each_fmu!(per_fmu, instantiate_rules);

/// The GUID is a hash of the interface: the three FMUs differ.
#[test]
fn guids_differ_between_fmus() {
    let mut seen = BTreeSet::new();
    for_each_fmu(|f| {
        assert!(
            seen.insert(f.md.guid.clone()),
            "{}: GUID {} shared",
            f.name,
            f.md.guid
        );
    });
}
