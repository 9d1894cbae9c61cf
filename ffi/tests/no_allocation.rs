//! `strato_controller_step`, `strato_controller_step_at`, the accessors and the airship and
//! metrics steps, refusals and their messages included, must not touch the heap: flight software
//! calls them at a fixed rate, often where allocation is forbidden. Handles made in caller
//! storage must not touch it at all. A counting global allocator sees every allocation this
//! thread makes.
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::mem::size_of_val;
use std::ptr::null_mut;
use strato::*;

struct Counting;

thread_local! {
    static ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations() -> u64 {
    ALLOCATIONS.with(|n| n.get())
}

#[test]
fn the_loop_never_allocates() {
    unsafe {
        let mut cfg = std::mem::zeroed::<strato_controller_config>();
        strato_controller_config_default(&mut cfg, std::mem::size_of_val(&cfg));
        let mut c = null_mut();
        assert_eq!(strato_controller_new(&cfg, &mut c, null_mut()), strato_status::Ok);
        let mut acfg = std::mem::zeroed::<strato_airship_config>();
        strato_airship_config_default(&mut acfg, std::mem::size_of_val(&acfg));
        let mut a = null_mut();
        assert_eq!(strato_airship_new(&acfg, &mut a, null_mut()), strato_status::Ok);
        let mut m = null_mut();
        assert_eq!(strato_metrics_new(1e-3, &mut m), strato_status::Ok);
        let (mut y, mut u, mut e) = ([0.0; 6], [0.0; 6], [0.0; 6]);
        let mut buf = [0 as core::ffi::c_char; 512];
        let mut t = 0.0;

        let before = allocations();
        for k in 0..2000 {
            strato_airship_x1(a, y.as_mut_ptr());
            // Odd samples through the variable-interval step (the same 1 ms here).
            if k % 2 == 0 {
                assert_eq!(strato_controller_step(c, t, y.as_ptr(), u.as_mut_ptr()), strato_status::Ok);
            } else {
                assert_eq!(strato_controller_step_at(c, t, 1e-3, y.as_ptr(), u.as_mut_ptr()), strato_status::Ok);
            }
            strato_controller_e1(c, e.as_mut_ptr());
            strato_controller_x2_hat(c, e.as_mut_ptr());
            strato_controller_d_hat(c, e.as_mut_ptr());
            strato_controller_s(c, e.as_mut_ptr());
            strato_controller_u_raw(c, e.as_mut_ptr());
            strato_controller_e1(c, e.as_mut_ptr());
            strato_metrics_record(m, t, e.as_ptr(), u.as_ptr());
            strato_metrics_record_over(m, t, 1e-3, e.as_ptr(), u.as_ptr());
            strato_airship_step(a, t, u.as_ptr(), 1e-3);
            if k % 500 == 0 {
                // Refused steps and their messages are on the fixed-rate path too.
                let mut bad = y;
                bad[4] = std::f64::consts::FRAC_PI_2;
                assert_eq!(strato_controller_step(c, t, bad.as_ptr(), u.as_mut_ptr()), strato_status::SingularAttitude);
                strato_controller_last_error(c, buf.as_mut_ptr(), buf.len());
                // A diverged step and its message (a measurement 999 m off: L2 e > 1e3 m/s).
                let mut far = y;
                far[2] += 999.0;
                assert_eq!(strato_controller_step(c, t, far.as_ptr(), u.as_mut_ptr()), strato_status::Diverged);
                strato_controller_last_error(c, buf.as_mut_ptr(), buf.len());
                strato_controller_sampling_advice(c, 1e-2, buf.as_mut_ptr(), buf.len());
            }
            t += 1e-3;
        }
        let during = allocations() - before;
        strato_metrics_free(m);
        strato_airship_free(a);
        strato_controller_free(c);
        assert_eq!(during, 0, "the step path allocated {during} times");
        // Handles in caller storage (the bare-metal build's only kind) cost no allocation from
        // construction to release either.
        let before = allocations();
        let mut storage = strato_controller_storage { words: [0; STRATO_CONTROLLER_STORAGE_SIZE / 8] };
        let mut astorage = strato_airship_storage { words: [0; STRATO_AIRSHIP_STORAGE_SIZE / 8] };
        let mut mstorage = strato_metrics_storage { words: [0; STRATO_METRICS_STORAGE_SIZE / 8] };
        let (mut c, mut a, mut m) = (null_mut(), null_mut(), null_mut());
        assert_eq!(
            strato_controller_init(
                (&mut storage as *mut strato_controller_storage).cast(),
                size_of_val(&storage),
                &cfg,
                &mut c,
                null_mut()
            ),
            strato_status::Ok
        );
        assert_eq!(
            strato_airship_init(
                (&mut astorage as *mut strato_airship_storage).cast(),
                size_of_val(&astorage),
                &acfg,
                &mut a,
                null_mut()
            ),
            strato_status::Ok
        );
        assert_eq!(
            strato_metrics_init(
                (&mut mstorage as *mut strato_metrics_storage).cast(),
                size_of_val(&mstorage),
                1e-3,
                &mut m
            ),
            strato_status::Ok
        );
        t = 0.0;
        for _ in 0..200 {
            strato_airship_x1(a, y.as_mut_ptr());
            assert_eq!(strato_controller_step(c, t, y.as_ptr(), u.as_mut_ptr()), strato_status::Ok);
            strato_controller_e1(c, e.as_mut_ptr());
            strato_metrics_record(m, t, e.as_ptr(), u.as_ptr());
            assert_eq!(strato_airship_step(a, t, u.as_ptr(), 1e-3), strato_status::Ok);
            t += 1e-3;
        }
        strato_metrics_free(m);
        strato_airship_free(a);
        strato_controller_free(c);
        let in_storage = allocations() - before;
        assert_eq!(in_storage, 0, "handles in caller storage allocated {in_storage} times");
        // The counter itself works: creating a handle does allocate.
        let before = allocations();
        let mut c2 = null_mut();
        strato_controller_new(&cfg, &mut c2, null_mut());
        assert!(allocations() > before);
        strato_controller_free(c2);
    }
}

#[test]
fn fresh_steps_with_declared_noise_never_allocate() {
    // A 10 Hz GNSS under a 100 Hz loop with declared noise: each position correction after a
    // new interval length solves a Riccati equation, in fixed-size matrices; the refused mask,
    // its message and the gains report must not allocate either.
    unsafe {
        let mut cfg = std::mem::zeroed::<strato_controller_config>();
        strato_controller_config_default(&mut cfg, size_of_val(&cfg));
        cfg.sample_time = 0.01;
        cfg.measurement_noise = [0.4, 0.4, 0.4, 0.0035, 0.0035, 0.017];
        let mut c = null_mut();
        assert_eq!(strato_controller_new(&cfg, &mut c, null_mut()), strato_status::Ok);
        let mut acfg = std::mem::zeroed::<strato_airship_config>();
        strato_airship_config_default(&mut acfg, size_of_val(&acfg));
        let mut a = null_mut();
        assert_eq!(strato_airship_new(&acfg, &mut a, null_mut()), strato_status::Ok);
        let (mut y, mut u) = ([0.0; 6], [0.0; 6]);
        let mut buf = [0 as core::ffi::c_char; 256];
        let mut gains = std::mem::zeroed::<strato_observer_gains>();
        let mut t = 0.0;
        let before = allocations();
        for k in 0..500 {
            strato_airship_x1(a, y.as_mut_ptr());
            let mask = if k % 10 == 0 { STRATO_FRESH_ALL } else { STRATO_FRESH_ATTITUDE };
            let s = if k % 2 == 0 {
                strato_controller_step_fresh(c, t, y.as_ptr(), mask, u.as_mut_ptr())
            } else {
                strato_controller_step_fresh_at(c, t, 0.01, y.as_ptr(), mask, u.as_mut_ptr())
            };
            assert_eq!(s, strato_status::Ok);
            if k % 100 == 0 {
                assert_eq!(
                    strato_controller_step_fresh(c, t, y.as_ptr(), 4, u.as_mut_ptr()),
                    strato_status::InvalidArgument
                );
                strato_controller_last_error(c, buf.as_mut_ptr(), buf.len());
                let size = size_of_val(&gains);
                assert_eq!(strato_controller_observer_gains(c, 0.1, &mut gains, size), strato_status::Ok);
            }
            strato_airship_step(a, t, u.as_ptr(), 0.01);
            t += 0.01;
        }
        let during = allocations() - before;
        strato_airship_free(a);
        strato_controller_free(c);
        assert_eq!(during, 0, "the fresh-step path allocated {during} times");
    }
}

#[test]
fn the_airship_in_wind_never_allocates() {
    // The whole wind field (mean, profile, moderate turbulence, gust), the held wind, the air
    // data and the wind at the airship, and their refusals, from construction in caller storage
    // to release: a flight computer's plant model in the loop must not touch the heap.
    unsafe {
        let mut acfg = std::mem::zeroed::<strato_airship_config>();
        strato_airship_config_default(&mut acfg, size_of_val(&acfg));
        acfg.wind.mean = [2.0, 6.0, 0.0];
        acfg.wind.turbulence_probability = 1e-3;
        acfg.wind.gust_start = 0.5;
        acfg.wind.gust_duration = 1.0;
        acfg.wind.gust_amplitude = [1.0, 0.0, 0.0];
        acfg.wind.profile_points = 2;
        acfg.wind.profile[0] = [19_000.0, 1.0, 0.0];
        acfg.wind.profile[1] = [21_000.0, 0.0, 1.0];
        acfg.atmosphere = STRATO_ATMOSPHERE_ISA;
        let before = allocations();
        let mut astorage = strato_airship_storage { words: [0; STRATO_AIRSHIP_STORAGE_SIZE / 8] };
        let mut a = null_mut();
        let storage = (&mut astorage as *mut strato_airship_storage).cast();
        assert_eq!(strato_airship_init(storage, size_of_val(&astorage), &acfg, &mut a, null_mut()), strato_status::Ok);
        let (u, mut out, mut t) = ([100.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0; 3], 0.0);
        for k in 0..300 {
            let held = [0.1 * k as f64, -3.0, 0.0];
            assert_eq!(strato_airship_set_wind(a, held.as_ptr()), strato_status::Ok);
            assert_eq!(strato_airship_set_wind(a, [f64::NAN, 0.0, 0.0].as_ptr()), strato_status::NonFiniteInput);
            assert_eq!(strato_airship_step(a, t, u.as_ptr(), 0.01), strato_status::Ok);
            t += 0.01;
            assert_eq!(strato_airship_air_data(a, t, out.as_mut_ptr()), strato_status::Ok);
            assert_eq!(strato_airship_wind(a, t, out.as_mut_ptr()), strato_status::Ok);
            assert_eq!(strato_airship_air_data(a, f64::NAN, out.as_mut_ptr()), strato_status::NonFiniteInput);
        }
        strato_airship_free(a);
        let during = allocations() - before;
        assert_eq!(during, 0, "the airship in wind allocated {during} times");
    }
}
