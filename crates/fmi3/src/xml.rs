//! `modelDescription.xml` of FMI 3.0 (3.0.2, 2_4 and 4_4) from the FMI 2.0
//! variable table through [`Layout`], and the instantiation token.
//!
//! The token is derived like the FMI 2.0 GUID (`afsmc_fmi2::xml::guid`):
//! SHA-256 of this XML written with an empty `instantiationToken`,
//! formatted as a UUID in braces, so any change of the FMI 3.0 interface
//! changes it, and the FMI 2.0 and 3.0 FMUs of one model have different
//! tokens (their XMLs differ). Units, log categories and the default
//! experiment are the FMI 2.0 layer's, written once there.

use crate::layout::{Layout, TIME_VR};
use afsmc_fmi2::variables::{Causality, Initial, Kind, Variable};
use afsmc_fmi2::{xml, ModelInfo, Table};
use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;
use sha2::{Digest, Sha256};

/// Capability flags of the `<CoSimulation>` element (4_4), besides
/// `modelIdentifier`. Event mode, intermediate update, early return,
/// directional and adjoint derivatives are not provided.
pub const CAPABILITIES: [(&str, &str); 14] = [
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canGetAndSetFMUState", "true"),
    ("canSerializeFMUState", "true"),
    ("providesDirectionalDerivatives", "false"),
    ("providesAdjointDerivatives", "false"),
    ("providesPerElementDependencies", "false"),
    ("canHandleVariableCommunicationStepSize", "true"),
    ("maxOutputDerivativeOrder", "0"),
    ("providesIntermediateUpdate", "false"),
    ("mightReturnEarlyFromDoStep", "false"),
    ("canReturnEarlyAfterIntermediateUpdate", "false"),
    ("hasEventMode", "false"),
    ("providesEvaluateDiscreteStates", "false"),
];

/// Capability flags of the `<ModelExchange>` element (3_4), for a model
/// with [`ModelInfo::model_exchange`]: analytic directional derivatives,
/// nothing for fmi3CompletedIntegratorStep to do (no step events).
pub const ME_CAPABILITIES: [(&str, &str); 9] = [
    ("needsExecutionTool", "false"),
    ("canBeInstantiatedOnlyOncePerProcess", "false"),
    ("canGetAndSetFMUState", "true"),
    ("canSerializeFMUState", "true"),
    ("providesDirectionalDerivatives", "true"),
    ("providesAdjointDerivatives", "false"),
    ("providesPerElementDependencies", "false"),
    ("needsCompletedIntegratorStep", "false"),
    ("providesEvaluateDiscreteStates", "false"),
];

fn num(v: f64) -> String {
    // Display of f64 is the shortest string that reads back to the same bits.
    format!("{v}")
}

fn write(info: &ModelInfo, table: &Table, layout: &Layout, token: &str) -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    // Writing into a Vec cannot fail; the expect documents it.
    let mut ev = |e: Event| w.write_event(e).expect("writing XML into memory");
    ev(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)));
    let generation_tool = format!(
        "afsmc {} (Rust FMI 3.0 export layer)",
        env!("CARGO_PKG_VERSION")
    );
    ev(Event::Start(
        BytesStart::new("fmiModelDescription").with_attributes([
            ("fmiVersion", "3.0"),
            ("modelName", info.model_name),
            ("instantiationToken", token),
            ("description", info.description),
            ("author", info.author),
            ("version", info.version),
            ("generationTool", generation_tool.as_str()),
            ("variableNamingConvention", "structured"),
        ]),
    ));
    if info.model_exchange.is_some() {
        ev(Event::Empty(xml::interface_element(
            "ModelExchange",
            info.model_identifier,
            &ME_CAPABILITIES,
        )));
    }
    ev(Event::Empty(xml::interface_element(
        "CoSimulation",
        info.model_identifier,
        &CAPABILITIES,
    )));

    // As in the FMI 2.0 XML, from the same code.
    xml::write_units_categories_experiment(&mut ev, info, table);

    ev(Event::Start(BytesStart::new("ModelVariables")));
    let time_vr = TIME_VR.to_string();
    ev(Event::Empty(BytesStart::new("Float64").with_attributes([
        ("name", "time"),
        ("valueReference", time_vr.as_str()),
        ("description", "Simulation time"),
        ("causality", "independent"),
        ("variability", "continuous"),
    ])));
    for v in &layout.vars {
        let row = layout.row(table, v);
        let vr = v.vr.to_string();
        let mut e = BytesStart::new(match row.kind {
            Kind::Real => "Float64",
            Kind::Integer => "Int32",
        });
        e.push_attribute(("name", v.name.as_str()));
        e.push_attribute(("valueReference", vr.as_str()));
        e.push_attribute(("description", v.description.as_str()));
        e.push_attribute(("causality", row.causality.as_str()));
        e.push_attribute(("variability", row.variability.as_str()));
        if let Some(init) = row.initial {
            e.push_attribute(("initial", init.as_str()));
        }
        if let Some(u) = row.unit {
            e.push_attribute(("unit", u.name));
            if let Some(d) = row.display_unit {
                e.push_attribute(("displayUnit", d));
            }
        }
        let fmt = |x: f64| match row.kind {
            Kind::Real => num(x),
            Kind::Integer => (x as i64).to_string(),
        };
        let start = row.start.map(|_| {
            v.rows
                .iter()
                .map(|&r| fmt(table.variables[r].start.expect("same_but_start")))
                .collect::<Vec<_>>()
                .join(" ")
        });
        let derivative = row.derivative_of.as_deref().map(|state| {
            layout
                .holding(table, state)
                .expect("a derivative's state exists (Table::lint)")
                .vr
                .to_string()
        });
        let attrs: Vec<(&str, String)> = [
            ("min", row.min.map(fmt)),
            ("max", row.max.map(fmt)),
            ("nominal", row.nominal.map(fmt)),
            ("start", start),
            ("derivative", derivative),
        ]
        .into_iter()
        .filter_map(|(k, x)| x.map(|x| (k, x)))
        .collect();
        for (k, x) in &attrs {
            e.push_attribute((*k, x.as_str()));
        }
        match v.dimension {
            Some(n) => {
                let tag = String::from_utf8_lossy(e.name().as_ref()).into_owned();
                ev(Event::Start(e));
                let n = n.to_string();
                ev(Event::Empty(
                    BytesStart::new("Dimension").with_attributes([("start", n.as_str())]),
                ));
                ev(Event::End(BytesEnd::new(tag)));
            }
            None => ev(Event::Empty(e)),
        }
    }
    ev(Event::End(BytesEnd::new("ModelVariables")));

    // The variables any element of `v` depends on, by `which` of its rows'
    // dependency lists.
    let deps = |v: &crate::layout::Var3, which: fn(&Variable) -> &[String]| {
        let mut vrs: Vec<u32> = v
            .rows
            .iter()
            .flat_map(|&r| which(&table.variables[r]))
            .map(|n| {
                layout
                    .holding(table, n)
                    .expect("dependency exists (Table::lint)")
                    .vr
            })
            .collect();
        vrs.sort_unstable();
        vrs.dedup();
        vrs.iter().map(u32::to_string).collect::<Vec<_>>().join(" ")
    };
    ev(Event::Start(BytesStart::new("ModelStructure")));
    for v in &layout.vars {
        let row = layout.row(table, v);
        if row.causality == Causality::Output {
            let (vr, d) = (v.vr.to_string(), deps(v, |r| &r.output_dependencies));
            ev(Event::Empty(BytesStart::new("Output").with_attributes([
                ("valueReference", vr.as_str()),
                ("dependencies", d.as_str()),
            ])));
        }
    }
    let me = info.model_exchange.is_some();
    // Model Exchange: the state derivatives in state-vector order.
    for v in layout.vars.iter().filter(|_| me) {
        let row = layout.row(table, v);
        if row.derivative_of.is_some() {
            let (vr, d) = (v.vr.to_string(), deps(v, |r| &r.output_dependencies));
            ev(Event::Empty(
                BytesStart::new("ContinuousStateDerivative").with_attributes([
                    ("valueReference", vr.as_str()),
                    ("dependencies", d.as_str()),
                ]),
            ));
        }
    }
    // 2_4: outputs with initial approx/calculated, calculated parameters
    // and (Model Exchange) the calculated states and derivatives, in
    // variable order. A state or derivative depends on every known (no
    // `dependencies`), as in the FMI 2.0 XML.
    for v in &layout.vars {
        let row = layout.row(table, v);
        let calculated = matches!(row.initial, Some(Initial::Approx | Initial::Calculated));
        let continuous = me && (row.state || row.derivative_of.is_some()) && calculated;
        let unknown = (row.causality == Causality::Output && calculated)
            || row.causality == Causality::CalculatedParameter
            || continuous;
        if unknown {
            let vr = v.vr.to_string();
            let mut e = BytesStart::new("InitialUnknown")
                .with_attributes([("valueReference", vr.as_str())]);
            let all_knowns =
                row.causality == Causality::Local && row.initial_dependencies.is_none();
            let d = deps(v, |r| r.initial_dependencies.as_deref().unwrap_or(&[]));
            if !all_knowns {
                e.push_attribute(("dependencies", d.as_str()));
            }
            ev(Event::Empty(e));
        }
    }
    // Model Exchange: the event indicators, in the order of
    // fmi3GetEventIndicators.
    for v in layout.vars.iter().filter(|_| me) {
        if layout.row(table, v).event_indicator {
            let vr = v.vr.to_string();
            ev(Event::Empty(
                BytesStart::new("EventIndicator")
                    .with_attributes([("valueReference", vr.as_str())]),
            ));
        }
    }
    ev(Event::End(BytesEnd::new("ModelStructure")));
    ev(Event::End(BytesEnd::new("fmiModelDescription")));
    let mut s = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    s
}

fn layout_of(table: &Table) -> Layout {
    // The real tables are checked by afsmc-fmus's tests; a table that
    // cannot be laid out is a programming error of the adapter.
    Layout::of(table).unwrap_or_else(|e| panic!("FMI 3.0 layout: {e}"))
}

/// The instantiation token of an interface (see the module docs).
pub fn instantiation_token(info: &ModelInfo, table: &Table) -> String {
    let layout = layout_of(table);
    let h = Sha256::digest(write(info, table, &layout, "").as_bytes());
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

/// The complete FMI 3.0 modelDescription.xml.
pub fn model_description(info: &ModelInfo, table: &Table) -> String {
    let layout = layout_of(table);
    let token = instantiation_token(info, table);
    write(info, table, &layout, &token)
}

#[cfg(test)]
mod tests {
    use super::*;
    use afsmc_fmi2::logging::CATEGORIES;
    use afsmc_fmi2::units;
    use afsmc_fmi2::variables::{indexed, Variable};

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
        t.push3(0, |i| {
            Variable::real(indexed("u", i), format!("voltage, motor {}", i + 1))
                .unit(&units::VOLT)
                .input(0.5 * i as f64)
        });
        t.push(
            Variable::real("k", "gain, dimensionless")
                .parameter(2.0)
                .min(0.0),
        );
        t.push3(4, |i| {
            Variable::real(indexed("y", i), "output")
                .unit(&units::METRE)
                .output([indexed("u", i), "k".into()])
        });
        t.push(
            Variable::integer("mode", "1 = a, 2 = b")
                .parameter(1.0)
                .min(1.0)
                .max(2.0),
        );
        t
    }

    #[test]
    fn arrays_units_structure_and_escaping() {
        let x = model_description(&info(), &table());
        assert!(x.contains(r#"fmiVersion="3.0""#), "{x}");
        assert!(
            x.contains(r#"description="a &lt;demo&gt; &amp; &quot;test&quot;""#),
            "{x}"
        );
        assert!(
            x.contains(r#"<BaseUnit kg="1" m="2" s="-3" A="-1"/>"#),
            "{x}"
        );
        assert!(
            x.contains(r#"<Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous"/>"#),
            "{x}"
        );
        assert!(
            x.contains(r#"<Float64 name="u" valueReference="1" description="voltage, per motor" causality="input" variability="continuous" unit="V" displayUnit="mV" start="0 0.5 1">"#),
            "{x}"
        );
        assert!(x.contains(r#"<Dimension start="3"/>"#), "{x}");
        assert!(x.contains(r#"<Int32 name="mode" valueReference="4" description="1 = a, 2 = b" causality="parameter" variability="fixed" initial="exact" min="1" max="2" start="1"/>"#), "{x}");
        assert!(
            x.contains(r#"<Output valueReference="3" dependencies=""/>"#),
            "{x}"
        );
        assert!(
            x.contains(r#"<InitialUnknown valueReference="3" dependencies="1 2"/>"#),
            "{x}"
        );
        assert!(!x.contains("ModelExchange") && !x.contains("ScheduledExecution"));
        assert!(!x.contains("u[1]"), "no element names in FMI 3.0: {x}");
        for (name, _) in CATEGORIES {
            assert!(x.contains(name));
        }
    }

    #[test]
    fn token_changes_with_any_interface_change_and_differs_from_the_guid() {
        let g = instantiation_token(&info(), &table());
        assert_eq!(g.len(), 38);
        assert_eq!(g, instantiation_token(&info(), &table()), "deterministic");
        assert!(
            model_description(&info(), &table()).contains(&format!("instantiationToken=\"{g}\""))
        );
        assert_ne!(g, afsmc_fmi2::xml::guid(&info(), &table()));
        type Change = Box<dyn Fn(&mut Table)>;
        let changes: Vec<Change> = vec![
            Box::new(|t| t.variables[7].name = "mode2".into()),
            Box::new(|t| t.variables[1].start = Some(2.5)),
            Box::new(|t| t.variables[3].max = Some(9.0)),
            Box::new(|t| t.variables[7].description = "1 = a, 2 = c".into()),
        ];
        for (k, change) in changes.iter().enumerate() {
            let mut t = table();
            change(&mut t);
            assert_ne!(instantiation_token(&info(), &t), g, "change {k}");
        }
    }
}
