//! The DEM stage: the campaign's runs (size x structure x orientation x Hamaker constant), one
//! run as a function of `(case, run index)`, and the analysis of the finished runs.
//!
//! A run is independent of every other: its agglomerate is generated from the case's seed, the
//! size and the structure number alone, turned to its orientation, and sheared with its
//! Hamaker constant. So runs can go in any order, on any machine ([`run_single`]), and a
//! campaign is the union of its runs.

use std::ops::ControlFlow;

use anyhow::Result;
use sd::aggregate::AggregateParams;
use sd::analysis::{
    fit_power_law, fr_collapse, largest_fragment_pdf, FrCollapse, FragmentPdf, HamakerGroup,
    PowerLawFit,
};
use sd::dem::{BreakupResult, DemParams, DemProgress, ShearRamp, SIMPLE_SHEAR};

use crate::case::DemSection;
use crate::error::InputError;

pub mod campaign;

/// Planar elongation `u_x = x/2, u_y = -y/2` (unit generalised rate).
const PLANAR_ELONGATION: [[f64; 3]; 3] = [[0.5, 0.0, 0.0], [0.0, -0.5, 0.0], [0.0, 0.0, 0.0]];

/// One run of the campaign.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunSpec {
    /// Place in the campaign's run list (sizes, then structures, orientations, Hamaker
    /// constants, the last varying fastest).
    pub index: usize,
    /// Primary particles N.
    pub n: usize,
    /// Structure number, `0 .. structures`.
    pub structure: usize,
    /// Orientation, `0 .. orientations` ([`sd::dem::rotate_to_orientation`]).
    pub orientation: usize,
    /// Hamaker constant, J.
    pub hamaker: f64,
}

impl RunSpec {
    /// The run's file name in a runs folder, e.g. `n0048-s003-o1-h9.6600e-20.h5`.
    pub fn file_stem(&self) -> String {
        format!(
            "n{:04}-s{:03}-o{}-h{:.4e}",
            self.n, self.structure, self.orientation, self.hamaker
        )
    }
}

/// A finished run: what it was and what came out.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    /// The run.
    pub spec: RunSpec,
    /// Radius of gyration of the initial agglomerate over `a`.
    pub rg_over_a: f64,
    /// The simulation's result (snapshots empty when read back from a campaign file).
    pub result: BreakupResult,
}

/// The checked settings of a `[dem]` section.
#[derive(Clone, Debug)]
pub struct DemSettings {
    /// Sizes N.
    pub sizes: Vec<usize>,
    /// Structures per size.
    pub structures: usize,
    /// Orientations per structure.
    pub orientations: usize,
    /// Hamaker constants, J.
    pub hamaker: Vec<f64>,
    /// The generator's settings (its seed is set per structure).
    pub aggregate: AggregateParams,
    /// Seed of the structures.
    pub seed: u64,
    /// The DEM model (its Hamaker constant is set per run).
    pub params: DemParams,
    /// The protocol.
    pub ramp: ShearRamp,
    /// Confidence level of the fits.
    pub confidence: f64,
}

fn bad(field: &str, message: impl std::fmt::Display) -> anyhow::Error {
    InputError::new(format!("dem.{field}: {message}")).into()
}

/// An `sd` validation error as an input error on the case field it came from.
fn from_sd(prefix: &str, e: sd::SdError) -> anyhow::Error {
    match e {
        sd::SdError::InvalidArgument { name, message } => bad(&format!("{prefix}{name}"), message),
        other => bad(prefix.trim_end_matches('.'), other),
    }
}

impl DemSettings {
    /// Checks a `[dem]` section, naming the first bad field and its allowed range.
    pub fn resolve(s: &DemSection) -> Result<Self> {
        if s.sizes.is_empty() {
            return Err(bad("sizes", "needs at least one size"));
        }
        for (k, &n) in s.sizes.iter().enumerate() {
            if !(3..=100_000).contains(&n) {
                return Err(bad(
                    &format!("sizes[{k}]"),
                    format!("must be in 3 ..= 100000 primary particles, got {n}"),
                ));
            }
            if s.sizes[..k].contains(&n) {
                return Err(bad(&format!("sizes[{k}]"), format!("{n} is listed twice")));
            }
        }
        if !(1..=100_000).contains(&s.structures) {
            return Err(bad(
                "structures",
                format!("must be in 1 ..= 100000, got {}", s.structures),
            ));
        }
        if !(1..=3).contains(&s.orientations) {
            return Err(bad(
                "orientations",
                format!("must be 1, 2 or 3, got {}", s.orientations),
            ));
        }
        if s.hamaker.is_empty() {
            return Err(bad("hamaker", "needs at least one Hamaker constant"));
        }
        for (k, &h) in s.hamaker.iter().enumerate() {
            if !(h > 0.0 && h < 1e-16) {
                return Err(bad(
                    &format!("hamaker[{k}]"),
                    format!("must be in (0, 1e-16) J, got {h}"),
                ));
            }
            if s.hamaker[..k].contains(&h) {
                return Err(bad(
                    &format!("hamaker[{k}]"),
                    format!("{h} is listed twice"),
                ));
            }
        }
        if !(s.primary_radius > 0.0 && s.primary_radius < 1e-3) {
            return Err(bad(
                "primary_radius",
                format!("must be in (0, 1e-3) m, got {}", s.primary_radius),
            ));
        }
        if !(s.confidence > 0.0 && s.confidence < 1.0) {
            return Err(bad(
                "confidence",
                format!("must be in (0, 1), got {}", s.confidence),
            ));
        }
        let gradient = match s.flow.as_str() {
            "simple-shear" => SIMPLE_SHEAR,
            "planar-elongation" => PLANAR_ELONGATION,
            other => {
                return Err(bad(
                    "flow",
                    format!("must be \"simple-shear\" or \"planar-elongation\", got {other:?}"),
                ))
            }
        };
        let aggregate = AggregateParams {
            df: s.df,
            kf: s.kf,
            ..AggregateParams::default()
        };
        let smallest = *s.sizes.iter().min().expect("sizes is not empty");
        aggregate.validate(smallest).map_err(|e| bad("df/kf", e))?;
        let mut params = DemParams {
            viscosity: s.viscosity,
            dt: s.dt,
            far_field_refresh: s.far_field_refresh,
            ..DemParams::default()
        };
        params.contact.radius = s.primary_radius;
        for &h in &s.hamaker {
            params.contact.hamaker = h;
            params.validate().map_err(|e| from_sd("", e))?;
        }
        let ramp = ShearRamp {
            gradient,
            initial_stress: s.ramp.initial_stress,
            stress_rate: s.ramp.stress_rate,
            confirm_steps: s.ramp.confirm_steps,
            hold_steps_stable: s.ramp.hold_steps,
            max_time: s.ramp.max_time,
            record_every: s.record_every,
            snapshot_every: s.snapshot_every,
        };
        ramp.validate().map_err(|e| {
            // The ramp's fields live in [dem.ramp] except the two output intervals.
            match &e {
                sd::SdError::InvalidArgument { name, .. }
                    if name == "record_every" || name == "snapshot_every" =>
                {
                    from_sd("", e)
                }
                sd::SdError::InvalidArgument { name, .. } if name == "hold_steps_stable" => {
                    bad("ramp.hold_steps", "must be at least 1 step, got 0")
                }
                _ => from_sd("ramp.", e),
            }
        })?;
        Ok(Self {
            sizes: s.sizes.clone(),
            structures: s.structures,
            orientations: s.orientations,
            hamaker: s.hamaker.clone(),
            aggregate,
            seed: s.seed,
            params,
            ramp,
            confidence: s.confidence,
        })
    }

    /// Every run of the campaign, in index order.
    pub fn runs(&self) -> Vec<RunSpec> {
        let mut out = Vec::new();
        for &n in &self.sizes {
            for structure in 0..self.structures {
                for orientation in 0..self.orientations {
                    for &hamaker in &self.hamaker {
                        out.push(RunSpec {
                            index: out.len(),
                            n,
                            structure,
                            orientation,
                            hamaker,
                        });
                    }
                }
            }
        }
        out
    }

    /// The run with this index.
    pub fn run(&self, index: usize) -> Result<RunSpec> {
        let runs = self.runs();
        runs.get(index).copied().ok_or_else(|| {
            InputError::new(format!(
                "run index {index} is out of range: the campaign has {} runs (0 ..= {})",
                runs.len(),
                runs.len().saturating_sub(1)
            ))
            .into()
        })
    }

    /// The run of this size, structure, orientation and Hamaker constant (which need not be in
    /// the campaign's lists; its index is then the number of runs).
    pub fn spec_for(
        &self,
        n: usize,
        structure: usize,
        orientation: usize,
        hamaker: f64,
    ) -> RunSpec {
        let index = self
            .runs()
            .iter()
            .find(|r| {
                r.n == n
                    && r.structure == structure
                    && r.orientation == orientation
                    && r.hamaker == hamaker
            })
            .map_or(self.runs().len(), |r| r.index);
        RunSpec {
            index,
            n,
            structure,
            orientation,
            hamaker,
        }
    }

    /// The seed of structure `structure` of size `n`: SplitMix64 of the case seed, `n` and the
    /// structure number, so that it depends on nothing else.
    pub fn structure_seed(&self, n: usize, structure: usize) -> u64 {
        splitmix(splitmix(self.seed ^ splitmix(n as u64)) ^ structure as u64)
    }

    /// The agglomerate of a run, in units of `a`, turned to its orientation, and its `Rg/a`.
    pub fn agglomerate(&self, spec: &RunSpec) -> Result<(Vec<[f64; 3]>, f64)> {
        let params = AggregateParams {
            seed: self.structure_seed(spec.n, spec.structure),
            ..self.aggregate
        };
        let agg = sd::aggregate::generate(spec.n, params)?;
        let turned = sd::dem::rotate_to_orientation(&agg.positions, spec.orientation)?;
        Ok((turned, agg.rg))
    }

    /// The model of a run: the case's with the run's Hamaker constant.
    pub fn params_for(&self, spec: &RunSpec) -> DemParams {
        let mut p = self.params;
        p.contact.hamaker = spec.hamaker;
        p
    }

    /// Time steps of a run that reaches `max_time` (an upper bound, for progress bars).
    pub fn max_steps(&self) -> u64 {
        (self.ramp.max_time / self.params.dt).ceil() as u64
    }
}

/// SplitMix64 finaliser (Steele, Lea & Flood 2014).
fn splitmix(x: u64) -> u64 {
    let mut z = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Simulates one run with the DEM: generate, orient, shear. `observer` sees the progress.
pub fn simulate_run(
    settings: &DemSettings,
    spec: &RunSpec,
    observer: &mut dyn FnMut(&DemProgress) -> ControlFlow<()>,
) -> Result<RunRecord> {
    let (positions, rg_over_a) = settings.agglomerate(spec)?;
    let result = sd::dem::simulate_breakup(
        &positions,
        &settings.params_for(spec),
        &settings.ramp,
        observer,
    )?;
    Ok(RunRecord {
        spec: *spec,
        rg_over_a,
        result,
    })
}

/// The power-law fit of one Hamaker constant.
#[derive(Clone, Debug, PartialEq)]
pub struct HamakerFit {
    /// Hamaker constant, J.
    pub hamaker: f64,
    /// Runs with this constant.
    pub runs: usize,
    /// Runs that broke (those fitted).
    pub broken: usize,
    /// `sigma_cr = C (Rg/a)^q` (C in Pa); `None` when fewer than two distinct sizes broke.
    pub fit: Option<PowerLawFit>,
}

/// The analysis of a campaign (paper Figs. 7-9).
#[derive(Clone, Debug, PartialEq)]
pub struct DemAnalysis {
    /// Per Hamaker constant, in the case's order.
    pub per_hamaker: Vec<HamakerFit>,
    /// The collapse of `Fr = sigma_cr a^3 / A_H`; `None` when fewer than two sizes broke.
    pub collapse: Option<FrCollapse>,
    /// Largest-fragment PDF right after the first breakup (runs that broke); `None` if none.
    pub pdf_first: Option<FragmentPdf>,
    /// Largest-fragment PDF at the end of the runs that broke.
    pub pdf_final: Option<FragmentPdf>,
    /// Primary particle radius used for `Fr`, m.
    pub radius: f64,
}

/// Fits and PDFs over finished runs (any order). Runs that did not break are counted, not
/// fitted.
pub fn analyse(settings: &DemSettings, runs: &[RunRecord]) -> Result<DemAnalysis> {
    let radius = settings.params.contact.radius;
    let broke = |r: &RunRecord| r.result.critical_stress.is_some();
    let mut per_hamaker = Vec::new();
    let mut groups = Vec::new();
    for &h in &settings.hamaker {
        let mine: Vec<&RunRecord> = runs.iter().filter(|r| r.spec.hamaker == h).collect();
        let points: Vec<(f64, f64)> = mine
            .iter()
            .filter(|r| broke(r))
            .map(|r| (r.rg_over_a, r.result.critical_stress.expect("broke")))
            .collect();
        let fit = fit_power_law(&points, settings.confidence).ok();
        per_hamaker.push(HamakerFit {
            hamaker: h,
            runs: mine.len(),
            broken: points.len(),
            fit,
        });
        if !points.is_empty() {
            groups.push(HamakerGroup { hamaker: h, points });
        }
    }
    let collapse = fr_collapse(&groups, radius, settings.confidence).ok();
    let broken: Vec<&RunRecord> = runs.iter().filter(|r| broke(r)).collect();
    let first: Vec<Vec<usize>> = broken
        .iter()
        .map(|r| r.result.fragments_first.clone())
        .collect();
    let last: Vec<Vec<usize>> = broken
        .iter()
        .map(|r| r.result.fragments_final.clone())
        .collect();
    Ok(DemAnalysis {
        per_hamaker,
        collapse,
        pdf_first: largest_fragment_pdf(&first).ok(),
        pdf_final: largest_fragment_pdf(&last).ok(),
        radius,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::Case;

    #[test]
    fn default_case_resolves_to_the_paper_campaign() {
        let s = DemSettings::resolve(&DemSection::default()).unwrap();
        let runs = s.runs();
        assert_eq!(runs.len(), 6 * 10 * 3 * 3);
        assert_eq!(runs[0].n, 12);
        assert_eq!(runs[539].n, 384);
        assert!(runs.iter().enumerate().all(|(k, r)| r.index == k));
        assert_eq!(s.run(17).unwrap(), runs[17]);
        assert!(s.run(540).is_err());
        assert_eq!(s.spec_for(48, 2, 1, 9.66e-20), runs[2 * 90 + 2 * 9 + 3 + 1]);
        assert_eq!(s.params.dt, 1e-5);
        assert_eq!(s.max_steps(), 100_000);
    }

    /// Structure seeds depend on (seed, N, structure) only: adding sizes keeps the structures.
    #[test]
    fn structures_do_not_depend_on_the_lists() {
        let a = DemSettings::resolve(&DemSection::default()).unwrap();
        let section = DemSection {
            sizes: vec![48, 6],
            structures: 3,
            ..DemSection::default()
        };
        let b = DemSettings::resolve(&section).unwrap();
        assert_eq!(a.structure_seed(48, 2), b.structure_seed(48, 2));
        assert_ne!(a.structure_seed(48, 2), a.structure_seed(48, 3));
        assert_ne!(a.structure_seed(48, 2), a.structure_seed(96, 2));
        let spec = b.spec_for(6, 1, 2, 9.66e-20);
        let (x1, rg1) = a.agglomerate(&spec).unwrap();
        let (x2, rg2) = b.agglomerate(&spec).unwrap();
        assert_eq!((&x1, rg1), (&x2, rg2));
        // Orientations are rotations of one structure: same Rg, other positions.
        let (x0, rg0) = b
            .agglomerate(&RunSpec {
                orientation: 0,
                ..spec
            })
            .unwrap();
        assert_eq!(rg0, rg2);
        assert_ne!(x0, x2);
    }

    #[test]
    fn bad_sections_name_the_field() {
        let cases = [
            ("sizes = []", "dem.sizes"),
            ("sizes = [12, 2]", "dem.sizes[1]"),
            ("sizes = [12, 12]", "dem.sizes[1]"),
            ("structures = 0", "dem.structures"),
            ("orientations = 4", "dem.orientations"),
            ("hamaker = [1e-20, -1e-20]", "dem.hamaker[1]"),
            ("primary_radius = 0.0", "dem.primary_radius"),
            ("confidence = 1.0", "dem.confidence"),
            ("flow = \"vortex\"", "dem.flow"),
            ("df = 3.5", "dem.df/kf"),
            ("viscosity = -1.0", "dem.viscosity"),
            ("dt = 0.0", "dem.dt"),
            ("far_field_refresh = 0", "dem.far_field_refresh"),
            ("record_every = 0", "dem.record_every"),
            ("[dem.ramp]\nmax_time = 0.0", "dem.ramp.max_time"),
            ("[dem.ramp]\nstress_rate = -1.0", "dem.ramp.stress_rate"),
            ("[dem.ramp]\nhold_steps = 0", "dem.ramp.hold_steps"),
            (
                "[dem.ramp]\ninitial_stress = -5.0",
                "dem.ramp.initial_stress",
            ),
        ];
        for (line, field) in cases {
            let text = if line.starts_with('[') {
                line.to_string()
            } else {
                format!("[dem]\n{line}\n")
            };
            let case = Case::from_toml(&text, "t").unwrap();
            let err = DemSettings::resolve(&case.dem).unwrap_err();
            assert!(err.is::<InputError>(), "{line}: {err}");
            let err = err.to_string();
            assert!(err.starts_with(field), "{line}: {err}");
        }
    }
}
