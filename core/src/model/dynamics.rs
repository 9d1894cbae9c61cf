//! Airship dynamics M nu_dot = [f_k + f_GB + f_A; n_k + n_GB + n_A] + u + d (docs/model.md,
//! "Dynamics"; paper eq. 10) and the control form x2_dot = F(x1, x2) + B(x1) u + D with
//! F = R_dot nu + R M^-1 f, B = R M^-1, B^-1 = M R^-1 (docs/control.md; paper eqs. 11-15).
use crate::error::ConfigError;
use crate::model::kinematics::{join, split, Kinematics};
use crate::model::params::ModelParams;
use crate::{Matrix3, Matrix6, Vector3, Vector6};
use libm::{asin, atan2, cbrt, pow, sqrt};

/// Below this airspeed the aerodynamic forces are zero (docs/model.md).
pub const MIN_AIRSPEED: f64 = 0.1;

/// Cross-product matrix S(r): S(r) x = r x x.
fn skew(r: &Vector3) -> Matrix3 {
    Matrix3::new(0.0, -r[2], r[1], r[2], 0.0, -r[0], -r[1], r[0], 0.0)
}

/// Kirchhoff mass matrix M = [[m I + A11, -m S(r_g)], [m S(r_g), J]].
pub fn mass_matrix(p: &ModelParams) -> Matrix6 {
    let rg = Vector3::new(p.x_g, p.y_g, p.z_g);
    let ms = skew(&rg) * p.m;
    let mut mm = Matrix6::zeros();
    mm.fixed_view_mut::<3, 3>(0, 0).copy_from(&Matrix3::from_diagonal(&Vector3::new(
        p.m + p.a11,
        p.m + p.a22,
        p.m + p.a33,
    )));
    mm.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-ms));
    mm.fixed_view_mut::<3, 3>(3, 0).copy_from(&ms);
    mm.fixed_view_mut::<3, 3>(3, 3).copy_from(&Matrix3::new(p.jx, 0.0, -p.jxz, 0.0, p.jy, 0.0, -p.jxz, 0.0, p.jz));
    mm
}

/// A validated airship model with its mass matrix and inverse computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Airship {
    params: ModelParams,
    mass: Matrix6,
    mass_inv: Matrix6,
    r_g: Vector3,
    s_ref: f64,
    l_ref: f64,
    weight: f64,
}

impl Airship {
    /// Validates the parameters and precomputes M, M^-1 and the reference geometry.
    pub fn new(params: ModelParams) -> Result<Self, ConfigError> {
        params.validate()?;
        let mass = mass_matrix(&params);
        let mass_inv = mass.try_inverse().ok_or(ConfigError::new("m", params.m, "a mass matrix that is invertible"))?;
        Ok(Self {
            params,
            mass,
            mass_inv,
            r_g: Vector3::new(params.x_g, params.y_g, params.z_g),
            s_ref: pow(params.vol, 2.0 / 3.0),
            l_ref: cbrt(params.vol),
            weight: params.weight(),
        })
    }

    /// The parameters this model was built from.
    pub fn params(&self) -> &ModelParams {
        &self.params
    }
    /// M.
    pub fn mass(&self) -> &Matrix6 {
        &self.mass
    }
    /// M^-1.
    pub fn mass_inv(&self) -> &Matrix6 {
        &self.mass_inv
    }

    /// Kinetic energy nu^T M nu / 2 \[J\].
    pub fn kinetic_energy(&self, nu: &Vector6) -> f64 {
        0.5 * nu.dot(&(self.mass * nu))
    }

    /// Kinetic (Coriolis, centripetal, Munk) force and moment: f_k = -w x p_v, n_k = -w x p_w - v x p_v.
    pub fn kinetic(&self, nu: &Vector6) -> Vector6 {
        let (v, w) = split(nu);
        let p = &self.params;
        let pv =
            Vector3::new((p.m + p.a11) * v[0], (p.m + p.a22) * v[1], (p.m + p.a33) * v[2]) + w.cross(&self.r_g) * p.m;
        let jw = Vector3::new(p.jx * w[0] - p.jxz * w[2], p.jy * w[1], -p.jxz * w[0] + p.jz * w[2]);
        let pw = self.r_g.cross(&v) * p.m + jw;
        join(&(-w.cross(&pv)), &(-w.cross(&pw) - v.cross(&pv)))
    }

    /// Gravity and buoyancy: f_GB = (W - B) e3, n_GB = W (r_g x e3).
    pub fn gravity_buoyancy(&self, kin: &Kinematics) -> Vector6 {
        let e3 = kin.gravity_axis();
        join(&(e3 * (self.weight - self.params.buoyancy)), &(self.r_g.cross(&e3) * self.weight))
    }

    /// Aerodynamic force and moment (docs/model.md), zero below 0.1 m/s airspeed.
    pub fn aerodynamic(&self, nu: &Vector6) -> Vector6 {
        let p = &self.params;
        let (u, v, w) = (nu[0], nu[1], nu[2]);
        let speed = sqrt(u * u + v * v + w * w);
        if !(speed >= MIN_AIRSPEED) {
            return Vector6::zeros();
        }
        let qbar = 0.5 * p.rho * speed * speed;
        let alpha = atan2(w, u);
        let beta = asin((v / speed).clamp(-1.0, 1.0));
        let damp = p.rho * speed * self.s_ref * self.l_ref * self.l_ref / 4.0;
        Vector6::new(
            -p.rho * self.s_ref * p.cd0 * u.abs() * u / 2.0,
            qbar * self.s_ref * p.cy_beta * beta,
            -qbar * self.s_ref * p.cl_alpha * alpha,
            damp * p.clp * nu[3],
            damp * p.cmq * nu[4],
            damp * p.cnr * nu[5],
        )
    }

    /// Sum of the model forces [f_k + f_GB + f_A; n_k + n_GB + n_A] in the body frame.
    pub fn forces(&self, kin: &Kinematics, nu: &Vector6) -> Vector6 {
        self.kinetic(nu) + self.gravity_buoyancy(kin) + self.aerodynamic(nu)
    }

    /// The model forces on the air-relative velocity nu_r in air of density `ratio` times `rho`:
    /// kinetic terms on nu_r, buoyancy times the ratio (a constant-volume envelope), aerodynamics
    /// (linear in the density) times the ratio (docs/model.md, "Wind").
    pub fn forces_in_air(&self, kin: &Kinematics, nu_r: &Vector6, ratio: f64) -> Vector6 {
        let e3 = kin.gravity_axis();
        let gb = join(&(e3 * (self.weight - self.params.buoyancy * ratio)), &(self.r_g.cross(&e3) * self.weight));
        self.kinetic(nu_r) + gb + self.aerodynamic(nu_r) * ratio
    }

    /// The force and moment of an accelerating air mass, a_w the air's acceleration in the body
    /// frame: the pressure gradient that accelerates the displaced air (B / g, Froude-Krylov, at
    /// the centre of volume) less the rigid body's part of M a_w, which is [m a_w; m r_g x a_w]
    /// (docs/model.md, "Wind"). Zero for a steady uniform wind.
    pub fn air_acceleration_force(&self, a_w: &Vector3, ratio: f64) -> Vector6 {
        let p = &self.params;
        join(&(a_w * (p.buoyancy * ratio / p.g - p.m)), &(-self.r_g.cross(a_w) * p.m))
    }

    /// Body acceleration nu_dot = M^-1 (forces + u) for an applied input u (body frame).
    pub fn nu_dot(&self, kin: &Kinematics, nu: &Vector6, u: &Vector6) -> Vector6 {
        self.mass_inv * (self.forces(kin, nu) + u)
    }

    /// F(x1, x2) = R_dot nu + R M^-1 f with nu = R^-1 x2 (docs/control.md, Model form).
    pub fn drift(&self, kin: &Kinematics, x2: &Vector6) -> Vector6 {
        let nu = kin.r_inv(x2);
        kin.r_dot_nu(&nu) + kin.r(&(self.mass_inv * self.forces(kin, &nu)))
    }

    /// B(x1) v = R M^-1 v.
    pub fn input_gain(&self, kin: &Kinematics, v: &Vector6) -> Vector6 {
        kin.r(&(self.mass_inv * v))
    }

    /// B^-1(x1) a = M R^-1 a: the body force and torque that produce the x2 acceleration a.
    pub fn input_gain_inv(&self, kin: &Kinematics, a: &Vector6) -> Vector6 {
        self.mass * kin.r_inv(a)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::params::ModelParams;

    fn ship() -> Airship {
        Airship::new(ModelParams::strato80()).unwrap()
    }

    #[test]
    fn mass_matrix_is_symmetric_positive_definite() {
        // Kinetic energy nu^T M nu / 2 is positive for every motion, and M = M^T by construction.
        for p in [ModelParams::strato80(), ModelParams::haa230()] {
            let a = Airship::new(p).unwrap();
            assert_eq!(a.mass(), &a.mass().transpose());
            assert!(a.mass().symmetric_eigenvalues().iter().all(|&l| l > 0.0));
            assert!((a.mass() * a.mass_inv() - Matrix6::identity()).abs().max() < 1e-9);
        }
    }

    #[test]
    fn kinetic_terms_do_no_work() {
        // The Kirchhoff kinetic terms are gyroscopic: nu . [f_k; n_k] = 0, so they conserve nu^T M nu / 2.
        let a = Airship::new(ModelParams::haa230()).unwrap();
        let nu = Vector6::new(4.0, -1.0, 0.5, 0.02, -0.03, 0.05);
        let power = nu.dot(&a.kinetic(&nu));
        assert!(power.abs() < 1e-9 * a.kinetic_energy(&nu));
    }

    #[test]
    fn b_inverse_inverts_b() {
        let a = ship();
        let kin = Kinematics::new(&Vector3::new(0.2, -0.3, 1.0)).unwrap();
        let v = Vector6::new(1.0, 2.0, 3.0, 4.0, 5.0, 6.0);
        let back = a.input_gain_inv(&kin, &a.input_gain(&kin, &v));
        assert!((back - v).abs().max() < 1e-9);
    }

    #[test]
    fn neutral_buoyancy_level_has_no_static_force() {
        // W = B and the CG straight below the CV: at rest and level, no force and no moment.
        let a = ship();
        let kin = Kinematics::new(&Vector3::zeros()).unwrap();
        assert_eq!(a.forces(&kin, &Vector6::zeros()), Vector6::zeros());
    }

    #[test]
    fn pendulum_moment_rights_the_ship() {
        // CG below CV: a roll to starboard gives a restoring (negative) roll moment.
        let a = ship();
        let kin = Kinematics::new(&Vector3::new(0.1, 0.0, 0.0)).unwrap();
        assert!(a.gravity_buoyancy(&kin)[3] < 0.0);
    }

    #[test]
    fn aerodynamics_oppose_motion() {
        // Drag and damping dissipate: the aerodynamic power is negative.
        let a = ship();
        let nu = Vector6::new(5.0, 0.3, -0.2, 0.01, 0.02, -0.03);
        assert!(nu.dot(&a.aerodynamic(&nu)) < 0.0);
        assert_eq!(a.aerodynamic(&Vector6::new(0.05, 0.0, 0.0, 1.0, 0.0, 0.0)), Vector6::zeros());
    }
}
