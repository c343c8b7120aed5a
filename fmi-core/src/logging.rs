//! Messages to the master's logger callback.
//!
//! Messages are formatted in Rust and handed to the master through a
//! [`LogSink`], which each ABI implements over its own callback type. Errors
//! are always logged; the other categories only when the master switched
//! logging on and enabled the category.

use std::ffi::{CStr, CString};
use std::fmt;

use crate::status::{Status, ERROR, OK, WARNING};

/// The master's logger as an ABI calls it: one message, already formatted,
/// with its status and category name.
pub trait LogSink {
    fn log(&self, instance_name: &CStr, status: Status, category: &CStr, message: &str);
}

/// The log categories declared in modelDescription.xml, in declaration order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    StatusError = 0,
    StatusWarning = 1,
    StatusDiscard = 2,
    Events = 3,
    Calls = 4,
    Inputs = 5,
}

impl Category {
    pub const ALL: [Category; 6] = [
        Category::StatusError,
        Category::StatusWarning,
        Category::StatusDiscard,
        Category::Events,
        Category::Calls,
        Category::Inputs,
    ];

    /// The name in `<LogCategories>` and in logger calls.
    pub const fn name(self) -> &'static str {
        match self {
            Category::StatusError => "logStatusError",
            Category::StatusWarning => "logStatusWarning",
            Category::StatusDiscard => "logStatusDiscard",
            Category::Events => "logEvents",
            Category::Calls => "logCalls",
            Category::Inputs => "logInputs",
        }
    }

    pub const fn description(self) -> &'static str {
        match self {
            Category::StatusError => "Calls that return fmi2Error (always logged)",
            Category::StatusWarning => "Calls that return fmi2Warning",
            Category::StatusDiscard => "Calls that return fmi2Discard",
            Category::Events => "Mode changes and events",
            Category::Calls => "Every FMI function call",
            Category::Inputs => "Inputs the model corrected before using them (status OK)",
        }
    }

    const fn c_name(self) -> &'static CStr {
        match self {
            Category::StatusError => c"logStatusError",
            Category::StatusWarning => c"logStatusWarning",
            Category::StatusDiscard => c"logStatusDiscard",
            Category::Events => c"logEvents",
            Category::Calls => c"logCalls",
            Category::Inputs => c"logInputs",
        }
    }

    pub fn from_name(name: &str) -> Option<Category> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }

    const fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// Every category enabled: one bit each.
const ALL_CATEGORIES: u8 = (1 << Category::ALL.len()) - 1;

/// One instance's connection to the master's logger.
pub struct Logger {
    sink: Box<dyn LogSink>,
    instance_name: CString,
    logging_on: bool,
    enabled: u8,
}

/// `msg` as a C string: NUL bytes replaced, and if `printf` (the FMI 2.0
/// logger takes a printf-style format) every `%` doubled.
pub fn c_message(msg: &str, printf: bool) -> CString {
    let mut escaped = String::with_capacity(msg.len() + 8);
    for c in msg.chars() {
        match c {
            '%' if printf => escaped.push_str("%%"),
            '\0' => escaped.push('?'),
            c => escaped.push(c),
        }
    }
    CString::new(escaped).unwrap_or_default()
}

impl Logger {
    pub fn new(sink: Box<dyn LogSink>, instance_name: &str, logging_on: bool) -> Logger {
        Logger {
            sink,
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
    /// before formatting a debug message. Errors and warnings always do
    /// (a model warns once, not every step).
    #[inline]
    pub fn enabled(&self, category: Category) -> bool {
        matches!(category, Category::StatusError | Category::StatusWarning)
            || (self.logging_on && self.enabled & category.bit() != 0)
    }

    /// Log with the given status and category if enabled.
    pub fn log(&self, status: Status, category: Category, args: fmt::Arguments<'_>) {
        if !self.enabled(category) {
            return;
        }
        self.sink.log(
            &self.instance_name,
            status,
            category.c_name(),
            &fmt::format(args),
        );
    }

    /// An error message (always logged).
    pub fn error(&self, args: fmt::Arguments<'_>) {
        self.log(ERROR, Category::StatusError, args);
    }

    /// A warning (always logged).
    pub fn warning(&self, args: fmt::Arguments<'_>) {
        self.log(WARNING, Category::StatusWarning, args);
    }

    /// A message of a debug category with status OK.
    pub fn debug(&self, category: Category, args: fmt::Arguments<'_>) {
        self.log(OK, category, args);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_doubled() {
        let printf = |m| c_message(m, true).into_string().unwrap();
        assert_eq!(printf("50% of 100%"), "50%% of 100%%");
        assert_eq!(printf("a\0b"), "a?b");
        assert_eq!(c_message("50%", false).to_str().unwrap(), "50%");
    }
}
