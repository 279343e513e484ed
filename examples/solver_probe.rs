//! Step counts, errors and slack/taut switch counts of the FMU's solvers on
//! the point-mass model, without the FMI layer: the numbers behind
//! `docs/work_precision.md` ("Why nothing beats DOPRI5 here").
//!
//! ```sh
//! cargo run --release --example solver_probe -- steps N_MASSES T_END SOLVERS TOLS
//! cargo run --release --example solver_probe -- one N_MASSES T_END SOLVER TOL   # for callgrind
//! cargo run --release --example solver_probe -- switches N_MASSES T_END
//! cargo run --release --example solver_probe -- compare N_MASSES T_END SOLVERS TOLS
//! ```
//!
//! `steps`: for each solver (the `solver` parameter: 1 DOPRI5, 2 Rodas4)
//! and tolerance, CPU-independent work counters and
//! `max |φ − φ_ref|` on the 1 ms samples against DOPRI5 at 1e-11 (whose
//! agreement with Rodas4 at 1e-10 is printed first). `switches`: sign
//! changes of the segment elongations sampled every 2 µs of a DOPRI5 run at
//! 1e-7. `compare`: the runs of the solvers and tolerances taken pairwise,
//! each against the first pair's (the reference), as `steps` does.

use fibre_pendulum::physics::excitation::Excitation;
use fibre_pendulum::physics::model::Model;
use fibre_pendulum::physics::parameters::Parameters;
use fibre_pendulum::simulation::{Method, Simulation};

/// φ every `dt`, wall seconds and the work counters of one run.
fn run(solver: i64, tol: f64, n: usize, t_end: f64, dt: f64) -> (Vec<f64>, f64, String) {
    let p = Parameters { n_masses: n, ..Parameters::default() };
    let exc = Excitation { x0: p.x0, f: p.f, ..Default::default() };
    let mut sim = Simulation::new(&p, exc, tol, 0.0, Method::from_parameter(solver));
    let pend = 4 * n;
    let start = std::time::Instant::now();
    let mut phi = vec![sim.state()[pend]];
    for i in 1..=(t_end / dt).round() as usize {
        sim.advance(i as f64 * dt).expect("the default case integrates");
        phi.push(sim.state()[pend]);
    }
    let s = sim.stats();
    let work = format!("accepted {} rejected {} rhs {}", s.accepted, s.rejected, s.rhs_evals);
    (phi, start.elapsed().as_secs_f64(), work)
}

fn max_difference(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
}

fn switches(n: usize, t_end: f64) {
    let p = Parameters { n_masses: n, ..Parameters::default() };
    let exc = Excitation { x0: p.x0, f: p.f, ..Default::default() };
    let model = Model::new(&p);
    let mut sim = Simulation::new(&p, exc, 1e-7, 0.0, Method::Explicit);
    let k = model.switch_count();
    let (mut g0, mut g1) = (vec![0.0; k], vec![0.0; k]);
    model.switches(&exc, 0.0, sim.state(), &mut g0);
    let dt = 2e-6;
    let (mut count, mut taut_time) = (0, 0.0);
    for i in 1..=(t_end / dt).round() as usize {
        sim.advance(i as f64 * dt).expect("the default case integrates");
        model.switches(&exc, sim.time(), sim.state(), &mut g1);
        count += g0.iter().zip(&g1).filter(|(a, b)| (**a > 0.0) != (**b > 0.0)).count();
        taut_time += g1.iter().filter(|g| **g > 0.0).count() as f64 * dt;
        std::mem::swap(&mut g0, &mut g1);
    }
    println!(
        "n_masses {n}: {count} switches in {t_end} s ({:.0}/s), {:.2} of {k} segments taut on average",
        count as f64 / t_end,
        taut_time / t_end
    );
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let usage = "usage: solver_probe steps|one|switches|compare N_MASSES T_END [SOLVERS TOLS]";
    let arg = |i: usize| args.get(i).unwrap_or_else(|| panic!("{usage}"));
    let n: usize = arg(2).parse().expect("N_MASSES");
    let t_end: f64 = arg(3).parse().expect("T_END");
    let list = |i: usize| {
        arg(i).split(',').map(|s| s.parse::<f64>().expect("a number")).collect::<Vec<_>>()
    };
    match arg(1).as_str() {
        "switches" => switches(n, t_end),
        "one" => {
            let (solver, tol) = (list(4)[0] as i64, list(5)[0]);
            let (phi, wall, work) = run(solver, tol, n, t_end, 1e-3);
            println!(
                "solver {solver} tol {tol:e}: {wall:.3} s, {work}, phi(t_end) {:.6}",
                phi[phi.len() - 1]
            );
        }
        "compare" => {
            let runs: Vec<_> = list(4).into_iter().zip(list(5)).collect();
            let (s0, t0) = runs[0];
            let (reference, wall, work) = run(s0 as i64, t0, n, t_end, 1e-3);
            println!("reference solver {s0} tol {t0:e}: {wall:.3} s, {work}");
            for &(solver, tol) in &runs[1..] {
                let (phi, wall, work) = run(solver as i64, tol, n, t_end, 1e-3);
                let err = max_difference(&reference, &phi);
                println!("solver {solver} tol {tol:e}: {wall:.3} s, max |dphi| {err:.2e}, {work}");
            }
        }
        "steps" => {
            let (reference, _, _) = run(1, 1e-11, n, t_end, 1e-3);
            let (check, _, _) = run(2, 1e-10, n, t_end, 1e-3);
            println!(
                "reference DOPRI5 1e-11 vs Rodas4 1e-10: {:.2e}",
                max_difference(&reference, &check)
            );
            for solver in list(4) {
                for tol in list(5) {
                    let (phi, wall, work) = run(solver as i64, tol, n, t_end, 1e-3);
                    let err = max_difference(&reference, &phi);
                    println!(
                        "solver {solver} tol {tol:e}: {wall:.3} s, max |dphi| {err:.2e}, {work}"
                    );
                }
            }
        }
        _ => panic!("{usage}"),
    }
}
