//! What the FMUs say: their logger messages, kept per call and reported
//! with the call's status.
//!
//! The `fmi` crate gives every FMI 2.0 instance the logger callback of
//! `fmi-sys`, which formats the message and hands it to the `log` facade
//! (target: the instance name, module path `logger`, level from the
//! status: Info = OK, Warn = Warning, Trace = Discard, Error = Error or
//! Fatal; the category is dropped). Its FMI 3.0 callback does the same
//! with module path `fmu`, the category as target, no instance name (FMI
//! 3.0's callback has none) and Warn for both Warning and Discard: the
//! collector takes the status from the category where it is one of the
//! standard `logStatus*` ones, and the slave puts its own name on the
//! message. [`install`] makes [`Collector`] the process's `log` logger, and
//! the collector keeps those records in a per-thread list. The FMUs call the
//! logger from inside the FMI call, on the caller's thread, so after a call
//! the list holds exactly what that call logged, and [`take`] empties it
//! after each call. Parallel runs (a sweep) keep apart because each thread
//! has its own list.
//!
//! A quiet call logs nothing, and looking at an empty list allocates
//! nothing: the step loop stays allocation-free.
//!
//! What becomes of the messages ([`super::Slave`]): a failing call (Discard,
//! Error, Fatal) is a [`super::MasterError::Call`] that carries them; a call
//! that returns Warning, or logs a warning or error and still succeeds,
//! prints them to stderr and the run goes on; with `--log` every message is
//! printed, prefixed with the instance name and the simulated time
//! ([`LogOptions`]).

use std::cell::RefCell;
use std::sync::OnceLock;

/// The status an FMU gave a message, as far as `fmi-sys` passes it on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MessageStatus {
    Ok,
    Warning,
    Discard,
    /// fmi2Error or fmi2Fatal (`fmi-sys` maps both to one level).
    Error,
}

impl MessageStatus {
    fn of(level: log::Level) -> Self {
        match level {
            log::Level::Error => MessageStatus::Error,
            log::Level::Warn => MessageStatus::Warning,
            log::Level::Trace => MessageStatus::Discard,
            log::Level::Info | log::Level::Debug => MessageStatus::Ok,
        }
    }

    /// The status a message logged under one of the standard status
    /// categories has (FMI 3.0 2_4: `logStatusWarning` .. `logStatusFatal`).
    fn of_category(category: &str) -> Option<Self> {
        match category {
            "logStatusWarning" => Some(MessageStatus::Warning),
            "logStatusDiscard" => Some(MessageStatus::Discard),
            "logStatusError" | "logStatusFatal" => Some(MessageStatus::Error),
            _ => None,
        }
    }

    /// Whether the message is worth showing even when nobody asked for the
    /// FMUs' log.
    pub fn is_problem(self) -> bool {
        self != MessageStatus::Ok
    }
}

impl std::fmt::Display for MessageStatus {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            MessageStatus::Ok => "ok",
            MessageStatus::Warning => "warning",
            MessageStatus::Discard => "discard",
            MessageStatus::Error => "error",
        })
    }
}

/// One message an FMU passed to the logger callback.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuMessage {
    pub instance: String,
    pub status: MessageStatus,
    pub text: String,
}

thread_local! {
    static PENDING: RefCell<Vec<FmuMessage>> = const { RefCell::new(Vec::new()) };
}

/// The `log::Log` that keeps the FMUs' messages for the master. Records of
/// other origins (the `fmi` crate's own warnings and errors) go to stderr.
pub struct Collector;

impl log::Log for Collector {
    fn enabled(&self, _: &log::Metadata) -> bool {
        true
    }

    fn log(&self, record: &log::Record) {
        if record.module_path() == Some("logger") {
            let m = FmuMessage {
                instance: record.target().to_owned(),
                status: MessageStatus::of(record.level()),
                text: record.args().to_string(),
            };
            PENDING.with(|p| p.borrow_mut().push(m));
        } else if record.module_path() == Some("fmu") {
            // The fmi crate's FMI 3.0 callback: the target is the
            // category, there is no instance name (the slave that made
            // the call fills in its own), and fmi3Discard comes at the
            // level of a warning, so the standard status categories say
            // the status where the FMU used them.
            let m = FmuMessage {
                instance: String::new(),
                status: MessageStatus::of_category(record.target())
                    .unwrap_or_else(|| MessageStatus::of(record.level())),
                text: record.args().to_string(),
            };
            PENDING.with(|p| p.borrow_mut().push(m));
        } else if record.level() <= log::Level::Warn {
            eprintln!("afsmc: {}: {}", record.target(), record.args());
        }
    }

    fn flush(&self) {}
}

static COLLECTOR: Collector = Collector;

/// Makes [`Collector`] the process's `log` logger (once; every
/// [`super::Slave::load`] calls it). Returns false when another logger was
/// set first: then the FMUs' messages go there, and the master reports a
/// failing call by its status alone.
pub fn install() -> bool {
    static OURS: OnceLock<bool> = OnceLock::new();
    *OURS.get_or_init(|| {
        let ours = log::set_logger(&COLLECTOR).is_ok();
        if ours {
            // The fmi crate's own records at warn and above, not its trace
            // of every call; the FMUs' records bypass this filter (fmi-sys
            // calls the logger directly).
            log::set_max_level(log::LevelFilter::Warn);
        }
        ours
    })
}

/// Takes the messages logged on this thread since the last take: those of
/// the FMI call just made, whatever instance name the FMU put on them.
/// Allocates nothing when there are none.
pub fn take() -> Vec<FmuMessage> {
    PENDING.with(|p| std::mem::take(&mut *p.borrow_mut()))
}

/// What the FMUs are asked to log in a run and where it goes.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LogOptions {
    /// Log categories to switch on in every instance that declares them
    /// (`fmi2SetDebugLogging`), and print everything the FMUs log. `None`:
    /// only the status categories (`logStatus*`), whose messages are shown
    /// with a failing call or a warning. `Some(["all"])`: every category.
    pub categories: Option<Vec<String>>,
    /// Put before every printed line (a sweep names its run here).
    pub label: Option<String>,
}

impl LogOptions {
    /// Parses `--log`'s argument: `all`, or category names separated by
    /// commas.
    pub fn parse_categories(text: &str) -> Vec<String> {
        text.split(',')
            .map(str::trim)
            .filter(|s| !s.is_empty())
            .map(str::to_owned)
            .collect()
    }

    /// Whether every message is printed, not only problems.
    pub fn echo(&self) -> bool {
        self.categories.is_some()
    }

    /// Whether the FMUs should switch on all their categories.
    pub fn all(&self) -> bool {
        self.categories
            .as_ref()
            .is_some_and(|c| c.iter().any(|n| n == "all"))
    }

    /// Prints `m`, logged during the call `call` at simulated time `t`.
    pub fn print(&self, t: f64, call: &str, m: &FmuMessage) {
        let label = self
            .label
            .as_deref()
            .map(|l| format!("{l}: "))
            .unwrap_or_default();
        if m.status == MessageStatus::Ok {
            eprintln!("afsmc: {label}{} t={t}: {call}: {}", m.instance, m.text);
        } else {
            eprintln!(
                "afsmc: {label}{} t={t}: {call}: {}: {}",
                m.instance, m.status, m.text
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use log::Log;

    fn record(level: log::Level, module: &str, instance: &str, text: &str) {
        COLLECTOR.log(
            &log::Record::builder()
                .args(format_args!("{text}"))
                .level(level)
                .module_path(Some(module))
                .target(instance)
                .build(),
        );
    }

    #[test]
    fn the_collector_keeps_fmu_records_per_thread_until_taken() {
        assert!(take().is_empty());
        record(
            log::Level::Trace,
            "logger",
            "plant",
            "m[1] = 0: must be > 0",
        );
        record(log::Level::Error, "logger", "controller", "impossible");
        // Not from the FMUs' callback: printed, not kept.
        record(log::Level::Error, "fmi::import", "fmi", "unpacking failed");
        let other = std::thread::spawn(take).join().unwrap();
        assert!(other.is_empty(), "another thread's list is its own");
        let got = take();
        assert_eq!(
            got,
            [
                FmuMessage {
                    instance: "plant".into(),
                    status: MessageStatus::Discard,
                    text: "m[1] = 0: must be > 0".into(),
                },
                FmuMessage {
                    instance: "controller".into(),
                    status: MessageStatus::Error,
                    text: "impossible".into(),
                },
            ]
        );
        assert!(take().is_empty(), "taken once");
    }

    #[test]
    fn fmi3_records_take_their_status_from_the_standard_categories() {
        assert!(take().is_empty());
        // What the fmi crate's FMI 3.0 callback passes: the category as
        // target, Warn for fmi3Discard and fmi3Warning alike.
        record(
            log::Level::Warn,
            "fmu",
            "logStatusDiscard",
            "m = 0: must be > 0",
        );
        record(log::Level::Warn, "fmu", "logStatusWarning", "slow");
        record(log::Level::Info, "fmu", "logEvents", "initialized");
        record(log::Level::Error, "fmu", "myCategory", "broken");
        let got: Vec<(String, MessageStatus)> =
            take().into_iter().map(|m| (m.instance, m.status)).collect();
        let none = String::new();
        assert_eq!(
            got,
            [
                (none.clone(), MessageStatus::Discard),
                (none.clone(), MessageStatus::Warning),
                (none.clone(), MessageStatus::Ok),
                (none, MessageStatus::Error),
            ]
        );
    }

    #[test]
    fn log_options_from_the_command_line() {
        assert_eq!(
            LogOptions::parse_categories("logEvents, logStatusDiscard,"),
            ["logEvents", "logStatusDiscard"]
        );
        let off = LogOptions::default();
        assert!(!off.echo() && !off.all());
        let all = LogOptions {
            categories: Some(vec!["all".into()]),
            label: None,
        };
        assert!(all.echo() && all.all());
        let some = LogOptions {
            categories: Some(vec!["logEvents".into()]),
            label: None,
        };
        assert!(some.echo() && !some.all());
    }
}
