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
