//! `strato_model_params`: the 21 physical parameters of the airship (docs/model.md), named as in the
//! scenario file and the FMU, and `strato_model_preset` to fill them from a named preset.
use crate::boundary::{boundary, try_out, try_ref};
use crate::mirror::{self, mirror};
use crate::status::strato_status;
use core::ffi::{c_char, CStr};
use strato_core::{schema, ConfigError, ModelParams, Preset};

/// Physical parameters of the airship, SI units (docs/model.md, "Parameters"). The field
/// comments are core's parameter table's words (`tests/schema_docs.rs` compares them).
#[allow(non_camel_case_types, non_snake_case)]
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct strato_model_params {
    /// Mass [kg]. Allowed: m > 0. Default: 1489.7013484302322 (strato80).
    pub m: f64,
    /// Added mass along x [kg]. Allowed: >= 0 (added mass). Default: 121.49594543027543 (strato80).
    pub a11: f64,
    /// Added mass along y [kg]. Allowed: >= 0 (added mass). Default: 1280.7864988399253 (strato80).
    pub a22: f64,
    /// Added mass along z [kg]. Allowed: >= 0 (added mass). Default: 1280.7864988399253 (strato80).
    pub a33: f64,
    /// Roll inertia incl. added inertia [kg.m2]. Allowed: Jx > 0. Default: 59588.05393720929
    /// (strato80).
    pub Jx: f64,
    /// Pitch inertia incl. added inertia [kg.m2]. Allowed: > 0 (inertia positive definite).
    /// Default: 814418.108210117 (strato80).
    pub Jy: f64,
    /// Yaw inertia incl. added inertia [kg.m2]. Allowed: > 0 (inertia positive definite). Default:
    /// 814418.108210117 (strato80).
    pub Jz: f64,
    /// Product of inertia [kg.m2]. Allowed: Jxz^2 < Jx Jz (inertia positive definite). Default: 0
    /// (strato80).
    pub Jxz: f64,
    /// Centre of gravity x [m]. Allowed: a finite number (mass matrix positive definite). Default:
    /// 0 (strato80).
    pub x_g: f64,
    /// Centre of gravity y [m]. Allowed: a finite number (mass matrix positive definite). Default:
    /// 0 (strato80).
    pub y_g: f64,
    /// Centre of gravity z (below the centre of volume) [m]. Allowed: a finite number (mass matrix
    /// positive definite). Default: 2 (strato80).
    pub z_g: f64,
    /// Air density [kg/m3]. Allowed: rho > 0. Default: 0.08891 (strato80).
    pub rho: f64,
    /// Gravity [m/s2]. Allowed: g > 0. Default: 9.81 (strato80).
    pub g: f64,
    /// Envelope volume [m3]. Allowed: vol > 0. Default: 16755.160819145563 (strato80).
    pub vol: f64,
    /// Buoyancy B [N]. Allowed: buoyancy >= 0. Default: 14613.97022810058 (strato80).
    pub buoyancy: f64,
    /// Zero-lift drag coefficient [1]. Allowed: CD0 >= 0. Default: 0.03 (strato80).
    pub CD0: f64,
    /// Side-force slope [1/rad]. Allowed: a finite number. Default: -0.6245239966925973 (strato80).
    pub CYbeta: f64,
    /// Lift slope [1/rad]. Allowed: a finite number. Default: 0.649352167814933 (strato80).
    pub CLalpha: f64,
    /// Roll damping [1/rad]. Allowed: <= 0 (damping). Default: -0.11459155902616465 (strato80).
    pub Clp: f64,
    /// Pitch damping [1/rad]. Allowed: <= 0 (damping). Default: -3.724225668350351 (strato80).
    pub Cmq: f64,
    /// Yaw damping [1/rad]. Allowed: <= 0 (damping). Default: -3.724225668350351 (strato80).
    pub Cnr: f64,
}

mirror!(
    strato_model_params,
    ModelParams,
    schema::MODEL.iter(),
    [m, a11, a22, a33, Jx, Jy, Jz, Jxz, x_g, y_g, z_g, rho, g, vol, buoyancy, CD0, CYbeta, CLalpha, Clp, Cmq, Cnr,]
);

impl From<ModelParams> for strato_model_params {
    fn from(p: ModelParams) -> Self {
        let mut out = Self::default();
        mirror::export(&p, &mut out);
        out
    }
}

impl strato_model_params {
    /// Core's parameters (validated by core where they are used, with the rest of the config).
    pub(crate) fn to_core(self) -> Result<ModelParams, ConfigError> {
        let mut p = ModelParams::strato80();
        mirror::import(&self, &mut p)?;
        Ok(p)
    }
}

/// Fills `out` with a named preset: "strato80" (the paper-scale 80 m airship, the default) or
/// "haa230" (a large high-altitude airship). `STRATO_STATUS_UNKNOWN_NAME` for any other name.
///
/// Statuses: OK, NULL_ARGUMENT, UNKNOWN_NAME.
///
/// # Safety
/// `name` is NULL or a NUL-terminated string; `out` is NULL or writable.
#[no_mangle]
pub unsafe extern "C" fn strato_model_preset(name: *const c_char, out: *mut strato_model_params) -> strato_status {
    boundary! {
        try_ref!(name);
        let out = try_out!(out);
        // SAFETY: non-NULL and NUL-terminated by the caller's contract.
        let name = unsafe { CStr::from_ptr(name) };
        let Some(preset) = name.to_str().ok().and_then(Preset::from_name) else {
            return strato_status::UnknownName;
        };
        // SAFETY: checked non-NULL above; writable by contract.
        unsafe { out.write(preset.params().into()) };
        strato_status::Ok
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversion_round_trips_every_field() {
        // Every parameter must survive C and back, or a C user would silently fly another ship.
        crate::mirror::tests::round_trips::<strato_model_params>(ModelParams::haa230());
        // The C struct has exactly 21 doubles, in the order of the FMU table.
        assert_eq!(core::mem::size_of::<strato_model_params>(), 21 * 8);
        let p = crate::mirror::tests::all_changed::<strato_model_params>(&ModelParams::strato80());
        let as_array: [f64; 21] = unsafe { core::mem::transmute(strato_model_params::from(p)) };
        let order: Vec<f64> = p.fields().iter().map(|f| f.1).collect();
        assert_eq!(as_array.to_vec(), order);
    }

    #[test]
    fn presets_by_name() {
        let mut out = strato_model_params::from(ModelParams::strato80());
        let before = out;
        assert_eq!(unsafe { strato_model_preset(c"haa230".as_ptr(), &mut out) }, strato_status::Ok);
        assert_eq!(out.to_core().unwrap(), ModelParams::haa230());
        let mut untouched = before;
        assert_eq!(unsafe { strato_model_preset(c"zeppelin".as_ptr(), &mut untouched) }, strato_status::UnknownName);
        assert_eq!(untouched, before);
        assert_eq!(unsafe { strato_model_preset(core::ptr::null(), &mut untouched) }, strato_status::NullArgument);
        assert_eq!(
            unsafe { strato_model_preset(c"strato80".as_ptr(), core::ptr::null_mut()) },
            strato_status::NullArgument
        );
    }
}
