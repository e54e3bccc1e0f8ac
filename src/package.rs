//! Packaging: the FMU archives (`build/<Id>.fmu`) and the committed
//! `modelDescription/<Id>/modelDescription.xml` files.
//!
//! An archive holds `modelDescription.xml`, `binaries/linux64/<Id>.so` (the
//! cdylib `lib<Id>.so` renamed) and `documentation/index.html` (the model's
//! description and its interface table, generated from the same variable
//! table as the XML).

use crate::fmi::variables::Kind;
use crate::fmi::{xml, FmuModel, ModelInfo, Table};
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

/// One FMU of the project: its model identifier, cargo package and model.
pub struct Fmu {
    pub id: &'static str,
    pub package: &'static str,
    pub info: fn() -> ModelInfo,
    pub table: fn() -> Table,
}

impl Fmu {
    const fn of<M: FmuModel>(id: &'static str, package: &'static str) -> Fmu {
        Fmu {
            id,
            package,
            info: M::info,
            table: M::table,
        }
    }
    pub fn model_description(&self) -> String {
        xml::model_description(&(self.info)(), &(self.table)())
    }
    pub fn guid(&self) -> String {
        xml::guid(&(self.info)(), &(self.table)())
    }
}

/// Every FMU, in packaging order.
pub fn all() -> Vec<Fmu> {
    vec![
        Fmu::of::<crate::fmus::ArmPlant>("ArmPlant", "fmu-arm-plant"),
        Fmu::of::<crate::fmus::AfsmcController>("AfsmcController", "fmu-afsmc-controller"),
        Fmu::of::<crate::fmus::TorqueAfsmcController>(
            "TorqueAfsmcController",
            "fmu-torque-afsmc-controller",
        ),
    ]
}

/// Path of the committed XML of `id` under the repository root.
pub fn committed_xml(root: &Path, id: &str) -> PathBuf {
    root.join("modelDescription")
        .join(id)
        .join("modelDescription.xml")
}

/// Writes every `modelDescription/<Id>/modelDescription.xml`.
pub fn write_model_descriptions(root: &Path) -> std::io::Result<Vec<PathBuf>> {
    let mut written = Vec::new();
    for f in all() {
        let p = committed_xml(root, f.id);
        std::fs::create_dir_all(p.parent().expect("has a parent"))?;
        std::fs::write(&p, f.model_description())?;
        written.push(p);
    }
    Ok(written)
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// documentation/index.html: description and interface table.
pub fn documentation(info: &ModelInfo, table: &Table, guid: &str) -> String {
    let mut h = String::new();
    h.push_str("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">");
    h.push_str(&format!("<title>{}</title>", html_escape(info.model_name)));
    h.push_str("<style>body{font-family:sans-serif;max-width:72em;margin:2em auto}table{border-collapse:collapse}td,th{border:1px solid #999;padding:2px 6px;text-align:left}</style></head><body>\n");
    h.push_str(&format!(
        "<h1>{}</h1>\n<p>{}</p>\n<p>{}</p>\n",
        html_escape(info.model_name),
        html_escape(info.description),
        html_escape(info.documentation)
    ));
    h.push_str(&format!(
        "<p>FMI 2.0 Co-Simulation, model identifier <code>{}</code>, GUID <code>{}</code>, version {}. \
         Default experiment {} s to {} s, step {} s. Variable-step communication, FMU state get/set/serialize; \
         no directional derivatives, no input interpolation.</p>\n",
        info.model_identifier, guid, info.version, info.default_experiment.0, info.default_experiment.1, info.default_experiment.2
    ));
    h.push_str("<table><tr><th>index</th><th>name</th><th>type</th><th>vr</th><th>causality</th><th>variability</th><th>unit</th><th>start</th><th>min</th><th>max</th><th>description</th></tr>\n");
    let (mut nr, mut ni) = (0, 0);
    let opt = |x: Option<f64>| x.map(|v| v.to_string()).unwrap_or_default();
    for (i, v) in table.variables.iter().enumerate() {
        let (ty, vr) = match v.kind {
            Kind::Real => {
                nr += 1;
                ("Real", nr - 1)
            }
            Kind::Integer => {
                ni += 1;
                ("Integer", ni - 1)
            }
        };
        h.push_str(&format!(
            "<tr><td>{}</td><td><code>{}</code></td><td>{ty}</td><td>{vr}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
            i + 1,
            html_escape(&v.name),
            v.causality.as_str(),
            v.variability.as_str(),
            v.unit.map(|u| u.name).unwrap_or(""),
            opt(v.start),
            opt(v.min),
            opt(v.max),
            html_escape(&v.description)
        ));
    }
    h.push_str("</table>\n</body></html>\n");
    h
}

/// The cargo target directory (CARGO_TARGET_DIR or `<root>/target`).
pub fn target_dir(root: &Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

/// Builds the cdylibs in release mode with cargo.
pub fn build_libraries(root: &Path) -> Result<(), String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root).args(["build", "--release"]);
    for f in all() {
        cmd.args(["-p", f.package]);
    }
    let status = cmd.status().map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!(
            "cargo build of the FMU libraries failed ({status})"
        ));
    }
    Ok(())
}

/// Writes `build/<Id>.fmu` for every FMU from the built libraries.
pub fn write_archives(root: &Path) -> Result<Vec<PathBuf>, String> {
    let out_dir = root.join("build");
    std::fs::create_dir_all(&out_dir).map_err(|e| e.to_string())?;
    let lib_dir = target_dir(root).join("release");
    let mut written = Vec::new();
    for f in all() {
        let lib = lib_dir.join(format!("lib{}.so", f.id));
        let so = std::fs::read(&lib)
            .map_err(|e| format!("{}: {e} (build the libraries first)", lib.display()))?;
        let (info, table) = ((f.info)(), (f.table)());
        let guid = xml::guid(&info, &table);
        let path = out_dir.join(format!("{}.fmu", f.id));
        let file = std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        let mut z = zip::ZipWriter::new(file);
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Deflated);
        let mut put = |name: &str, data: &[u8]| -> Result<(), String> {
            z.start_file(name, opts).map_err(|e| e.to_string())?;
            z.write_all(data).map_err(|e| e.to_string())
        };
        put(
            "modelDescription.xml",
            xml::model_description(&info, &table).as_bytes(),
        )?;
        put(&format!("binaries/linux64/{}.so", f.id), &so)?;
        put(
            "documentation/index.html",
            documentation(&info, &table, &guid).as_bytes(),
        )?;
        z.finish().map_err(|e| e.to_string())?;
        written.push(path);
    }
    Ok(written)
}
