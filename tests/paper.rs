//! The paper's published numbers and the cycle power balance.

use flapping_wing::model::cycle::{constant_speed_cycle, DEFAULT_SAMPLES};
use flapping_wing::model::{Params, Vehicle};

#[test]
fn default_cycle_reproduces_the_papers_mean_lift_and_thrust() {
    let v = Vehicle::new(Params::default()).unwrap();
    let s = constant_speed_cycle(&v, DEFAULT_SAMPLES).summary;
    // Paper section 3: "The average lift and thrust are found to be 0.4568 N and 0.0675 N".
    assert!(
        (s.mean_lift / 0.4568 - 1.0).abs() < 0.005,
        "mean lift {}",
        s.mean_lift
    );
    assert!(
        (s.mean_thrust / 0.0675 - 1.0).abs() < 0.005,
        "mean thrust {}",
        s.mean_thrust
    );
    // Cruise conditions of the paper: positive thrust, efficiency in (0, 1).
    assert!(
        s.efficiency > 0.0 && s.efficiency < 1.0,
        "efficiency {}",
        s.efficiency
    );
}

/// Inertia, gravity and springs do no net work over a constant-speed cycle, so the mean crank
/// power is the mean aerodynamic power. The integrands are smooth and periodic, so the
/// 360-sample mean of the conservative parts vanishes to rounding.
#[test]
fn mean_crank_power_equals_mean_aerodynamic_power() {
    let mut sprung = Params::default();
    // l0 below the smallest |OQ| keeps the spring in tension all cycle (a smooth integrand).
    sprung.spring.stiffness = 375.1;
    sprung.spring.free_length = 0.01;
    sprung.spring.attachment = 0.1;
    for p in [Params::default(), sprung] {
        let v = Vehicle::new(p).unwrap();
        let c = constant_speed_cycle(&v, DEFAULT_SAMPLES);
        let s = c.summary;
        assert!(
            (s.mean_crank_power / s.mean_aero_power - 1.0).abs() < 1e-6,
            "{s:?}"
        );
        // The conservative parts are not zero instant by instant.
        let peak_inertia = c
            .samples
            .iter()
            .map(|x| x.load.inertia.abs())
            .fold(0.0, f64::max);
        assert!(peak_inertia > 1e-3);
    }
}
