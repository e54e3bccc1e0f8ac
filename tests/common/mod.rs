//! Helpers shared by the integration tests: the Python reference runner, a
//! small deterministic random generator and random valid link parameters.
#![allow(dead_code)] // each test binary uses a different subset

use afsmc::physics::LinkParams;
use nalgebra::Vector3;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// Runs `$AFSMC_PYTHON tests/python/<script>` with `request` on stdin and
/// returns its JSON answer. Panics (fails the test, never skips it) when the
/// interpreter is not configured or the script fails. The request is also
/// written next to the test binary's temporary files for debugging.
pub fn run_python(script: &str, request: &serde_json::Value) -> serde_json::Value {
    let python = std::env::var("AFSMC_PYTHON").ok().filter(|p| !p.is_empty());
    let python = python.unwrap_or_else(|| {
        panic!(
            "AFSMC_PYTHON is not set: the reference tests need the Python environment with \
             Pinocchio and scipy (scripts/test.sh sets it to .venv/bin/python; by hand: \
             AFSMC_PYTHON=/path/to/.venv/bin/python cargo nextest run ...)"
        )
    });
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/python");
    let text = serde_json::to_string(request).unwrap();
    let dump: PathBuf =
        Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("{script}.request.json"));
    std::fs::write(&dump, &text).unwrap();
    let mut child = Command::new(&python)
        .arg(dir.join(script))
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("cannot start AFSMC_PYTHON={python}: {e}"));
    child
        .stdin
        .take()
        .unwrap()
        .write_all(text.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    if !out.status.success() {
        panic!(
            "{python} tests/python/{script} failed ({}); request in {}\n{}",
            out.status,
            dump.display(),
            String::from_utf8_lossy(&out.stderr)
        );
    }
    serde_json::from_slice(&out.stdout)
        .unwrap_or_else(|e| panic!("tests/python/{script} wrote no valid JSON: {e}"))
}

/// Deterministic generator (64-bit LCG, top 53 bits), so that the tests need
/// no extra crate and every run sees the same cases.
pub struct Lcg(pub u64);

impl Lcg {
    pub fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64) / ((1u64 << 53) as f64)
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
    pub fn vec3(&mut self, lo: f64, hi: f64) -> Vector3<f64> {
        Vector3::new(self.range(lo, hi), self.range(lo, hi), self.range(lo, hi))
    }
}

/// A random but physically valid link set: unequal lengths and masses,
/// centres of mass away from mid-link, and principal inertias built from
/// second moments of mass (so they satisfy the triangle inequality).
pub fn random_links(rng: &mut Lcg) -> LinkParams {
    let d1 = rng.range(0.2, 1.0);
    let a2 = rng.range(0.2, 1.0);
    let a3 = rng.range(0.2, 1.0);
    let lengths = [d1, a2, a3];
    let m = rng.vec3(0.5, 5.0);
    let lc = Vector3::from_fn(|i, _| lengths[i] * rng.range(0.1, 0.9));
    let (mut ixx, mut iyy, mut izz) = (Vector3::zeros(), Vector3::zeros(), Vector3::zeros());
    for i in 0..3 {
        let s = rng.vec3(1e-4, 0.08);
        ixx[i] = s[1] + s[2];
        iyy[i] = s[0] + s[2];
        izz[i] = s[0] + s[1];
    }
    LinkParams {
        d1,
        a2,
        a3,
        m,
        lc,
        ixx,
        iyy,
        izz,
    }
}

/// The JSON form of link parameters the Python scripts read.
pub fn links_json(l: &LinkParams) -> serde_json::Value {
    serde_json::json!({
        "d1": l.d1, "a2": l.a2, "a3": l.a3,
        "m": l.m.as_slice(), "lc": l.lc.as_slice(),
        "ixx": l.ixx.as_slice(), "iyy": l.iyy.as_slice(), "izz": l.izz.as_slice(),
    })
}

pub fn vec3(v: &serde_json::Value) -> Vector3<f64> {
    Vector3::from_fn(|i, _| v[i].as_f64().expect("number"))
}

pub fn mat3(v: &serde_json::Value) -> nalgebra::Matrix3<f64> {
    nalgebra::Matrix3::from_fn(|i, j| v[i][j].as_f64().expect("number"))
}
