//! A waypoint route (docs/scenario.md, "Reference: route"): straight legs between up to
//! [`MAX_WAYPOINTS`] points flown at a cruise speed V, joined by velocity blends.
//!
//! Leg i (from P_i to P_{i+1}, length L_i) has the velocity V_i = V (P_{i+1} - P_i) / L_i; before
//! the first leg and after the last the velocity is zero (V_{-1} = V_{n-1} = 0: the route starts
//! and ends at rest). Corner k is at the time c_0 = T/2, c_{k+1} = c_k + L_k / V, and its blend
//! takes the blend time T centred on it: with u = (t - c_k)/T + 1/2 in [0, 1],
//!
//!   v(t) = V_{k-1} + (V_k - V_{k-1}) S(u),    S(u) = 10u^3 - 15u^4 + 6u^5 (quintic smoothstep)
//!   p(t) = P_k + V_{k-1} (t - c_k) + (V_k - V_{k-1}) T I(u),   I(u) = u^4 (5/2 - 3u + u^2)
//!
//! (I is the integral of S). S(1 - u) = 1 - S(u) makes I(1) = 1/2, so after the blend
//! p = P_k + V_k (t - c_k): outside blends the reference is exactly on the straight legs, on a
//! schedule that starts at rest at P_0 at t = 0 and stops at rest at the last waypoint at
//! t_end = c_{n-1} + T/2, which it then holds. At the corner time the reference passes
//! (5/64) T |V_k - V_{k-1}| from P_k (I(1/2) = 5/64; at most (5/32) V T for any turn). S', S''
//! vanish at u = 0 and 1, so position, velocity, acceleration and jerk are continuous.
//!
//! Heading psi_d = atan2(v_east, v_north), unwrapped from leg to leg, with the analytic
//! derivatives psi' = (v_n a_e - v_e a_n) / h and psi'' = ((v_n j_e - v_e j_n) h - (v_n a_e -
//! v_e a_n) h') / h^2 (h = v_n^2 + v_e^2, h' = 2 (v_n a_n + v_e a_e), j the jerk); phi_d = theta_d
//! = 0. The first and last blends change speed only, so the heading there is the leg's.
use super::{Reference, ReferencePoint};
use crate::error::ConfigError;
use crate::Vector6;
use libm::{atan2, sqrt};

/// The most waypoints of a route (a fixed-size array: the route stays `Copy`, no_std and
/// allocation-free, and fits a fixed set of FMU parameters).
pub const MAX_WAYPOINTS: usize = 8;

/// The smallest horizontal speed during a corner's blend, as a fraction of the smaller of the
/// two legs' horizontal speeds (a turn of up to 151 deg between level legs): below it the
/// heading would swing too fast, and at zero it is undefined.
pub const MIN_BLEND_SPEED_FRACTION: f64 = 0.25;

/// A validated route with its schedule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Route {
    waypoints: [[f64; 3]; MAX_WAYPOINTS],
    count: usize,
    speed: f64,
    blend_time: f64,
    /// V_i per leg (zero from index count - 1 on).
    velocity: [[f64; 3]; MAX_WAYPOINTS],
    /// Corner times c_k.
    corner: [f64; MAX_WAYPOINTS],
    /// Unwrapped heading of leg i (the last entry repeats the last leg's).
    heading: [f64; MAX_WAYPOINTS],
}

impl Default for Route {
    /// Two waypoints 2 km apart at 20 km, north-bound at 5 m/s, 60 s blends.
    fn default() -> Self {
        Self::new(&[[0.0, 0.0, -20_000.0], [2_000.0, 0.0, -20_000.0]], 5.0, 60.0).unwrap_or_else(|_| Self::empty())
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn norm(a: [f64; 3]) -> f64 {
    sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
}

/// The quintic smoothstep S, its first two derivatives and its integral I at u in [0, 1].
fn smoothstep(u: f64) -> (f64, f64, f64, f64) {
    let w = 1.0 - u;
    let s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
    let s1 = 30.0 * u * u * w * w;
    let s2 = 60.0 * u * w * (1.0 - 2.0 * u);
    let i = u * u * u * u * (2.5 - 3.0 * u + u * u);
    (s, s1, s2, i)
}

impl Route {
    fn empty() -> Self {
        Self {
            waypoints: [[0.0; 3]; MAX_WAYPOINTS],
            count: 1,
            speed: 1.0,
            blend_time: 1.0,
            velocity: [[0.0; 3]; MAX_WAYPOINTS],
            corner: [0.0; MAX_WAYPOINTS],
            heading: [0.0; MAX_WAYPOINTS],
        }
    }

    /// A route through `waypoints` (NED \[m\], 2 to [`MAX_WAYPOINTS`]) at cruise `speed` [m/s]
    /// with corner blends of `blend_time` \[s\]. Refused, naming the key (`waypoints` with the
    /// waypoint's index, `speed`, `blend_time`): a non-finite value; a leg shorter than
    /// speed x blend_time (blends would overlap) or without horizontal extent (the heading
    /// follows the horizontal track); a corner whose blend slows the horizontal velocity below
    /// [`MIN_BLEND_SPEED_FRACTION`] of the legs' (a near reversal).
    pub fn new(waypoints: &[[f64; 3]], speed: f64, blend_time: f64) -> Result<Self, ConfigError> {
        let n = waypoints.len();
        if !(2..=MAX_WAYPOINTS).contains(&n) {
            return Err(ConfigError::new("waypoints", n as f64, "2 to 8 waypoints (MAX_WAYPOINTS)"));
        }
        for (i, p) in waypoints.iter().enumerate() {
            if let Some(v) = p.iter().find(|v| !v.is_finite()) {
                return Err(ConfigError::at("waypoints", i, *v, "finite (north, east, down) [m]"));
            }
        }
        if !(speed > 0.0 && speed.is_finite()) {
            return Err(ConfigError::new("speed", speed, "speed > 0 m/s (and finite)"));
        }
        if !(blend_time > 0.0 && blend_time.is_finite()) {
            return Err(ConfigError::new("blend_time", blend_time, "blend_time > 0 s (and finite)"));
        }
        let mut r = Self::empty();
        r.waypoints[..n].copy_from_slice(waypoints);
        r.count = n;
        r.speed = speed;
        r.blend_time = blend_time;
        r.corner[0] = 0.5 * blend_time;
        for i in 0..n - 1 {
            let d = sub(waypoints[i + 1], waypoints[i]);
            let len = norm(d);
            if !(len >= speed * blend_time) {
                return Err(ConfigError::at(
                    "waypoints",
                    i + 1,
                    len,
                    "a leg (its length [m] from the previous waypoint) at least speed x blend_time long",
                ));
            }
            if d[0] == 0.0 && d[1] == 0.0 {
                return Err(ConfigError::at(
                    "waypoints",
                    i + 1,
                    0.0,
                    "a leg with horizontal extent (not straight up or down)",
                ));
            }
            r.velocity[i] = [speed * d[0] / len, speed * d[1] / len, speed * d[2] / len];
            r.corner[i + 1] = r.corner[i] + len / speed;
            let psi = atan2(r.velocity[i][1], r.velocity[i][0]);
            r.heading[i] = if i == 0 { psi } else { r.heading[i - 1] + crate::wrap_angle(psi - r.heading[i - 1]) };
        }
        r.heading[n - 1] = r.heading[n - 2];
        for k in 1..n - 1 {
            let (a, b) = (r.velocity[k - 1], r.velocity[k]);
            // The closest approach of the segment a + (b - a) s, s in [0, 1], to the origin.
            let (d0, d1) = (b[0] - a[0], b[1] - a[1]);
            let dd = d0 * d0 + d1 * d1;
            let s = if dd > 0.0 { (-(a[0] * d0 + a[1] * d1) / dd).clamp(0.0, 1.0) } else { 0.0 };
            let closest = libm::hypot(a[0] + d0 * s, a[1] + d1 * s);
            let slower = libm::hypot(a[0], a[1]).min(libm::hypot(b[0], b[1]));
            if !(closest >= MIN_BLEND_SPEED_FRACTION * slower) {
                return Err(ConfigError::at(
                    "waypoints",
                    k,
                    closest,
                    "a corner of at most about 150 deg (the blend keeps a quarter of the legs' horizontal speed)",
                ));
            }
        }
        Ok(r)
    }

    /// The waypoints.
    pub fn waypoints(&self) -> &[[f64; 3]] {
        &self.waypoints[..self.count]
    }
    /// Cruise speed [m/s].
    pub fn speed(&self) -> f64 {
        self.speed
    }
    /// Blend time of each corner \[s\].
    pub fn blend_time(&self) -> f64 {
        self.blend_time
    }
    /// The time of corner k (k = 0: the start, k = count - 1: the stop at the last waypoint)
    /// \[s\].
    pub fn corner_time(&self, k: usize) -> f64 {
        self.corner[k.min(self.count - 1)]
    }
    /// When the route stops at the last waypoint (and holds it from then on) \[s\].
    pub fn end_time(&self) -> f64 {
        self.corner[self.count - 1] + 0.5 * self.blend_time
    }
    /// How close the reference passes to waypoint k \[m\]: (5/64) T |V_k - V_{k-1}| (0 at the
    /// first and the last).
    pub fn corner_offset(&self, k: usize) -> f64 {
        if k == 0 || k + 1 >= self.count {
            return 0.0;
        }
        5.0 / 64.0 * self.blend_time * norm(sub(self.velocity[k], self.velocity[k - 1]))
    }
}

impl Reference for Route {
    fn at(&self, t: f64) -> ReferencePoint {
        let n = self.count;
        let half = 0.5 * self.blend_time;
        // The last corner whose blend has begun (none before t = 0: at rest at P_0).
        let Some(k) = (0..n).rev().find(|&k| t >= self.corner[k] - half) else {
            let [x, y, z] = self.waypoints[0];
            return ReferencePoint {
                pos: Vector6::new(x, y, z, 0.0, 0.0, self.heading[0]),
                ..ReferencePoint::default()
            };
        };
        let p = self.waypoints[k];
        let prev = if k == 0 { [0.0; 3] } else { self.velocity[k - 1] };
        let next = self.velocity[k];
        let dt = t - self.corner[k];
        let u = dt / self.blend_time + 0.5;
        if u >= 1.0 {
            let pos = if k + 1 == n { p } else { [p[0] + next[0] * dt, p[1] + next[1] * dt, p[2] + next[2] * dt] };
            return ReferencePoint {
                pos: Vector6::new(pos[0], pos[1], pos[2], 0.0, 0.0, self.heading[k]),
                vel: Vector6::new(next[0], next[1], next[2], 0.0, 0.0, 0.0),
                acc: Vector6::zeros(),
            };
        }
        let (s, s1, s2, i) = smoothstep(u);
        let tb = self.blend_time;
        let mut out = ReferencePoint::default();
        let mut jerk = [0.0; 3];
        for c in 0..3 {
            let dv = next[c] - prev[c];
            out.pos[c] = p[c] + prev[c] * dt + dv * tb * i;
            out.vel[c] = prev[c] + dv * s;
            out.acc[c] = dv * s1 / tb;
            jerk[c] = dv * s2 / (tb * tb);
        }
        if k == 0 || k + 1 == n {
            // Speeding up or slowing down along one leg: the heading is the leg's.
            out.pos[5] = self.heading[if k == 0 { 0 } else { n - 2 }];
            return out;
        }
        let (vn, ve, an, ae) = (out.vel[0], out.vel[1], out.acc[0], out.acc[1]);
        let h = vn * vn + ve * ve;
        let cross = vn * ae - ve * an;
        let h1 = 2.0 * (vn * an + ve * ae);
        let base = self.heading[k - 1];
        out.pos[5] = base + crate::wrap_angle(atan2(ve, vn) - base);
        out.vel[5] = cross / h;
        out.acc[5] = ((vn * jerk[1] - ve * jerk[0]) * h - cross * h1) / (h * h);
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square() -> Route {
        // Four waypoints 2 km apart, a left and a right turn and a climb.
        Route::new(
            &[
                [0.0, 0.0, -20_000.0],
                [2_000.0, 0.0, -20_000.0],
                [2_000.0, 2_000.0, -20_100.0],
                [4_000.0, 2_000.0, -20_100.0],
            ],
            10.0,
            60.0,
        )
        .unwrap()
    }

    #[test]
    fn starts_and_ends_at_rest_on_the_waypoints() {
        // The route starts at rest at P_0 and holds the last waypoint after end_time.
        let r = square();
        for t in [-5.0, 0.0] {
            let p = r.at(t);
            assert_eq!(p.pos, Vector6::new(0.0, 0.0, -20_000.0, 0.0, 0.0, 0.0));
            assert_eq!(p.vel, Vector6::zeros());
        }
        let end = r.at(r.end_time() + 1.0);
        assert_eq!(end.pos, Vector6::new(4_000.0, 2_000.0, -20_100.0, 0.0, 0.0, 0.0));
        assert_eq!((end.vel, end.acc), (Vector6::zeros(), Vector6::zeros()));
        // Between blends: on the leg at cruise speed.
        let mid = r.at(0.5 * (r.corner_time(1) + r.corner_time(2)));
        assert!((mid.vel.fixed_rows::<3>(0).norm() - 10.0).abs() < 1e-12);
        assert!((mid.pos[0] - 2_000.0).abs() < 1e-9 && (mid.pos[5] - core::f64::consts::FRAC_PI_2).abs() < 1e-12);
    }

    #[test]
    fn refuses_what_it_cannot_fly() {
        let p = [[0.0, 0.0, 0.0], [1_000.0, 0.0, 0.0]];
        assert_eq!(Route::new(&p[..1], 5.0, 10.0).unwrap_err().field, "waypoints");
        assert_eq!(Route::new(&p, 0.0, 10.0).unwrap_err().field, "speed");
        assert_eq!(Route::new(&p, 5.0, f64::NAN).unwrap_err().field, "blend_time");
        // 1000 m at 5 m/s is 200 s: a 300 s blend does not fit.
        assert_eq!(Route::new(&p, 5.0, 300.0).unwrap_err().index, Some(1));
        let up = [[0.0, 0.0, 0.0], [0.0, 0.0, -1_000.0]];
        assert_eq!(Route::new(&up, 5.0, 10.0).unwrap_err().index, Some(1));
        let back = [[0.0, 0.0, 0.0], [1_000.0, 0.0, 0.0], [0.0, 10.0, 0.0]];
        assert_eq!(Route::new(&back, 5.0, 10.0).unwrap_err().index, Some(1));
        let nine = [[0.0; 3]; 9];
        assert_eq!(Route::new(&nine, 5.0, 10.0).unwrap_err().value, 9.0);
        assert!(Route::default().waypoints().len() == 2);
    }
}
