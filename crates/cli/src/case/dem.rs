//! `[dem]`: the DEM campaign of agglomerate breakup under a shear ramp (paper section 3.2,
//! Figs. 7-9): sizes x structures x orientations x Hamaker constants, one independent run each.

use serde::{Deserialize, Serialize};

/// `[dem]`: the agglomerates, the model and the campaign.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DemSection {
    /// Agglomerate sizes N, primary particles (default the paper's 12, 24, 48, 96, 192, 384);
    /// each at least 3.
    pub sizes: Vec<usize>,
    /// Random structures per size (default 10), at least 1.
    pub structures: usize,
    /// Initial orientations per structure, 1 to 3 (default 3: the paper's three mutually
    /// perpendicular ones).
    pub orientations: usize,
    /// Hamaker constants A_H, J (default the paper's 0.966e-20, 9.66e-20, 22.8e-20).
    pub hamaker: Vec<f64>,
    /// Fractal dimension d_f of the generated agglomerates (default 2.3), in (1, 3).
    pub df: f64,
    /// Fractal prefactor k_f in N = k_f (Rg/a)^d_f (default 1.68: the paper's Rg range).
    pub kf: f64,
    /// Primary particle radius a, m (default 100e-9).
    pub primary_radius: f64,
    /// Viscosity of the medium, Pa s (default 1e3); only the stress mu*gdot and the strain
    /// matter, mu sets how much strain a time step takes.
    pub viscosity: f64,
    /// Time step of the explicit Euler integration, s (default 1e-5).
    pub dt: f64,
    /// Steps between full refreshes (far field and factorisation) of the grand resistance
    /// matrix (default 10), >= 1; in between the rotating-frame update (docs/dem.md).
    pub far_field_refresh: usize,
    /// Imposed flow shape: "simple-shear" (default, u_x = gdot y) or "planar-elongation"
    /// (u_x = gdot x / 2, u_y = -gdot y / 2).
    pub flow: String,
    /// Seed of the structures (default 2022): structure s of size N is generated with a seed
    /// mixed from this, N and s, so adding sizes or structures keeps the existing ones.
    pub seed: u64,
    /// Confidence level of the power-law fits' intervals (default 0.95), in (0, 1).
    pub confidence: f64,
    /// A snapshot of the positions every this many steps, 0 for only the start, the first
    /// breakup and the end (default 0).
    pub snapshot_every: usize,
    /// A history row (time, stress, Rg/a, coordination, fragments) every this many steps
    /// (default 100), >= 1.
    pub record_every: usize,
    /// The shear ramp.
    pub ramp: RampSection,
}

impl Default for DemSection {
    fn default() -> Self {
        Self {
            sizes: vec![12, 24, 48, 96, 192, 384],
            structures: 10,
            orientations: 3,
            hamaker: vec![0.966e-20, 9.66e-20, 22.8e-20],
            df: sd::aggregate::DEFAULT_DF,
            kf: sd::aggregate::DEFAULT_KF,
            primary_radius: 100e-9,
            viscosity: 1e3,
            dt: 1e-5,
            far_field_refresh: 10,
            flow: "simple-shear".into(),
            seed: 2022,
            confidence: 0.95,
            snapshot_every: 0,
            record_every: 100,
            ramp: RampSection::default(),
        }
    }
}

/// `[dem.ramp]`: the stress mu*gdot rises linearly until the first breakup, then is held until
/// the fragment sizes stop changing.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RampSection {
    /// Stress at t = 0, Pa (default 0), >= 0.
    pub initial_stress: f64,
    /// Slope of the ramp, Pa/s (default 1e6: 0.2 MPa after 0.2 s), >= 0 (0 only with a positive
    /// initial_stress).
    pub stress_rate: f64,
    /// Steps a split of the bond graph must last (not healing back to one fragment) to count as
    /// the first breakup (default 200 = 2 ms at dt = 1e-5 s); 0 counts every split at once.
    pub confirm_steps: usize,
    /// Steps the sorted fragment sizes must stay unchanged after the first breakup for the run
    /// to end at equilibrium (default 10000), >= 1.
    pub hold_steps: usize,
    /// Longest simulated time of a run, s (default 1.0), > 0.
    pub max_time: f64,
}

impl Default for RampSection {
    fn default() -> Self {
        Self {
            initial_stress: 0.0,
            stress_rate: 1e6,
            confirm_steps: 200,
            hold_steps: 10_000,
            max_time: 1.0,
        }
    }
}

/// The commented `[dem]` part of `dispmix case init`.
pub(crate) fn dem_toml() -> String {
    let d = DemSection::default();
    let r = &d.ramp;
    let sizes: Vec<String> = d.sizes.iter().map(|s| s.to_string()).collect();
    let hamaker: Vec<String> = d.hamaker.iter().map(|h| format!("{h:e}")).collect();
    format!(
        r#"
[dem]
# DEM campaign of breakup under a shear ramp (paper section 3.2, Figs. 7-9):
# one run per size x structure x orientation x Hamaker constant.
sizes = [{sizes}]   # agglomerate sizes N (primary particles), each >= 3
structures = {structures}               # random structures per size
orientations = {orientations}              # initial orientations per structure, 1 ..= 3
hamaker = [{hamaker}]   # Hamaker constants A_H, J
df = {df:e}                    # fractal dimension d_f of the agglomerates, in (1, 3)
kf = {kf:e}                   # fractal prefactor k_f, N = k_f (Rg/a)^d_f
primary_radius = {a:e}       # primary particle radius a, m
viscosity = {mu:e}              # medium viscosity, Pa s (sets the strain per time step)
dt = {dt:e}                  # time step, s
far_field_refresh = {ffr}        # steps between far-field refreshes, >= 1
flow = "{flow}"         # "simple-shear" or "planar-elongation"
seed = {seed}                 # seed of the structures
confidence = {conf}           # confidence level of the power-law fits
snapshot_every = {snap}           # snapshot every this many steps (0: start, first breakup, end)
record_every = {rec}           # history row every this many steps

[dem.ramp]
initial_stress = {s0:e}         # stress at t = 0, Pa
stress_rate = {rate:e}          # slope of the ramp, Pa/s
confirm_steps = {confirm}           # steps a split must last to count as the first breakup
hold_steps = {hold}           # steps the fragment sizes must stay unchanged after the first breakup
max_time = {tmax:e}               # longest simulated time of a run, s
"#,
        sizes = sizes.join(", "),
        structures = d.structures,
        orientations = d.orientations,
        hamaker = hamaker.join(", "),
        df = d.df,
        kf = d.kf,
        a = d.primary_radius,
        mu = d.viscosity,
        dt = d.dt,
        ffr = d.far_field_refresh,
        flow = d.flow,
        seed = d.seed,
        conf = d.confidence,
        snap = d.snapshot_every,
        rec = d.record_every,
        s0 = r.initial_stress,
        rate = r.stress_rate,
        confirm = r.confirm_steps,
        hold = r.hold_steps,
        tmax = r.max_time,
    )
}
