//! Reliability of `dispmix run`: determinism across thread counts, the report, the summary.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn dispmix(args: &[&str], dir: &Path, threads: usize) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dispmix"))
        .args(args)
        .current_dir(dir)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("the binary runs")
}

fn small_case(dir: &Path) -> PathBuf {
    let path = dir.join("case.toml");
    std::fs::write(
        &path,
        "[study]\nstages = [\"pbe\"]\n[pbe]\nclasses = 40\ninitial_size = 40\ntimes_count = 20\n",
    )
    .unwrap();
    path
}

/// Every numeric dataset of an HDF5 file, by path, as f64 (integers converted exactly).
fn datasets(path: &Path) -> Vec<(String, Vec<f64>)> {
    fn walk(group: &hdf5::Group, out: &mut Vec<(String, Vec<f64>)>) {
        for ds in group.datasets().unwrap() {
            if let Ok(v) = ds.read_raw::<f64>() {
                out.push((ds.name(), v));
            }
        }
        for g in group.groups().unwrap() {
            walk(&g, out);
        }
    }
    let file = hdf5::File::open(path).unwrap();
    let mut out = Vec::new();
    walk(&file, &mut out);
    out.sort_by(|a, b| a.0.cmp(&b.0));
    out
}

/// The same case gives bit-identical numbers with 1 and with 2 threads.
#[test]
fn one_and_two_threads_give_identical_numbers() {
    let dir = tempfile::tempdir().unwrap();
    let case = small_case(dir.path());
    let case = case.to_str().unwrap();
    for (threads, out) in [(1, "one"), (2, "two")] {
        let run = dispmix(&["--quiet", "run", case, "--out", out], dir.path(), threads);
        assert!(
            run.status.success(),
            "{}",
            String::from_utf8_lossy(&run.stderr)
        );
    }
    let mut compared = 0;
    for entry in std::fs::read_dir(dir.path().join("one")).unwrap() {
        let name = entry.unwrap().file_name();
        if !name.to_string_lossy().ends_with(".h5") {
            continue;
        }
        let a = datasets(&dir.path().join("one").join(&name));
        let b = datasets(&dir.path().join("two").join(&name));
        assert_eq!(a.len(), b.len());
        for ((na, va), (nb, vb)) in a.iter().zip(&b) {
            assert_eq!(na, nb);
            let same =
                va.len() == vb.len() && va.iter().zip(vb).all(|(x, y)| x.to_bits() == y.to_bits());
            assert!(same, "{} differs between 1 and 2 threads in {:?}", na, name);
            compared += 1;
        }
    }
    assert!(compared > 0, "no dataset compared");
}

/// `dispmix report` lists the stages, our values beside the paper's, and the figures.
#[test]
fn report_collects_the_study() {
    let dir = tempfile::tempdir().unwrap();
    let case = small_case(dir.path());
    let run = dispmix(
        &["--quiet", "run", case.to_str().unwrap(), "--out", "study"],
        dir.path(),
        2,
    );
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(dir.path().join("study/summary.json")).unwrap(),
    )
    .unwrap();
    assert_eq!(summary["stages"][0]["stage"], "pbe");
    assert_eq!(summary["stages"][0]["status"], "computed");
    let report = dispmix(&["report", "study"], dir.path(), 2);
    assert!(report.status.success());
    let md = std::fs::read_to_string(dir.path().join("study/report.md")).unwrap();
    assert!(md.contains("| pbe | computed |"), "{md}");
    assert!(md.contains("fine_mass_fraction"), "{md}");
    assert!(md.contains("](figures/fig11_pbe.png)"), "{md}");
    let log = std::fs::read_to_string(dir.path().join("study/dispmix.log")).unwrap();
    assert!(log.contains("pbe: finished"), "{log}");
}

/// A folder that holds no study is an input error (exit 2).
#[test]
fn report_on_an_empty_folder_is_an_input_error() {
    let dir = tempfile::tempdir().unwrap();
    let out = dispmix(&["report", "."], dir.path(), 1);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("summary.json"));
}
