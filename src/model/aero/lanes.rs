//! Four f64 lanes for the strip blocks, in two instruction sets chosen at run time: two SSE2
//! registers per `wide::f64x4` (the x86-64 baseline every host has) or one AVX register
//! ([`Avx`], through `pulp`'s safe feature token, where the CPU has x86-64-v3). Both evaluate
//! the same IEEE operations per lane (no fused multiply-add), so they give the same bits;
//! tests/lanes.rs checks that on whole runs.
//!
//! [`Lane`] is what the block code is generic over; `dispatch!` runs a generic body with the
//! best lane type (and only the baseline's on other targets, or with `--cfg
//! flapping_wing_portable`). Comparisons give masks: lanes with all bits set (true) or clear
//! (false); `select` and `&` work on those. Caveat: valgrind 3.19 does not know every AVX
//! instruction (it stops at `vmovq xmm, xmm`); scripts/memcheck.sh and scripts/bench.sh run
//! these lanes under it, so a change that makes the compiler emit one fails there.

use std::ops::{Add, AddAssign, BitAnd, Div, Mul, Neg, Sub};
use std::sync::atomic::{AtomicBool, Ordering};

#[cfg(all(target_arch = "x86_64", not(flapping_wing_portable)))]
pub(super) use avx::{avx, Avx};
use wide::f64x4;

/// Four f64 lanes in one instruction set, with the operations the strip blocks use.
pub(super) trait Lane:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + AddAssign
    + BitAnd<Output = Self>
{
    /// The token that proves the instruction set is there (`()` for the baseline).
    type Isa: Copy;
    /// All lanes `x`.
    fn of(isa: Self::Isa, x: f64) -> Self;
    /// From the storage type.
    fn load(isa: Self::Isa, v: f64x4) -> Self;
    /// To the storage type.
    fn store(self) -> f64x4;
    /// Lane-wise square root.
    fn sqrt(self) -> Self;
    /// Lane-wise minimum; where `o` is NaN, `self` (`wide`'s rule).
    fn min(self, o: Self) -> Self;
    /// Masks of `self >= o`, `<=`, `<` (false where either is NaN).
    fn simd_ge(self, o: Self) -> Self;
    fn simd_le(self, o: Self) -> Self;
    fn simd_lt(self, o: Self) -> Self;
    /// Per lane of the mask `self`: `t` where set, else `f`.
    fn select(self, t: Self, f: Self) -> Self;
    /// Bit l set where lane l of the mask is set.
    fn to_bitmask(self) -> u32;
    /// The lanes.
    fn to_array(self) -> [f64; 4] {
        self.store().to_array()
    }
}

impl Lane for f64x4 {
    type Isa = ();
    #[inline(always)]
    fn of(_: (), x: f64) -> Self {
        f64x4::splat(x)
    }
    #[inline(always)]
    fn load(_: (), v: f64x4) -> Self {
        v
    }
    #[inline(always)]
    fn store(self) -> f64x4 {
        self
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64x4::sqrt(self)
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        f64x4::min(self, o)
    }
    #[inline(always)]
    fn simd_ge(self, o: Self) -> Self {
        f64x4::simd_ge(self, o)
    }
    #[inline(always)]
    fn simd_le(self, o: Self) -> Self {
        f64x4::simd_le(self, o)
    }
    #[inline(always)]
    fn simd_lt(self, o: Self) -> Self {
        f64x4::simd_lt(self, o)
    }
    #[inline(always)]
    fn select(self, t: Self, f: Self) -> Self {
        f64x4::select(self, t, f)
    }
    #[inline(always)]
    fn to_bitmask(self) -> u32 {
        f64x4::to_bitmask(self)
    }
}

/// Whether the AVX lanes may be used (where the CPU has them); see [`use_avx`].
static AVX_ALLOWED: AtomicBool = AtomicBool::new(true);

/// Allows (the default) or forbids the AVX lanes for the whole process, so that the
/// baseline's results can be compared with them; both give the same bits.
pub fn use_avx(allowed: bool) {
    AVX_ALLOWED.store(allowed, Ordering::Relaxed);
}

/// Whether the strip blocks compute in AVX lanes now.
pub fn avx_in_use() -> bool {
    #[cfg(all(target_arch = "x86_64", not(flapping_wing_portable)))]
    return avx().is_some();
    #[cfg(not(all(target_arch = "x86_64", not(flapping_wing_portable))))]
    false
}

/// Runs `$body` (an expression generic over the lane type `$lane`, with `$isa: $lane::Isa`
/// in scope) with AVX lanes where [`avx`] allows, else with the baseline's.
#[cfg(all(target_arch = "x86_64", not(flapping_wing_portable)))]
macro_rules! dispatch {
    (|$isa:ident: $lane:ident| $body:expr) => {
        match super::lanes::avx() {
            Some(v3) => v3.vectorize(
                #[inline(always)]
                || {
                    type $lane = super::lanes::Avx;
                    let $isa = v3;
                    $body
                },
            ),
            None => {
                type $lane = wide::f64x4;
                let $isa = ();
                $body
            }
        }
    };
}
/// Runs `$body` with the baseline's lanes (no AVX lanes on this target).
#[cfg(not(all(target_arch = "x86_64", not(flapping_wing_portable))))]
macro_rules! dispatch {
    (|$isa:ident: $lane:ident| $body:expr) => {{
        type $lane = wide::f64x4;
        let $isa = ();
        $body
    }};
}
pub(super) use dispatch;

/// The AVX lanes (x86-64 only).
#[cfg(all(target_arch = "x86_64", not(flapping_wing_portable)))]
mod avx {
    use std::ops::{Add, AddAssign, BitAnd, Div, Mul, Neg, Sub};
    use std::sync::atomic::Ordering;
    use std::sync::OnceLock;

    use pulp::x86::V3;
    use wide::f64x4;

    use super::{Lane, AVX_ALLOWED};

    /// Four f64 lanes in one AVX register, with the token of the x86-64-v3 instruction set.
    #[derive(Debug, Clone, Copy)]
    pub(in crate::model::aero) struct Avx(pulp::f64x4, V3);

    impl Avx {
        #[inline(always)]
        fn with(self, v: pulp::f64x4) -> Self {
            Self(v, self.1)
        }
        #[inline(always)]
        fn mask(self, m: pulp::m64x4) -> Self {
            self.with(bytemuck::cast(m))
        }
    }

    macro_rules! avx_binop {
        ($trait:ident, $method:ident, $op:ident) => {
            impl $trait for Avx {
                type Output = Self;
                #[inline(always)]
                fn $method(self, o: Self) -> Self {
                    self.with(self.1.$op(self.0, o.0))
                }
            }
        };
    }
    avx_binop!(Add, add, add_f64x4);
    avx_binop!(Sub, sub, sub_f64x4);
    avx_binop!(Mul, mul, mul_f64x4);
    avx_binop!(Div, div, div_f64x4);
    avx_binop!(BitAnd, bitand, and_f64x4);

    impl Neg for Avx {
        type Output = Self;
        /// Flips the sign bit, as `wide` does.
        #[inline(always)]
        fn neg(self) -> Self {
            self.with(self.1.xor_f64x4(self.0, self.1.splat_f64x4(-0.0)))
        }
    }

    impl AddAssign for Avx {
        #[inline(always)]
        fn add_assign(&mut self, o: Self) {
            *self = *self + o;
        }
    }

    impl Lane for Avx {
        type Isa = V3;
        #[inline(always)]
        fn of(isa: V3, x: f64) -> Self {
            Self(isa.splat_f64x4(x), isa)
        }
        #[inline(always)]
        fn load(isa: V3, v: f64x4) -> Self {
            Self(bytemuck::cast(v), isa)
        }
        #[inline(always)]
        fn store(self) -> f64x4 {
            bytemuck::cast(self.0)
        }
        #[inline(always)]
        fn sqrt(self) -> Self {
            self.with(self.1.sqrt_f64x4(self.0))
        }
        #[inline(always)]
        fn min(self, o: Self) -> Self {
            // wide: where o is NaN self, else min_pd(self, o) = (self < o ? self : o).
            let less = self.1.cmp_lt_f64x4(self.0, o.0);
            let m = self.1.select_f64x4(less, self.0, o.0);
            let nan = self.1.is_nan_f64x4(o.0);
            self.with(self.1.select_f64x4(nan, self.0, m))
        }
        #[inline(always)]
        fn simd_ge(self, o: Self) -> Self {
            self.mask(self.1.cmp_ge_f64x4(self.0, o.0))
        }
        #[inline(always)]
        fn simd_le(self, o: Self) -> Self {
            self.mask(self.1.cmp_le_f64x4(self.0, o.0))
        }
        #[inline(always)]
        fn simd_lt(self, o: Self) -> Self {
            self.mask(self.1.cmp_lt_f64x4(self.0, o.0))
        }
        #[inline(always)]
        fn select(self, t: Self, f: Self) -> Self {
            self.with(self.1.select_f64x4(bytemuck::cast(self.0), t.0, f.0))
        }
        #[inline(always)]
        fn to_bitmask(self) -> u32 {
            self.1.avx._mm256_movemask_pd(bytemuck::cast(self.0)) as u32
        }
    }

    /// The x86-64-v3 token where the CPU has it and it is allowed.
    #[inline(always)]
    pub(in crate::model::aero) fn avx() -> Option<V3> {
        static DETECTED: OnceLock<Option<V3>> = OnceLock::new();
        if AVX_ALLOWED.load(Ordering::Relaxed) {
            *DETECTED.get_or_init(V3::try_new)
        } else {
            None
        }
    }
}
