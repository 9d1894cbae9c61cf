//! The packaged controller FMU, loaded by a second importer (rust-fmi), runs 1 s at H = 1 ms and
//! commands exactly what strato-core's TrackingController commands for the same measurements.
use strato_core::{ControllerConfig, TrackingController, Vector6};
use strato_fmu_import::{controller, measurement};

#[test]
fn one_second_through_rust_fmi_equals_the_core_controller_bit_for_bit() {
    let mut fmu = controller(true);
    let mut core = TrackingController::new(&ControllerConfig::default()).unwrap();
    let h = 1e-3;
    let mut t = 0.0;
    let mut u = [0.0; 6];
    for k in 0..1000 {
        let y = measurement(k);
        fmu.sample(t, &y, h, &mut u);
        let want = core.step(t, &Vector6::from_row_slice(&y), h).unwrap().u;
        for i in 0..6 {
            assert_eq!(u[i].to_bits(), want[i].to_bits(), "u[{i}] at step {k}: FMU {} vs core {}", u[i], want[i]);
        }
        t += h;
    }
    assert!(u.iter().any(|x| *x != 0.0), "the controller commanded something");
}
