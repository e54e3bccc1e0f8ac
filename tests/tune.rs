//! Gain tuning (`afsmc tune`, src/tune): the spec's refusals, the same
//! files whatever the number of threads, best.toml tied to the history, a
//! search that finds a known optimum, and failing runs penalised. Runs the
//! packaged FMUs of build/ (scripts/test.sh runs scripts/package.sh first).

use std::io::Read;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use afsmc::sweep::{self, Runner, Spec};
use afsmc::tune::{TuneSpec, Tuner};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn tmp(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("tune-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

fn afsmc(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_afsmc"))
        .args(args)
        .output()
        .expect("spawn afsmc")
}

fn ssp(name: &str) -> String {
    root().join("build").join(name).display().to_string()
}

fn write_spec(name: &str, text: &str) -> PathBuf {
    let p = tmp(name);
    std::fs::write(&p, text).unwrap();
    p
}

/// `afsmc tune SPEC -o DIR -q --no-plots -j JOBS`, which must succeed.
fn tune(spec: &Path, dir: &Path, jobs: &str) -> String {
    let o = afsmc(&[
        "tune",
        spec.to_str().unwrap(),
        "-o",
        dir.to_str().unwrap(),
        "-j",
        jobs,
        "-q",
        "--no-plots",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// history.csv's lines without their last column (wall_s, the one column
/// that is a measurement).
fn without_wall(csv: &str) -> String {
    csv.lines()
        .map(|l| l.rsplit_once(',').expect("a CSV line").0)
        .collect::<Vec<_>>()
        .join("\n")
}

/// history.csv as rows of fields (a quoted field may hold commas: the
/// status of a failed evaluation).
fn csv_rows(text: &str) -> Vec<Vec<String>> {
    text.lines()
        .map(|l| {
            let (mut fields, mut cur, mut quoted) = (Vec::new(), String::new(), false);
            let mut chars = l.chars().peekable();
            while let Some(c) = chars.next() {
                match c {
                    '"' if quoted && chars.peek() == Some(&'"') => {
                        cur.push('"');
                        chars.next();
                    }
                    '"' => quoted = !quoted,
                    ',' if !quoted => fields.push(std::mem::take(&mut cur)),
                    _ => cur.push(c),
                }
            }
            fields.push(cur);
            fields
        })
        .collect()
}

/// history.csv read back: the header, and each evaluation's fields by name.
struct History {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl History {
    fn read(dir: &Path) -> Self {
        let text = std::fs::read_to_string(dir.join("history.csv")).unwrap();
        let mut rows = csv_rows(&text);
        let header = rows.remove(0);
        for r in &rows {
            assert_eq!(r.len(), header.len(), "{r:?}");
        }
        Self { header, rows }
    }
    fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }
    fn get(&self, row: usize, name: &str) -> &str {
        &self.rows[row][self.col(name)]
    }
    fn num(&self, row: usize, name: &str) -> f64 {
        let s = self.get(row, name);
        s.parse()
            .unwrap_or_else(|_| panic!("{name} = `{s}` in row {row}"))
    }
    /// The row best.toml must hold: the lowest objective, the earliest on a tie.
    fn best(&self) -> usize {
        (0..self.rows.len()).fold(0, |b, r| {
            if self.num(r, "objective") < self.num(b, "objective") {
                r
            } else {
                b
            }
        })
    }
}

/// best.toml's `[fixed]` entries, in its order.
fn best_values(dir: &Path) -> Vec<(String, f64)> {
    let text = std::fs::read_to_string(dir.join("best.toml")).unwrap();
    let fixed = text.split_once("[fixed]\n").expect("a [fixed] table").1;
    fixed
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let (k, v) = l.split_once(" = ").unwrap_or_else(|| panic!("{l}"));
            (k.trim_matches('"').to_owned(), v.parse().unwrap())
        })
        .collect()
}

/// The start value `build/<fmu>.fmu` declares for `var`, read from the
/// archive's modelDescription.xml (not through the tuner).
fn fmu_start(fmu: &str, var: &str) -> f64 {
    let f = std::fs::File::open(root().join("build").join(format!("{fmu}.fmu"))).unwrap();
    let mut z = zip::ZipArchive::new(f).unwrap();
    let mut xml = String::new();
    z.by_name("modelDescription.xml")
        .unwrap()
        .read_to_string(&mut xml)
        .unwrap();
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let sv = doc
        .descendants()
        .find(|n| n.has_tag_name("ScalarVariable") && n.attribute("name") == Some(var))
        .unwrap_or_else(|| panic!("{fmu} declares no {var}"));
    sv.children()
        .find(|n| n.is_element())
        .and_then(|t| t.attribute("start"))
        .unwrap_or_else(|| panic!("{fmu}: {var} has no start"))
        .parse()
        .unwrap()
}

/// A valid spec for the refusal table: budget = 10 is exactly the defaults
/// and one generation of 4 on 2 training runs, so accepting it gates the
/// boundary of the budget check. Lines are numbered from 1.
const BASE: &str = r#"system = "SSP"
stop = 0.2
step = 1e-3
seed = 1
budget = 10
population = 4
sigma = 0.3
[tune]
"controller.alpha[1]" = { bounds = [5.0, 80.0], scale = "log" }
"controller.mu[1]" = { bounds = [0.0, 1.0] }
[objective]
error = "e_max"
saturation = 0.0
failure = 1.0
[fixed]
"plant.dist_profile" = 2
[metrics]
t_from = 0.1
[training]
seed = 11
runs = 2
random = { "plant.m[3]" = { uniform = [1.6, 2.4] } }
[heldout]
seed = 12
runs = 2
random = { "plant.m[3]" = { uniform = [1.6, 2.4] } }
"#;

const ALPHA: &str = "\"controller.alpha[1]\" = { bounds = [5.0, 80.0], scale = \"log\" }\n";
const MU: &str = "\"controller.mu[1]\" = { bounds = [0.0, 1.0] }\n";

#[test]
fn bad_tuning_specs_are_refused_naming_the_line_and_the_key() {
    let base = BASE.replace("\"SSP\"", &format!("\"{}\"", ssp("AfsmcLoop.ssp")));
    let parse = |text: &str| TuneSpec::parse(text, Path::new(".")).and_then(Tuner::new);
    if let Err(e) = parse(&base) {
        panic!("the base spec is refused: {e}\n{base}");
    }
    // Accepted variations next to refused ones: the checks are not broader
    // than they say.
    let tune_block = format!("[tune]\n{ALPHA}{MU}");
    for (from, to) in [
        // The FMU's start (20) inside the bounds, and an explicit start
        // inside them when the FMU's is not.
        (
            ALPHA,
            "\"controller.alpha[1]\" = { bounds = [20.0, 80.0] }\n",
        ),
        (
            ALPHA,
            "\"controller.alpha[1]\" = { bounds = [30.0, 80.0], start = 40.0 }\n",
        ),
        // Bounds on the declared min.
        (MU, "\"controller.mu[1]\" = { bounds = [0.0, 0.5] }\n"),
        // The held-out set may vary a key the training set does not.
        (
            "seed = 12\n",
            "seed = 12\ngrid = { \"plant.m[2]\" = [2.8, 3.2] }\n",
        ),
    ] {
        let text = base.replacen(from, to, 1);
        assert_ne!(text, base);
        if let Err(e) = parse(&text) {
            panic!("refused: {e}\n{text}");
        }
    }
    // (what to replace, by what, the line of the fault (0: the whole
    // spec), what the message says)
    let table: &[(&str, &str, usize, &str)] = &[
        // The tuner's own keys.
        ("sigma = 0.3\n", "sigma = 0.3\ngenerations = 5\n", 8, "unknown key `generations`"),
        ("seed = 1\n", "seed = 1\nruns = 3\n", 5, "`runs` goes in `[training]` or `[heldout]`"),
        (
            "[tune]\n",
            "[grid]\n\"plant.m[2]\" = [3.0]\n[tune]\n",
            8,
            "`grid` goes in `[training]` or `[heldout]`",
        ),
        (
            "seed = 1\n",
            "seed = 1\nrandom = { \"plant.m[2]\" = { uniform = [2.0, 3.0] } }\n",
            5,
            "`random` goes in `[training]` or `[heldout]`",
        ),
        ("seed = 11\n", "seed = 11\nrun = 2\n", 21, "unknown key `training.run`"),
        ("runs = 2\nrandom", "runs = 0\nrandom", 21, "`training.runs` must be >= 1"),
        (&tune_block, "", 0, "no `[tune]`"),
        (&tune_block, "[tune]\n", 8, "`[tune]` names no parameter"),
        (
            "[training]\nseed = 11\nruns = 2\nrandom = { \"plant.m[3]\" = { uniform = [1.6, 2.4] } }\n",
            "",
            0,
            "no `[training]`",
        ),
        (
            "[heldout]\nseed = 12\nruns = 2\nrandom = { \"plant.m[3]\" = { uniform = [1.6, 2.4] } }\n",
            "",
            0,
            "no `[heldout]`",
        ),
        ("budget = 10\n", "", 0, "no `budget`"),
        (
            "budget = 10\n",
            "budget = 9\n",
            5,
            "the defaults and one generation of 4 need 10 runs",
        ),
        ("budget = 10\n", "budget = 0\n", 5, "`budget` must be >= 1"),
        ("population = 4\n", "population = 1\n", 6, "`population` must be >= 2, not 1"),
        ("sigma = 0.3\n", "sigma = 0.0\n", 7, "`sigma` must be in (0, 1], not 0"),
        ("sigma = 0.3\n", "sigma = 1.5\n", 7, "`sigma` must be in (0, 1], not 1.5"),
        ("seed = 1\n", "seed = -1\n", 4, "`seed` must be >= 0"),
        // A tuned parameter's own fields.
        ("[5.0, 80.0]", "[5.0]", 9, "`controller.alpha[1]`: bounds takes two numbers"),
        ("[5.0, 80.0]", "[5.0, \"x\"]", 9, "bounds takes two numbers"),
        ("[5.0, 80.0]", "[5.0, inf]", 9, "finite"),
        ("[5.0, 80.0]", "[80.0, 5.0]", 9, "bounds = [80, 5] is empty"),
        ("[5.0, 80.0]", "[5.0, 5.0]", 9, "bounds = [5, 5] is empty"),
        (
            "[0.0, 1.0] }",
            "[0.0, 1.0], scale = \"log\" }",
            10,
            "`controller.mu[1]`: a log scale needs bounds > 0, not [0, 1]",
        ),
        ("scale = \"log\"", "scale = \"exp\"", 9, "scale is \"linear\" or \"log\""),
        (
            "scale = \"log\"",
            "scale = \"log\", start = 100.0",
            9,
            "start 100 is outside the bounds [5, 80]",
        ),
        ("bounds = [5.0, 80.0], ", "", 9, "`controller.alpha[1]`: no bounds = [lo, hi]"),
        ("scale = \"log\"", "scale = \"log\", step = 2.0", 9, "unknown field `step`"),
        (ALPHA, "\"controller.alpha[1]\" = 20.0\n", 9, "a tuned parameter is {"),
        (ALPHA, "alpha = { bounds = [5.0, 80.0] }\n", 9, "expected \"instance.variable\""),
        // A key bound twice.
        (
            "\"plant.dist_profile\" = 2\n",
            "\"plant.dist_profile\" = 2\n\"controller.mu[1]\" = 0.3\n",
            10,
            "`controller.mu[1]` is tuned and also bound in [fixed] (line 17)",
        ),
        (
            "seed = 11\n",
            "seed = 11\ngrid = { \"controller.mu[1]\" = [0.1, 0.2] }\n",
            21,
            "`controller.mu[1]` is varied by [training] and also bound in [tune] (line 10)",
        ),
        (
            "seed = 12\n",
            "seed = 12\ngrid = { \"controller.alpha[1]\" = [10.0] }\n",
            25,
            "`controller.alpha[1]` is varied by [heldout] and also bound in [tune] (line 9)",
        ),
        (
            "seed = 12\n",
            "seed = 12\ngrid = { \"plant.dist_profile\" = [1] }\n",
            25,
            "`plant.dist_profile` is varied by [heldout] and also bound in [fixed] (line 16)",
        ),
        // The objective.
        ("error = \"e_max\"", "error = \"e_mean\"", 12, "`objective.error` is \"e_max\" or \"e_rms\""),
        ("error = \"e_max\"", "error = \"e_max\"\nover = \"median\"", 13, "`objective.over` is \"worst\" or \"mean\""),
        ("saturation = 0.0", "saturation = -0.1", 13, "`objective.saturation` must be >= 0, not -0.1"),
        ("saturation = 0.0", "roughness = -1.0", 13, "`objective.roughness` must be >= 0, not -1"),
        ("failure = 1.0", "failure = 0.0", 14, "`objective.failure` must be > 0"),
        ("failure = 1.0", "failure = -1.0", 14, "`objective.failure` must be >= 0, not -1"),
        ("failure = 1.0", "failure = 1.0\nscale = 2.0", 15, "unknown key `objective.scale`"),
        // Against the model descriptions.
        ("controller.alpha[1]", "controller.alpha[4]", 9, "`controller` declares no variable `alpha[4]`"),
        ("controller.alpha[1]", "arm.alpha[1]", 9, "the system has no instance `arm`"),
        (
            MU,
            "\"controller.u[1]\" = { bounds = [0.0, 1.0] }\n",
            10,
            "`controller.u[1]`: `u[1]` is an output",
        ),
        (
            MU,
            "\"plant.X[1]\" = { bounds = [0.0, 1.0] }\n",
            10,
            "`plant.X[1]`: `X[1]` is an output",
        ),
        (
            MU,
            "\"controller.adaptation\" = { bounds = [1.0, 3.0] }\n",
            10,
            "only Real variables are tuned; `adaptation` is a Integer",
        ),
        (
            "[0.0, 1.0] }",
            "[-0.1, 1.0] }",
            10,
            "`controller.mu[1]`: the lower bound -0.1 is outside the declared range [0, inf]",
        ),
        (
            MU,
            "\"controller.r_hat[1]\" = { bounds = [0.01, 2.0] }\n",
            10,
            "the upper bound 2 is outside the declared range [0, 1]",
        ),
        (
            "[5.0, 80.0]",
            "[30.0, 80.0]",
            9,
            "20 (the FMU's",
        ),
        // The shared keys, refused as a study spec refuses them.
        // The study names the step's line for a stop that is not whole steps.
        ("stop = 0.2\n", "stop = 0.2005\n", 3, "(0.2005) is not a whole number of steps"),
        ("step = 1e-3\n", "step = 0.0\n", 3, "`step` must be > 0"),
        ("stop = 0.2\n", "stop = \"ten\"\n", 2, "`stop` must be a number, not a string"),
        ("stop = 0.2\n", "stop = 0.2\nstop = 0.3\n", 3, "not TOML"),
        ("t_from = 0.1", "t_from = 0.2", 18, "`t_from` (0.2) must be in [start, stop) = [0, 0.2)"),
        ("\"plant.dist_profile\" = 2", "\"plant.dist_profile\" = 1.5", 16, "an Integer takes an integer, not 1.5"),
        ("\"plant.dist_profile\" = 2", "\"plant.mass[3]\" = 2.0", 16, "`plant` declares no variable `mass[3]`"),
        (
            "runs = 2\nrandom = { \"plant.m[3]\" = { uniform = [1.6, 2.4] } }",
            "runs = 2\nrandom = { \"plant.m[3]\" = { uniform = [-1.0, 2.4] } }",
            22,
            "the uniform range's lower bound -1 is outside the declared range [0, inf]",
        ),
        (
            "runs = 2\nrandom = { \"plant.m[3]\" = { uniform = [1.6, 2.4] } }",
            "runs = 2\nrandom = { \"plant.m[3]\" = { gauss = [2.0, 0.1] } }",
            22,
            "unknown distribution `gauss`",
        ),
    ];
    assert!(table.len() >= 20);
    // Every case is tried before failing, so that one run lists them all.
    let mut wrong = Vec::new();
    for (from, to, line, what) in table {
        let text = base.replacen(from, to, 1);
        assert_ne!(text, base, "`{from}` is not in the base spec");
        match parse(&text) {
            Ok(_) => wrong.push(format!("`{to}`: accepted (wanted line {line}: `{what}`)")),
            Err(e) if !e.message.contains(what) || e.line != *line => wrong.push(format!(
                "`{to}`: line {}: {} (wanted line {line}: `{what}`)",
                e.line, e.message
            )),
            Err(_) => {}
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));

    // The command line names the file and the line, and writes nothing.
    for (from, to, shown) in [
        (
            MU,
            "\"controller.adaptation\" = { bounds = [1.0, 3.0] }\n",
            ":10: `controller.adaptation`: only Real variables are tuned",
        ),
        (
            "budget = 10\n",
            "budget = 9\n",
            ":5: `budget` = 9 loop runs",
        ),
    ] {
        let spec = write_spec("bad.toml", &base.replacen(from, to, 1));
        let d = tmp("bad");
        let o = afsmc(&["tune", spec.to_str().unwrap(), "-o", d.to_str().unwrap()]);
        assert!(!o.status.success());
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(
            err.contains(&format!("{}{shown}", spec.display())),
            "{err}\n(wanted `{shown}`)"
        );
        assert!(!d.join("history.csv").exists());
    }
    // A fault of the whole spec has no line.
    let spec = write_spec("notune.toml", &base.replacen(&tune_block, "", 1));
    let o = afsmc(&[
        "tune",
        spec.to_str().unwrap(),
        "-o",
        tmp("bad").to_str().unwrap(),
    ]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no `[tune]`: name the parameters to tune"),
        "{err}"
    );
}

/// Three gains of the voltage loop on two training runs (a grid, so that
/// `afsmc simulate` can rerun each) and three held-out draws.
const SMALL: &str = r#"system = "SSP"
stop = 1.0
step = 1e-3
seed = 4
budget = 53
population = 4
sigma = 0.3
[tune]
"controller.alpha[1]" = { bounds = [2.0, 200.0], scale = "log" }
"controller.mu[1]" = { bounds = [0.0, 1.0] }
"controller.gamma" = { bounds = [30.0, 3000.0], scale = "log" }
[metrics]
t_from = 0.5
[training]
grid = { "plant.dist_profile" = [1, 2] }
[heldout]
seed = 12
runs = 3
random = { "plant.m[3]" = { uniform = [1.6, 2.4] } }
"#;

/// The worst axis's max |X - Xd| over t >= t_from from `afsmc simulate`'s
/// CSV, pairing as the study's metrics do: the controller's reference read
/// after the step from t_k (row k+1) with the plant's position at t_k (row k).
fn e_max_of_csv(path: &Path, t_from: f64) -> f64 {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let at = |name: &str| {
        head.iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name} in {head:?}"))
    };
    let x: Vec<usize> = (1..=3).map(|i| at(&format!("plant.X[{i}]"))).collect();
    let xd: Vec<usize> = (1..=3)
        .map(|i| at(&format!("controller.Xd[{i}]")))
        .collect();
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let mut worst = 0.0f64;
    for k in 0..rows.len() - 1 {
        if rows[k][0] + 1e-12 >= t_from {
            for i in 0..3 {
                worst = worst.max((rows[k][x[i]] - rows[k + 1][xd[i]]).abs());
            }
        }
    }
    worst
}

#[test]
fn one_and_two_threads_give_the_same_history_best_and_heldout() {
    let text = SMALL.replace("\"SSP\"", &format!("\"{}\"", ssp("AfsmcLoop.ssp")));
    let spec = write_spec("small.toml", &text);
    let (d1, d2) = (tmp("j1"), tmp("j2"));
    let out1 = tune(&spec, &d1, "1");
    let out2 = tune(&spec, &d2, "2");
    let read = |d: &Path, f: &str| std::fs::read_to_string(d.join(f)).unwrap();
    assert_eq!(
        without_wall(&read(&d1, "history.csv")),
        without_wall(&read(&d2, "history.csv"))
    );
    for f in ["best.toml", "heldout.md"] {
        assert_eq!(read(&d1, f), read(&d2, f), "{f}");
    }
    // heldout.md is what the command prints.
    assert!(out1.starts_with(&read(&d1, "heldout.md")), "{out1}");
    assert!(out2.contains("on 2 threads"), "{out2}");

    // 53 runs of 2 are 26 evaluations: the defaults and floor(25 / 4) = 6
    // whole generations of 4.
    let (population, generations) = (4, 6);
    let h = History::read(&d1);
    let keys = [
        "controller.alpha[1]",
        "controller.mu[1]",
        "controller.gamma",
    ];
    assert_eq!(h.header[2..5], keys);
    assert_eq!(h.rows.len(), 1 + generations * population);
    for (r, row) in h.rows.iter().enumerate() {
        assert_eq!(row[0], r.to_string());
        let g = if r == 0 { 0 } else { 1 + (r - 1) / population };
        assert_eq!(h.get(r, "generation"), g.to_string(), "{row:?}");
        assert_eq!(h.get(r, "status"), "ok", "{row:?}");
        // No weights: J is the error term.
        assert_eq!(h.num(r, "objective"), h.num(r, "error"), "{row:?}");
    }
    // Generation 0 is the FMU's own start values, read from the archive.
    for k in keys {
        let var = k.strip_prefix("controller.").unwrap();
        assert_eq!(h.num(0, k), fmu_start("AfsmcController", var), "{k}");
    }
    // The candidates differ within a generation and from the defaults.
    assert_ne!(h.rows[1][2..5], h.rows[2][2..5]);
    assert_ne!(h.rows[0][2..5], h.rows[1][2..5]);

    // best.toml holds the best row's values, as the shortest decimals.
    let b = h.best();
    let best = best_values(&d1);
    assert_eq!(
        best.iter().map(|(k, _)| k.as_str()).collect::<Vec<_>>(),
        keys
    );
    for (k, v) in &best {
        assert_eq!(*v, h.num(b, k), "{k}");
    }
    let best_toml = read(&d1, "best.toml");
    assert!(
        best_toml.contains(&format!("(evaluation {b}, generation ")),
        "{best_toml}"
    );
    // The search improved on the defaults, on the training set.
    assert!(h.num(b, "objective") < h.num(0, "objective"));
    let j_best = h.num(b, "objective");

    // best.toml's [fixed] pasted into a study of the training scenarios
    // (as its comment says it may be) gives the best row's objective.
    let study = format!(
        "system = \"{}\"\nstop = 1.0\nstep = 1e-3\n[metrics]\nt_from = 0.5\n\
         [grid]\n\"plant.dist_profile\" = [1, 2]\n{}",
        ssp("AfsmcLoop.ssp"),
        best_toml
    );
    let runner = Runner::new(Spec::parse(&study, Path::new(".")).unwrap()).unwrap();
    let rows = sweep::execute(&runner, &[0, 1], 2, false);
    let worst = rows
        .iter()
        .map(|r| {
            let m = r.metrics.unwrap_or_else(|| panic!("{}", r.status));
            m[0].max(m[1]).max(m[2])
        })
        .fold(0.0f64, f64::max);
    assert_eq!(worst, j_best, "{study}");

    // Its `-p` overrides through `afsmc simulate`, run by run, give the
    // same worst error, computed from the CSV.
    let overrides = best_toml
        .lines()
        .find_map(|l| l.trim_start_matches('#').trim().strip_prefix("-p "))
        .expect("the -p line of best.toml");
    let overrides: Vec<String> = format!("-p {overrides}")
        .split_whitespace()
        .map(str::to_owned)
        .collect();
    assert_eq!(overrides.len(), 2 * keys.len(), "{overrides:?}");
    let mut worst = 0.0f64;
    for profile in [1, 2] {
        let csv = tmp(&format!("simulate_{profile}.csv"));
        let mut args: Vec<String> = [
            "simulate",
            &ssp("AfsmcLoop.ssp"),
            "--stop",
            "1.0",
            "--step",
            "1e-3",
            "-p",
            &format!("plant.dist_profile={profile}"),
            "-o",
            csv.to_str().unwrap(),
        ]
        .map(str::to_owned)
        .to_vec();
        args.extend(overrides.iter().cloned());
        for i in 1..=3 {
            for v in ["plant.X", "controller.Xd"] {
                args.extend(["--record".to_owned(), format!("{v}[{i}]")]);
            }
        }
        let o = afsmc(&args.iter().map(String::as_str).collect::<Vec<_>>());
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        worst = worst.max(e_max_of_csv(&csv, 0.5));
    }
    assert_eq!(worst, j_best);
}

/// The plant's initial end-effector position, F(q0), from the q0 and link
/// lengths build/ArmPlant.fmu declares.
fn initial_position() -> [f64; 3] {
    let p = |v: &str| fmu_start("ArmPlant", v);
    let (q1, q2, q3) = (p("q0[1]"), p("q0[2]"), p("q0[3]"));
    let (d1, a2, a3) = (p("d1"), p("a2"), p("a3"));
    let rho = a2 * q2.cos() + a3 * (q2 + q3).cos();
    [
        q1.cos() * rho,
        q1.sin() * rho,
        d1 + a2 * q2.sin() + a3 * (q2 + q3).sin(),
    ]
}

/// The computed-torque loop holding a pose: the reference is still, at the
/// plant's initial position; the ideal torque drive, no disturbance; the
/// plant carries a payload (m[2] = 4.2 kg, m[3] = 2.8 kg against the
/// nominal model's 3 and 2). With t_from = 0, J is the largest deviation
/// from the pose over the run.
const HOLD: &str = r#"stop = 0.5
step = 1e-3
[fixed]
"plant.actuation" = 2
"plant.dist_profile" = 0
"plant.m[2]" = 4.2
"plant.m[3]" = 2.8
"controller.path_amplitude[1]" = 0.0
"controller.path_amplitude[2]" = 0.0
"controller.path_amplitude[3]" = 0.0
"#;

/// The optimum is known from the physics, and checked through the same
/// FMUs. At rest the computed-torque law's torque is its nominal model's
/// gravity torque (plus the PID's, zero while the arm is on the reference).
/// Gravity is linear in the link masses and, at this pose, the joint 2 and
/// joint 3 torques determine m[2] and m[3]: so the nominal torque equals
/// the plant's, and the arm stays still (J = 0 to rounding), only at
/// m_hat[2] = 4.2, m_hat[3] = 2.8; anywhere else it sags before the PID
/// pulls it back (J > 0). Since J >= 0 this is the global minimum. (On a
/// moving path the sampled-data lag has its own optimum, away from the
/// true masses; holding a pose has none.)
///
/// The tolerance is the spacing h of a grid around the optimum, h = 0.01 kg
/// (10 g, a fraction of a percent of each mass): the grid's centre must
/// give J = 0, each of its 8 neighbours J > 0, and the tuner's best must
/// lie within h of the centre on each axis and beat every neighbour, i.e.
/// the search resolves the optimum better than the grid does.
#[test]
fn the_search_finds_a_known_optimum() {
    let (m2, m3, h) = (4.2, 2.8, 0.01);
    let x0 = initial_position();
    let mut common = format!("system = \"{}\"\n{HOLD}", ssp("ComputedTorqueLoop.ssp"));
    for (i, x) in x0.iter().enumerate() {
        common.push_str(&format!("\"controller.path_centre[{}]\" = {x:?}\n", i + 1));
    }
    common.push_str("[metrics]\nt_from = 0.0\n");

    // The grid around the optimum, through the study runner.
    let grid = format!(
        "{common}[grid]\n\"controller.m_hat[2]\" = [{:?}, {m2:?}, {:?}]\n\
         \"controller.m_hat[3]\" = [{:?}, {m3:?}, {:?}]\n",
        m2 - h,
        m2 + h,
        m3 - h,
        m3 + h
    );
    let runner = Runner::new(Spec::parse(&grid, Path::new(".")).unwrap()).unwrap();
    let rows = sweep::execute(&runner, &(0..9).collect::<Vec<_>>(), 2, false);
    let j: Vec<f64> = rows
        .iter()
        .map(|r| {
            let m = r.metrics.unwrap_or_else(|| panic!("{}", r.status));
            m[0].max(m[1]).max(m[2])
        })
        .collect();
    assert!(j[4] < 1e-12, "J at the true masses: {}", j[4]);
    let ring = j
        .iter()
        .enumerate()
        .filter(|&(k, _)| k != 4)
        .map(|(_, &v)| v)
        .fold(f64::INFINITY, f64::min);
    assert!(ring > 1e3 * j[4].max(1e-15), "{j:?}");

    // The search: from the nominal masses (the FMU's start values, 3 and
    // 2), 60 generations of 6, 2 threads.
    let text = format!(
        "seed = 1\nbudget = 361\npopulation = 6\nsigma = 0.3\n{common}\
         [tune]\n\"controller.m_hat[2]\" = {{ bounds = [2.0, 6.0] }}\n\
         \"controller.m_hat[3]\" = {{ bounds = [1.0, 4.0] }}\n\
         [training]\nruns = 1\n[heldout]\nruns = 1\n"
    );
    let mut tuner = Tuner::new(TuneSpec::parse(&text, Path::new(".")).unwrap()).unwrap();
    assert_eq!(tuner.defaults(), vec![3.0, 2.0]);
    tuner.run(2, false).unwrap();
    assert_eq!(tuner.history.len(), 361);
    let best = tuner.best().unwrap().clone();
    let (b2, b3) = (best.values[0], best.values[1]);
    assert!(
        (b2 - m2).abs() < h && (b3 - m3).abs() < h,
        "best m_hat = ({b2}, {b3}), J = {}; the optimum is ({m2}, {m3})",
        best.objective
    );
    assert!(
        best.objective < ring,
        "best J = {} is not below the grid's neighbours' {ring}",
        best.objective
    );
    // The defaults are far off: the search did the work.
    assert!(tuner.history[0].objective > 10.0 * ring);
    // The held-out set is the same scenario: it reruns the best values.
    let held = tuner.result.as_ref().expect("the held-out runs");
    assert_eq!(held.tuned.values, best.values);
    assert_eq!(held.tuned.objective, best.objective);
    assert_eq!(held.defaults.objective, tuner.history[0].objective);

    // Started at the optimum, nothing beats it: the best is the defaults
    // (the earliest on a tie), and the held-out runs still compare both.
    let at_optimum = text
        .replace("[2.0, 6.0] }", &format!("[2.0, 6.0], start = {m2:?} }}"))
        .replace("[1.0, 4.0] }", &format!("[1.0, 4.0], start = {m3:?} }}"))
        .replace("budget = 361", "budget = 13");
    let mut tuner = Tuner::new(TuneSpec::parse(&at_optimum, Path::new(".")).unwrap()).unwrap();
    tuner.run(2, false).unwrap();
    assert_eq!(tuner.history.len(), 13);
    let best = tuner.best().unwrap();
    assert_eq!((best.eval, best.values.clone()), (0, vec![m2, m3]));
    assert!(tuner.history[1..]
        .iter()
        .all(|e| e.objective > best.objective));
    let held = tuner.result.as_ref().expect("the held-out runs");
    assert_eq!(held.tuned.values, held.defaults.values);
    assert_eq!(held.tuned.objective, held.defaults.objective);
}

/// AfsmcController refuses an initial switching bound above its upper
/// bound, P0[1] > P_max[1], at initialisation: tuning P0[1] over [0, 0.6]
/// around P_max[1] = 0.2 makes two thirds of the box fail. The loop's J is
/// about 0.024 m here.
fn failing_spec(failure: f64) -> String {
    format!(
        r#"system = "{}"
stop = 0.3
seed = 2
budget = 98
population = 6
sigma = 0.5
[tune]
"controller.P0[1]" = {{ bounds = [0.0, 0.6] }}
"controller.alpha[1]" = {{ bounds = [5.0, 80.0], scale = "log" }}
[objective]
failure = {failure:?}
[metrics]
t_from = 0.1
[training]
grid = {{ "plant.dist_profile" = [1, 2] }}
[heldout]
runs = 1
"#,
        ssp("AfsmcLoop.ssp")
    )
}

#[test]
fn a_failing_run_is_penalised_and_the_search_goes_on() {
    let p_max = fmu_start("AfsmcController", "P_max[1]");
    assert!(p_max > 0.0 && p_max < 0.6, "P_max[1] = {p_max}");
    let spec = write_spec("failing.toml", &failing_spec(0.5));
    let d = tmp("failing");
    let out = tune(&spec, &d, "2");
    let h = History::read(&d);
    // 98 runs of 2: the defaults and 8 generations of 6, all of them.
    assert_eq!(h.rows.len(), 1 + 8 * 6);
    assert_eq!(h.get(h.rows.len() - 1, "generation"), "8");
    let (mut ok, mut failed, mut last_failure, mut ok_after) = (0, 0, 0, false);
    for r in 0..h.rows.len() {
        let p0 = h.num(r, "controller.P0[1]");
        let status = h.get(r, "status");
        if status == "ok" {
            assert!(p0 <= p_max, "{:?}", h.rows[r]);
            assert_eq!(h.get(r, "failed"), "0");
            assert!(h.num(r, "objective") < 0.5, "{:?}", h.rows[r]);
            ok += 1;
            ok_after |= failed > 0 && r > last_failure;
        } else {
            // Both training runs refuse; the status is the first one's,
            // with the FMU's message naming the parameter and its value.
            assert!(p0 > p_max, "{:?}", h.rows[r]);
            assert_eq!(h.get(r, "failed"), "2", "{:?}", h.rows[r]);
            assert!(status.starts_with("run 0: controller: "), "{status}");
            for w in [
                "P0[1]".to_owned(),
                format!("P_max[1] = {p_max}"),
                h.get(r, "controller.P0[1]").to_owned(),
            ] {
                assert!(status.contains(&w), "no `{w}` in `{status}`");
            }
            assert_eq!(h.num(r, "objective"), 0.5);
            for c in ["error", "sat_frac", "u_tv"] {
                assert_eq!(h.get(r, c), "", "{:?}", h.rows[r]);
            }
            failed += 1;
            last_failure = r;
        }
    }
    assert!(failed >= 3 && ok >= 3, "{failed} failed, {ok} ok");
    assert!(ok_after, "no feasible evaluation after the first failure");
    let b = h.best();
    assert_eq!(h.get(b, "status"), "ok");
    assert!(h.num(b, "controller.P0[1]") <= p_max);
    // The held-out runs of the best values succeed.
    let md = std::fs::read_to_string(d.join("heldout.md")).unwrap();
    let tuned = md
        .lines()
        .find(|l| l.starts_with("| held-out | tuned |"))
        .unwrap_or_else(|| panic!("{md}"));
    assert!(tuned.ends_with("| 0 |"), "{tuned}");
    assert!(out.contains("49 evaluations"), "{out}");
}

/// A failure cheaper than every feasible J (0.001 m against about 0.024 m)
/// makes the refused region the search's favourite, which is the penalty
/// doing what it was told; but the values the FMU refuses must not be
/// reported as the tuned ones: best.toml and the held-out comparison take
/// the best evaluation whose runs all succeeded.
///
/// Fails until src/tune picks the best among feasible evaluations: it now
/// names a refused evaluation (P0[1] = 0.346 > P_max[1]) as tuned, and
/// heldout.md calls it better than the defaults with both of its held-out
/// runs failed.
#[test]
fn a_cheap_failure_is_never_the_tuned_result() {
    let spec = write_spec("cheap.toml", &failing_spec(0.001));
    let d = tmp("cheap");
    tune(&spec, &d, "2");
    let h = History::read(&d);
    assert!(
        (0..h.rows.len()).any(|r| h.get(r, "status") != "ok"),
        "no failed evaluation: the case tests nothing"
    );
    let p_max = fmu_start("AfsmcController", "P_max[1]");
    let best = best_values(&d);
    assert_eq!(best[0].0, "controller.P0[1]");
    assert!(
        best[0].1 <= p_max,
        "best.toml recommends P0[1] = {}, which the FMU refuses (P_max[1] = {p_max})",
        best[0].1
    );
    let md = std::fs::read_to_string(d.join("heldout.md")).unwrap();
    let tuned = md
        .lines()
        .find(|l| l.starts_with("| held-out | tuned |"))
        .unwrap_or_else(|| panic!("{md}"));
    assert!(tuned.ends_with("| 0 |"), "{tuned}");
}

/// A spec's `include`: a refusal inside the included file names that file
/// and its own line; a key of an included set that the model descriptions
/// refuse is named by the spec's include line (the spec's own lines say
/// something else there); and the included sets are the ones run.
#[test]
fn an_included_file_is_named_where_its_refusals_are() {
    let sets = |random_key: &str| {
        format!(
            "[training]\ngrid = {{ \"plant.dist_profile\" = [1, 2] }}\n\n[training.random]\n\"{random_key}\" = {{ uniform = [1.6, 2.4] }}\n\n[heldout]\nseed = 3\n"
        )
    };
    let spec = |include: &str| {
        format!(
            "system = \"{}\"\nstop = 3.0\nbudget = 100\ninclude = \"{include}\"\n[tune]\n\"controller.alpha[1]\" = {{ bounds = [1.0, 100.0], scale = \"log\" }}\n",
            ssp("AfsmcLoop.ssp")
        )
    };
    let err = |s: &Path| match TuneSpec::read(s).and_then(Tuner::new) {
        Ok(_) => panic!("{} was accepted", s.display()),
        Err(e) => (e.line, e.message),
    };

    // Not a variable of the plant: the model descriptions' check names the
    // spec's line 4, the include.
    write_spec("inc_bad_key.toml", &sets("plant.mass[3]"));
    let s = write_spec("spec_bad_key.toml", &spec("inc_bad_key.toml"));
    let (line, message) = err(&s);
    assert_eq!(line, 4, "{message}");
    assert!(
        message.contains("`plant` declares no variable `mass[3]`"),
        "{message}"
    );

    // Refused by the parser inside the included file: the spec's include
    // line, then the included file's path and its line 5.
    write_spec(
        "inc_bad_draw.toml",
        &sets("plant.m[3]").replace("uniform = [1.6, 2.4]", "uniform = [2.4, 1.6]"),
    );
    let s = write_spec("spec_bad_draw.toml", &spec("inc_bad_draw.toml"));
    let (line, message) = err(&s);
    assert_eq!(line, 4, "{message}");
    let inc = tmp("inc_bad_draw.toml").display().to_string();
    assert!(message.starts_with(&format!("in {inc}:5: ")), "{message}");
    assert!(message.contains("is empty"), "{message}");

    // A good include: its sets are the spec's, and the include is one of
    // the files the spec reads (what a Dask client ships).
    write_spec("inc_good.toml", &sets("plant.m[3]"));
    let s = write_spec("spec_good.toml", &spec("inc_good.toml"));
    let t = Tuner::new(TuneSpec::read(&s).unwrap()).unwrap();
    assert_eq!(t.training().len(), 2);
    assert_eq!(t.heldout().len(), 2);
    assert_eq!(t.heldout().spec.seed, 3);
    assert_eq!(t.spec.files().last(), Some(&tmp("inc_good.toml")));
}
