//! [`BorderedPair::solve`]'s passes away from the chains' ends in AVX2 and
//! FMA intrinsics: the portable windows' operations on the same operands,
//! each lane pair one `__m128d`.
//!
//! The compiler keeps the portable window in registers but spreads its six
//! lane pairs over `ymm` halves with lane shuffles on the chain from row to
//! row (and moves them through general registers around the interchanges).
//! Here each row is one vector: `x − m·cur` is `_mm_fnmadd_pd(m, cur, x)`,
//! the single rounding of the portable `(−m).mul_add(cur, x)`, and `cur ·
//! 1/U_jj` one `_mm_mul_pd`; an interchange is a lane shuffle of two rows
//! (through memory, as it once went, the vector load after its scalar
//! stores missed store-to-load forwarding and stalled the pass). The bits
//! are the portable version's (tested in the parent module).

use std::arch::x86_64::*;

use super::{interchange, BorderedPair, KV, LD};

/// The lane pair at `v`.
#[inline(always)]
fn load(v: &[f64; 2]) -> __m128d {
    // SAFETY: `v` is two readable f64 (unaligned loads allowed; SSE2 is in
    // every x86-64 CPU).
    unsafe { _mm_loadu_pd(v.as_ptr()) }
}

/// `v` into the lane pair `to`.
#[inline(always)]
fn store(to: &mut [f64; 2], v: __m128d) {
    // SAFETY: `to` is two writable f64.
    unsafe { _mm_storeu_pd(to.as_mut_ptr(), v) }
}

/// `v` into the lane pairs `to`, in order.
#[inline(always)]
fn store_rows<const N: usize>(to: &mut [[f64; 2]], v: [__m128d; N]) {
    for (to, v) in to[..N].iter_mut().zip(v) {
        store(to, v);
    }
}

/// Lane `l` of `a` and of `b` interchanged, in registers (through memory,
/// the narrower stores of a swap stall the wider load that follows).
#[inline(always)]
fn swap_lane(a: &mut __m128d, b: &mut __m128d, l: usize) {
    // SAFETY: SSE2 register operations (every x86-64 CPU).
    let (b0_a1, a0_b1) =
        unsafe { (_mm_shuffle_pd::<0b10>(*b, *a), _mm_shuffle_pd::<0b10>(*a, *b)) };
    (*a, *b) = if l == 0 { (b0_a1, a0_b1) } else { (a0_b1, b0_a1) };
}

/// [`BorderedPair::forward_window`] with AVX2.
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn forward_window(s: &BorderedPair, b: &mut [[f64; 2]]) -> usize {
    let (m, a) = (s.m, &s.data[..]);
    let b = &mut b[..=m];
    let (mut cur, mut x0, mut x1, mut x2) = (load(&b[0]), load(&b[1]), load(&b[2]), load(&b[3]));
    let mut j = 0;
    while j + 3 < m {
        interchange(s.pivots[j], &mut cur, [&mut x0, &mut x1, &mut x2], swap_lane);
        let col = j * LD + KV;
        let mult: &[[f64; 2]; 3] = a[col + 1..col + 4].try_into().unwrap();
        store(&mut b[j], cur);
        let (m0, m1, m2) = (load(&mult[0]), load(&mult[1]), load(&mult[2]));
        // SAFETY: register operations, on a CPU with FMA as this function
        // requires. (Rust 1.87 made them safe where the feature is enabled;
        // the block is for older ones.)
        #[allow(unused_unsafe)]
        unsafe {
            (x0, x1, x2) = (
                _mm_fnmadd_pd(m0, cur, x0),
                _mm_fnmadd_pd(m1, cur, x1),
                _mm_fnmadd_pd(m2, cur, x2),
            );
        }
        (cur, x0, x1, x2) = (x0, x1, x2, load(&b[j + 4]));
        j += 1;
    }
    store_rows(&mut b[j..j + 4], [cur, x0, x1, x2]);
    j
}

/// [`BorderedPair::back_window`] with AVX2.
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn back_window(s: &BorderedPair, b: &mut [[f64; 2]]) -> usize {
    let (m, a) = (s.m, &s.data[..]);
    let b = &mut b[..=m];
    let mut j = m;
    let mut cur = load(&b[j]);
    let [mut x0, mut x1, mut x2, mut x3, mut x4, mut x5] = [
        load(&b[j - 6]),
        load(&b[j - 5]),
        load(&b[j - 4]),
        load(&b[j - 3]),
        load(&b[j - 2]),
        load(&b[j - 1]),
    ];
    while j > KV {
        let col = j * LD + KV;
        let u: &[[f64; 2]; 6] = a[col - 6..col].try_into().unwrap();
        let inv = load(&s.inv_diag[j]);
        let u = [load(&u[0]), load(&u[1]), load(&u[2]), load(&u[3]), load(&u[4]), load(&u[5])];
        // SAFETY: register operations, on a CPU with AVX2 and FMA as this
        // function requires (safe where the feature is enabled from Rust
        // 1.87 on; the block is for older ones).
        #[allow(unused_unsafe)]
        unsafe {
            store(&mut b[j], _mm_mul_pd(cur, inv));
            (x0, x1, x2, x3, x4, x5) = (
                _mm_fnmadd_pd(u[0], cur, x0),
                _mm_fnmadd_pd(u[1], cur, x1),
                _mm_fnmadd_pd(u[2], cur, x2),
                _mm_fnmadd_pd(u[3], cur, x3),
                _mm_fnmadd_pd(u[4], cur, x4),
                _mm_fnmadd_pd(u[5], cur, x5),
            );
        }
        (cur, x5, x4, x3, x2, x1, x0) = (x5, x4, x3, x2, x1, x0, load(&b[j - 7]));
        j -= 1;
    }
    store(&mut b[j], cur);
    store_rows(&mut b[j - 6..j], [x0, x1, x2, x3, x4, x5]);
    j
}
