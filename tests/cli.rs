//! The `afsmc` command line as a user meets it: the built binary is spawned
//! with bad invocations, and each must fail (non-zero exit) with a reason on
//! stderr that names the variable, value, file or option at fault, the
//! FMU's own message where the FMU refused. Needs build/*.fmu and
//! build/*.ssp (scripts/test.sh runs scripts/package.sh first).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn build_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("build")
}

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("cli-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn afsmc(args: &[String]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_afsmc"))
        .args(args)
        .output()
        .expect("spawn afsmc")
}

fn args(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| s.to_string()).collect()
}

/// `afsmc simulate build/AfsmcLoop.ssp` for 10 ms into `out`, with `extra`
/// after it.
fn simulate_to(out: &Path, extra: &[&str]) -> Vec<String> {
    let ssp = build_dir().join("AfsmcLoop.ssp");
    let mut a = vec![
        "simulate".to_string(),
        ssp.display().to_string(),
        "--stop".into(),
        "0.01".into(),
        "-o".into(),
        out.display().to_string(),
    ];
    a.extend(args(extra));
    a
}

/// The same into a scratch CSV.
fn simulate(extra: &[&str]) -> Vec<String> {
    simulate_to(&tmp("run.csv"), extra)
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn bad_invocations_fail_with_the_reason_naming_what_is_wrong() {
    // A regular file where a folder is expected: no user, root included,
    // can create a folder inside it.
    let blocker = tmp("not-a-folder");
    std::fs::write(&blocker, b"").unwrap();
    let under_file = blocker.join("sub");
    let missing_fmu = tmp("missing.fmu");
    let controller = build_dir().join("AfsmcController.fmu");
    let cases: Vec<(&str, Vec<String>, Vec<&str>)> = vec![
        (
            "unknown variable",
            simulate(&["-p", "plant.mass[1]=2"]),
            vec!["unknown variable plant.mass[1]"],
        ),
        (
            "impossible parameter, refused at the set (exclusive min)",
            simulate(&["-p", "plant.m[1]=0"]),
            vec!["plant: fmi2SetReal m[1] = 0: Discard: m[1] = 0: must be > 0"],
        ),
        (
            "impossible parameter set, refused at initialization",
            simulate(&["-p", "plant.Ixx[1]=1"]),
            vec![
                "plant: fmi2ExitInitializationMode: Error: impossible parameter set: Ixx[1], Iyy[1], Izz[1]",
                "triangle inequality",
            ],
        ),
        (
            "impossible controller parameters",
            simulate(&["-p", "controller.P0[2]=1"]),
            // The controller computes its initial command when its outputs
            // are first read in Initialization Mode, and refuses there.
            vec!["controller: fmi2GetReal: Error: cannot compute initial outputs: P0[2]: must not exceed P_max[2] = 0.2, got 1"],
        ),
        (
            "NaN parameter",
            simulate(&["-p", "plant.R[1]=nan"]),
            vec!["plant: fmi2SetReal R[1] = NaN: Discard: R[1] = NaN is not finite"],
        ),
        (
            "Integer code out of range",
            simulate(&["-p", "plant.integrator=9"]),
            vec!["plant: fmi2SetInteger integrator = 9: Discard: integrator = 9 is above its max 5"],
        ),
        (
            "value of the wrong type",
            simulate(&["-p", "plant.m[1]=heavy"]),
            vec!["type mismatch: plant.m[1]: `heavy` is not a Real"],
        ),
        (
            "missing system file",
            args(&["simulate", "no/such/loop.ssp"]),
            vec!["no/such/loop.ssp", "No such file"],
        ),
        (
            "missing FMU",
            vec![
                "simulate".into(),
                "--plant".into(),
                missing_fmu.display().to_string(),
                "--controller".into(),
                controller.display().to_string(),
                "-o".into(),
                tmp("pair.csv").display().to_string(),
            ],
            vec!["cannot import", "missing.fmu"],
        ),
        (
            "zero step",
            simulate(&["--step", "0"]),
            vec!["need step > 0", "step 0"],
        ),
        (
            "NaN step",
            simulate(&["--step", "nan"]),
            vec!["need step > 0", "step NaN"],
        ),
        (
            "step that does not divide the run",
            simulate(&["--step", "0.003"]),
            vec!["the stop time 0.01 is not a whole number of steps 0.003"],
        ),
        (
            "unwritable output folder (simulate)",
            simulate_to(&under_file.join("run.csv"), &[]),
            vec!["output folder", "not-a-folder/sub is not writable"],
        ),
        (
            "unwritable output folder (reproduce)",
            vec![
                "reproduce".into(),
                "--no-package".into(),
                "--no-plots".into(),
                "-o".into(),
                under_file.display().to_string(),
            ],
            vec!["output folder", "not-a-folder/sub is not writable"],
        ),
        (
            "unknown log category",
            simulate(&["--log", "logEvents,logEverything"]),
            vec!["no FMU declares the log category `logEverything`", "logStatusDiscard"],
        ),
    ];
    let mut failures = Vec::new();
    for (name, a, want) in &cases {
        let o = afsmc(a);
        let err = stderr(&o);
        if o.status.success() || o.status.code().is_none() {
            failures.push(format!("{name}: exit {:?}, stderr:\n{err}", o.status));
            continue;
        }
        for w in want {
            if !err.contains(w) {
                failures.push(format!("{name}: stderr lacks `{w}`:\n{err}"));
            }
        }
        if err.contains("panicked") {
            failures.push(format!("{name}: panicked:\n{err}"));
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn log_prints_what_the_fmus_log_with_instance_and_time() {
    let quiet = afsmc(&simulate(&[]));
    assert!(quiet.status.success(), "{}", stderr(&quiet));
    // Without --log a good run shows no FMU message.
    assert!(
        !stderr(&quiet).contains(" t="),
        "unasked FMU messages: {}",
        stderr(&quiet)
    );
    let all = afsmc(&simulate(&["--log", "all"]));
    let err = stderr(&all);
    assert!(all.status.success(), "{err}");
    // logEvents of both instances at initialization (t = 0) and at the
    // end (fmi2Terminate after the last step, at its end t = 0.01).
    for w in [
        "afsmc: controller t=0: fmi2EnterInitializationMode: entered Initialization Mode at t = 0",
        "afsmc: plant t=0: fmi2ExitInitializationMode: initialized at t = 0",
        "afsmc: plant t=0.01: fmi2Terminate: terminated at t = 0.01",
    ] {
        assert!(err.contains(w), "no `{w}` in:\n{err}");
    }
    // One category: only what the FMUs log under it is asked for, and the
    // run still succeeds.
    let events = afsmc(&simulate(&["--log", "logEvents"]));
    assert!(events.status.success(), "{}", stderr(&events));
    assert!(
        stderr(&events).contains("plant t=0: "),
        "{}",
        stderr(&events)
    );
}

/// The shell words of `line`: blanks separate, single quotes group (as in
/// the docs' transcripts).
fn shell_words(line: &str) -> Vec<String> {
    let (mut words, mut word, mut quoted, mut any) = (Vec::new(), String::new(), false, false);
    for ch in line.chars() {
        match ch {
            '\'' => {
                quoted = !quoted;
                any = true;
            }
            c if c.is_whitespace() && !quoted => {
                if any {
                    words.push(std::mem::take(&mut word));
                    any = false;
                }
            }
            c => {
                word.push(c);
                any = true;
            }
        }
    }
    if any {
        words.push(word);
    }
    words
}

/// Every `$ afsmc ...` line of docs/cosim.md's transcripts, run from the
/// repository's root, prints the line the docs show after it, to the
/// character (the refusals' "refused, nothing of this call was stored",
/// the whole-array refusal of FMI 3.0, the `--log all` line), the command
/// run as written (a run that goes on takes well under a second) with only
/// its CSV sent to a scratch folder.
#[test]
fn the_documented_transcripts_are_what_afsmc_prints() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("docs/cosim.md")).unwrap();
    let lines: Vec<&str> = doc.lines().map(str::trim).collect();
    let mut checked = 0;
    for pair in lines.windows(2) {
        let Some(command) = pair[0].strip_prefix("$ afsmc ") else {
            continue;
        };
        let want = pair[1];
        let mut a = shell_words(command);
        a.push("-o".into());
        a.push(tmp("transcript.csv").display().to_string());
        let o = Command::new(env!("CARGO_BIN_EXE_afsmc"))
            .current_dir(root)
            .args(&a)
            .output()
            .expect("spawn afsmc");
        let err = stderr(&o);
        assert!(
            err.lines().any(|l| l == want),
            "`afsmc {command}` did not print\n  {want}\nit printed:\n{err}"
        );
        checked += 1;
    }
    // The FMI 2.0 refusals, the FMI 3.0 ones (scalar, Int32, parameter
    // set, whole array), the log line, and Model Exchange's four refusals
    // and its report line.
    assert_eq!(checked, 12, "transcript lines found in docs/cosim.md");
}
