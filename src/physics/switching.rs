//! The slack/taut branch of a fibre segment in Model Exchange: its event indicator, and the
//! hysteresis of its switch.

use crate::solver::events::side;

/// Hysteresis of the slack/taut switch of a fibre segment in Model Exchange [m] (a master's
/// root finder locates the switches there; the FMU's own solver needs none): a taut segment turns slack
/// where its elongation `l − l0` falls to `−SWITCH_HYSTERESIS`, a slack one taut where it
/// rises to `+SWITCH_HYSTERESIS`. Its event indicator ([`indicator`]) is therefore never
/// closer to zero than `SWITCH_HYSTERESIS` right after a switch, nor at a start exactly at the
/// rest length (round-off in `l − l0` is about 1e-16 m), so that a master's root finder
/// (CVODE) never starts on a root. What it changes in the physics (docs/model.md): in the band
/// `|l − l0| < SWITCH_HYSTERESIS` the segment keeps the branch it came with; the force
/// differs from eq. 2 by at most `k δ + b |dl/dt|` there, for `δ/|dl/dt|` seconds, i.e. an
/// impulse of at most `b δ + k δ²/(2 |dl/dt|)` per switch (k, b of the segment).
pub const SWITCH_HYSTERESIS: f64 = 1e-11;

/// The event indicator of a segment with elongation `elongation` on its branch `taut`: the
/// branch changes where it changes sign (FMI: from `z > 0` to `z <= 0` or back), `z > 0` the
/// taut side ([`side`]).
#[inline]
pub fn indicator(taut: bool, elongation: f64) -> f64 {
    if taut {
        elongation + SWITCH_HYSTERESIS
    } else {
        elongation - SWITCH_HYSTERESIS
    }
}

/// The branch of a segment on branch `taut` at elongation `elongation` and elongation rate
/// `rate`: taut where its indicator is positive, and at an indicator of exactly zero (where a
/// root finder may stop) the branch it enters, taut where it lengthens.
#[inline]
pub fn branch(taut: bool, elongation: f64, rate: f64) -> bool {
    let z = indicator(taut, elongation);
    side(z) || (z == 0.0 && rate > 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_segment_switches_only_past_the_hysteresis() {
        let d = SWITCH_HYSTERESIS;
        // At the rest length (round-off either way) both branches stay, |z| = δ.
        for e in [0.0, 3e-17, -8e-17] {
            assert!(!branch(false, e, 1.0) && branch(true, e, -1.0));
            assert!(indicator(false, e).abs() > 0.99 * d && indicator(true, e).abs() > 0.99 * d);
        }
        assert!(branch(false, 1.5 * d, 0.0) && !branch(true, -1.5 * d, 0.0));
        // Exactly on the switching point: the branch it enters.
        assert!(branch(false, d, 1.0) && !branch(false, d, -1.0));
        assert!(branch(true, -d, 1.0) && !branch(true, -d, -1.0));
        // After a switch the indicator is 2δ on the other side.
        assert!(
            indicator(true, 1.0001 * d) > 1.99 * d && indicator(false, -1.0001 * d) < -1.99 * d
        );
    }
}
