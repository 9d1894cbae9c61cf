//! The divergence guard (docs/control.md, "Divergence guard"): a state beyond the bounds of a
//! physically meaningful airship or estimate, or a non-finite one, is refused by the step that
//! produced it, naming the quantity and the channel. The controller and the plant both apply it.
use crate::error::StepError;
use crate::Vector6;

/// Bounds of a physically meaningful controller state: |x2_hat| and |D_hat| per channel,
/// translation then rotation. An airship flies at tens of m/s and turns at a fraction of a
/// rad/s; an estimate beyond these has diverged. The auxiliary state and the unsaturated command
/// are only required to be finite: they grow with the demand the actuators cannot meet, which is
/// legitimately enormous at times (a first sample 20 km off, the 230 m `haa230` airship asking
/// for a million times its limits at the start).
pub const DIVERGENCE_BOUNDS: [(&str, [f64; 2]); 2] = [("x2_hat", [1e3, 1e2]), ("D_hat", [1e4, 1e3])];

/// Checks `v` against the bound of `quantity` (translation channels 0-2, rotation 3-5).
pub fn check_bounded(quantity: &'static str, v: &Vector6, bound: [f64; 2]) -> Result<(), StepError> {
    for (i, &x) in v.iter().enumerate() {
        let b = bound[i / 3];
        if !(x.abs() <= b) {
            return Err(StepError::Diverged { quantity, channel: i, value: x, bound: b });
        }
    }
    Ok(())
}

/// Checks that every channel of `v` is finite.
pub fn check_finite(quantity: &'static str, v: &Vector6) -> Result<(), StepError> {
    check_bounded(quantity, v, [f64::INFINITY; 2])
}
