//! Logging through the importer's `logger` callback.
//!
//! - Categories are the standard ones (2_2, LogCategories) and are written
//!   to every modelDescription.xml from [`CATEGORIES`].
//! - `fmi2SetDebugLogging` switches them; `logAll` enables every category.
//! - Error and fatal messages are on from instantiation even with
//!   `loggingOn = fmi2False`: the standard expects the logger to have shown
//!   them to the user when fmi2Error or fmi2Fatal is returned (2_1, status
//!   codes). A master that wants silence switches them off by name or with
//!   `fmi2SetDebugLogging(c, fmi2False, 0, NULL)`.
//! - The message goes as the argument of a `"%s"` format, so a `%` in it is
//!   never read as a conversion, and every `#` is doubled, because `#` is the
//!   escape of the value-reference syntax `#r12#` (2_1, logger).
//! - Nothing is formatted unless its category is enabled, so a quiet step
//!   allocates nothing.

use super::ctypes as sys;
use std::ffi::{c_char, CString};

/// A standard log category.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Category {
    Events = 0,
    StatusWarning = 1,
    StatusDiscard = 2,
    StatusError = 3,
    StatusFatal = 4,
    All = 5,
}

/// Name and description of each category, in `Category` order.
pub const CATEGORIES: [(&str, &str); 6] = [
    (
        "logEvents",
        "State changes: initialization, termination, reset, FMU state restored",
    ),
    (
        "logStatusWarning",
        "Messages of calls that return fmi2Warning",
    ),
    (
        "logStatusDiscard",
        "Messages of calls that return fmi2Discard (refused values)",
    ),
    ("logStatusError", "Messages of calls that return fmi2Error"),
    (
        "logStatusFatal",
        "Messages of calls that return fmi2Fatal (a caught panic)",
    ),
    ("logAll", "All of the above"),
];

impl Category {
    fn name_c(self) -> &'static std::ffi::CStr {
        match self {
            Category::Events => c"logEvents",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusDiscard => c"logStatusDiscard",
            Category::StatusError => c"logStatusError",
            Category::StatusFatal => c"logStatusFatal",
            Category::All => c"logAll",
        }
    }
    pub fn from_name(name: &str) -> Option<Category> {
        CATEGORIES
            .iter()
            .position(|(n, _)| *n == name)
            .map(|i| match i {
                0 => Category::Events,
                1 => Category::StatusWarning,
                2 => Category::StatusDiscard,
                3 => Category::StatusError,
                4 => Category::StatusFatal,
                _ => Category::All,
            })
    }
    /// The category of a message that goes with a returned status.
    pub fn for_status(status: sys::fmi2Status) -> Category {
        match status {
            sys::fmi2Warning => Category::StatusWarning,
            sys::fmi2Discard => Category::StatusDiscard,
            sys::fmi2Error => Category::StatusError,
            sys::fmi2Fatal => Category::StatusFatal,
            _ => Category::Events,
        }
    }
}

/// Doubles every `#` (the logger's escape character).
pub fn escape_hash(msg: &str) -> String {
    msg.replace('#', "##")
}

/// The importer's logger with the instance's name, environment and the
/// enabled categories.
pub struct Logger {
    callback: Callback,
    environment: sys::fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: u8,
}

/// `fmi3LogMessageCallback` of the FMI 3.0.2 headers (`fmi3Status` is a C
/// enum, `unsigned int` as bindgen reads it, with the values of `fmi2Status`): the FMI 3.0 layer
/// (`afsmc-fmi3`) logs through this same [`Logger`].
pub type Fmi3LogMessageCallback = Option<
    unsafe extern "C" fn(
        instance_environment: *mut std::ffi::c_void,
        status: std::ffi::c_uint,
        category: *const c_char,
        message: *const c_char,
    ),
>;

/// Which standard's logger the importer gave.
#[derive(Clone, Copy)]
enum Callback {
    /// `fmi2CallbackLogger`: instance name and a printf format.
    Fmi2(sys::fmi2CallbackLogger),
    /// `fmi3LogMessageCallback`: the message itself, no instance name (the
    /// importer knows the instance by its environment pointer).
    Fmi3(Fmi3LogMessageCallback),
}

// SAFETY: the logger callback and its environment pointer belong to the
// importer, which may call an instance from any thread (one at a time, as
// the standard requires); we only pass the pointer back to its owner.
unsafe impl Send for Logger {}

const ERRORS: u8 = (1 << Category::StatusError as u8) | (1 << Category::StatusFatal as u8);

impl Logger {
    pub fn new(
        callback: sys::fmi2CallbackLogger,
        environment: sys::fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback: Callback::Fmi2(callback),
            environment,
            instance_name,
            enabled: if logging_on { 0x3f } else { ERRORS },
        }
    }

    /// A logger that calls an FMI 3.0 `logMessage` callback; the same
    /// categories, the same enabling rules and the same `#` escape (3.0.2,
    /// 2_3: "`#` is an escape character").
    pub fn new_fmi3(
        callback: Fmi3LogMessageCallback,
        environment: *mut std::ffi::c_void,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        Logger {
            callback: Callback::Fmi3(callback),
            environment,
            instance_name,
            enabled: if logging_on { 0x3f } else { ERRORS },
        }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// `fmi2SetDebugLogging`: all categories when `names` is empty.
    pub fn set(&mut self, on: bool, names: &[Category]) {
        if names.is_empty() {
            self.enabled = if on { 0x3f } else { 0 };
            return;
        }
        for c in names {
            let bits = if *c == Category::All {
                0x3f
            } else {
                1 << *c as u8
            };
            if on {
                self.enabled |= bits;
            } else {
                self.enabled &= !bits;
            }
        }
    }

    #[inline]
    pub fn enabled(&self, c: Category) -> bool {
        self.enabled & (1 << c as u8) != 0 || self.enabled & (1 << Category::All as u8) != 0
    }

    /// Sends `msg` with `status` under `category` if it is enabled. The
    /// message is built by the closure only then.
    pub fn log(&self, status: sys::fmi2Status, category: Category, msg: impl FnOnce() -> String) {
        if !self.enabled(category) {
            return;
        }
        let (Callback::Fmi2(Some(_)) | Callback::Fmi3(Some(_))) = self.callback else {
            return;
        };
        let text = escape_hash(&msg());
        // An interior NUL cannot be passed through C; replace it.
        let text = CString::new(text.replace('\0', "\\0")).unwrap_or_default();
        match self.callback {
            // SAFETY: `cb` is the importer's logger, valid for the
            // instance's lifetime (2_1: the callbacks must not change until
            // terminate); all strings are NUL-terminated and live across
            // the call; the format "%s" consumes exactly the one
            // `*const c_char` argument passed.
            Callback::Fmi2(Some(cb)) => unsafe {
                cb(
                    self.environment,
                    self.instance_name.as_ptr(),
                    status,
                    category.name_c().as_ptr(),
                    c"%s".as_ptr(),
                    text.as_ptr() as *const c_char,
                );
            },
            // SAFETY: `cb` is the importer's FMI 3.0 logger, valid for the
            // instance's lifetime (3.0.2, 2_3: passed to fmi3Instantiate*);
            // both strings are NUL-terminated and live across the call;
            // `status` is one of fmi2Status's values, which are fmi3Status's.
            Callback::Fmi3(Some(cb)) => unsafe {
                cb(
                    self.environment,
                    status,
                    category.name_c().as_ptr(),
                    text.as_ptr(),
                );
            },
            Callback::Fmi2(None) | Callback::Fmi3(None) => {}
        }
    }
}

/// Logging before an instance exists (fmi2Instantiate's refusals).
pub fn log_once(
    callback: sys::fmi2CallbackLogger,
    environment: sys::fmi2ComponentEnvironment,
    instance_name: &str,
    msg: &str,
) {
    let name = CString::new(instance_name.replace('\0', "")).unwrap_or_default();
    Logger::new(callback, environment, name, false).log(
        sys::fmi2Error,
        Category::StatusError,
        || msg.to_owned(),
    );
}

/// The C test logger of `c/capture_logger.c` and the record it fills.
#[cfg(test)]
pub(crate) mod capture {
    use super::sys;
    use std::ffi::{c_char, c_int, CStr};

    #[repr(C)]
    pub struct Capture {
        pub count: c_int,
        pub status: c_int,
        instance: [c_char; 128],
        category: [c_char; 64],
        text: [c_char; 4096],
    }

    #[link(name = "afsmc_capture_logger", kind = "static")]
    extern "C" {
        pub fn afsmc_capture_logger(
            env: sys::fmi2ComponentEnvironment,
            instance: sys::fmi2String,
            status: sys::fmi2Status,
            category: sys::fmi2String,
            message: sys::fmi2String,
            ...
        );
    }

    fn text_of(buf: &[c_char]) -> String {
        // SAFETY: the C logger always NUL-terminates (snprintf) and the
        // buffer starts zeroed.
        unsafe { CStr::from_ptr(buf.as_ptr()) }
            .to_string_lossy()
            .into_owned()
    }

    impl Capture {
        pub fn new() -> Box<Capture> {
            Box::new(Capture {
                count: 0,
                status: -1,
                instance: [0; 128],
                category: [0; 64],
                text: [0; 4096],
            })
        }
        pub fn env(&mut self) -> sys::fmi2ComponentEnvironment {
            self as *mut Capture as sys::fmi2ComponentEnvironment
        }
        pub fn instance(&self) -> String {
            text_of(&self.instance)
        }
        pub fn category(&self) -> String {
            text_of(&self.category)
        }
        pub fn text(&self) -> String {
            text_of(&self.text)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::capture::*;
    use super::*;

    #[test]
    fn percent_and_hash_survive_a_real_printf_and_filters_apply() {
        let mut cap = Capture::new();
        let mut l = Logger::new(
            Some(afsmc_capture_logger),
            cap.env(),
            c"plant".into(),
            false,
        );
        l.log(sys::fmi2Discard, Category::StatusDiscard, || {
            "dropped".into()
        });
        assert_eq!(cap.count, 0, "discard is off without loggingOn");
        l.log(sys::fmi2Error, Category::StatusError, || {
            "100% #1 %s %n".into()
        });
        assert_eq!(cap.count, 1);
        assert_eq!(cap.text(), "100% ##1 %s %n");
        assert_eq!(cap.instance(), "plant");
        assert_eq!(cap.category(), "logStatusError");
        assert_eq!(cap.status, sys::fmi2Error as i32);
        l.set(true, &[Category::StatusDiscard]);
        l.log(sys::fmi2Discard, Category::StatusDiscard, || "kept".into());
        assert_eq!((cap.count, cap.text()), (2, "kept".into()));
        l.set(false, &[]);
        l.log(sys::fmi2Error, Category::StatusError, || "silenced".into());
        assert_eq!(cap.count, 2);
        l.set(true, &[Category::All]);
        l.log(sys::fmi2OK, Category::Events, || "event".into());
        assert_eq!((cap.count, cap.category()), (3, "logEvents".into()));
    }

    /// What an FMI 3.0 logger received: (status, category, message).
    type Seen = Vec<(u32, String, String)>;

    unsafe extern "C" fn fmi3_logger(
        env: *mut std::ffi::c_void,
        status: std::ffi::c_uint,
        category: *const c_char,
        message: *const c_char,
    ) {
        use std::ffi::CStr;
        // SAFETY: `env` is the `Seen` of the test below, alive and not
        // otherwise borrowed during the call; the strings are the
        // NUL-terminated ones `Logger::log` passes.
        unsafe {
            let seen = &mut *(env as *mut Seen);
            seen.push((
                status,
                CStr::from_ptr(category).to_string_lossy().into_owned(),
                CStr::from_ptr(message).to_string_lossy().into_owned(),
            ));
        }
    }

    #[test]
    fn the_fmi3_callback_gets_the_message_itself_under_the_same_rules() {
        let mut seen: Seen = Vec::new();
        let env = &mut seen as *mut Seen as *mut std::ffi::c_void;
        let mut l = Logger::new_fmi3(Some(fmi3_logger), env, c"plant".into(), false);
        l.log(sys::fmi2Discard, Category::StatusDiscard, || {
            "dropped".into()
        });
        l.log(sys::fmi2Error, Category::StatusError, || {
            "100% #1 %s".into()
        });
        l.set(true, &[Category::Events]);
        l.log(sys::fmi2OK, Category::Events, || "event".into());
        assert_eq!(l.instance_name(), "plant");
        assert_eq!(
            seen,
            [
                (3, "logStatusError".into(), "100% ##1 %s".into()),
                (0, "logEvents".into(), "event".into())
            ]
        );
    }

    #[test]
    fn category_names_round_trip() {
        for (i, (n, _)) in CATEGORIES.iter().enumerate() {
            let c = Category::from_name(n).unwrap();
            assert_eq!(c as usize, i);
            assert_eq!(c.name_c().to_str().unwrap(), *n);
        }
        assert!(Category::from_name("logNope").is_none());
    }
}
