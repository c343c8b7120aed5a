//! Messages to the master's logger callback.
//!
//! Messages are formatted in Rust and handed to the (printf-style, variadic)
//! logger as its format string with every `%` doubled, and no further
//! arguments. Errors are always logged; the other categories only when the
//! master switched logging on and enabled the category.

use std::ffi::CString;
use std::fmt;

use fmi_sys::fmi2 as sys;

/// The log categories declared in modelDescription.xml, in declaration order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusError = 0,
    StatusWarning = 1,
    StatusDiscard = 2,
    Events = 3,
    Calls = 4,
}

impl Category {
    pub const ALL: [Category; 5] = [
        Category::StatusError,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::Events,
        Category::Calls,
    ];

    /// The name in `<LogCategories>` and in logger calls.
    pub const fn name(self) -> &'static str {
        match self {
            Category::StatusError => "logStatusError",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::Events => "logEvents",
            Category::Calls => "logCalls",
        }
    }

    pub const fn description(self) -> &'static str {
        match self {
            Category::StatusError => "Calls that return fmi2Error (always logged)",
            Category::StatusWarning => "Calls that return fmi2Warning",
            Category::StatusDiscard => "Calls that return fmi2Discard",
            Category::Events => "Mode changes and events",
            Category::Calls => "Every FMI function call",
        }
    }

    const fn c_name(self) -> &'static [u8] {
        match self {
            Category::StatusError => b"logStatusError\0",
            Category::StatusWarning => b"logStatusWarning\0",
            Category::StatusDiscard => b"logStatusDiscard\0",
            Category::Events => b"logEvents\0",
            Category::Calls => b"logCalls\0",
        }
    }

    pub fn from_name(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }

    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

const ALL_CATEGORIES: u8 = 0b1_1111;

/// One instance's connection to the master's logger.
pub struct Logger {
    callback: sys::fmi2CallbackLogger,
    environment: sys::fmi2ComponentEnvironment,
    instance_name: CString,
    logging_on: bool,
    enabled: u8,
}

/// `msg` as a C string for a printf-style format: `%` doubled, NUL bytes
/// replaced.
fn c_message(msg: &str) -> CString {
    let mut escaped = String::with_capacity(msg.len() + 8);
    for c in msg.chars() {
        match c {
            '%' => escaped.push_str("%%"),
            '\0' => escaped.push('?'),
            c => escaped.push(c),
        }
    }
    CString::new(escaped).unwrap_or_default()
}

impl Logger {
    pub fn new(
        callback: sys::fmi2CallbackLogger,
        environment: sys::fmi2ComponentEnvironment,
        instance_name: &str,
        logging_on: bool,
    ) -> Logger {
        Logger {
            callback,
            environment,
            instance_name: CString::new(instance_name.replace('\0', "?")).unwrap_or_default(),
            logging_on,
            enabled: ALL_CATEGORIES,
        }
    }

    /// fmi2SetDebugLogging: `categories` empty enables all of them.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[Category]) {
        self.logging_on = on;
        if on {
            self.enabled = if categories.is_empty() {
                ALL_CATEGORIES
            } else {
                categories.iter().fold(0, |m, c| m | c.bit())
            };
        }
    }

    /// Whether a message of `category` would reach the master; check it
    /// before formatting a debug message.
    #[inline]
    pub fn enabled(&self, category: Category) -> bool {
        category == Category::StatusError || (self.logging_on && self.enabled & category.bit() != 0)
    }

    /// Log with the given status and category if enabled.
    pub fn log(&self, status: sys::fmi2Status, category: Category, args: fmt::Arguments<'_>) {
        if !self.enabled(category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let msg = c_message(&fmt::format(args));
        // SAFETY: `callback` is the master's fmi2CallbackLogger, valid for the
        // instance's lifetime per the FMI 2.0 standard; every string argument
        // is a NUL-terminated C string alive for the duration of the call, and
        // the message has no unescaped '%', so the variadic part is empty.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.c_name().as_ptr().cast(),
                msg.as_ptr(),
            );
        }
    }

    /// An error message (always logged).
    pub fn error(&self, args: fmt::Arguments<'_>) {
        self.log(sys::fmi2Status_fmi2Error, Category::StatusError, args);
    }

    /// A message of a debug category with status OK.
    pub fn debug(&self, category: Category, args: fmt::Arguments<'_>) {
        self.log(sys::fmi2Status_fmi2OK, category, args);
    }
}

/// Log through a bare callback (fmi2Instantiate before an instance exists).
pub fn log_error_raw(
    callback: sys::fmi2CallbackLogger,
    environment: sys::fmi2ComponentEnvironment,
    instance_name: &str,
    args: fmt::Arguments<'_>,
) {
    Logger::new(callback, environment, instance_name, false).error(args);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_doubled() {
        assert_eq!(c_message("50% of 100%").to_str().unwrap(), "50%% of 100%%");
        assert_eq!(c_message("a\0b").to_str().unwrap(), "a?b");
    }
}
