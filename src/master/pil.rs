//! Processor-in-the-loop (docs/embedded.md): a controller instance whose
//! law runs in the firmware on an emulated Cortex-M, every step.
//!
//! The master boots the firmware under `qemu-system-arm` with the board's
//! UART connected to a socket it listens on, and keeps the controller
//! FMU's variables itself (its FMI 2.0 table, from crates/fmus): a set or
//! get moves values as the FMU's would; the parameters are sent as the
//! law's own parameter type when the law is built, and every doStep sends
//! the inputs held at t and publishes the outputs the target computed.
//! The calls are the FMU's ([`afsmc_fmus::sampled::Sampled`]): the
//! Initialization Mode command from a get after a set, the law built again
//! at the exit of Initialization Mode, the command then the advance in a
//! doStep. So a PIL loop and the FMU loop compute the same values, and
//! [`super::Results::first_difference`] checks it.
//!
//! QEMU runs with `-icount shift=0`: each instruction is 1 ns of virtual
//! time, so the SysTick ticks of an update count its instructions (the
//! firmware's calibration loop gives the ratio). QEMU is not cycle-accurate:
//! an instruction count is not a cycle count on the real core.

use std::io::{BufRead, BufReader, Read, Write};
use std::marker::PhantomData;
use std::net::{TcpListener, TcpStream};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use afsmc_fmi2::{FmuModel, ModelError, Table, Values};
use afsmc_fmus::sampled::{Sampled, SampledLaw};
use afsmc_model::control::{Afsmc, ComputedTorque, JointPid, TorqueAfsmc};
use afsmc_pil::{
    decode, encode, Config, Inputs, Outputs, Reply, Report, Request, CALIBRATION_INSTRUCTIONS,
    MAX_FRAME, PROTOCOL,
};

use crate::firmware::Core;

/// Where and on what a processor-in-the-loop run puts the controllers.
#[derive(Debug, Clone, PartialEq)]
pub struct PilTarget {
    pub core: Core,
    /// The firmware's ELF image (built by [`crate::firmware::build`]).
    pub elf: PathBuf,
}

impl PilTarget {
    /// The firmware of `core` built under `root`.
    pub fn of(root: &Path, core: Core) -> Self {
        PilTarget {
            core,
            elf: core.elf(root),
        }
    }
}

/// What the target measured in one run of one controller instance.
#[derive(Debug, Clone, PartialEq)]
pub struct PilCost {
    pub instance: String,
    /// The core the firmware reported (CPUID) and the one it was built for.
    pub core: Core,
    /// Instructions per SysTick tick, from the calibration loop.
    pub instructions_per_tick: f64,
    /// Bytes of the law's data on the target (parameters, what is derived
    /// from them, state).
    pub law_size: u32,
    /// The updates since the law was last built: the command at the exit
    /// of Initialization Mode and every doStep's.
    pub report: Report,
}

impl PilCost {
    /// Mean instructions of an update.
    pub fn instructions_mean(&self) -> f64 {
        self.report.ticks_total as f64 / f64::from(self.report.updates.max(1))
            * self.instructions_per_tick
    }

    /// Instructions of the longest update.
    pub fn instructions_max(&self) -> f64 {
        f64::from(self.report.ticks_max) * self.instructions_per_tick
    }
}

/// The running firmware: a QEMU process and the socket of its UART.
struct Board {
    qemu: Child,
    reader: BufReader<TcpStream>,
    writer: TcpStream,
    frame: Vec<u8>,
    out: Vec<u8>,
    core: Core,
    instructions_per_tick: f64,
}

/// How long the board may take to boot and to answer one request (an
/// update takes milliseconds; QEMU's start, a second).
const BOOT_TIMEOUT: Duration = Duration::from_secs(30);
const REPLY_TIMEOUT: Duration = Duration::from_secs(60);

impl Board {
    fn boot(target: &PilTarget) -> Result<Self, String> {
        if !target.elf.exists() {
            return Err(format!(
                "no firmware at {} (`afsmc firmware` builds it)",
                target.elf.display()
            ));
        }
        let listener = TcpListener::bind("127.0.0.1:0")
            .map_err(|e| format!("cannot listen for the board's UART: {e}"))?;
        let port = listener.local_addr().map_err(|e| e.to_string())?.port();
        let mut qemu = Command::new("qemu-system-arm")
            .args(["-M", target.core.machine()])
            .args(["-nodefaults", "-display", "none"])
            // nodelay: QEMU writes the UART's bytes one at a time, and
            // with Nagle's algorithm each reply would wait for the host's
            // delayed ACK (40 ms a round trip instead of one).
            .args(["-serial", &format!("tcp:127.0.0.1:{port},nodelay=on")])
            .args(["-semihosting-config", "enable=on,target=native"])
            .args(["-icount", "shift=0"])
            .arg("-kernel")
            .arg(&target.elf)
            .stdin(Stdio::null())
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| {
                format!(
                    "cannot run qemu-system-arm ({e}); `bash scripts/setup-cross.sh` installs it"
                )
            })?;
        listener.set_nonblocking(true).map_err(|e| e.to_string())?;
        let started = Instant::now();
        let stream = loop {
            match listener.accept() {
                Ok((s, _)) => break s,
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {
                    if let Some(status) = qemu.try_wait().map_err(|e| e.to_string())? {
                        return Err(format!(
                            "qemu-system-arm ended before connecting ({status}): {}",
                            stderr_of(&mut qemu)
                        ));
                    }
                    if started.elapsed() > BOOT_TIMEOUT {
                        let _ = qemu.kill();
                        return Err("qemu-system-arm did not connect within 30 s".into());
                    }
                    std::thread::sleep(Duration::from_millis(5));
                }
                Err(e) => return Err(format!("accepting the board's UART: {e}")),
            }
        };
        stream.set_nonblocking(false).map_err(|e| e.to_string())?;
        stream.set_nodelay(true).map_err(|e| e.to_string())?;
        stream
            .set_read_timeout(Some(REPLY_TIMEOUT))
            .map_err(|e| e.to_string())?;
        let writer = stream.try_clone().map_err(|e| e.to_string())?;
        let mut board = Board {
            qemu,
            reader: BufReader::new(stream),
            writer,
            frame: Vec::with_capacity(MAX_FRAME),
            out: vec![0; MAX_FRAME],
            core: target.core,
            instructions_per_tick: 0.0,
        };
        let (protocol, core, built_for, calibration_ticks) = match board.call(&Request::Hello)? {
            Reply::Hello {
                protocol,
                core,
                built_for,
                calibration_ticks,
            } => (
                protocol,
                core.to_owned(),
                built_for.to_owned(),
                calibration_ticks,
            ),
            other => return Err(format!("the board answered Hello with {other:?}")),
        };
        if protocol != PROTOCOL {
            return Err(format!(
                "the firmware speaks protocol {protocol}, the master {PROTOCOL}: rebuild it \
                 (`afsmc firmware`)"
            ));
        }
        if built_for != target.core.name() {
            return Err(format!(
                "the firmware at {} was built for the {built_for}, not the {} \
                 (`afsmc firmware` builds both)",
                target.elf.display(),
                target.core
            ));
        }
        if core != target.core.cpuid_name() {
            return Err(format!(
                "the firmware at {} runs on a {core}, not a {}",
                target.elf.display(),
                target.core
            ));
        }
        if calibration_ticks == 0 {
            return Err("the board's SysTick does not count".into());
        }
        board.instructions_per_tick =
            f64::from(CALIBRATION_INSTRUCTIONS) / f64::from(calibration_ticks);
        Ok(board)
    }

    /// Sends `request` and waits for the reply.
    fn call(&mut self, request: &Request) -> Result<Reply<'_>, String> {
        let frame = encode(request, &mut self.out)
            .map_err(|e| format!("cannot encode {request:?}: {e}"))?;
        self.writer
            .write_all(frame)
            .map_err(|e| self.lost(&format!("sending to the board: {e}")))?;
        self.frame.clear();
        match self.reader.read_until(0, &mut self.frame) {
            Ok(n) if n > 0 && self.frame.last() == Some(&0) => {}
            Ok(_) => return Err(self.lost("the board closed its UART")),
            Err(e) => return Err(self.lost(&format!("waiting for the board: {e}"))),
        }
        decode(&mut self.frame).map_err(|e| format!("the board's reply is not a frame: {e}"))
    }

    /// Why the link is gone: QEMU's exit status (the firmware's panic
    /// handler exits with a failure) and what it printed.
    fn lost(&mut self, what: &str) -> String {
        std::thread::sleep(Duration::from_millis(100));
        match self.qemu.try_wait() {
            Ok(Some(status)) => format!(
                "{what}: the firmware stopped ({status}; a panic exits with 1){}",
                stderr_of(&mut self.qemu)
            ),
            _ => what.to_owned(),
        }
    }
}

impl Drop for Board {
    fn drop(&mut self) {
        let _ = self.qemu.kill();
        let _ = self.qemu.wait();
    }
}

fn stderr_of(child: &mut Child) -> String {
    let mut s = String::new();
    if let Some(mut e) = child.stderr.take() {
        let _ = e.read_to_string(&mut s);
    }
    if s.trim().is_empty() {
        String::new()
    } else {
        format!(": {}", s.trim())
    }
}

/// What the instance needs of the controller FMU whose law runs on the
/// target: its variables, its parameters and inputs in the law's types,
/// and where the outputs go.
trait Remote: Send {
    fn table(&self) -> Table;
    /// The law's parameters, validated on the host with the FMU's own
    /// message for a refusal.
    fn config(&self, v: &Values) -> Result<Config, ModelError>;
    fn inputs(&self, v: &Values) -> Inputs;
    /// Writes `o` into `v`; false if they are another law's outputs.
    fn publish(&self, v: &mut Values, o: &Outputs) -> bool;
}

/// The link between an FMU's law and the protocol's enums.
trait PilLaw: SampledLaw {
    fn config(p: Self::Params) -> Config;
    fn wrap(i: Self::Inputs) -> Inputs;
    fn unwrap(o: &Outputs) -> Option<&Self::Outputs>;
}

struct Adapter<L>(PhantomData<fn() -> L>);

impl<L: PilLaw> Remote for Adapter<L>
where
    L::Inputs: Copy,
{
    fn table(&self) -> Table {
        Sampled::<L>::table()
    }

    fn config(&self, v: &Values) -> Result<Config, ModelError> {
        L::build(v)?;
        Ok(L::config(L::params(v)?))
    }

    fn inputs(&self, v: &Values) -> Inputs {
        L::wrap(L::inputs(v))
    }

    fn publish(&self, v: &mut Values, o: &Outputs) -> bool {
        match L::unwrap(o) {
            Some(o) => {
                L::publish(v, o);
                true
            }
            None => false,
        }
    }
}

/// Every controller FMU whose law the firmware runs, by model identifier.
macro_rules! pil_laws {
    ($($law:ident => $fmu:literal),+ $(,)?) => {
        $(impl PilLaw for $law {
            fn config(p: Self::Params) -> Config {
                Config::$law(p)
            }
            fn wrap(i: Self::Inputs) -> Inputs {
                Inputs::$law(i)
            }
            fn unwrap(o: &Outputs) -> Option<&Self::Outputs> {
                match o {
                    Outputs::$law(o) => Some(o),
                    #[allow(unreachable_patterns)]
                    _ => None,
                }
            }
        })+

        fn remote(model_identifier: &str) -> Option<Box<dyn Remote>> {
            match model_identifier {
                $($fmu => Some(Box::new(Adapter::<$law>(PhantomData))),)+
                _ => None,
            }
        }

        /// The model identifiers of the FMUs a PIL run puts on the target.
        pub const PIL_FMUS: &[&str] = &[$($fmu),+];
    };
}

pil_laws! {
    Afsmc => "AfsmcController",
    TorqueAfsmc => "TorqueAfsmcController",
    JointPid => "JointPidController",
    ComputedTorque => "ComputedTorqueController",
}

/// Whether the FMU `model_identifier` runs on the target in a PIL run.
pub fn runs_on_target(model_identifier: &str) -> bool {
    PIL_FMUS.contains(&model_identifier)
}

/// A controller instance whose law runs on the target. Its calls mirror
/// [`afsmc_fmus::sampled::Sampled`] under the FMI 2.0 layer; each returns
/// the reason of a refusal.
pub(super) struct PilInstance {
    board: Board,
    law: Box<dyn Remote>,
    table: Table,
    values: Values,
    start: f64,
    in_init: bool,
    /// A set since the Initialization Mode outputs were last computed.
    init_dirty: bool,
    law_size: u32,
    report: Option<Report>,
}

impl PilInstance {
    /// Boots the firmware for an instance of `model_identifier`; `None`
    /// when the firmware does not run that FMU's law.
    pub(super) fn boot(model_identifier: &str, target: &PilTarget) -> Option<Result<Self, String>> {
        let law = remote(model_identifier)?;
        Some(Board::boot(target).map(|board| {
            let table = law.table();
            PilInstance {
                board,
                values: table.start_values(),
                table,
                law,
                start: 0.0,
                in_init: false,
                init_dirty: true,
                law_size: 0,
                report: None,
            }
        }))
    }

    pub(super) fn set_real(&mut self, vr: u32, x: f64) -> Result<(), String> {
        let var = self
            .table
            .real(vr as usize)
            .ok_or_else(|| format!("unknown value reference {vr} (no Real variable has it)"))?;
        var.check(x)?;
        self.values.real[vr as usize] = x;
        self.init_dirty = true;
        Ok(())
    }

    pub(super) fn set_integer(&mut self, vr: u32, x: i32) -> Result<(), String> {
        let var = self
            .table
            .int(vr as usize)
            .ok_or_else(|| format!("unknown value reference {vr} (no Integer variable has it)"))?;
        var.check(f64::from(x))?;
        self.values.int[vr as usize] = x;
        self.init_dirty = true;
        Ok(())
    }

    pub(super) fn get_reals(&mut self, vrs: &[u32], out: &mut [f64]) -> Result<(), String> {
        if self.in_init && self.init_dirty {
            self.command(self.start)
                .map_err(|e| format!("cannot compute initial outputs: {e}"))?;
            self.init_dirty = false;
        }
        for (vr, x) in vrs.iter().zip(out.iter_mut()) {
            *x =
                *self.values.real.get(*vr as usize).ok_or_else(|| {
                    format!("unknown value reference {vr} (no Real variable has it)")
                })?;
        }
        Ok(())
    }

    pub(super) fn enter_initialization(&mut self, start: f64) {
        self.start = start;
        self.in_init = true;
        self.init_dirty = true;
    }

    pub(super) fn exit_initialization(&mut self) -> Result<(), String> {
        self.command(self.start)
            .map_err(|e| format!("initial command: {e}"))?;
        self.in_init = false;
        Ok(())
    }

    pub(super) fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        let request = Request::Advance {
            t,
            h,
            inputs: self.law.inputs(&self.values),
        };
        self.update(&request)
    }

    /// Ends the run: the target's cost report.
    pub(super) fn terminate(&mut self) -> Result<(), String> {
        match self.board.call(&Request::Report)? {
            Reply::Report(r) => {
                self.report = Some(r);
                Ok(())
            }
            other => Err(format!("the board answered Report with {other:?}")),
        }
    }

    pub(super) fn cost(&self, instance: &str) -> Option<PilCost> {
        self.report.map(|report| PilCost {
            instance: instance.to_owned(),
            core: self.board.core,
            instructions_per_tick: self.board.instructions_per_tick,
            law_size: self.law_size,
            report,
        })
    }

    /// Builds the law on the target from the parameters held now (as the
    /// FMU builds it for each Initialization Mode command and at its
    /// start) and publishes its command at t.
    fn command(&mut self, t: f64) -> Result<(), String> {
        let config = self.law.config(&self.values).map_err(|e| e.to_string())?;
        match self.board.call(&Request::Configure(config))? {
            Reply::Configured { size } => self.law_size = size,
            Reply::Refused {
                name,
                element,
                nominal,
            } => {
                let suffix = if nominal { "_hat" } else { "" };
                let index = element.map(|i| format!("[{i}]")).unwrap_or_default();
                return Err(format!(
                    "the target refused parameter {name}{suffix}{index}, which the host's \
                     validation accepted"
                ));
            }
            other => return Err(format!("the board answered Configure with {other:?}")),
        }
        let request = Request::Command {
            t,
            inputs: self.law.inputs(&self.values),
        };
        self.update(&request)
    }

    fn update(&mut self, request: &Request) -> Result<(), String> {
        let outputs = match self.board.call(request)? {
            Reply::Outputs { outputs, .. } => outputs,
            Reply::Failed(fault) => return Err(format!("the target's update failed: {fault:?}")),
            other => return Err(format!("the board answered with {other:?}")),
        };
        if self.law.publish(&mut self.values, &outputs) {
            Ok(())
        } else {
            Err(format!(
                "the board answered with another law's outputs: {outputs:?}"
            ))
        }
    }
}
