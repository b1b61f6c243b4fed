//! `dispmix run` on a small whole study (Couette flow -> track -> fpt, a DEM campaign, the PBE):
//! killed with SIGKILL in the middle of the DEM campaign and rerun, it ends with exactly the
//! numbers of an uninterrupted run; and 1 and 2 threads give identical numbers.

use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// A 162-cell Couette flow at 11 positions, 30 tracers, a 12-run DEM campaign with small
/// agglomerates and a steep ramp, a 30-class PBE.
const CASE: &str = "[study]\npower_law_indices = [0.5]\npbe_power_law_index = 0.5\n\
[flow]\ngeometry = \"couette\"\ndt = 0.004\nsteps = 11\n\
[flow.couette]\nn_radial_rotor = 3\nn_radial_stator = 3\nn_theta_rotor = 24\nn_theta_stator = 30\n\
[track]\ntracers = 30\nperiods = 0.02\n\
[fpt]\nstress_min = 10.0\nstress_max = 1e5\ncount = 20\nresamples = 20\n\
[dem]\nsizes = [4, 5, 6, 7]\nstructures = 3\norientations = 1\nhamaker = [0.966e-20]\nrecord_every = 10\n\
[dem.ramp]\nstress_rate = 1e9\nconfirm_steps = 5\nhold_steps = 10\nmax_time = 1e-3\n\
[pbe]\nclasses = 30\ninitial_size = 30\ntimes_count = 20\nhamaker = [0.966e-20]\n\
[pbe.rates]\nout_of_range = \"clamp\"\n";

fn run(dir: &Path, out: &str, threads: usize) -> std::process::Child {
    Command::new(env!("CARGO_BIN_EXE_dispmix"))
        .args(["--quiet", "run", "case.toml", "--out", out])
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs")
}

fn finish(child: std::process::Child) {
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// Every numeric dataset of every HDF5 file in a study folder, by file and path.
fn datasets(dir: &Path) -> Vec<(String, Vec<f64>)> {
    fn walk(prefix: &str, group: &hdf5::Group, out: &mut Vec<(String, Vec<f64>)>) {
        for ds in group.datasets().unwrap() {
            if let Ok(v) = ds.read_raw::<f64>() {
                out.push((format!("{prefix}{}", ds.name()), v));
            }
        }
        for g in group.groups().unwrap() {
            walk(prefix, &g, out);
        }
    }
    let mut out = Vec::new();
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "h5"))
        .collect();
    files.sort();
    for f in files {
        let name = f.file_name().unwrap().to_string_lossy().into_owned();
        walk(&name, &hdf5::File::open(&f).unwrap(), &mut out);
    }
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

fn assert_identical(a: &Path, b: &Path, what: &str) {
    let (a, b) = (datasets(a), datasets(b));
    let names = |v: &[(String, Vec<f64>)]| v.iter().map(|d| d.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&a), names(&b), "{what}: different datasets");
    assert!(
        a.iter().any(|d| d.0.starts_with("dem.h5")),
        "{what}: no DEM results"
    );
    assert!(
        a.iter().any(|d| d.0.starts_with("pbe.h5")),
        "{what}: no PBE results"
    );
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        let same = x.len() == y.len()
            && x.iter()
                .zip(y)
                .all(|(p, q)| p.to_bits() == q.to_bits() || (p.is_nan() && q.is_nan()));
        assert!(same, "{what}: {name} differs");
    }
}

#[test]
fn killed_mid_stage_and_rerun_equals_an_uninterrupted_run() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("case.toml"), CASE).unwrap();
    finish(run(d, "whole", 2));

    // Kill once the DEM campaign has finished some runs but not all.
    let mut child = run(d, "killed", 2);
    let runs = d.join("killed/dem.runs");
    let started = Instant::now();
    let killed = loop {
        let done = std::fs::read_dir(&runs)
            .map(|r| {
                r.filter(|e| {
                    e.as_ref()
                        .unwrap()
                        .path()
                        .extension()
                        .is_some_and(|x| x == "h5")
                })
                .count()
            })
            .unwrap_or(0);
        if done >= 2 {
            child.kill().unwrap(); // SIGKILL
            child.wait().unwrap();
            break true;
        }
        if child.try_wait().unwrap().is_some() || started.elapsed() > Duration::from_secs(300) {
            break false;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    assert!(
        killed,
        "the run ended before it could be killed mid-campaign"
    );
    assert!(!d.join("killed/pbe.h5").exists(), "killed before the PBE");
    let log = std::fs::read_to_string(d.join("killed/dispmix.log")).unwrap();
    assert!(
        log.contains("dem: started") && !log.contains("dem: finished"),
        "{log}"
    );

    let rerun = run(d, "killed", 2);
    finish(rerun);
    let log = std::fs::read_to_string(d.join("killed/dispmix.log")).unwrap();
    assert!(log.contains("flow n0.5: cached"), "{log}");
    assert!(log.contains("reused"), "{log}");
    assert_identical(&d.join("whole"), &d.join("killed"), "resumed run");

    // The same study on one thread.
    finish(run(d, "one", 1));
    assert_identical(&d.join("whole"), &d.join("one"), "1 vs 2 threads");
}
