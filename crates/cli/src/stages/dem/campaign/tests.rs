//! The campaign machinery with a stand-in for the DEM (a deterministic function of the run), so
//! that sharding, merging, resuming and the files are tested apart from the dynamics.

use std::sync::atomic::{AtomicUsize, Ordering};

use sd::dem::{BreakupResult, HistoryRow, Snapshot};

use super::*;

fn small_case() -> Case {
    let mut case = Case::default();
    case.dem.sizes = vec![6, 12];
    case.dem.structures = 2;
    case.dem.orientations = 2;
    case.dem.hamaker = vec![0.966e-20, 9.66e-20];
    case
}

/// A stand-in for the DEM: sigma_cr = 9.57e3 (A_H/a^3) (Rg/a)^-0.875 with a per-structure
/// wiggle, one run that never breaks, fixed fragments, two snapshots.
fn fake(calls: &AtomicUsize) -> Box<Simulator<'_>> {
    Box::new(
        move |settings: &DemSettings,
              spec: &RunSpec,
              observer: &mut dyn FnMut(&DemProgress) -> ControlFlow<()>| {
            calls.fetch_add(1, Ordering::Relaxed);
            let (positions, rg) = settings.agglomerate(spec)?;
            let a = settings.params.contact.radius;
            let wiggle = 1.0 + 0.1 * ((spec.structure * 2 + spec.orientation) as f64).sin();
            let never = spec.n == 6 && spec.structure == 1 && spec.orientation == 0;
            let sigma =
                (!never).then(|| 9.57e3 * spec.hamaker / a.powi(3) * rg.powf(-0.875) * wiggle);
            let _ = observer(&DemProgress {
                step: 5,
                time: 5e-5,
                max_time: settings.ramp.max_time,
                stress: 1.0,
                phase: sd::dem::Phase::Ramp,
                fragments: 1,
                bonds: spec.n - 1,
                stable_steps: 0,
            });
            let row = |t: f64, f: usize| HistoryRow {
                time: t,
                stress: t * 1e6,
                strain: t * 10.0,
                rg_over_a: rg * (1.0 - t),
                rg_largest_over_a: rg,
                coordination: 2.0 * (spec.n - 1) as f64 / spec.n as f64,
                fragments: f,
                largest_fragment: spec.n,
            };
            let first = if never {
                vec![]
            } else {
                vec![spec.n - 1 - spec.structure, 1 + spec.structure]
            };
            let last = if never {
                vec![spec.n]
            } else {
                vec![spec.n / 2 + 1, spec.n - spec.n / 2 - 1]
            };
            let snap = |t: f64| Snapshot {
                time: t,
                stress: t * 1e6,
                positions: positions.clone(),
                fragment_of: (0..spec.n as u32).map(|i| i % 2).collect(),
            };
            Ok(RunRecord {
                spec: *spec,
                rg_over_a: rg,
                result: BreakupResult {
                    critical_stress: sigma,
                    breakup_time: sigma.map(|s| s / 1e6),
                    history: vec![row(0.0, 1), row(0.01, 1), row(0.02, 2)],
                    fragments_first: first,
                    fragments_final: last,
                    snapshots: vec![snap(0.0), snap(0.02)],
                    steps: 2000 + spec.index,
                    restructuring_events: spec.structure,
                    bonds_broken: 1,
                    plastic_slips: 7,
                    equilibrium: !never,
                    stopped_early: false,
                    far_field_refreshes: 200,
                },
            })
        },
    )
}

/// Every dataset and attribute below `/dem` of two files, as f64 bits (NaN-exact).
fn dump(path: &Path) -> Vec<(String, Vec<u64>)> {
    fn walk(g: &hdf5::Group, out: &mut Vec<(String, Vec<u64>)>) {
        for a in g.attr_names().unwrap() {
            let attr = g.attr(&a).unwrap();
            let v = attr
                .read_raw::<f64>()
                .map(|v| v.iter().map(|x| x.to_bits()).collect());
            let v = v.unwrap_or_else(|_| {
                let s: hdf5::types::VarLenUnicode = attr.read_scalar().unwrap();
                s.as_str().bytes().map(|b| b as u64).collect()
            });
            out.push((format!("{}@{a}", g.name()), v));
        }
        let mut names = g.member_names().unwrap();
        names.sort();
        for name in names {
            if let Ok(ds) = g.dataset(&name) {
                let v: Vec<f64> = ds.read_raw().unwrap();
                out.push((ds.name(), v.iter().map(|x| x.to_bits()).collect()));
            } else {
                walk(&g.group(&name).unwrap(), out);
            }
        }
    }
    let f = hdf5::File::open(path).unwrap();
    let mut out = Vec::new();
    walk(&f.group("dem").unwrap(), &mut out);
    out
}

#[test]
fn shards_merged_equal_the_serial_campaign() {
    let dir = tempfile::tempdir().unwrap();
    let case = small_case();
    let settings = DemSettings::resolve(&case.dem).unwrap();
    let calls = AtomicUsize::new(0);
    let sim = fake(&calls);
    let all = settings.runs();
    assert_eq!(all.len(), 16);
    let serial = run_many(
        &case,
        &settings,
        &all,
        &dir.path().join("serial"),
        &sim,
        &Silent,
    )
    .unwrap();
    assert_eq!((serial.computed, serial.reused), (16, 0));
    let whole = dir.path().join("dem.h5");
    let analysis = write_campaign_file(&whole, &case, &settings, &serial.records, None)
        .unwrap()
        .unwrap();
    // Two sizes broke for each A_H: fits exist; the never-breaking run is counted, not fitted.
    assert_eq!(analysis.per_hamaker[0].runs, 8);
    assert_eq!(analysis.per_hamaker[0].broken, 7);
    let q = analysis.per_hamaker[0].fit.as_ref().unwrap().exponent;
    assert!((q + 0.875).abs() < 0.3, "{q}");
    let collapse = analysis.collapse.as_ref().unwrap();
    assert!((collapse.group_offsets[0] / collapse.group_offsets[1] - 1.0).abs() < 1e-9);
    assert_eq!(analysis.pdf_first.as_ref().unwrap().runs, 14);

    let mut parts = Vec::new();
    for k in 0..3 {
        let shard = Shard { index: k, count: 3 };
        let mine = shard.select(&all);
        assert!(mine.iter().all(|r| r.index % 3 == k));
        let done = run_many(
            &case,
            &settings,
            &mine,
            &dir.path().join("runs"),
            &sim,
            &Silent,
        )
        .unwrap();
        let part = dir.path().join(format!("part-{k}.h5"));
        assert!(
            write_campaign_file(&part, &case, &settings, &done.records, Some(shard))
                .unwrap()
                .is_none()
        );
        parts.push(part);
    }
    // Merged in any order.
    parts.reverse();
    let (mcase, msettings, records) = merge_parts(&parts).unwrap();
    assert_eq!(mcase, case);
    assert_eq!(records.len(), 16);
    let merged = dir.path().join("merged.h5");
    write_campaign_file(&merged, &mcase, &msettings, &records, None).unwrap();
    let (a, b) = (dump(&whole), dump(&merged));
    assert!(a.len() > 40, "{}", a.len());
    assert_eq!(a, b);

    // A part missing, or one from another case, is refused.
    let err = merge_parts(&parts[..2]).unwrap_err().to_string();
    assert!(err.contains("missing"), "{err}");
    let mut other = case.clone();
    other.dem.viscosity = 2e3;
    let os = DemSettings::resolve(&other.dem).unwrap();
    let alien = dir.path().join("alien.h5");
    write_campaign_file(
        &alien,
        &other,
        &os,
        &serial.records[..1],
        Some(Shard {
            index: 0,
            count: 16,
        }),
    )
    .unwrap();
    let err = merge_parts(&[parts[0].clone(), alien])
        .unwrap_err()
        .to_string();
    assert!(err.contains("different [dem] sections"), "{err}");
}

#[test]
fn a_rerun_skips_finished_runs_and_redoes_changed_or_broken_ones() {
    let dir = tempfile::tempdir().unwrap();
    let runs_dir = dir.path().join("runs");
    let case = small_case();
    let settings = DemSettings::resolve(&case.dem).unwrap();
    let calls = AtomicUsize::new(0);
    let sim = fake(&calls);
    let shard = Shard { index: 1, count: 2 };
    let mine = shard.select(&settings.runs());
    let first = run_many(&case, &settings, &mine, &runs_dir, &sim, &Silent).unwrap();
    assert_eq!(calls.load(Ordering::Relaxed), 8);
    let part = dir.path().join("part-1.h5");
    write_campaign_file(&part, &case, &settings, &first.records, Some(shard)).unwrap();
    let before = dump(&part);

    // The part file is lost: the rerun reads every run back and rebuilds the same part.
    std::fs::remove_file(&part).unwrap();
    let again = run_many(&case, &settings, &mine, &runs_dir, &sim, &Silent).unwrap();
    assert_eq!((again.computed, again.reused), (0, 8));
    assert_eq!(calls.load(Ordering::Relaxed), 8);
    assert_eq!(again.records, first.records);
    write_campaign_file(&part, &case, &settings, &again.records, Some(shard)).unwrap();
    let mut after = dump(&part);
    let mut before = before;
    // Only the creation time may differ, and it is not under /dem.
    after.sort();
    before.sort();
    assert_eq!(before, after);

    // A truncated run file is recomputed; the others are kept.
    let victim = run_path(&runs_dir, &mine[3]);
    let bytes = std::fs::read(&victim).unwrap();
    std::fs::write(&victim, &bytes[..bytes.len() / 3]).unwrap();
    let again = run_many(&case, &settings, &mine, &runs_dir, &sim, &Silent).unwrap();
    assert_eq!((again.computed, again.reused), (1, 7));

    // The other shard's runs are missing: collecting the whole campaign from the folder fails,
    // and succeeds once they are there.
    let err = collect_runs(&case, &runs_dir).unwrap_err().to_string();
    assert!(err.contains("8 of 16 runs are missing"), "{err}");
    let rest = Shard { index: 0, count: 2 }.select(&settings.runs());
    run_many(&case, &settings, &rest, &runs_dir, &sim, &Silent).unwrap();
    let all = collect_runs(&case, &runs_dir).unwrap();
    assert_eq!(all.len(), 16);
    assert!(all.iter().enumerate().all(|(k, r)| r.spec.index == k));

    // A model change recomputes everything; growing the campaign's lists does not.
    let mut grown = case.clone();
    grown.dem.sizes.push(24);
    let gs = DemSettings::resolve(&grown.dem).unwrap();
    let again = run_many(&grown, &gs, &mine, &runs_dir, &sim, &Silent).unwrap();
    assert_eq!(again.reused, 8);
    let mut changed = case.clone();
    changed.dem.ramp.stress_rate = 2e6;
    let cs = DemSettings::resolve(&changed.dem).unwrap();
    let again = run_many(&changed, &cs, &mine, &runs_dir, &sim, &Silent).unwrap();
    assert_eq!(again.computed, 8);
}

#[test]
fn run_files_and_xyz_round_trip() {
    let dir = tempfile::tempdir().unwrap();
    let case = small_case();
    let settings = DemSettings::resolve(&case.dem).unwrap();
    let calls = AtomicUsize::new(0);
    let sim = fake(&calls);
    let spec = settings.run(5).unwrap();
    let full = sim(&settings, &spec, &mut |_| ControlFlow::Continue(())).unwrap();
    let (rec, reused) = run_into_dir(&case, &settings, &spec, dir.path(), &sim, &Silent).unwrap();
    assert!(!reused);
    assert!(rec.result.snapshots.is_empty());
    let path = run_path(dir.path(), &spec);
    assert!(
        path.ends_with("n0006-s001-o0-h9.6600e-20.h5"),
        "{}",
        path.display()
    );
    let back = store::read_run(&path).unwrap();
    assert_eq!(back, full);
    let xyz = std::fs::read_to_string(path.with_extension("xyz")).unwrap();
    let lines: Vec<&str> = xyz.lines().collect();
    assert_eq!(lines.len(), 2 * (spec.n + 2));
    assert_eq!(lines[0], "6");
    assert!(lines[1].starts_with("Properties=species:S:1:pos:R:3:radius:R:1:fragment:I:1"));
    let cols: Vec<f64> = lines[2]
        .split_whitespace()
        .skip(1)
        .map(|v| v.parse().unwrap())
        .collect();
    let p = full.result.snapshots[0].positions[0];
    assert!((cols[0] - p[0] * 100.0).abs() < 1e-6 && (cols[3] - 100.0).abs() < 1e-9);
    assert_eq!(cols[4], 0.0);
}

#[test]
fn shards_parse_and_partition() {
    assert_eq!(
        "2/5".parse::<Shard>().unwrap(),
        Shard { index: 2, count: 5 }
    );
    for bad in ["5/5", "1/0", "x/2", "3", "-1/4"] {
        let err = bad.parse::<Shard>().unwrap_err().to_string();
        assert!(err.starts_with("--shard"), "{bad}: {err}");
    }
    let settings = DemSettings::resolve(&small_case().dem).unwrap();
    let all = settings.runs();
    let mut seen: Vec<usize> = (0..4)
        .flat_map(|k| Shard { index: k, count: 4 }.select(&all))
        .map(|r| r.index)
        .collect();
    seen.sort();
    assert_eq!(seen, (0..16).collect::<Vec<_>>());
}
