//! The afsmc controllers on a Cortex-M: the firmware serves the PIL link
//! (crates/pil) on UART0 of QEMU's MPS2 boards, one reply per request, and
//! times each update with SysTick (docs/embedded.md).
//!
//! The same image runs on a Cortex-M7 (mps2-an500, built with
//! `-C target-cpu=cortex-m7`: FPv5-D16, f64 in hardware) and on a
//! Cortex-M4F (mps2-an386, the target's default: single-precision FPU, f64
//! in software). The law is the model crate's, built `no_std` without an
//! allocator: what runs here is the code of the FMU.

#![no_std]
#![no_main]

#[cfg(feature = "format-messages")]
mod messages;
mod stack;
mod uart;

use afsmc_pil::{
    decode, encode, Config, Controller, Fault, Outputs, Reply, Report, Request,
    CALIBRATION_INSTRUCTIONS, MAX_FRAME, PROTOCOL,
};
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use cortex_m_rt::{entry, exception};
use cortex_m_semihosting::debug;

/// The core `afsmc firmware` built the image for (src/firmware.rs).
const BUILT_FOR: &str = match option_env!("AFSMC_FIRMWARE_CORE") {
    Some(core) => core,
    None => "unknown",
};

/// SysTick counts down over 24 bits.
const TICKS: u32 = 0x00FF_FFFF;

#[entry]
fn main() -> ! {
    let stack = stack::Stack::paint();
    let mut uart = uart::Uart::uart0();
    let Some(mut core) = cortex_m::Peripherals::take() else {
        fail()
    };
    core.SYST.set_clock_source(SystClkSource::Core);
    core.SYST.set_reload(TICKS);
    core.SYST.clear_current();
    core.SYST.enable_counter();
    let calibration_ticks = calibrate();
    let name = core_name(core.CPUID.base.read());

    let mut law: Option<Controller> = None;
    let mut report = Report::default();
    let mut rx = [0u8; MAX_FRAME];
    let mut tx = [0u8; MAX_FRAME];
    loop {
        let request = receive(&mut uart, &mut rx);
        let reply = match request {
            None => Reply::Malformed,
            Some(Request::Hello) => Reply::Hello {
                protocol: PROTOCOL,
                core: name,
                built_for: BUILT_FOR,
                calibration_ticks,
            },
            Some(Request::Configure(config)) => configure(&config, &mut law, &mut report),
            Some(Request::Command { t, inputs }) => match &law {
                Some(c) => timed(&mut report, || c.command(t, &inputs)),
                None => Reply::Malformed,
            },
            Some(Request::Advance { t, h, inputs }) => match &mut law {
                Some(c) => timed(&mut report, || c.advance(t, h, &inputs)),
                None => Reply::Malformed,
            },
            Some(Request::Report) => Reply::Report(Report {
                stack_peak: stack.peak(),
                stack_size: stack.size(),
                ..report
            }),
        };
        match encode(&reply, &mut tx) {
            Ok(frame) => uart.write(frame),
            // Every reply fits MAX_FRAME (crates/pil's tests).
            Err(_) => fail(),
        }
    }
}

/// The next request, `None` for a frame that does not decode. Not inlined,
/// nor is [`configure`]: inlined into `main`, their temporaries for every
/// law's parameters would stay in `main`'s frame for the whole run.
#[inline(never)]
fn receive(uart: &mut uart::Uart, rx: &mut [u8; MAX_FRAME]) -> Option<Request> {
    let n = uart.read_frame(rx)?;
    decode::<Request>(&mut rx[..n]).ok()
}

/// Builds the law of `config` (the state afresh) and resets the counts.
#[inline(never)]
fn configure(config: &Config, law: &mut Option<Controller>, report: &mut Report) -> Reply<'static> {
    *report = Report::default();
    *law = None;
    match Controller::new(config) {
        Ok(c) => {
            let size = c.size() as u32;
            *law = Some(c);
            Reply::Configured { size }
        }
        Err(e) => {
            #[cfg(feature = "format-messages")]
            messages::format(&e);
            Reply::refused(&e)
        }
    }
}

/// Runs `update` between two SysTick reads and counts it in `report`.
#[inline(never)]
fn timed(
    report: &mut Report,
    update: impl FnOnce() -> Result<Outputs, Fault<'static>>,
) -> Reply<'static> {
    // Start on a tick edge: a write to SYST_CVR clears the count, and the
    // counter reloads at the next edge of its clock. From the write on the
    // instructions are the same on every run, so under QEMU's -icount the
    // ticks of an update are too (started anywhere, the count moved by a
    // tick, 40 instructions, with the instructions spent waiting for the
    // UART before it).
    // SAFETY: SYST_CVR is the SysTick current-value register; writing it
    // only clears the count, which nothing but this function reads.
    unsafe { (*SYST::PTR).cvr.write(0) };
    while SYST::get_current() == 0 {}
    let start = SYST::get_current();
    let result = update();
    let ticks = start.wrapping_sub(SYST::get_current()) & TICKS;
    match result {
        Ok(outputs) => {
            report.updates += 1;
            report.ticks_total += u64::from(ticks);
            report.ticks_max = report.ticks_max.max(ticks);
            Reply::Outputs { outputs, ticks }
        }
        Err(fault) => Reply::Failed(fault),
    }
}

/// SysTick ticks of a loop of CALIBRATION_INSTRUCTIONS instructions
/// (`subs` and `bne`, two per pass): under QEMU's `-icount`, where each
/// instruction takes the same virtual time, the instructions per tick.
#[inline(never)]
fn calibrate() -> u32 {
    let passes = CALIBRATION_INSTRUCTIONS / 2;
    let start = SYST::get_current();
    // SAFETY: a register-only count-down loop: no memory, no stack, the
    // flags clobbered (not preserved, as the default asm! options allow).
    unsafe {
        core::arch::asm!(
            "2:",
            "subs {n}, {n}, #1",
            "bne 2b",
            n = inout(reg) passes => _,
            options(nomem, nostack),
        );
    }
    start.wrapping_sub(SYST::get_current()) & TICKS
}

/// The core's name from CPUID's part number.
fn core_name(cpuid: u32) -> &'static str {
    match (cpuid >> 4) & 0xFFF {
        0xC27 => "cortex-m7",
        0xC24 => "cortex-m4",
        _ => "unknown",
    }
}

/// Ends the QEMU run with a failure (semihosting); on a board without a
/// debugger attached, stops here.
fn fail() -> ! {
    debug::exit(debug::EXIT_FAILURE);
    #[allow(clippy::empty_loop)]
    loop {}
}

/// A fault (an M7 image on an M4F, say) ends the run rather than hanging.
#[exception]
unsafe fn HardFault(_: &cortex_m_rt::ExceptionFrame) -> ! {
    fail()
}

#[panic_handler]
fn panic(_: &core::panic::PanicInfo) -> ! {
    fail()
}
