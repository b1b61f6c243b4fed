//! End-to-end tests of the `dispmix` binary: exit codes, files, errors.

use std::path::Path;
use std::process::{Command, Output};

fn dispmix(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dispmix"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

fn small_case(dir: &Path, extra: &str) -> std::path::PathBuf {
    let path = dir.join("case.toml");
    std::fs::write(
        &path,
        format!("[study]\nstages = [\"pbe\"]\n[pbe]\nclasses = 30\ninitial_size = 30\ntimes_count = 20\n{extra}\n"),
    )
    .unwrap();
    path
}

#[test]
fn pbe_writes_file_and_figure() {
    let dir = tempfile::tempdir().unwrap();
    let case = small_case(dir.path(), "");
    let out = dispmix(
        &["pbe", case.to_str().unwrap(), "--out", "r.h5"],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.path().join("r.h5").exists());
    assert!(dir.path().join("r.png").metadata().unwrap().len() > 10_000);
    let (_, runs) = dispmix_cli::store::read_pbe(&dir.path().join("r.h5")).unwrap();
    assert_eq!(runs.len(), 3);
    assert_eq!(runs[0].time.len(), 21);
}

#[test]
fn bad_input_exits_2_with_a_one_line_cause() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("clases = 3", "clases"),
        ("atol = \"tiny\"", "line 7, column 8: invalid type"),
        ("rtol = 5.0", "pbe.rtol"),
        ("hamaker = [0.0]", "pbe.hamaker[0]"),
        (
            "kernel = \"table\"\nkernel_file = \"missing.csv\"",
            "missing.csv",
        ),
        (
            "[pbe.rates]\nsource = \"file\"\nfile = \"nope.csv\"",
            "nope.csv",
        ),
        ("[pbe.rates]\ntable_file = \"nope.h5\"", "nope.h5"),
    ];
    for (extra, needle) in cases {
        let case = small_case(dir.path(), extra);
        let out = dispmix(
            &["pbe", case.to_str().unwrap(), "--out", "bad.h5"],
            dir.path(),
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra}: {stderr}");
        assert!(stderr.contains(needle), "{extra}: {stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
        assert!(!dir.path().join("bad.h5").exists());
    }
    let out = dispmix(&["pbe", "--no-such-flag"], dir.path());
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn truncated_hdf5_table_is_an_input_error() {
    let dir = tempfile::tempdir().unwrap();
    let table = dir.path().join("fpt.h5");
    dispmix_cli::store::write_atomically(&table, "fpt", "", |f| {
        dispmix_cli::store::write_frequency_table(f, &[1e3, 1e5, 1e7], &[10.0, 1.0, 1e-8])
    })
    .unwrap();
    // An intact table is read.
    let case = small_case(dir.path(), "[pbe.rates]\ntable_file = \"fpt.h5\"");
    let out = dispmix(
        &["pbe", case.to_str().unwrap(), "--out", "ok.h5"],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(&table).unwrap();
    std::fs::write(&table, &bytes[..bytes.len() / 3]).unwrap();
    let out = dispmix(
        &["pbe", case.to_str().unwrap(), "--out", "bad.h5"],
        dir.path(),
    );
    assert_eq!(
        out.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

#[test]
fn case_init_round_trips_through_check() {
    let dir = tempfile::tempdir().unwrap();
    let out = dispmix(&["case", "init", "--out", "c.toml"], dir.path());
    assert!(out.status.success());
    let out = dispmix(&["case", "check", "c.toml"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let printed = String::from_utf8(out.stdout).unwrap();
    let parsed = dispmix_cli::case::Case::from_toml(&printed, "printed").unwrap();
    assert_eq!(parsed, dispmix_cli::case::Case::default());
}

#[test]
fn run_writes_the_study_folder() {
    let dir = tempfile::tempdir().unwrap();
    let case = small_case(dir.path(), "");
    let out = dispmix(
        &["--quiet", "run", case.to_str().unwrap(), "--out", "study"],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["case.toml", "pbe.h5", "figures/fig11_pbe.png"] {
        assert!(dir.path().join("study").join(f).exists(), "{f}");
    }
}

/// Tracer histories -> `dispmix fpt` -> a table the PBE stage reads: the stages chain.
#[test]
fn fpt_chains_into_pbe() {
    let dir = tempfile::tempdir().unwrap();
    let track = dir.path().join("track.h5");
    // 50 tracers, 2000 samples: a square wave whose peak rises with the tracer index.
    let (tracers, samples, dt) = (50usize, 2000usize, 1e-3);
    let stress: Vec<f64> = (0..tracers)
        .flat_map(|i| {
            (0..samples).map(move |k| {
                let peak = 1e4 * (1.0 + i as f64);
                if k % 100 < 10 {
                    peak
                } else {
                    1e3
                }
            })
        })
        .collect();
    dispmix_cli::store::write_atomically(&track, "track", "", |f| {
        dispmix_cli::store::write_track(f, dt, &stress, None, tracers)
    })
    .unwrap();
    let case = dir.path().join("case.toml");
    std::fs::write(
        &case,
        "[fpt]\nstress_min = 5e2\nstress_max = 1e6\ncount = 40\nresamples = 20\n\
         [pbe]\nclasses = 30\ninitial_size = 30\ntimes_count = 10\nt_end = 100.0\n\
         [pbe.rates]\ntable_file = \"fpt.h5\"\ninterpolation = \"linear\"\n",
    )
    .unwrap();
    let out = dispmix(
        &[
            "fpt",
            "--track",
            "track.h5",
            "--out",
            "fpt.h5",
            "--case",
            "case.toml",
        ],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for f in ["fpt.h5", "fpt.csv", "fpt.png"] {
        assert!(dir.path().join(f).exists(), "{f}");
    }
    let (sigma, freq) =
        dispmix_cli::store::read_frequency_table(&dir.path().join("fpt.h5")).unwrap();
    assert_eq!(sigma.len(), 40);
    // Below 1 kPa every sample exceeds: f = 1/dt. Above the largest peak nothing does: f = 0.
    assert_eq!(freq[0], 1.0 / dt);
    assert_eq!(*freq.last().unwrap(), 0.0);
    assert!(
        freq.windows(2).all(|w| w[1] <= w[0]),
        "frequency falls with stress"
    );
    let out = dispmix(&["pbe", "case.toml", "--out", "pbe.h5"], dir.path());
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    // A track file without /track/stress is an input error.
    let out = dispmix(&["fpt", "--track", "pbe.h5", "--out", "x.h5"], dir.path());
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("track/stress"));
}

/// An unchanged case is not recomputed; a changed parameter recomputes the stage.
#[test]
fn run_caches_unchanged_stages() {
    let dir = tempfile::tempdir().unwrap();
    let case = small_case(dir.path(), "");
    let run = |dir: &Path| dispmix(&["run", case.to_str().unwrap(), "--out", "study"], dir);
    let first = run(dir.path());
    assert!(first.status.success());
    let pbe = dir.path().join("study/pbe.h5");
    let stamp = std::fs::metadata(&pbe).unwrap().modified().unwrap();
    std::fs::remove_file(dir.path().join("study/figures/fig11_pbe.png")).unwrap();
    let second = run(dir.path());
    assert!(second.status.success());
    assert!(String::from_utf8_lossy(&second.stdout).contains("pbe: cached"));
    assert_eq!(std::fs::metadata(&pbe).unwrap().modified().unwrap(), stamp);
    assert!(
        dir.path().join("study/figures/fig11_pbe.png").exists(),
        "figure redrawn"
    );
    small_case(dir.path(), "rtol = 1e-7");
    let third = run(dir.path());
    assert!(third.status.success());
    assert!(!String::from_utf8_lossy(&third.stdout).contains("cached"));
}
