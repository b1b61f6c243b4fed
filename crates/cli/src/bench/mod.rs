//! `dispmix bench STAGE`: the figures each stage's issue asks for, with the reference measured in
//! the same run. Benchmarks are never timed assertions; they print (a table, or JSON).

mod flow;
mod pbe;
pub(crate) mod sd;
pub(crate) mod track;

use anyhow::Result;
use serde::Serialize;

/// Stages that have benchmarks.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Stage {
    /// The population balance: the paper case against scipy's LSODA and VODE, and P = 100 000.
    Pbe,
    /// The flow solver: time per step against cell count (quick mesh; 45k/90k/180k with --full).
    Flow,
    /// The tracking stage: first-passage-time analysis and Shepard interpolation at the size.
    Track,
    /// Stokesian-dynamics DEM: time per step over N, faer's Cholesky beside LAPACK's dpotrf.
    Sd,
}

/// One measured figure.
#[derive(Clone, Debug, Serialize)]
pub struct Row {
    /// What was solved.
    pub case: String,
    /// Who solved it.
    pub solver: String,
    /// Median wall time, s.
    pub seconds: f64,
    /// Right-hand-side evaluations (or operator applications).
    pub nfev: Option<usize>,
    /// Steps.
    pub nsteps: Option<usize>,
    /// Largest deviation from the exact solution at the last time, in units of the tolerance
    /// (`|y - y_exact| / (rtol |y_exact| + atol)`).
    pub error_in_tolerances: Option<f64>,
    /// Free text: speed-ups, targets, why a reference is missing.
    pub note: String,
}

/// A whole benchmark report.
#[derive(Clone, Debug, Serialize)]
pub struct Report {
    /// The stage.
    pub stage: String,
    /// Machine facts: cores, rayon threads.
    pub machine: String,
    /// The rows.
    pub rows: Vec<Row>,
}

/// Runs a stage's benchmarks and prints them.
pub fn run(stage: Stage, json: bool, quick: bool, full: bool) -> Result<()> {
    let report = match stage {
        Stage::Flow => flow::bench(quick, full)?,
        Stage::Pbe => pbe::bench(quick)?,
        Stage::Track => track::bench(quick)?,
        Stage::Sd => sd::bench(quick)?,
    };
    if json {
        println!("{}", serde_json::to_string_pretty(&report)?);
    } else {
        print_table(&report);
    }
    Ok(())
}

fn print_table(report: &Report) {
    println!("dispmix bench {} ({})", report.stage, report.machine);
    println!(
        "{:<34} {:<22} {:>12} {:>10} {:>9} {:>10}  note",
        "case", "solver", "time (ms)", "nfev", "steps", "err/tol"
    );
    let opt = |v: Option<usize>| v.map_or("-".to_string(), |v| v.to_string());
    for r in &report.rows {
        println!(
            "{:<34} {:<22} {:>12.4} {:>10} {:>9} {:>10}  {}",
            r.case,
            r.solver,
            r.seconds * 1e3,
            opt(r.nfev),
            opt(r.nsteps),
            r.error_in_tolerances
                .map_or("-".into(), |e| format!("{e:.2}")),
            r.note
        );
    }
}

/// Cores and rayon threads, for the report header.
pub(crate) fn machine() -> String {
    format!(
        "{} cores, {} rayon threads",
        std::thread::available_parallelism().map_or(0, |n| n.get()),
        rayon::current_num_threads()
    )
}

/// The 1-, 5- and 15-minute load averages (Linux's `/proc/loadavg`; "unknown" elsewhere): a
/// shared machine inflates every wall time, so benches say how loaded it was.
pub(crate) fn load_average() -> String {
    std::fs::read_to_string("/proc/loadavg")
        .map(|l| l.split_whitespace().take(3).collect::<Vec<_>>().join(" "))
        .unwrap_or_else(|_| "unknown".into())
}

/// CPU time of the whole process (every thread, user + system) so far, s.
pub(crate) fn process_cpu_seconds() -> f64 {
    // SAFETY: getrusage only writes the struct it is given.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    if unsafe { libc::getrusage(libc::RUSAGE_SELF, &mut usage) } != 0 {
        return f64::NAN;
    }
    let seconds = |t: libc::timeval| t.tv_sec as f64 + t.tv_usec as f64 * 1e-6;
    seconds(usage.ru_utime) + seconds(usage.ru_stime)
}

/// [`median_seconds`] and the mean CPU time per call (all threads), s.
pub(crate) fn median_and_cpu_seconds<T>(
    min_repeats: usize,
    budget: f64,
    mut f: impl FnMut() -> T,
) -> (f64, f64, T) {
    let mut calls = 0usize;
    let cpu0 = process_cpu_seconds();
    let (wall, last) = median_seconds(min_repeats, budget, || {
        calls += 1;
        f()
    });
    let cpu = (process_cpu_seconds() - cpu0) / calls as f64;
    (wall, cpu, last)
}

/// Median wall time of `f` over at least `min_repeats` calls and about `budget` seconds.
pub(crate) fn median_seconds<T>(
    min_repeats: usize,
    budget: f64,
    mut f: impl FnMut() -> T,
) -> (f64, T) {
    let mut times = Vec::new();
    let started = std::time::Instant::now();
    let mut last;
    loop {
        let t0 = std::time::Instant::now();
        last = f();
        times.push(t0.elapsed().as_secs_f64());
        if times.len() >= min_repeats && started.elapsed().as_secs_f64() >= budget {
            break;
        }
        if times.len() >= 10_000 {
            break;
        }
    }
    times.sort_by(f64::total_cmp);
    (times[times.len() / 2], last)
}

/// Runs a Python reference script (with `$DISPMIX_PYTHON`, else `python3`), passing `input` as
/// JSON on standard input, and parses the JSON it prints.
pub(crate) fn run_python_script(
    script: &str,
    input: &serde_json::Value,
) -> Result<serde_json::Value> {
    use anyhow::Context;
    use std::io::Write;
    use std::process::{Command, Stdio};
    let python = std::env::var("DISPMIX_PYTHON").unwrap_or_else(|_| "python3".into());
    let mut child = Command::new(&python)
        .args(["-c", script])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .with_context(|| format!("cannot start {python}"))?;
    child
        .stdin
        .take()
        .expect("stdin is piped")
        .write_all(input.to_string().as_bytes())?;
    let output = child.wait_with_output()?;
    if !output.status.success() {
        let err = String::from_utf8_lossy(&output.stderr);
        anyhow::bail!(
            "{python} failed (is scipy installed?): {}",
            err.lines().last().unwrap_or("")
        );
    }
    Ok(serde_json::from_slice(&output.stdout)?)
}
