//! docs/claims.md and the README's summary of the paper's claims are what
//! `afsmc claims` measures now: every figure and verdict at the precision
//! it is printed with. The report is regenerated here (the closed-loop
//! experiments on the native runner, the instruction counts under
//! callgrind on the release example `kernel_counts`, which scripts/test.sh
//! builds) and compared with the committed text; `afsmc claims --write`
//! rewrites the committed text, never this test.

use std::path::PathBuf;

use afsmc::claims;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn read(file: &str) -> String {
    std::fs::read_to_string(root().join(file)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

/// The first line where two texts differ, for a readable failure.
fn first_difference(committed: &str, measured: &str) -> String {
    for (k, (a, b)) in committed.lines().zip(measured.lines()).enumerate() {
        if a != b {
            return format!("line {}:\n  committed: {a}\n  measured:  {b}", k + 1);
        }
    }
    format!(
        "{} committed lines against {} measured",
        committed.lines().count(),
        measured.lines().count()
    )
}

#[test]
fn the_committed_claims_are_the_measured_ones() {
    let exe = root().join("target/release/examples/kernel_counts");
    let counts = claims::InstructionCounts::measure(&exe).unwrap();
    let targets = claims::target_costs(&root()).unwrap_or_else(|e| panic!("{e}"));
    let tuned = claims::tuned_alike(&root(), afsmc::sweep::default_jobs())
        .unwrap_or_else(|e| panic!("{e}"));
    let report = claims::report(&counts, &targets, &tuned).unwrap();
    let doc = read("docs/claims.md");
    let readme = read("README.md");
    let parts = [
        (
            "docs/claims.md summary",
            claims::generated(&doc, claims::SUMMARY_BEGIN, claims::SUMMARY_END).unwrap(),
            &report.summary,
        ),
        (
            "docs/claims.md experiments",
            claims::generated(&doc, claims::BEGIN, claims::END).unwrap(),
            &report.details,
        ),
        (
            "README.md summary",
            claims::generated(&readme, claims::SUMMARY_BEGIN, claims::SUMMARY_END).unwrap(),
            &report.summary,
        ),
    ];
    let stale: Vec<String> = parts
        .iter()
        .filter(|(_, committed, measured)| committed != measured)
        .map(|(what, committed, measured)| {
            format!("{what}: {}", first_difference(committed, measured))
        })
        .collect();
    assert!(
        stale.is_empty(),
        "stale (run `afsmc claims --write` after checking why): {stale:#?}"
    );
}

/// Every claim has its row, and every row a verdict of the three kinds.
#[test]
fn every_claim_has_a_verdict() {
    let doc = read("docs/claims.md");
    let summary = claims::generated(&doc, claims::SUMMARY_BEGIN, claims::SUMMARY_END).unwrap();
    let rows: Vec<&str> = summary.lines().skip(2).collect();
    assert_eq!(rows.len(), 8, "{summary}");
    for row in rows {
        let verdict = row.rsplit('|').nth(1).unwrap().trim();
        assert!(
            ["holds", "partly", "does not hold"]
                .iter()
                .any(|v| verdict.starts_with(v)),
            "{row}"
        );
    }
}

#[test]
fn splice_replaces_only_the_generated_part() {
    let text = format!("a\n{}\nold\n{}\nb\n", claims::BEGIN, claims::END);
    let new = claims::splice(&text, claims::BEGIN, claims::END, "new\n").unwrap();
    assert_eq!(
        new,
        format!("a\n{}\nnew\n{}\nb\n", claims::BEGIN, claims::END)
    );
    assert_eq!(
        claims::generated(&new, claims::BEGIN, claims::END).unwrap(),
        "new\n"
    );
    assert!(claims::splice("no markers", claims::BEGIN, claims::END, "x").is_err());
}
