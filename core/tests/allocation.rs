//! The control step allocates nothing: a counting global allocator sees zero heap allocations
//! over 10 000 controller steps (and over plant steps and simulation steps, with every kind of
//! reference).
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicUsize, Ordering};
use strato_core::*;

struct Counting;
static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

thread_local! {
    // Only the measuring thread counts: the test harness allocates on its own threads.
    static COUNTING: Cell<bool> = const { Cell::new(false) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if COUNTING.with(|c| c.get()) {
            ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        }
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn ten_thousand_steps_allocate_nothing() {
    let mut ctrl = TrackingController::new(&ControllerConfig::default()).unwrap();
    let mut eso =
        TrackingController::new(&ControllerConfig { observer: ObserverKind::Eso, ..ControllerConfig::default() })
            .unwrap();
    let plant = Plant::new(ModelParams::strato80(), Disturbance::default()).unwrap();
    let mut sim = Simulation::new(&Scenario { measurement: Measurement::Continuous, ..Scenario::default() }).unwrap();
    let mut sampled = Simulation::new(&Scenario { measurement: Measurement::Sampled, ..Scenario::default() }).unwrap();
    // In wind, turbulence, a gust, the qzw profile and the ISA, in both measurement modes.
    let wind = wind::WindConfig {
        mean: [3.0, 4.0, 0.0],
        profile: wind::Profile::qzw(),
        turbulence_probability: 1e-5,
        gust_start: 2.0,
        gust_duration: 5.0,
        gust_amplitude: [1.0, 0.0, 0.2],
        ..wind::WindConfig::default()
    };
    let mut windy = [Measurement::Continuous, Measurement::Sampled].map(|measurement| {
        Simulation::new(&Scenario { measurement, wind, atmosphere: Atmosphere::Isa, ..Scenario::default() }).unwrap()
    });
    // Station keeping, a route and a table reference (the table's pp form is borrowed).
    static BREAKS: [f64; 2] = [0.0, 1_000.0];
    static COEFFS: [[[f64; 4]; 6]; 1] =
        [[[0.0, 0.0, 0.5, 0.0], [0.0, 0.0, 0.0, 460.0], [0.0; 4], [0.0; 4], [0.0; 4], [0.0; 4]]];
    let table_ref = reference::ReferenceConfig {
        kind: ReferenceKind::Table,
        table: Some(reference::TableReference::new(&BREAKS, &COEFFS).unwrap()),
        ..reference::ReferenceConfig::default()
    };
    let hold = reference::ReferenceConfig {
        kind: ReferenceKind::Hold,
        point: [-40.0, 460.0, -19_960.0],
        heading: reference::HeadingSetting::IntoWind,
        ..reference::ReferenceConfig::default()
    };
    let route = reference::ReferenceConfig {
        kind: ReferenceKind::Route,
        waypoints: reference::config::Waypoints::from_slice(&[[-40.0, 460.0, -19_960.0], [400.0, 460.0, -19_960.0]])
            .unwrap(),
        blend_time: 5.0,
        ..reference::ReferenceConfig::default()
    };
    let mut missions = [(hold, wind), (route, wind::WindConfig::default()), (table_ref, wind::WindConfig::default())]
        .map(|(reference, wind)| {
            Simulation::new(&Scenario { measurement: Measurement::Sampled, reference, wind, ..Scenario::default() })
                .unwrap()
        });
    let mut x = InitialState::default().state();
    let mut t = 0.0;
    COUNTING.with(|c| c.set(true));
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    for _ in 0..10_000 {
        let out = ctrl.step(t, &x.x1, 1e-3).unwrap();
        eso.step(t, &x.x1, 1e-3).unwrap();
        x = plant.step(t, &x, &out.u, 1e-3).unwrap();
        sim.step().unwrap();
        sampled.step().unwrap();
        for w in windy.iter_mut().chain(missions.iter_mut()) {
            w.step().unwrap();
        }
        t += 1e-3;
    }
    let after = ALLOCATIONS.load(Ordering::SeqCst);
    COUNTING.with(|c| c.set(false));
    assert_eq!(after - before, 0, "heap allocations in the step path");
}
