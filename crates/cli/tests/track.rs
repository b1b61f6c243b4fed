//! End-to-end tests of `dispmix track`: flow -> track -> fpt on a small Couette case, the
//! in-process path, caching and bad input; a run over two rotor periods killed with SIGKILL
//! after a few checkpoints and rerun continues from the last one and writes a file whose
//! datasets are bit for bit those of an uninterrupted run.

use std::path::Path;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

fn dispmix(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dispmix"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

fn ok(out: &Output) -> String {
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// A 162-cell Couette cell (inner cylinder at 30 rpm: one revolution in 2 s) stored at 11
/// positions 4 ms apart, and 30 tracers over 0.02 revolutions (11 records).
const CASE: &str =
    "[flow]\ngeometry = \"couette\"\npower_law_index = 0.5\ndt = 0.004\nsteps = 11\n\
[flow.couette]\nn_radial_rotor = 3\nn_radial_stator = 3\nn_theta_rotor = 24\nn_theta_stator = 30\n\
[track]\ntracers = 30\nperiods = 0.02\n\
[fpt]\nstress_min = 10.0\nstress_max = 1e5\ncount = 20\nresamples = 20\n";

#[test]
fn track_chains_from_flow_into_fpt() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("case.toml"), CASE).unwrap();
    ok(&dispmix(&["flow", "case.toml", "--out", "flow.h5"], d));
    let text = ok(&dispmix(
        &[
            "track",
            "case.toml",
            "--flow",
            "flow.h5",
            "--out",
            "track.h5",
        ],
        d,
    ));
    assert!(text.contains("30 tracers x 11 records"), "{text}");
    assert!(text.contains("put-backs"), "{text}");
    for fig in ["track-trajectories.png", "track-stress.png"] {
        assert!(d.join(fig).metadata().unwrap().len() > 10_000, "{fig}");
    }
    // The file: shapes, units, the put-back count.
    let f = hdf5::File::open(d.join("track.h5")).unwrap();
    let g = f.group("track").unwrap();
    assert_eq!(
        f.dataset("track/position").unwrap().shape(),
        vec![30, 11, 2]
    );
    assert_eq!(f.dataset("track/stress").unwrap().shape(), vec![30, 11]);
    assert_eq!(f.dataset("track/put_backs").unwrap().shape(), vec![30]);
    let units: hdf5::types::VarLenUnicode = f
        .dataset("track/stress")
        .unwrap()
        .attr("units")
        .unwrap()
        .read_scalar()
        .unwrap();
    assert_eq!(units.as_str(), "Pa");
    let total: u64 = g.attr("put_backs").unwrap().read_scalar().unwrap();
    let per: Vec<u32> = f.dataset("track/put_backs").unwrap().read_raw().unwrap();
    assert_eq!(total, per.iter().map(|&n| u64::from(n)).sum::<u64>());
    let stress: Vec<f64> = f.dataset("track/stress").unwrap().read_raw().unwrap();
    assert!(stress.iter().all(|s| s.is_finite() && *s > 0.0));
    drop(f);
    // Unchanged inputs: cached.
    let again = ok(&dispmix(
        &[
            "track",
            "case.toml",
            "--flow",
            "flow.h5",
            "--out",
            "track.h5",
        ],
        d,
    ));
    assert!(again.contains("cached"), "{again}");
    // The chain into fpt.
    let fpt = ok(&dispmix(
        &[
            "fpt",
            "--track",
            "track.h5",
            "--out",
            "fpt.h5",
            "--case",
            "case.toml",
        ],
        d,
    ));
    assert!(fpt.contains("30 trajectories x 11 samples"), "{fpt}");
    assert!(d.join("fpt.csv").exists() && d.join("fpt.png").exists());
    // Several tables in one Fig. 10 (here the same one twice, as two fluids would be).
    ok(&dispmix(
        &[
            "fpt-figure",
            "fpt.h5",
            "fpt.h5",
            "--label",
            "n = 0.5",
            "--label",
            "again",
            "--out",
            "fig10.png",
        ],
        d,
    ));
    assert!(d.join("fig10.png").metadata().unwrap().len() > 10_000);
    let out = dispmix(&["fpt-figure", "fpt.h5", "--label", "a", "--label", "b"], d);
    assert_eq!(out.status.code(), Some(2));
    // In-process on the same case: the same histories up to the flow solver's tolerance (its
    // refactorisation schedule follows measured times, so two solves of a position agree to the
    // Picard tolerance, 1e-6, not bit for bit; the bitwise comparison on one flow is the unit
    // test `in_process_and_stored_paths_give_the_same_histories`).
    ok(&dispmix(&["track", "case.toml", "--out", "direct.h5"], d));
    let read = |name: &str, set: &str| -> Vec<f64> {
        hdf5::File::open(d.join(name))
            .unwrap()
            .dataset(set)
            .unwrap()
            .read_raw()
            .unwrap()
    };
    for set in [
        "track/stress",
        "track/position",
        "track/mixing_index",
        "track/time",
    ] {
        let (a, b) = (read("track.h5", set), read("direct.h5", set));
        let scale = a.iter().fold(0.0f64, |m, x| m.max(x.abs()));
        let worst = a
            .iter()
            .zip(&b)
            .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
        assert_eq!(a.len(), b.len());
        assert!(worst <= 1e-5 * scale, "{set}: {worst} of {scale}");
    }
}

#[test]
fn bad_track_input_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("case.toml"), "[track]\nscheme = \"leapfrog\"\n").unwrap();
    let out = dispmix(&["track", "case.toml", "--flow", "none.h5"], d);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("track.scheme"), "{err}");
    std::fs::write(d.join("case.toml"), "[track]\ntracers = 10\n").unwrap();
    let out = dispmix(&["track", "case.toml", "--flow", "none.h5"], d);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("none.h5"));
}

/// A 162-cell Couette cell (inner cylinder at 30 rpm: one revolution in 2 s) stored at 51
/// positions 80 ms apart, and 300 tracers over two revolutions (51 records).
const RESUME_CASE: &str =
    "[flow]\ngeometry = \"couette\"\npower_law_index = 0.5\ndt = 0.08\nsteps = 51\n\
[flow.couette]\nn_radial_rotor = 3\nn_radial_stator = 3\nn_theta_rotor = 24\nn_theta_stator = 30\n\
[track]\ntracers = 300\nperiods = 2.0\n";

/// `dispmix track` through flow.h5 into `out`, checkpointing every `seconds`.
fn track_args<'a>(out: &'a str, seconds: &'a str) -> Vec<&'a str> {
    vec![
        "track",
        "case.toml",
        "--flow",
        "flow.h5",
        "--out",
        out,
        "--checkpoint-seconds",
        seconds,
    ]
}

/// Every dataset of the `/track` group, as raw bits, by name.
fn datasets(path: &Path) -> Vec<(String, Vec<u64>)> {
    let f = hdf5::File::open(path).unwrap();
    let g = f.group("track").unwrap();
    let mut out: Vec<(String, Vec<u64>)> = g
        .datasets()
        .unwrap()
        .into_iter()
        .map(|ds| {
            let bits = match ds.read_raw::<f64>() {
                Ok(v) => v.iter().map(|x| x.to_bits()).collect(),
                Err(_) => ds
                    .read_raw::<u32>()
                    .unwrap()
                    .iter()
                    .map(|&x| u64::from(x))
                    .collect(),
            };
            (ds.name(), bits)
        })
        .collect();
    out.sort();
    out
}

fn parts_in(dir: &Path) -> usize {
    std::fs::read_dir(dir)
        .map(|r| {
            r.filter(|e| {
                let name = e.as_ref().unwrap().file_name();
                let name = name.to_string_lossy();
                name.starts_with("part_") && name.ends_with(".h5")
            })
            .count()
        })
        .unwrap_or(0)
}

#[test]
fn killed_tracking_run_resumes_to_the_same_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("case.toml"), RESUME_CASE).unwrap();
    ok(&dispmix(
        &["--quiet", "flow", "case.toml", "--out", "flow.h5"],
        d,
    ));
    // Uninterrupted, checkpointing every 30 s (the default: none in so short a run).
    let text = ok(&dispmix(&track_args("whole.h5", "30"), d));
    assert!(text.contains("300 tracers x 51 records"), "{text}");
    assert!(
        !d.join("whole.h5.parts").exists(),
        "parts removed when done"
    );

    // Checkpointing after every record, killed once a few checkpoints are in.
    let mut child = Command::new(env!("CARGO_BIN_EXE_dispmix"))
        .args(track_args("killed.h5", "0"))
        .current_dir(d)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let parts = d.join("killed.h5.parts");
    let started = Instant::now();
    let killed = loop {
        if parts_in(&parts) >= 3 {
            child.kill().unwrap(); // SIGKILL
            child.wait().unwrap();
            break true;
        }
        if child.try_wait().unwrap().is_some() || started.elapsed() > Duration::from_secs(120) {
            break false;
        }
        std::thread::sleep(Duration::from_millis(1));
    };
    assert!(killed, "the run ended before it could be killed");
    assert!(!d.join("killed.h5").exists(), "killed before the end");
    let done = parts_in(&parts);
    assert!((3..50).contains(&done), "{done} parts");

    let text = ok(&dispmix(&track_args("killed.h5", "0"), d));
    let resumed: usize = text
        .split("resumed after ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("no resume in: {text}"));
    assert!(
        resumed >= done,
        "resumed after {resumed} records, {done} parts"
    );
    assert!(!parts.exists(), "parts removed when done");
    let (a, b) = (
        datasets(&d.join("whole.h5")),
        datasets(&d.join("killed.h5")),
    );
    let names: Vec<&str> = a.iter().map(|x| x.0.as_str()).collect();
    assert!(
        names.contains(&"/track/position")
            && names.contains(&"/track/stress")
            && names.contains(&"/track/put_backs"),
        "{names:?}"
    );
    assert_eq!(
        names,
        b.iter().map(|x| x.0.as_str()).collect::<Vec<_>>(),
        "the same datasets"
    );
    for ((name, x), (_, y)) in a.iter().zip(&b) {
        assert!(x == y, "{name} differs after the resume");
    }

    // Parts of another case are not reused: a stale folder with a foreign fingerprint is cleared.
    std::fs::create_dir_all(d.join("other.h5.parts")).unwrap();
    std::fs::write(d.join("other.h5.parts/fingerprint"), "not this case").unwrap();
    std::fs::copy(d.join("whole.h5"), d.join("other.h5.parts/part_000000.h5")).unwrap();
    let text = ok(&dispmix(&track_args("other.h5", "0"), d));
    assert!(!text.contains("resumed"), "{text}");
    assert_eq!(datasets(&d.join("whole.h5")), datasets(&d.join("other.h5")));
}
