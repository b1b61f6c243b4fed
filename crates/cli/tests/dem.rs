//! End-to-end tests of `dispmix dem`: a tiny campaign with the real DEM (two sizes, a ramp
//! steep enough to break them in a few dozen steps), sharded and merged, resumed, and one run
//! on its own; bad input exits 2 naming the field.

use std::path::Path;
use std::process::{Command, Output};

use dispmix_cli::store::read_campaign;

fn dispmix(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dispmix"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

fn ok(out: Output) -> String {
    assert!(
        out.status.success(),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

const TINY: &str = "[dem]\nsizes = [4, 5]\nstructures = 1\norientations = 1\n\
hamaker = [0.966e-20]\nrecord_every = 10\n\
[dem.ramp]\nstress_rate = 1e9\nconfirm_steps = 5\nhold_steps = 10\nmax_time = 1e-3\n";

#[test]
fn tiny_campaign_shards_merge_resume_and_single() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("case.toml"), TINY).unwrap();
    let serial = ok(dispmix(
        &[
            "dem",
            "campaign",
            "case.toml",
            "--out",
            "serial.h5",
            "--runs-dir",
            "runs-serial",
        ],
        d,
    ));
    assert!(serial.contains("2 runs (2 computed, 0 reused"), "{serial}");
    for fig in ["serial_fig7.png", "serial_fig8.png", "serial_fig9.png"] {
        assert!(d.join(fig).metadata().unwrap().len() > 5_000, "{fig}");
    }
    // Shard 0 computes its run in a process of its own; shard 1 finds its run finished in the
    // serial campaign's runs folder and reads it back.
    for (k, runs_dir, computed) in [(0, "runs", 1), (1, "runs-serial", 0)] {
        let shard = format!("{k}/2");
        let part = format!("part-{k}.h5");
        let out = ok(dispmix(
            &[
                "dem",
                "campaign",
                "case.toml",
                "--shard",
                &shard,
                "--out",
                &part,
                "--runs-dir",
                runs_dir,
            ],
            d,
        ));
        let want = format!("1 runs ({computed} computed, {} reused", 1 - computed);
        assert!(out.contains(&want), "{out}");
    }
    ok(dispmix(
        &[
            "dem",
            "merge",
            "part-1.h5",
            "part-0.h5",
            "--out",
            "merged.h5",
        ],
        d,
    ));
    let (h1, case1, runs1) = read_campaign(&d.join("serial.h5")).unwrap();
    let (h2, case2, runs2) = read_campaign(&d.join("merged.h5")).unwrap();
    assert_eq!((h1, case1), (h2, case2));
    assert_eq!(runs1, runs2);
    assert_eq!(runs1.len(), 2);
    let broke = runs1
        .iter()
        .filter(|r| r.result.critical_stress.is_some())
        .count();
    assert!(broke >= 1, "{runs1:?}");
    let analysis = |p: &str| {
        let f = hdf5::File::open(d.join(p)).unwrap();
        let pl = f.group("dem/analysis/power_law").unwrap();
        ["exponent", "prefactor", "broken"]
            .map(|n| pl.dataset(n).unwrap().read_raw::<f64>().unwrap())
            .map(|v| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>())
    };
    assert_eq!(analysis("serial.h5"), analysis("merged.h5"));

    // A lost part file is rebuilt from the finished runs without recomputing them.
    std::fs::remove_file(d.join("part-0.h5")).unwrap();
    let out = ok(dispmix(
        &[
            "dem",
            "campaign",
            "case.toml",
            "--shard",
            "0/2",
            "--out",
            "part-0.h5",
            "--runs-dir",
            "runs",
        ],
        d,
    ));
    assert!(out.contains("(0 computed, 1 reused"), "{out}");

    // One run on its own gives the campaign's result for the same run, and its XYZ.
    ok(dispmix(
        &[
            "dem",
            "single",
            "case.toml",
            "--n",
            "5",
            "--hamaker",
            "0.966e-20",
            "--out",
            "one.h5",
        ],
        d,
    ));
    let one = dispmix_cli::store::read_run(&d.join("one.h5")).unwrap();
    assert_eq!(one.result.critical_stress, runs1[1].result.critical_stress);
    assert_eq!(one.result.history, runs1[1].result.history);
    assert!(one.result.snapshots.len() >= 2);
    let xyz = std::fs::read_to_string(d.join("one.xyz")).unwrap();
    assert_eq!(xyz.lines().count(), one.result.snapshots.len() * 7);
}

#[test]
fn bad_dem_input_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    std::fs::write(d.join("bad.toml"), "[dem]\norientations = 5\n").unwrap();
    std::fs::write(d.join("good.toml"), TINY).unwrap();
    let cases: [(&[&str], &str); 5] = [
        (&["dem", "campaign", "bad.toml"], "dem.orientations"),
        (
            &["dem", "campaign", "good.toml", "--shard", "2/2"],
            "--shard",
        ),
        (&["dem", "merge", "nope.h5"], "nope.h5"),
        (
            &["dem", "single", "good.toml", "--orientation", "7"],
            "--orientation",
        ),
        (&["case", "check", "bad.toml"], "dem.orientations"),
    ];
    for (args, field) in cases {
        let out = dispmix(args, d);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(field), "{args:?}: {err}");
    }
}
