//! The control law of a controller as one value (docs/control.md, "BNFTSMC" and "BSMC
//! baseline"; paper eqs. 37-50): the law's gains with its auxiliary step. BNFTSMC carries the
//! anti-windup auxiliary system (paper eq. 40); BSMC has none, so its lambda stays at zero. The
//! choice between them is made here, once, from [`crate::Law`].
use crate::config::controller::{ControllerConfig, Law};
use crate::law::auxiliary::{AuxState, AuxiliarySystem};
use crate::law::bnftsmc::{Bnftsmc, LawInput, LawOutput};
use crate::law::bsmc::Bsmc;
use crate::Vector6;

/// The law a controller applies, with its own gains.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ControlLaw {
    /// The paper's BNFTSMC with its auxiliary system.
    Bnftsmc(Bnftsmc),
    /// The BSMC baseline (no auxiliary system).
    Bsmc(Bsmc),
}

impl ControlLaw {
    /// The law of a validated configuration, with its gains.
    pub fn of(c: &ControllerConfig) -> Self {
        let v = Vector6::from_row_slice;
        match c.law {
            Law::Bnftsmc => ControlLaw::Bnftsmc(Bnftsmc {
                aux: AuxiliarySystem { c1: v(&c.c1), c2: v(&c.c2) },
                r1: v(&c.r1),
                r2: v(&c.r2),
                k1: c.k1,
                k2: c.k2,
                rho_s: v(&c.rho_s),
                eta: v(&c.eta),
                switching: c.switching,
                boundary_layer: c.boundary_layer,
            }),
            Law::Bsmc => ControlLaw::Bsmc(Bsmc {
                c1: v(&c.c1),
                rho_s: v(&c.rho_s),
                eta: v(&c.eta),
                switching: c.switching,
                boundary_layer: c.boundary_layer,
            }),
        }
    }

    /// The commanded acceleration in x2 coordinates and the sliding variable.
    #[inline]
    pub fn law(&self, input: &LawInput) -> LawOutput {
        match self {
            ControlLaw::Bnftsmc(l) => l.law(input),
            ControlLaw::Bsmc(l) => l.law(input),
        }
    }

    /// The auxiliary state over h with B(y) du held (`b_du` is evaluated only by a law that has
    /// an auxiliary system), in `n` RK4 substeps; unchanged for BSMC.
    #[inline]
    pub fn advance_auxiliary(&self, lambda: &AuxState, b_du: impl FnOnce() -> Vector6, h: f64, n: u32) -> AuxState {
        match self {
            ControlLaw::Bnftsmc(l) => l.aux.advance(lambda, &b_du(), h, n),
            ControlLaw::Bsmc(_) => *lambda,
        }
    }

    /// (lambda1_dot, lambda2_dot) with B(y) du; zero for BSMC.
    #[inline]
    pub fn auxiliary_derivative(&self, lambda: &AuxState, b_du: impl FnOnce() -> Vector6) -> (Vector6, Vector6) {
        match self {
            ControlLaw::Bnftsmc(l) => l.aux.derivative(&lambda.lambda1, &lambda.lambda2, &b_du()),
            ControlLaw::Bsmc(_) => (Vector6::zeros(), Vector6::zeros()),
        }
    }
}
