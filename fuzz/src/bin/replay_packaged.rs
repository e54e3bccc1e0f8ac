//! Replays corpus files of the fuzz targets through the PACKAGED FMU
//! libraries (build/*.fmu, loaded with dlopen), with the interpreter the
//! fuzz targets use. Runs without libFuzzer, so also under valgrind:
//!
//! replay_packaged fmi_calls|deserialize|fmi3_calls <file or directory>...
//!
//! (fmi3_calls: through build/fmi3/*.fmu.)
//!
//! A failed check panics (non-zero exit) and names the file.

use afsmc_fuzz::{fmi_host, run_calls, run_deserialize, valid_state_bytes, Target};
use std::path::{Path, PathBuf};

fn files(p: &Path, out: &mut Vec<PathBuf>) {
    if p.is_dir() {
        let mut v: Vec<_> = std::fs::read_dir(p)
            .unwrap()
            .map(|e| e.unwrap().path())
            .collect();
        v.sort();
        for q in v {
            files(&q, out);
        }
    } else {
        out.push(p.to_path_buf());
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let which = args.next().expect("fmi_calls or deserialize");
    let mut list = Vec::new();
    for a in args {
        files(Path::new(&a), &mut list);
    }
    let scratch = std::env::temp_dir().join("afsmc-replay");
    if which == "fmi3_calls" {
        let loaded = afsmc_fuzz::fmi3::packaged3(&scratch).expect("load build/fmi3/*.fmu");
        for f in &list {
            let data = std::fs::read(f).unwrap();
            let Some((&k, rest)) = data.split_first() else {
                continue;
            };
            let t = &loaded[k as usize % loaded.len()].target;
            let r = std::panic::catch_unwind(|| afsmc_fuzz::fmi3::run_calls3(t, rest));
            if r.is_err() {
                eprintln!("replay_packaged: FAILED on {}", f.display());
                std::process::exit(1);
            }
        }
        println!(
            "replay_packaged fmi3_calls: {} inputs through the packaged FMI 3.0 libraries, no failure",
            list.len()
        );
        drop(loaded);
        let _ = std::fs::remove_dir_all(&scratch);
        return;
    }
    let loaded: Vec<fmi_host::Loaded> = afsmc_fmus::NAMES
        .iter()
        .map(|id| fmi_host::load_fmu(&fmi_host::fmu_path(id), &scratch).expect("load"))
        .collect();
    let targets: Vec<Target> = loaded
        .iter()
        .map(|l| Target {
            api: l.api,
            guid: l.guid.clone(),
            n_real: l.n_real,
            n_int: 0,
            me: Default::default(),
        })
        .collect();
    // Integer counts from the compiled-in description of the same models.
    let compiled = afsmc_fuzz::compiled_in();
    let targets: Vec<Target> = targets
        .into_iter()
        .zip(compiled.iter())
        .map(|(mut t, c)| {
            assert_eq!(
                t.guid, c.guid,
                "build/*.fmu are stale: rebuild with scripts/package.sh"
            );
            assert_eq!(
                t.api.me.is_some(),
                c.api.me.is_some(),
                "build/*.fmu: Model Exchange functions differ from the compiled-in model's"
            );
            t.n_int = c.n_int;
            t.me = c.me.clone();
            t
        })
        .collect();
    let valid: Vec<Vec<u8>> = targets.iter().map(valid_state_bytes).collect();
    for f in &list {
        let data = std::fs::read(f).unwrap();
        let Some((&k, rest)) = data.split_first() else {
            continue;
        };
        // As the fuzz targets pick it: one FMU of the list per first byte.
        let k = k as usize % targets.len();
        let r = std::panic::catch_unwind(|| match which.as_str() {
            "fmi_calls" => run_calls(&targets[k], rest),
            "deserialize" => run_deserialize(&targets[k], &valid[k], rest),
            w => panic!("unknown target {w}"),
        });
        if r.is_err() {
            eprintln!("replay_packaged: FAILED on {}", f.display());
            std::process::exit(1);
        }
    }
    println!(
        "replay_packaged {which}: {} inputs through the packaged libraries, no failure",
        list.len()
    );
    drop(loaded);
    let _ = std::fs::remove_dir_all(&scratch);
}
