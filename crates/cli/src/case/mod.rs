//! Case files: the TOML a user writes, parsed with unknown keys rejected, then resolved into checked
//! settings for each stage.
//!
//! Every field has a default, the paper's value where the paper gives one; `dispmix case init`
//! writes them all with their units and meaning ([`default_case_toml`]).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::InputError;

mod preset;
mod study;
pub use preset::Preset;
pub use study::{study_case_toml, StudySection, STAGES};
mod dem;
pub use dem::{DemSection, RampSection};
mod flow;
mod track;

pub use self::flow::{
    case_toml_for_geometry, ChannelSection, CouetteSection, FlowSection, MixerSection,
};
pub use self::track::{track_case_toml, TrackSection};

/// A whole case file.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Case {
    /// The flow stage.
    pub flow: FlowSection,
    /// The tracking stage.
    pub track: TrackSection,
    /// The first-passage-time breakup-frequency stage.
    pub fpt: FptSection,
    /// The DEM campaign of agglomerate breakup.
    pub dem: DemSection,
    /// The population balance stage.
    pub pbe: PbeSection,
    /// How `dispmix run` chains the stages.
    pub study: StudySection,
}

/// `[fpt]`: breakup frequency against critical stress from the tracers' stress histories (paper
/// section 3.3, Fig. 10).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FptSection {
    /// Smallest critical stress of the log-spaced grid, Pa (default 1e2).
    pub stress_min: f64,
    /// Largest critical stress, Pa (default 1e7).
    pub stress_max: f64,
    /// Number of critical stresses (default 100).
    pub count: usize,
    /// "censored" (default: events over total observed time, censored injections included) or
    /// "paper" (the paper's 1/<tau> over uncensored injections only).
    pub estimator: String,
    /// Bootstrap resamples over trajectories for the confidence band (default 200).
    pub resamples: usize,
    /// Confidence level of the band (default 0.95).
    pub confidence: f64,
    /// Seed of the bootstrap (default 2022).
    pub seed: u64,
}

impl Default for FptSection {
    fn default() -> Self {
        Self {
            stress_min: 1e2,
            stress_max: 1e7,
            count: 100,
            estimator: "censored".into(),
            resamples: 200,
            confidence: 0.95,
            seed: 2022,
        }
    }
}

/// `[pbe]`: the fragmentation population balance (paper section 3.3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PbeSection {
    /// Number of size classes P (default 100).
    pub classes: usize,
    /// Initial distribution: the class that holds every agglomerate at t = 0 (default 100).
    pub initial_size: usize,
    /// Initial number concentration of that class, 1/m^3 (default 1.0: results are then number
    /// fractions of the initial count).
    pub initial_concentration: f64,
    /// Fragment distribution: "ternary" (default), "binary-uniform", or "table" with `kernel_file`.
    pub kernel: String,
    /// CSV file with columns p, q, beta for `kernel = "table"` (pairs not listed are 0).
    pub kernel_file: Option<PathBuf>,
    /// Integrator: "adams" (default) or "exact".
    pub method: String,
    /// Relative tolerance of the Adams integrator (default 1e-8).
    pub rtol: f64,
    /// Absolute tolerance of the Adams integrator, 1/m^3 (default 1e-12).
    pub atol: f64,
    /// Output times: `times_count` log-spaced times from `t_start` to `t_end`, plus t = 0.
    pub times_count: usize,
    /// First output time after 0, s (default 1e-2).
    pub t_start: f64,
    /// Last output time, s; 0 means automatic: 30 / (smallest nonzero breakup rate), when all but
    /// e^-30 of the slowest breakable class is gone (default 0).
    pub t_end: f64,
    /// Hamaker constants, J: one run per value (default the paper's 0.966e-20, 9.66e-20, 22.8e-20).
    pub hamaker: Vec<f64>,
    /// Primary particle radius a, m (default 100e-9).
    pub primary_radius: f64,
    /// Where the breakup rates come from.
    pub rates: RatesSection,
}

impl Default for PbeSection {
    fn default() -> Self {
        Self {
            classes: 100,
            initial_size: 100,
            initial_concentration: 1.0,
            kernel: "ternary".into(),
            kernel_file: None,
            method: "adams".into(),
            rtol: 1e-8,
            atol: 1e-12,
            times_count: 200,
            t_start: 1e-2,
            t_end: 0.0,
            hamaker: vec![0.966e-20, 9.66e-20, 22.8e-20],
            primary_radius: 100e-9,
            rates: RatesSection::default(),
        }
    }
}

/// `[pbe.rates]`: breakup frequency of each class, `f(p) = F(sigma_cr(p))` (paper section 3.3).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RatesSection {
    /// "law" (default): from the critical-stress law and the frequency table below; "file": read
    /// from `file` (CSV with columns p, rate in 1/s; the same rates for every Hamaker constant).
    pub source: String,
    /// Rates file for `source = "file"`.
    pub file: Option<PathBuf>,
    /// Critical-stress law `sigma_cr = fr_prefactor * (A_H / a^3) * (Rg/a)^exponent`, the paper's
    /// collapse of Fig. 8 (eq. 11), with `p = kf (Rg/a)^df`.
    ///
    /// Default `fr_prefactor` 9.57e3: a 96-particle agglomerate with A_H = 9.66e-20 J then breaks
    /// at 0.197 MPa, the end stress of the paper's Fig. 7 ramp (an upper bound of its critical
    /// stress). Replace with the fit of a DEM campaign once run.
    pub fr_prefactor: f64,
    /// Exponent of Rg/a (default -0.875, the middle of the paper's -0.75 ... -1.0).
    pub exponent: f64,
    /// Fractal prefactor k_f (default 1.65, physics.md section 5).
    pub kf: f64,
    /// Fractal dimension d_f (default 2.3, paper Table 2).
    pub df: f64,
    /// Breakup frequency table F(sigma): a CSV (columns sigma in Pa, frequency in 1/s) or an
    /// HDF5 file written by `dispmix fpt` (datasets /fpt/critical_stress and /fpt/frequency).
    /// When absent, `table_sigma` and `table_frequency` are used.
    pub table_file: Option<PathBuf>,
    /// Critical stresses of the inline table, Pa, strictly increasing.
    ///
    /// The default table is a placeholder with the shape of the paper's Fig. 10 for n = 0.2 (a
    /// mild slope, then a steep one): F = 10 (sigma / 1 kPa)^-0.5 1/s up to 100 kPa, then
    /// F = (sigma / 100 kPa)^-4 1/s up to 10 MPa. The `fpt` stage computes the real one.
    pub table_sigma: Vec<f64>,
    /// Breakup frequencies of the inline table, 1/s.
    pub table_frequency: Vec<f64>,
    /// Interpolation in the table: "linear" (default, the paper's) or "log-log".
    pub interpolation: String,
    /// When sigma_cr(p) lies outside the table: "clamp" (default; use the end value and warn) or
    /// "error".
    pub out_of_range: String,
}

impl Default for RatesSection {
    fn default() -> Self {
        let (table_sigma, table_frequency) = placeholder_table();
        Self {
            source: "law".into(),
            file: None,
            fr_prefactor: 9.57e3,
            exponent: -0.875,
            kf: 1.65,
            df: 2.3,
            table_file: None,
            table_sigma,
            table_frequency,
            interpolation: "linear".into(),
            out_of_range: "clamp".into(),
        }
    }
}

/// The placeholder F(sigma) described at [`RatesSection::table_sigma`], at 4 points per decade.
fn placeholder_table() -> (Vec<f64>, Vec<f64>) {
    let sigma: Vec<f64> = (0..=16).map(|k| 1e3 * 10f64.powf(k as f64 / 4.0)).collect();
    let freq = sigma
        .iter()
        .map(|&s| {
            if s <= 1e5 {
                10.0 * (s / 1e3).powf(-0.5)
            } else {
                (s / 1e5).powf(-4.0)
            }
        })
        .map(|f: f64| (f * 1e6).round() / 1e6)
        .collect();
    (
        sigma.iter().map(|s| (s * 1e3).round() / 1e3).collect(),
        freq,
    )
}

impl Case {
    /// Parses a case from TOML text; `origin` names it in errors.
    pub fn from_toml(text: &str, origin: &str) -> Result<Self, InputError> {
        toml::from_str(text)
            .map_err(|e| InputError::new(format!("{origin}: {}", one_line(&e, text))))
    }

    /// Parses a case from JSON text (how the Python API passes a dict), unknown keys rejected.
    pub fn from_json(text: &str) -> Result<Self, InputError> {
        serde_json::from_str(text).map_err(|e| InputError::new(format!("case: {e}")))
    }

    /// Reads and parses a case file. Relative paths inside it are resolved against its folder.
    pub fn load(path: &Path) -> Result<Self, InputError> {
        let text = std::fs::read_to_string(path).map_err(|e| {
            InputError::new(format!("cannot read case file {}: {e}", path.display()))
        })?;
        let mut case = Self::from_toml(&text, &path.display().to_string())?;
        let base = path.parent().unwrap_or(Path::new("."));
        case.pbe.resolve_paths(base);
        Ok(case)
    }

    /// The case of `preset`, overridden by the case file at `path` if given (relative paths
    /// inside it resolved against its folder).
    pub fn load_with_preset(path: Option<&Path>, preset: Preset) -> Result<Self, InputError> {
        let Some(path) = path else {
            return preset.case(None);
        };
        let text = std::fs::read_to_string(path).map_err(|e| {
            InputError::new(format!("cannot read case file {}: {e}", path.display()))
        })?;
        let mut case = preset.case(Some((&path.display().to_string(), &text)))?;
        case.pbe
            .resolve_paths(path.parent().unwrap_or(Path::new(".")));
        Ok(case)
    }

    /// The case as TOML (what is stored inside every output file).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a case always serialises")
    }
}

impl PbeSection {
    fn resolve_paths(&mut self, base: &Path) {
        for p in [
            &mut self.kernel_file,
            &mut self.rates.file,
            &mut self.rates.table_file,
        ]
        .into_iter()
        .flatten()
        {
            if p.is_relative() {
                *p = base.join(&*p);
            }
        }
    }
}

/// A toml error on one line: "line 3, column 1: unknown field `foo`, expected ...".
fn one_line(e: &toml::de::Error, text: &str) -> String {
    let msg = e.message().trim().replace('\n', " ");
    match e.span() {
        Some(span) => {
            let before = &text[..span.start.min(text.len())];
            let line = before.matches('\n').count() + 1;
            let column = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
            format!("line {line}, column {column}: {msg}")
        }
        None => msg,
    }
}

/// The default case with every field commented: what `dispmix case init` writes.
pub fn default_case_toml() -> String {
    let d = PbeSection::default();
    let r = &d.rates;
    let f = FptSection::default();
    let list = |v: &[f64]| {
        let items: Vec<String> = v.iter().map(|x| format!("{x:e}")).collect();
        format!("[{}]", items.join(", "))
    };
    let mut text = format!(
        r#"# dispmix case file. Every key is optional; the values below are the defaults
# (the paper's values where the paper gives them: Frungieri et al., Chem. Eng. Sci. 2022).
# Unknown keys are rejected. Relative paths are resolved against this file's folder.

[fpt]
# First-passage-time breakup frequency f(sigma_cr) from the tracers' stress histories (Fig. 10).
stress_min = {f_min:e}            # smallest critical stress, Pa
stress_max = {f_max:e}            # largest critical stress, Pa
count = {f_count}                 # log-spaced critical stresses
estimator = "{f_est}"        # "censored" (events / observed time) or "paper" (1 / <tau>)
resamples = {f_res}             # bootstrap resamples over trajectories
confidence = {f_conf}           # confidence level of the band
seed = {f_seed}                # bootstrap seed

[pbe]
# Fragmentation population balance, paper eqs. 12-13.
classes = {classes}                 # number of size classes P (primary particles per agglomerate)
initial_size = {initial_size}            # every agglomerate starts in this class
initial_concentration = {initial_concentration:e}  # its number concentration, 1/m^3
kernel = "{kernel}"            # "ternary" (paper), "binary-uniform", or "table" with kernel_file
# kernel_file = "beta.csv"      # CSV with columns p, q, beta (for kernel = "table")
method = "{method}"              # "adams" (variable-order Adams-Moulton) or "exact"
rtol = {rtol:e}                  # relative tolerance of the Adams integrator
atol = {atol:e}                 # absolute tolerance, 1/m^3
times_count = {times_count}             # log-spaced output times (plus t = 0)
t_start = {t_start:e}               # first output time, s
t_end = {t_end:e}                   # last output time, s; 0 = automatic, 30 / (smallest nonzero rate)
hamaker = {hamaker}   # Hamaker constants A_H, J: one run each
primary_radius = {primary_radius:e}       # primary particle radius a, m

[pbe.rates]
# Breakup frequency f(p) = F(sigma_cr(p)).
source = "{source}"               # "law" (below) or "file" (CSV with columns p, rate in 1/s)
# file = "rates.csv"
# Critical stress sigma_cr = fr_prefactor * (A_H / a^3) * (Rg/a)^exponent, with p = kf (Rg/a)^df.
# The default prefactor makes a 96-particle agglomerate with A_H = 9.66e-20 J break at 0.197 MPa,
# the end stress of the paper's Fig. 7 ramp: replace it with a DEM campaign's fit.
fr_prefactor = {fr:e}
exponent = {exponent:e}             # the paper finds -0.75 ... -1.0
kf = {kf:e}                   # fractal prefactor
df = {df:e}                    # fractal dimension
# Breakup frequency table F(sigma): a CSV (sigma in Pa, frequency in 1/s) or the HDF5 file of
# `dispmix fpt`. Without a file the inline table below is used: a placeholder with the two slopes
# of the paper's Fig. 10 (n = 0.2), not the paper's data.
# table_file = "fpt.h5"
table_sigma = {ts}
table_frequency = {tf}
interpolation = "{interp}"          # "linear" (paper) or "log-log"
out_of_range = "{oor}"            # "clamp" (use the end value, warn) or "error"
{dem}"#,
        classes = d.classes,
        initial_size = d.initial_size,
        initial_concentration = d.initial_concentration,
        kernel = d.kernel,
        method = d.method,
        rtol = d.rtol,
        atol = d.atol,
        times_count = d.times_count,
        t_start = d.t_start,
        t_end = d.t_end,
        hamaker = list(&d.hamaker),
        primary_radius = d.primary_radius,
        source = r.source,
        fr = r.fr_prefactor,
        exponent = r.exponent,
        kf = r.kf,
        df = r.df,
        ts = list(&r.table_sigma),
        tf = list(&r.table_frequency),
        interp = r.interpolation,
        oor = r.out_of_range,
        f_min = f.stress_min,
        f_max = f.stress_max,
        f_count = f.count,
        f_est = f.estimator,
        f_res = f.resamples,
        f_conf = f.confidence,
        f_seed = f.seed,
        dem = dem::dem_toml(),
    );
    text.push('\n');
    text.push_str(&flow::flow_case_toml("mixer"));
    text.push('\n');
    text.push_str(&track_case_toml());
    text.push('\n');
    text.push_str(&study_case_toml());
    text
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The commented template parses back to exactly the defaults.
    #[test]
    fn template_is_the_default_case() {
        let case = Case::from_toml(&default_case_toml(), "template").unwrap();
        assert_eq!(case, Case::default());
    }

    /// The stored TOML round-trips.
    #[test]
    fn case_round_trips_through_toml() {
        let mut case = Case::default();
        case.pbe.classes = 7;
        case.pbe.hamaker = vec![1e-20];
        let back = Case::from_toml(&case.to_toml(), "round trip").unwrap();
        assert_eq!(back, case);
    }

    #[test]
    fn unknown_keys_and_wrong_types_are_rejected() {
        let err = Case::from_toml("[pbe]\nclases = 3\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("c.toml") && err.contains("clases"), "{err}");
        let err = Case::from_toml("[pbe]\nclasses = \"many\"\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(
            err.contains("classes") || err.contains("invalid type"),
            "{err}"
        );
        let err = Case::from_toml("[flux]\n", "c.toml")
            .unwrap_err()
            .to_string();
        assert!(err.contains("flux"), "{err}");
    }

    /// The placeholder table matches the documented law at its breakpoints.
    #[test]
    fn placeholder_table_follows_its_documented_law() {
        let (s, f) = placeholder_table();
        assert_eq!(s.first(), Some(&1e3));
        assert_eq!(s.last(), Some(&1e7));
        assert_eq!(f[0], 10.0);
        assert_eq!(f[8], 1.0); // 100 kPa
        assert!((f[16] - 1e-8).abs() < 1e-6);
    }
}
