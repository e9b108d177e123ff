//! DeLaurier's quasi-steady strip aerodynamics of one flapping wing (paper section 3,
//! docs/model.md §6; DeLaurier, Aeronautical J. 97, 1993).
//!
//! Conventions: the plunge velocity hdot = -y phidot is positive DOWN (DeLaurier), the pitch
//! of the chord to the stream is theta = theta_a + theta_w + theta_d with the feathering twist
//! theta_d = -beta0 y cos(t1), the same function of the crank angle for both wings. Forces are
//! per wing; the normal force dN is positive towards the upper surface.

use std::f64::consts::PI;

use super::params::{MomentProjection, Params};

mod blocks;
mod lanes;
pub use blocks::{StripBlocks, LANES};
pub use lanes::{avx_in_use, use_avx};

/// The motion of one wing at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WingMotion {
    /// Flap angle phi (tip up) [rad].
    pub flap: f64,
    /// Flap rate phidot [rad/s].
    pub flap_rate: f64,
    /// Flap acceleration phiddot [rad/s^2].
    pub flap_acceleration: f64,
    /// Crank angle t1 [rad] (drives the feathering twist).
    pub crank_angle: f64,
    /// Crank speed t1d [rad/s] (the flapping angular frequency of the reduced frequency).
    pub crank_speed: f64,
    /// Crank acceleration t1dd [rad/s^2].
    pub crank_acceleration: f64,
    /// dphi/dt1 [-]: how the flap acceleration changes with the crank acceleration. Only
    /// used by [`StripModel::wing_loads`] to move the crank acceleration of a frame.
    pub flap_gain: f64,
}

/// The part of a strip's state that does not depend on the crank acceleration, with the
/// acceleration-dependent rates at the frame's reference acceleration and their slopes.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StripFrame {
    y: f64,
    dy: f64,
    theta: f64,
    sin_t: f64,
    cos_t: f64,
    sin_rel: f64,
    cos_rel: f64,
    hdot: f64,
    theta_dot: f64,
    alpha: f64,
    vx: f64,
    /// alphadot at the reference acceleration and d alphadot / d t1dd.
    alpha_dot: (f64, f64),
    /// thetaddot at the reference acceleration and d thetaddot / d t1dd.
    theta_ddot: (f64, f64),
}

/// One wing's strips at one instant, ready to be evaluated at any crank acceleration.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WingFrame {
    strips: Vec<StripFrame>,
    cos_phi: f64,
    f_prime: f64,
    g_over_k: f64,
}

/// Forces on one strip, per its width dy.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StripLoads {
    /// Pitch of the chord to the stream theta [rad].
    pub pitch: f64,
    /// Plunge velocity hdot, positive down [m/s].
    pub plunge_rate: f64,
    /// Relative angle of attack at 3/4 chord alpha [rad].
    pub alpha: f64,
    /// Its time derivative alphadot [rad/s].
    pub alpha_dot: f64,
    /// Flow angle alpha' with the wake (modified Theodorsen) and downwash corrections [rad].
    pub alpha_prime: f64,
    /// Whether the strip is stalled (separated flow).
    pub separated: bool,
    /// Normal force dN [N].
    pub normal: f64,
    /// Chordwise force dFx, positive forward [N].
    pub chordwise: f64,
    /// Section lift dL [N].
    pub lift: f64,
    /// Section thrust dT [N].
    pub thrust: f64,
    /// Force component normal to the flapping plane, tip-up side positive [N]:
    /// dN cos(theta - theta_a) + dFx sin(theta - theta_a).
    pub flap_normal: f64,
}

/// Integrated loads on one wing.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WingLoads {
    /// Lift, sum of cos(phi) dL [N].
    pub lift: f64,
    /// Thrust, sum of dT [N].
    pub thrust: f64,
    /// Aerodynamic moment about the flap axis, in the direction of increasing phi [N m].
    pub flap_moment: f64,
    /// Power the wing delivers to the air, sum of flap_normal * hdot [W].
    pub power: f64,
    /// Number of stalled strips.
    pub stalled_strips: u32,
}

/// Moment and power of the strips of [`StripBlocks`] at one crank acceleration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct StripSums {
    /// Sum over the strips of the flap moments times their gains: the generalised
    /// aerodynamic torque on the crank Q_aero [N m].
    pub torque: f64,
    /// Power delivered to the air [W].
    pub power: f64,
}

/// Constants of the strip model derived from the parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StripModel {
    chord: f64,
    speed: f64,
    rho: f64,
    theta_a: f64,
    /// sin and cos of theta_a.
    sin_cos_theta_a: (f64, f64),
    /// sin and cos of theta_bar.
    sin_cos_theta_bar: (f64, f64),
    /// theta_a + theta_w.
    theta_bar: f64,
    alpha0: f64,
    twist_rate: f64,
    eta_s: f64,
    cdcf: f64,
    stall_min: f64,
    stall_max: f64,
    separated_apparent_mass: f64,
    /// Aspect ratio 2 l4 / c.
    pub aspect_ratio: f64,
    /// Theodorsen fit constant C1 = 0.5 AR / (2.32 + AR).
    pub c1: f64,
    /// Theodorsen fit constant C2 = 0.181 + 0.772 / AR.
    pub c2: f64,
    /// Downwash w0/U = 2 (alpha0 + theta_a + theta_w) / (2 + AR).
    pub w0_over_u: f64,
    /// Skin-friction coefficient Cdf.
    pub friction: f64,
    strips: u32,
    span: f64,
    projection: MomentProjection,
}

impl StripModel {
    /// From validated parameters.
    pub fn new(p: &Params) -> Self {
        let a = &p.aero;
        let f = &p.flight;
        let ar = 2.0 * p.geometry.wing_length / a.chord;
        let theta_bar = f.axis_angle + a.mean_pitch;
        let friction = a.friction_coefficient.unwrap_or_else(|| {
            let re = f.speed * a.chord / f.kinematic_viscosity;
            0.89 / libm::pow(libm::log10(re), 2.58)
        });
        Self {
            chord: a.chord,
            speed: f.speed,
            rho: f.air_density,
            theta_a: f.axis_angle,
            sin_cos_theta_a: libm::sincos(f.axis_angle),
            sin_cos_theta_bar: libm::sincos(theta_bar),
            theta_bar,
            alpha0: a.zero_lift_angle,
            twist_rate: a.twist_rate,
            eta_s: a.suction_efficiency,
            cdcf: a.cross_flow_drag,
            stall_min: a.stall_angle_min,
            stall_max: a.stall_angle_max,
            separated_apparent_mass: a.separated_apparent_mass,
            aspect_ratio: ar,
            c1: 0.5 * ar / (2.32 + ar),
            c2: 0.181 + 0.772 / ar,
            w0_over_u: 2.0 * (a.zero_lift_angle + theta_bar) / (2.0 + ar),
            friction,
            strips: a.strips,
            span: p.geometry.wing_length,
            projection: a.moment_projection,
        }
    }

    /// Modified Theodorsen function (F', G'/k) at reduced frequency k = c |omega| / (2 U).
    pub fn theodorsen(&self, k: f64) -> (f64, f64) {
        let den = k * k + self.c2 * self.c2;
        (1.0 - self.c1 * k * k / den, -self.c1 * self.c2 / den)
    }

    /// The acceleration-independent state of the strip of width `dy` at span station `y` [m].
    fn strip_frame(&self, y: f64, dy: f64, m: &WingMotion) -> StripFrame {
        let (c, u) = (self.chord, self.speed);
        let (s1, c1) = libm::sincos(m.crank_angle);
        let w = m.crank_speed;
        // Feathering twist theta_d = -beta0 y cos(t1) and its time derivatives.
        let theta_d = -self.twist_rate * y * c1;
        let theta_dot = self.twist_rate * y * s1 * w;
        let theta_ddot = self.twist_rate * y * (c1 * w * w + s1 * m.crank_acceleration);
        let theta_ddot_slope = self.twist_rate * y * s1;
        let theta = self.theta_bar + theta_d;
        let (sin_rel, cos_rel) = libm::sincos(theta - self.theta_a);
        let (sin_t, cos_t) = libm::sincos(theta);
        let hdot = -y * m.flap_rate;
        let hddot = -y * m.flap_acceleration;
        let hddot_slope = -y * m.flap_gain;
        let alpha = (hdot * cos_rel + 0.75 * c * theta_dot + u * theta_d) / u;
        let alpha_dot =
            (hddot * cos_rel - hdot * sin_rel * theta_dot + 0.75 * c * theta_ddot + u * theta_dot)
                / u;
        let alpha_dot_slope = (hddot_slope * cos_rel + 0.75 * c * theta_ddot_slope) / u;
        StripFrame {
            y,
            dy,
            theta,
            sin_t,
            cos_t,
            sin_rel,
            cos_rel,
            hdot,
            theta_dot,
            alpha,
            vx: u * cos_t - hdot * sin_rel,
            alpha_dot: (alpha_dot, alpha_dot_slope),
            theta_ddot: (theta_ddot, theta_ddot_slope),
        }
    }

    /// alpha' and the leading-edge angle that decides stall, at `da` from the reference
    /// acceleration.
    fn flow_angles(&self, f: &StripFrame, f_prime: f64, g_over_k: f64, da: f64) -> (f64, f64, f64) {
        let (c, u) = (self.chord, self.speed);
        let ar = self.aspect_ratio;
        let alpha_dot = f.alpha_dot.0 + f.alpha_dot.1 * da;
        let alpha_prime = ar / (2.0 + ar)
            * (f_prime * f.alpha + c / (2.0 * u) * g_over_k * alpha_dot)
            - self.w0_over_u;
        let leading_edge = alpha_prime + self.theta_bar - 0.75 * c * f.theta_dot / u;
        (alpha_dot, alpha_prime, leading_edge)
    }

    /// Loads on a strip at `da` from its frame's reference crank acceleration.
    fn strip_loads(&self, f: &StripFrame, f_prime: f64, g_over_k: f64, da: f64) -> StripLoads {
        let (c, u, dy) = (self.chord, self.speed, f.dy);
        let (alpha_dot, alpha_prime, leading_edge) = self.flow_angles(f, f_prime, g_over_k, da);
        let theta_ddot = f.theta_ddot.0 + f.theta_ddot.1 * da;
        let (vx, theta_dot) = (f.vx, f.theta_dot);
        let v2_dot = u * alpha_dot - 0.25 * c * theta_ddot;
        let dn_apparent = self.rho * PI * c * c / 4.0 * v2_dot * dy;
        let flow = alpha_prime + self.theta_bar;
        let separated = !(self.stall_min..=self.stall_max).contains(&leading_edge);

        let (normal, chordwise) = if separated {
            let vn = f.hdot * f.cos_rel + 0.5 * c * theta_dot + u * f.sin_t;
            let v_hat = libm::hypot(vx, vn);
            let dn = self.cdcf * self.rho * v_hat * vn / 2.0 * c * dy
                + self.separated_apparent_mass * dn_apparent;
            (dn, 0.0)
        } else {
            let v = libm::hypot(vx, u * flow - 0.5 * c * theta_dot);
            let q = self.rho * u * v / 2.0 * c * dy;
            let cn = 2.0 * PI * (alpha_prime + self.alpha0 + self.theta_bar);
            let camber = -2.0 * PI * self.alpha0 * flow * q;
            let lead = flow - c * theta_dot / (4.0 * u);
            let suction = self.eta_s * 2.0 * PI * (lead * lead) * q;
            let friction = self.friction * self.rho * vx * vx / 2.0 * c * dy;
            (cn * q + dn_apparent, suction - camber - friction)
        };
        StripLoads {
            pitch: f.theta,
            plunge_rate: f.hdot,
            alpha: f.alpha,
            alpha_dot,
            alpha_prime,
            separated,
            normal,
            chordwise,
            lift: normal * f.cos_t + chordwise * f.sin_t,
            thrust: chordwise * f.cos_t - normal * f.sin_t,
            flap_normal: normal * f.cos_rel + chordwise * f.sin_rel,
        }
    }

    /// Loads on the strip of width `dy` at span station `y` [m].
    pub fn strip(&self, y: f64, dy: f64, m: &WingMotion) -> StripLoads {
        let (f_prime, g_over_k) =
            self.theodorsen(self.chord * m.crank_speed.abs() / (2.0 * self.speed));
        self.strip_loads(&self.strip_frame(y, dy, m), f_prime, g_over_k, 0.0)
    }

    /// One wing's strips at the motion `m`: N strips of width l4/N at their mid-span stations.
    pub fn wing_frame(&self, m: &WingMotion) -> WingFrame {
        let dy = self.span / f64::from(self.strips);
        let (f_prime, g_over_k) =
            self.theodorsen(self.chord * m.crank_speed.abs() / (2.0 * self.speed));
        WingFrame {
            strips: (0..self.strips)
                .map(|j| self.strip_frame((f64::from(j) + 0.5) * dy, dy, m))
                .collect(),
            cos_phi: libm::cos(m.flap),
            f_prime,
            g_over_k,
        }
    }

    /// Integrated loads on one wing at `da` [rad/s^2] from the frame's crank acceleration.
    pub fn wing_loads(&self, frame: &WingFrame, da: f64) -> WingLoads {
        let (sin_ta, cos_ta) = libm::sincos(self.theta_a);
        let mut out = WingLoads::default();
        for f in &frame.strips {
            let s = self.strip_loads(f, frame.f_prime, frame.g_over_k, da);
            out.lift += frame.cos_phi * s.lift;
            out.thrust += s.thrust;
            out.flap_moment += f.y
                * match self.projection {
                    MomentProjection::Exact => s.flap_normal,
                    MomentProjection::Paper => s.normal * cos_ta + s.chordwise * sin_ta,
                };
            out.power += s.flap_normal * s.plunge_rate;
            out.stalled_strips += u32::from(s.separated);
        }
        out
    }

    /// Crank-acceleration offsets from the frame's reference at which a strip's stall flag
    /// flips (the leading-edge angle is affine in the crank acceleration).
    pub fn stall_breakpoints(&self, frame: &WingFrame, out: &mut Vec<f64>) {
        for f in &frame.strips {
            let (_, _, le0) = self.flow_angles(f, frame.f_prime, frame.g_over_k, 0.0);
            let (_, _, le1) = self.flow_angles(f, frame.f_prime, frame.g_over_k, 1.0);
            let slope = le1 - le0;
            if slope != 0.0 {
                for limit in [self.stall_min, self.stall_max] {
                    let da = (limit - le0) / slope;
                    if da.is_finite() {
                        out.push(da);
                    }
                }
            }
        }
    }

    /// One wing's spanwise loads at the motion `m`: each strip's contribution to the wing's
    /// lift and thrust [N], root to tip (the terms [`Self::wing_loads`] sums, lift with the
    /// wing's cos(phi)). `lift` and `thrust` hold one value per strip.
    pub fn wing_distribution(&self, m: &WingMotion, lift: &mut [f64], thrust: &mut [f64]) {
        let frame = self.wing_frame(m);
        for ((f, l), t) in frame.strips.iter().zip(lift).zip(thrust) {
            let s = self.strip_loads(f, frame.f_prime, frame.g_over_k, 0.0);
            *l = frame.cos_phi * s.lift;
            *t = s.thrust;
        }
    }

    /// The strips' mid-span stations y [m] from the flapping axis, root to tip (the same on
    /// both wings): (j + 1/2) l4 / N.
    pub fn stations(&self) -> impl Iterator<Item = f64> + '_ {
        let dy = self.span / f64::from(self.strips);
        (0..self.strips).map(move |j| (f64::from(j) + 0.5) * dy)
    }

    /// Integrated loads on one wing.
    pub fn wing(&self, m: &WingMotion) -> WingLoads {
        self.wing_loads(&self.wing_frame(m), 0.0)
    }
}
