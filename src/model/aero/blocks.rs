//! One evaluation's strip loads as functions of the crank acceleration a [rad/s^2], for both
//! wings, in blocks of [`LANES`] strips computed and summed lane-wise (stored as `wide`'s
//! `f64x4`; computed in the lanes of [`super::lanes`]: two SSE2 registers on the x86-64
//! baseline, one AVX register where the CPU has it). Each lane evaluates the scalar IEEE
//! expression (no fused multiply-add), so the lanes are what a scalar loop would give, bit
//! for bit, in either instruction set.
//!
//! Within a fixed stall state a strip's leading-edge angle le = le0 + le1 a and apparent-mass
//! force n0 + n1 a are affine in a; the attached-flow forces depend on a through the flow
//! angle e = alpha' + theta_bar = e0 + e1 a, with g = U e - k_v = g0 + g1 a and
//! V = sqrt(vx^2 + g^2), q = q_per_v V:
//!
//! - attached: dN = 2 pi (e + alpha0) q + n0 + n1 a and
//!   dFx = 2 pi (eta (e - k_s)^2 + alpha0 e) q minus the skin friction;
//! - separated (le outside [stall_min, stall_max]): dN = sep + sam (n0 + n1 a), dFx = 0.
//!
//! The residual of the acceleration solve needs only Q_aero = sum m0 dN + m1 dFx, so each
//! strip's share is folded into V (t2 e^2 + t1 e + t0) + l0 + l1 a when attached and
//! s0 + s1 a when separated (a few flops per strip, no branch). Same model as
//! [`StripModel::strip`], to rounding (tests/fast_path.rs).

use std::f64::consts::PI;

use wide::f64x4;

use super::lanes::{dispatch, Lane};

use super::{MomentProjection, StripModel, StripSums, WingMotion};

/// Strips per block.
pub const LANES: usize = 4;

/// One block's coefficients, one lane per strip (stored as `f64x4`, computed as a [`Lane`]).
#[derive(Debug, Clone, Copy, Default)]
struct Block<T = f64x4> {
    le0: T,
    le1: T,
    e0: T,
    e1: T,
    g0: T,
    g1: T,
    vx2: T,
    /// Apparent-mass normal force n0 + n1 a [N].
    n0: T,
    n1: T,
    /// c thetadot / (4 U) [rad].
    k_s: T,
    /// Skin friction [N].
    friction: T,
    /// Separated flow: the cross-flow normal force [N].
    sep: T,
    /// Weights of (dN, dFx) in the power delivered to the air [m/s].
    p0: T,
    p1: T,
    /// sin and cos of the pitch theta: section lift dN cos + dFx sin, thrust dFx cos - dN sin.
    sin_t: T,
    cos_t: T,
    /// Q_aero folded: attached V (t2 e^2 + t1 e + t0) + l0 + l1 a, separated s0 + s1 a [N m].
    t0: T,
    t1: T,
    t2: T,
    l0: T,
    l1: T,
    s0: T,
    s1: T,
}

impl<T: Copy> Block<T> {
    /// Every field through `f`.
    #[inline(always)]
    fn map<U>(&self, f: impl Fn(T) -> U) -> Block<U> {
        Block {
            le0: f(self.le0),
            le1: f(self.le1),
            e0: f(self.e0),
            e1: f(self.e1),
            g0: f(self.g0),
            g1: f(self.g1),
            vx2: f(self.vx2),
            n0: f(self.n0),
            n1: f(self.n1),
            k_s: f(self.k_s),
            friction: f(self.friction),
            sep: f(self.sep),
            p0: f(self.p0),
            p1: f(self.p1),
            sin_t: f(self.sin_t),
            cos_t: f(self.cos_t),
            t0: f(self.t0),
            t1: f(self.t1),
            t2: f(self.t2),
            l0: f(self.l0),
            l1: f(self.l1),
            s0: f(self.s0),
            s1: f(self.s1),
        }
    }
}

impl Block {
    /// The block in the lanes of `isa` (unused fields are never loaded once inlined).
    #[inline(always)]
    fn lanes<L: Lane>(&self, isa: L::Isa) -> Block<L> {
        self.map(|v| L::load(isa, v))
    }
}

/// Both wings' strips at one (t1, t1d), built by [`StripBlocks::build`]: the right wing's
/// blocks, then the left wing's, each wing padded to whole blocks with lanes that carry no
/// load (separated with a NaN leading-edge angle, zero forces). Buffers grow once and are
/// reused.
#[derive(Debug, Clone, Default)]
pub struct StripBlocks {
    blocks: Vec<Block>,
    /// Blocks per wing.
    per_wing: usize,
    stall_min: f64,
    stall_max: f64,
    /// 2 pi q_per_v, alpha0, eta_s, separated apparent-mass factor.
    w: f64,
    alpha0: f64,
    eta: f64,
    sam: f64,
}

/// Lanes whose leading-edge angle `le` is within the stall limits (attached flow); a NaN
/// (padding) lane is not.
#[inline(always)]
fn attached<L: Lane>(s: &StripBlocks, isa: L::Isa, le: L) -> L {
    le.simd_ge(L::of(isa, s.stall_min)) & le.simd_le(L::of(isa, s.stall_max))
}

/// The lane mask of bit pattern `bits` (bit l set: lane l all ones).
#[inline(always)]
fn mask_of<L: Lane>(isa: L::Isa, bits: u8) -> L {
    let lane = |l: u8| f64::from_bits(0u64.wrapping_sub(u64::from((bits >> l) & 1)));
    L::load(isa, f64x4::new([lane(0), lane(1), lane(2), lane(3)]))
}

/// (dN, dFx) of the strips of block `b` at acceleration `a`, attached where `att` is set
/// (see the module documentation).
#[inline(always)]
fn forces<L: Lane>(s: &StripBlocks, isa: L::Isa, b: &Block<L>, a: L, att: L) -> (L, L) {
    let sp = |x| L::of(isa, x);
    let e = b.e0 + b.e1 * a;
    let g = b.g0 + b.g1 * a;
    let q = sp(s.w) * (b.vx2 + g * g).sqrt();
    let dn_apparent = b.n0 + b.n1 * a;
    let sd = e - b.k_s;
    let n_att = (e + sp(s.alpha0)) * q + dn_apparent;
    let c_att = (sp(s.eta) * sd * sd + sp(s.alpha0) * e) * q - b.friction;
    let n_sep = b.sep + sp(s.sam) * dn_apparent;
    (att.select(n_att, n_sep), att.select(c_att, sp(0.0)))
}

/// One block's share of Q_aero at `a`, attached where `att` is set.
#[inline(always)]
fn block_torque<L: Lane>(b: &Block<L>, a: L, att: L) -> L {
    let e = b.e0 + b.e1 * a;
    let g = b.g0 + b.g1 * a;
    let v = (g * g + b.vx2).sqrt();
    let attached = ((b.t2 * e + b.t1) * e + b.t0) * v + (b.l0 + b.l1 * a);
    att.select(attached, b.s0 + b.s1 * a)
}

/// The sum of the four lanes, in a fixed order.
#[inline(always)]
fn lane_sum<L: Lane>(v: L) -> f64 {
    let s = v.to_array();
    (s[0] + s[1]) + (s[2] + s[3])
}

/// Per lane of `b`, the margin of the stall bits `bit` at `a`: inside the limits
/// min(le - lo, hi - le), outside max(lo - le, le - hi); NaN for a padding lane and for
/// the lanes set in `skip`.
#[inline(always)]
fn lanes_margin<L: Lane>(
    s: &StripBlocks,
    isa: L::Isa,
    b: &Block,
    a: L,
    bit: u8,
    skip: Option<u8>,
) -> L {
    let (lo, hi) = (L::of(isa, s.stall_min), L::of(isa, s.stall_max));
    let le = L::load(isa, b.le0) + L::load(isa, b.le1) * a;
    let inside = (le - lo).min(hi - le);
    let m = mask_of::<L>(isa, bit).select(inside, -inside);
    match skip {
        Some(skip) => mask_of::<L>(isa, skip).select(L::of(isa, f64::NAN), m),
        None => m,
    }
}

impl StripBlocks {
    /// The coefficients of every strip of the wings `motions` (right, left; each at crank
    /// acceleration 0, with its gain dphi/dt1 in `flap_gain` by which its flap moment enters
    /// the crank torque). Both wings share the crank angle and speed, so the pitch of each
    /// strip is shared; its sine and cosine follow the span by angle addition (the feathering
    /// twist is affine in y). `crank_sin_cos` is the sine and cosine of
    /// `motions[0].crank_angle` (the kinematics have them already).
    pub fn build(&mut self, m: &StripModel, motions: &[WingMotion; 2], crank_sin_cos: (f64, f64)) {
        // The pitch step between strips, d_theta = -beta0 dy cos(t1), and its sine and cosine:
        // computed here, outside the lanes' dispatch, so that the libm call stays out of the
        // AVX closure (which must inline whole).
        let dy = m.span / f64::from(m.strips);
        let d_sin_cos = libm::sincos(-m.twist_rate * dy * crank_sin_cos.1);
        dispatch!(|isa: L| self.build_in::<L>(isa, m, motions, crank_sin_cos, d_sin_cos))
    }

    #[inline(always)]
    fn build_in<L: Lane>(
        &mut self,
        isa: L::Isa,
        m: &StripModel,
        motions: &[WingMotion; 2],
        (s1, c1): (f64, f64),
        (sin_d, cos_d): (f64, f64),
    ) {
        let (c, u, rho) = (m.chord, m.speed, m.rho);
        let m0 = &motions[0];
        let w = m0.crank_speed;
        let (f_prime, g_over_k) = m.theodorsen(c * w.abs() / (2.0 * u));
        let ar = m.aspect_ratio;
        let k_ap = ar / (2.0 + ar);
        let n = m.strips as usize;
        let dy = m.span / f64::from(m.strips);
        let (sin_ta, cos_ta) = m.sin_cos_theta_a;
        let apparent = rho * PI * c * c / 4.0 * dy;
        let q_per_v = rho * u / 2.0 * c * dy;
        self.stall_min = m.stall_min;
        self.stall_max = m.stall_max;
        self.w = 2.0 * PI * q_per_v;
        self.alpha0 = m.alpha0;
        self.eta = m.eta_s;
        self.sam = m.separated_apparent_mass;
        self.per_wing = n.div_ceil(LANES);
        // theta_j = theta_bar - beta0 y_j cos(t1), y_j = (j + 1/2) dy: the first strip's pitch
        // by angle addition from theta_bar and d_theta / 2 (half-angle formulas), the others
        // by adding d_theta. Padding lanes get pitch 0 (they carry no load).
        let cos_h = (0.5 * (1.0 + cos_d)).sqrt();
        let sin_h = 0.5 * sin_d / cos_h;
        let (sin_b, cos_b) = m.sin_cos_theta_bar;
        let (mut sin_t, mut cos_t) = (sin_b * cos_h + cos_b * sin_h, cos_b * cos_h - sin_b * sin_h);
        let sp = |x| L::of(isa, x);
        let new = |x| L::load(isa, f64x4::new(x));
        let lane = new([0.5, 1.5, 2.5, 3.5]);
        // Every block is written below.
        self.blocks.resize(2 * self.per_wing, Block::default());
        let (cv, uv, inv_u) = (sp(c), sp(u), sp(1.0 / u));
        for blk in 0..self.per_wing {
            // The terms both wings share.
            let (mut st, mut ct) = ([0.0; LANES], [0.0; LANES]);
            for l in 0..LANES {
                (st[l], ct[l]) = (sin_t, cos_t);
                (sin_t, cos_t) = (sin_t * cos_d + cos_t * sin_d, cos_t * cos_d - sin_t * sin_d);
            }
            let first = (blk * LANES) as f64;
            // Lanes past the last strip: pitch 0, y = 0 and a NaN leading-edge angle.
            let real = (sp(first) + lane).simd_lt(sp(n as f64));
            let (sin_t, cos_t) = (real.select(new(st), sp(0.0)), real.select(new(ct), sp(1.0)));
            let y = real.select((sp(first) + lane) * sp(dy), sp(0.0));
            let tw_y = sp(m.twist_rate) * y;
            let pad = real.select(sp(0.0), sp(f64::NAN));
            let sin_rel = sin_t * sp(cos_ta) - cos_t * sp(sin_ta);
            let cos_rel = cos_t * sp(cos_ta) + sin_t * sp(sin_ta);
            // Feathering angle, its rate and its acceleration's parts (at t1dd = 0 and per
            // t1dd).
            let theta_d = -(tw_y * sp(c1));
            let theta_dot = tw_y * sp(s1 * w);
            let td0 = tw_y * sp(c1 * w * w);
            let td1 = tw_y * sp(s1);
            for (wing, mo) in motions.iter().enumerate() {
                let gain = mo.flap_gain;
                let hdot = -(y * sp(mo.flap_rate));
                let hddot0 = -(y * sp(mo.flap_acceleration - gain * mo.crank_acceleration));
                let hddot1 = -(y * sp(gain));
                let alpha = (hdot * cos_rel + sp(0.75) * cv * theta_dot + uv * theta_d) * inv_u;
                let ad0 = (hddot0 * cos_rel - hdot * sin_rel * theta_dot
                    + sp(0.75) * cv * td0
                    + uv * theta_dot)
                    * inv_u;
                let ad1 = (hddot1 * cos_rel + sp(0.75) * cv * td1) * inv_u;
                let vx = uv * cos_t - hdot * sin_rel;
                let kc = sp(k_ap * (c / (2.0 * u) * g_over_k));
                let ap0 = sp(k_ap * f_prime) * alpha + kc * ad0 - sp(m.w0_over_u);
                let ap1 = kc * ad1;
                let vn = hdot * cos_rel + sp(0.5) * cv * theta_dot + uv * sin_t;
                let (pn, pc) = match m.projection {
                    MomentProjection::Exact => (cos_rel, sin_rel),
                    MomentProjection::Paper => (sp(cos_ta), sp(sin_ta)),
                };
                let e0 = ap0 + sp(m.theta_bar);
                let k_v = sp(0.5) * cv * theta_dot;
                let k_s = sp(0.25) * cv * theta_dot * inv_u;
                let vx2 = vx * vx;
                let n0 = sp(apparent) * (uv * ad0 - sp(0.25) * cv * td0);
                let n1 = sp(apparent) * (uv * ad1 - sp(0.25) * cv * td1);
                let friction = sp(m.friction * rho / 2.0 * c * dy) * vx2;
                let sep = sp(m.cdcf * rho / 2.0 * c * dy) * (vx2 + vn * vn).sqrt() * vn;
                let (mm0, mm1) = (sp(gain) * y * pn, sp(gain) * y * pc);
                let (wv, a0, eta, sam) = (sp(self.w), sp(m.alpha0), sp(m.eta_s), sp(self.sam));
                let block = Block {
                    le0: e0 - sp(0.75) * cv * theta_dot * inv_u + pad,
                    le1: ap1,
                    e0,
                    e1: ap1,
                    g0: uv * e0 - k_v,
                    g1: uv * ap1,
                    vx2,
                    n0,
                    n1,
                    k_s,
                    friction,
                    sep,
                    p0: hdot * cos_rel,
                    p1: hdot * sin_rel,
                    sin_t,
                    cos_t,
                    t0: wv * (mm0 * a0 + mm1 * eta * k_s * k_s),
                    t1: wv * (mm0 + mm1 * a0 - sp(2.0) * mm1 * eta * k_s),
                    t2: wv * mm1 * eta,
                    l0: mm0 * n0 - mm1 * friction,
                    l1: mm0 * n1,
                    s0: mm0 * (sep + sam * n0),
                    s1: mm0 * sam * n1,
                };
                self.blocks[wing * self.per_wing + blk] = block.map(L::store);
            }
        }
    }

    /// Q_aero [N m], the generalised aerodynamic torque on the crank, at crank acceleration
    /// `a` (the residual's strip sum).
    pub fn torque(&self, a: f64) -> f64 {
        dispatch!(|isa: L| {
            let av = L::of(isa, a);
            let mut acc = L::of(isa, 0.0);
            for b in &self.blocks {
                let b = b.lanes::<L>(isa);
                let att = attached(self, isa, b.le0 + b.le1 * av);
                acc += block_torque(&b, av, att);
            }
            lane_sum(acc)
        })
    }

    /// Q_aero and the air power at crank acceleration `a`.
    pub fn sums(&self, a: f64) -> StripSums {
        dispatch!(|isa: L| self.sums_by::<L>(isa, a, |_, le| attached(self, isa, le)))
    }

    /// [`Self::sums`] with the attached strips given by `mask(block, le)`.
    #[inline(always)]
    fn sums_by<L: Lane>(&self, isa: L::Isa, a: f64, mask: impl Fn(usize, L) -> L) -> StripSums {
        let av = L::of(isa, a);
        let (mut power, mut torque) = (L::of(isa, 0.0), L::of(isa, 0.0));
        for (i, b) in self.blocks.iter().enumerate() {
            let b = b.lanes::<L>(isa);
            let att = mask(i, b.le0 + b.le1 * av);
            let (dn, dfx) = forces(self, isa, &b, av, att);
            power += b.p0 * dn + b.p1 * dfx;
            torque += block_torque(&b, av, att);
        }
        StripSums {
            torque: lane_sum(torque),
            power: lane_sum(power),
        }
    }

    /// The blocks (right wing's, then left wing's).
    pub fn block_count(&self) -> usize {
        self.blocks.len()
    }

    /// The stall state at acceleration `a`: per block, bit l set where lane l is attached
    /// (written to `out[..block_count]`).
    pub fn attached_bits(&self, a: f64, out: &mut [u8]) {
        dispatch!(|isa: L| {
            let av = L::of(isa, a);
            for (o, b) in out.iter_mut().zip(&self.blocks) {
                let le = L::load(isa, b.le0) + L::load(isa, b.le1) * av;
                *o = Lane::to_bitmask(attached(self, isa, le)) as u8;
            }
        })
    }

    /// The stall limits of the leading-edge angle [rad]: (stall_min, stall_max).
    pub fn limits(&self) -> (f64, f64) {
        (self.stall_min, self.stall_max)
    }

    /// Whether `bits` is the stall state at acceleration `a` (see [`Self::attached_bits`]).
    pub fn is_state_at(&self, a: f64, bits: &[u8]) -> bool {
        dispatch!(|isa: L| {
            let av = L::of(isa, a);
            self.blocks.iter().zip(bits).all(|(b, &bit)| {
                let le = L::load(isa, b.le0) + L::load(isa, b.le1) * av;
                Lane::to_bitmask(attached(self, isa, le)) == u32::from(bit)
            })
        })
    }

    /// Q_aero [N m] at acceleration `a` with the stall state held at `bits` (see
    /// [`Self::attached_bits`]).
    pub fn torque_held(&self, a: f64, bits: &[u8]) -> f64 {
        dispatch!(|isa: L| {
            let av = L::of(isa, a);
            let mut acc = L::of(isa, 0.0);
            for (b, &bit) in self.blocks.iter().zip(bits) {
                acc += block_torque(&b.lanes::<L>(isa), av, mask_of::<L>(isa, bit));
            }
            lane_sum(acc)
        })
    }

    /// Q_aero [N m] and dQ_aero/da [N m s^2] at acceleration `a` with the stall state held
    /// at `bits`.
    pub fn torque_slope_held(&self, a: f64, bits: &[u8]) -> (f64, f64) {
        dispatch!(|isa: L| {
            let av = L::of(isa, a);
            let (mut q, mut dq) = (L::of(isa, 0.0), L::of(isa, 0.0));
            for (b, &bit) in self.blocks.iter().zip(bits) {
                let b = b.lanes::<L>(isa);
                let att = mask_of::<L>(isa, bit);
                q += block_torque(&b, av, att);
                // d/da of block_torque's attached V (t2 e^2 + t1 e + t0) + l0 + l1 a, with
                // dV/da = g g1 / V; separated: s1.
                let e = b.e0 + b.e1 * av;
                let g = b.g0 + b.g1 * av;
                let v = (g * g + b.vx2).sqrt();
                let poly = (b.t2 * e + b.t1) * e + b.t0;
                let slope =
                    g * b.g1 / v * poly + v * (L::of(isa, 2.0) * b.t2 * e + b.t1) * b.e1 + b.l1;
                dq += att.select(slope, b.s1);
            }
            (lane_sum(q), lane_sum(dq))
        })
    }

    /// The margin [rad] of the stall state `bits` at acceleration `a`: the least distance
    /// of a strip's leading-edge angle from the limit at which it would leave its held state,
    /// negative where a strip is on the wrong side; the lanes set in `skip` (per block) are
    /// left out (+inf without strips). With the (block, lane) of the least.
    pub fn margin_held(&self, a: f64, bits: &[u8], skip: Option<&[u8]>) -> (f64, (usize, u8)) {
        let (m, at) = dispatch!(|isa: L| {
            let av = L::of(isa, a);
            let mut margin = L::of(isa, f64::INFINITY);
            let mut at = L::of(isa, 0.0);
            for (i, (b, &bit)) in self.blocks.iter().zip(bits).enumerate() {
                let m = lanes_margin::<L>(self, isa, b, av, bit, skip.map(|s| s[i]));
                // Ordered: a NaN (padding, skipped) lane never counts as less.
                let less = m.simd_lt(margin);
                margin = less.select(m, margin);
                at = less.select(L::of(isa, i as f64), at);
            }
            (margin.to_array(), at.to_array())
        });
        let mut best = 0;
        for l in 1..LANES {
            if m[l] < m[best] {
                best = l;
            }
        }
        (m[best], (at[best] as usize, best as u8))
    }

    /// [`Self::margin_held`] without the strip it is of.
    pub fn margin_only(&self, a: f64, bits: &[u8], skip: Option<&[u8]>) -> f64 {
        let m = dispatch!(|isa: L| {
            let av = L::of(isa, a);
            let mut margin = L::of(isa, f64::INFINITY);
            for (i, (b, &bit)) in self.blocks.iter().zip(bits).enumerate() {
                margin = margin.min(lanes_margin::<L>(self, isa, b, av, bit, skip.map(|s| s[i])));
            }
            margin.to_array()
        });
        m[0].min(m[1]).min(m[2].min(m[3]))
    }

    /// The margin [rad] of block `blk`'s lane `lane` in the stall state `bits` at `a` (see
    /// [`Self::margin_held`]).
    pub fn lane_margin(&self, a: f64, bits: &[u8], blk: usize, lane: u8) -> f64 {
        let b = &self.blocks[blk];
        let m = lanes_margin::<f64x4>(self, (), b, f64x4::splat(a), bits[blk], None);
        m.to_array()[usize::from(lane)]
    }

    /// [`Self::sums`] with the stall state held at `bits`, with the lanes set in `flip`
    /// (per block) flipped.
    pub fn sums_held(&self, a: f64, bits: &[u8], flip: Option<&[u8]>) -> StripSums {
        dispatch!(|isa: L| self.sums_by::<L>(isa, a, |i, _| {
            mask_of::<L>(isa, bits[i] ^ flip.map_or(0, |f| f[i]))
        }))
    }

    /// The leading-edge angle [rad] of block `blk`'s lane `lane` as (le0, le1): le0 + le1 a.
    pub fn leading_edge(&self, blk: usize, lane: u8) -> (f64, f64) {
        let b = &self.blocks[blk];
        (
            b.le0.to_array()[lane as usize],
            b.le1.to_array()[lane as usize],
        )
    }

    /// Lift and thrust [N] of each wing (right, left) at crank acceleration `a`, with the flap
    /// angles' cosines `cos_phi`: what [`StripModel::wing_loads`] gives, to rounding.
    pub fn forces(&self, a: f64, cos_phi: [f64; 2]) -> [(f64, f64); 2] {
        dispatch!(|isa: L| self.forces_pass::<L, false>(isa, a, cos_phi).1)
    }

    /// [`Self::sums`] and [`Self::forces`] at `a` in one pass over the blocks, bit for bit.
    pub fn sums_forces(&self, a: f64, cos_phi: [f64; 2]) -> (StripSums, [(f64, f64); 2]) {
        dispatch!(|isa: L| self.forces_pass::<L, true>(isa, a, cos_phi))
    }

    /// Both wings' (lift, thrust) at `a`, and with `SUMS` Q_aero and the air power in the same
    /// pass (zero without).
    #[inline(always)]
    fn forces_pass<L: Lane, const SUMS: bool>(
        &self,
        isa: L::Isa,
        a: f64,
        cos_phi: [f64; 2],
    ) -> (StripSums, [(f64, f64); 2]) {
        let av = L::of(isa, a);
        let (mut power, mut torque) = (L::of(isa, 0.0), L::of(isa, 0.0));
        let mut out = [(0.0, 0.0); 2];
        for (wing, blocks) in self.blocks.chunks(self.per_wing.max(1)).enumerate() {
            let (mut lift, mut thrust) = (L::of(isa, 0.0), L::of(isa, 0.0));
            for b in blocks {
                let b = b.lanes::<L>(isa);
                let att = attached(self, isa, b.le0 + b.le1 * av);
                let (dn, dfx) = forces(self, isa, &b, av, att);
                if SUMS {
                    power += b.p0 * dn + b.p1 * dfx;
                    torque += block_torque(&b, av, att);
                }
                lift += dn * b.cos_t + dfx * b.sin_t;
                thrust += dfx * b.cos_t - dn * b.sin_t;
            }
            out[wing] = (cos_phi[wing] * lane_sum(lift), lane_sum(thrust));
        }
        let sums = StripSums {
            torque: lane_sum(torque),
            power: lane_sum(power),
        };
        (sums, out)
    }

    /// Crank accelerations at which a strip changes its stall state (appended to `out`).
    pub fn breakpoints(&self, out: &mut Vec<f64>) {
        for b in &self.blocks {
            let (le0, le1) = (b.le0.to_array(), b.le1.to_array());
            for l in 0..LANES {
                if le1[l] != 0.0 {
                    for limit in [self.stall_min, self.stall_max] {
                        let a = (limit - le0[l]) / le1[l];
                        if a.is_finite() {
                            out.push(a);
                        }
                    }
                }
            }
        }
    }
}
