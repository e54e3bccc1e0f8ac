"""Hand-written lines of the FMU adapters before (commit 1e6cb73) and now:
lines of code without blank lines, comment lines (`//`, `#` in TOML) and the
`#[cfg(test)] mod tests` module. Prints the table of docs/fmi.md,
section "Hand-written lines per adapter". Run from the repository root."""
import subprocess

BEFORE = "1e6cb73"
ROWS = [
    ("ArmPlant adapter", "crates/fmus/src/arm_plant.rs"),
    ("AfsmcController adapter", "crates/fmus/src/afsmc_controller.rs"),
    ("TorqueAfsmcController adapter", "crates/fmus/src/torque_afsmc_controller.rs"),
    ("shared rows and blocks", "crates/fmus/src/common.rs"),
    ("sampled-data adapter", "crates/fmus/src/sampled.rs"),
    ("crate root (Vec3Values, the one list)", "crates/fmus/src/lib.rs"),
    ("JointPidController adapter", "crates/fmus/src/joint_pid_controller.rs"),
    ("JointPid law (no FMI)", "crates/model/src/control/joint_pid.rs"),
    ("JointPidController cdylib", "fmus/joint_pid_controller/src/lib.rs"),
    ("JointPidController cdylib manifest", "fmus/joint_pid_controller/Cargo.toml"),
    ("ComputedTorqueController adapter", "crates/fmus/src/computed_torque_controller.rs"),
    ("ComputedTorque law (no FMI)", "crates/model/src/control/computed_torque.rs"),
    ("ComputedTorqueController cdylib", "fmus/computed_torque_controller/src/lib.rs"),
    ("ComputedTorqueController cdylib manifest", "fmus/computed_torque_controller/Cargo.toml"),
]


def count(text, path):
    marker = "#[cfg(test)]\nmod tests"
    if marker in text:
        text = text[: text.index(marker)]
    comment = "#" if path.endswith(".toml") else "//"
    lines = (ln.strip() for ln in text.split("\n"))
    return sum(1 for ln in lines if ln and not ln.startswith(comment))


def at(rev, path):
    if rev is None:
        try:
            with open(path) as f:
                return f.read()
        except FileNotFoundError:
            return ""
    r = subprocess.run(["git", "show", f"{rev}:{path}"], capture_output=True, text=True)
    return r.stdout


print("| file | what | before | after |")
print("| --- | --- | --- | --- |")
for what, path in ROWS:
    before = count(at(BEFORE, path), path)
    print(f"| `{path}` | {what} | {before or '-'} | {count(at(None, path), path)} |")
