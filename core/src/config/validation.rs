//! Validation of the configuration types against their parameter tables (docs/control.md,
//! "Defaults and allowed ranges"; docs/model.md, "Validity of the parameters" and "Wind"). The
//! types sit below the tables ([`crate::config::schema`] reads them), so their `validate` methods live
//! here, above both: every key against its row, then the checks that span keys.
use crate::config::controller::ControllerConfig;
use crate::config::plant::{PlantConfig, PLANT};
use crate::config::schema;
use crate::error::ConfigError;
use crate::model::params::ModelParams;
use crate::model::wind::WindConfig;
use crate::reference::ReferenceConfig;

impl ControllerConfig {
    /// Checks every entry of the parameter table ([`crate::config::schema`]) and the nominal model.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for p in schema::controller_parameters() {
            p.validate(self)?;
        }
        self.nominal.validate()
    }
}

impl ModelParams {
    /// Checks every parameter against its range in the parameter table ([`schema::MODEL`]),
    /// then that the full mass matrix is positive definite; the error names the field, its value
    /// and the allowed range.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for p in &schema::MODEL {
            p.validate(self)?;
        }
        // The full 6x6 mass matrix must be positive definite (a CG offset can break it).
        let mass = crate::model::dynamics::mass_matrix(self);
        if mass.cholesky().is_none() {
            return Err(ConfigError::new("z_g", self.z_g, "a CG offset that keeps the mass matrix positive definite"));
        }
        Ok(())
    }
}

impl WindConfig {
    /// Every key against its range in [`crate::config::schema::WIND`], then the profile and the keys that
    /// depend on each other; the error is in section `wind`.
    pub fn validate(&self) -> Result<(), ConfigError> {
        self.validate_unlocated().map_err(|e| e.in_section("wind"))
    }

    fn validate_unlocated(&self) -> Result<(), ConfigError> {
        for p in &schema::WIND {
            p.validate(self)?;
        }
        let pts = self.profile.as_slice();
        for (i, pt) in pts.iter().enumerate() {
            if let Some(v) = pt.iter().find(|v| !v.is_finite()) {
                return Err(ConfigError::at("profile", i, *v, "finite [altitude, north, east] points"));
            }
            if i > 0 && !(pt[0] > pts[i - 1][0]) {
                return Err(ConfigError::at("profile", i, pt[0], "altitudes increasing from point to point"));
            }
        }
        if self.turbulence_sigma > 0.0 && self.turbulence_probability > 0.0 {
            return Err(ConfigError::new(
                "turbulence_sigma",
                self.turbulence_sigma,
                "0 when turbulence_probability is given (give the intensity one way)",
            ));
        }
        if self.sigma() > 0.0 && !(self.airspeed() > 0.0) {
            return Err(ConfigError::new(
                "turbulence_airspeed",
                self.turbulence_airspeed,
                "> 0 m/s, or a mean wind (0 = its speed): the frozen field is crossed at the airspeed",
            ));
        }
        Ok(())
    }
}

impl ReferenceConfig {
    /// Every key of the kind (and `kind` itself) against its row of [`schema::REFERENCE`]; the
    /// checks that depend on the rest of the scenario follow in `ReferenceConfig::validate`.
    pub(crate) fn validate_keys(&self) -> Result<(), ConfigError> {
        for p in schema::REFERENCE.iter().filter(|p| p.key == "kind" || self.kind_keys().contains(&p.key)) {
            p.validate(self)?;
        }
        Ok(())
    }
}

impl PlantConfig {
    /// Every row of [`PLANT`] (the initial state, max_step), then the model parameters and the
    /// disturbance.
    pub fn validate(&self) -> Result<(), ConfigError> {
        for p in &PLANT {
            p.validate(self)?;
        }
        self.model.validate()?;
        self.disturbance.validate()
    }
}
