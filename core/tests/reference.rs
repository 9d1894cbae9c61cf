//! The reference kinds of docs/scenario.md ("Reference"): the route's blends are C2 (the
//! controller's feed-forward uses x1_d_ddot, so a jump there is a jump in u), its analytic
//! derivatives are the derivatives of its positions, and it passes each waypoint within the
//! distance the document states.
use strato_core::reference::{Reference, ReferencePoint, Route};
use strato_core::Vector6;

fn transit() -> Route {
    // Four waypoints 2 km apart with a right turn, a left turn and a 100 m climb on the middle
    // leg; 10 m/s cruise, 60 s blends.
    Route::new(
        &[
            [0.0, 0.0, -20_000.0],
            [2_000.0, 0.0, -20_000.0],
            [2_000.0, 2_000.0, -20_100.0],
            [3_500.0, 3_300.0, -20_100.0],
        ],
        10.0,
        60.0,
    )
    .unwrap()
}

fn blend_boundaries(r: &Route) -> Vec<f64> {
    let half = 0.5 * r.blend_time();
    (0..r.waypoints().len()).flat_map(|k| [r.corner_time(k) - half, r.corner_time(k) + half]).collect()
}

fn gap(a: &ReferencePoint, b: &ReferencePoint) -> [f64; 3] {
    [(a.pos - b.pos).abs().max(), (a.vel - b.vel).abs().max(), (a.acc - b.acc).abs().max()]
}

#[test]
fn route_is_c2_at_every_blend_boundary() {
    // Evaluate just before and just after each boundary: with eps = 1e-7 s a jump in position,
    // velocity or acceleration would show as itself, a continuous function moves by
    // at most (its derivative) x 2 eps.
    let r = transit();
    let eps = 1e-7;
    for t in blend_boundaries(&r) {
        let [dp, dv, da] = gap(&r.at(t - eps), &r.at(t + eps));
        assert!(dp < 1e-5, "position jumps by {dp} at t = {t}");
        assert!(dv < 1e-6, "velocity jumps by {dv} at t = {t}");
        assert!(da < 1e-6, "acceleration jumps by {da} at t = {t}");
    }
}

#[test]
fn route_derivatives_are_those_of_its_positions() {
    // Central differences of pos (and of vel) equal vel (and acc) inside blends, on legs and
    // across boundaries: the analytic forms are the derivatives, heading included.
    let r = transit();
    let h = 1e-3;
    let mut t = 0.0;
    let mut worst = [0.0f64; 2];
    while t < r.end_time() + 20.0 {
        let (a, b, c) = (r.at(t - h), r.at(t), r.at(t + h));
        let fd_v: Vector6 = (c.pos - a.pos) / (2.0 * h);
        let fd_a: Vector6 = (c.vel - a.vel) / (2.0 * h);
        worst[0] = worst[0].max((fd_v - b.vel).abs().max());
        worst[1] = worst[1].max((fd_a - b.acc).abs().max());
        t += 0.37;
    }
    assert!(worst[0] < 1e-5 && worst[1] < 1e-5, "worst derivative mismatch {worst:?}");
}

#[test]
fn route_heading_follows_the_track_continuously() {
    // psi_d is the direction of the horizontal velocity (mod 2 pi) wherever the reference
    // moves, and never jumps.
    let r = transit();
    let mut prev: Option<f64> = None;
    let mut t = 0.05;
    while t < r.end_time() {
        let p = r.at(t);
        let track = p.vel[1].atan2(p.vel[0]);
        // (Its direction is only defined while it moves: at the very ends the velocity is
        // rounding noise.)
        if p.vel[0].hypot(p.vel[1]) > 1e-3 {
            assert!(strato_core::wrap_angle(track - p.pos[5]).abs() < 1e-9, "t = {t}");
        }
        if let Some(q) = prev {
            assert!((p.pos[5] - q).abs() < 0.01, "heading jumps at t = {t}");
        }
        prev = Some(p.pos[5]);
        t += 0.1;
    }
}

#[test]
fn route_passes_each_waypoint_within_the_stated_distance() {
    // docs/scenario.md: at most (5/64) T |V_k - V_{k-1}| from an inner waypoint, exactly
    // through the first and the last. The closest approach is found by sampling every 10 ms.
    let r = transit();
    for (k, w) in r.waypoints().iter().enumerate() {
        let mut closest = f64::INFINITY;
        let mut t = 0.0;
        while t <= r.end_time() + 1.0 {
            let p = r.at(t).pos;
            closest = closest.min(((p[0] - w[0]).powi(2) + (p[1] - w[1]).powi(2) + (p[2] - w[2]).powi(2)).sqrt());
            t += 0.01;
        }
        let stated = r.corner_offset(k);
        println!("waypoint {k}: closest {closest:.3} m, stated bound {stated:.3} m");
        assert!(closest <= stated + 1e-6, "waypoint {k}: {closest} > {stated}");
        if k > 0 && k + 1 < r.waypoints().len() {
            // A 90 deg turn at 10 m/s with T = 60 s: (5/64) 60 sqrt(2) 10 = 66.3 m.
            assert!(stated > 10.0 && stated < 70.0);
        }
    }
}
