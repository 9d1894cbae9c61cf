//! The RK4 step policy (docs/scenario.md, "Simulation semantics"): which intervals the
//! integrators accept and into how many equal substeps of at most `max_step` they cut one.
//! The plant, the controller and the loop all advance through it.
pub use crate::numerics::limits::MAX_SUBSTEPS;

/// True when h is a step the integrators take: > 0, finite, and at most [`MAX_SUBSTEPS`]
/// substeps of `max_step`.
pub fn valid_step(h: f64, max_step: f64) -> bool {
    h > 0.0 && h.is_finite() && h / max_step <= MAX_SUBSTEPS as f64
}

/// Number of equal substeps of at most `max_step` covering h (a relative 1e-9 of slack so that a
/// communication step that is max_step up to rounding takes one substep).
pub fn substeps(h: f64, max_step: f64) -> u32 {
    if !(max_step > 0.0) || !(h > 0.0) {
        return 1;
    }
    let n = libm::ceil(h / max_step * (1.0 - 1e-9));
    if n < 1.0 {
        1
    } else if n > 1e9 {
        1_000_000_000
    } else {
        n as u32
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn substeps_cover_the_interval() {
        // n substeps of at most max_step cover h, with max_step up to rounding taking one.
        assert_eq!(substeps(1e-3, 1e-3), 1);
        assert_eq!(substeps(0.1 * 0.01, 1e-3), 1);
        assert_eq!(substeps(1e-2, 1e-3), 10);
        assert_eq!(substeps(2.5e-3, 1e-3), 3);
    }

    #[test]
    fn a_million_substeps_is_the_cap() {
        // The cap bounds the work of one call: exactly MAX_SUBSTEPS is accepted, one more is not.
        assert!(valid_step(1e-3 * MAX_SUBSTEPS as f64, 1e-3));
        assert!(!valid_step(1e-3 * (MAX_SUBSTEPS as f64 + 1.0), 1e-3));
        assert!(!valid_step(0.0, 1e-3) && !valid_step(f64::NAN, 1e-3));
    }
}
