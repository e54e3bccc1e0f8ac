//! SSP 1.0 system descriptions: writing the two closed loops as `.ssp`
//! archives and reading an `.ssp` back into a [`System`] for the master.
//!
//! Choices, so that one file drives every tool here:
//! - One flat `ssd:System` with two `ssd:Component`s (`plant`,
//!   `controller`) of type `application/x-fmu-sharedlibrary`, their FMUs
//!   stored in the archive as `resources/<modelIdentifier>.fmu`.
//! - Every connected variable is declared as an `ssd:Connector` (kind,
//!   `ssc:Real`); fmpy's `simulate_ssp` only moves declared connectors.
//! - Every `ssd:Connection` names `startElement`/`startConnector` and
//!   `endElement`/`endConnector` (libcosim needs `endElement`).
//! - Parameters are inline `ssd:ParameterValues` holding one
//!   `ssv:ParameterSet` per component, parameter names being the FMU's own
//!   variable names (no prefix), typed `ssv:Real`/`ssv:Integer`/`ssv:Boolean`.
//! - `ssd:DefaultExperiment` carries start and stop time; the step is the
//!   master's choice (1 ms by default) and is not written.
//! - Components are listed controller first: the order is the Gauss-Seidel
//!   order of [`crate::master`] (controller doStep(t) from the plant outputs
//!   at t, then plant doStep(t) with the fresh command).

use std::io::{Read, Write};
use std::path::{Path, PathBuf};

use quick_xml::events::Event;
use quick_xml::Reader;

pub mod loops;

use crate::master::{Component, Connection, Parameter, System};

/// Typed value of an SSP parameter binding.
#[derive(Debug, Clone, PartialEq)]
pub enum SspValue {
    Real(f64),
    Integer(i32),
    Boolean(bool),
}

impl SspValue {
    fn tag(&self) -> &'static str {
        match self {
            SspValue::Real(_) => "Real",
            SspValue::Integer(_) => "Integer",
            SspValue::Boolean(_) => "Boolean",
        }
    }
    fn text(&self) -> String {
        match self {
            // `{:?}` prints the shortest string that reads back exactly.
            SspValue::Real(x) => format!("{x:?}"),
            SspValue::Integer(i) => i.to_string(),
            SspValue::Boolean(b) => b.to_string(),
        }
    }
}

/// Kind of a declared connector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    Input,
    Output,
}

/// One component as written into the SSD.
#[derive(Debug, Clone)]
pub struct SspComponent {
    pub name: String,
    /// The FMU to embed.
    pub fmu: PathBuf,
    /// Declared connectors (name, kind), all Real.
    pub connectors: Vec<(String, Kind)>,
    pub parameters: Vec<(String, SspValue)>,
}

/// A system to write as an `.ssp`.
#[derive(Debug, Clone)]
pub struct SspSystem {
    pub name: String,
    pub components: Vec<SspComponent>,
    /// (start element, start connector, end element, end connector).
    pub connections: Vec<(String, String, String, String)>,
    pub start_time: f64,
    pub stop_time: f64,
}

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn fmu_file_name(p: &Path) -> Result<String, std::io::Error> {
    p.file_name()
        .and_then(|n| n.to_str())
        .map(str::to_owned)
        .ok_or_else(|| std::io::Error::other(format!("bad FMU path {}", p.display())))
}

impl SspSystem {
    /// The `SystemStructure.ssd` text.
    pub fn ssd_xml(&self) -> Result<String, std::io::Error> {
        let mut x = String::new();
        x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        x.push_str(&format!(
            "<ssd:SystemStructureDescription xmlns:ssc=\"http://ssp-standard.org/SSP1/SystemStructureCommon\" \
xmlns:ssd=\"http://ssp-standard.org/SSP1/SystemStructureDescription\" \
xmlns:ssv=\"http://ssp-standard.org/SSP1/SystemStructureParameterValues\" \
version=\"1.0\" name=\"{}\" generationTool=\"afsmc\">\n",
            esc(&self.name)
        ));
        x.push_str(&format!("  <ssd:System name=\"{}\">\n", esc(&self.name)));
        x.push_str("    <ssd:Elements>\n");
        for c in &self.components {
            x.push_str(&format!(
                "      <ssd:Component name=\"{}\" type=\"application/x-fmu-sharedlibrary\" source=\"resources/{}\">\n",
                esc(&c.name),
                esc(&fmu_file_name(&c.fmu)?)
            ));
            if !c.connectors.is_empty() {
                x.push_str("        <ssd:Connectors>\n");
                for (n, k) in &c.connectors {
                    let kind = match k {
                        Kind::Input => "input",
                        Kind::Output => "output",
                    };
                    x.push_str(&format!(
                        "          <ssd:Connector name=\"{}\" kind=\"{kind}\"><ssc:Real/></ssd:Connector>\n",
                        esc(n)
                    ));
                }
                x.push_str("        </ssd:Connectors>\n");
            }
            if !c.parameters.is_empty() {
                x.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
                x.push_str(&format!(
                    "              <ssv:ParameterSet version=\"1.0\" name=\"{}\">\n                <ssv:Parameters>\n",
                    esc(&c.name)
                ));
                for (n, v) in &c.parameters {
                    x.push_str(&format!(
                        "                  <ssv:Parameter name=\"{}\"><ssv:{} value=\"{}\"/></ssv:Parameter>\n",
                        esc(n),
                        v.tag(),
                        v.text()
                    ));
                }
                x.push_str(
                    "                </ssv:Parameters>\n              </ssv:ParameterSet>\n",
                );
                x.push_str("            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
            }
            x.push_str("      </ssd:Component>\n");
        }
        x.push_str("    </ssd:Elements>\n");
        x.push_str("    <ssd:Connections>\n");
        for (se, sc, ee, ec) in &self.connections {
            x.push_str(&format!(
                "      <ssd:Connection startElement=\"{}\" startConnector=\"{}\" endElement=\"{}\" endConnector=\"{}\"/>\n",
                esc(se),
                esc(sc),
                esc(ee),
                esc(ec)
            ));
        }
        x.push_str("    </ssd:Connections>\n");
        x.push_str("  </ssd:System>\n");
        x.push_str(&format!(
            "  <ssd:DefaultExperiment startTime=\"{:?}\" stopTime=\"{:?}\"/>\n",
            self.start_time, self.stop_time
        ));
        x.push_str("</ssd:SystemStructureDescription>\n");
        Ok(x)
    }

    /// Writes the `.ssp` archive: `SystemStructure.ssd` and the FMUs under
    /// `resources/`.
    pub fn write(&self, path: &Path) -> Result<(), std::io::Error> {
        if let Some(dir) = path.parent() {
            std::fs::create_dir_all(dir)?;
        }
        let ssd = self.ssd_xml()?;
        let file = std::fs::File::create(path)?;
        let mut zip = zip::ZipWriter::new(file);
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        zip.start_file("SystemStructure.ssd", opts)
            .map_err(std::io::Error::other)?;
        zip.write_all(ssd.as_bytes())?;
        let mut written: Vec<String> = Vec::new();
        for c in &self.components {
            let name = fmu_file_name(&c.fmu)?;
            if written.contains(&name) {
                continue;
            }
            let bytes = std::fs::read(&c.fmu)?;
            // FMUs are zip archives already: store them, don't deflate twice.
            let stored = zip::write::SimpleFileOptions::default()
                .compression_method(zip::CompressionMethod::Stored);
            zip.start_file(format!("resources/{name}"), stored)
                .map_err(std::io::Error::other)?;
            zip.write_all(&bytes)?;
            written.push(name);
        }
        zip.finish().map_err(std::io::Error::other)?;
        Ok(())
    }
}

/// An `.ssp` read back: the system for the master, with the FMUs unpacked
/// into a temporary directory that lives as long as this value.
pub struct LoadedSsp {
    pub system: System,
    _dir: tempfile_dir::TempDir,
}

mod tempfile_dir {
    //! A minimal self-deleting directory (the `fmi` crate's tempfile is not
    //! re-exported).
    use std::path::{Path, PathBuf};

    pub struct TempDir(PathBuf);

    impl TempDir {
        pub fn new(prefix: &str) -> std::io::Result<Self> {
            use std::sync::atomic::{AtomicU64, Ordering};
            static COUNTER: AtomicU64 = AtomicU64::new(0);
            let n = COUNTER.fetch_add(1, Ordering::Relaxed);
            let nanos = std::time::SystemTime::now()
                .duration_since(std::time::UNIX_EPOCH)
                .map(|d| d.subsec_nanos())
                .unwrap_or(0);
            let p =
                std::env::temp_dir().join(format!("{prefix}-{}-{n}-{nanos}", std::process::id()));
            std::fs::create_dir_all(&p)?;
            Ok(Self(p))
        }
        pub fn path(&self) -> &Path {
            &self.0
        }
    }

    impl Drop for TempDir {
        fn drop(&mut self) {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}

fn attr(e: &quick_xml::events::BytesStart, key: &str) -> Result<Option<String>, std::io::Error> {
    for a in e.attributes() {
        let a = a.map_err(std::io::Error::other)?;
        if a.key.local_name().as_ref() == key.as_bytes() {
            let v = a.unescape_value().map_err(std::io::Error::other)?;
            return Ok(Some(v.into_owned()));
        }
    }
    Ok(None)
}

fn need(e: &quick_xml::events::BytesStart, key: &str) -> Result<String, std::io::Error> {
    attr(e, key)?.ok_or_else(|| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "SSD: <{}> lacks {key}",
                String::from_utf8_lossy(e.local_name().as_ref())
            ),
        )
    })
}

/// Parses a `SystemStructure.ssd`. FMU paths are `source` attributes,
/// resolved against `base` (the unpacked archive). Only what this project
/// writes is understood: one flat system, inline parameter values.
pub fn parse_ssd(xml: &str, base: &Path) -> Result<System, std::io::Error> {
    let mut reader = Reader::from_str(xml);
    reader.config_mut().trim_text(true);
    let mut sys = System::default();
    let mut current: Option<String> = None;
    let mut param: Option<String> = None;
    let mut depth_system = 0usize;
    loop {
        let ev = reader.read_event().map_err(std::io::Error::other)?;
        let (e, is_empty) = match &ev {
            Event::Start(e) => (e.clone(), false),
            Event::Empty(e) => (e.clone(), true),
            Event::End(e) => {
                match e.local_name().as_ref() {
                    b"Component" => current = None,
                    b"Parameter" => param = None,
                    b"System" => depth_system -= 1,
                    _ => {}
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        match e.local_name().as_ref() {
            b"SystemStructureDescription" => {
                sys.name = attr(&e, "name")?.unwrap_or_default();
            }
            b"System" => {
                depth_system += 1;
                if depth_system > 1 {
                    return Err(std::io::Error::other(
                        "SSD: nested systems are not supported",
                    ));
                }
            }
            b"Component" => {
                let name = need(&e, "name")?;
                let source = need(&e, "source")?;
                sys.components.push(Component {
                    name: name.clone(),
                    fmu: base.join(source),
                });
                if !is_empty {
                    current = Some(name);
                }
            }
            b"Connection" => {
                sys.connections.push(Connection {
                    from_component: need(&e, "startElement")?,
                    from_var: need(&e, "startConnector")?,
                    to_component: need(&e, "endElement")?,
                    to_var: need(&e, "endConnector")?,
                });
            }
            b"ParameterBinding" if attr(&e, "source")?.is_some() => {
                return Err(std::io::Error::other(
                    "SSD: parameter bindings from external .ssv files are not supported",
                ));
            }
            b"Parameter" if !is_empty => {
                param = Some(need(&e, "name")?);
            }
            b"Real" | b"Integer" | b"Boolean" => {
                if let (Some(comp), Some(p)) = (&current, &param) {
                    sys.set_parameter(Parameter {
                        component: comp.clone(),
                        variable: p.clone(),
                        value: need(&e, "value")?,
                    });
                }
            }
            b"DefaultExperiment" => {
                let num = |k: &str| -> Result<Option<f64>, std::io::Error> {
                    attr(&e, k)?
                        .map(|s| s.parse::<f64>().map_err(std::io::Error::other))
                        .transpose()
                };
                sys.start_time = num("startTime")?;
                sys.stop_time = num("stopTime")?;
            }
            _ => {}
        }
    }
    if sys.components.is_empty() {
        return Err(std::io::Error::other("SSD: no components"));
    }
    Ok(sys)
}

/// Unpacks `ssp` and parses its `SystemStructure.ssd`.
pub fn load(ssp: &Path) -> Result<LoadedSsp, std::io::Error> {
    let dir = tempfile_dir::TempDir::new("afsmc-ssp")?;
    let file = std::fs::File::open(ssp)?;
    let mut zip = zip::ZipArchive::new(file).map_err(std::io::Error::other)?;
    let mut xml = String::new();
    zip.by_name("SystemStructure.ssd")
        .map_err(std::io::Error::other)?
        .read_to_string(&mut xml)?;
    zip.extract(dir.path()).map_err(std::io::Error::other)?;
    let system = parse_ssd(&xml, dir.path())?;
    Ok(LoadedSsp { system, _dir: dir })
}

#[cfg(test)]
mod tests {
    use super::loops::{self, LoopKind};
    use super::*;

    #[test]
    fn written_ssd_parses_back_to_the_same_system() {
        let extra = [
            ("controller", "alpha[1]", SspValue::Real(5.25)),
            ("plant", "dist_profile", SspValue::Integer(2)),
            ("plant", "actuation", SspValue::Integer(2)),
        ];
        let s = loops::system(
            LoopKind::Torque,
            Path::new("/x/ArmPlant.fmu"),
            Path::new("/x/TorqueAfsmcController.fmu"),
            12.5,
            &extra,
        );
        let xml = s.ssd_xml().unwrap();
        let sys = parse_ssd(&xml, Path::new("/base")).unwrap();
        assert_eq!(sys.name, "TorqueLoop");
        let names: Vec<_> = sys.components.iter().map(|c| c.name.as_str()).collect();
        assert_eq!(names, ["controller", "plant"]);
        assert_eq!(
            sys.components[1].fmu,
            Path::new("/base/resources/ArmPlant.fmu")
        );
        assert_eq!(sys.connections.len(), 9);
        assert!(sys
            .connections
            .iter()
            .any(|c| c.from_component == "controller"
                && c.from_var == "tau[3]"
                && c.to_component == "plant"
                && c.to_var == "tau[3]"));
        assert_eq!(sys.parameter("controller", "alpha[1]"), Some("5.25"));
        assert_eq!(sys.parameter("plant", "dist_profile"), Some("2"));
        // The extra binding replaced the loop's own, not duplicated it.
        assert_eq!(sys.parameter("plant", "actuation"), Some("2"));
        assert_eq!(
            sys.parameters
                .iter()
                .filter(|p| p.variable == "actuation")
                .count(),
            1
        );
        assert_eq!(sys.stop_time, Some(12.5));
        // libcosim needs endElement on every connection.
        assert_eq!(xml.matches("<ssd:Connection ").count(), 9);
        assert_eq!(xml.matches("endElement=").count(), 9);
    }

    #[test]
    fn fmi3_loops_connect_whole_arrays() {
        let s = loops::system_wired(
            LoopKind::Voltage,
            Path::new("/x/fmi3/ArmPlant.fmu"),
            Path::new("/x/fmi3/AfsmcController.fmu"),
            10.0,
            &[],
            loops::Wiring::Arrays,
        );
        let xml = s.ssd_xml().unwrap();
        assert!(xml.contains(
            r#"<ssd:Connection startElement="plant" startConnector="q" endElement="controller" endConnector="q"/>"#
        ));
        assert!(
            xml.contains(r#"<ssd:Connector name="u" kind="output"><ssc:Real/></ssd:Connector>"#)
        );
        let sys = parse_ssd(&xml, Path::new("/base")).unwrap();
        assert_eq!(sys.name, "AfsmcLoop");
        let c: Vec<(&str, &str)> = sys
            .connections
            .iter()
            .map(|c| (c.from_var.as_str(), c.to_var.as_str()))
            .collect();
        assert_eq!(c, [("X", "X"), ("q", "q"), ("I", "I"), ("u", "u")]);
        assert_eq!(sys.parameter("plant", "actuation"), Some("1"));
    }

    #[test]
    fn voltage_loop_wires_x_q_i_and_u() {
        let c = loops::connections(LoopKind::Voltage);
        assert_eq!(c.len(), 12);
        for v in ["X[1]", "q[2]", "I[3]"] {
            assert!(c
                .iter()
                .any(|x| x.0 == "plant" && x.1 == v && x.2 == "controller"));
        }
        assert!(c
            .iter()
            .any(|x| x.0 == "controller" && x.1 == "u[2]" && x.3 == "u[2]"));
    }

    #[test]
    fn unsupported_ssd_features_are_refused() {
        let nested = r#"<ssd:SystemStructureDescription xmlns:ssd="x" name="n"><ssd:System name="a">
            <ssd:Elements><ssd:System name="b"/></ssd:Elements></ssd:System></ssd:SystemStructureDescription>"#;
        assert!(parse_ssd(nested, Path::new(".")).is_err());
        let ssv = r#"<ssd:SystemStructureDescription xmlns:ssd="x" name="n"><ssd:System name="a"><ssd:Elements>
            <ssd:Component name="c" source="resources/A.fmu"><ssd:ParameterBindings>
            <ssd:ParameterBinding source="p.ssv"/></ssd:ParameterBindings></ssd:Component>
            </ssd:Elements></ssd:System></ssd:SystemStructureDescription>"#;
        assert!(parse_ssd(ssv, Path::new(".")).is_err());
    }
}
