//! Reliability of the packaged FMI 3.0 FMUs through their C API by dlopen
//! (the FMI 3.0 side of tests/reliability.rs, docs/reliability.md): the
//! library of `build/fmi3/<Id>.fmu` unpacked once, then loaded and
//! unloaded again and again (`libloading`, i.e. dlopen/dlclose, through
//! fmi-sys's bindgen table `Fmi3Binding` of the standard's
//! fmi3Functions.h), each load running a full life cycle; and
//! instantiate/free cycles, with the resident set size watched; and for
//! each FMU with Model Exchange (the plant) the Model Exchange calls
//! through tests/fmi3_host (the host solver of tests/fmi_host/me.rs),
//! also under valgrind.

// The host solver and its FMI 3.0 side (tests/fmi3_host's Me3 implements
// tests/fmi_host's MeSlave).
// fmi3_host's functions this test does not call (fmi_host allows its own).
#[allow(dead_code)]
mod fmi3_host;
mod fmi_host;
mod fmu3_common;

use std::path::{Path, PathBuf};

use fmu3_common::*;

const H: f64 = 1e-3;

/// `binaries/x86_64-linux/<id>.so` of `build/fmi3/<id>.fmu`, written to a
/// scratch directory (the archive unpacked by hand, not by the `fmi`
/// crate: this driver is the plain-dlopen importer).
fn unpack(id: &str) -> PathBuf {
    let fmu = fmu3_path(id);
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).expect("archive")).expect("zip");
    let name = format!("binaries/x86_64-linux/{id}.so");
    let mut entry = zip
        .by_name(&name)
        .unwrap_or_else(|e| panic!("{}: no {name}: {e}", fmu.display()));
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("fmu3_reliability")
        .join(format!("{id}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("scratch");
    let out = dir.join(format!("{id}.so"));
    let mut bytes = Vec::new();
    std::io::Read::read_to_end(&mut entry, &mut bytes).expect("read");
    std::fs::write(&out, bytes).expect("write");
    out
}

/// The instantiation token and the Float64 outputs (vrs, number of
/// values) of `build/fmi3/<id>.fmu`.
fn description(id: &str) -> (String, Vec<u32>, usize) {
    let fmu = fmu3_path(id);
    let mut zip = zip::ZipArchive::new(std::fs::File::open(&fmu).expect("archive")).expect("zip");
    let mut xml = String::new();
    std::io::Read::read_to_string(
        &mut zip.by_name("modelDescription.xml").expect("xml"),
        &mut xml,
    )
    .expect("read xml");
    let doc = roxmltree::Document::parse(&xml).expect("xml");
    let token = doc
        .root_element()
        .attribute("instantiationToken")
        .expect("token")
        .to_owned();
    let outs: Vec<Var> = parse_vars(&xml)
        .into_iter()
        .filter(|v| v.causality == "output" && v.is_f64())
        .collect();
    let n = outs.iter().map(|v| v.len).sum();
    (token, outs.iter().map(|v| v.vr).collect(), n)
}

fn rss_bytes() -> u64 {
    let s = std::fs::read_to_string("/proc/self/statm").expect("statm");
    let pages: u64 = s
        .split_whitespace()
        .nth(1)
        .expect("rss")
        .parse()
        .expect("pages");
    pages * 4096
}

fn check(st: b::fmi3Status, what: &str) -> Result<(), String> {
    if st == b::fmi3Status_fmi3OK {
        Ok(())
    } else {
        Err(format!("{what} answered {st}"))
    }
}

/// One life cycle on a freshly loaded library: instantiate, initialize,
/// `steps` steps with the outputs read, an FMU state taken, serialized,
/// deserialized and restored, terminate, reset, free. Returns the outputs
/// of every step (the same code on the same inputs: compared bit for bit
/// between loads).
fn life_cycle(
    lib: &Path,
    token: &str,
    outs: &[u32],
    n_out: usize,
    steps: usize,
) -> Result<Vec<f64>, String> {
    // SAFETY: the library is an FMI 3.0 FMU; fmi-sys resolves each
    // function by the standard's name with the header's type.
    let bd = unsafe { b::Fmi3Binding::new(lib) }.map_err(|e| format!("dlopen: {e}"))?;
    let log = Box::new(Log::default());
    let name = std::ffi::CString::new("reliability").expect("name");
    let tok = std::ffi::CString::new(token).expect("token");
    let mut out = Vec::new();
    // SAFETY: the standard's calls in their order on one live instance,
    // every buffer of the size passed beside it; the environment (`log`)
    // outlives the instance.
    unsafe {
        let c = bd.fmi3InstantiateCoSimulation(
            name.as_ptr(),
            tok.as_ptr(),
            std::ptr::null(),
            false,
            false,
            false,
            false,
            std::ptr::null(),
            0,
            &*log as *const Log as *mut std::ffi::c_void,
            Some(log_message),
            None,
        );
        if c.is_null() {
            return Err("fmi3InstantiateCoSimulation returned NULL".into());
        }
        check(
            bd.fmi3EnterInitializationMode(c, false, 0.0, 0.0, false, 0.0),
            "enter",
        )?;
        check(bd.fmi3ExitInitializationMode(c), "exit")?;
        let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
        let mut v = vec![0.0; n_out];
        let mut state: b::fmi3FMUState = std::ptr::null_mut();
        for k in 0..steps {
            check(
                bd.fmi3DoStep(c, k as f64 * H, H, true, &mut e, &mut t, &mut r, &mut last),
                "doStep",
            )?;
            check(
                bd.fmi3GetFloat64(c, outs.as_ptr(), outs.len(), v.as_mut_ptr(), n_out),
                "get",
            )?;
            out.extend_from_slice(&v);
            if k == steps / 2 {
                check(bd.fmi3GetFMUState(c, &mut state), "getFMUState")?;
            }
        }
        let mut n = 0usize;
        check(bd.fmi3SerializedFMUStateSize(c, state, &mut n), "size")?;
        let mut bytes = vec![0u8; n];
        check(
            bd.fmi3SerializeFMUState(c, state, bytes.as_mut_ptr(), n),
            "serialize",
        )?;
        let mut back: b::fmi3FMUState = std::ptr::null_mut();
        check(
            bd.fmi3DeserializeFMUState(c, bytes.as_ptr(), n, &mut back),
            "deserialize",
        )?;
        check(bd.fmi3SetFMUState(c, back), "setFMUState")?;
        check(bd.fmi3FreeFMUState(c, &mut back), "free state")?;
        check(bd.fmi3FreeFMUState(c, &mut state), "free state")?;
        check(bd.fmi3Terminate(c), "terminate")?;
        check(bd.fmi3Reset(c), "reset")?;
        bd.fmi3FreeInstance(c);
        out.extend(bytes.iter().map(|x| *x as f64));
    }
    drop(bd); // dlclose
    let maps = std::fs::read_to_string("/proc/self/maps").expect("maps");
    if maps.contains(lib.to_str().expect("path")) {
        return Err(format!("{} still mapped after dlclose", lib.display()));
    }
    Ok(out)
}

/// 200 loads and unloads of each library, a life cycle each: the library
/// is really unmapped after each dlclose (no NODELETE, /proc/self/maps),
/// every load answers as the first did, bit for bit (no state survives an
/// unload), and the resident set does not grow.
#[test]
fn repeated_load_unload_is_identical_with_flat_memory() {
    for &id in FMUS {
        let lib = unpack(id);
        let (tok, outs, n) = description(id);
        let first = life_cycle(&lib, &tok, &outs, n, 20).unwrap_or_else(|e| panic!("{id}: {e}"));
        let mut rss = Vec::new();
        for k in 0..200 {
            let got = life_cycle(&lib, &tok, &outs, n, 20)
                .unwrap_or_else(|e| panic!("{id} load {k}: {e}"));
            assert!(
                got.iter()
                    .map(|x| x.to_bits())
                    .eq(first.iter().map(|x| x.to_bits())),
                "{id}: load {k} answers differently from the first"
            );
            if k % 20 == 0 {
                rss.push(rss_bytes());
            }
        }
        let (warm, last) = (rss[1], *rss.last().expect("samples"));
        eprintln!("{id}: RSS over 200 loads (every 20th): {rss:?}");
        assert!(
            last <= warm + 512 * 1024,
            "{id}: RSS grew from {warm} to {last} bytes over 180 loads: {rss:?}"
        );
    }
}

/// Instantiate/free cycles on one loaded library (the FMI 3.0 side of
/// reliability.rs's `instantiate_free_cycles_do_not_grow_memory`).
#[test]
fn instantiate_free_cycles_do_not_grow_memory() {
    for &id in FMUS {
        let fmu = Fmu3::load(id);
        let mut rss = Vec::new();
        for k in 0..3000 {
            let mut o = Options::new(&fmu, "cycle");
            o.logging_on = false;
            let mut s = fmu.instantiate_with(&o).expect("instantiate");
            if k % 10 == 0 {
                s.init(0.0);
                assert_eq!(s.do_step(0.0, H), St::Ok);
            }
            s.free();
            if k % 300 == 0 {
                rss.push(rss_bytes());
            }
        }
        let (warm, last) = (rss[1], *rss.last().expect("samples"));
        assert!(
            last <= warm + 128 * 1024,
            "{id}: RSS grew from {warm} to {last} bytes over 2700 cycles: {rss:?}"
        );
    }
}

/// The Model Exchange life cycle (tests/fmi_host/me.rs's `life_cycle`,
/// on `MEMCHECK`'s plan) on a fresh load of `build/fmi3/<id>.fmu`: a
/// wrong token refused, instantiate, initialization, the host solver's
/// run across events with Jacobian columns and an FMU state round trip
/// in Continuous-Time Mode, a refused call, reset, free, unload.
fn me_life_cycle(id: &str) -> Result<fmi_host::me::Counts, String> {
    let scratch = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu3_reliability_me");
    std::fs::create_dir_all(&scratch).map_err(|e| e.to_string())?;
    let mut f = fmi3_host::load_fmu3(&fmu3_path(id), &scratch)?;
    let plan = fmi_host::me::MEMCHECK;
    let token = f.token.clone();
    f.token = std::ffi::CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    if fmi3_host::Inst3::new_me(&f, "wrong-token")?.is_some() {
        return Err("fmi3InstantiateModelExchange accepted a wrong token".into());
    }
    f.token = token;
    let me = fmi3_host::Me3::new(&f, "memcheck-me", &plan)?;
    let counts = fmi_host::me::life_cycle(&me, &plan)?;
    // Out of Terminated, where the refusal left it.
    me.inst.reset()?;
    Ok(counts)
}

#[test]
fn model_exchange_life_cycle_answers_as_specified() {
    let mut n = 0;
    for &id in FMUS {
        if afsmc::fmus::with_model_exchange(id) {
            let c = me_life_cycle(id).unwrap_or_else(|e| panic!("{id}: {e}"));
            assert_eq!(c.rhs, 240, "{id}: {c:?}");
            n += 1;
        }
    }
    assert!(n >= 1, "the plant declares Model Exchange");
}

/// The workload `memcheck_finds_no_invalid_access_and_no_definite_leak`
/// runs under valgrind: two load / life cycle / unload rounds per FMU,
/// and two Model Exchange life cycles per FMU that has the interface.
/// Ignored by itself (it checks nothing the other tests do not).
#[test]
#[ignore = "the workload of the memcheck test, run by it under valgrind"]
fn life_cycles_for_memcheck() {
    let mut me = 0;
    for &id in FMUS {
        let lib = unpack(id);
        let (tok, outs, n) = description(id);
        for _ in 0..2 {
            life_cycle(&lib, &tok, &outs, n, 20).unwrap_or_else(|e| panic!("{id}: {e}"));
        }
        if afsmc::fmus::with_model_exchange(id) {
            for _ in 0..2 {
                me_life_cycle(id).unwrap_or_else(|e| panic!("{id} Model Exchange: {e}"));
            }
            me += 1;
        }
    }
    assert!(me >= 1, "no FMU ran as Model Exchange");
}

/// valgrind memcheck over the FMI 3.0 life cycles by dlopen (the FMI 3.0
/// side of reliability.rs's memcheck test): no invalid read or write, no
/// use of uninitialised memory, no definite leak.
#[test]
fn memcheck_finds_no_invalid_access_and_no_definite_leak() {
    let exe = std::env::current_exe().expect("test binary");
    let out = std::process::Command::new("valgrind")
        .args([
            "--tool=memcheck",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite",
            "--error-exitcode=99",
        ])
        .arg(&exe)
        .args([
            "--ignored",
            "--exact",
            "life_cycles_for_memcheck",
            "--test-threads=1",
        ])
        .output()
        .expect("valgrind is needed (scripts/setup-test.sh installs it)");
    let err = String::from_utf8_lossy(&out.stderr);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "memcheck failed ({}):\n{stdout}\n{err}",
        out.status
    );
    assert!(
        stdout.contains("1 passed"),
        "the workload did not run: {stdout}"
    );
    assert!(err.contains("ERROR SUMMARY: 0 errors"), "{err}");
    assert!(
        err.contains("definitely lost: 0 bytes") || err.contains("no leaks are possible"),
        "{err}"
    );
}
