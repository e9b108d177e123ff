//! Rigid-body dynamics of the links (paper eqs. 7-16, docs/model.md §4).
//!
//! Uniform slender bars. With T = D(t1) t1d^2 / 2 the equation of motion is
//! D t1dd + C t1d^2 + G = Q, with C = D'/2 and G = dV/dt1.

use nalgebra::Vector2;

use super::kinematics::{perp, Linkage, Pose, Slopes};
use super::params::Params;

/// Reflected inertia and gravity terms at one crank angle.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Reflected {
    /// D(t1): kinetic energy per t1d^2/2 of the links [kg m^2] (without the drive inertia).
    pub d: f64,
    /// C(t1) = D'(t1)/2 [kg m^2].
    pub c: f64,
    /// G(t1) = dV_gravity/dt1 [N m].
    pub g: f64,
    /// Gravity potential energy V, zero at the height of O [J].
    pub potential: f64,
}

/// Masses, lengths and effective gravity of the links.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinkInertia {
    m1: f64,
    m2: f64,
    /// m3 l3^2/3 + m4 l4^2/3: rocker and wing about C [kg m^2].
    i_rocker_wing: f64,
    m3: f64,
    m4: f64,
    l4: f64,
    /// g cos(theta_a) [m/s^2]: gravity in the mechanism plane, along -y.
    g_eff: f64,
}

impl LinkInertia {
    /// From validated parameters.
    pub fn new(p: &Params) -> Self {
        let m = &p.masses;
        let g = &p.geometry;
        Self {
            m1: m.crank,
            m2: m.coupler,
            i_rocker_wing: m.rocker * (g.rocker_length * g.rocker_length) / 3.0
                + m.wing * (g.wing_length * g.wing_length) / 3.0,
            m3: m.rocker,
            m4: m.wing,
            l4: g.wing_length,
            g_eff: p.flight.gravity * libm::cos(p.flight.axis_angle),
        }
    }

    /// D, C, G and V at the pose of crank angle t1.
    pub fn reflected(&self, linkage: &Linkage, pose: &Pose) -> Reflected {
        let l1 = linkage.right.l1;
        // Crank: centre (l1/2) e(t1), rotating at t1d.
        let mut acc = Acc::default();
        let e1 = pose.crank_dir;
        acc.body(
            self.m1,
            self.m1 * l1 * l1 / 12.0,
            Slopes { d1: 1.0, d2: 0.0 },
            (0.5 * l1 * e1).y,
            0.5 * l1 * perp(e1),
            -0.5 * l1 * e1,
        );
        for (bar, lp, psi, e_psi) in [
            (
                &linkage.right,
                &pose.right,
                pose.psi_right,
                pose.psi_dir_right,
            ),
            (&linkage.left, &pose.left, pose.psi_left, pose.psi_dir_left),
        ] {
            let (coupler, rocker) = (lp.coupler_slopes, lp.rocker);
            let (e2, e3) = (lp.coupler_dir, lp.rocker_dir);
            let l2 = bar.l2;
            let l3 = bar.l3;
            // Coupler: centre A + (l2/2) e(t2).
            let pos = l1 * e1 + 0.5 * l2 * e2;
            let j = l1 * perp(e1) + 0.5 * l2 * coupler.d1 * perp(e2);
            let jp = -l1 * e1 + 0.5 * l2 * (coupler.d2 * perp(e2) - coupler.d1 * coupler.d1 * e2);
            acc.body(self.m2, self.m2 * l2 * l2 / 12.0, coupler, pos.y, j, jp);
            // Rocker and wing: one body turning about the fixed pivot C.
            acc.d += self.i_rocker_wing * (rocker.d1 * rocker.d1);
            acc.dp += 2.0 * self.i_rocker_wing * rocker.d1 * rocker.d2;
            // Heights: rocker centre C - (l3/2) e(t3), wing centre C + (l4/2) e(psi).
            let h = self.m3 * (bar.pivot.y - 0.5 * l3 * e3.y)
                + self.m4 * (bar.pivot.y + 0.5 * self.l4 * e_psi.y);
            let dh =
                -self.m3 * 0.5 * l3 * e3.x * rocker.d1 + self.m4 * 0.5 * self.l4 * e_psi.x * psi.d1;
            acc.mh += h;
            acc.mdh += dh;
        }
        Reflected {
            d: acc.d,
            c: 0.5 * acc.dp,
            g: self.g_eff * acc.mdh,
            potential: self.g_eff * acc.mh,
        }
    }
}

/// Running sums of D, D', m h and m dh/dt1.
#[derive(Default)]
struct Acc {
    d: f64,
    dp: f64,
    mh: f64,
    mdh: f64,
}

impl Acc {
    /// A body of mass m and central inertia i whose centre is at height y with velocity
    /// Jacobian j = dG/dt1 and its derivative jp, turning with an angle of slopes `w`.
    fn body(&mut self, m: f64, i: f64, w: Slopes, y: f64, j: Vector2<f64>, jp: Vector2<f64>) {
        self.d += m * j.norm_squared() + i * w.d1 * w.d1;
        self.dp += 2.0 * m * j.dot(&jp) + 2.0 * i * w.d1 * w.d2;
        self.mh += m * y;
        self.mdh += m * j.y;
    }
}
