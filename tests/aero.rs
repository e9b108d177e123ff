//! DeLaurier strips: a closed-form limit, the exact alphadot, stall, and power consistency.

use flapping_wing::model::aero::{StripModel, WingMotion};
use flapping_wing::model::params::MomentProjection;
use flapping_wing::model::{Params, Vehicle};
use std::f64::consts::PI;

/// The wing held still (no flapping, no twist): steady attached flow on a finite wing.
///
/// With k = 0, alpha = alphadot = 0: alpha' = -w0/U, so the flow angle is
/// a_f = alpha' + theta_a = theta_a AR/(2 + AR), V = U sqrt(cos^2 theta_a + a_f^2), and per unit
/// span dN = (rho U V / 2) c 2 pi a_f, dFx = eta_s 2 pi a_f^2 (rho U V / 2) c - Cdf rho U^2
/// cos^2 theta_a c / 2, L = l4 (dN cos theta_a + dFx sin theta_a). See docs/model.md.
#[test]
fn still_wing_gives_the_steady_finite_wing_lift() {
    let mut p = Params::default();
    p.aero.twist_rate = 0.0;
    let m = StripModel::new(&p);
    let loads = m.wing(&WingMotion::default());
    let (u, rho, c, l4, ta) = (
        p.flight.speed,
        p.flight.air_density,
        p.aero.chord,
        p.geometry.wing_length,
        p.flight.axis_angle,
    );
    let ar = 2.0 * l4 / c;
    let af = ta * ar / (2.0 + ar);
    let v = u * (libm::pow(libm::cos(ta), 2.0) + af * af).sqrt();
    let q = rho * u * v / 2.0 * c;
    let dn = q * 2.0 * PI * af;
    let re = u * c / p.flight.kinematic_viscosity;
    let cdf = 0.89 / libm::pow(libm::log10(re), 2.58);
    let dfx = p.aero.suction_efficiency * 2.0 * PI * af * af * q
        - cdf * rho * libm::pow(u * libm::cos(ta), 2.0) / 2.0 * c;
    let lift = l4 * (dn * libm::cos(ta) + dfx * libm::sin(ta));
    let thrust = l4 * (dfx * libm::cos(ta) - dn * libm::sin(ta));
    assert!(
        (loads.lift - lift).abs() < 1e-9 * lift,
        "{} vs {lift}",
        loads.lift
    );
    assert!(
        (loads.thrust - thrust).abs() < 1e-9 * thrust.abs(),
        "{} vs {thrust}",
        loads.thrust
    );
    assert_eq!(loads.stalled_strips, 0);
    // The leading term is the classical finite-wing lift slope 2 pi AR / (2 + AR).
    let classical = 0.5 * rho * u * u * c * l4 * 2.0 * PI * ar / (2.0 + ar) * ta;
    assert!((loads.lift - classical).abs() < 0.01 * classical);
}

#[test]
fn theodorsen_fit_has_its_limits() {
    let m = StripModel::new(&Params::default());
    let (f0, g0) = m.theodorsen(0.0);
    assert_eq!(f0, 1.0);
    assert!((g0 + m.c1 / m.c2).abs() < 1e-15);
    let (f_inf, _) = m.theodorsen(1e9);
    assert!((f_inf - (1.0 - m.c1)).abs() < 1e-12);
}

/// alphadot is the exact time derivative of alpha along a motion with crank acceleration.
#[test]
fn alphadot_is_the_time_derivative_of_alpha() {
    let v = Vehicle::new(Params::default()).unwrap();
    let m = v.strip_model();
    let (w0, acc) = (20.0, 150.0);
    let motion = |t: f64| {
        let t1 = 0.3 + w0 * t + 0.5 * acc * t * t;
        let t1d = w0 + acc * t;
        let phi = v.linkage().pose(t1).flap_right;
        WingMotion {
            flap: phi.value,
            flap_rate: phi.d1 * t1d,
            flap_acceleration: phi.d1 * acc + phi.d2 * t1d * t1d,
            crank_angle: t1,
            crank_speed: t1d,
            crank_acceleration: acc,
            flap_gain: phi.d1,
        }
    };
    let h = 1e-6;
    for k in 0..50 {
        let t = 0.006 * k as f64;
        for y in [0.05, 0.2, 0.32] {
            let fd = (m.strip(y, 0.01, &motion(t + h)).alpha
                - m.strip(y, 0.01, &motion(t - h)).alpha)
                / (2.0 * h);
            let exact = m.strip(y, 0.01, &motion(t)).alpha_dot;
            // alphadot is O(10) rad/s; central-difference error ~ h^2 |alpha'''| ~ 1e-6.
            assert!(
                (fd - exact).abs() < 1e-5 * (1.0 + exact.abs()),
                "t {t} y {y}: {exact} vs {fd}"
            );
        }
    }
}

#[test]
fn stalled_strips_carry_no_chordwise_force() {
    let mut p = Params::default();
    p.aero.stall_angle_min = -1e-6;
    p.aero.stall_angle_max = 1e-6;
    let m = StripModel::new(&p);
    let w = WingMotion {
        flap_rate: 2.0,
        crank_angle: 1.0,
        crank_speed: 22.0,
        ..WingMotion::default()
    };
    for y in [0.05, 0.15, 0.3] {
        let s = m.strip(y, 0.0165, &w);
        assert!(s.separated);
        assert_eq!(s.chordwise, 0.0);
        // Separated normal force: Cdcf rho Vhat Vn / 2 c dy + dNa / 2.
        assert!((s.thrust + s.normal * libm::sin(s.pitch)).abs() < 1e-15);
    }
}

#[test]
fn crank_aero_power_equals_strip_power_at_every_instant() {
    let v = Vehicle::new(Params::default()).unwrap();
    for k in 0..360 {
        let t1 = 2.0 * PI * k as f64 / 360.0;
        let s = v.snapshot(t1, 22.0, 37.0);
        // Exact projection: M_aero t1d = sum over strips of f_n hdot (two algebraic paths).
        assert!(
            (s.load.aero * s.crank_speed - s.aero_power).abs() < 1e-12 * (1.0 + s.aero_power.abs())
        );
    }
    let mut p = Params::default();
    p.aero.moment_projection = MomentProjection::Paper;
    let paper = Vehicle::new(p).unwrap();
    let s = paper.snapshot(1.0, 22.0, 0.0);
    assert!(
        (s.load.aero * s.crank_speed - s.aero_power).abs() > 1e-6,
        "the paper's projection differs"
    );
}

#[test]
fn solved_crank_acceleration_satisfies_the_equation_of_motion() {
    let mut p = Params::default();
    p.spring.stiffness = 200.0;
    // Stall disabled (limits no flow angle reaches): r is continuous, so the root is exact.
    // Attached flow grows like a^2 at large |a| (suction, V Cn), so keep to states whose
    // acceleration stays moderate; there r is increasing through its root.
    p.aero.stall_angle_min = -1e3;
    p.aero.stall_angle_max = 1e3;
    let v = Vehicle::new(p).unwrap();
    for k in 0..72 {
        let t1 = 2.0 * PI * k as f64 / 72.0;
        for (t1d, torque) in [(22.0, 0.06), (5.0, 0.0), (-3.0, 0.0), (40.0, 0.3)] {
            let a = v.crank_acceleration(t1, t1d, torque).unwrap();
            let s = v.snapshot(t1, t1d, a);
            assert!(
                (s.load.total - torque).abs() < 1e-12 * (1.0 + torque.abs()),
                "t1 {t1}: {} vs {torque}",
                s.load.total
            );
        }
    }
}

#[test]
fn with_stall_the_solution_is_where_the_residual_changes_sign() {
    let mut p = Params::default();
    p.spring.stiffness = 200.0;
    let v = Vehicle::new(p).unwrap();
    for k in 0..360 {
        let t1 = 2.0 * PI * k as f64 / 360.0;
        for (t1d, torque) in [(22.0, 0.06), (5.0, 0.0), (40.0, 0.3), (60.0, -0.2)] {
            let a = v.crank_acceleration(t1, t1d, torque).unwrap();
            let r = |x: f64| v.snapshot(t1, t1d, x).load.total - torque;
            // Either an exact root, or a stall jump straddled within the tolerance.
            let tol = 2e-12 * (1.0 + a.abs());
            let exact = r(a).abs() < 1e-12 * (1.0 + torque.abs());
            assert!(
                exact || (r(a - tol) < 0.0 && r(a + tol) > 0.0),
                "t1 {t1} t1d {t1d}: r({a}) = {}",
                r(a)
            );
        }
    }
}

#[test]
fn non_finite_state_is_an_error_not_a_panic() {
    let v = Vehicle::new(Params::default()).unwrap();
    assert!(v.crank_acceleration(f64::NAN, 1.0, 0.0).is_err());
    assert!(v.crank_acceleration(0.0, f64::INFINITY, 0.0).is_err());
    assert!(v.crank_acceleration(0.0, 1.0, f64::NAN).is_err());
}

/// A frame built at one crank acceleration and moved to another gives the loads of a frame
/// built there: the acceleration enters only through the affine rates.
#[test]
fn moving_a_frame_in_acceleration_matches_rebuilding_it() {
    let v = Vehicle::new(Params::default()).unwrap();
    let m = v.strip_model();
    for k in 0..36 {
        let t1 = 2.0 * PI * k as f64 / 36.0;
        let phi = v.linkage().pose(t1).flap_left;
        let motion = |a: f64| WingMotion {
            flap: phi.value,
            flap_rate: phi.d1 * 22.0,
            flap_acceleration: phi.d1 * a + phi.d2 * 22.0 * 22.0,
            crank_angle: t1,
            crank_speed: 22.0,
            crank_acceleration: a,
            flap_gain: phi.d1,
        };
        let base = m.wing_frame(&motion(0.0));
        for a in [-300.0, -5.0, 40.0, 800.0] {
            let moved = m.wing_loads(&base, a);
            let rebuilt = m.wing(&motion(a));
            assert_eq!(moved.stalled_strips, rebuilt.stalled_strips);
            for (x, y) in [
                (moved.lift, rebuilt.lift),
                (moved.thrust, rebuilt.thrust),
                (moved.flap_moment, rebuilt.flap_moment),
                (moved.power, rebuilt.power),
            ] {
                assert!(
                    (x - y).abs() < 1e-12 * (1.0 + y.abs()),
                    "t1 {t1} a {a}: {x} vs {y}"
                );
            }
        }
    }
}
