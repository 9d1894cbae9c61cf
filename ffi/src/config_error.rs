//! `strato_config_error`: the out-param a constructor fills when it returns
//! `STRATO_STATUS_INVALID_CONFIG`, naming the field, its channel, the offending value and the
//! allowed range, plus the whole sentence ready to print. Plain fixed arrays: nothing to free.
use crate::boundary::{fill_c_array, FixedText};
use core::ffi::c_char;
use core::fmt::Write;
use strato_core::ConfigError;

/// Why a configuration was refused. Every text is NUL-terminated (truncated if ever too long).
#[allow(non_camel_case_types)]
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct strato_config_error {
    /// Section the field belongs to (`helix`, `initial_x1`, ...), or "" when none.
    pub section: [c_char; 32],
    /// Field name as in the config struct and the scenario file, e.g. "k2".
    pub field: [c_char; 48],
    /// 0-based channel of an array field, or -1 for a scalar.
    pub index: i32,
    /// The refused value.
    pub value: f64,
    /// The allowed range in words, e.g. "1 < k2 < 2".
    pub allowed: [c_char; 96],
    /// The full message, e.g. "invalid k2 = 2.5: allowed 1 < k2 < 2" (channels 1-based there).
    pub message: [c_char; 192],
}

/// A refused configuration value found either by core or by this boundary (integer codes,
/// sample time), before it is written out to C.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Refusal {
    pub section: Option<&'static str>,
    pub field: &'static str,
    pub index: Option<usize>,
    pub value: f64,
    pub allowed: &'static str,
}

impl Refusal {
    pub(crate) const fn new(field: &'static str, value: f64, allowed: &'static str) -> Self {
        Self { section: None, field, index: None, value, allowed }
    }
    pub(crate) const fn at(field: &'static str, index: usize, value: f64, allowed: &'static str) -> Self {
        Self { section: None, field, index: Some(index), value, allowed }
    }
    pub(crate) const fn in_section(mut self, section: &'static str) -> Self {
        if self.section.is_none() {
            self.section = Some(section);
        }
        self
    }

    /// The C struct, with the message worded as core words it.
    pub(crate) fn to_c(self) -> strato_config_error {
        let mut message = FixedText::<191>::new();
        let _ = message.write_str("invalid ");
        if let Some(s) = self.section {
            let _ = write!(message, "{s}.");
        }
        let _ = match self.index {
            Some(i) => write!(message, "{}[{}] = {}: allowed {}", self.field, i + 1, self.value, self.allowed),
            None => write!(message, "{} = {}: allowed {}", self.field, self.value, self.allowed),
        };
        let mut out = strato_config_error {
            section: [0; 32],
            field: [0; 48],
            index: self.index.map_or(-1, |i| i as i32),
            value: self.value,
            allowed: [0; 96],
            message: [0; 192],
        };
        fill_c_array(&mut out.section, self.section.unwrap_or(""));
        fill_c_array(&mut out.field, self.field);
        fill_c_array(&mut out.allowed, self.allowed);
        fill_c_array(&mut out.message, message.as_str());
        out
    }
}

impl From<ConfigError> for Refusal {
    fn from(e: ConfigError) -> Self {
        Self { section: e.section, field: e.field, index: e.index, value: e.value, allowed: e.allowed }
    }
}

/// Writes the refusal to `error` when the caller passed one (it is optional).
///
/// # Safety
/// `error` is NULL or points to a writable `strato_config_error`.
pub(crate) unsafe fn report(error: *mut strato_config_error, refusal: Refusal) {
    if !error.is_null() {
        // SAFETY: non-NULL and writable by the caller's contract.
        unsafe { error.write(refusal.to_c()) };
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::ffi::CStr;

    fn text(a: &[c_char]) -> &str {
        unsafe { CStr::from_ptr(a.as_ptr()) }.to_str().unwrap()
    }

    #[test]
    fn message_matches_core_wording() {
        // C users and CLI users must read the same sentence for the same mistake.
        let cfg = strato_core::ControllerConfig { k2: 2.5, ..Default::default() };
        let core_err = cfg.validate().unwrap_err();
        let c = Refusal::from(core_err).to_c();
        assert_eq!(text(&c.message), core_err.to_string());
        assert_eq!(text(&c.field), "k2");
        assert_eq!(text(&c.allowed), "1 < k2 < 2");
        assert_eq!((c.index, c.value), (-1, 2.5));
        let r = Refusal::at("r1", 3, 0.0, "> 0").in_section("controller").to_c();
        assert_eq!(text(&r.message), "invalid controller.r1[4] = 0: allowed > 0");
        assert_eq!((text(&r.section), r.index), ("controller", 3));
    }
}
