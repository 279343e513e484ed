//! [`super::chain`]'s right-hand side in AVX2 intrinsics: the same
//! operations on the same operands, four segments or masses a vector.
//!
//! The compiler vectorises the portable kernel's segment loop but not the
//! reading of the state's interleaved `[x, y, ẋ, ẏ]` blocks into arrays and
//! the writing back, which cost as much as the physics. Here the nodes stay
//! in the state's layout: a segment's `[Δx, Δy, Δẋ, Δẏ]` is one vector
//! difference of its two nodes, four of them are transposed into lanes for
//! eq. 2, and four masses' `[ẋ, ẏ, ẍ, ÿ]` are assembled from their node
//! vectors and the accelerations by half-swaps; beyond a multiple of four, a
//! last group of four overlaps the one before (fewer than four masses take
//! the portable formula). Every arithmetic operation is one of the
//! portable kernel's, so the bits are the same (tested there).

use std::arch::x86_64::*;

use super::chain::{pendulum, sin_cos, ChainBuffers};
use super::excitation::Excitation;
use super::model::Model;
use super::pendulum::attachment_at;

/// [`Model::derivatives_in`] with AVX2.
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[target_feature(enable = "avx2,fma")]
pub(super) unsafe fn derivatives(
    model: &Model,
    buf: &mut ChainBuffers,
    exc: &Excitation,
    t: f64,
    state: &[f64],
    dy: &mut [f64],
) {
    let n = model.layout.n;
    let (len, padded) = (ChainBuffers::len(n), (2 * n + 2).next_multiple_of(4));
    let (pend, second) = (4 * n, 4 * n + 2);
    let (state, dy) = (&state[..8 * n + 2], &mut dy[..8 * n + 2]);
    let (phi, omega) = (state[pend], state[pend + 1]);

    // Nodes in chain order, each [x, y, ẋ, ẏ]: B, fibre 1's masses, D, fibre 2's, C.
    let sin_phi = sin_cos(phi);
    let (d, d_rate) = attachment_at(model.p.d, sin_phi, omega);
    let [(b, b_rate), (c, c_rate)] = model.anchors(exc, t);
    let nodes = &mut buf.nodes[..4 * len];
    nodes[..4].copy_from_slice(&[b[0], b[1], b_rate[0], b_rate[1]]);
    nodes[4 * n + 4..4 * n + 8].copy_from_slice(&[d[0], d[1], d_rate[0], d_rate[1]]);
    // SAFETY: AVX2 and FMA, as this function requires.
    unsafe { copy_masses(state, nodes, n) };
    nodes[8 * n + 8..8 * n + 12].copy_from_slice(&[c[0], c[1], c_rate[0], c_rate[1]]);
    let nodes = &buf.nodes[..4 * len];
    let (taut, px, py) = (&buf.taut[..padded], &mut buf.px[..padded], &mut buf.py[..padded]);
    let elongation = &mut buf.elongation[..padded];
    let lanes = &mut buf.lanes[..6 * padded];

    let law = model.segment;
    // SAFETY: the loads read nodes 4i..=4i+4 of the `len = padded + 1`
    // nodes and lanes 4i..4i+4 of `on`; the stores write lanes 4i..4i+4 of
    // `px`, `py` and `elongation`, all `padded` long, for 4i < padded.
    unsafe {
        let (rest, k, b) = (_mm256_set1_pd(law.rest), _mm256_set1_pd(law.k), _mm256_set1_pd(law.b));
        let (zero, one) = (_mm256_setzero_pd(), _mm256_set1_pd(1.0));
        // Halves [x, y] (h = 0) and [ẋ, ẏ] (h = 2) of node k.
        let half = |k: usize, h: usize| _mm_loadu_pd(nodes.as_ptr().add(4 * k + h));
        // Lanes [a_s, .., a_s+3] and [a_s+1, .., a_s+4] of the nodes s..=s + 4
        // for both components of half h, and their differences: two 128-bit
        // inserts and two unpacks a pair, no lane-crossing shuffle (which
        // costs three times as much on some CPUs).
        let differences = |s: usize, h: usize| {
            let pair = |i: usize, j: usize| {
                _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(half(i, h)), half(j, h))
            };
            let (even, odd, next) = (pair(s, s + 2), pair(s + 1, s + 3), pair(s + 2, s + 4));
            let (x0, y0) = (_mm256_unpacklo_pd(even, odd), _mm256_unpackhi_pd(even, odd));
            let (x1, y1) = (_mm256_unpacklo_pd(odd, next), _mm256_unpackhi_pd(odd, next));
            (_mm256_sub_pd(x1, x0), _mm256_sub_pd(y1, y0))
        };
        // Two passes over the groups. The first takes each segment's
        // differences and its length and inverse length (the square root
        // and the division, on the one divider), the second the rest of eq.
        // 2. In one pass, the operations waiting for a group's division
        // fill the scheduler and the next group's square root starts only
        // when they have gone, so the divider idles; apart, the divider
        // runs back to back and the second pass finds its inputs ready.
        let lanes = lanes.as_mut_ptr();
        let lane = |array: usize, s: usize| lanes.add(array * padded + s);
        for group in 0..padded / 4 {
            let s = 4 * group;
            let ((rx, ry), (rvx, rvy)) = (differences(s, 0), differences(s, 2));
            let length =
                _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(rx, rx), _mm256_mul_pd(ry, ry)));
            let inv = _mm256_div_pd(one, length);
            for (array, v) in [rx, ry, rvx, rvy, length, inv].into_iter().enumerate() {
                _mm256_storeu_pd(lane(array, s), v);
            }
        }
        // The second pass, for clamped or unclamped forces (a compile-time
        // choice: without the clamp, `cut` is all zeros and drops out).
        let mut rest_of_law = |clamped: bool| {
            for group in 0..padded / 4 {
                let s = 4 * group;
                let [rx, ry, rvx, rvy, length, inv] =
                    [0, 1, 2, 3, 4, 5].map(|a| _mm256_loadu_pd(lane(a, s)));
                let (ux, uy) = (_mm256_mul_pd(rx, inv), _mm256_mul_pd(ry, inv));
                let rate = _mm256_add_pd(_mm256_mul_pd(ux, rvx), _mm256_mul_pd(uy, rvy));
                let stretch = _mm256_sub_pd(length, rest);
                _mm256_storeu_pd(elongation.as_mut_ptr().add(s), stretch);
                let force = _mm256_add_pd(_mm256_mul_pd(stretch, k), _mm256_mul_pd(rate, b));
                // The branches as masks (ChainBuffers::set_branches).
                let mut carried = _mm256_loadu_pd(taut.as_ptr().add(s));
                if clamped {
                    let cut = _mm256_cmp_pd::<_CMP_LE_OQ>(force, zero);
                    carried = _mm256_andnot_pd(cut, carried);
                }
                let tension = _mm256_and_pd(carried, force);
                _mm256_storeu_pd(px.as_mut_ptr().add(s), _mm256_mul_pd(tension, ux));
                _mm256_storeu_pd(py.as_mut_ptr().add(s), _mm256_mul_pd(tension, uy));
            }
        };
        if law.clamp {
            rest_of_law(true);
        } else {
            rest_of_law(false);
        }
    }

    let (inv_m, g) = (model.inv_mass, model.p.g);
    for (first, from) in [(1, 0), (n + 2, second)] {
        let out = &mut dy[from..from + 4 * n];
        // Groups of four masses from the first; where n is not a multiple of
        // four, one more group ends at the last mass and recomputes a few
        // masses of the one before it (the same operations on the same
        // operands: the same bits). Only n < 4 takes the scalar formula.
        let whole = if n >= 4 { n } else { 0 };
        let last = (n % 4 != 0 && n >= 4).then_some(n - 4);
        // SAFETY: for each start i, i + 4 <= whole <= n: the loads read pulls
        // first + i − 1 ..= first + i + 3 <= 2n + 4 <= padded and nodes
        // first + i .. first + i + 4 <= 2n + 2 < len; the stores write
        // out[4i..4i + 16] of the 4n entries.
        unsafe {
            let (inv_m, g) = (_mm256_set1_pd(inv_m), _mm256_set1_pd(g));
            for i in (0..n / 4).map(|group| 4 * group).chain(last) {
                let k = first + i;
                let pull = |p: &[f64], k: usize| _mm256_loadu_pd(p.as_ptr().add(k));
                let ax = _mm256_mul_pd(_mm256_sub_pd(pull(px, k), pull(px, k - 1)), inv_m);
                let ay = _mm256_sub_pd(
                    _mm256_mul_pd(_mm256_sub_pd(pull(py, k), pull(py, k - 1)), inv_m),
                    g,
                );
                // [ẍ, ÿ] of masses 0 and 2 (lo), of 1 and 3 (hi).
                let (lo, hi) = (_mm256_unpacklo_pd(ax, ay), _mm256_unpackhi_pd(ax, ay));
                let o = out.as_mut_ptr().add(4 * i);
                // [ẋ, ẏ] of a mass as the upper half of its node, [ẍ, ÿ]
                // after it: 128-bit stores, no lane-crossing shuffle.
                let accelerations = [
                    _mm256_castpd256_pd128(lo),
                    _mm256_castpd256_pd128(hi),
                    _mm256_extractf128_pd::<1>(lo),
                    _mm256_extractf128_pd::<1>(hi),
                ];
                for (j, a) in accelerations.into_iter().enumerate() {
                    _mm_storeu_pd(o.add(4 * j), _mm_loadu_pd(nodes.as_ptr().add(4 * (k + j) + 2)));
                    _mm_storeu_pd(o.add(4 * j + 2), a);
                }
            }
        }
        if whole < n {
            let (px, py) = (&px[first + whole - 1..first + n], &py[first + whole - 1..first + n]);
            let rest = out[4 * whole..].chunks_exact_mut(4);
            for (i, (out, node)) in
                rest.zip(nodes[4 * (first + whole)..].chunks_exact(4)).enumerate()
            {
                let (ax, ay) = (px[i + 1] - px[i], py[i + 1] - py[i]);
                out.copy_from_slice(&[node[2], node[3], ax * inv_m, ay * inv_m - g]);
            }
        }
    }
    pendulum(model, sin_phi.0, omega, d, buf, dy);
}

/// The masses of both fibres from the state (`[0, 4n)` and `[4n + 2,
/// 8n + 2)`) to nodes `1..=n` and `n + 2..=2n + 1`: one vector move a mass,
/// both fibres in one loop (which keeps the compiler from calling `memcpy`,
/// whose `rep movsb` would cost more instructions than the moves).
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn copy_masses(state: &[f64], nodes: &mut [f64], n: usize) {
    let (from, to) = (&state[..8 * n + 2], &mut nodes[..8 * n + 8]);
    // SAFETY: for i < n, lanes 4i..4i + 4 and 4n + 2 + 4i.. of the 8n + 2
    // states, lanes 4 + 4i.. and 4n + 8 + 4i.. of the 8n + 8 nodes.
    unsafe {
        for i in (0..n).map(|i| 4 * i) {
            let (one, two) = (from.as_ptr().add(i), from.as_ptr().add(4 * n + 2 + i));
            _mm256_storeu_pd(to.as_mut_ptr().add(4 + i), _mm256_loadu_pd(one));
            _mm256_storeu_pd(to.as_mut_ptr().add(4 * n + 8 + i), _mm256_loadu_pd(two));
        }
    }
}
