//! The committed modelDescription/<Id>/modelDescription.xml files are the
//! generated ones: fails when an interface change was not re-generated
//! (`cargo run --release --bin afsmc -- model-descriptions`).

use std::path::Path;

#[test]
fn committed_model_descriptions_are_current() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    for f in afsmc::package::all() {
        let path = afsmc::package::committed_xml(root, f.id);
        let committed =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            committed == f.model_description(),
            "{} is stale: run `cargo run --release --bin afsmc -- model-descriptions`",
            path.display()
        );
        assert!(committed.contains(&format!("guid=\"{}\"", f.guid())));
    }
}

#[test]
fn every_table_is_legal() {
    for f in afsmc::package::all() {
        let problems = (f.table)().lint();
        assert!(problems.is_empty(), "{}: {problems:#?}", f.id);
    }
}

/// The one list of FMUs (`afsmc_fmus::for_each_fmu!`) and the cdylib crates
/// under `fmus/`, which the workspace takes by a glob, are the same: each
/// FMU `FooBar` has `fmus/foo_bar` with package `fmu-foo-bar` and library
/// `FooBar`, and nothing else is there.
#[test]
fn the_fmu_crates_are_the_one_list() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut dirs: Vec<String> = std::fs::read_dir(root.join("fmus"))
        .expect("fmus/")
        .map(|e| format!("fmus/{}", e.unwrap().file_name().to_string_lossy()))
        .collect();
    dirs.sort();
    let mut listed: Vec<String> = afsmc::fmus::NAMES
        .iter()
        .map(|id| afsmc::fmus::crate_dir_of(id))
        .collect();
    listed.sort();
    assert_eq!(dirs, listed, "fmus/* and afsmc_fmus::for_each_fmu! differ");
    for id in afsmc::fmus::NAMES {
        let manifest = root.join(afsmc::fmus::crate_dir_of(id)).join("Cargo.toml");
        let text = std::fs::read_to_string(&manifest).unwrap();
        let package = format!("name = \"{}\"", afsmc::fmus::package_of(id));
        let library = format!("name = \"{id}\"");
        assert!(
            text.contains(&package) && text.contains(&library),
            "{}: wants {package} and [lib] {library}",
            manifest.display()
        );
    }
    let names: Vec<&str> = afsmc::package::all().iter().map(|f| f.id).collect();
    assert_eq!(names, afsmc::fmus::NAMES, "the packager iterates the list");
}
