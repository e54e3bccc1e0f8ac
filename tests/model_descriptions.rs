//! The committed modelDescription/<Id>/modelDescription.xml files (FMI 2.0)
//! and modelDescription/fmi3/<Id>/modelDescription.xml (FMI 3.0) are the
//! generated ones: fails when an interface change was not re-generated
//! (`cargo run --release --bin afsmc -- model-descriptions`). And the one
//! list of FMUs (`afsmc_fmus::for_each_fmu!`) is the only one: the cdylib
//! crates follow it, and no source writes out a list of its own.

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

/// Where a list of two or more model identifiers is written out in
/// `text` as string literals (two quoted identifiers separated by a comma,
/// on one line or across lines): the line of each such list's first
/// element.
fn literal_lists_of_fmus(text: &str) -> Vec<usize> {
    let quoted: Vec<String> = afsmc::fmus::NAMES
        .iter()
        .map(|id| format!("\"{id}\""))
        .collect();
    let starts_quoted = |s: &str| {
        quoted
            .iter()
            .find(|q| s.starts_with(q.as_str()))
            .map(|q| q.len())
    };
    let mut lines = Vec::new();
    let mut at = 0;
    while let Some(k) = text[at..].find('"') {
        let start = at + k;
        let Some(len) = starts_quoted(&text[start..]) else {
            at = start + 1;
            continue;
        };
        let rest = text[start + len..].trim_start();
        if let Some(next) = rest.strip_prefix(',') {
            if starts_quoted(next.trim_start()).is_some() {
                lines.push(1 + text[..start].matches('\n').count());
            }
        }
        at = start + len;
    }
    lines
}

/// The FMUs are listed once, by `afsmc_fmus::for_each_fmu!` (whose
/// `NAMES` every other list derives from): no source of the tools, tests,
/// crates, fuzz targets or examples writes out a list of model
/// identifiers of its own, which a new FMU would have to be added to.
#[test]
fn no_other_list_of_fmus_is_written_out() {
    let (a, b) = (afsmc::fmus::NAMES[0], afsmc::fmus::NAMES[1]);
    // The check finds a list on one line and across lines.
    assert_eq!(
        literal_lists_of_fmus(&format!("x\nconst IDS: [&str; 2] = [\"{a}\", \"{b}\"];")),
        [2]
    );
    assert_eq!(
        literal_lists_of_fmus(&format!("[\n  \"{b}\",\n  \"{a}\",\n]")),
        [2]
    );
    assert!(literal_lists_of_fmus(&format!("load(\"{a}\"); load(\"{b}\")")).is_empty());
    fn walk(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
        for e in std::fs::read_dir(dir).unwrap() {
            let p = e.unwrap().path();
            let name = p.file_name().unwrap().to_string_lossy().into_owned();
            if p.is_dir() {
                if name != "target" && !name.starts_with('.') {
                    walk(&p, out);
                }
            } else if name.ends_with(".rs") || name.ends_with(".py") {
                out.push(p);
            }
        }
    }
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for dir in ["src", "tests", "crates", "fuzz", "examples", "benches"] {
        walk(&root.join(dir), &mut files);
    }
    assert!(files.len() > 50, "{} sources", files.len());
    let found: Vec<String> = files
        .iter()
        .flat_map(|f| {
            let text = std::fs::read_to_string(f).unwrap();
            literal_lists_of_fmus(&text)
                .into_iter()
                .map(move |line| format!("{}:{line}", f.strip_prefix(root).unwrap().display()))
        })
        .collect();
    assert!(
        found.is_empty(),
        "lists of FMUs written out (iterate afsmc_fmus::NAMES or for_each_fmu! instead): {found:#?}"
    );
}
