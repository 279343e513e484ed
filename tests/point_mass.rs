//! The point-mass fibre model against the massless one and the paper's
//! statements on the fibre mass (section 4, Figs. 9–11), and its outputs
//! through the C ABI.

mod common;
use common::{Slave, OK};
use fibre_pendulum::physics::excitation::Excitation;
use fibre_pendulum::physics::parameters::Parameters;
use fibre_pendulum::simulation::Simulation;

/// Largest φ over the first 2 s at 5 Hz, x0 = 0.02 m (the first resonant
/// build-up peaks at ~1.14 s), sampled every 1 ms, at tol 1e-6.
fn max_phi(n_masses: usize, m_v: f64) -> f64 {
    let p = Parameters { n_masses, m_v, ..Parameters::default() };
    let mut sim =
        Simulation::new(&p, Excitation { x0: p.x0, f: p.f, ..Default::default() }, 1e-6, 0.0);
    let pend = 4 * n_masses;
    (1..=2000)
        .map(|i| {
            sim.advance(i as f64 * 1e-3).unwrap();
            sim.state()[pend]
        })
        .fold(f64::MIN, f64::max)
}

#[test]
fn lighter_fibres_swing_higher_and_the_lightest_match_massless_fibres() {
    // Paper: carbon fibres give "(almost) the same" results as massless
    // fibres, and "the lower the mass of the fibres the higher the extreme
    // values of the pendulum angle" at 5 Hz.
    let massless = max_phi(0, 0.0);
    let by_mass: Vec<f64> = [0.003846, 0.017783, 0.17783, 1.269].map(|m| max_phi(10, m)).to_vec();
    assert!(
        by_mass.windows(2).all(|w| w[0] > w[1]) && massless > by_mass[0],
        "massless {massless}, by mass {by_mass:?}"
    );
    // Carbon: 3.8 g against a 9.9 kg pendulum; measured 0.18 % below the
    // massless peak (0.3555 vs 0.3561 rad). 0.5 % bounds it with margin
    // while excluding the steel wire (0.9 % below).
    assert!((by_mass[0] / massless - 1.0).abs() < 0.005, "{} vs {massless}", by_mass[0]);
}

#[test]
fn peak_converges_with_the_number_of_masses() {
    // Successive doublings: 10 -> 20 -> 40 masses change the 5 Hz peak by
    // 7.4e-3 and 3.9e-3 rad (measured): the discretisation error shrinks
    // (about first order, as the fibre inertia's distribution converges), and
    // at 40 masses the peak is within 1.5 % of its neighbour.
    let [p10, p20, p40] = [10, 20, 40].map(|n| max_phi(n, 0.017783));
    let (d1, d2) = ((p20 - p10).abs(), (p40 - p20).abs());
    assert!(d2 < 0.75 * d1, "differences {d1}, {d2}");
    assert!(d2 / p40 < 0.015, "{p10} {p20} {p40}");
}

/// Positions D and the anchor from the outputs phi, x_B (x_C).
fn chain_length(s: &Slave, fibre: usize) -> f64 {
    let (d, phi) = (0.75, s.get("phi"));
    let mut prev = [d * phi.sin(), d * phi.cos()];
    let mut length = 0.0;
    for i in 1..=10 {
        let p = [s.get(&format!("fibre{fibre}.x[{i}]")), s.get(&format!("fibre{fibre}.y[{i}]"))];
        length += (p[0] - prev[0]).hypot(p[1] - prev[1]);
        prev = p;
    }
    let anchor = if fibre == 1 { 1.2 + s.get("x_B") } else { -1.2 + s.get("x_C") };
    length + (anchor - prev[0]).hypot(prev[1])
}

#[test]
fn fibre_points_trace_the_fibre_length() {
    // With 10 masses the outputs are the masses: the polyline D, points,
    // anchor is the chain and its length is l_v (to rounding, ~1e-12 m).
    // With massless fibres the points lie on the straight fibre, so the
    // polyline is the straight line again.
    for n in [10.0, 0.0] {
        let s = Slave::new();
        assert_eq!(s.set_any("n_masses", n), OK);
        s.init(1e-4);
        s.run(1e-3, 300);
        for fibre in [1, 2] {
            let l = s.get(&format!("l_v{fibre}"));
            assert!((chain_length(&s, fibre) - l).abs() < 1e-12, "n = {n}, fibre {fibre}");
        }
    }
}
