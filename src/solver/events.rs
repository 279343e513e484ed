//! Location of sign changes of switching functions within a step.

/// Resolution of a located switch, as a fraction of the step.
pub const SWITCH_TOL: f64 = 1e-10;

/// `g > 0` is one branch, `g <= 0` the other.
#[inline]
pub fn side(g: f64) -> bool {
    g > 0.0
}

/// Index of the first component whose side differs between `g0` and `g1`.
pub fn first_change(g0: &[f64], g1: &[f64]) -> Option<usize> {
    g0.iter().zip(g1).position(|(a, b)| side(*a) != side(*b))
}

/// Earliest `θ ∈ (0, 1]` at which some switching function leaves the side
/// it has at `θ = 0` (values `g0`), given its values `g1` at `θ = 1` and
/// `eval(i, θ)` evaluating component `i` along the step.
///
/// Each component that changed sides is bracketed by the Illinois variant of
/// regula falsi until the bracket is below `tol` (in θ); the result is the
/// bracket's right end, on the new side, so that a caller restarting there
/// sees the switched branch. Components that change twice within the step
/// go unseen; the error control keeps steps short enough for the model's
/// switching frequencies.
pub fn locate(g0: &[f64], g1: &[f64], tol: f64, mut eval: impl FnMut(usize, f64) -> f64) -> f64 {
    let mut earliest = 1.0;
    for i in 0..g0.len() {
        if side(g0[i]) == side(g1[i]) {
            continue;
        }
        // Bracket [a, b] with g_i(a) on the old side and g_i(b) on the new one.
        let (mut a, mut b) = (0.0, earliest);
        let (mut ga, mut gb) = (g0[i], eval(i, earliest));
        if side(ga) == side(gb) {
            continue; // changes only after an earlier component did
        }
        // Illinois: when the same end is replaced twice in a row, halve the
        // value kept at the other end so the secant moves past it.
        let mut replaced_a_last = None;
        for _ in 0..100 {
            if b - a <= tol {
                break;
            }
            let mut m = (a * gb - b * ga) / (gb - ga);
            if !(m > a && m < b) {
                m = 0.5 * (a + b);
            }
            let gm = eval(i, m);
            if side(gm) == side(ga) {
                (a, ga) = (m, gm);
                if replaced_a_last == Some(true) {
                    gb *= 0.5;
                }
                replaced_a_last = Some(true);
            } else {
                (b, gb) = (m, gm);
                if replaced_a_last == Some(false) {
                    ga *= 0.5;
                }
                replaced_a_last = Some(false);
            }
        }
        earliest = b;
    }
    earliest
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::array::from_fn;

    #[test]
    fn finds_the_earliest_crossing_on_the_new_side() {
        // g_0 = θ − 0.7, g_1 = 0.3 − θ, g_2 = 1 (no change): the earliest is 0.3.
        let f = |i: usize, th: f64| [th - 0.7, 0.3 - th, 1.0][i];
        let (g0, g1): ([f64; 3], [f64; 3]) = (from_fn(|i| f(i, 0.0)), from_fn(|i| f(i, 1.0)));
        let th = locate(&g0, &g1, 1e-12, f);
        assert!(th >= 0.3 && th - 0.3 < 1e-12, "{th}");
        assert_eq!(first_change(&g0, &g1), Some(0));
    }

    #[test]
    fn converges_on_curved_functions() {
        // exp(4θ) − 2 crosses at ln(2)/4.
        let f = |_: usize, th: f64| (4.0 * th).exp() - 2.0;
        let th = locate(&[-1.0], &[(4f64).exp() - 2.0], 1e-13, f);
        assert!((th - 2f64.ln() / 4.0).abs() < 1e-12, "{th}");
    }
}
