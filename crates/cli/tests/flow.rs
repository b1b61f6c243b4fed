//! End-to-end tests of the flow stage on a small Couette annulus: the file and its layout, the
//! XDMF sidecar, resuming a killed run, caching, bad input.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use dispmix_cli::case::Case;
use dispmix_cli::stages::dem::campaign::Shard;
use dispmix_cli::stages::flow::{parts_dir, run, RunOptions};
use dispmix_cli::store::flow::{FlowFile, CELL_FIELDS, NODE_INTERFACE};
use flow::NoProgress;

fn dispmix(args: &[&str], dir: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_dispmix"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs")
}

/// A 162-cell Couette case; `extra` lines go into `[flow]`.
fn couette_toml(extra: &str) -> String {
    // Keys set in `extra` replace the base ones.
    let base: String = ["geometry = \"couette\"", "power_law_index = 0.5"]
        .iter()
        .filter(|line| {
            let key = line.split(' ').next().unwrap();
            !extra.lines().any(|l| l.starts_with(&format!("{key} ")))
        })
        .map(|l| format!("{l}\n"))
        .collect();
    format!(
        "[flow]\n{base}{extra}\n\
         [flow.couette]\nn_radial_rotor = 3\nn_radial_stator = 3\nn_theta_rotor = 24\n\
         n_theta_stator = 30\n"
    )
}

fn write_case(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("case.toml");
    std::fs::write(&path, text).unwrap();
    path
}

#[test]
fn flow_writes_a_readable_file_with_units_and_a_valid_xdmf() {
    let dir = tempfile::tempdir().unwrap();
    let case = write_case(
        dir.path(),
        &couette_toml("steps = 3\nsingle_precision = true"),
    );
    let out = dispmix(
        &["flow", case.to_str().unwrap(), "--out", "f.h5"],
        dir.path(),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for name in ["f.h5", "f.xdmf", "f.csv", "f-maps.png", "f-cdf.png"] {
        assert!(dir.path().join(name).exists(), "{name}: {stdout}");
    }
    assert!(!parts_dir(&dir.path().join("f.h5")).exists());

    let path = dir.path().join("f.h5");
    let file = FlowFile::open(&path).unwrap();
    assert_eq!(file.n_steps(), 3);
    assert_eq!(file.attr("geometry").unwrap(), "couette");
    assert_eq!(file.number("power_law_index").unwrap(), 0.5);
    let omega = file.mesh().zone_omega[1];
    for i in 0..3 {
        let t = file.tracking_step(i).unwrap();
        assert!((t.time - i as f64 * 1e-3).abs() < 1e-15);
        assert!((t.zone_angles[1] - omega * t.time).abs() < 1e-15);
        for (zone, values) in file.tracking_zones().iter().zip(&t.values) {
            assert_eq!(zone.nodes.len(), values.len());
            assert!(values.iter().flatten().all(|v| v.is_finite()));
        }
    }
    // Both zones have interface nodes: one per face on their side of the circle.
    for (z, n) in [(0, 30), (1, 24)] {
        let zone = &file.tracking_zones()[z];
        assert_eq!(
            zone.kind.iter().filter(|&&k| k == NODE_INTERFACE).count(),
            n
        );
    }
    let d = file.distributions().unwrap();
    assert!((d.lambda_cdf.last().unwrap() - 1.0).abs() < 1e-12);
    assert!(d.stress_cdf.windows(2).all(|w| w[1] >= w[0]));
    assert!(d.mean_lambda > 0.0 && d.mean_lambda < 1.0);

    // Every dataset has units and a description; cell fields are f32 as asked.
    let h5 = hdf5::File::open(&path).unwrap();
    let step = h5.group("steps/000002").unwrap();
    for (name, units, _) in CELL_FIELDS {
        let ds = step.dataset(name).unwrap();
        let u: hdf5::types::VarLenUnicode = ds.attr("units").unwrap().read_scalar().unwrap();
        assert_eq!(u.as_str(), units);
        assert_eq!(ds.dtype().unwrap().size(), 4, "{name}");
    }
    for name in [
        "mesh/vertices",
        "mesh/cell_zone",
        "tracking/zone_1/nodes",
        "distributions/stress_cdf",
    ] {
        let ds = h5.dataset(name).unwrap();
        assert!(
            ds.attr("units").is_ok() && ds.attr("description").is_ok(),
            "{name}"
        );
    }

    // The XDMF references only datasets that exist, with the shapes it states.
    let xdmf = std::fs::read_to_string(dir.path().join("f.xdmf")).unwrap();
    let mut refs = 0;
    for item in xdmf.split("<DataItem ").skip(1) {
        let dims: Vec<usize> = item
            .split("Dimensions=\"")
            .nth(1)
            .unwrap()
            .split('"')
            .next()
            .unwrap()
            .split(' ')
            .map(|d| d.parse().unwrap())
            .collect();
        let target = item.split('>').nth(1).unwrap().split('<').next().unwrap();
        let ds_path = target
            .strip_prefix("f.h5:/")
            .expect("relative to the h5 file");
        let ds = h5
            .dataset(ds_path)
            .unwrap_or_else(|_| panic!("{ds_path} missing"));
        assert_eq!(ds.shape(), dims, "{ds_path}");
        refs += 1;
    }
    assert_eq!(refs, 3 * (3 + CELL_FIELDS.len()));

    // Unchanged case: cached.
    let again = dispmix(
        &["flow", case.to_str().unwrap(), "--out", "f.h5"],
        dir.path(),
    );
    assert!(again.status.success());
    assert!(String::from_utf8_lossy(&again.stdout).contains("cached"));
}

/// Two flow files with `steps` stored steps at the same times and every cell field equal to 1e-7
/// of its largest magnitude (a quasi-steady position re-solved from rest agrees to the Picard
/// tolerance, 1e-10 in these cases).
fn assert_files_agree(a: &Path, b: &Path, steps: usize, what: &str) {
    let (a, b) = (FlowFile::open(a).unwrap(), FlowFile::open(b).unwrap());
    assert_eq!(a.n_steps(), steps);
    assert_eq!(a.times(), b.times());
    for i in 0..steps {
        let (ra, rb) = (a.step(i).unwrap(), b.step(i).unwrap());
        for ((name, ..), (fa, fb)) in CELL_FIELDS.iter().zip(ra.cells.iter().zip(&rb.cells)) {
            let scale = fa.iter().fold(0.0f64, |m, x| m.max(x.abs())).max(1e-300);
            let diff = fa
                .iter()
                .zip(fb)
                .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(
                diff <= 1e-7 * scale,
                "{what} step {i} {name}: {diff:e} of {scale:e}"
            );
        }
    }
}

/// Runs `case` into `out`, stopping after `stop` stored steps when given.
fn run_case(case: &Case, out: &Path, resume: bool, stop: Option<usize>) -> anyhow::Result<usize> {
    let bar = indicatif::ProgressBar::hidden();
    run(
        case,
        out,
        RunOptions {
            resume,
            stop_after: stop,
            shard: None,
        },
        &NoProgress,
        &bar,
    )
    .map(|o| o.resumed)
}

/// A run killed after some stored steps and resumed gives the uninterrupted run's file: in the
/// transient mode (restarted from the two stored levels) and the quasi-steady one (each position
/// solved alone; the tolerance is tight so that the cold restart agrees to 1e-7).
#[test]
fn resume_after_a_kill_equals_an_uninterrupted_run() {
    for mode in ["transient", "quasi-steady"] {
        let dir = tempfile::tempdir().unwrap();
        let toml = couette_toml(&format!(
            "mode = \"{mode}\"\nsteps = 5\nstore_every = 2\ntolerance = 1e-10\ndt = 0.05"
        ));
        let case = Case::from_toml(&toml, "test").unwrap();
        let whole = dir.path().join("whole.h5");
        assert_eq!(run_case(&case, &whole, false, None).unwrap(), 0);
        let part = dir.path().join("part.h5");
        let err = run_case(&case, &part, false, Some(2)).unwrap_err();
        assert!(format!("{err:#}").contains("--resume"), "{err:#}");
        assert!(!part.exists() && parts_dir(&part).exists());
        assert_eq!(run_case(&case, &part, true, None).unwrap(), 2, "{mode}");
        assert!(!parts_dir(&part).exists());
        assert_files_agree(&whole, &part, 3, mode);
        // Without --resume the parts are discarded and the run starts over.
        let err = run_case(&case, &dir.path().join("p2.h5"), false, Some(1)).unwrap_err();
        assert!(format!("{err:#}").contains("1 of 3"), "{err:#}");
        assert_eq!(
            run_case(&case, &dir.path().join("p2.h5"), false, None).unwrap(),
            0
        );
    }
}

#[test]
fn bad_flow_input_exits_2_naming_the_field() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        ("geometry = \"cube\"", "flow.geometry"),
        ("mode = \"steady\"", "flow.mode"),
        ("power_law_index = 0.0", "flow.power_law_index"),
        ("store_every = 0", "flow.store_every"),
        ("dt = -1.0", "flow.dt"),
        ("shear_rate_max = 1e-3", "flow.shear_rate_max"),
        ("mode = \"transient\"\nsteps = 1", "flow.steps"),
        ("mode = \"transient\"\nsteps = 4\nlanes = 2", "flow.lanes"),
        ("lanes = 5000", "flow.lanes"),
        ("bogus = 1", "bogus"),
    ];
    for (extra, needle) in cases {
        let case = write_case(dir.path(), &couette_toml(extra));
        let out = dispmix(
            &["flow", case.to_str().unwrap(), "--out", "bad.h5"],
            dir.path(),
        );
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{extra}: {stderr}");
        assert!(stderr.contains(needle), "{extra}: {stderr}");
        assert!(!dir.path().join("bad.h5").exists());
    }
    let case = write_case(
        dir.path(),
        "[flow]\ngeometry = \"couette\"\n[flow.couette]\nr_interface = 0.3\n",
    );
    let out = dispmix(
        &["flow", case.to_str().unwrap(), "--out", "bad.h5"],
        dir.path(),
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("flow.couette.r_interface"), "{stderr}");
    let case = write_case(dir.path(), "[flow.mixer]\ncentre_distance = 0.5\n");
    let out = dispmix(&["case", "check", case.to_str().unwrap()], dir.path());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("flow.mixer.centre_distance"), "{stderr}");
}

#[test]
fn case_init_writes_each_geometry() {
    let dir = tempfile::tempdir().unwrap();
    for g in ["mixer", "couette", "channel"] {
        let name = format!("{g}.toml");
        let out = dispmix(&["case", "init", "--geometry", g, "-o", &name], dir.path());
        assert!(out.status.success());
        let case = Case::load(&dir.path().join(&name)).unwrap();
        assert_eq!(case.flow.geometry, g);
        let mut expect = Case::default();
        expect.flow.geometry = g.into();
        assert_eq!(case, expect, "{g}");
        let out = dispmix(&["case", "check", &name], dir.path());
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    let out = dispmix(&["case", "init", "--geometry", "cube"], dir.path());
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn flow_cdf_draws_several_files() {
    let dir = tempfile::tempdir().unwrap();
    let mut names = Vec::new();
    for n in ["0.4", "0.8"] {
        let toml = couette_toml("steps = 1")
            .replace("power_law_index = 0.5", &format!("power_law_index = {n}"));
        let case = write_case(dir.path(), &toml);
        let name = format!("n{n}.h5");
        let out = dispmix(
            &["flow", case.to_str().unwrap(), "--out", &name, "-q"],
            dir.path(),
        );
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        names.push(name);
    }
    let out = dispmix(
        &["flow-cdf", &names[0], &names[1], "--out", "fig4.png"],
        dir.path(),
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(dir.path().join("fig4.png").metadata().unwrap().len() > 10_000);
    // A smaller n thins the fluid where it shears most: a lower mean stress.
    let d: Vec<f64> = names
        .iter()
        .map(|n| {
            FlowFile::open(&dir.path().join(n))
                .unwrap()
                .distributions()
                .unwrap()
                .mean_stress
        })
        .collect();
    assert!(d[0] < d[1], "{d:?}");
}

/// The transient restart on a flow with history: a coarse mixer with a thin fluid (inertia
/// matters at dt = 0.01 s), killed after two stored levels and resumed, against the
/// uninterrupted run. Release only (the mixer's sparse LU is too slow unoptimised).
#[test]
#[cfg_attr(debug_assertions, ignore)]
fn transient_mixer_resume_equals_an_uninterrupted_run() {
    let toml = "[flow]\ngeometry = \"mixer\"\nmode = \"transient\"\npower_law_index = 1.0\n\
                consistency = 10.0\nsteps = 6\nstore_every = 2\ndt = 0.01\ntolerance = 1e-10\n\
                [flow.mixer]\nresolution = 0.1\n";
    let case = Case::from_toml(toml, "test").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let whole = dir.path().join("whole.h5");
    run_case(&case, &whole, false, None).unwrap();
    let part = dir.path().join("part.h5");
    assert!(run_case(&case, &part, false, Some(2)).is_err());
    assert_eq!(run_case(&case, &part, true, None).unwrap(), 2);
    let (a, b) = (
        FlowFile::open(&whole).unwrap(),
        FlowFile::open(&part).unwrap(),
    );
    let ua = a.cell_field(2, "u").unwrap();
    let ub = b.cell_field(2, "u").unwrap();
    let scale = ua.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let diff = ua
        .iter()
        .zip(&ub)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    // The flow does change between the stored levels (so the history matters)...
    let u0 = a.cell_field(1, "u").unwrap();
    let change = ua
        .iter()
        .zip(&u0)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    println!("resume difference {diff:e}, change between levels {change:e}, scale {scale:e}");
    assert!(change > 1e-3 * scale, "{change:e}");
    // ... and the resumed run reproduces it to the solver tolerance.
    assert!(diff <= 1e-7 * scale, "{diff:e} of {scale:e}");
}

/// Shards of the quasi-steady positions, solved apart (as on several machines sharing the
/// folder), then assembled with --resume, give the serial file: the same positions and times, the
/// fields to the Picard tolerance (a shard starts its block from rest).
#[test]
fn flow_shards_assemble_into_the_serial_file() {
    let dir = tempfile::tempdir().unwrap();
    let d = dir.path();
    write_case(
        d,
        &couette_toml("mode = \"quasi-steady\"\nsteps = 6\ntolerance = 1e-10\ndt = 0.05"),
    );
    let ok = |out: Output| {
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        String::from_utf8_lossy(&out.stdout).into_owned()
    };
    ok(dispmix(&["flow", "case.toml", "--out", "serial.h5"], d));
    let text = ok(dispmix(
        &["flow", "case.toml", "--out", "sharded.h5", "--shard", "1/3"],
        d,
    ));
    assert!(text.contains("2 positions"), "{text}");
    assert!(!d.join("sharded.h5").exists(), "a shard does not assemble");
    for k in ["0/3", "2/3"] {
        ok(dispmix(
            &["flow", "case.toml", "--out", "sharded.h5", "--shard", k],
            d,
        ));
    }
    ok(dispmix(
        &["flow", "case.toml", "--out", "sharded.h5", "--resume"],
        d,
    ));
    assert_files_agree(&d.join("serial.h5"), &d.join("sharded.h5"), 6, "sharded");
    // Transient steps depend on each other: sharding them is an input error.
    write_case(d, &couette_toml("mode = \"transient\"\nsteps = 4"));
    let out = dispmix(&["flow", "case.toml", "--out", "t.h5", "--shard", "0/2"], d);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("quasi-steady"));
}

/// The mixer's quasi-steady positions solved in three lanes at once (each block warm-started
/// along itself, its first position from rest) give the one-lane file to the Picard tolerance
/// (1e-12: the viscosity of the near-stagnant cells, `k gdot^(n - 1)` at tiny `gdot`, amplifies
/// the velocity's last digits);
/// a three-lane run killed after some positions and resumed continues each block where it
/// stopped and gives the same file. Release only (the mixer's factorisation is slow
/// unoptimised).
#[test]
#[cfg_attr(debug_assertions, ignore)]
fn mixer_lanes_give_the_one_lane_file() {
    let toml = |lanes: usize| {
        format!(
            "[flow]\ngeometry = \"mixer\"\npower_law_index = 0.4\nsteps = 7\ndt = 0.01\n\
             tolerance = 1e-12\nlanes = {lanes}\n[flow.mixer]\nresolution = 0.3\n"
        )
    };
    let one = Case::from_toml(&toml(1), "test").unwrap();
    let three = Case::from_toml(&toml(3), "test").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let serial = dir.path().join("serial.h5");
    run_case(&one, &serial, false, None).unwrap();
    let lanes = dir.path().join("lanes.h5");
    run_case(&three, &lanes, false, None).unwrap();
    assert_files_agree(&serial, &lanes, 7, "three lanes");
    // The tracking nodes come from the first position whichever lane finishes first: the same
    // bits.
    let zones = |p: &Path| {
        let f = FlowFile::open(p).unwrap();
        f.tracking_zones()
            .iter()
            .map(|z| z.nodes.clone())
            .collect::<Vec<_>>()
    };
    assert_eq!(zones(&serial), zones(&lanes));
    // The positions do differ (the rotors turn 1.8 degrees between them), so the lanes'
    // blocks are not copies of one flow.
    let f = FlowFile::open(&serial).unwrap();
    let (u0, u6) = (f.cell_field(0, "u").unwrap(), f.cell_field(6, "u").unwrap());
    let scale = u0.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let change = u0
        .iter()
        .zip(&u6)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(change > 1e-3 * scale, "{change:e} of {scale:e}");
    let killed = dir.path().join("killed.h5");
    let err = run_case(&three, &killed, false, Some(4)).unwrap_err();
    assert!(format!("{err:#}").contains("--resume"), "{err:#}");
    assert_eq!(run_case(&three, &killed, true, None).unwrap(), 4);
    assert_files_agree(&serial, &killed, 7, "three lanes, killed and resumed");
}

/// The positions past the first eighth of a turn start from the images of earlier ones
/// (`flow.mirror`, the default: reversed point reflections, then mirror images a quarter turn
/// on): on a coarse mixer with positions 9 degrees apart (a quarter turn is 10 of them) the
/// file agrees with the one solved without them to the Picard tolerance, in one lane, two
/// lanes, two shards and single precision, the positions from images take a fraction of the iterations, and a
/// run killed among the mirrored positions and resumed gives the same file. Release only.
#[test]
#[cfg_attr(debug_assertions, ignore)]
fn mirrored_positions_give_the_file_solved_without_them() {
    let toml = |mirror: bool, lanes: usize| {
        format!(
            "[flow]\ngeometry = \"mixer\"\npower_law_index = 0.4\nsteps = 14\ndt = 0.05\n\
             tolerance = 1e-12\nmirror = {mirror}\nlanes = {lanes}\n\
             [flow.mixer]\nresolution = 0.5\n"
        )
    };
    let with = Case::from_toml(&toml(true, 1), "test").unwrap();
    let without = Case::from_toml(&toml(false, 1), "test").unwrap();
    let dir = tempfile::tempdir().unwrap();
    let plain = dir.path().join("plain.h5");
    run_case(&without, &plain, false, None).unwrap();
    let mirrored = dir.path().join("mirrored.h5");
    run_case(&with, &mirrored, false, None).unwrap();
    assert_files_agree(&plain, &mirrored, 14, "mirrored");
    let iterations = |p: &Path| {
        let f = FlowFile::open(p).unwrap();
        (0..14)
            .map(|i| f.step(i).unwrap().iterations)
            .collect::<Vec<_>>()
    };
    let (a, b) = (iterations(&plain), iterations(&mirrored));
    println!("iterations without the mirror {a:?}, with {b:?}");
    // A quarter turn is 10 positions: 0 ..= 5 start from their neighbours, 6 ..= 9 from the
    // reversed point reflections of 4 ..= 1, 10 ..= 13 from the mirror images of 0 ..= 3.
    assert_eq!(a[..6], b[..6], "the first eighth of a turn is solved alike");
    let (sa, sb): (usize, usize) = (a[6..].iter().sum(), b[6..].iter().sum());
    // (About a tenth; a third while a guess's pressure level was not that of the solver.)
    assert!(
        5 * sb < sa,
        "positions from images took {sb} iterations, solved ones {sa}"
    );
    // Two lanes, each with the same slice of both quarter turns.
    let two = dir.path().join("two.h5");
    run_case(
        &Case::from_toml(&toml(true, 2), "test").unwrap(),
        &two,
        false,
        None,
    )
    .unwrap();
    assert_files_agree(&plain, &two, 14, "mirrored, two lanes");
    // In single precision the file is `f32` and so are the parts' steps, but the parts of the
    // positions the images start from keep their `f64` state beside (`restart`): the images
    // start from the same bits as in `f64`, so they take the same iterations, one by one.
    let single = dir.path().join("single.h5");
    let toml_single = toml(true, 1).replace("[flow]\n", "[flow]\nsingle_precision = true\n");
    let single_case = Case::from_toml(&toml_single, "test").unwrap();
    run_case(&single_case, &single, false, None).unwrap();
    assert_files_agree(&plain, &single, 14, "mirrored, single precision");
    assert_eq!(iterations(&single), b, "single precision");
    let killed_single = dir.path().join("killed-single.h5");
    assert!(run_case(&single_case, &killed_single, false, Some(12)).is_err());
    for s in 0..12 {
        let part =
            hdf5::File::open(parts_dir(&killed_single).join(format!("step_{s:06}.h5"))).unwrap();
        let u = part.dataset("step/u").unwrap();
        assert_eq!(u.dtype().unwrap().size(), 4, "part {s}");
        // The sources: 4 ..= 1 of the reflections 6 ..= 9, 0 ..= 3 of the mirror images.
        assert_eq!(part.link_exists("restart"), s <= 4, "part {s}");
    }
    assert_eq!(
        run_case(&single_case, &killed_single, true, None).unwrap(),
        12
    );
    assert_files_agree(
        &single,
        &killed_single,
        14,
        "single precision, killed and resumed",
    );
    let killed = dir.path().join("killed.h5");
    assert!(run_case(&with, &killed, false, Some(12)).is_err());
    assert_eq!(run_case(&with, &killed, true, None).unwrap(), 12);
    assert_files_agree(&plain, &killed, 14, "mirrored, killed and resumed");
    // Shards take the same slice of each quarter turn, so theirs start from images too: shard
    // 1 of 2 solves positions 3 ..= 5, 6 and 7 from the reflections of 4 and 3, and 13 from the
    // mirror image of 3; shard 0 the others, each from its own parts.
    let sharded = dir.path().join("sharded.h5");
    let bar = indicatif::ProgressBar::hidden();
    for index in [1, 0] {
        let shard = RunOptions {
            shard: Some(Shard { index, count: 2 }),
            ..RunOptions::default()
        };
        let o = run(&with, &sharded, shard, &NoProgress, &bar).unwrap();
        assert_eq!(o.stored, [8, 6][index], "shard {index}");
    }
    assert_eq!(run_case(&with, &sharded, true, None).unwrap(), 14);
    let sc: usize = iterations(&sharded)[6..].iter().sum();
    println!("the shards' positions from images: {sc} iterations");
    assert!(
        5 * sc < sa,
        "the shards' positions from images took {sc} iterations, solved ones {sa}"
    );
    assert_files_agree(&plain, &sharded, 14, "mirrored, two shards");
}
