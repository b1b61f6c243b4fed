//! Checkpoints of a tracking run: `NAME.h5.parts/part_NNNNNN.h5`, each holding a contiguous block
//! of records and the tracers' state after it (layout in `docs/data-format.md`).
//!
//! A part is written atomically ([`super::write_atomically`]), so a killed run leaves only whole
//! parts; the records of all parts, read back in order, and the last part's state continue the
//! run bit for bit.

use std::path::{Path, PathBuf};

use anyhow::{bail, Context, Result};

use super::{write_atomically, write_attr};

/// One checkpoint: records `from..to` of every tracer and the state after record `to - 1`.
#[derive(Clone, Debug, PartialEq)]
pub struct TrackPart {
    /// First record held.
    pub from: usize,
    /// One past the last record held; the run continues with record `to`.
    pub to: usize,
    /// Positions, m, `(N, to - from, 2)` row-major.
    pub position: Vec<f64>,
    /// Stress, Pa, `(N, to - from)`.
    pub stress: Vec<f64>,
    /// Mixing index, `(N, to - from)`.
    pub mixing: Vec<f64>,
    /// The tracers at record `to`'s time, m, `(N, 2)`.
    pub tracers: Vec<[f64; 2]>,
    /// Put-backs per tracer so far.
    pub projections: Vec<u32>,
    /// Flow steps pushed into the field so far.
    pub pushed: usize,
    /// The first record's time, s.
    pub t0: f64,
    /// Record `to`'s time (the tracers' time), s.
    pub time: f64,
}

/// The file of the part that starts at record `from`.
pub fn track_part_path(parts: &Path, from: usize) -> PathBuf {
    parts.join(format!("part_{from:06}.h5"))
}

/// Writes `part` atomically into `parts`.
///
/// # Errors
///
/// HDF5 and file-system errors.
pub fn write_track_part(parts: &Path, case_toml: &str, part: &TrackPart) -> Result<()> {
    let n = part.projections.len();
    let m = part.to - part.from;
    if part.position.len() != n * m * 2
        || part.stress.len() != n * m
        || part.mixing.len() != n * m
        || part.tracers.len() != n
    {
        bail!("a tracking part's arrays do not match {n} tracers x {m} records");
    }
    write_atomically(
        &track_part_path(parts, part.from),
        "track-part",
        case_toml,
        |f| {
            write_attr(f, "from", part.from as u64)?;
            write_attr(f, "to", part.to as u64)?;
            write_attr(f, "pushed", part.pushed as u64)?;
            write_attr(f, "t0", part.t0)?;
            write_attr(f, "time", part.time)?;
            let data = |name: &str, v: &[f64]| -> Result<()> {
                f.new_dataset_builder().with_data(v).create(name)?;
                Ok(())
            };
            data("position", &part.position)?;
            data("stress", &part.stress)?;
            data("mixing", &part.mixing)?;
            data("tracers", part.tracers.as_flattened())?;
            f.new_dataset_builder()
                .with_data(&part.projections)
                .create("projections")?;
            Ok(())
        },
    )
}

/// Reads the part starting at record `from` (`None` when there is none).
///
/// # Errors
///
/// A part that exists but cannot be read, or whose arrays do not fit together.
pub fn read_track_part(parts: &Path, from: usize) -> Result<Option<TrackPart>> {
    let path = track_part_path(parts, from);
    if !path.exists() {
        return Ok(None);
    }
    let read = || -> Result<TrackPart> {
        let f = hdf5::File::open(&path)?;
        let int =
            |name: &str| -> Result<usize> { Ok(f.attr(name)?.read_scalar::<u64>()? as usize) };
        let data = |name: &str| -> Result<Vec<f64>> { Ok(f.dataset(name)?.read_raw::<f64>()?) };
        let tracers: Vec<[f64; 2]> = data("tracers")?
            .chunks_exact(2)
            .map(|c| [c[0], c[1]])
            .collect();
        let part = TrackPart {
            from: int("from")?,
            to: int("to")?,
            position: data("position")?,
            stress: data("stress")?,
            mixing: data("mixing")?,
            tracers,
            projections: f.dataset("projections")?.read_raw::<u32>()?,
            pushed: int("pushed")?,
            t0: f.attr("t0")?.read_scalar::<f64>()?,
            time: f.attr("time")?.read_scalar::<f64>()?,
        };
        let (n, m) = (part.projections.len(), part.to.saturating_sub(part.from));
        if part.from != from
            || m == 0
            || part.position.len() != n * m * 2
            || part.stress.len() != n * m
            || part.mixing.len() != n * m
            || part.tracers.len() != n
        {
            bail!("inconsistent arrays");
        }
        Ok(part)
    };
    read()
        .map(Some)
        .with_context(|| format!("cannot read the tracking part {}", path.display()))
}
