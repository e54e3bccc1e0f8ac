//! The processor-in-the-loop (PIL) link of the afsmc controllers
//! (docs/embedded.md): the messages the host and the firmware exchange,
//! their framing on a byte stream, and [`Controller`], the one of the
//! controller laws that the firmware runs.
//!
//! The messages carry the model's own types (`AfsmcParams`,
//! `AfsmcInputs`, ...): what the FMU computes from its variables is what
//! crosses the link, serialized by postcard, whose fixed-width
//! little-endian `f64` keeps every bit. A frame is one message in COBS,
//! ended by a 0x00 byte, so that a reader that starts in the middle of a
//! stream finds the next frame.
//!
//! The host asks and the target answers, one [`Reply`] per [`Request`]:
//! - [`Request::Hello`]: which core, and the tick calibration;
//! - [`Request::Configure`]: the law and its parameters, validated on the
//!   target by the same code as in the FMU (the host validates them too
//!   and reports its own message, since the target formats no floats);
//! - [`Request::Command`] and [`Request::Advance`]: the FMU's
//!   Initialization Mode command and its doStep, with the update's cost
//!   in SysTick ticks;
//! - [`Request::Report`]: the stack's high-water mark and the tick totals.
//!
//! The crate is `no_std` without its default `std` feature; the firmware
//! builds it so.

#![cfg_attr(not(any(feature = "std", test)), no_std)]

use afsmc_model::control::{
    Afsmc, AfsmcInputs, AfsmcOutputs, AfsmcParams, ComputedTorque, ComputedTorqueInputs,
    ComputedTorqueOutputs, ComputedTorqueParams, ControlError, JointPid, JointPidInputs,
    JointPidOutputs, JointPidParams, TorqueAfsmc, TorqueAfsmcInputs, TorqueAfsmcOutputs,
    TorqueAfsmcParams,
};
use afsmc_model::physics::KinematicsError;
pub use afsmc_model::physics::ParamError;
use serde::{Deserialize, Serialize};

/// The protocol's version, checked in [`Reply::Hello`]: a host and a
/// firmware of different versions refuse each other rather than
/// misreading frames.
pub const PROTOCOL: u16 = 1;

/// The largest frame either side sends or accepts, COBS and delimiter
/// included (the computed-torque configuration, the largest message, is
/// about 600 bytes).
pub const MAX_FRAME: usize = 1024;

/// Declares, for every law, its arm of [`Config`], [`Inputs`],
/// [`Outputs`] and [`Controller`], and the dispatch between them: the one
/// list of the laws the firmware runs.
macro_rules! laws {
    ($($law:ident: $params:ty, $inputs:ty, $outputs:ty;)+) => {
        /// A law and its parameters.
        // Unboxed: the target has no allocator, and holds one at a time.
        #[allow(clippy::large_enum_variant)]
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub enum Config {
            $($law($params),)+
        }

        /// The inputs of an update, held at t.
        #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
        pub enum Inputs {
            $($law($inputs),)+
        }

        /// An update's command and diagnostics.
        #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
        pub enum Outputs {
            $($law($outputs),)+
        }

        /// The law the target runs, built from a [`Config`].
        #[derive(Clone, Debug)]
        pub enum Controller {
            $($law($law),)+
        }

        impl Controller {
            /// The law of `config`, its parameters validated.
            pub fn new(config: &Config) -> Result<Self, ParamError> {
                Ok(match config {
                    $(Config::$law(p) => Controller::$law($law::new(p.clone())?),)+
                })
            }

            /// The command for [t, t + h] without advancing the state
            /// (the FMU's Initialization Mode).
            pub fn command(&self, t: f64, inputs: &Inputs) -> Result<Outputs, Fault<'static>> {
                match (self, inputs) {
                    $((Controller::$law(c), Inputs::$law(i)) => {
                        c.output(t, i).map(Outputs::$law).map_err(Fault::from)
                    })+
                    #[allow(unreachable_patterns)]
                    _ => Err(Fault::WrongInputs),
                }
            }

            /// The command for [t, t + h], then the state advanced over
            /// h (the FMU's doStep).
            pub fn advance(
                &mut self,
                t: f64,
                h: f64,
                inputs: &Inputs,
            ) -> Result<Outputs, Fault<'static>> {
                match (self, inputs) {
                    $((Controller::$law(c), Inputs::$law(i)) => {
                        c.step(t, h, i).map(Outputs::$law).map_err(Fault::from)
                    })+
                    #[allow(unreachable_patterns)]
                    _ => Err(Fault::WrongInputs),
                }
            }

            /// Bytes of the law's data: its parameters, what it derives
            /// from them once, and its state.
            pub fn size(&self) -> usize {
                match self {
                    $(Controller::$law(c) => core::mem::size_of_val(c),)+
                }
            }
        }
    };
}

laws! {
    Afsmc: AfsmcParams, AfsmcInputs, AfsmcOutputs;
    TorqueAfsmc: TorqueAfsmcParams, TorqueAfsmcInputs, TorqueAfsmcOutputs;
    JointPid: JointPidParams, JointPidInputs, JointPidOutputs;
    ComputedTorque: ComputedTorqueParams, ComputedTorqueInputs, ComputedTorqueOutputs;
}

/// What the host asks.
// Unboxed: the target has no allocator, and decodes one at a time.
#[allow(clippy::large_enum_variant)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Request {
    Hello,
    /// Builds the law; the state starts afresh.
    Configure(Config),
    /// The command at t from `inputs`, the state kept.
    Command {
        t: f64,
        inputs: Inputs,
    },
    /// The command at t from `inputs`, then the state advanced over h.
    Advance {
        t: f64,
        h: f64,
        inputs: Inputs,
    },
    Report,
}

/// What the target answers. Strings are borrowed from the frame (on the
/// target they are the law's static names).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Reply<'a> {
    Hello {
        protocol: u16,
        /// The core's name from CPUID: `cortex-m7` or `cortex-m4`.
        core: &'a str,
        /// The core the image was built for (`cortex-m7`, `cortex-m4f`):
        /// an M4F image runs on an M7, slower, and an M7 image faults on
        /// an M4F at its first double-precision instruction.
        built_for: &'a str,
        /// SysTick ticks of [`CALIBRATION_INSTRUCTIONS`] instructions: under
        /// QEMU's `-icount`, the instructions per tick.
        calibration_ticks: u32,
    },
    /// The law is built; `size` bytes of [`Controller::size`].
    Configured {
        size: u32,
    },
    /// The parameter the target's validation refused (its FMI name's
    /// parts, as in [`ParamName`](afsmc_model::physics::ParamName)).
    Refused {
        name: &'a str,
        element: Option<u8>,
        nominal: bool,
    },
    /// An update's outputs and its SysTick ticks.
    Outputs {
        outputs: Outputs,
        ticks: u32,
    },
    /// An update the law refused.
    Failed(Fault<'a>),
    Report(Report),
    /// A request the target could not decode, or one before `Configure`.
    Malformed,
}

/// The instructions of the firmware's calibration loop (two per pass).
pub const CALIBRATION_INSTRUCTIONS: u32 = 2_000_000;

/// The cost totals since the last [`Request::Configure`], and the stack.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Report {
    pub updates: u32,
    pub ticks_total: u64,
    pub ticks_max: u32,
    /// Bytes of the stack ever used since boot (stack painting).
    pub stack_peak: u32,
    /// Bytes of the stack region.
    pub stack_size: u32,
}

/// Why an update failed: [`ControlError`] with its names borrowed, since
/// a message crosses the link as its parts, not as text.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Fault<'a> {
    NonFiniteInput {
        name: &'a str,
        index: u8,
    },
    BadTime {
        t: f64,
        h: f64,
    },
    Singular {
        unreachable: bool,
        what: &'a str,
        measure: f64,
    },
    Unreachable {
        distance: f64,
        min_reach: f64,
        max_reach: f64,
    },
    NotFinite {
        unreachable: bool,
    },
    NonFiniteCommand,
    /// The inputs are another law's.
    WrongInputs,
}

impl From<ControlError> for Fault<'static> {
    fn from(e: ControlError) -> Self {
        let kinematics = |unreachable: bool, k: KinematicsError| match k {
            KinematicsError::Singular { what, measure } => Fault::Singular {
                unreachable,
                what,
                measure,
            },
            KinematicsError::Unreachable {
                distance,
                min_reach,
                max_reach,
            } => Fault::Unreachable {
                distance,
                min_reach,
                max_reach,
            },
            KinematicsError::NotFinite => Fault::NotFinite { unreachable },
        };
        match e {
            ControlError::NonFiniteInput { name, index } => Fault::NonFiniteInput {
                name,
                index: index as u8,
            },
            ControlError::BadTime { t, h } => Fault::BadTime { t, h },
            ControlError::Singular(k) => kinematics(false, k),
            ControlError::Unreachable(k) => kinematics(true, k),
            ControlError::NonFiniteCommand => Fault::NonFiniteCommand,
        }
    }
}

impl<'a> Reply<'a> {
    /// The refusal of `e`.
    pub fn refused(e: &ParamError) -> Reply<'static> {
        Reply::Refused {
            name: e.name.base,
            element: e.name.element,
            nominal: e.name.nominal,
        }
    }
}

/// Encodes `msg` as one frame into `buf`; the frame's bytes, delimiter
/// included.
pub fn encode<'b, T: Serialize>(msg: &T, buf: &'b mut [u8]) -> postcard::Result<&'b mut [u8]> {
    postcard::to_slice_cobs(msg, buf)
}

/// Decodes the frame in `frame` (its bytes up to the delimiter, which may
/// be included), in place.
pub fn decode<'b, T: Deserialize<'b>>(frame: &'b mut [u8]) -> postcard::Result<T> {
    postcard::from_bytes_cobs(frame)
}

#[cfg(test)]
mod tests {
    use super::*;
    use afsmc_model::control::JointPidParams;

    #[test]
    fn every_request_fits_a_frame_and_round_trips() {
        let configs = [
            Config::Afsmc(AfsmcParams::default()),
            Config::TorqueAfsmc(TorqueAfsmcParams::default()),
            Config::JointPid(JointPidParams::default()),
            Config::ComputedTorque(ComputedTorqueParams::default()),
        ];
        let mut buf = [0u8; MAX_FRAME];
        for c in configs {
            let r = Request::Configure(c);
            let frame = encode(&r, &mut buf).unwrap();
            assert_eq!(frame.last(), Some(&0), "a frame ends with its delimiter");
            assert_eq!(frame.iter().filter(|b| **b == 0).count(), 1);
            let back: Request = decode(frame).unwrap();
            assert_eq!(back, r);
        }
    }

    #[test]
    fn every_bit_of_an_f64_crosses() {
        let mut inputs = AfsmcInputs::default();
        inputs.x[0] = f64::from_bits(0x3FF0_0000_0000_0001);
        inputs.q[2] = -0.0;
        inputs.i[1] = f64::MIN_POSITIVE / 3.0; // subnormal
        let r = Request::Advance {
            t: 0.1 + 0.2,
            h: 1e-3,
            inputs: Inputs::Afsmc(inputs),
        };
        let mut buf = [0u8; MAX_FRAME];
        let frame = encode(&r, &mut buf).unwrap();
        let Request::Advance {
            t,
            inputs: Inputs::Afsmc(back),
            ..
        } = decode(frame).unwrap()
        else {
            panic!("not an Advance");
        };
        assert_eq!(t.to_bits(), (0.1f64 + 0.2).to_bits());
        for (a, b) in back
            .x
            .iter()
            .chain(&back.q)
            .chain(&back.i)
            .zip(inputs.x.iter().chain(&inputs.q).chain(&inputs.i))
        {
            assert_eq!(a.to_bits(), b.to_bits());
        }
    }

    #[test]
    fn the_controller_is_the_law() {
        let p = JointPidParams::default();
        let mut direct = JointPid::new(p).unwrap();
        let mut c = Controller::new(&Config::JointPid(p)).unwrap();
        let inputs = JointPidInputs {
            q: nalgebra::Vector3::new(0.1, 0.2, -0.3),
            ..Default::default()
        };
        for k in 0..5 {
            let t = k as f64 * 1e-3;
            let Outputs::JointPid(o) = c.advance(t, 1e-3, &Inputs::JointPid(inputs)).unwrap()
            else {
                panic!("not the joint PID's outputs");
            };
            assert_eq!(o, direct.step(t, 1e-3, &inputs).unwrap());
        }
        assert_eq!(
            c.command(0.0, &Inputs::Afsmc(AfsmcInputs::default())),
            Err(Fault::WrongInputs)
        );
    }

    #[test]
    fn a_refusal_names_the_parameter() {
        let mut p = JointPidParams::default();
        p.kp[1] = -1.0;
        let e = Controller::new(&Config::JointPid(p)).unwrap_err();
        let Reply::Refused { name, element, .. } = Reply::refused(&e) else {
            panic!("not a refusal");
        };
        assert_eq!((name, element), (e.name.base, Some(2)));
    }
}
