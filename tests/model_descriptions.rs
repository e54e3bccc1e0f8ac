//! The committed modelDescription/<Id>/modelDescription.xml files (FMI 2.0)
//! and modelDescription/fmi3/<Id>/modelDescription.xml (FMI 3.0) are the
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
        let path = afsmc::package::committed_xml3(root, f.id);
        let committed =
            std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        assert!(
            committed == f.model_description3(),
            "{} is stale: run `cargo run --release --bin afsmc -- model-descriptions`",
            path.display()
        );
        let token = f.instantiation_token();
        assert!(committed.contains(&format!("instantiationToken=\"{token}\"")));
        assert_ne!(token, f.guid(), "{}: the two versions' tokens differ", f.id);
    }
}

/// Every table lays out as FMI 3.0 variables: each `base[1..3]` is one
/// array (rows alike but for start value and description).
#[test]
fn every_table_lays_out_as_fmi3_arrays() {
    for f in afsmc::package::all() {
        let table = (f.table)();
        let layout = afsmc_fmi3::Layout::of(&table).unwrap_or_else(|e| panic!("{}: {e}", f.id));
        let elements: usize = layout.vars.iter().map(|v| v.rows.len()).sum();
        assert_eq!(elements, table.variables.len(), "{}", f.id);
        assert!(
            layout.vars.iter().any(|v| v.dimension == Some(3)),
            "{}",
            f.id
        );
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
    // FMI 2.0 cdylibs in fmus/, FMI 3.0 ones in fmus3/: one crate of each
    // per FMU of the list, with its package and library name.
    type Naming = (
        &'static str,
        fn(&str) -> String,
        fn(&str) -> String,
        fn(&str) -> String,
    );
    let versions: [Naming; 2] = [
        (
            "fmus",
            afsmc::fmus::crate_dir_of,
            afsmc::fmus::package_of,
            |id| id.to_owned(),
        ),
        (
            "fmus3",
            afsmc::fmus::crate_dir3_of,
            afsmc::fmus::package3_of,
            afsmc::fmus::library3_of,
        ),
    ];
    for (folder, dir_of, package_of, library_of) in versions {
        let mut dirs: Vec<String> = std::fs::read_dir(root.join(folder))
            .expect(folder)
            .map(|e| format!("{folder}/{}", e.unwrap().file_name().to_string_lossy()))
            .collect();
        dirs.sort();
        let mut listed: Vec<String> = afsmc::fmus::NAMES.iter().map(|id| dir_of(id)).collect();
        listed.sort();
        assert_eq!(
            dirs, listed,
            "{folder}/* and afsmc_fmus::for_each_fmu! differ"
        );
        for id in afsmc::fmus::NAMES {
            let manifest = root.join(dir_of(id)).join("Cargo.toml");
            let text = std::fs::read_to_string(&manifest).unwrap();
            let package = format!("name = \"{}\"", package_of(id));
            let library = format!("name = \"{}\"", library_of(id));
            assert!(
                text.contains(&package) && text.contains(&library),
                "{}: wants {package} and [lib] {library}",
                manifest.display()
            );
        }
    }
    let names: Vec<&str> = afsmc::package::all().iter().map(|f| f.id).collect();
    assert_eq!(names, afsmc::fmus::NAMES, "the packager iterates the list");
}
