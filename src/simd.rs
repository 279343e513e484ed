//! Runtime choice of the instruction set for the hot loops.
//!
//! The library is built for the baseline of its target (x86-64: SSE2, two
//! `f64` lanes). A function written with [`multiversion!`] is compiled twice,
//! as written and with AVX2 and FMA enabled (four lanes, fused multiply-add
//! instructions), and each call takes the AVX2 version when the CPU has both
//! (every AVX2 CPU of Intel and AMD has FMA too). The loops are written
//! element by element and Rust never fuses a multiply and an add on its own,
//! so both versions perform the same IEEE operations: where the code asks
//! for a fused multiply-add ([`f64::mul_add`], `_mm256_fmadd_pd`), it is
//! correctly rounded in both, an instruction in the AVX2 version and the
//! libm's `fma` (hardware where the CPU has it, else exact software) in the
//! baseline. Both return identical bits; the AVX2 one needs fewer
//! instructions.
//!
//! `FIBRE_PENDULUM_SIMD=portable` in the environment (read at the first call)
//! keeps the baseline version on any CPU: the tests compare the two.
//! Why by hand: std's cached `is_x86_feature_detected!` and
//! `#[target_feature]` are the whole mechanism; a crate for it (multiversion)
//! would add proc-macro dependencies to the build for these few lines.

use std::sync::atomic::{AtomicU8, Ordering};

/// The versions that run: 0 not yet decided, 1 baseline, 2 AVX2 with FMA.
static CHOICE: AtomicU8 = AtomicU8::new(0);

/// Whether the AVX2 (and FMA) versions run (see the module documentation).
#[inline(always)]
pub fn avx2() -> bool {
    match CHOICE.load(Ordering::Relaxed) {
        0 => choose(),
        choice => choice == 2,
    }
}

/// The first call's decision of [`avx2`].
#[cold]
#[inline(never)]
fn choose() -> bool {
    let portable = std::env::var("FIBRE_PENDULUM_SIMD").is_ok_and(|v| v == "portable");
    let chosen = !portable && has_avx2();
    CHOICE.store(if chosen { 2 } else { 1 }, Ordering::Relaxed);
    chosen
}

/// Runs `f` once with each version this CPU has (the baseline, then AVX2):
/// for tests that compare them. Calls on other threads meanwhile take either
/// version, which return the same bits.
#[cfg(test)]
pub(crate) fn with_each_version(mut f: impl FnMut()) {
    let before = CHOICE.load(Ordering::Relaxed);
    CHOICE.store(1, Ordering::Relaxed);
    f();
    if has_avx2() {
        CHOICE.store(2, Ordering::Relaxed);
        f();
    }
    CHOICE.store(before, Ordering::Relaxed);
}

#[cfg(target_arch = "x86_64")]
fn has_avx2() -> bool {
    std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
}

#[cfg(not(target_arch = "x86_64"))]
fn has_avx2() -> bool {
    false
}

/// Defines a function compiled for the baseline and, on x86-64, for AVX2 and FMA,
/// dispatching on [`avx2`]. Parameters are plain `name: Type`; generic
/// parameters take one bound each.
macro_rules! multiversion {
    (
        $(#[$meta:meta])*
        $vis:vis fn $name:ident $(<$($g:ident: $bound:path),*>)?
            ($($arg:ident: $ty:ty),* $(,)?) $(-> $ret:ty)?
        $body:block
    ) => {
        $(#[$meta])*
        #[inline]
        $vis fn $name $(<$($g: $bound),*>)? ($($arg: $ty),*) $(-> $ret)? {
            #[inline(always)]
            fn baseline $(<$($g: $bound),*>)? ($($arg: $ty),*) $(-> $ret)? $body

            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2,fma")]
            unsafe fn with_avx2 $(<$($g: $bound),*>)? ($($arg: $ty),*) $(-> $ret)? {
                baseline($($arg),*)
            }

            #[cfg(target_arch = "x86_64")]
            if $crate::simd::avx2() {
                // SAFETY: `avx2()` is true only where the CPU supports AVX2 and FMA.
                return unsafe { with_avx2($($arg),*) };
            }
            baseline($($arg),*)
        }
    };
}
pub(crate) use multiversion;
