//! `modelDescription.xml` from the variable table (quick-xml), and the GUID.
//!
//! The GUID is a hash of the interface: SHA-256 of the XML written with an
//! empty guid attribute, formatted as a UUID. Any change of a name, value
//! reference, type, causality, start value, unit, bound, description,
//! capability or dependency changes it. The FMU computes its GUID at
//! instantiation with the same function that writes the packaged XML, so
//! the two cannot disagree. No generation date is written, so that the
//! committed XML is reproducible.

use super::logging::CATEGORIES;
use super::model::ModelInfo;
use super::units::{Unit, BASE_NAMES};
use super::variables::{Causality, Initial, Kind, Table};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, BytesText, Event};
use quick_xml::Writer;
use sha2::{Digest, Sha256};

/// Capability flags of the `<CoSimulation>` element (4_3).
pub const CAPABILITIES: [(&str, &str); 9] = [
    ("needsExecutionTool", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    ("canInterpolateInputs", "false"),
    ("maxOutputDerivativeOrder", "0"),
    ("canRunAsynchronuously", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
];

/// Capability flags of the `<ModelExchange>` element (3_3), for a model
/// with [`ModelInfo::model_exchange`]: the derivatives are analytic
/// (`providesDirectionalDerivative`), and fmi2CompletedIntegratorStep has
/// nothing to do (no step events), so an importer may skip it.
pub const ME_CAPABILITIES: [(&str, &str); 7] = [
    ("needsExecutionTool", "false"),
    ("completedIntegratorStepNotNeeded", "true"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canNotUseMemoryManagementFunctions", "true"),
    ("canGetAndSetFMUstate", "true"),
    ("canSerializeFMUstate", "true"),
    ("providesDirectionalDerivative", "true"),
];

/// An interface element (`<ModelExchange>`, `<CoSimulation>`): the model
/// identifier and the capability flags. Both versions' writers use it.
pub fn interface_element<'a>(
    name: &'a str,
    model_identifier: &'a str,
    capabilities: &[(&'a str, &'a str)],
) -> BytesStart<'a> {
    let mut e = BytesStart::new(name);
    e.push_attribute(("modelIdentifier", model_identifier));
    for &a in capabilities {
        e.push_attribute(a);
    }
    e
}

fn num(v: f64) -> String {
    // Display of f64 is the shortest string that reads back to the same bits.
    format!("{v}")
}

fn write(info: &ModelInfo, table: &Table, guid: &str) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec cannot fail; the expect documents it.
    let mut ev = |e: Event| w.write_event(e).expect("writing XML into memory");
    ev(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let generation_tool = format!(
        "afsmc {} (Rust FMI 2.0 export layer)",
        env!("CARGO_PKG_VERSION")
    );
    let event_indicators = info
        .model_exchange
        .map_or(0, |me| me.event_indicators)
        .to_string();
    // 1-based ScalarVariable index of a name (dependencies, derivative).
    let index_of = |name: &str| {
        table
            .by_name(name)
            .map(|(i, _)| i + 1)
            .expect("dependency exists (Table::lint)")
    };
    ev(Event::Start(
        BytesStart::new("fmiModelDescription").with_attributes([
            ("fmiVersion", "2.0"),
            ("modelName", info.model_name),
            ("guid", guid),
            ("description", info.description),
            ("author", info.author),
            ("version", info.version),
            ("generationTool", generation_tool.as_str()),
            ("variableNamingConvention", "structured"),
            ("numberOfEventIndicators", event_indicators.as_str()),
        ]),
    ));
    if info.model_exchange.is_some() {
        ev(Event::Empty(interface_element(
            "ModelExchange",
            info.model_identifier,
            &ME_CAPABILITIES,
        )));
    }
    ev(Event::Empty(interface_element(
        "CoSimulation",
        info.model_identifier,
        &CAPABILITIES,
    )));

    write_units_categories_experiment(&mut ev, info, table);

    ev(Event::Start(BytesStart::new("ModelVariables")));
    for (i, v) in table.variables.iter().enumerate() {
        let vr = match v.kind {
            Kind::Real => table.reals.iter().position(|&p| p == i),
            Kind::Integer => table.ints.iter().position(|&p| p == i),
        }
        .expect("every variable has a value reference")
        .to_string();
        ev(Event::Comment(BytesText::new(&format!(
            " index {} ",
            i + 1
        ))));
        let mut sv = BytesStart::new("ScalarVariable");
        sv.push_attribute(("name", v.name.as_str()));
        sv.push_attribute(("valueReference", vr.as_str()));
        sv.push_attribute(("description", v.description.as_str()));
        sv.push_attribute(("causality", v.causality.as_str()));
        sv.push_attribute(("variability", v.variability.as_str()));
        if let Some(init) = v.initial {
            // `exact` is the default of parameters; written anyway so that
            // readers need not know the defaults table of 2_2.
            sv.push_attribute(("initial", init.as_str()));
        }
        ev(Event::Start(sv));
        let mut ty = BytesStart::new(match v.kind {
            Kind::Real => "Real",
            Kind::Integer => "Integer",
        });
        let fmt = |x: f64| match v.kind {
            Kind::Real => num(x),
            Kind::Integer => (x as i64).to_string(),
        };
        if let Some(u) = v.unit {
            ty.push_attribute(("unit", u.name));
            if let Some(d) = v.display_unit {
                ty.push_attribute(("displayUnit", d));
            }
        }
        let mut attrs: Vec<(&str, String)> = [
            ("min", v.min),
            ("max", v.max),
            ("nominal", v.nominal),
            ("start", v.start),
        ]
        .into_iter()
        .filter_map(|(k, x)| x.map(|x| (k, fmt(x))))
        .collect();
        if let Some(state) = &v.derivative_of {
            attrs.push(("derivative", index_of(state).to_string()));
        }
        for (k, x) in &attrs {
            ty.push_attribute((*k, x.as_str()));
        }
        ev(Event::Empty(ty));
        ev(Event::End(BytesEnd::new("ScalarVariable")));
    }
    ev(Event::End(BytesEnd::new("ModelVariables")));

    let deps = |names: &[String]| {
        let mut idx: Vec<usize> = names.iter().map(|n| index_of(n)).collect();
        idx.sort_unstable();
        idx.dedup();
        idx.iter()
            .map(usize::to_string)
            .collect::<Vec<_>>()
            .join(" ")
    };
    ev(Event::Start(BytesStart::new("ModelStructure")));
    let outputs: Vec<(usize, String)> = table
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output)
        .map(|(i, v)| (i + 1, deps(&v.output_dependencies)))
        .collect();
    if !outputs.is_empty() {
        ev(Event::Start(BytesStart::new("Outputs")));
        for (i, d) in &outputs {
            let i = i.to_string();
            ev(Event::Empty(BytesStart::new("Unknown").with_attributes([
                ("index", i.as_str()),
                ("dependencies", d.as_str()),
            ])));
        }
        ev(Event::End(BytesEnd::new("Outputs")));
    }
    let derivatives: Vec<(usize, String)> = table
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.derivative_of.is_some())
        .map(|(i, v)| (i + 1, deps(&v.output_dependencies)))
        .collect();
    if !derivatives.is_empty() {
        ev(Event::Start(BytesStart::new("Derivatives")));
        for (i, d) in &derivatives {
            let i = i.to_string();
            ev(Event::Empty(BytesStart::new("Unknown").with_attributes([
                ("index", i.as_str()),
                ("dependencies", d.as_str()),
            ])));
        }
        ev(Event::End(BytesEnd::new("Derivatives")));
    }
    // 2_2: outputs with initial approx/calculated, calculated parameters
    // and the states and derivatives that are calculated, in index order.
    // A state or derivative's initial value depends on every known (no
    // `dependencies` attribute): it is the model's whole initial solution.
    let initial: Vec<(usize, Option<String>)> = table
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            let calculated = matches!(v.initial, Some(Initial::Approx | Initial::Calculated));
            (v.causality == Causality::Output && calculated)
                || v.causality == Causality::CalculatedParameter
                || ((v.state || v.derivative_of.is_some()) && calculated)
        })
        .map(|(i, v)| {
            let all_knowns = v.initial_dependencies.is_none() && v.causality == Causality::Local;
            (
                i + 1,
                (!all_knowns).then(|| deps(v.initial_dependencies.as_deref().unwrap_or(&[]))),
            )
        })
        .collect();
    if !initial.is_empty() {
        ev(Event::Start(BytesStart::new("InitialUnknowns")));
        for (i, d) in &initial {
            let i = i.to_string();
            let mut u = BytesStart::new("Unknown").with_attributes([("index", i.as_str())]);
            if let Some(d) = d {
                u.push_attribute(("dependencies", d.as_str()));
            }
            ev(Event::Empty(u));
        }
        ev(Event::End(BytesEnd::new("InitialUnknowns")));
    }
    ev(Event::End(BytesEnd::new("ModelStructure")));
    ev(Event::End(BytesEnd::new("fmiModelDescription")));
    let mut s = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    s
}

/// What both versions' `modelDescription.xml` write alike between the
/// capability flags and `ModelVariables`: `UnitDefinitions` (in first-use
/// order), `LogCategories` and `DefaultExperiment`. The FMI 3.0 layer
/// (afsmc-fmi3) calls it too.
pub fn write_units_categories_experiment(
    ev: &mut dyn FnMut(Event<'_>),
    info: &ModelInfo,
    table: &Table,
) {
    // Units in first-use order.
    let mut units: Vec<&Unit> = Vec::new();
    for v in &table.variables {
        if let Some(u) = v.unit {
            if !units.iter().any(|w| w.name == u.name) {
                units.push(u);
            }
        }
    }
    if !units.is_empty() {
        ev(Event::Start(BytesStart::new("UnitDefinitions")));
        for u in &units {
            ev(Event::Start(
                BytesStart::new("Unit").with_attributes([("name", u.name)]),
            ));
            let mut b = BytesStart::new("BaseUnit");
            let exps: Vec<(usize, String)> = u
                .exponents
                .iter()
                .enumerate()
                .filter(|(_, e)| **e != 0)
                .map(|(k, e)| (k, e.to_string()))
                .collect();
            for (k, e) in &exps {
                b.push_attribute((BASE_NAMES[*k], e.as_str()));
            }
            ev(Event::Empty(b));
            for d in u.display {
                let (f, o) = (num(d.factor), num(d.offset));
                let mut du = BytesStart::new("DisplayUnit");
                du.push_attribute(("name", d.name));
                du.push_attribute(("factor", f.as_str()));
                if d.offset != 0.0 {
                    du.push_attribute(("offset", o.as_str()));
                }
                ev(Event::Empty(du));
            }
            ev(Event::End(BytesEnd::new("Unit")));
        }
        ev(Event::End(BytesEnd::new("UnitDefinitions")));
    }

    ev(Event::Start(BytesStart::new("LogCategories")));
    for (name, desc) in CATEGORIES {
        ev(Event::Empty(
            BytesStart::new("Category").with_attributes([("name", name), ("description", desc)]),
        ));
    }
    ev(Event::End(BytesEnd::new("LogCategories")));

    let (t0, t1, h) = info.default_experiment;
    let (t0, t1, h) = (num(t0), num(t1), num(h));
    ev(Event::Empty(
        BytesStart::new("DefaultExperiment").with_attributes([
            ("startTime", t0.as_str()),
            ("stopTime", t1.as_str()),
            ("stepSize", h.as_str()),
        ]),
    ));
}

/// The GUID of an interface (see the module docs).
pub fn guid(info: &ModelInfo, table: &Table) -> String {
    let h = Sha256::digest(write(info, table, "").as_bytes());
    let x: String = h.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &x[0..8],
        &x[8..12],
        &x[12..16],
        &x[16..20],
        &x[20..32]
    )
}

/// The complete modelDescription.xml.
pub fn model_description(info: &ModelInfo, table: &Table) -> String {
    write(info, table, &guid(info, table))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units;
    use crate::variables::Variable;

    fn info() -> ModelInfo {
        ModelInfo {
            model_identifier: "Demo",
            model_name: "Demo",
            description: "a <demo> & \"test\"",
            author: "a",
            version: "1",
            default_experiment: (0.0, 10.0, 1e-3),
            documentation: "",
            model_exchange: None,
        }
    }
    fn table() -> Table {
        let mut t = Table::new();
        t.push(Variable::real("u", "voltage").unit(&units::VOLT).input(0.0));
        t.push(
            Variable::real("k", "gain, dimensionless")
                .parameter(2.0)
                .min(0.0),
        );
        t.push(
            Variable::real("y", "output")
                .unit(&units::METRE)
                .output(["u", "k"]),
        );
        t.push(
            Variable::integer("mode", "1 = a, 2 = b")
                .parameter(1.0)
                .min(1.0)
                .max(2.0),
        );
        t
    }

    #[test]
    fn structure_units_and_escaping() {
        let x = model_description(&info(), &table());
        assert!(
            x.contains(r#"description="a &lt;demo&gt; &amp; &quot;test&quot;""#),
            "{x}"
        );
        assert!(
            x.contains(r#"<BaseUnit kg="1" m="2" s="-3" A="-1"/>"#),
            "{x}"
        );
        assert!(
            x.contains(r#"<DisplayUnit name="mV" factor="1000"/>"#),
            "{x}"
        );
        assert!(x.contains(r#"<Unknown index="3" dependencies=""/>"#), "{x}");
        assert!(
            x.contains(r#"<Unknown index="3" dependencies="1 2"/>"#),
            "{x}"
        );
        assert!(x.contains(r#"<Integer min="1" max="2" start="1"/>"#), "{x}");
        assert!(x.contains(r#"stepSize="0.001""#), "{x}");
        // The input has no initial attribute.
        let input = x
            .split("name=\"u\"")
            .nth(1)
            .unwrap()
            .split('>')
            .next()
            .unwrap();
        assert!(!input.contains("initial"), "{input}");
        for (name, _) in CATEGORIES {
            assert!(x.contains(name));
        }
    }

    #[test]
    fn guid_changes_with_any_interface_change() {
        let g = guid(&info(), &table());
        assert_eq!(g.len(), 38);
        assert_eq!(g, guid(&info(), &table()), "deterministic");
        assert!(model_description(&info(), &table()).contains(&format!("guid=\"{g}\"")));
        type Change = Box<dyn Fn(&mut Table)>;
        let changes: Vec<Change> = vec![
            Box::new(|t| t.variables[3].name = "mode2".into()),
            Box::new(|t| t.variables[1].start = Some(2.5)),
            Box::new(|t| t.variables[1].max = Some(9.0)),
            Box::new(|t| t.variables[2].unit = Some(&units::RAD)),
            Box::new(|t| t.variables[2].initial_dependencies = Some(vec!["u".into()])),
            Box::new(|t| t.variables[3].description = "1 = a, 2 = c".into()),
            Box::new(|t| {
                t.push(Variable::real("z", "dimensionless").parameter(0.0));
            }),
        ];
        for (k, change) in changes.iter().enumerate() {
            let mut t = table();
            change(&mut t);
            assert_ne!(guid(&info(), &t), g, "change {k}");
        }
        let mut i = info();
        i.model_identifier = "Other";
        assert_ne!(guid(&i, &table()), g);
    }
}
