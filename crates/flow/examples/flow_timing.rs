//! Time per rotor position of the quasi-steady mixer solve at 20k, 45k, 90k and 180k cells:
//! `cargo run --release -p dispmix-flow --example flow_timing -- [n] [tolerance] [resolutions...]`.
//!
//! For each mesh: one cold solve from rest, then `STEPS` (default 5) warm solves at positions
//! 1 ms apart (0.18 degrees of rotor turn, the paper's time step), each starting from the
//! previous solution and factors. The warm figure is what one step of a sweep over rotor
//! positions costs. Then `TRANSIENT` (default 3) BDF2 steps of 1 ms continue from the last
//! position with the same factors.
//!
//! The machine may be shared: besides wall-clock seconds the table gives the process CPU
//! seconds per step (all threads) and the load average, and the per-phase wall-clock split
//! (assembly and gradients, symbolic analysis, numeric factorisation, triangular solves). The
//! last columns are the mean mixing index, the maximum stress and a checksum of the bits of the
//! last warm state: equal checksums mean two builds gave bit-identical answers.
//!
//! Environment: `DT` sets the spacing of the warm positions (s, default 1e-3; the built-in
//! quick preset's sweep uses 0.02, 3.6 degrees); `VERBOSE=1` prints every iteration's relative change; `ANDERSON`, `RR` and
//! `FACTOR_COST` override `anderson_depth`, `refactor_ratio` and `factor_cost`; `LU=1` factorises with the exact LU instead
//! of the single-precision symmetric `LDL^T`, `DOUBLE=1` with the double-precision `LDL^T`.

use std::time::Instant;

use flow::geometry::MixerGeometry;
use flow::solver::{FlowParams, QuasiSteadySolver, Solution, TransientSolver};
use flow::{NoProgress, Progress};

/// Prints each nonlinear iteration's relative change when `VERBOSE` is set.
struct Print;
impl Progress for Print {
    fn iteration(&self, step: usize, it: usize, change: f64) {
        eprint!(
            "{}{it}:{change:.1e} ",
            if it == 1 {
                format!("\nstep {step}: ")
            } else {
                String::new()
            }
        );
    }
}

/// CPU time of the whole process (all threads), s.
fn cpu_seconds() -> f64 {
    let mut ts = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec; the clock id is a constant libc defines.
    let rc = unsafe { libc::clock_gettime(libc::CLOCK_PROCESS_CPUTIME_ID, &mut ts) };
    if rc != 0 {
        return f64::NAN;
    }
    ts.tv_sec as f64 + 1e-9 * ts.tv_nsec as f64
}

/// The 1-minute load average, or NaN where `/proc/loadavg` is missing.
fn load() -> f64 {
    std::fs::read_to_string("/proc/loadavg")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|v| v.parse().ok()))
        .unwrap_or(f64::NAN)
}

/// Per-step means over a run of solves.
#[derive(Default)]
struct Totals {
    steps: usize,
    wall: f64,
    cpu: f64,
    iterations: usize,
    factorisations: usize,
    symbolic: usize,
    solves: usize,
    assembly: f64,
    symbolic_s: f64,
    factor_s: f64,
    solve_s: f64,
}

impl Totals {
    fn add(&mut self, s: &Solution, wall: f64, cpu: f64) {
        self.steps += 1;
        self.wall += wall;
        self.cpu += cpu;
        self.iterations += s.info.iterations;
        self.factorisations += s.info.numeric_factorisations;
        self.symbolic += s.info.symbolic_factorisations;
        self.solves += s.info.factor_solves;
        self.assembly += s.info.assemble_seconds;
        self.symbolic_s += s.info.symbolic_seconds;
        self.factor_s += s.info.factor_seconds;
        self.solve_s += s.info.solve_seconds;
    }

    fn row(&self) -> String {
        let k = self.steps.max(1) as f64;
        format!(
            "{:6.2} {:6.2} {:5.1} {:4.1} {:4.1} {:5.1} | {:5.2} {:5.2} {:5.2} {:5.2}",
            self.wall / k,
            self.cpu / k,
            self.iterations as f64 / k,
            self.factorisations as f64 / k,
            self.symbolic as f64 / k,
            self.solves as f64 / k,
            self.assembly / k,
            self.symbolic_s / k,
            self.factor_s / k,
            self.solve_s / k,
        )
    }
}

fn timed<T>(f: impl FnOnce() -> T) -> (T, f64, f64) {
    let (t, c) = (Instant::now(), cpu_seconds());
    let out = f();
    (out, t.elapsed().as_secs_f64(), cpu_seconds() - c)
}

/// A checksum of the bits of a state (FNV-1a over every velocity and pressure value), to see
/// that two builds give bit-identical answers.
fn state_hash(s: &flow::solver::State) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for v in s.u.iter().flatten().chain(&s.p) {
        h ^= v.to_bits();
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

fn env_count(name: &str, default: usize) -> usize {
    std::env::var(name)
        .ok()
        .map(|v| v.parse().expect("a count"))
        .unwrap_or(default)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let n: f64 = args.first().map(|s| s.parse().expect("n")).unwrap_or(0.4);
    let tolerance: f64 = args
        .get(1)
        .map(|s| s.parse().expect("tolerance"))
        .unwrap_or(FlowParams::default().tolerance);
    let resolutions: Vec<f64> = if args.len() > 2 {
        args[2..]
            .iter()
            .map(|s| s.parse().expect("resolution"))
            .collect()
    } else {
        vec![1.0, 1.5, 2.12, 3.0]
    };
    let steps = env_count("STEPS", 5);
    let dt: f64 = std::env::var("DT")
        .ok()
        .map(|v| v.parse().expect("a spacing in s"))
        .unwrap_or(1e-3);
    let transient_steps = env_count("TRANSIENT", 3);
    println!(
        "threads {}, n = {n}, tolerance {tolerance:.0e}, {steps} warm and {transient_steps} transient steps",
        rayon::current_num_threads()
    );
    println!("per step: wall s, CPU s, iterations, factorisations, symbolic analyses, solves with the factors | wall s in assembly, symbolic, factorisation, solves");
    println!("  cells | cold                                                  | warm quasi-steady                                     | transient                                             | load | mean lambda, max stress Pa, state checksum");
    let progress: &dyn Progress = if std::env::var_os("VERBOSE").is_some() {
        &Print
    } else {
        &NoProgress
    };
    for res in resolutions {
        let g = MixerGeometry {
            resolution: res,
            ..Default::default()
        };
        let mesh = g.mesh().expect("mesh");
        let cells = mesh.n_cells();
        let mut params = FlowParams {
            power_law_index: n,
            tolerance,
            ..Default::default()
        };
        if let Ok(d) = std::env::var("ANDERSON") {
            params.anderson_depth = d.parse().expect("depth");
        }
        if let Ok(d) = std::env::var("LU") {
            if d == "1" {
                params.factorisation = flow::solver::Factorisation::Lu;
            }
        }
        if let Ok(d) = std::env::var("DOUBLE") {
            if d == "1" {
                params.factorisation = flow::solver::Factorisation::SymmetricLdlt;
            }
        }
        if let Ok(d) = std::env::var("FACTOR_COST") {
            params.factor_cost = d.parse().expect("cost");
        }
        if let Ok(d) = std::env::var("RR") {
            params.refactor_ratio = d.parse().expect("ratio");
        }
        let load_before = load();
        let mut solver = QuasiSteadySolver::new(mesh, params).expect("params");
        let mut cold = Totals::default();
        let (first, w, c) = timed(|| solver.solve_at_time(0.0, progress).expect("cold solve"));
        cold.add(&first, w, c);
        let mut warm = Totals::default();
        let mut last = first;
        for k in 1..=steps {
            let (s, w, c) = timed(|| {
                solver
                    .solve_at_time(k as f64 * dt, progress)
                    .expect("warm solve")
            });
            warm.add(&s, w, c);
            last = s;
        }
        let mut tr = Totals::default();
        if transient_steps > 0 {
            let mesh = solver.mesh().clone();
            let params = solver.params().clone();
            let mut transient = TransientSolver::new(mesh, params, 1e-3, Some(last.state()))
                .expect("transient")
                .starting_at(steps as f64 * dt)
                .with_factors_of(solver);
            for _ in 0..transient_steps {
                let (s, w, c) = timed(|| transient.step(progress).expect("transient step"));
                tr.add(&s, w, c);
            }
        }
        println!(
            "{cells:7} | {} | {} | {} | {:4.1} | {:.4} {:.4e} {:016x}",
            cold.row(),
            warm.row(),
            tr.row(),
            0.5 * (load_before + load()),
            last.mean_mixing_index(),
            last.max_stress().0,
            state_hash(&last.state())
        );
    }
}
