//! Steady-state Kalman gains of the discrete observer's per-channel model (docs/control.md,
//! "Declared measurement noise"). State (x1, x2, D), y = x1 + v with v ~ N(0, sigma^2), D a
//! Wiener process of intensity q^2 (q = `disturbance_rate`); over a sample T:
//!
//! ```text
//! A = [[1, T, T^2/2], [0, 1, T], [0, 0, 1]]
//! Q = q^2 [[T^5/20, T^4/8, T^3/6], [T^4/8, T^3/3, T^2/2], [T^3/6, T^2/2, T]]
//! P- = A P A^T + Q,  K = P- H^T / (H P- H^T + sigma^2),  P = (I - K H) P-,  H = [1, 0, 0]
//! ```
//!
//! The fixed point P- of this recursion solves the filter's discrete algebraic Riccati equation;
//! it is found by the structure-preserving doubling algorithm (each iteration doubles the horizon
//! of the recursion, so about 60 iterations reach any horizon a run can have), with fixed-size
//! 3x3 matrices: no allocation, and only +, -, *, / so every target gets the same bits.
use crate::{Matrix3, Vector3};
use nalgebra::SMatrix;

/// A 4x4 matrix (the ramp disturbance model).
pub type Matrix4 = nalgebra::Matrix4<f64>;
/// A 4-vector (the ramp model's gains).
pub type Vector4 = nalgebra::Vector4<f64>;

/// The most doubling iterations (a horizon of 2^64 samples: the recursion has converged long
/// before, at any noise and any T the parameter table allows).
const MAX_DOUBLINGS: usize = 64;

/// The per-channel model over a sample T: (A, Q) of the module doc.
pub fn model(t: f64, q: f64) -> (Matrix3, Matrix3) {
    let (t2, t3) = (t * t, t * t * t);
    let (t4, t5) = (t2 * t2, t2 * t3);
    let q2 = q * q;
    let a = Matrix3::new(1.0, t, 0.5 * t2, 0.0, 1.0, t, 0.0, 0.0, 1.0);
    let qm = Matrix3::new(t5 / 20.0, t4 / 8.0, t3 / 6.0, t4 / 8.0, t3 / 3.0, t2 / 2.0, t3 / 6.0, t2 / 2.0, t) * q2;
    (a, qm)
}

/// The a-priori covariance P- at the fixed point of the recursion, or None when the doubling
/// fails (a non-finite or singular intermediate; not reached for sigma, q, T > 0 and finite).
pub fn steady_state_prior(t: f64, sigma: f64, q: f64) -> Option<Matrix3> {
    let (f, qm) = model(t, q);
    doubling(&f, &qm, sigma)
}

/// The fixed point P- of P- = F P F^T + Q with the scalar measurement of the first state at
/// noise std sigma, for any model size N (the constant and the ramp disturbance models).
fn doubling<const N: usize>(f: &SMatrix<f64, N, N>, qm: &SMatrix<f64, N, N>, sigma: f64) -> Option<SMatrix<f64, N, N>> {
    // Doubling for X = F X F^T - F X H^T (H X H^T + r)^-1 H X F^T + Q (the filter's Riccati
    // equation): A_0 = F^T, G_0 = H^T H / r, H_0 = Q; W = I + G H;
    // A' = A W^-1 A, G' = G + A W^-1 G A^T, H' = H + A^T H W^-1 A; H_k -> X.
    let mut a = f.transpose();
    let mut g = SMatrix::<f64, N, N>::zeros();
    g[(0, 0)] = 1.0 / (sigma * sigma);
    let mut h = *qm;
    for _ in 0..MAX_DOUBLINGS {
        let w_inv = (SMatrix::<f64, N, N>::identity() + g * h).try_inverse()?;
        let a_w = a * w_inv;
        let h_next = h + a.transpose() * h * w_inv * a;
        let g_next = g + a_w * g * a.transpose();
        let a_next = a_w * a;
        if !(h_next.iter().all(|x| x.is_finite()) && g_next.iter().all(|x| x.is_finite())) {
            return None;
        }
        let change = (h_next - h).abs().max();
        h = h_next;
        g = g_next;
        a = a_next;
        if change <= 1e-15 * h.abs().max() {
            break;
        }
    }
    // Symmetric up to rounding; use the symmetric part so the gain does not depend on which
    // triangle rounding favoured.
    Some((h + h.transpose()) * 0.5)
}

/// The steady-state gains (L1, L2, L3) = K of the current-estimator correction at sample time T,
/// noise std sigma and disturbance rate q; None when the Riccati solution fails.
pub fn steady_state_gain(t: f64, sigma: f64, q: f64) -> Option<Vector3> {
    let p = steady_state_prior(t, sigma, q)?;
    let k = p.column(0) / (p[(0, 0)] + sigma * sigma);
    k.iter().all(|x| x.is_finite()).then_some(k)
}

/// The error system of the current estimator, e+ = (I - K H) A e+, for gains k over T.
pub fn error_transition(t: f64, k: &Vector3) -> Matrix3 {
    let (a, _) = model(t, 0.0);
    let mut ikh = Matrix3::identity();
    ikh.set_column(0, &(Vector3::new(1.0, 0.0, 0.0) - k));
    ikh * a
}

/// The ramp disturbance model over a sample T (docs/control.md, "Ramp disturbance model"):
/// state (x1, x2, D, D_dot), D_dot a Wiener process of intensity q_r^2, so
/// A = [[1, T, T^2/2, T^3/6], [0, 1, T, T^2/2], [0, 0, 1, T], [0, 0, 0, 1]] and
/// Q_ij = q_r^2 T^(a+b+1) / (a! b! (a+b+1)) with a = 3 - i, b = 3 - j (i, j from 0).
pub fn ramp_model(t: f64, q: f64) -> (Matrix4, Matrix4) {
    let p =
        [1.0, t, t * t, t * t * t, t * t * t * t, t * t * t * t * t, t * t * t * t * t * t, t * t * t * t * t * t * t];
    let fact = [1.0, 1.0, 2.0, 6.0];
    let a = Matrix4::from_fn(|i, j| if j >= i { p[j - i] / fact[j - i] } else { 0.0 });
    let qm = Matrix4::from_fn(|i, j| {
        let (a, b) = (3 - i, 3 - j);
        q * q * p[a + b + 1] / (fact[a] * fact[b] * (a + b + 1) as f64)
    });
    (a, qm)
}

/// The steady-state gains (L1, L2, L3, L4) of the ramp model at sample time T, noise std sigma
/// and disturbance rate change q_r; None when the Riccati solution fails.
pub fn ramp_steady_state_gain(t: f64, sigma: f64, q: f64) -> Option<Vector4> {
    let (f, qm) = ramp_model(t, q);
    let p = doubling(&f, &qm, sigma)?;
    let k = p.column(0) / (p[(0, 0)] + sigma * sigma);
    k.iter().all(|x| x.is_finite()).then_some(k)
}

/// The ramp model's error system e+ = (I - K H) A e+ for gains k over T.
pub fn ramp_error_transition(t: f64, k: &Vector4) -> Matrix4 {
    let (a, _) = ramp_model(t, 0.0);
    let mut ikh = Matrix4::identity();
    ikh.set_column(0, &(Vector4::new(1.0, 0.0, 0.0, 0.0) - k));
    ikh * a
}

/// The four eigenvalues of a 4x4 real matrix: its characteristic polynomial by the
/// Faddeev-LeVerrier recursion, its roots by Durand-Kerner iteration (complex +, -, *, / only,
/// a fixed number of sweeps: the same bits on every target), sorted by magnitude, largest first.
pub fn eigenvalues4(m: &Matrix4) -> [Pole; 4] {
    // z^4 + c[3] z^3 + c[2] z^2 + c[1] z + c[0].
    let mut c = [0.0; 4];
    let (mut mk, mut previous) = (Matrix4::zeros(), 1.0);
    for k in 1..=4 {
        mk = m * mk + Matrix4::identity() * previous;
        previous = -(m * mk).trace() / k as f64;
        c[4 - k] = previous;
    }
    let eval = |z: (f64, f64)| {
        let mut v = (1.0, 0.0);
        for &ck in c.iter().rev() {
            v = (v.0 * z.0 - v.1 * z.1 + ck, v.0 * z.1 + v.1 * z.0);
        }
        v
    };
    // Distinct complex starting points on a circle of radius above every root (|z| <= 1 +
    // max |c|, Cauchy's bound), not on the real axis.
    let r = 1.0 + c.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mut z = [(0.4 * r, 0.9 * r), (-0.9 * r, 0.4 * r), (-0.4 * r, -0.9 * r), (0.9 * r, -0.4 * r)];
    for _ in 0..500 {
        for i in 0..4 {
            let mut den = (1.0, 0.0);
            for j in (0..4).filter(|&j| j != i) {
                let d = (z[i].0 - z[j].0, z[i].1 - z[j].1);
                den = (den.0 * d.0 - den.1 * d.1, den.0 * d.1 + den.1 * d.0);
            }
            let num = eval(z[i]);
            let n2 = den.0 * den.0 + den.1 * den.1;
            if n2 > 0.0 {
                z[i].0 -= (num.0 * den.0 + num.1 * den.1) / n2;
                z[i].1 -= (num.1 * den.0 - num.0 * den.1) / n2;
            }
        }
    }
    let mut poles = z.map(|(re, im)| Pole { re, im });
    poles.sort_by(|a, b| b.magnitude().partial_cmp(&a.magnitude()).unwrap_or(core::cmp::Ordering::Equal));
    poles
}

/// A discrete pole z = re + i im of the observer's error system.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pole {
    /// Real part.
    pub re: f64,
    /// Imaginary part.
    pub im: f64,
}

impl Pole {
    /// |z|.
    pub fn magnitude(&self) -> f64 {
        libm::hypot(self.re, self.im)
    }
    /// The equivalent continuous-time rate -ln|z| / T [rad/s] (infinite for a deadbeat pole).
    pub fn rate(&self, t: f64) -> f64 {
        -libm::log(self.magnitude()) / t
    }
}

/// The three eigenvalues of a 3x3 real matrix, from its characteristic polynomial
/// z^3 + b z^2 + c z + d (trigonometric form for three real roots, Cardano otherwise).
pub fn eigenvalues(m: &Matrix3) -> [Pole; 3] {
    let b = -m.trace();
    let c = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)] + m[(0, 0)] * m[(2, 2)] - m[(0, 2)] * m[(2, 0)]
        + m[(1, 1)] * m[(2, 2)]
        - m[(1, 2)] * m[(2, 1)];
    let d = -m.determinant();
    // Depressed cubic z = w - b/3: w^3 + p w + q = 0.
    let p = c - b * b / 3.0;
    let q = 2.0 * b * b * b / 27.0 - b * c / 3.0 + d;
    let shift = -b / 3.0;
    let disc = q * q / 4.0 + p * p * p / 27.0;
    let real = |x: f64| Pole { re: x, im: 0.0 };
    if disc <= 0.0 && p < 0.0 {
        let r = 2.0 * libm::sqrt(-p / 3.0);
        let arg = (3.0 * q / (p * r)).clamp(-1.0, 1.0);
        let phi = libm::acos(arg) / 3.0;
        let two_pi_3 = 2.0 * core::f64::consts::PI / 3.0;
        let mut w = [r * libm::cos(phi), r * libm::cos(phi - two_pi_3), r * libm::cos(phi - 2.0 * two_pi_3)];
        w.sort_by(|x, y| y.partial_cmp(x).unwrap_or(core::cmp::Ordering::Equal));
        [real(w[0] + shift), real(w[1] + shift), real(w[2] + shift)]
    } else {
        let s = libm::sqrt(disc.max(0.0));
        let w1 = libm::cbrt(-q / 2.0 + s) + libm::cbrt(-q / 2.0 - s);
        // The other two roots of w^2 + w1 w + (p + w1^2) = 0.
        let re = -w1 / 2.0 + shift;
        let im = libm::sqrt((3.0 * w1 * w1 / 4.0 + p).max(0.0));
        [real(w1 + shift), Pole { re, im }, Pole { re, im: -im }]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The recursion of the module doc, iterated from P = 0 until it stops changing: the
    /// definition the doubling must reproduce.
    fn iterate(t: f64, sigma: f64, q: f64) -> Vector3 {
        let (a, qm) = model(t, q);
        let mut p = Matrix3::zeros();
        let mut k = Vector3::zeros();
        for _ in 0..2_000_000 {
            let prior = a * p * a.transpose() + qm;
            let k_next = prior.column(0) / (prior[(0, 0)] + sigma * sigma);
            let mut ikh = Matrix3::identity();
            ikh.set_column(0, &(Vector3::new(1.0, 0.0, 0.0) - k_next));
            p = ikh * prior;
            let done = (k_next - k).abs().max() <= 1e-14 * k_next.abs().max();
            k = k_next;
            if done {
                break;
            }
        }
        k
    }

    #[test]
    fn doubling_equals_the_iterated_recursion() {
        // The fixed point is unique (the model is observable from x1 and Q > 0), so the direct
        // iteration and the doubling must meet, across sensor classes and sample times.
        for (t, sigma, q) in [
            (0.01, 0.02, 0.04),
            (0.01, 0.4, 0.04),
            (0.01, 2.5, 0.04),
            (0.1, 0.4, 0.04),
            (0.01, 0.0035, 2e-3),
            (1e-3, 0.1, 0.04),
            (1.0, 1.0, 0.1),
        ] {
            let fast = steady_state_gain(t, sigma, q).unwrap();
            let slow = iterate(t, sigma, q);
            for i in 0..3 {
                assert!((fast[i] / slow[i] - 1.0).abs() < 1e-9, "T {t} sigma {sigma} q {q}: {fast} vs {slow}");
            }
        }
    }

    #[test]
    fn vanishing_noise_approaches_deadbeat() {
        // With a perfect sensor each sample is trusted fully: L1 -> 1 and one pole -> 0. The
        // other two go to the stable sampling zeros of the sampled noise model (white jerk of D
        // through three integrators): the roots inside the unit circle of z^4 + 26 z^3 + 66 z^2
        // + 26 z + 1, z = (w + sqrt(w^2 - 4)) / 2 with w = -13 +- sqrt(105). The minimum-variance
        // filter cannot be faster than the noise it must reject, whatever T.
        let zeros =
            [-13.0 + libm::sqrt(105.0), -13.0 - libm::sqrt(105.0)].map(|w: f64| (w + libm::sqrt(w * w - 4.0)) / 2.0);
        for t in [1e-3, 0.01, 0.1] {
            // "Vanishing": far below the position noise one sample of the model adds.
            let sigma = 1e-6 * 0.04 * libm::sqrt(t * t * t * t * t / 20.0);
            let k = steady_state_gain(t, sigma, 0.04).unwrap();
            assert!((k[0] - 1.0).abs() < 1e-6, "{k}");
            let p = eigenvalues(&error_transition(t, &k));
            assert!(p.iter().all(|p| p.im.abs() < 1e-9), "{p:?}");
            let mut re = p.map(|p| p.re);
            re.sort_by(|a, b| b.partial_cmp(a).unwrap());
            assert!(re[0].abs() < 1e-6, "T {t}: {re:?}");
            assert!((re[1] - zeros[1]).abs() < 1e-4 && (re[2] - zeros[0]).abs() < 1e-4, "T {t}: {re:?} vs {zeros:?}");
        }
    }

    #[test]
    fn large_noise_approaches_low_bandwidth() {
        // A noisy sensor is averaged over many samples: the poles move towards 1 and the
        // equivalent rate falls like (q^2 / (sigma^2 T))^(1/6) (the continuous limit).
        let t = 0.01;
        let mut last = f64::INFINITY;
        for sigma in [0.01, 0.1, 1.0, 10.0, 100.0] {
            let k = steady_state_gain(t, sigma, 0.04).unwrap();
            let rate = eigenvalues(&error_transition(t, &k)).iter().map(|p| p.rate(t)).fold(f64::INFINITY, f64::min);
            let rule = libm::pow(0.04 * 0.04 / (sigma * sigma * t), 1.0 / 6.0);
            assert!(rate < last, "the bandwidth falls with the noise");
            assert!(rate > 0.3 * rule && rate < 3.0 * rule, "sigma {sigma}: rate {rate} vs rule {rule}");
            last = rate;
        }
        assert!(last < 0.1, "100 m of noise leaves a bandwidth far below 1 rad/s: {last}");
    }

    #[test]
    fn fast_sampling_approaches_the_butterworth_pattern() {
        // For T -> 0 the steady-state filter of a triple integrator driven by white noise of
        // intensity q^2, observed with noise of density sigma^2 T, has its poles on the
        // third-order Butterworth pattern of radius w = (q^2 / (sigma^2 T))^(1/6): -w and
        // w (-1/2 +- i sqrt(3)/2). The discrete poles z map to s = ln(z) / T.
        let (t, sigma, q) = (1e-3, 0.4, 0.04);
        let w = libm::pow(q * q / (sigma * sigma * t), 1.0 / 6.0);
        let k = steady_state_gain(t, sigma, q).unwrap();
        let poles = eigenvalues(&error_transition(t, &k));
        let s: std::vec::Vec<(f64, f64)> =
            poles.iter().map(|p| (libm::log(p.magnitude()) / t, libm::atan2(p.im, p.re) / t)).collect();
        let want = [(-w, 0.0), (-w / 2.0, w * libm::sqrt(3.0) / 2.0), (-w / 2.0, -w * libm::sqrt(3.0) / 2.0)];
        for (want_re, want_im) in want {
            assert!(
                s.iter().any(|(re, im)| (re - want_re).abs() < 0.01 * w && (im - want_im).abs() < 0.01 * w),
                "{s:?} vs Butterworth radius {w}"
            );
        }
    }

    /// The ramp model's recursion iterated from P = 0 (its definition).
    fn iterate_ramp(t: f64, sigma: f64, q: f64) -> Vector4 {
        let (a, qm) = ramp_model(t, q);
        let mut p = Matrix4::zeros();
        let mut k = Vector4::zeros();
        for _ in 0..5_000_000 {
            let prior = a * p * a.transpose() + qm;
            let k_next = prior.column(0) / (prior[(0, 0)] + sigma * sigma);
            let mut ikh = Matrix4::identity();
            ikh.set_column(0, &(Vector4::new(1.0, 0.0, 0.0, 0.0) - k_next));
            p = ikh * prior;
            let done = (k_next - k).abs().max() <= 1e-14 * k_next.abs().max();
            k = k_next;
            if done {
                break;
            }
        }
        k
    }

    #[test]
    fn ramp_doubling_equals_the_iterated_recursion() {
        // The same uniqueness argument as for the constant model: (A, H) observable, Q > 0.
        for (t, sigma, q) in
            [(0.01, 0.02, 2e-3), (0.01, 0.4, 2e-3), (0.1, 2.5, 2e-3), (0.01, 0.0035, 4e-5), (1.0, 1.0, 0.1)]
        {
            let fast = ramp_steady_state_gain(t, sigma, q).unwrap();
            let slow = iterate_ramp(t, sigma, q);
            for i in 0..4 {
                assert!((fast[i] / slow[i] - 1.0).abs() < 1e-8, "T {t} sigma {sigma} q {q}: {fast} vs {slow}");
            }
        }
    }

    #[test]
    fn ramp_model_integrates_a_constant_rate_exactly() {
        // A's columns are the Taylor coefficients of a ramp in D: x1(T) = x1 + T x2 + T^2/2 D +
        // T^3/6 D_dot exactly, and Q is the covariance one sample of white D_ddot adds (its
        // (4, 4) entry q^2 T, its (1, 1) entry q^2 T^7 / 252).
        let (a, qm) = ramp_model(0.5, 2.0);
        let x = a * Vector4::new(1.0, 2.0, 3.0, 4.0);
        assert!((x[0] - (1.0 + 0.5 * 2.0 + 0.125 * 3.0 + 0.125 / 6.0 * 4.0)).abs() < 1e-15);
        assert!((x[3] - 4.0).abs() < 1e-15 && (x[2] - (3.0 + 0.5 * 4.0)).abs() < 1e-15);
        assert!((qm[(3, 3)] - 4.0 * 0.5).abs() < 1e-15);
        assert!((qm[(0, 0)] - 4.0 * libm::pow(0.5, 7.0) / 252.0).abs() < 1e-15);
    }

    #[test]
    fn eigenvalues4_finds_known_roots() {
        // A block-diagonal matrix with eigenvalues 0.9, 0.2 and 0.5 +- 0.5i; and the ramp
        // model's error system inside the unit circle (the steady-state filter is stable).
        let mut m = Matrix4::zeros();
        m[(0, 0)] = 0.9;
        m[(1, 1)] = 0.2;
        m[(2, 2)] = 0.5;
        m[(2, 3)] = -0.5;
        m[(3, 2)] = 0.5;
        m[(3, 3)] = 0.5;
        let e = eigenvalues4(&m);
        assert!((e[0].re - 0.9).abs() < 1e-12 && e[0].im.abs() < 1e-12, "{e:?}");
        assert!((e[1].re - 0.5).abs() < 1e-12 && (e[1].im.abs() - 0.5).abs() < 1e-12, "{e:?}");
        assert!((e[3].re - 0.2).abs() < 1e-12, "{e:?}");
        let k = ramp_steady_state_gain(0.01, 0.02, 2e-3).unwrap();
        assert!(eigenvalues4(&ramp_error_transition(0.01, &k)).iter().all(|p| p.magnitude() < 1.0));
    }

    #[test]
    fn eigenvalues_of_the_triple_pole_gains() {
        // The pole-placement gains of the discrete observer put a triple pole at beta: the
        // eigenvalue routine must find it (the check the docs use against the Kalman gains).
        let (w, t) = (20.0, 0.01);
        let beta = libm::exp(-w * t);
        let k = Vector3::new(
            1.0 - beta * beta * beta,
            3.0 * (1.0 - beta) * (1.0 - beta) * (1.0 + beta) / (2.0 * t),
            (1.0 - beta) * (1.0 - beta) * (1.0 - beta) / (t * t),
        );
        for p in eigenvalues(&error_transition(t, &k)) {
            // A triple root is ill-conditioned: rounding moves it by ~eps^(1/3).
            assert!((p.re - beta).abs() < 1e-4 && p.im.abs() < 1e-4, "{p:?} vs {beta}");
        }
        // A matrix with known complex eigenvalues 0.5 +- 0.5i and 0.2.
        let m = Matrix3::new(0.5, -0.5, 0.0, 0.5, 0.5, 0.0, 0.0, 0.0, 0.2);
        let e = eigenvalues(&m);
        assert!((e[0].re - 0.2).abs() < 1e-12);
        assert!((e[1].re - 0.5).abs() < 1e-12 && (e[1].im.abs() - 0.5).abs() < 1e-12);
    }
}
