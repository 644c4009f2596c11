//! `MrDamper::step` and `force` do not allocate (the FMU calls them every communication step).

use mr_damper::{DamperParams, MrDamper, SolverSettings};

#[path = "../support/counting_alloc.rs"]
mod counting_alloc;
use counting_alloc::allocations;

#[test]
fn step_and_force_do_not_allocate() {
    for tau in [0.0, 5e-3] {
        let params = DamperParams {
            tau,
            ..DamperParams::PAPER
        };
        let mut d = MrDamper::new(params, SolverSettings::default()).unwrap();
        let before = allocations();
        let mut sum = 0.0;
        for k in 0..2000 {
            let t = k as f64 * 1e-3;
            let w = 4.0 * std::f64::consts::PI;
            let (x, v, i) = (
                0.015 * (w * t).sin(),
                0.015 * w * (w * t).cos(),
                (k % 4) as f64,
            );
            let h = if k % 5 == 0 { 1e-2 } else { 1e-3 };
            d.step(x, v, i, h).unwrap();
            sum += d.force(x, v, i);
            // The error path too.
            assert!(d.step(f64::NAN, v, i, h).is_err());
        }
        assert!(sum.is_finite());
        assert_eq!(allocations(), before, "tau = {tau}");
    }
}
