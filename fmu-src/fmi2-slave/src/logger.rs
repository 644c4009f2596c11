//! Logging through the importer's `fmi2CallbackLogger`, with the categories of the modelDescription.
//!
//! Messages with status warning, discard, error or fatal are always delivered, since they explain a
//! status the importer receives; `logEvents` and `logCalls` are delivered only after
//! `fmi2SetDebugLogging` (or `loggingOn` at instantiation) enabled them.

use std::ffi::CString;

use crate::sys;
use crate::variables::LogCategory;

/// The log categories every FMU of this runtime declares, in this order.
pub const CATEGORIES: &[LogCategory] = &[
    LogCategory {
        name: "logEvents",
        description: "Informational messages: initialisation, parameter changes, clamped inputs.",
    },
    LogCategory {
        name: "logCalls",
        description: "A trace of every FMI function call with its arguments.",
    },
    LogCategory {
        name: "logStatusWarning",
        description: "Messages that come with status fmi2Warning.",
    },
    LogCategory {
        name: "logStatusDiscard",
        description: "Messages that come with status fmi2Discard.",
    },
    LogCategory {
        name: "logStatusError",
        description: "Messages that come with status fmi2Error.",
    },
    LogCategory {
        name: "logStatusFatal",
        description: "Messages that come with status fmi2Fatal.",
    },
];

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events = 0,
    Calls = 1,
    Warning = 2,
    Discard = 3,
    Error = 4,
    Fatal = 5,
}

impl Category {
    fn for_status(status: sys::fmi2Status) -> Category {
        match status {
            sys::fmi2Status_fmi2Warning => Category::Warning,
            sys::fmi2Status_fmi2Discard => Category::Discard,
            sys::fmi2Status_fmi2Error => Category::Error,
            sys::fmi2Status_fmi2Fatal => Category::Fatal,
            _ => Category::Events,
        }
    }
}

pub struct Logger {
    callback: sys::fmi2CallbackLogger,
    environment: sys::fmi2ComponentEnvironment,
    instance_name: CString,
    debug_on: bool,
    /// Bit i: category i enabled for debug logging.
    enabled: u32,
}

const ALL_ENABLED: u32 = (1 << CATEGORIES.len()) - 1;

impl Logger {
    pub fn new(
        callback: sys::fmi2CallbackLogger,
        environment: sys::fmi2ComponentEnvironment,
        instance_name: &str,
        debug_on: bool,
    ) -> Self {
        Logger {
            callback,
            environment,
            instance_name: c_string(instance_name),
            debug_on,
            enabled: ALL_ENABLED,
        }
    }

    /// `fmi2SetDebugLogging`: with no categories, all of them; unknown names are rejected whole.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        let mut mask = 0u32;
        for name in categories {
            match CATEGORIES.iter().position(|c| c.name == *name) {
                Some(i) => mask |= 1 << i,
                None => {
                    let known: Vec<_> = CATEGORIES.iter().map(|c| c.name).collect();
                    return Err(format!(
                        "unknown log category '{name}' (known: {})",
                        known.join(", ")
                    ));
                }
            }
        }
        if categories.is_empty() {
            mask = ALL_ENABLED;
        }
        if on {
            if !self.debug_on {
                self.enabled = 0;
            }
            self.debug_on = true;
            self.enabled |= mask;
        } else {
            self.enabled &= !mask;
            self.debug_on = self.enabled != 0;
        }
        Ok(())
    }

    #[inline]
    pub fn wants(&self, category: Category) -> bool {
        match category {
            Category::Events | Category::Calls => {
                self.debug_on && self.enabled & (1 << category as u32) != 0
            }
            _ => true,
        }
    }

    /// Deliver one message with the category that belongs to `status` (or `category` for status OK).
    pub fn log(&self, status: sys::fmi2Status, category: Category, message: &str) {
        let category = if status == sys::fmi2Status_fmi2OK {
            category
        } else {
            Category::for_status(status)
        };
        if !self.wants(category) {
            return;
        }
        let Some(callback) = self.callback else {
            return;
        };
        let text = c_string(message);
        let cat = c_string(CATEGORIES[category as usize].name);
        // The message goes through "%s" so that a '%' in it is never read as a format directive.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                cat.as_ptr(),
                c"%s".as_ptr(),
                text.as_ptr(),
            );
        }
    }
}

/// A C string from arbitrary text; interior NULs become '?' rather than truncating the message.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "?")).expect("interior NULs were replaced")
}

/// The logger handle handed to models.
pub struct ModelLog<'a> {
    pub(crate) logger: &'a Logger,
    pub(crate) warned: bool,
}

impl crate::model::Log for ModelLog<'_> {
    fn warning(&mut self, message: &str) {
        self.warned = true;
        self.logger
            .log(sys::fmi2Status_fmi2Warning, Category::Warning, message);
    }
    fn event(&mut self, message: &str) {
        self.logger
            .log(sys::fmi2Status_fmi2OK, Category::Events, message);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn debug_logging_categories() {
        let mut l = Logger::new(None, std::ptr::null_mut(), "x", false);
        assert!(!l.wants(Category::Events));
        assert!(l.wants(Category::Error));
        l.set_debug_logging(true, &["logEvents"]).unwrap();
        assert!(l.wants(Category::Events));
        assert!(!l.wants(Category::Calls));
        l.set_debug_logging(true, &[]).unwrap();
        assert!(l.wants(Category::Calls));
        l.set_debug_logging(false, &["logCalls"]).unwrap();
        assert!(!l.wants(Category::Calls) && l.wants(Category::Events));
        let err = l.set_debug_logging(true, &["logNothing"]).unwrap_err();
        assert!(err.contains("logNothing"), "{err}");
        assert!(l.wants(Category::Events), "a rejected call changes nothing");
        l.set_debug_logging(false, &[]).unwrap();
        assert!(!l.wants(Category::Events) && l.wants(Category::Fatal));
    }
}
