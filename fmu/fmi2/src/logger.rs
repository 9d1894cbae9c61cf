//! Logging through the importer's logger only, with the four categories of modelDescription.xml.
//! Every message is passed as the argument of a "%s" format, so a '%' in a message can never be
//! read as a conversion. `fmi2SetDebugLogging` switches categories on and off.
use crate::sys::{
    fmi2CallbackLogger, fmi2ComponentEnvironment, fmi2Status, fmi2Status_fmi2Error, fmi2Status_fmi2Fatal,
    fmi2Status_fmi2OK,
};
use std::ffi::{c_char, CString};

/// A log category.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Category {
    /// Calls that return fmi2Error or fmi2Fatal, and why.
    StatusError,
    /// Calls that return fmi2Discard, and why; advisories of calls that succeeded (status fmi2OK).
    StatusWarning,
    /// Instantiation, mode changes, state save/restore.
    Events,
    /// Every call with its arguments.
    All,
}

impl Category {
    /// Every category, in modelDescription.xml order.
    pub const ALL: [Category; 4] = [Category::StatusError, Category::StatusWarning, Category::Events, Category::All];

    /// The category's name.
    pub fn name(self) -> &'static str {
        match self {
            Category::StatusError => "logStatusError",
            Category::StatusWarning => "logStatusWarning",
            Category::Events => "logEvents",
            Category::All => "logAll",
        }
    }

    /// What the category reports (modelDescription.xml).
    pub fn description(self) -> &'static str {
        match self {
            Category::StatusError => "calls that return fmi2Error or fmi2Fatal, and why",
            Category::StatusWarning => {
                "calls that return fmi2Discard, and why; advisories of calls that succeeded (status fmi2OK)"
            }
            Category::Events => "instantiation, mode changes, reset, FMU state save and restore",
            Category::All => "every call with its arguments",
        }
    }

    /// By name.
    pub fn from_name(name: &str) -> Option<Self> {
        Category::ALL.into_iter().find(|c| c.name() == name)
    }

    fn bit(self) -> u8 {
        1 << self as u8
    }
}

/// The importer's logger with the instance name and the enabled categories.
#[derive(Debug, Clone)]
pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    enabled: u8,
    initial: u8,
}

// The environment pointer belongs to the importer, which may move the instance between threads
// (FMI 2.0 requires it to serialise calls on one instance); we only hand it back.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger. Status messages are on from the start; events and call traces only with
    /// `logging_on` (fmi2Instantiate's loggingOn).
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
    ) -> Self {
        let mut enabled = Category::StatusError.bit() | Category::StatusWarning.bit();
        if logging_on {
            enabled |= Category::Events.bit() | Category::All.bit();
        }
        Self { callback, environment, instance_name, enabled, initial: enabled }
    }

    /// The instance name.
    pub fn instance_name(&self) -> &CString {
        &self.instance_name
    }

    /// Back to the settings of fmi2Instantiate (fmi2Reset).
    pub fn reset(&mut self) {
        self.enabled = self.initial;
    }

    /// Switches one category, or all when `category` is None.
    pub fn set(&mut self, category: Option<Category>, on: bool) {
        let bits = match category {
            Some(c) => c.bit(),
            None => Category::ALL.iter().fold(0, |b, c| b | c.bit()),
        };
        if on {
            self.enabled |= bits;
        } else {
            self.enabled &= !bits;
        }
    }

    /// Whether messages of `category` reach the importer.
    #[inline]
    pub fn enabled(&self, category: Category) -> bool {
        self.enabled & category.bit() != 0
    }

    /// Sends `message` with `status` in `category`, if enabled.
    pub fn log(&self, status: fmi2Status, category: Category, message: &str) {
        if !self.enabled(category) {
            return;
        }
        // SAFETY: the callback and environment are the importer's, valid while the instance lives.
        unsafe { send(self.callback, self.environment, self.instance_name.as_ptr(), status, category, message) };
    }

    /// An fmi2Error message.
    pub fn error(&self, message: &str) {
        self.log(fmi2Status_fmi2Error, Category::StatusError, message);
    }
    /// An fmi2Fatal message.
    pub fn fatal(&self, message: &str) {
        self.log(fmi2Status_fmi2Fatal, Category::StatusError, message);
    }
    /// An fmi2Discard message.
    pub fn warning(&self, status: fmi2Status, message: &str) {
        self.log(status, Category::StatusWarning, message);
    }
    /// An advisory about a call that succeeded: category logStatusWarning, status fmi2OK (an
    /// importer must not read advice as a warning status).
    pub fn advise(&self, message: &str) {
        self.log(fmi2Status_fmi2OK, Category::StatusWarning, message);
    }
    /// An event message.
    pub fn event(&self, message: &str) {
        self.log(fmi2Status_fmi2OK, Category::Events, message);
    }
    /// A call trace (only formatted when logAll is on).
    #[inline]
    pub fn trace(&self, message: impl FnOnce() -> String) {
        if self.enabled(Category::All) {
            self.log(fmi2Status_fmi2OK, Category::All, &message());
        }
    }
}

/// Calls the importer's logger with "%s"; interior NUL bytes are replaced so nothing is cut.
///
/// # Safety
/// `callback` must be the importer's logger (or None) and `instance_name` NULL or a valid C string.
pub unsafe fn send(
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: *const c_char,
    status: fmi2Status,
    category: Category,
    message: &str,
) {
    let Some(f) = callback else { return };
    let text = CString::new(message.replace('\0', " ")).unwrap_or_default();
    let cat = CString::new(category.name()).unwrap_or_default();
    let name = if instance_name.is_null() { c"".as_ptr() } else { instance_name };
    // SAFETY: the importer promised a valid logger for the lifetime of the instance; every
    // pointer passed is a valid NUL-terminated string that outlives the call.
    unsafe { f(environment, name, status, cat.as_ptr(), c"%s".as_ptr(), text.as_ptr()) };
}
