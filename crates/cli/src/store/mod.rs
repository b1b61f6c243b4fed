//! The HDF5 store: the one module that knows the file layout (documented in
//! `docs/data-format.md`). The physics crates never see a file.
//!
//! Every file has, at its root, the attributes `dispmix_version`, `format_version`, `stage`,
//! `created` (UTC, RFC 3339) and `case` (the resolved case as TOML), and every dataset carries
//! `units` and `description` attributes, so h5py users can read a file without this code.
//!
//! Files are written atomically: into `NAME.tmp` beside the target, flushed and closed, then renamed
//! over the target. A killed run leaves either the old file or the new one, never half of one.

mod dem;
pub mod flow;
mod fpt;
mod pbe;
mod track;
mod track_parts;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use hdf5::types::VarLenUnicode;
use hdf5::{Group, Location};

pub use self::dem::{
    read_campaign, read_run, write_campaign, write_run, write_xyz, CampaignHeader, HISTORY_COLUMNS,
};
pub use self::fpt::{read_frequency_table, write_fpt, write_frequency_table, FptTable};
pub use self::pbe::{read_pbe, write_pbe, StoredPbeRun};
pub use self::track::{
    read_stress_histories, write_track, write_track_run, StressHistories, TrackTable,
};
pub use self::track_parts::{read_track_part, track_part_path, write_track_part, TrackPart};

use crate::error::InputError;

/// Version of the layout described in `docs/data-format.md`.
pub const FORMAT_VERSION: u32 = 1;

/// The eight bytes every HDF5 file starts with (at offset 0 unless a user block precedes them).
const HDF5_SIGNATURE: [u8; 8] = [0x89, b'H', b'D', b'F', b'\r', b'\n', 0x1a, b'\n'];

/// Whether `path` is an HDF5 file (by its signature).
pub fn is_hdf5(path: &Path) -> bool {
    use std::io::Read;
    let mut head = [0u8; 8];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_exact(&mut head))
        .is_ok()
        && head == HDF5_SIGNATURE
}

/// Opens an existing dispmix file for reading, turning a missing or corrupt file into an input
/// error that names it.
pub fn open(path: &Path) -> Result<hdf5::File> {
    if !path.exists() {
        return Err(InputError::new(format!("{}: no such file", path.display())).into());
    }
    hdf5::File::open(path).map_err(|e| {
        InputError::new(format!(
            "{}: not a readable HDF5 file (truncated or corrupt?): {e}",
            path.display()
        ))
        .into()
    })
}

/// Creates `target` atomically: `fill` writes into a temporary file that is renamed over `target`
/// only once complete.
pub fn write_atomically(
    target: &Path,
    stage: &str,
    case_toml: &str,
    fill: impl FnOnce(&hdf5::File) -> Result<()>,
) -> Result<()> {
    write_stage_file(target, stage, case_toml, "", fill)
}

/// [`write_atomically`], recording the `fingerprint` of the stage's inputs (root attribute
/// `fingerprint`) so that an unchanged stage is not recomputed ([`stored_fingerprint`]).
pub fn write_stage_file(
    target: &Path,
    stage: &str,
    case_toml: &str,
    fingerprint: &str,
    fill: impl FnOnce(&hdf5::File) -> Result<()>,
) -> Result<()> {
    let tmp = temporary_path(target);
    let result = (|| {
        let file =
            hdf5::File::create(&tmp).with_context(|| format!("cannot create {}", tmp.display()))?;
        write_root_attrs(&file, stage, case_toml)?;
        write_str_attr(&file, "fingerprint", fingerprint)?;
        fill(&file)?;
        file.flush()?;
        file.close()?;
        std::fs::rename(&tmp, target)
            .with_context(|| format!("cannot move {} to {}", tmp.display(), target.display()))
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// The input fingerprint a finished stage file recorded, or `None` when the file is missing,
/// unreadable or has none (then the stage runs again).
pub fn stored_fingerprint(path: &Path) -> Option<String> {
    if !is_hdf5(path) {
        return None;
    }
    let file = hdf5::File::open(path).ok()?;
    read_str_attr(&file, "fingerprint")
        .ok()
        .filter(|f| !f.is_empty())
}

/// Writes a text file atomically (a temporary beside it, then a rename).
pub fn write_text_atomically(target: &Path, text: &str) -> Result<()> {
    let tmp = temporary_path(target);
    std::fs::write(&tmp, text).with_context(|| format!("cannot write {}", tmp.display()))?;
    std::fs::rename(&tmp, target)
        .with_context(|| format!("cannot move {} to {}", tmp.display(), target.display()))
}

/// Keeps the parts folder `dir` of an interrupted run when `keep_matching` and its `fingerprint`
/// file holds `fingerprint`; otherwise clears it and starts it anew with that fingerprint.
/// Returns whether the folder was kept.
pub fn open_parts_dir(dir: &Path, fingerprint: &str, keep_matching: bool) -> Result<bool> {
    let fp_file = dir.join("fingerprint");
    let keep =
        keep_matching && std::fs::read_to_string(&fp_file).ok().as_deref() == Some(fingerprint);
    if !keep {
        if dir.exists() {
            std::fs::remove_dir_all(dir)
                .with_context(|| format!("cannot clear {}", dir.display()))?;
        }
        std::fs::create_dir_all(dir).with_context(|| format!("cannot create {}", dir.display()))?;
        write_text_atomically(&fp_file, fingerprint)?;
    }
    Ok(keep)
}

fn temporary_path(target: &Path) -> PathBuf {
    let mut name = target.file_name().unwrap_or_default().to_os_string();
    name.push(".tmp");
    target.with_file_name(name)
}

fn write_root_attrs(file: &hdf5::File, stage: &str, case_toml: &str) -> Result<()> {
    write_str_attr(file, "dispmix_version", env!("CARGO_PKG_VERSION"))?;
    write_attr(file, "format_version", FORMAT_VERSION)?;
    write_str_attr(file, "stage", stage)?;
    write_str_attr(file, "created", &chrono::Utc::now().to_rfc3339())?;
    write_str_attr(file, "case", case_toml)?;
    Ok(())
}

/// Writes a string attribute.
pub(crate) fn write_str_attr(loc: &Location, name: &str, value: &str) -> Result<()> {
    let v: VarLenUnicode = value
        .parse()
        .map_err(|e| anyhow::anyhow!("attribute {name}: {e:?}"))?;
    loc.new_attr::<VarLenUnicode>()
        .shape(())
        .create(name)?
        .write_scalar(&v)?;
    Ok(())
}

/// Writes a scalar attribute.
pub(crate) fn write_attr<T: hdf5::H5Type>(loc: &Location, name: &str, value: T) -> Result<()> {
    loc.new_attr::<T>()
        .shape(())
        .create(name)?
        .write_scalar(&value)?;
    Ok(())
}

/// Reads a string attribute.
pub(crate) fn read_str_attr(loc: &Location, name: &str) -> Result<String> {
    let v: VarLenUnicode = loc
        .attr(name)
        .with_context(|| format!("missing attribute {name}"))?
        .read_scalar()?;
    Ok(v.as_str().to_string())
}

/// A dataset's shape, units and meaning.
pub(crate) struct Meta<'a> {
    pub units: &'a str,
    pub description: &'a str,
}

/// Writes a 1-D dataset of `f64` with its metadata.
pub(crate) fn write_1d(group: &Group, name: &str, data: &[f64], meta: Meta) -> Result<()> {
    let ds = group.new_dataset_builder().with_data(data).create(name)?;
    write_str_attr(&ds, "units", meta.units)?;
    write_str_attr(&ds, "description", meta.description)?;
    Ok(())
}

/// Writes a row-major 2-D dataset of `f64` with its metadata.
pub(crate) fn write_2d(
    group: &Group,
    name: &str,
    data: &[f64],
    shape: (usize, usize),
    meta: Meta,
) -> Result<()> {
    let view = ndarray::ArrayView2::from_shape(shape, data)?;
    let ds = group.new_dataset_builder().with_data(view).create(name)?;
    write_str_attr(&ds, "units", meta.units)?;
    write_str_attr(&ds, "description", meta.description)?;
    Ok(())
}

/// Reads a 1-D `f64` dataset, naming the file and dataset when it is missing.
pub(crate) fn read_1d(file: &hdf5::File, path: &Path, name: &str) -> Result<Vec<f64>> {
    let ds = file
        .dataset(name)
        .map_err(|_| InputError::new(format!("{}: missing dataset {name}", path.display())))?;
    Ok(ds.read_raw::<f64>()?)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn failed_writes_leave_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.h5");
        write_atomically(&target, "test", "", |f| {
            write_1d(
                &f.create_group("g")?,
                "a",
                &[1.0, 2.0],
                Meta {
                    units: "1",
                    description: "a",
                },
            )
        })
        .unwrap();
        let err = write_atomically(&target, "test", "", |_| anyhow::bail!("interrupted"));
        assert!(err.is_err());
        assert!(!temporary_path(&target).exists());
        let f = open(&target).unwrap();
        assert_eq!(read_1d(&f, &target, "g/a").unwrap(), vec![1.0, 2.0]);
        assert_eq!(read_str_attr(&f, "stage").unwrap(), "test");
        assert!(is_hdf5(&target));
    }

    #[test]
    fn truncated_and_missing_files_are_input_errors() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("x.h5");
        write_atomically(&target, "test", "", |_| Ok(())).unwrap();
        let bytes = std::fs::read(&target).unwrap();
        std::fs::write(&target, &bytes[..bytes.len() / 2]).unwrap();
        let err = open(&target).unwrap_err();
        assert!(err.is::<InputError>(), "{err}");
        let err = open(&dir.path().join("none.h5")).unwrap_err();
        assert!(err.to_string().contains("no such file"));
    }
}
