//! One Rodas4 step's linear algebra (factor `I/(hγ) − J`, six solves) for
//! the model's Jacobian band (7, 5) at 10 and 50 masses per fibre: the
//! library's banded LU, its second-order reduction, and nalgebra's dense LU
//! (nalgebra has no banded factorisation). Random Jacobian entries of the
//! model's sparsity (positions select their velocities), `h = 1e-4`; the
//! median of 15 batches. Also checks that the three solutions agree.
use fibre_pendulum::banded::Banded;
use fibre_pendulum::solver::SecondOrder;
use nalgebra::{DMatrix, DVector};
use std::time::Instant;

struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d);
        (r >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn time(reps: usize, mut f: impl FnMut()) -> f64 {
    let mut batches = Vec::new();
    for _ in 0..15 {
        let t = Instant::now();
        for _ in 0..reps {
            f();
        }
        batches.push(t.elapsed().as_secs_f64() / reps as f64);
    }
    median(batches)
}

fn main() {
    for masses in [10usize, 50] {
        // The model's layout: per fibre, per mass [x, y, ẋ, ẏ]; φ, ω between the fibres.
        let mut pairs = Vec::new();
        for m in 0..masses {
            pairs.push((4 * m, 4 * m + 2));
            pairs.push((4 * m + 1, 4 * m + 3));
        }
        let pend = 4 * masses;
        pairs.push((pend, pend + 1));
        for m in 0..masses {
            let o = pend + 2 + 4 * m;
            pairs.push((o, o + 2));
            pairs.push((o + 1, o + 3));
        }
        let n = 8 * masses + 2;
        let (kl, ku) = (7, 5);
        let mut rng = Rng(42);
        let mut jac = Banded::new(n, kl, ku);
        for &(q, v) in &pairs {
            jac.set(q, v, 1.0);
            for c in v.saturating_sub(kl)..=(v + ku).min(n - 1) {
                jac.set(v, c, 1e4 * rng.next());
            }
        }
        let alpha = 1.0 / (1e-4 * 0.25);
        let b: Vec<f64> = (0..n).map(|_| rng.next()).collect();

        let mut lu = Banded::new(n, kl, ku);
        let mut xb = b.clone();
        let t_band = time(2000, || {
            lu.assign_shifted(&jac, -1.0, alpha);
            lu.lu_factor().unwrap();
            for _ in 0..6 {
                xb.copy_from_slice(&b);
                lu.solve(&mut xb);
            }
        });

        let (pos, vel): (Vec<_>, Vec<_>) = pairs.iter().copied().unzip();
        // The full band (7, 5), filled at random, couples pairs up to four apart.
        let mut so = SecondOrder::new(pos, vel, (4, 4));
        so.gather(&jac);
        let mut xs = b.clone();
        let t_second = time(2000, || {
            so.factor(alpha).unwrap();
            for _ in 0..6 {
                xs.copy_from_slice(&b);
                so.solve(&mut xs);
            }
        });

        let mut dense = DMatrix::<f64>::zeros(n, n);
        let bd = DVector::from_vec(b.clone());
        let mut xd = bd.clone();
        let reps = if n > 100 { 20 } else { 500 };
        for j in 0..n {
            for i in 0..n {
                dense[(i, j)] = if i == j { alpha } else { 0.0 } - jac.get(i, j);
            }
        }
        // Filling the dense matrix is left out of its time: factor and solves only.
        let t_dense = time(reps, || {
            let f = dense.clone().lu();
            for _ in 0..6 {
                xd = f.solve(&bd).unwrap();
            }
        });
        let diff =
            |x: &[f64]| x.iter().zip(xd.iter()).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
        println!(
            "n_masses {masses} (n = {n}, band ({kl}, {ku})): banded {:.2} us, second-order {:.2} us, \
             nalgebra dense LU {:.2} us ({:.0}x / {:.0}x); max |x - x_dense| {:.1e} / {:.1e}",
            t_band * 1e6,
            t_second * 1e6,
            t_dense * 1e6,
            t_dense / t_band,
            t_dense / t_second,
            diff(&xb),
            diff(&xs)
        );
    }
}
