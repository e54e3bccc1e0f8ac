//! The project's closed loops as SSP systems (variable names: README,
//! "The FMUs' interfaces"): the voltage AFSMC, the torque baseline on each of the
//! plant's three torque drives, the joint PID on the voltage-driven
//! plant, and the computed-torque controller through the PI current drive.
//!
//! Each loop is written twice: `build/<Loop>.ssp` with the FMI 2.0 FMUs
//! of `build/`, connected element by element (`q[1]` -> `q[1]`, ...), and
//! `build/fmi3/<Loop>.ssp` with the FMI 3.0 FMUs of `build/fmi3/`,
//! connected array to array (`q` -> `q`): an SSP 1.0 connector names an
//! FMU variable, and in FMI 3.0 the variable is the array (its elements
//! have no variable of their own). Same system name, components, order,
//! parameter bindings and default experiment.

use std::path::{Path, PathBuf};

use super::{Kind, SspComponent, SspSystem, SspValue};
use crate::master::{Component, Connection, Parameter, System};

/// File names of the packaged FMUs and systems in `build/`.
pub const ARM_PLANT_FMU: &str = "ArmPlant.fmu";
pub const AFSMC_CONTROLLER_FMU: &str = "AfsmcController.fmu";
pub const TORQUE_CONTROLLER_FMU: &str = "TorqueAfsmcController.fmu";
pub const JOINT_PID_CONTROLLER_FMU: &str = "JointPidController.fmu";
pub const COMPUTED_TORQUE_CONTROLLER_FMU: &str = "ComputedTorqueController.fmu";
pub const AFSMC_LOOP_SSP: &str = "AfsmcLoop.ssp";
pub const AFSMC_FEED_FORWARD_LOOP_SSP: &str = "AfsmcFeedForwardLoop.ssp";
pub const TORQUE_LOOP_SSP: &str = "TorqueLoop.ssp";
pub const TORQUE_CURRENT_DRIVE_LOOP_SSP: &str = "TorqueCurrentDriveLoop.ssp";
pub const TORQUE_VOLTAGE_DRIVE_LOOP_SSP: &str = "TorqueVoltageDriveLoop.ssp";
pub const JOINT_PID_LOOP_SSP: &str = "JointPidLoop.ssp";
pub const COMPUTED_TORQUE_LOOP_SSP: &str = "ComputedTorqueLoop.ssp";
/// The folder of `build/` with the FMI 3.0 FMUs and their loops' SSPs
/// (`build/fmi3/ArmPlant.fmu`, `build/fmi3/AfsmcLoop.ssp`, ...).
pub const FMI3_DIR: &str = "fmi3";

/// How a loop's ports are connected.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wiring {
    /// One connection per element, `q[1]` -> `q[1]` (FMI 2.0 scalars; the
    /// master also resolves these names to FMI 3.0 array elements).
    Elements,
    /// One connection per port, `q` -> `q` (FMI 3.0 arrays; the master
    /// also resolves `q` to FMI 2.0's `q[1..3]`).
    Arrays,
}

/// Which closed loop.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoopKind {
    /// AfsmcController (voltage output, workspace feedback) + ArmPlant in
    /// voltage mode (actuation = 1): the paper's law, the FMU's default.
    Voltage,
    /// The same FMUs with the controller's `variant = 1`: the current
    /// feed-forward extension, which is not in the paper.
    VoltageFeedForward,
    /// TorqueAfsmcController (torque output, joint feedback) + ArmPlant in
    /// torque mode (actuation = 2, the ideal drive).
    Torque,
    /// The same controller through the PI current drive on the motors
    /// (actuation = 3).
    TorqueCurrentDrive,
    /// The same controller through the open-loop voltage drive on the
    /// motors (actuation = 4).
    TorqueVoltageDrive,
    /// JointPidController (voltage output, joint feedback q, qd) + ArmPlant
    /// in voltage mode (actuation = 1): the industrial default.
    JointPid,
    /// ComputedTorqueController (torque output, joint feedback q, qd, a
    /// nominal model) + ArmPlant through the PI current drive on the
    /// motors (actuation = 3): model-based control.
    ComputedTorque,
}

impl LoopKind {
    /// Every loop, in the order of the experiment's table.
    pub const ALL: [LoopKind; 7] = [
        LoopKind::Voltage,
        LoopKind::VoltageFeedForward,
        LoopKind::Torque,
        LoopKind::TorqueCurrentDrive,
        LoopKind::TorqueVoltageDrive,
        LoopKind::JointPid,
        LoopKind::ComputedTorque,
    ];

    /// Whether the torque baseline is the controller.
    pub fn is_torque(self) -> bool {
        matches!(
            self,
            LoopKind::Torque | LoopKind::TorqueCurrentDrive | LoopKind::TorqueVoltageDrive
        )
    }

    /// Whether the voltage AFSMC is the controller.
    pub fn is_voltage_afsmc(self) -> bool {
        matches!(self, LoopKind::Voltage | LoopKind::VoltageFeedForward)
    }

    /// Whether the controller works in joint space (it has an `elbow`
    /// parameter for the inverse kinematics of its set point).
    pub fn is_joint_space(self) -> bool {
        !self.is_voltage_afsmc()
    }

    /// The controller parameters the loop binds besides the FMU's start
    /// values (the SSP's and the master's).
    pub fn controller_parameters(self) -> &'static [(&'static str, i32)] {
        match self {
            LoopKind::VoltageFeedForward => &[("variant", 1)],
            _ => &[],
        }
    }

    /// `(plant output, controller input)` and `(controller output, plant
    /// input)` variable base names; each has components [1..3].
    fn wiring(self) -> (&'static [&'static str], &'static str) {
        match self {
            LoopKind::Voltage | LoopKind::VoltageFeedForward => (&["X", "q", "I"], "u"),
            LoopKind::JointPid => (&["q", "qd"], "u"),
            _ => (&["q", "qd"], "tau"),
        }
    }

    pub fn actuation(self) -> i32 {
        match self {
            LoopKind::Voltage | LoopKind::VoltageFeedForward | LoopKind::JointPid => 1,
            LoopKind::Torque => 2,
            LoopKind::TorqueCurrentDrive | LoopKind::ComputedTorque => 3,
            LoopKind::TorqueVoltageDrive => 4,
        }
    }

    pub fn controller_fmu(self) -> &'static str {
        match self {
            LoopKind::Voltage | LoopKind::VoltageFeedForward => AFSMC_CONTROLLER_FMU,
            LoopKind::JointPid => JOINT_PID_CONTROLLER_FMU,
            LoopKind::ComputedTorque => COMPUTED_TORQUE_CONTROLLER_FMU,
            _ => TORQUE_CONTROLLER_FMU,
        }
    }

    pub fn ssp_name(self) -> &'static str {
        match self {
            LoopKind::Voltage => AFSMC_LOOP_SSP,
            LoopKind::VoltageFeedForward => AFSMC_FEED_FORWARD_LOOP_SSP,
            LoopKind::Torque => TORQUE_LOOP_SSP,
            LoopKind::TorqueCurrentDrive => TORQUE_CURRENT_DRIVE_LOOP_SSP,
            LoopKind::TorqueVoltageDrive => TORQUE_VOLTAGE_DRIVE_LOOP_SSP,
            LoopKind::JointPid => JOINT_PID_LOOP_SSP,
            LoopKind::ComputedTorque => COMPUTED_TORQUE_LOOP_SSP,
        }
    }

    /// The system's name (the SSP file's stem).
    pub fn system_name(self) -> &'static str {
        self.ssp_name().trim_end_matches(".ssp")
    }

    /// The plant input the controller's command drives.
    pub fn command(self) -> &'static str {
        self.wiring().1
    }

    /// Whether the controller commands joint torques (`tau`).
    pub fn commands_torque(self) -> bool {
        self.command() == "tau"
    }
}

/// The connections of a loop as `(start element, start connector, end
/// element, end connector)`, element by element.
pub fn connections(kind: LoopKind) -> Vec<(String, String, String, String)> {
    connections_wired(kind, Wiring::Elements)
}

/// The connections of a loop, element by element or array to array.
pub fn connections_wired(kind: LoopKind, wiring: Wiring) -> Vec<(String, String, String, String)> {
    let (feedback, command) = kind.wiring();
    let names = |base: &str| -> Vec<String> {
        match wiring {
            Wiring::Elements => (1..=3).map(|i| format!("{base}[{i}]")).collect(),
            Wiring::Arrays => vec![base.to_owned()],
        }
    };
    let mut c = Vec::new();
    for name in feedback {
        for v in names(name) {
            c.push(("plant".into(), v.clone(), "controller".into(), v));
        }
    }
    for v in names(command) {
        c.push(("controller".into(), v.clone(), "plant".into(), v));
    }
    c
}

/// The loop as an SSP system: controller first (the Gauss-Seidel order),
/// the plant's `actuation` bound to the loop's mode, plus `extra`
/// parameters `(component, variable, value)`.
pub fn system(
    kind: LoopKind,
    plant_fmu: &Path,
    controller_fmu: &Path,
    stop_time: f64,
    extra: &[(&str, &str, SspValue)],
) -> SspSystem {
    system_wired(
        kind,
        plant_fmu,
        controller_fmu,
        stop_time,
        extra,
        Wiring::Elements,
    )
}

/// [`system`] with the connections of `wiring` (`Arrays` for FMI 3.0
/// FMUs).
pub fn system_wired(
    kind: LoopKind,
    plant_fmu: &Path,
    controller_fmu: &Path,
    stop_time: f64,
    extra: &[(&str, &str, SspValue)],
    wiring: Wiring,
) -> SspSystem {
    let conns = connections_wired(kind, wiring);
    let connectors = |comp: &str| -> Vec<(String, Kind)> {
        conns
            .iter()
            .flat_map(|(se, sc, ee, ec)| {
                let mut v = Vec::new();
                if se == comp {
                    v.push((sc.clone(), Kind::Output));
                }
                if ee == comp {
                    v.push((ec.clone(), Kind::Input));
                }
                v
            })
            .collect()
    };
    let params = |comp: &str| -> Vec<(String, SspValue)> {
        let mut p = Vec::new();
        if comp == "plant" {
            p.push(("actuation".to_owned(), SspValue::Integer(kind.actuation())));
        }
        if comp == "controller" {
            for (n, v) in kind.controller_parameters() {
                p.push(((*n).to_owned(), SspValue::Integer(*v)));
            }
        }
        for (c, n, v) in extra {
            if *c == comp {
                p.retain(|(m, _)| m != n);
                p.push(((*n).to_owned(), v.clone()));
            }
        }
        p
    };
    SspSystem {
        name: kind.system_name().into(),
        components: vec![
            SspComponent {
                name: "controller".into(),
                fmu: controller_fmu.to_path_buf(),
                connectors: connectors("controller"),
                parameters: params("controller"),
            },
            SspComponent {
                name: "plant".into(),
                fmu: plant_fmu.to_path_buf(),
                connectors: connectors("plant"),
                parameters: params("plant"),
            },
        ],
        connections: conns,
        start_time: 0.0,
        stop_time,
    }
}

/// Writes every loop's SSP (`AfsmcLoop.ssp`, `AfsmcFeedForwardLoop.ssp`,
/// `TorqueLoop.ssp`,
/// `TorqueCurrentDriveLoop.ssp`, `TorqueVoltageDriveLoop.ssp`,
/// `JointPidLoop.ssp`, `ComputedTorqueLoop.ssp`) into
/// `build_dir` from the FMUs there; returns their paths.
pub fn write_all(build_dir: &Path, stop_time: f64) -> std::io::Result<Vec<PathBuf>> {
    write_loops(build_dir, stop_time, Wiring::Elements)
}

/// Writes every loop's SSP with the FMI 3.0 FMUs of `build_dir/fmi3/`
/// into `build_dir/fmi3/` (`fmi3/AfsmcLoop.ssp`, ...), connected array to
/// array; returns their paths.
pub fn write_all_fmi3(build_dir: &Path, stop_time: f64) -> std::io::Result<Vec<PathBuf>> {
    write_loops(&build_dir.join(FMI3_DIR), stop_time, Wiring::Arrays)
}

fn write_loops(dir: &Path, stop_time: f64, wiring: Wiring) -> std::io::Result<Vec<PathBuf>> {
    let plant = dir.join(ARM_PLANT_FMU);
    let mut out = Vec::new();
    for kind in LoopKind::ALL {
        let ctrl = dir.join(kind.controller_fmu());
        for f in [&plant, &ctrl] {
            if !f.is_file() {
                return Err(std::io::Error::new(
                    std::io::ErrorKind::NotFound,
                    format!("{} is missing: run `afsmc package` first", f.display()),
                ));
            }
        }
        let path = dir.join(kind.ssp_name());
        system_wired(kind, &plant, &ctrl, stop_time, &[], wiring).write(&path)?;
        out.push(path);
    }
    Ok(out)
}

/// The same loop for the master without an SSP: two FMUs wired as
/// [`connections`] says, controller first, the plant's `actuation` set.
/// The element names fit FMI 2.0 and FMI 3.0 FMUs alike, so either (or
/// one of each) may be given.
pub fn master_system(kind: LoopKind, plant: PathBuf, controller: PathBuf) -> System {
    let mut s = System {
        name: kind.system_name().into(),
        components: vec![
            Component {
                name: "controller".into(),
                fmu: controller,
            },
            Component {
                name: "plant".into(),
                fmu: plant,
            },
        ],
        ..Default::default()
    };
    s.connections = connections(kind)
        .into_iter()
        .map(|(a, b, c, d)| Connection {
            from_component: a,
            from_var: b,
            to_component: c,
            to_var: d,
        })
        .collect();
    s.set_parameter(Parameter {
        component: "plant".into(),
        variable: "actuation".into(),
        value: kind.actuation().to_string(),
    });
    for (n, v) in kind.controller_parameters() {
        s.set_parameter(Parameter {
            component: "controller".into(),
            variable: (*n).into(),
            value: v.to_string(),
        });
    }
    s
}
