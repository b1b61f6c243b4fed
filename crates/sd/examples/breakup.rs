//! One shear ramp on a generated agglomerate: critical stress, fragments, time per step.
//!
//! ```text
//! cargo run --release -p dispmix-sd --example breakup -- [N] [stress_rate Pa/s] [seed] [orientation] [seq|rayon] [max_time s]
//! RAYON_NUM_THREADS=2 cargo run --release -p dispmix-sd --example breakup -- 384 1e6 0 0 rayon 0.01
//! ```
//!
//! N defaults to 48, the stress rate to the ramp's default (1e6 Pa/s), seed and orientation to
//! 0; a fifth argument `rayon` runs the hydrodynamics on the rayon pool (size it with
//! `RAYON_NUM_THREADS`); a sixth caps the simulated time (s; default the ramp's 1 s), e.g. to
//! time a few hundred steps. Prints the critical stress, the fragment sizes after the first breakup
//! and at the end, the restructuring counts, and the wall time per step (a shared machine
//! inflates it: note the load, `uptime`).

use sd::aggregate::{generate, AggregateParams};
use sd::hydro::Parallelism;
use sd::{rotate_to_orientation, simulate_breakup, DemParams, ShearRamp};
use std::ops::ControlFlow;
use std::time::Instant;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let arg = |k: usize| args.get(k).map(String::as_str);
    let n: usize = arg(0).map_or(48, |s| s.parse().expect("N: a positive integer"));
    let mut ramp = ShearRamp::default();
    if let Some(r) = arg(1) {
        ramp.stress_rate = r.parse().expect("stress_rate: a number (Pa/s)");
    }
    let seed: u64 = arg(2).map_or(0, |s| s.parse().expect("seed: an integer"));
    let orientation: usize = arg(3).map_or(0, |s| s.parse().expect("orientation: 0, 1 or 2"));
    if let Some(t) = arg(5) {
        ramp.max_time = t.parse().expect("max_time: a number (s)");
    }
    let mut params = DemParams::default();
    if arg(4) == Some("rayon") {
        params.parallelism = Parallelism::Rayon;
    }
    let agg = generate(
        n,
        AggregateParams {
            seed,
            ..AggregateParams::default()
        },
    )
    .expect("agglomerate");
    let x = rotate_to_orientation(&agg.positions, orientation).expect("orientation");
    println!(
        "N = {n}, seed {seed}, orientation {orientation}, Rg/a = {:.3}, A_H = {:e} J, mu = {} Pa s, \
         dt = {:e} s, ramp {:e} Pa/s, far field every {} steps, {:?}",
        agg.rg,
        params.contact.hamaker,
        params.viscosity,
        params.dt,
        ramp.stress_rate,
        params.far_field_refresh,
        params.parallelism
    );
    let start = Instant::now();
    let mut last = Instant::now();
    let mut observer = |p: &sd::DemProgress| {
        if last.elapsed().as_secs_f64() > 5.0 {
            last = Instant::now();
            eprintln!(
                "  step {} t = {:.4} s stress {:.4e} Pa {:?} fragments {} bonds {}",
                p.step, p.time, p.stress, p.phase, p.fragments, p.bonds
            );
        }
        ControlFlow::Continue(())
    };
    let r = simulate_breakup(&x, &params, &ramp, &mut observer).expect("simulation");
    let wall = start.elapsed().as_secs_f64();
    match r.critical_stress {
        Some(s) => println!(
            "sigma_cr = {s:.5e} Pa at t = {:.5} s",
            r.breakup_time.unwrap_or(f64::NAN)
        ),
        None => println!("no breakup before t = {} s", ramp.max_time),
    }
    let first = r.history.first().expect("history");
    let at_break = r
        .history
        .iter()
        .find(|h| Some(h.time) == r.breakup_time)
        .unwrap_or(first);
    println!(
        "Rg/a {:.3} -> {:.3} (largest fragment at first breakup), coordination {:.3} -> {:.3}",
        first.rg_over_a, at_break.rg_largest_over_a, first.coordination, at_break.coordination
    );
    println!("fragments after the first breakup: {:?}", r.fragments_first);
    println!(
        "fragments at the end: {:?} (equilibrium: {})",
        r.fragments_final, r.equilibrium
    );
    println!(
        "steps {}, new contacts {}, bonds broken {}, plastic slips {}, far-field refreshes {}",
        r.steps, r.restructuring_events, r.bonds_broken, r.plastic_slips, r.far_field_refreshes
    );
    println!(
        "wall {wall:.2} s, {:.4} ms per step",
        1e3 * wall / r.steps.max(1) as f64
    );
}
