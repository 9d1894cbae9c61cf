//! Kinematics x1_dot = R nu (docs/model.md, "Kinematics"; paper eqs. 8-9): R = blockdiag(R1, R2),
//! its inverse blockdiag(R1^T, R2^-1), and the time-derivative term R_dot nu.
use crate::error::StepError;
use crate::{Matrix3, Vector3, Vector6};
use libm::sincos;

pub use crate::numerics::limits::SINGULAR_MARGIN;

/// R, R^-1 and the trigonometry of one attitude, computed once and reused.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Kinematics {
    /// Earth-from-body rotation R1 (ZYX Euler).
    pub r1: Matrix3,
    /// Euler-rate matrix R2.
    pub r2: Matrix3,
    /// Its inverse R2^-1.
    pub r2_inv: Matrix3,
    sphi: f64,
    cphi: f64,
    sth: f64,
    cth: f64,
}

impl Kinematics {
    /// Kinematics at attitude gamma = (phi, theta, psi). Errors at a singular attitude.
    pub fn new(gamma: &Vector3) -> Result<Self, StepError> {
        let (phi, theta, psi) = (gamma[0], gamma[1], gamma[2]);
        let (sphi, cphi) = sincos(phi);
        let (sth, cth) = sincos(theta);
        let (spsi, cpsi) = sincos(psi);
        if !(phi.is_finite() && theta.is_finite() && psi.is_finite()) {
            // Inputs are checked before they get here, so this is a state that blew up.
            return Err(StepError::NonFiniteState);
        }
        if !(cth.abs() >= SINGULAR_MARGIN) {
            return Err(StepError::SingularAttitude { theta });
        }
        let tth = sth / cth;
        #[rustfmt::skip] // the matrix layout
        let r1 = Matrix3::new(
            cpsi * cth, cpsi * sth * sphi - spsi * cphi, cpsi * sth * cphi + spsi * sphi,
            spsi * cth, spsi * sth * sphi + cpsi * cphi, spsi * sth * cphi - cpsi * sphi,
            -sth, cth * sphi, cth * cphi,
        );
        #[rustfmt::skip] // the matrix layout
        let r2 = Matrix3::new(
            1.0, sphi * tth, cphi * tth,
            0.0, cphi, -sphi,
            0.0, sphi / cth, cphi / cth,
        );
        #[rustfmt::skip] // the matrix layout
        let r2_inv = Matrix3::new(
            1.0, 0.0, -sth,
            0.0, cphi, sphi * cth,
            0.0, -sphi, cphi * cth,
        );
        Ok(Self { r1, r2, r2_inv, sphi, cphi, sth, cth })
    }

    /// Kinematics of the attitude part of x1 = (zeta, gamma).
    pub fn of_x1(x1: &Vector6) -> Result<Self, StepError> {
        Self::new(&x1.fixed_rows::<3>(3).into_owned())
    }

    /// Body z axis of gravity, e3 = R1^T (0, 0, 1) = (-s_th, s_phi c_th, c_phi c_th).
    pub fn gravity_axis(&self) -> Vector3 {
        Vector3::new(-self.sth, self.sphi * self.cth, self.cphi * self.cth)
    }

    /// x2 = R nu.
    pub fn r(&self, nu: &Vector6) -> Vector6 {
        let (v, w) = split(nu);
        join(&(self.r1 * v), &(self.r2 * w))
    }

    /// nu = R^-1 x2.
    pub fn r_inv(&self, x2: &Vector6) -> Vector6 {
        let (a, b) = split(x2);
        join(&(self.r1.transpose() * a), &(self.r2_inv * b))
    }

    /// R as a 6x6 matrix.
    pub fn r_matrix(&self) -> crate::Matrix6 {
        let mut r = crate::Matrix6::zeros();
        r.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.r1);
        r.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.r2);
        r
    }

    /// R^-1 as a 6x6 matrix.
    pub fn r_inv_matrix(&self) -> crate::Matrix6 {
        let mut r = crate::Matrix6::zeros();
        r.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.r1.transpose());
        r.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.r2_inv);
        r
    }

    /// R_dot nu = (R1 (w x v), (dR2/dphi phi_dot + dR2/dtheta theta_dot) w).
    pub fn r_dot_nu(&self, nu: &Vector6) -> Vector6 {
        let (v, w) = split(nu);
        let lin = self.r1 * w.cross(&v);
        let gamma_dot = self.r2 * w;
        let (phi_dot, theta_dot) = (gamma_dot[0], gamma_dot[1]);
        let (s, c, cth, sth) = (self.sphi, self.cphi, self.cth, self.sth);
        let tth = sth / cth;
        let c2 = cth * cth;
        #[rustfmt::skip] // the matrix layout
        let d_phi = Matrix3::new(
            0.0, c * tth, -s * tth,
            0.0, -s, -c,
            0.0, c / cth, -s / cth,
        );
        #[rustfmt::skip] // the matrix layout
        let d_theta = Matrix3::new(
            0.0, s / c2, c / c2,
            0.0, 0.0, 0.0,
            0.0, s * sth / c2, c * sth / c2,
        );
        let ang = (d_phi * phi_dot + d_theta * theta_dot) * w;
        join(&lin, &ang)
    }
}

/// Splits a 6-vector into its linear and angular halves.
#[inline]
pub fn split(x: &Vector6) -> (Vector3, Vector3) {
    (Vector3::new(x[0], x[1], x[2]), Vector3::new(x[3], x[4], x[5]))
}

/// Joins two halves into a 6-vector.
#[inline]
pub fn join(a: &Vector3, b: &Vector3) -> Vector6 {
    Vector6::new(a[0], a[1], a[2], b[0], b[1], b[2])
}

#[cfg(test)]
mod tests {
    use super::*;

    fn attitudes() -> [Vector3; 4] {
        [
            Vector3::new(0.0, 0.0, 0.0),
            Vector3::new(0.3, -0.4, 2.5),
            Vector3::new(-1.2, 1.3, -3.0),
            Vector3::new(0.05, 0.7, 0.9),
        ]
    }

    #[test]
    fn r_times_r_inverse_is_identity() {
        // R^-1 = blockdiag(R1^T, R2^-1) is the exact inverse of R away from theta = +-90 deg.
        for g in attitudes() {
            let k = Kinematics::new(&g).unwrap();
            let i = k.r_matrix() * k.r_inv_matrix();
            assert!((i - crate::Matrix6::identity()).abs().max() < 1e-12, "{g:?}");
        }
    }

    #[test]
    fn r_dot_nu_matches_finite_difference() {
        // d/dt (R(x1(t))) nu at fixed nu, with x1_dot = R nu, is what R_dot nu means.
        let nu = Vector6::new(4.0, -1.0, 0.5, 0.02, -0.03, 0.05);
        for g in attitudes() {
            let x1 = join(&Vector3::new(1.0, 2.0, 3.0), &g);
            let k = Kinematics::of_x1(&x1).unwrap();
            let x1_dot = k.r(&nu);
            let h = 1e-6;
            let kp = Kinematics::of_x1(&(x1 + x1_dot * h)).unwrap();
            let km = Kinematics::of_x1(&(x1 - x1_dot * h)).unwrap();
            let fd = (kp.r(&nu) - km.r(&nu)) / (2.0 * h);
            assert!((fd - k.r_dot_nu(&nu)).abs().max() < 1e-7, "{g:?}");
        }
    }

    #[test]
    fn singular_attitude_is_an_error() {
        // 1/cos(theta) in R2 has no finite value at theta = 90 deg.
        let e = Kinematics::new(&Vector3::new(0.0, core::f64::consts::FRAC_PI_2, 0.0)).unwrap_err();
        assert!(matches!(e, StepError::SingularAttitude { .. }));
        assert!(Kinematics::new(&Vector3::new(0.0, f64::NAN, 0.0)).is_err());
    }

    #[test]
    fn r1_is_a_rotation() {
        // R1 is orthonormal with determinant +1 for every attitude.
        for g in attitudes() {
            let k = Kinematics::new(&g).unwrap();
            assert!((k.r1 * k.r1.transpose() - Matrix3::identity()).abs().max() < 1e-14);
            assert!((k.r1.determinant() - 1.0).abs() < 1e-14);
        }
    }
}
