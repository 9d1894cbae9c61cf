//! Dryden turbulence (MIL-F-8785C / MIL-HDBK-1797; docs/model.md, "Turbulence"): the three
//! components of a frozen turbulence field crossed at the airspeed V, each the output of the
//! Dryden shaping filter driven by white noise, generated on a fixed time grid by the exact
//! discretization of the filter (the sampled process has exactly the continuous one's
//! statistics at the grid points), from a SplitMix64 seed through libm: the same seed gives the
//! same turbulence on every target. Between grid points the wind is linear in time.
use crate::sensing::noise::SplitMix64;
use crate::Vector3;
use libm::{exp, expm1, floor, sqrt};

/// MIL-F-8785C, Figure 7 (high-altitude intensity against altitude, by probability of
/// exceedance): the probabilities of the seven curves.
pub const EXCEEDANCE: [f64; 7] = [2e-1, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6];
/// The figure's altitudes \[ft\].
pub const EXCEEDANCE_ALTITUDE_FT: [f64; 12] =
    [500.0, 1750.0, 3750.0, 7500.0, 15000.0, 25000.0, 35000.0, 45000.0, 55000.0, 65000.0, 75000.0, 80000.0];
/// The figure's intensities sigma [ft/s], one row per probability of [`EXCEEDANCE`].
#[rustfmt::skip] // the figure's layout
pub const EXCEEDANCE_SIGMA_FT: [[f64; 12]; 7] = [
    [3.2, 2.2, 1.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [4.2, 3.6, 3.3, 1.6, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [6.6, 6.9, 7.4, 6.7, 4.6, 2.7, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0],
    [8.6, 9.6, 10.6, 10.1, 8.0, 6.6, 5.0, 4.2, 2.7, 0.0, 0.0, 0.0],
    [11.8, 13.0, 16.0, 15.1, 11.6, 9.7, 8.1, 8.2, 7.9, 4.9, 3.2, 2.1],
    [15.6, 17.6, 23.0, 23.6, 22.1, 20.0, 16.0, 15.1, 12.1, 7.9, 6.2, 5.1],
    [18.7, 21.5, 28.4, 30.2, 30.7, 31.0, 25.2, 23.1, 17.5, 10.7, 8.4, 7.2],
];
/// The high-altitude scale length of MIL-F-8785C, L_u = L_v = L_w = 1750 ft \[m\].
pub const HIGH_ALTITUDE_LENGTH: f64 = 1750.0 * FOOT;
const FOOT: f64 = 0.3048;

/// The index of probability `p` in [`EXCEEDANCE`], if it is one of the figure's curves.
pub fn exceedance_row(p: f64) -> Option<usize> {
    EXCEEDANCE.iter().position(|&q| q == p)
}

/// The figure's sigma [m/s] for curve `row` at altitude `z_up` \[m\], linear in altitude between
/// the figure's points and held beyond them.
pub fn exceedance_sigma(row: usize, z_up: f64) -> f64 {
    let h = z_up / FOOT;
    let (alt, sig) = (&EXCEEDANCE_ALTITUDE_FT, &EXCEEDANCE_SIGMA_FT[row.min(6)]);
    if !(h > alt[0]) {
        return sig[0] * FOOT;
    }
    for i in 1..alt.len() {
        if h <= alt[i] {
            let f = (h - alt[i - 1]) / (alt[i] - alt[i - 1]);
            return (sig[i - 1] + f * (sig[i] - sig[i - 1])) * FOOT;
        }
    }
    sig[11] * FOOT
}

/// The exact discretization over a grid step of the Dryden filters with time constant T = L / V:
/// u: x' = -x / T + sqrt(2 / T) sigma xi (output x); v, w: the second-order form with transfer
/// function sigma sqrt(T) (1 + sqrt(3) T s) / (1 + T s)^2, in the state x = (x1, x1'),
/// x'' = -x1 / T^2 - 2 x' / T + xi, output c0 x1 + c1 x1'.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DrydenFilter {
    /// Grid step \[s\].
    pub step: f64,
    /// Intensity sigma [m/s].
    pub sigma: f64,
    /// Time constant T = L / V \[s\].
    pub tau: f64,
    phi_u: f64,
    gain_u: f64,
    phi: [[f64; 2]; 2],
    chol: [f64; 3],
    c: [f64; 2],
    stationary: [f64; 2],
}

/// e^-y sum_{k >= n} y^(k-n) / k!: (1 - e^-y sum_{k < n} y^k / k!) / y^n without cancellation.
fn tail(y: f64, n: u32) -> f64 {
    // The series converges for every y >= 0 with positive terms; 60 terms cover y <= 8.
    let (mut term, mut k) = (1.0, n);
    for j in 1..=n {
        term /= j as f64;
    }
    let mut sum = 0.0;
    for _ in 0..60 {
        sum += term;
        k += 1;
        term *= y / k as f64;
    }
    exp(-y) * sum
}

impl DrydenFilter {
    /// The filter of intensity sigma [m/s], scale length \[m\], airspeed [m/s] on a grid of `step`
    /// \[s\] (all > 0 and finite; the wind table validates them).
    pub fn new(sigma: f64, length: f64, airspeed: f64, step: f64) -> Self {
        let tau = length / airspeed;
        let a = 1.0 / tau;
        let phi_u = exp(-step * a);
        let gain_u = sigma * sqrt(-expm1(-2.0 * step * a));
        // e^{A h} = e^{-a h} [[1 + a h, h], [-a^2 h, 1 - a h]] for the double pole at -a.
        let e = exp(-a * step);
        let phi = [[e * (1.0 + a * step), e * step], [-e * a * a * step, e * (1.0 - a * step)]];
        // Q = int_0^h e^{As} G G^T e^{A^T s} ds with e^{As} G = e^{-as} (s, 1 - a s): with
        // I_n = int_0^h s^n e^{-2as} ds, Q11 = I2, Q12 = I1 - a I2, Q22 = I0 - 2a I1 + a^2 I2.
        let y = 2.0 * a * step;
        let (i0, i1, i2) = if y <= 8.0 {
            (step * tail(y, 1), step * step * tail(y, 2), 2.0 * step * step * step * tail(y, 3))
        } else {
            let ey = exp(-y);
            (
                (1.0 - ey) / (2.0 * a),
                (1.0 - ey * (1.0 + y)) / (4.0 * a * a),
                (2.0 - ey * (2.0 + 2.0 * y + y * y)) / (8.0 * a * a * a),
            )
        };
        let (q11, q12, q22) = (i2, i1 - a * i2, i0 - 2.0 * a * i1 + a * a * i2);
        let l11 = sqrt(q11);
        let l21 = q12 / l11;
        let l22 = sqrt((q22 - l21 * l21).max(0.0));
        // Output y = c0 x1 + c1 x1' from sigma sqrt(T) (1 + sqrt(3) T s) / (T^2 (s + a)^2).
        let c = [sigma * sqrt(tau) / (tau * tau), sigma * sqrt(3.0 * tau) / tau];
        // Stationary covariance of x: diag(1 / (4 a^3), 1 / (4 a)); the output's variance is sigma^2.
        let stationary = [sqrt(1.0 / (4.0 * a * a * a)), sqrt(1.0 / (4.0 * a))];
        Self { step, sigma, tau, phi_u, gain_u, phi, chol: [l11, l21, l22], c, stationary }
    }

    /// One-sided power spectral density [m^2/s^2 per rad/s] of the u (`lateral` false) or v, w
    /// component at angular frequency omega: sigma^2 (2 T / pi) / (1 + (T omega)^2) and
    /// sigma^2 (T / pi) (1 + 3 (T omega)^2) / (1 + (T omega)^2)^2 (MIL-F-8785C's Dryden forms in time).
    pub fn psd(&self, omega: f64, lateral: bool) -> f64 {
        let x = self.tau * omega;
        let s2 = self.sigma * self.sigma;
        let pi = core::f64::consts::PI;
        if lateral {
            s2 * self.tau / pi * (1.0 + 3.0 * x * x) / ((1.0 + x * x) * (1.0 + x * x))
        } else {
            s2 * 2.0 * self.tau / pi / (1.0 + x * x)
        }
    }
}

/// The filter states and generator after one grid sample.
#[derive(Debug, Clone, Copy, PartialEq)]
struct FilterState {
    rng: SplitMix64,
    xu: f64,
    xv: [f64; 2],
    xw: [f64; 2],
}

/// How many grid samples a [`Turbulence`] keeps at once.
pub const WINDOW: usize = 16;

/// A Dryden turbulence generator with a window of grid samples. The wind it gives at a time is a
/// function of the seed and the time only: the window is a cache, and [`Turbulence::sync`] moves
/// it without changing any result.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Turbulence {
    filter: DrydenFilter,
    /// (cos, sin) of the heading of the turbulence frame's x axis (the mean wind's direction).
    frame: [f64; 2],
    initial: FilterState,
    /// The state after sample `next - 1`.
    state: FilterState,
    /// The index of the next sample to generate; the window holds [next - WINDOW, next).
    next: u64,
    samples: [Vector3; WINDOW],
}

impl Turbulence {
    /// A generator of `filter` in the frame whose x axis points to heading `heading` [rad, from
    /// north], from `seed`.
    pub fn new(filter: DrydenFilter, heading: f64, seed: u64) -> Self {
        let (s, c) = libm::sincos(heading);
        let mut rng = SplitMix64(seed);
        // Sample 0 from the stationary distribution, so the process is stationary from t = 0.
        let st = filter.stationary;
        let xu = filter.sigma * rng.next_normal();
        let xv = [st[0] * rng.next_normal(), st[1] * rng.next_normal()];
        let xw = [st[0] * rng.next_normal(), st[1] * rng.next_normal()];
        let initial = FilterState { rng, xu, xv, xw };
        let mut t =
            Self { filter, frame: [c, s], initial, state: initial, next: 1, samples: [Vector3::zeros(); WINDOW] };
        t.samples[0] = t.output(&initial);
        t.fill_from(0);
        t
    }

    /// The filter.
    pub fn filter(&self) -> &DrydenFilter {
        &self.filter
    }

    fn output(&self, s: &FilterState) -> Vector3 {
        let c = self.filter.c;
        let (u, v, w) = (s.xu, c[0] * s.xv[0] + c[1] * s.xv[1], c[0] * s.xw[0] + c[1] * s.xw[1]);
        let [ch, sh] = self.frame;
        Vector3::new(ch * u - sh * v, sh * u + ch * v, w)
    }

    fn advance_state(&self, s: &FilterState) -> FilterState {
        let f = &self.filter;
        let mut rng = s.rng;
        let xu = f.phi_u * s.xu + f.gain_u * rng.next_normal();
        let [l11, l21, l22] = f.chol;
        let second = |x: [f64; 2], rng: &mut SplitMix64| {
            let (n1, n2) = (rng.next_normal(), rng.next_normal());
            [
                f.phi[0][0] * x[0] + f.phi[0][1] * x[1] + l11 * n1,
                f.phi[1][0] * x[0] + f.phi[1][1] * x[1] + l21 * n1 + l22 * n2,
            ]
        };
        let xv = second(s.xv, &mut rng);
        let xw = second(s.xw, &mut rng);
        FilterState { rng, xu, xv, xw }
    }

    /// Generates samples until the window ends at `start + WINDOW`.
    fn fill_from(&mut self, start: u64) {
        while self.next < start + WINDOW as u64 {
            self.state = self.advance_state(&self.state);
            self.samples[(self.next % WINDOW as u64) as usize] = self.output(&self.state);
            self.next += 1;
        }
    }

    /// True when the window holds samples k - 1 (k for k = 0) to k + 2.
    fn covers(&self, k: u64) -> bool {
        k + 3 <= self.next && k.saturating_sub(1) + WINDOW as u64 >= self.next
    }

    /// Moves the window to start at the grid sample at or before t (a cache move: no result
    /// changes). Going back in time regenerates from the start.
    pub fn sync(&mut self, t: f64) {
        let k = self.index(t);
        // Keep the window while it still holds half its length ahead of t.
        if self.covers(k) && self.next - k >= WINDOW as u64 / 2 {
            return;
        }
        let start = k.saturating_sub(1);
        if start + (WINDOW as u64) < self.next {
            self.state = self.initial;
            self.next = 1;
            self.samples[0] = self.output(&self.initial);
        }
        self.fill_from(start);
    }

    fn index(&self, t: f64) -> u64 {
        let s = t / self.filter.step;
        if s > 0.0 {
            // 2^62 grid steps are beyond any run; the cap keeps the cast defined.
            floor(s).min(4.0e18) as u64
        } else {
            0
        }
    }

    fn sample(&self, k: u64) -> Vector3 {
        self.samples[(k % WINDOW as u64) as usize]
    }

    /// The turbulent wind (NED) [m/s] and its time derivative [m/s^2] at t: the cubic Hermite
    /// (Catmull-Rom) interpolant of the grid samples, which passes through them with a continuous
    /// derivative, so a step's result does not hinge on which side of a grid point rounding puts
    /// a stage time (constant before t = 0). Uses a synced copy when t lies outside the window.
    pub fn at(&self, t: f64) -> (Vector3, Vector3) {
        let k = self.index(t);
        if !self.covers(k) {
            let mut local = *self;
            local.sync(t);
            return local.at(t);
        }
        let (p0, p1, p2, p3) =
            (self.sample(k.saturating_sub(1)), self.sample(k), self.sample(k + 1), self.sample(k + 2));
        if !(t > 0.0) {
            return (p1, Vector3::zeros());
        }
        let h = self.filter.step;
        let s = (t / h - k as f64).clamp(0.0, 1.0);
        let (m1, m2) = ((p2 - p0) * 0.5, (p3 - p1) * 0.5);
        let (s2, s3) = (s * s, s * s * s);
        let w =
            p1 * (2.0 * s3 - 3.0 * s2 + 1.0) + m1 * (s3 - 2.0 * s2 + s) + p2 * (3.0 * s2 - 2.0 * s3) + m2 * (s3 - s2);
        let dw = p1 * (6.0 * s2 - 6.0 * s)
            + m1 * (3.0 * s2 - 4.0 * s + 1.0)
            + p2 * (6.0 * s - 6.0 * s2)
            + m2 * (3.0 * s2 - 2.0 * s);
        (w, dw / h)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::vec::Vec;

    /// Grid samples 0..n of the u, v, w components in the turbulence frame (heading 0: north,
    /// east, down).
    fn series(filter: DrydenFilter, seed: u64, n: usize) -> [Vec<f64>; 3] {
        let mut t = Turbulence::new(filter, 0.0, seed);
        let mut out = [Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n)];
        for k in 0..n {
            let time = k as f64 * filter.step;
            t.sync(time);
            let (w, _) = t.at(time);
            for c in 0..3 {
                out[c].push(w[c]);
            }
        }
        out
    }

    /// One-sided PSD estimate by Welch's method (Hann window, half overlap), at bin j of a
    /// segment of m samples: omega_j = 2 pi j / (m h), in m^2/s^2 per rad/s.
    fn welch(x: &[f64], h: f64, m: usize, bins: &[usize]) -> Vec<f64> {
        let pi = core::f64::consts::PI;
        let w: Vec<f64> = (0..m).map(|i| 0.5 - 0.5 * libm::cos(2.0 * pi * i as f64 / m as f64)).collect();
        let u: f64 = w.iter().map(|v| v * v).sum();
        // The windowed Fourier kernels of each bin, computed once.
        let kernels: Vec<Vec<(f64, f64)>> = bins
            .iter()
            .map(|&j| {
                (0..m)
                    .map(|i| {
                        let (s, c) = libm::sincos(2.0 * pi * ((j * i) % m) as f64 / m as f64);
                        (w[i] * c, w[i] * s)
                    })
                    .collect()
            })
            .collect();
        let mut acc = vec![0.0; bins.len()];
        let mut segs = 0;
        let mut start = 0;
        while start + m <= x.len() {
            let seg = &x[start..start + m];
            let mean = seg.iter().sum::<f64>() / m as f64;
            for (bi, k) in kernels.iter().enumerate() {
                let (mut re, mut im) = (0.0, 0.0);
                for (v, (c, s)) in seg.iter().zip(k) {
                    re += (v - mean) * c;
                    im -= (v - mean) * s;
                }
                acc[bi] += re * re + im * im;
            }
            segs += 1;
            start += m / 2;
        }
        // Two-sided density per Hz is h |X|^2 / U; one-sided per rad/s is 2 h |X|^2 / (U 2 pi).
        acc.iter().map(|a| a / segs as f64 * 2.0 * h / u / (2.0 * pi)).collect()
    }

    #[test]
    fn declared_std_within_ten_percent() {
        // sigma 1.5 m/s, L 533 m, V 10 m/s: T = 53 s; 1e6 samples of 0.1 s are 1900 correlation
        // times, so the sample std is within a few percent of sigma.
        let f = DrydenFilter::new(1.5, HIGH_ALTITUDE_LENGTH, 10.0, 0.1);
        let s = series(f, 11, 1_000_000);
        for (c, x) in s.iter().enumerate() {
            let n = x.len() as f64;
            let mean = x.iter().sum::<f64>() / n;
            let var = x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / n;
            let err = sqrt(var) / 1.5 - 1.0;
            assert!(err.abs() < 0.1, "component {c}: std off by {err}");
            std::println!("component {c}: std relative error {err:+.4}");
        }
    }

    #[test]
    fn spectrum_within_ten_percent_over_a_decade_around_the_corner() {
        // T = 5 s (corner 0.2 rad/s): a decade around it is 0.063..0.63 rad/s. Segments of 4096
        // samples of 0.05 s (resolution 0.031 rad/s), 2000 segments averaged: the estimate's
        // scatter is about 1/sqrt(2000 * 1.9) = 1.6 %, and several bins averaged per point.
        let f = DrydenFilter::new(2.0, 50.0, 10.0, 0.05);
        let h = f.step;
        let m = 4096;
        let s = series(f, 5, m / 2 * 2001);
        let omega = |j: usize| 2.0 * core::f64::consts::PI * j as f64 / (m as f64 * h);
        let bins: Vec<usize> = (2..=21).collect();
        let mut worst: f64 = 0.0;
        for (c, lateral) in [(0, false), (1, true), (2, true)] {
            let est = welch(&s[c], h, m, &bins);
            for (i, &j) in bins.iter().enumerate() {
                // The grid's linear interpolation does not enter: these are the grid samples.
                let err = est[i] / f.psd(omega(j), lateral) - 1.0;
                worst = worst.max(err.abs());
                assert!(err.abs() < 0.1, "component {c}, omega {:.3}: {err:+.3}", omega(j));
            }
        }
        std::println!("worst PSD relative error over {:.3}..{:.3} rad/s: {worst:.4}", omega(2), omega(21));
    }

    #[test]
    fn the_wind_is_a_function_of_time_alone() {
        // The window is a cache: reading far ahead, back, or after a sync gives the same numbers.
        let f = DrydenFilter::new(1.0, 100.0, 5.0, 0.1);
        let mut a = Turbulence::new(f, 0.4, 3);
        let b = a;
        let far = a.at(123.456);
        a.sync(200.0);
        assert_eq!(a.at(123.456), far);
        a.sync(123.4);
        assert_eq!(a.at(123.456), far);
        assert_eq!(b.at(0.05), a.at(0.05));
        // Through the grid samples, continuous with a continuous derivative across a grid point
        // (central difference of the interpolant).
        let g = Turbulence::new(DrydenFilter::new(1.0, 100.0, 5.0, 0.125), 0.4, 3);
        assert_eq!(g.at(0.375).0, g.sample(3));
        let (w0, d0) = g.at(0.375 - 1e-9);
        let (w1, d1) = g.at(0.375 + 1e-9);
        assert!((w0 - w1).norm() < 1e-8 && (d0 - d1).norm() < 1e-6 && d1.norm() > 0.0);
        let e = 1e-6;
        let fd = (b.at(0.37 + e).0 - b.at(0.37 - e).0) / (2.0 * e);
        assert!((fd - b.at(0.37).1).norm() < 1e-6);
    }

    #[test]
    fn the_figure_gives_the_issue_s_stratospheric_intensities() {
        // 65 kft: 4.9 ft/s at 1e-4 and 7.9 ft/s at 1e-5 (1.49 and 2.41 m/s); none at 1e-3.
        let z = 65_000.0 * FOOT;
        assert!((exceedance_sigma(exceedance_row(1e-4).unwrap(), z) - 1.49352).abs() < 1e-5);
        assert!((exceedance_sigma(exceedance_row(1e-5).unwrap(), z) - 2.40792).abs() < 1e-5);
        assert_eq!(exceedance_sigma(exceedance_row(1e-3).unwrap(), z), 0.0);
        assert_eq!(exceedance_row(3e-3), None);
    }
}
