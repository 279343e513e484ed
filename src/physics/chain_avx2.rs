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
    let lanes = &mut buf.lanes[..4 * padded];

    let law = model.segment;
    // SAFETY: the loads read nodes 4i..=4i+4 of the `len = padded + 1`
    // nodes and lanes 4i..4i+4 of `taut`; the stores and loads of lanes
    // 4i..4i+4 of `px`, `py`, `elongation` and the four arrays of `lanes`
    // stay in their `padded` lanes, for 4i < padded.
    unsafe {
        let (rest, k, b) = (_mm256_set1_pd(law.rest), _mm256_set1_pd(law.k), _mm256_set1_pd(law.b));
        let (zero, one) = (_mm256_setzero_pd(), _mm256_set1_pd(1.0));
        let node = |k: usize| _mm256_loadu_pd(nodes.as_ptr().add(4 * k));
        // [Δx], [Δy], [Δẋ], [Δẏ] of the segments s..s + 4: four vector
        // differences of nodes, transposed into lanes.
        let differences = |s: usize| {
            let from = node(s);
            let to = [node(s + 1), node(s + 2), node(s + 3), node(s + 4)];
            transpose([
                _mm256_sub_pd(to[0], from),
                _mm256_sub_pd(to[1], to[0]),
                _mm256_sub_pd(to[2], to[1]),
                _mm256_sub_pd(to[3], to[2]),
            ])
        };
        // Two passes over the groups. The first takes each segment's
        // differences, length, elongation and unit vector (the square root
        // and the division, on the one divider), the second the rest of eq.
        // 2. In one pass, the operations waiting for a group's division
        // fill the scheduler and the next group's square root starts only
        // when they have gone, so the divider idles; apart, the divider
        // runs back to back and the second pass finds its inputs ready.
        let lanes = lanes.as_mut_ptr();
        let lane = |array: usize, s: usize| lanes.add(array * padded + s);
        for group in 0..padded / 4 {
            let s = 4 * group;
            let [rx, ry, rvx, rvy] = differences(s);
            let length =
                _mm256_sqrt_pd(_mm256_add_pd(_mm256_mul_pd(rx, rx), _mm256_mul_pd(ry, ry)));
            let inv = _mm256_div_pd(one, length);
            let (ux, uy) = (_mm256_mul_pd(rx, inv), _mm256_mul_pd(ry, inv));
            for (array, v) in [ux, uy, rvx, rvy].into_iter().enumerate() {
                _mm256_storeu_pd(lane(array, s), v);
            }
            _mm256_storeu_pd(elongation.as_mut_ptr().add(s), _mm256_sub_pd(length, rest));
        }
        // The second pass, for clamped or unclamped forces (a compile-time
        // choice: without the clamp, `cut` is all zeros and drops out).
        let mut rest_of_law = |clamped: bool| {
            for group in 0..padded / 4 {
                let s = 4 * group;
                let [ux, uy, rvx, rvy] = [0, 1, 2, 3].map(|a| _mm256_loadu_pd(lane(a, s)));
                let rate = _mm256_add_pd(_mm256_mul_pd(ux, rvx), _mm256_mul_pd(uy, rvy));
                let stretch = _mm256_loadu_pd(elongation.as_ptr().add(s));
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
        let last = (n % 4 != 0 && n >= 4).then(|| n - 4);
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
                let node = |j: usize| _mm256_loadu_pd(nodes.as_ptr().add(4 * (k + j)));
                let o = out.as_mut_ptr().add(4 * i);
                // [ẋ, ẏ] is the upper half of a node vector: masses 0 and 1
                // by half-swaps, 2 and 3 by replacing the lower half of
                // theirs (one lane-crossing shuffle fewer each).
                let velocity = |j: usize| _mm_loadu_pd(nodes.as_ptr().add(4 * (k + j) + 2));
                _mm256_storeu_pd(o, _mm256_permute2f128_pd::<0x21>(node(0), lo));
                _mm256_storeu_pd(o.add(4), _mm256_permute2f128_pd::<0x21>(node(1), hi));
                _mm256_storeu_pd(o.add(8), _mm256_insertf128_pd::<0>(lo, velocity(2)));
                _mm256_storeu_pd(o.add(12), _mm256_insertf128_pd::<0>(hi, velocity(3)));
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
        let mut copy = |i: usize| {
            let (one, two) = (from.as_ptr().add(i), from.as_ptr().add(4 * n + 2 + i));
            _mm256_storeu_pd(to.as_mut_ptr().add(4 + i), _mm256_loadu_pd(one));
            _mm256_storeu_pd(to.as_mut_ptr().add(4 * n + 8 + i), _mm256_loadu_pd(two));
        };
        // Two masses a turn (half the loop's counting).
        for i in (0..n / 2).map(|i| 8 * i) {
            copy(i);
            copy(i + 4);
        }
        if n % 2 == 1 {
            copy(4 * n - 4);
        }
    }
}

/// The 4×4 transpose: lane `j` of result `i` is lane `i` of `rows[j]`; the
/// lower-half pairs by inserts, the upper by lane-crossing shuffles (which
/// cost several times an insert on some CPUs).
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[inline]
#[target_feature(enable = "avx2,fma")]
unsafe fn transpose(rows: [__m256d; 4]) -> [__m256d; 4] {
    // SAFETY: register operations only, on a CPU with AVX2. (Rust 1.87 made
    // them safe where the feature is enabled; the block is for older ones.)
    #[allow(unused_unsafe)]
    unsafe {
        let (t0, t1) = (_mm256_unpacklo_pd(rows[0], rows[1]), _mm256_unpackhi_pd(rows[0], rows[1]));
        let (t2, t3) = (_mm256_unpacklo_pd(rows[2], rows[3]), _mm256_unpackhi_pd(rows[2], rows[3]));
        [
            _mm256_insertf128_pd::<1>(t0, _mm256_castpd256_pd128(t2)),
            _mm256_insertf128_pd::<1>(t1, _mm256_castpd256_pd128(t3)),
            _mm256_permute2f128_pd::<0x31>(t0, t2),
            _mm256_permute2f128_pd::<0x31>(t1, t3),
        ]
    }
}
