//! Closed-form kinematics of the two four-bar loops (paper eqs. 1-3, docs/model.md §2-3).
//!
//! Right loop: l1 e(t1) + l2 e(t2) + l3 e(t3) = C_R = (dx, dy); left loop:
//! l1 e(t1) + l2 e(t4) + l3 e(t5) = C_L = (-dx, dy), with e(a) = (cos a, sin a). The rocker
//! vector runs B -> C. Both loops are assembled with joint B above its pivot C at the default
//! linkage (the right loop's triangle A-C-B turns clockwise, the left's counter-clockwise),
//! which gives the mirror identity t5(t1) = pi - t3(pi - t1).

use nalgebra::{Matrix2, Vector2};
use std::f64::consts::PI;

use super::params::{Geometry, WingMount};

/// Unit vector e(a) = (cos a, sin a).
pub fn e(a: f64) -> Vector2<f64> {
    // One libm call; glibc's sincos gives the bits of sin and cos.
    let (s, c) = libm::sincos(a);
    Vector2::new(c, s)
}

/// Its derivative e'(a) = (-sin a, cos a).
pub fn e_perp(a: f64) -> Vector2<f64> {
    perp(e(a))
}

/// `v` turned by +90 degrees: perp(e(a)) = e'(a).
pub fn perp(v: Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

/// An angle with its first and second derivatives with respect to the crank angle t1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Angle {
    /// Value [rad].
    pub value: f64,
    /// d/dt1 [-].
    pub d1: f64,
    /// d^2/dt1^2 [1/rad].
    pub d2: f64,
}

/// The first and second derivatives of an angle with respect to the crank angle t1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Slopes {
    /// d/dt1 [-].
    pub d1: f64,
    /// d^2/dt1^2 [1/rad].
    pub d2: f64,
}

/// Coupler and rocker angles of one loop at one crank angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoopPose {
    /// The coupler angle's (t2 or t4) derivatives; the angle itself is [`LoopPose::coupler`]
    /// (only the outputs need it: its atan2 is not paid in every evaluation).
    pub coupler_slopes: Slopes,
    /// Rocker angle (t3 or t5), direction B -> C.
    pub rocker: Angle,
    /// e(coupler angle), the unit vector A -> B.
    pub coupler_dir: Vector2<f64>,
    /// e(rocker angle), the unit vector B -> C.
    pub rocker_dir: Vector2<f64>,
}

impl LoopPose {
    /// The coupler angle (t2 or t4) [rad], in (-pi, pi], with its derivatives.
    pub fn coupler(&self) -> Angle {
        let e2 = self.coupler_dir;
        Angle {
            value: libm::atan2(e2.y, e2.x),
            d1: self.coupler_slopes.d1,
            d2: self.coupler_slopes.d2,
        }
    }
}

/// Which side of the line A-C the joint B lies on: B = C + l3 e(beta + sigma*gamma), where beta
/// is the direction C -> A and gamma the triangle angle at C.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Assembly {
    /// sigma = -1 (the right loop's default: B above C).
    Clockwise,
    /// sigma = +1 (the left loop's default, the mirror image).
    CounterClockwise,
}

/// One four-bar loop O-A-B-C with fixed pivot C.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FourBar {
    /// Crank length l1 [m].
    pub l1: f64,
    /// Coupler length l2 [m].
    pub l2: f64,
    /// Rocker length l3 [m].
    pub l3: f64,
    /// Rocker pivot C [m].
    pub pivot: Vector2<f64>,
    /// Assembly branch.
    pub assembly: Assembly,
}

impl FourBar {
    /// Joint positions A and B [m] at crank angle t1 for a rocker angle t3.
    pub fn joints(&self, t1: f64, t3: f64) -> (Vector2<f64>, Vector2<f64>) {
        (self.l1 * e(t1), self.pivot - self.l3 * e(t3))
    }

    /// Coupler and rocker angles with their derivatives at crank angle t1 [rad].
    ///
    /// The caller guarantees closure (validated parameters); the cosine is clamped so that
    /// rounding at a near-singular pose cannot produce NaN.
    pub fn pose(&self, t1: f64) -> LoopPose {
        self.pose_at(e(t1))
    }

    /// [`FourBar::pose`] from the crank direction `e1` = e(t1). The link directions come
    /// from the triangle A-C-B without trigonometry (e(phi) is the unit vector C -> A turned by
    /// the triangle angle gamma at C); atan2 gives the angles themselves.
    pub fn pose_at(&self, e1: Vector2<f64>) -> LoopPose {
        let a = self.l1 * e1;
        let ca = a - self.pivot;
        let s = ca.norm();
        let cos_gamma = ((self.l3 * self.l3 + s * s - self.l2 * self.l2) / (2.0 * self.l3 * s))
            .clamp(-1.0, 1.0);
        let sin_gamma = (1.0 - cos_gamma * cos_gamma).max(0.0).sqrt();
        let sigma = match self.assembly {
            Assembly::Clockwise => -1.0,
            Assembly::CounterClockwise => 1.0,
        };
        // Direction C -> B, phi = beta + sigma gamma; the rocker vector B -> C points the
        // opposite way (t3 = phi + pi).
        let u = ca / s;
        let sg = sigma * sin_gamma;
        let e_phi = Vector2::new(u.x * cos_gamma - u.y * sg, u.y * cos_gamma + u.x * sg);
        let b = self.pivot + self.l3 * e_phi;
        let ab = b - a;
        let e2 = ab / ab.norm();
        let e3 = -e_phi;
        let t3 = libm::atan2(e3.y, e3.x);

        // Differentiated loop: l2 e'(t2) t2' + l3 e'(t3) t3' = -l1 e'(t1).
        let m = Matrix2::from_columns(&[self.l2 * perp(e2), self.l3 * perp(e3)]);
        let lu = m.lu();
        let rhs1 = -self.l1 * perp(e1);
        let d1 = lu
            .solve(&rhs1)
            .unwrap_or_else(|| Vector2::new(f64::NAN, f64::NAN));
        // Twice: l2 e'(t2) t2'' + l3 e'(t3) t3'' = l1 e(t1) + l2 t2'^2 e(t2) + l3 t3'^2 e(t3).
        let rhs2 = self.l1 * e1 + self.l2 * d1.x * d1.x * e2 + self.l3 * d1.y * d1.y * e3;
        let d2 = lu
            .solve(&rhs2)
            .unwrap_or_else(|| Vector2::new(f64::NAN, f64::NAN));
        LoopPose {
            coupler_slopes: Slopes { d1: d1.x, d2: d2.x },
            rocker: Angle {
                value: t3,
                d1: d1.y,
                d2: d2.y,
            },
            coupler_dir: e2,
            rocker_dir: e3,
        }
    }

    /// Loop-closure residual |l1 e(t1) + l2 e(t2) + l3 e(t3) - C| [m].
    pub fn residual(&self, t1: f64, pose: &LoopPose) -> f64 {
        (self.l1 * e(t1) + self.l2 * e(pose.coupler().value) + self.l3 * e(pose.rocker.value)
            - self.pivot)
            .norm()
    }

    /// The two extreme rocker positions, in closed form: the rocker angle is extreme exactly
    /// when crank and coupler are collinear (t3' = 0 <=> sin(t1 - t2) = 0), i.e. |OB| = l2 + l1
    /// (extended) or l2 - l1 (folded). Returns [(t1, t3)] for the extended and folded poses.
    pub fn rocker_extremes(&self) -> [(f64, f64); 2] {
        let c = self.pivot;
        let d = c.norm();
        let delta = libm::atan2(c.y, c.x);
        [self.l2 + self.l1, self.l2 - self.l1].map(|ob| {
            // Triangle O-C-B with |OB| = ob, |CB| = l3: B = C + l3 e(phi), where phi is chosen on
            // the assembly's branch by evaluating the pose at the crank angle it implies.
            let cos_g =
                ((self.l3 * self.l3 + d * d - ob * ob) / (2.0 * self.l3 * d)).clamp(-1.0, 1.0);
            let g = libm::acos(cos_g);
            // Direction C -> O is delta + pi.
            let candidates = [delta + PI + g, delta + PI - g];
            let mut best = (0.0, 0.0, f64::INFINITY);
            for phi in candidates {
                let b = c + self.l3 * e(phi);
                let dir_ob = libm::atan2(b.y, b.x);
                let t1 = if ob == self.l2 + self.l1 {
                    dir_ob
                } else {
                    wrap(dir_ob + PI)
                };
                let pose = self.pose(t1);
                let err = angle_diff(pose.rocker.value, wrap(phi + PI)).abs();
                if err < best.2 {
                    best = (t1, pose.rocker.value, err);
                }
            }
            (best.0, best.1)
        })
    }
}

/// Wraps an angle to (-pi, pi].
pub fn wrap(a: f64) -> f64 {
    let w = a.rem_euclid(2.0 * PI);
    if w > PI {
        w - 2.0 * PI
    } else {
        w
    }
}

/// a - b wrapped to (-pi, pi].
pub fn angle_diff(a: f64, b: f64) -> f64 {
    wrap(a - b)
}

/// Poses of both loops and both flap angles at one crank angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    /// Right loop (t2, t3).
    pub right: LoopPose,
    /// Left loop (t4, t5).
    pub left: LoopPose,
    /// Right wing direction psi_R = t3 + delta [rad].
    pub psi_right: Angle,
    /// Left wing direction psi_L = t5 - delta [rad].
    pub psi_left: Angle,
    /// Right flap angle phi_R = psi_R (tip up), wrapped to (-pi, pi].
    pub flap_right: Angle,
    /// Left flap angle phi_L = pi - psi_L (tip up), wrapped to (-pi, pi].
    pub flap_left: Angle,
    /// e(t1), the crank direction.
    pub crank_dir: Vector2<f64>,
    /// e(psi_R) and e(psi_L), the wing directions.
    pub psi_dir_right: Vector2<f64>,
    /// See `psi_dir_right`.
    pub psi_dir_left: Vector2<f64>,
}

/// Both loops and the wing mount.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Linkage {
    /// Right loop, pivot (dx, dy).
    pub right: FourBar,
    /// Left loop, pivot (-dx, dy).
    pub left: FourBar,
    /// Mount angle delta [rad]: psi_R = t3 + delta, psi_L = t5 - delta.
    mount: f64,
    /// (sin, cos) of `mount`.
    mount_sin_cos: (f64, f64),
}

impl Linkage {
    /// Builds both loops from validated geometry and resolves the wing mount.
    pub fn new(g: &Geometry) -> Self {
        let right = FourBar {
            l1: g.crank_length,
            l2: g.coupler_length,
            l3: g.rocker_length,
            pivot: Vector2::new(g.pivot_x, g.pivot_y),
            assembly: Assembly::Clockwise,
        };
        let left = FourBar {
            pivot: Vector2::new(-g.pivot_x, g.pivot_y),
            assembly: Assembly::CounterClockwise,
            ..right
        };
        let mount = match g.mount {
            WingMount::Angle(a) => a,
            WingMount::Centred => {
                let [(_, a), (_, b)] = right.rocker_extremes();
                // Mid-angle of the swing, robust to the +-pi cut.
                -(b + 0.5 * angle_diff(a, b))
            }
        };
        Self {
            right,
            left,
            mount,
            mount_sin_cos: libm::sincos(mount),
        }
    }

    /// The mount angle delta [rad]: psi_R = t3 + delta, psi_L = t5 - delta.
    pub fn mount(&self) -> f64 {
        self.mount
    }

    /// Poses and flap angles at crank angle t1 [rad].
    pub fn pose(&self, t1: f64) -> Pose {
        let crank_dir = e(t1);
        let right = self.right.pose_at(crank_dir);
        let left = self.left.pose_at(crank_dir);
        // e(t3 + delta) and e(t5 - delta) by angle addition.
        let (sd, cd) = self.mount_sin_cos;
        let turn = |v: Vector2<f64>, s: f64| Vector2::new(v.x * cd - v.y * s, v.y * cd + v.x * s);
        let psi_right = Angle {
            value: right.rocker.value + self.mount,
            ..right.rocker
        };
        let psi_left = Angle {
            value: left.rocker.value - self.mount,
            ..left.rocker
        };
        Pose {
            right,
            left,
            psi_right,
            psi_left,
            flap_right: Angle {
                value: wrap(psi_right.value),
                ..psi_right
            },
            flap_left: Angle {
                value: wrap(PI - psi_left.value),
                d1: -psi_left.d1,
                d2: -psi_left.d2,
            },
            crank_dir,
            psi_dir_right: turn(right.rocker_dir, sd),
            psi_dir_left: turn(left.rocker_dir, -sd),
        }
    }
}
