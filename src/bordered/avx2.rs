//! [`BorderedPair::solve`]'s passes away from the chains' ends in AVX2 and
//! FMA intrinsics: the portable windows' operations on the same operands,
//! each lane pair one `__m128d`.
//!
//! The compiler keeps the portable window in registers but spreads its six
//! lane pairs over `ymm` halves with lane shuffles on the chain from row to
//! row (and moves them through general registers around the interchanges).
//! Here each row is one vector: `x − m·cur` is `_mm_fnmadd_pd(m, cur, x)`,
//! the single rounding of the portable `(−m).mul_add(cur, x)`, and `cur ·
//! 1/U_jj` one `_mm_mul_pd`; the rare interchanges go through memory. The
//! bits are the portable version's (tested in the parent module).

use std::arch::x86_64::*;

use super::{swap_lanes, BorderedPair, KV, LD};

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

/// [`BorderedPair::forward_window`] with AVX2 (callers check the CPU has
/// AVX2 and FMA).
#[target_feature(enable = "avx2,fma")]
pub(super) fn forward_window(s: &BorderedPair, b: &mut [[f64; 2]]) -> usize {
    let (m, a) = (s.m, &s.data[..]);
    let b = &mut b[..=m];
    let (mut cur, mut x0, mut x1, mut x2) = (load(&b[0]), load(&b[1]), load(&b[2]), load(&b[3]));
    let mut j = 0;
    while j + 3 < m {
        if s.pivots[j] != [0, 0] {
            let w: &mut [[f64; 2]; 4] = (&mut b[j..j + 4]).try_into().unwrap();
            store_rows(w, [cur, x0, x1, x2]);
            swap_lanes(w, s.pivots[j]);
            (cur, x0, x1, x2) = (load(&w[0]), load(&w[1]), load(&w[2]), load(&w[3]));
        }
        let col = j * LD + KV;
        let mult: &[[f64; 2]; 3] = a[col + 1..col + 4].try_into().unwrap();
        store(&mut b[j], cur);
        (cur, x0, x1, x2) = (
            _mm_fnmadd_pd(load(&mult[0]), cur, x0),
            _mm_fnmadd_pd(load(&mult[1]), cur, x1),
            _mm_fnmadd_pd(load(&mult[2]), cur, x2),
            load(&b[j + 4]),
        );
        j += 1;
    }
    store_rows(&mut b[j..j + 4], [cur, x0, x1, x2]);
    j
}

/// [`BorderedPair::back_window`] with AVX2 (callers check the CPU has AVX2
/// and FMA).
#[target_feature(enable = "avx2,fma")]
pub(super) fn back_window(s: &BorderedPair, b: &mut [[f64; 2]]) -> usize {
    let (m, a) = (s.m, &s.data[..]);
    let b = &mut b[..=m];
    let mut j = m;
    let mut cur = load(&b[j]);
    let mut x: [__m128d; 6] = std::array::from_fn(|i| load(&b[j - 6 + i]));
    while j > KV {
        let col = j * LD + KV;
        let u: &[[f64; 2]; 6] = a[col - 6..col].try_into().unwrap();
        store(&mut b[j], _mm_mul_pd(cur, load(&s.inv_diag[j])));
        let y: [__m128d; 6] = std::array::from_fn(|i| _mm_fnmadd_pd(load(&u[i]), cur, x[i]));
        cur = y[5];
        x = [load(&b[j - 7]), y[0], y[1], y[2], y[3], y[4]];
        j -= 1;
    }
    store(&mut b[j], cur);
    store_rows(&mut b[j - 6..j], x);
    j
}
