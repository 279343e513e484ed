//! The right-hand side of [`Model`] as vector loops: both fibres as one chain
//! of nodes in structure-of-arrays form, every segment's law in one pass.
//!
//! Chain order runs from anchor B through fibre 1's masses `n..1`, the
//! attachment D and fibre 2's masses `1..n` to anchor C: node `k = 0..=2n+2`
//! (B = 0, D = n + 1, C = 2n + 2), segment `s = 0..=2n+1` from node `s` to
//! node `s + 1`, unit vector `u_s` that way. The state vector stores the
//! masses in the same order ([`super::model::Layout`]), so the nodes are
//! two strided runs of it, and every node `k` that is a mass feels
//!
//! ```text
//! m_p r̈_k = T_k u_k − T_{k−1} u_{k−1} − m_p g ŷ
//! ```
//!
//! the equation of [`super::model`] written along the chain: there, segment
//! `j` of a fibre points from D outwards, which for fibre 1 is against the
//! chain, and reversing a segment negates `r` and `u` but neither `l`, `l̇`
//! nor `T`. The pull of fibre 1 on D is `−T_n u_n`, that of fibre 2
//! `T_{n+1} u_{n+1}`.
//!
//! Every operation is the one of the per-segment formulation
//! ([`super::fibre::Element::between`], [`FibreLaw::branch_tension`]) on the
//! same operands, element by element: IEEE arithmetic rounds each the same in
//! a vector lane as in a scalar register, so the result does not depend on
//! the vector width the CPU offers ([`crate::simd`]).

use super::excitation::Excitation;
use super::fibre::FibreLaw;
use super::model::Model;
use super::pendulum::{attachment_at, gravity_moment, moment};

/// The chain's arrays for one set of branches, one entry a node or segment,
/// each [`Self::len`] long (segments padded to whole 4-lane vectors): per node
/// its position and velocity, per segment its branch (1 taut, 0 slack, from
/// the `taut` of [`Model::derivatives`]), the pull `T u` it exerts on its
/// first node and its elongation `l − l0` (the switching functions in chain
/// order). Filled anew by every evaluation but for the branches.
#[derive(Clone, Debug)]
pub struct ChainBuffers {
    pub(super) n: usize,
    x: Vec<f64>,
    y: Vec<f64>,
    vx: Vec<f64>,
    vy: Vec<f64>,
    pub(super) on: Vec<f64>,
    /// `on` as lane masks (all bits set where taut), for [`super::chain_avx2`].
    pub(super) taut: Vec<f64>,
    pub(super) px: Vec<f64>,
    pub(super) py: Vec<f64>,
    pub(super) elongation: Vec<f64>,
    /// The nodes as `[x, y, ẋ, ẏ]` in a row, [`Self::len`] of them: the
    /// layout of the state vector, for [`super::chain_avx2`].
    pub(super) nodes: Vec<f64>,
    /// Per segment the unit vector `u_x, u_y` and `Δẋ, Δẏ`, four arrays of
    /// [`Self::len`] − 1 in a row: [`super::chain_avx2`]'s between its two
    /// passes (the elongations go to `elongation`).
    pub(super) lanes: Vec<f64>,
}

impl ChainBuffers {
    /// Buffers for `n` masses per fibre and the branches `taut`, indexed as
    /// [`Model::switches`] (each fibre from D outwards).
    pub fn new(n: usize, taut: &[bool]) -> Self {
        let array = || vec![0.0; Self::len(n)];
        let (x, y, vx, vy, on, taut_mask) = (array(), array(), array(), array(), array(), array());
        let (px, py, elongation) = (array(), array(), array());
        let (nodes, lanes) = (vec![0.0; 4 * Self::len(n)], vec![0.0; 4 * (Self::len(n) - 1)]);
        let mut buf =
            Self { n, x, y, vx, vy, on, taut: taut_mask, px, py, elongation, nodes, lanes };
        buf.set_branches(taut);
        buf
    }

    /// Takes the branches `taut` (indexed as [`Model::switches`]) for the
    /// evaluations that follow.
    pub fn set_branches(&mut self, taut: &[bool]) {
        let n = self.n;
        // Chain segment s is segment n − s of fibre 1 (s <= n), else segment s − n − 1 of fibre 2.
        for (s, on) in self.on[..2 * n + 2].iter_mut().enumerate() {
            *on = if taut[if s <= n { n - s } else { s }] { 1.0 } else { 0.0 };
        }
        for (mask, on) in self.taut.iter_mut().zip(&self.on) {
            *mask = f64::from_bits(if *on != 0.0 { u64::MAX } else { 0 });
        }
    }

    /// Length of each array: the `2n + 2` segments rounded up to a multiple
    /// of 4, plus one for the last node. The padding is never read back.
    pub(super) fn len(n: usize) -> usize {
        (2 * n + 2).next_multiple_of(4) + 1
    }
}

impl Model {
    /// [`Model::derivatives`] with the branches and buffers `buf`, made by
    /// [`ChainBuffers::new`] for this model; with `g`, also
    /// [`Model::switches`] from the same segment lengths.
    #[inline]
    pub fn derivatives_in(
        &self,
        buf: &mut ChainBuffers,
        exc: &Excitation,
        t: f64,
        y: &[f64],
        dy: &mut [f64],
        g: Option<&mut [f64]>,
    ) {
        assert_eq!(buf.n, self.layout.n, "buffers of another model");
        #[cfg(target_arch = "x86_64")]
        if crate::simd::avx2() {
            // SAFETY: `avx2()` is true only where the CPU supports AVX2 and FMA.
            unsafe { super::chain_avx2::derivatives(self, buf, exc, t, y, dy) };
            return switches_from(buf, g);
        }
        chain_derivatives(self, buf, exc, t, y, dy);
        switches_from(buf, g);
    }
}

/// The elongations of the last evaluation into `g`, in the order of
/// [`Model::switches`] (fibre 1, then fibre 2, each from D outwards).
#[inline]
fn switches_from(buf: &mut ChainBuffers, g: Option<&mut [f64]>) {
    let Some(g) = g else { return };
    let n = buf.n;
    // Chain segments 0..=n are fibre 1's n..=0 (reversed), the rest fibre 2's in order.
    let (one, two) = buf.elongation[..2 * n + 2].split_at(n + 1);
    let (g_one, g_two) = g[..2 * n + 2].split_at_mut(n + 1);
    for (g, e) in g_one.iter_mut().zip(one.iter().rev()) {
        *g = *e;
    }
    for (g, e) in g_two.iter_mut().zip(two) {
        *g = *e;
    }
}

/// The body of [`Model::derivatives_in`] in portable code; the compiler
/// vectorises its segment loop for the target's baseline (SSE2 on x86-64).
fn chain_derivatives(
    model: &Model,
    buf: &mut ChainBuffers,
    exc: &Excitation,
    t: f64,
    state: &[f64],
    dy: &mut [f64],
) {
    let n = model.layout.n;
    let (pend, second) = (4 * n, 4 * n + 2);
    let (phi, omega) = (state[pend], state[pend + 1]);
    let c = buf;

    // Nodes: the anchors and D, and the masses, read as two strided runs.
    let sin_phi = sin_cos(phi);
    let (d, d_rate) = attachment_at(model.p.d, sin_phi, omega);
    let [(b, b_rate), (anchor_c, c_rate)] = model.anchors(exc, t);
    for (k, (p, v)) in [(0, (b, b_rate)), (n + 1, (d, d_rate)), (2 * n + 2, (anchor_c, c_rate))] {
        (c.x[k], c.y[k], c.vx[k], c.vy[k]) = (p[0], p[1], v[0], v[1]);
    }
    for (first, from) in [(1, 0), (n + 2, second)] {
        let run = state[from..from + 4 * n].chunks_exact(4);
        let nodes = c.x[first..first + n].iter_mut().zip(&mut c.y[first..first + n]);
        let rates = c.vx[first..first + n].iter_mut().zip(&mut c.vy[first..first + n]);
        for ((m, (x, y)), (vx, vy)) in run.zip(nodes).zip(rates) {
            (*x, *y, *vx, *vy) = (m[0], m[1], m[2], m[3]);
        }
    }

    segment_pulls(&model.segment, 2 * n + 2, c);

    // The masses, as two strided runs again: node k between segments k − 1 and k.
    let (inv_m, g) = (model.inv_mass, model.p.g);
    for (first, from) in [(1, 0), (n + 2, second)] {
        let run = dy[from..from + 4 * n].chunks_exact_mut(4);
        let (px, py) = (&c.px[first - 1..=first + n], &c.py[first - 1..=first + n]);
        let pulls = px.windows(2).zip(py.windows(2));
        let rates = c.vx[first..first + n].iter().zip(&c.vy[first..first + n]);
        for ((out, (px, py)), (vx, vy)) in run.zip(pulls).zip(rates) {
            let (ax, ay) = (px[1] - px[0], py[1] - py[0]);
            out.copy_from_slice(&[*vx, *vy, ax * inv_m, ay * inv_m - g]);
        }
    }
    pendulum(model, sin_phi.0, omega, d, c, dy);
}

/// `[φ̇, ω̇]` from the pulls of the two segments at D (eq. 1 with the moments
/// of [`super::pendulum`]), with `sin φ` of the kernel's [`sin_cos`].
#[inline(always)]
pub(super) fn pendulum(
    model: &Model,
    sin_phi: f64,
    omega: f64,
    d: [f64; 2],
    c: &ChainBuffers,
    dy: &mut [f64],
) {
    let (n, pend) = (model.layout.n, model.layout.pendulum());
    let mut torque = gravity_moment(model.p.m, model.p.g, model.p.l, sin_phi);
    torque += moment(d, [-c.px[n], -c.py[n]]);
    torque += moment(d, [c.px[n + 1], c.py[n + 1]]);
    dy[pend] = omega;
    dy[pend + 1] = torque / model.p.i_a;
}

/// Eq. 2 on every segment `s` (nodes `s`, `s + 1`), its pull `T_s u_s` on
/// node `s` into `px`, `py`: [`super::fibre::Element::between`] and
/// [`FibreLaw::branch_tension`] written over arrays, without branches, so the
/// loop vectorises.
#[inline(always)]
fn segment_pulls(law: &FibreLaw, segments: usize, c: &mut ChainBuffers) {
    let (x0, x1) = (&c.x[..segments], &c.x[1..=segments]);
    let (y0, y1) = (&c.y[..segments], &c.y[1..=segments]);
    let (vx0, vx1) = (&c.vx[..segments], &c.vx[1..=segments]);
    let (vy0, vy1) = (&c.vy[..segments], &c.vy[1..=segments]);
    let (on, px, py) = (&c.on[..segments], &mut c.px[..segments], &mut c.py[..segments]);
    let elongation = &mut c.elongation[..segments];
    for s in 0..segments {
        let (rx, ry) = (x1[s] - x0[s], y1[s] - y0[s]);
        let length = (rx * rx + ry * ry).sqrt();
        let inv = 1.0 / length;
        let (ux, uy) = (rx * inv, ry * inv);
        let rate = ux * (vx1[s] - vx0[s]) + uy * (vy1[s] - vy0[s]);
        elongation[s] = length - law.rest;
        let force = (length - law.rest) * law.k + rate * law.b;
        // Not `force > 0.0`: a NaN force stays NaN, as in `branch_tension`.
        let carried = (on[s] != 0.0) & !(law.clamp & (force <= 0.0));
        let tension = if carried { force } else { 0.0 };
        (px[s], py[s]) = (tension * ux, tension * uy);
    }
}

/// `(sin x, cos x)` for the model's two angles, φ and ωt: every f64
/// evaluation of the model takes its sines and cosines from here
/// ([`super::scalar::Scalar`] for `f64`), so that the chain kernel, the
/// switching functions and the per-fibre walks see the same bits.
///
/// Deterministic arithmetic (no fused multiply-add, no table, no libm), so
/// the result is the same on every CPU and instruction set, which a libm's
/// CPU-dispatched variants do not promise. Cody–Waite reduction to
/// `r = x − k π/2`, `|r| <= π/4`, with π/2 in three parts of which the first
/// two have 33 significant bits (fdlibm's `__ieee754_rem_pio2`): for
/// `|k| < 2^20`, `k P1` and `k P2` are exact and so is `x − k P1` (Sterbenz),
/// and the reduced argument is within about one ulp of `r` plus
/// `|k| · 1.4e-40`. On `[−π/4, π/4]` fdlibm's minimax kernels
/// (`__kernel_sin`, `__kernel_cos`: polynomial error below 2^−58):
/// `sin r = r + r³ (S1 + r² (S2 + …))`, `cos r = 1 − r²/2 + r⁴ (C1 + r² (C2 +
/// …))`, the latter with fdlibm's compensated `1 − r²/2`. For `|x| < 2^19 π/2
/// ≈ 8.2e5` both results are within half an ulp of 1 (1.1e-16) of glibc's,
/// itself within an ulp of the exact value (tested below on 400,000 random
/// arguments, half of them in `|x| < 10`); beyond that,
/// and for non-finite `x`, libm's `sin_cos`, whose result may then depend on
/// the libm (ωt reaches 8.2e5 after 36 h at 1 Hz).
#[inline]
// fdlibm's constants as published (they round to the intended doubles).
#[allow(clippy::excessive_precision)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    const FRAC_2_PI: f64 = std::f64::consts::FRAC_2_PI;
    // π/2 = P1 + P2 + P3 + O(1e-40): fdlibm's pio2_1, pio2_2 (33 bits each), pio2_2t.
    const P1: f64 = 1.57079632673412561417e+00;
    const P2: f64 = 6.07710050630396597660e-11;
    const P3: f64 = 2.02226624879595063154e-21;
    // 1.5 · 2^52: adding it rounds to the nearest integer, which lands in the low mantissa bits.
    const ROUND: f64 = 6755399441055744.0;
    const S: [f64; 6] = [
        -1.66666666666666324348e-01,
        8.33333333332248946124e-03,
        -1.98412698298579493134e-04,
        2.75573137070700676789e-06,
        -2.50507602534068634195e-08,
        1.58969099521155010221e-10,
    ];
    const C: [f64; 6] = [
        4.16666666666666019037e-02,
        -1.38888888888741095749e-03,
        2.48015872894767294178e-05,
        -2.75573143513906633035e-07,
        2.08757232129817482790e-09,
        -1.13596475577881948265e-11,
    ];
    if x.is_nan() || x.abs() >= 823_549.0 {
        return x.sin_cos();
    }
    let shifted = x * FRAC_2_PI + ROUND;
    let k = shifted - ROUND;
    let quadrant = shifted.to_bits() & 3;
    let r = ((x - k * P1) - k * P2) - k * P3;
    let z = r * r;
    let sin = {
        let tail = S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])));
        r + z * r * (S[0] + z * tail)
    };
    let cos = {
        let tail = z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
        let half = 0.5 * z;
        let w = 1.0 - half;
        w + (((1.0 - w) - half) + z * tail)
    };
    match quadrant {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::parameters::Parameters;

    /// A state off the initial straight lines, with segments on both sides
    /// of their rest length, and branches from it (some taut, some slack).
    fn perturbed(m: &Model, exc: &Excitation, seed: u64) -> (Vec<f64>, Vec<bool>) {
        let mut y = m.initial_state(exc, 0.1);
        let mut r = seed;
        for v in y.iter_mut() {
            r = r.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            *v += 1e-3 * ((r >> 11) as f64 / (1u64 << 53) as f64 - 0.5);
        }
        let (mut taut, mut g) = (vec![false; m.switch_count()], vec![0.0; m.switch_count()]);
        m.branches(exc, 0.1, &y, &mut taut, &mut g);
        (y, taut)
    }

    /// Ulps of 1 between `a` and `b`.
    fn apart(a: f64, b: f64) -> f64 {
        (a - b).abs() / f64::EPSILON
    }

    #[test]
    fn sin_cos_is_libm_within_half_an_ulp_of_one() {
        // Dense near the pendulum's angles, sparse out to ωt after hours.
        let mut worst: f64 = 0.0;
        let mut r: u64 = 1;
        for i in 0..400_000 {
            r = r.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            let u = (r >> 11) as f64 / (1u64 << 53) as f64 - 0.5;
            let x = if i % 2 == 0 { 20.0 * u } else { 1.6e6 * u };
            let ((s, c), (ls, lc)) = (sin_cos(x), x.sin_cos());
            worst = worst.max(apart(s, ls)).max(apart(c, lc));
        }
        for x in
            [0.0, -0.0, 1e-300, std::f64::consts::FRAC_PI_4, std::f64::consts::PI, 1e5, 823_548.0]
        {
            let ((s, c), (ls, lc)) = (sin_cos(x), x.sin_cos());
            worst = worst.max(apart(s, ls)).max(apart(c, lc));
        }
        eprintln!("sin_cos: {worst} ulps of 1 from libm");
        assert!(worst <= 0.5, "{worst} ulps of 1");
        assert!(sin_cos(f64::NAN).0.is_nan() && sin_cos(f64::INFINITY).1.is_nan());
        assert_eq!(sin_cos(1e7), 1e7f64.sin_cos());
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
    }

    #[test]
    fn both_instruction_sets_return_the_same_bits() {
        for n in [0, 1, 4, 10, 50] {
            let p = Parameters { n_masses: n, clamp_force: n == 1, ..Parameters::default() };
            let (m, exc) = (Model::new(&p), Excitation { x0: p.x0, f: p.f, ..Default::default() });
            for seed in 1..4 {
                let (y, taut) = perturbed(&m, &exc, seed);
                assert!(
                    taut.iter().any(|t| *t) && taut.iter().any(|t| !*t),
                    "n = {n}: both branches"
                );
                let mut results = vec![];
                let mut walked = vec![0.0; m.switch_count()];
                m.switches(&exc, 0.1, &y, &mut walked);
                crate::simd::with_each_version(|| {
                    let (mut dy, mut g) = (vec![0.0; y.len()], vec![0.0; m.switch_count()]);
                    let mut buf = ChainBuffers::new(n, &taut);
                    m.derivatives_in(&mut buf, &exc, 0.1, &y, &mut dy, Some(&mut g));
                    let bits = |v: &[f64]| v.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
                    assert_eq!(bits(&g), bits(&walked), "n = {n}: the switching functions");
                    results.push(bits(&dy));
                });
                assert!(results.windows(2).all(|w| w[0] == w[1]), "n = {n}, seed {seed}");
            }
        }
    }

    #[test]
    fn chain_order_equals_the_per_fibre_equations() {
        // The segment law applied fibre by fibre from D outwards (eq. 2 with
        // super::fibre's Element), against the chain kernel: same bits.
        let p = Parameters { n_masses: 4, ..Parameters::default() };
        let (m, exc) = (Model::new(&p), Excitation { x0: p.x0, f: p.f, ..Default::default() });
        let (y, taut) = perturbed(&m, &exc, 7);
        let mut dy = vec![0.0; y.len()];
        m.derivatives(&exc, 0.1, &y, &taut, &mut dy);
        let (d, anchors) = m.ends(&exc, 0.1, &y);
        let n = m.layout.n;
        let mut torque = gravity_moment(p.m, p.g, p.l, sin_cos(y[m.layout.pendulum()]).0);
        for (f, &anchor) in anchors.iter().enumerate() {
            let node = |j| m.node(f, j, &y, d, anchor);
            let pull = |j: usize| {
                let ((a, va), (b, vb)) = (node(j), node(j + 1));
                let e = super::super::fibre::Element::between(a, va, b, vb);
                let tension = m.segment.branch_tension(e.length, e.rate, taut[f * (n + 1) + j]);
                [tension * e.unit[0], tension * e.unit[1]]
            };
            torque += moment(d.0, pull(0));
            for j in 1..=n {
                let o = m.layout.mass(f, j);
                let (a, b) = (pull(j), pull(j - 1));
                let acc = [(a[0] - b[0]) * m.inv_mass, (a[1] - b[1]) * m.inv_mass - p.g];
                assert_eq!(dy[o + 2..o + 4], acc, "fibre {f}, mass {j}");
                assert_eq!(dy[o..o + 2], y[o + 2..o + 4]);
            }
        }
        assert_eq!(dy[m.layout.pendulum() + 1], torque / p.i_a);
    }
}
