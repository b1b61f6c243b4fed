//! `/dem`: DEM breakup runs, one file per run in a runs folder, and the campaign file (a table of
//! every run, their histories and the analysis). Layout in `docs/data-format.md`.
//!
//! ```text
//! run file (one per run, NAME.h5, stage "dem-run"; extended XYZ beside it, NAME.xyz)
//! /dem/run                 attrs: index, n, structure, orientation, hamaker (J), rg_over_a,
//!                                 critical_stress (Pa, NaN if no breakup), breakup_time (s, NaN),
//!                                 steps, restructuring_events, bonds_broken, plastic_slips,
//!                                 far_field_refreshes, equilibrium, stopped_early
//! /dem/run/history         (R, 8)  time s | stress Pa | strain 1 | rg_over_a | rg_largest_over_a |
//!                                  coordination | fragments | largest_fragment
//! /dem/run/fragments_first (F1,) u64, descending      /dem/run/fragments_final (F2,) u64
//! /dem/run/snapshots/K     attrs: time (s), stress (Pa)
//! /dem/run/snapshots/K/positions   (N, 3) units of a     .../fragment_of (N,) u32
//!
//! campaign file (stage "dem"; a shard's part file has stage "dem-part" and no /dem/analysis)
//! /dem                     attrs: campaign_runs (runs in the whole campaign), shard ("K/N" or ""),
//!                                 campaign_fingerprint
//! /dem/runs/<column>       (M,) one entry per run stored, by increasing index
//! /dem/history/data        (T, 8) every run's history, concatenated; offsets (M + 1,) u64
//! /dem/fragments_first/sizes | offsets, /dem/fragments_final/sizes | offsets
//! /dem/analysis/...        power_law (per A_H), collapse, pdf_first, pdf_final
//! ```

use std::path::Path;

use anyhow::{Context, Result};
use hdf5::{Group, H5Type};
use sd::dem::{BreakupResult, HistoryRow, Snapshot};

use super::{open, read_str_attr, write_2d, write_attr, write_str_attr, Meta};
use crate::error::InputError;
use crate::stages::dem::{DemAnalysis, RunRecord, RunSpec};

/// The columns of a history row, in order.
pub const HISTORY_COLUMNS: [&str; 8] = [
    "time",
    "stress",
    "strain",
    "rg_over_a",
    "rg_largest_over_a",
    "coordination",
    "fragments",
    "largest_fragment",
];

fn history_row(r: &HistoryRow) -> [f64; 8] {
    [
        r.time,
        r.stress,
        r.strain,
        r.rg_over_a,
        r.rg_largest_over_a,
        r.coordination,
        r.fragments as f64,
        r.largest_fragment as f64,
    ]
}

fn row_of(v: &[f64]) -> HistoryRow {
    HistoryRow {
        time: v[0],
        stress: v[1],
        strain: v[2],
        rg_over_a: v[3],
        rg_largest_over_a: v[4],
        coordination: v[5],
        fragments: v[6] as usize,
        largest_fragment: v[7] as usize,
    }
}

/// Writes a 1-D dataset of any HDF5 type with its metadata.
fn write_vec<T: H5Type>(group: &Group, name: &str, data: &[T], meta: Meta) -> Result<()> {
    let ds = group.new_dataset_builder().with_data(data).create(name)?;
    write_str_attr(&ds, "units", meta.units)?;
    write_str_attr(&ds, "description", meta.description)?;
    Ok(())
}

fn read_vec<T: H5Type>(group: &Group, path: &Path, name: &str) -> Result<Vec<T>> {
    let ds = group.dataset(name).map_err(|_| {
        InputError::new(format!(
            "{}: missing dataset {}/{name}",
            path.display(),
            group.name()
        ))
    })?;
    Ok(ds.read_raw::<T>()?)
}

fn read_attr<T: H5Type>(group: &Group, name: &str) -> Result<T> {
    Ok(group
        .attr(name)
        .with_context(|| format!("missing attribute {}/{name}", group.name()))?
        .read_scalar()?)
}

fn to_u64(v: &[usize]) -> Vec<u64> {
    v.iter().map(|&x| x as u64).collect()
}

fn history_meta() -> Meta<'static> {
    Meta {
        units: "s | Pa | 1 | 1 | 1 | 1 | 1 | 1",
        description: "columns: time, stress mu*gdot, strain, Rg/a of all spheres, Rg/a of the \
                      largest fragment, mean coordination number, fragments, largest fragment size",
    }
}

/// Writes the run's summary attributes on `g`.
fn write_summary(g: &Group, rec: &RunRecord) -> Result<()> {
    let (s, r) = (&rec.spec, &rec.result);
    write_attr(g, "index", s.index as u64)?;
    write_attr(g, "n", s.n as u64)?;
    write_attr(g, "structure", s.structure as u64)?;
    write_attr(g, "orientation", s.orientation as u64)?;
    write_attr(g, "hamaker", s.hamaker)?;
    write_attr(g, "rg_over_a", rec.rg_over_a)?;
    write_attr(g, "critical_stress", r.critical_stress.unwrap_or(f64::NAN))?;
    write_attr(g, "breakup_time", r.breakup_time.unwrap_or(f64::NAN))?;
    write_attr(g, "steps", r.steps as u64)?;
    write_attr(g, "restructuring_events", r.restructuring_events as u64)?;
    write_attr(g, "bonds_broken", r.bonds_broken as u64)?;
    write_attr(g, "plastic_slips", r.plastic_slips)?;
    write_attr(g, "far_field_refreshes", r.far_field_refreshes as u64)?;
    write_attr(g, "equilibrium", r.equilibrium as u8)?;
    write_attr(g, "stopped_early", r.stopped_early as u8)?;
    Ok(())
}

/// Writes one run into an open file (group `/dem/run`), snapshots included.
pub fn write_run(file: &hdf5::File, rec: &RunRecord) -> Result<()> {
    let g = file.create_group("dem")?.create_group("run")?;
    write_summary(&g, rec)?;
    let r = &rec.result;
    let hist: Vec<f64> = r.history.iter().flat_map(history_row).collect();
    write_2d(&g, "history", &hist, (r.history.len(), 8), history_meta())?;
    write_fragments(
        &g,
        "fragments_first",
        &r.fragments_first,
        "right after the first breakup",
    )?;
    write_fragments(
        &g,
        "fragments_final",
        &r.fragments_final,
        "at the end of the run",
    )?;
    let snaps = g.create_group("snapshots")?;
    for (k, snap) in r.snapshots.iter().enumerate() {
        let sg = snaps.create_group(&format!("{k:04}"))?;
        write_attr(&sg, "time", snap.time)?;
        write_attr(&sg, "stress", snap.stress)?;
        let flat: Vec<f64> = snap.positions.iter().flatten().copied().collect();
        write_2d(
            &sg,
            "positions",
            &flat,
            (snap.positions.len(), 3),
            Meta {
                units: "a",
                description: "sphere centres in units of the radius, origin at the initial \
                              centre of mass",
            },
        )?;
        write_vec(
            &sg,
            "fragment_of",
            &snap.fragment_of,
            Meta {
                units: "1",
                description: "fragment of each sphere, 0 = the largest",
            },
        )?;
    }
    Ok(())
}

fn write_fragments(g: &Group, name: &str, sizes: &[usize], when: &str) -> Result<()> {
    write_vec(
        g,
        name,
        &to_u64(sizes),
        Meta {
            units: "primary particles",
            description: &format!("fragment sizes {when}, descending"),
        },
    )
}

/// Reads a run file back (snapshots too).
pub fn read_run(path: &Path) -> Result<RunRecord> {
    let file = open(path)?;
    let g = file
        .group("dem/run")
        .map_err(|_| InputError::new(format!("{}: not a DEM run file", path.display())))?;
    let mut rec = read_summary(
        &g,
        |name| read_attr::<f64>(&g, name),
        |name| read_attr::<u64>(&g, name),
    )?;
    let hist: Vec<f64> = read_vec(&g, path, "history")?;
    rec.result.history = hist.chunks_exact(8).map(row_of).collect();
    rec.result.fragments_first = from_u64(&read_vec(&g, path, "fragments_first")?);
    rec.result.fragments_final = from_u64(&read_vec(&g, path, "fragments_final")?);
    let snaps = g.group("snapshots")?;
    let mut names = snaps.member_names()?;
    names.sort();
    for name in names {
        let sg = snaps.group(&name)?;
        let flat: Vec<f64> = read_vec(&sg, path, "positions")?;
        rec.result.snapshots.push(Snapshot {
            time: read_attr(&sg, "time")?,
            stress: read_attr(&sg, "stress")?,
            positions: flat.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            fragment_of: read_vec(&sg, path, "fragment_of")?,
        });
    }
    Ok(rec)
}

fn from_u64(v: &[u64]) -> Vec<usize> {
    v.iter().map(|&x| x as usize).collect()
}

fn nan_to_none(v: f64) -> Option<f64> {
    (!v.is_nan()).then_some(v)
}

/// A run's summary from named scalar getters (attributes of a run file or one row of a
/// campaign table); history and fragments empty.
fn read_summary(
    _g: &Group,
    f: impl Fn(&str) -> Result<f64>,
    u: impl Fn(&str) -> Result<u64>,
) -> Result<RunRecord> {
    Ok(RunRecord {
        spec: RunSpec {
            index: u("index")? as usize,
            n: u("n")? as usize,
            structure: u("structure")? as usize,
            orientation: u("orientation")? as usize,
            hamaker: f("hamaker")?,
        },
        rg_over_a: f("rg_over_a")?,
        result: BreakupResult {
            critical_stress: nan_to_none(f("critical_stress")?),
            breakup_time: nan_to_none(f("breakup_time")?),
            history: Vec::new(),
            fragments_first: Vec::new(),
            fragments_final: Vec::new(),
            snapshots: Vec::new(),
            steps: u("steps")? as usize,
            restructuring_events: u("restructuring_events")? as usize,
            bonds_broken: u("bonds_broken")? as usize,
            plastic_slips: u("plastic_slips")?,
            equilibrium: u("equilibrium")? != 0,
            stopped_early: u("stopped_early")? != 0,
            far_field_refreshes: u("far_field_refreshes")? as usize,
        },
    })
}

/// The float columns of the runs table, with units and meaning.
const FLOAT_COLUMNS: [(&str, &str, &str); 4] = [
    ("hamaker", "J", "Hamaker constant A_H"),
    (
        "rg_over_a",
        "1",
        "radius of gyration of the initial agglomerate over a",
    ),
    (
        "critical_stress",
        "Pa",
        "stress at the first breakup (NaN: none)",
    ),
    ("breakup_time", "s", "time of the first breakup (NaN: none)"),
];

/// The integer columns of the runs table.
const INT_COLUMNS: [(&str, &str); 11] = [
    ("index", "place in the campaign's run list"),
    ("n", "primary particles N"),
    ("structure", "structure number"),
    ("orientation", "orientation number (0, 1, 2)"),
    ("steps", "time steps taken"),
    ("restructuring_events", "contacts formed during the run"),
    ("bonds_broken", "bonds broken during the run"),
    ("plastic_slips", "bond-steps at a spring's plastic limit"),
    ("far_field_refreshes", "far-field refreshes"),
    (
        "equilibrium",
        "1 if the run ended at a stable fragment distribution",
    ),
    ("stopped_early", "1 if the run was stopped before its end"),
];

fn int_field(rec: &RunRecord, name: &str) -> u64 {
    let (s, r) = (&rec.spec, &rec.result);
    match name {
        "index" => s.index as u64,
        "n" => s.n as u64,
        "structure" => s.structure as u64,
        "orientation" => s.orientation as u64,
        "steps" => r.steps as u64,
        "restructuring_events" => r.restructuring_events as u64,
        "bonds_broken" => r.bonds_broken as u64,
        "plastic_slips" => r.plastic_slips,
        "far_field_refreshes" => r.far_field_refreshes as u64,
        "equilibrium" => r.equilibrium as u64,
        "stopped_early" => r.stopped_early as u64,
        _ => unreachable!("{name} is an integer column"),
    }
}

fn float_field(rec: &RunRecord, name: &str) -> f64 {
    match name {
        "hamaker" => rec.spec.hamaker,
        "rg_over_a" => rec.rg_over_a,
        "critical_stress" => rec.result.critical_stress.unwrap_or(f64::NAN),
        "breakup_time" => rec.result.breakup_time.unwrap_or(f64::NAN),
        _ => unreachable!("{name} is a float column"),
    }
}

/// Where a campaign file's runs came from.
#[derive(Clone, Debug, PartialEq)]
pub struct CampaignHeader {
    /// Runs in the whole campaign.
    pub campaign_runs: usize,
    /// `"K/N"` for a shard's part file, empty for a whole campaign.
    pub shard: String,
    /// Fingerprint of the case's `[dem]` section.
    pub campaign_fingerprint: String,
}

/// Writes the campaign table (`/dem/runs`, histories, fragments) and, when given, the
/// analysis. `runs` must be sorted by index.
pub fn write_campaign(
    file: &hdf5::File,
    header: &CampaignHeader,
    runs: &[RunRecord],
    analysis: Option<&DemAnalysis>,
) -> Result<()> {
    let dem = file.create_group("dem")?;
    write_attr(&dem, "campaign_runs", header.campaign_runs as u64)?;
    write_str_attr(&dem, "shard", &header.shard)?;
    write_str_attr(&dem, "campaign_fingerprint", &header.campaign_fingerprint)?;
    let table = dem.create_group("runs")?;
    for (name, units, description) in FLOAT_COLUMNS {
        let col: Vec<f64> = runs.iter().map(|r| float_field(r, name)).collect();
        write_vec(&table, name, &col, Meta { units, description })?;
    }
    for (name, description) in INT_COLUMNS {
        let col: Vec<u64> = runs.iter().map(|r| int_field(r, name)).collect();
        write_vec(
            &table,
            name,
            &col,
            Meta {
                units: "1",
                description,
            },
        )?;
    }
    let largest = |f: fn(&RunRecord) -> &Vec<usize>| -> Vec<u64> {
        runs.iter()
            .map(|r| f(r).first().copied().unwrap_or(0) as u64)
            .collect()
    };
    write_vec(
        &table,
        "largest_first",
        &largest(|r| &r.result.fragments_first),
        Meta {
            units: "primary particles",
            description: "largest fragment right after the first breakup (0: no breakup)",
        },
    )?;
    write_vec(
        &table,
        "largest_final",
        &largest(|r| &r.result.fragments_final),
        Meta {
            units: "primary particles",
            description: "largest fragment at the end of the run",
        },
    )?;
    let hist = dem.create_group("history")?;
    let data: Vec<f64> = runs
        .iter()
        .flat_map(|r| r.result.history.iter().flat_map(history_row))
        .collect();
    write_2d(&hist, "data", &data, (data.len() / 8, 8), history_meta())?;
    write_offsets(&hist, runs.iter().map(|r| r.result.history.len()))?;
    for (name, get) in [
        (
            "fragments_first",
            (|r: &RunRecord| &r.result.fragments_first) as fn(&RunRecord) -> &Vec<usize>,
        ),
        ("fragments_final", |r: &RunRecord| &r.result.fragments_final),
    ] {
        let g = dem.create_group(name)?;
        let sizes: Vec<u64> = runs.iter().flat_map(|r| to_u64(get(r))).collect();
        write_vec(
            &g,
            "sizes",
            &sizes,
            Meta {
                units: "primary particles",
                description: "every run's fragment sizes (descending), concatenated",
            },
        )?;
        write_offsets(&g, runs.iter().map(|r| get(r).len()))?;
    }
    if let Some(a) = analysis {
        write_analysis(&dem.create_group("analysis")?, a)?;
    }
    Ok(())
}

fn write_offsets(g: &Group, lengths: impl Iterator<Item = usize>) -> Result<()> {
    let mut offsets = vec![0u64];
    for l in lengths {
        offsets.push(offsets[offsets.len() - 1] + l as u64);
    }
    write_vec(
        g,
        "offsets",
        &offsets,
        Meta {
            units: "1",
            description: "run k's rows are offsets[k] .. offsets[k + 1]",
        },
    )
}

/// The numbers of a power-law fit as stored, NaN where undefined.
const FIT_COLUMNS: [(&str, &str); 7] = [
    ("exponent", "q of y = C (Rg/a)^q"),
    ("exponent_low", "lower end of the confidence interval of q"),
    ("exponent_high", "upper end of the confidence interval of q"),
    ("prefactor", "C of y = C (Rg/a)^q (units of y)"),
    ("prefactor_low", "lower end of the confidence interval of C"),
    (
        "prefactor_high",
        "upper end of the confidence interval of C",
    ),
    ("r_squared", "coefficient of determination in log-log"),
];

fn fit_numbers(fit: Option<&sd::analysis::PowerLawFit>) -> [f64; 7] {
    let nan = f64::NAN;
    let Some(f) = fit else { return [nan; 7] };
    let (el, eh) = f.exponent_interval.map_or((nan, nan), |i| (i.low, i.high));
    let (cl, ch) = f.prefactor_interval.map_or((nan, nan), |i| (i.low, i.high));
    [f.exponent, el, eh, f.prefactor, cl, ch, f.r_squared]
}

fn write_analysis(g: &Group, a: &DemAnalysis) -> Result<()> {
    write_attr(g, "primary_radius", a.radius)?;
    let pl = g.create_group("power_law")?;
    let fits = &a.per_hamaker;
    let numbers: Vec<[f64; 7]> = fits.iter().map(|h| fit_numbers(h.fit.as_ref())).collect();
    let meta = |units, description| Meta { units, description };
    let hamaker: Vec<f64> = fits.iter().map(|h| h.hamaker).collect();
    write_vec(&pl, "hamaker", &hamaker, meta("J", "Hamaker constant"))?;
    for (k, (name, description)) in FIT_COLUMNS.iter().enumerate() {
        let units = if name.starts_with("prefactor") {
            "Pa"
        } else {
            "1"
        };
        let col: Vec<f64> = numbers.iter().map(|v| v[k]).collect();
        write_vec(&pl, name, &col, meta(units, description))?;
    }
    let runs: Vec<u64> = fits.iter().map(|h| h.runs as u64).collect();
    write_vec(
        &pl,
        "runs",
        &runs,
        meta("1", "runs with this Hamaker constant"),
    )?;
    let broken: Vec<u64> = fits.iter().map(|h| h.broken as u64).collect();
    write_vec(
        &pl,
        "broken",
        &broken,
        meta("1", "runs that broke (fitted)"),
    )?;
    if let Some(conf) = fits
        .iter()
        .find_map(|h| h.fit.as_ref().map(|f| f.confidence))
    {
        write_attr(&pl, "confidence", conf)?;
    }
    if let Some(c) = &a.collapse {
        let cg = g.create_group("collapse")?;
        for ((name, _), v) in FIT_COLUMNS.iter().zip(fit_numbers(Some(&c.pooled))) {
            write_attr(&cg, name, v)?;
        }
        write_attr(&cg, "rms_pooled", c.rms_pooled)?;
        write_attr(&cg, "rms_separate", c.rms_separate)?;
        write_attr(&cg, "f_statistic", c.f_statistic.unwrap_or(f64::NAN))?;
        write_attr(&cg, "p_value", c.p_value.unwrap_or(f64::NAN))?;
        write_vec(
            &cg,
            "group_offsets",
            &c.group_offsets,
            Meta {
                units: "1",
                description: "factor by which each fitted Hamaker group's Fr lies above the \
                              common curve (groups with a breakup, in power_law order)",
            },
        )?;
    }
    for (name, pdf) in [("pdf_first", &a.pdf_first), ("pdf_final", &a.pdf_final)] {
        if let Some(pdf) = pdf {
            let pg = g.create_group(name)?;
            write_attr(&pg, "runs", pdf.runs as u64)?;
            write_vec(
                &pg,
                "edges",
                &pdf.edges,
                Meta {
                    units: "1",
                    description: "class edges of max(P_frag)/P_parent",
                },
            )?;
            write_vec(
                &pg,
                "fraction",
                &pdf.fraction,
                Meta {
                    units: "1",
                    description: "fraction of runs per class (sums to 1)",
                },
            )?;
            write_vec(
                &pg,
                "density",
                &pdf.density,
                Meta {
                    units: "1",
                    description: "probability density per class",
                },
            )?;
            write_vec(
                &pg,
                "counts",
                &to_u64(&pdf.counts),
                Meta {
                    units: "1",
                    description: "runs per class",
                },
            )?;
        }
    }
    Ok(())
}

/// Reads a campaign or part file: its header, case (TOML) and runs (no snapshots).
pub fn read_campaign(path: &Path) -> Result<(CampaignHeader, String, Vec<RunRecord>)> {
    let file = open(path)?;
    let case = read_str_attr(&file, "case")?;
    let dem = file
        .group("dem")
        .map_err(|_| InputError::new(format!("{}: not a DEM campaign file", path.display())))?;
    let header = CampaignHeader {
        campaign_runs: read_attr::<u64>(&dem, "campaign_runs")? as usize,
        shard: read_str_attr(&dem, "shard")?,
        campaign_fingerprint: read_str_attr(&dem, "campaign_fingerprint")?,
    };
    let table = dem.group("runs")?;
    let mut floats = std::collections::HashMap::new();
    for (name, _, _) in FLOAT_COLUMNS {
        floats.insert(name, read_vec::<f64>(&table, path, name)?);
    }
    let mut ints = std::collections::HashMap::new();
    for (name, _) in INT_COLUMNS {
        ints.insert(name, read_vec::<u64>(&table, path, name)?);
    }
    let m = ints["index"].len();
    if floats.values().any(|c| c.len() != m) || ints.values().any(|c| c.len() != m) {
        return Err(InputError::new(format!(
            "{}: the columns of /dem/runs differ in length",
            path.display()
        ))
        .into());
    }
    let hist_g = dem.group("history")?;
    let hist: Vec<f64> = read_vec(&hist_g, path, "data")?;
    let hist_off: Vec<u64> = read_vec(&hist_g, path, "offsets")?;
    let frag = |name: &str| -> Result<(Vec<u64>, Vec<u64>)> {
        let g = dem.group(name)?;
        Ok((read_vec(&g, path, "sizes")?, read_vec(&g, path, "offsets")?))
    };
    let (first, first_off) = frag("fragments_first")?;
    let (last, last_off) = frag("fragments_final")?;
    for (name, off, len) in [
        ("history", &hist_off, hist.len() / 8),
        ("fragments_first", &first_off, first.len()),
        ("fragments_final", &last_off, last.len()),
    ] {
        let ok = off.len() == m + 1
            && off[0] == 0
            && off.windows(2).all(|w| w[0] <= w[1])
            && off[m] as usize == len;
        if !ok {
            return Err(InputError::new(format!(
                "{}: /dem/{name}/offsets do not match the data",
                path.display()
            ))
            .into());
        }
    }
    let mut runs = Vec::with_capacity(m);
    for k in 0..m {
        let mut rec = read_summary(&table, |name| Ok(floats[name][k]), |name| Ok(ints[name][k]))?;
        let (a, b) = (hist_off[k] as usize * 8, hist_off[k + 1] as usize * 8);
        rec.result.history = hist[a..b].chunks_exact(8).map(row_of).collect();
        rec.result.fragments_first =
            from_u64(&first[first_off[k] as usize..first_off[k + 1] as usize]);
        rec.result.fragments_final =
            from_u64(&last[last_off[k] as usize..last_off[k + 1] as usize]);
        runs.push(rec);
    }
    Ok((header, case, runs))
}

/// Writes the snapshots of a run as extended XYZ (OVITO and ParaView read it): one frame per
/// snapshot, positions and radius in nanometres, the fragment number as a per-particle column.
pub fn write_xyz(path: &Path, radius: f64, snapshots: &[Snapshot]) -> Result<()> {
    use std::fmt::Write;
    let nm = radius * 1e9;
    let mut text = String::new();
    for s in snapshots {
        writeln!(text, "{}", s.positions.len())?;
        writeln!(
            text,
            "Properties=species:S:1:pos:R:3:radius:R:1:fragment:I:1 Time={:e} Stress={:e} \
             pbc=\"F F F\" Units=nm",
            s.time, s.stress
        )?;
        for (p, f) in s.positions.iter().zip(&s.fragment_of) {
            writeln!(
                text,
                "P {:.9e} {:.9e} {:.9e} {:e} {f}",
                p[0] * nm,
                p[1] * nm,
                p[2] * nm,
                nm
            )?;
        }
    }
    super::write_text_atomically(path, &text)
}
