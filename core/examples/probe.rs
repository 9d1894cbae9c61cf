use strato_core::*;
fn main() {
    let args: Vec<String> = std::env::args().collect();
    let mut sc = Scenario::default();
    sc.measurement = if args.get(1).map(|s| s.as_str()) == Some("sampled") { Measurement::Sampled } else { Measurement::Continuous };
    if args.get(2).map(|s| s.as_str()) == Some("bsmc") { sc.controller.law = Law::Bsmc; }
    if let Some(dt) = args.get(3) { sc.dt = dt.parse().unwrap(); }
    sc.duration = 200.0;
    let mut sim = Simulation::new(&sc).unwrap();
    let t0 = std::time::Instant::now();
    let m = sim.run(|s| {
        let k = (s.t / sc.dt).round() as u64;
        if k % ((10.0 / sc.dt) as u64) == 0 {
            let ez = (s.e1[0].powi(2) + s.e1[1].powi(2) + s.e1[2].powi(2)).sqrt();
            println!("t={:6.1} |ze|={:.4e} att={:.3e} {:.3e} {:.3e} x2err={:.3e} u={:?}", s.t, ez, s.e1[3], s.e1[4], s.e1[5], s.x2_err.amax(), s.u.as_slice().iter().map(|x| format!("{x:.0}")).collect::<Vec<_>>());
        }
    });
    println!("{:?}\n{:?}", m, t0.elapsed());
}
