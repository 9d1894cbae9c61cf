//! The classical fourth-order Runge-Kutta step used for every integration (docs/scenario.md), written
//! once over any state that can be scaled and added.

/// A state an ODE integrates: closed under `self + h * k`.
pub trait OdeState: Copy {
    /// self + h k.
    fn add_scaled(&self, k: &Self, h: f64) -> Self;
}

/// `OdeState` for a struct of vectors: every field advances as self + h k.
#[macro_export]
macro_rules! ode_state {
    ($t:ty { $($field:ident),+ }) => {
        impl $crate::numerics::rk4::OdeState for $t {
            #[inline]
            fn add_scaled(&self, k: &Self, h: f64) -> Self {
                Self { $($field: self.$field + k.$field * h),+ }
            }
        }
    };
}

impl OdeState for crate::Vector6 {
    #[inline]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        self + k * h
    }
}

/// One RK4 step of x_dot = f(t, x) from (t, x) over h. `f` may fail (singular attitude):
/// the error is passed on and nothing is committed.
#[inline]
pub fn rk4<S: OdeState, E>(t: f64, x: &S, h: f64, mut f: impl FnMut(f64, &S) -> Result<S, E>) -> Result<S, E> {
    let k1 = f(t, x)?;
    rk4_from(t, x, h, k1, f)
}

/// RK4 with the first stage derivative already evaluated (the controller reuses the F(y, x2_hat)
/// it computed for the law).
#[inline]
pub fn rk4_from<S: OdeState, E>(
    t: f64,
    x: &S,
    h: f64,
    k1: S,
    mut f: impl FnMut(f64, &S) -> Result<S, E>,
) -> Result<S, E> {
    let half = 0.5 * h;
    let k2 = f(t + half, &x.add_scaled(&k1, half))?;
    let k3 = f(t + half, &x.add_scaled(&k2, half))?;
    let k4 = f(t + h, &x.add_scaled(&k3, h))?;
    let sixth = h / 6.0;
    Ok(x.add_scaled(&k1, sixth).add_scaled(&k2, 2.0 * sixth).add_scaled(&k3, 2.0 * sixth).add_scaled(&k4, sixth))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vector6;

    #[test]
    fn rk4_is_fourth_order() {
        // x' = -x: halving h divides the one-step-per-unit error by about 2^4 = 16 over a fixed span.
        let err = |n: u32| {
            let h = 1.0 / n as f64;
            let mut x = Vector6::repeat(1.0);
            for k in 0..n {
                x = rk4(k as f64 * h, &x, h, |_, x| Ok::<_, ()>(-x)).unwrap();
            }
            (x[0] - libm::exp(-1.0)).abs()
        };
        let ratio = err(10) / err(20);
        assert!(ratio > 14.0 && ratio < 18.0, "{ratio}");
    }
}
