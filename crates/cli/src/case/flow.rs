//! `[flow]`: the CFD stage (paper section 2.1; `physics.md` section 2). Resolved and checked by
//! `stages::flow::FlowSettings::resolve`.

use serde::{Deserialize, Serialize};

/// `[flow]`: geometry, fluid, time stepping and storage of the flow stage.
///
/// One power-law index per case: the paper's three fluids (n = 0.2, 0.4, 0.8) are three cases,
/// each giving one flow file that the tracking stage reads (compare them with
/// `dispmix flow-cdf a.h5 b.h5 c.h5`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FlowSection {
    /// "mixer" (default), "couette" or "channel".
    pub geometry: String,
    /// "quasi-steady" (default: each rotor position solved without inertia, as Re << 1 allows)
    /// or "transient" (BDF2 on the sliding mesh, started from the quasi-steady flow at t = 0).
    pub mode: String,
    /// Power-law index n of `mu = k gdot^(n-1)`, in (0, 2] (default 0.2, the paper's fluid of
    /// Figs. 2-3 and 10).
    pub power_law_index: f64,
    /// Consistency k, Pa s^n (default 5.8e4, paper Table 1).
    pub consistency: f64,
    /// Regularising shear rate: the viscosity is bounded by `k gdot_min^(n-1)` at rest, 1/s
    /// (default 1e-2).
    pub shear_rate_min: f64,
    /// Shear rate above which the viscosity stops falling, 1/s (default 1e5).
    pub shear_rate_max: f64,
    /// Density, kg/m^3 (default 1000; enters the transient mode only).
    pub density: f64,
    /// Time between solver steps (transient) or rotor positions (quasi-steady), s (default 1e-3,
    /// the paper's: 0.18 degrees of rotor turn at 30 rpm).
    pub dt: f64,
    /// Number of solver steps or positions; 0 = automatic: the mixer's half-turn period over dt
    /// (999 at 30 rpm; the geometry repeats after half a turn at a 1:1 speed ratio), 1 for the
    /// steady Couette and channel flows (default 0).
    pub steps: usize,
    /// Store every k-th step (default 1). In quasi-steady mode the positions in between are
    /// not solved at all.
    pub store_every: usize,
    /// Store the cell fields in single precision (default false; tracking values stay f64).
    pub single_precision: bool,
    /// Relative change between Picard iterations at which a solve has converged (default 1e-6).
    pub tolerance: f64,
    /// Most Picard iterations per solve (default 200).
    pub max_iterations: usize,
    /// Quasi-steady mode: the stored positions are split into this many lanes of contiguous
    /// blocks (one block each, or with `mirror` the same slice of every quarter turn), solved
    /// at the same time, each on its share of the threads (warm-started along its block, the
    /// first position of each from rest or its mirror image); 0 = automatic: 2 in quasi-steady
    /// mode, 1 in transient mode, whose steps follow one another (default 0).
    pub lanes: usize,
    /// Quasi-steady mode: a position a quarter turn after a stored one starts from that one's
    /// mirror image, which the default mixer's symmetry makes the flow there to the tolerance
    /// (so it converges in a few iterations); used when the mesh has the symmetry and the
    /// quarter turn is a whole number of stored steps, in lanes and `--shard` runs alike
    /// (default true).
    pub mirror: bool,
    /// `[flow.mixer]`.
    pub mixer: MixerSection,
    /// `[flow.couette]`.
    pub couette: CouetteSection,
    /// `[flow.channel]`.
    pub channel: ChannelSection,
}

impl Default for FlowSection {
    fn default() -> Self {
        Self {
            geometry: "mixer".into(),
            mode: "quasi-steady".into(),
            power_law_index: 0.2,
            consistency: 5.8e4,
            shear_rate_min: 1e-2,
            shear_rate_max: 1e5,
            density: 1000.0,
            dt: 1e-3,
            steps: 0,
            store_every: 1,
            single_precision: false,
            tolerance: 1e-6,
            max_iterations: 200,
            lanes: 0,
            mirror: true,
            mixer: MixerSection::default(),
            couette: CouetteSection::default(),
            channel: ChannelSection::default(),
        }
    }
}

/// `[flow.mixer]`: the twin-rotor section (defaults from d_tip = 0.743 m; `docs/flow-geometry.md`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MixerSection {
    /// Mesh resolution knob, in (0, 10]: 1 ~20k cells (quick, default), 1.5 ~45k, 2.12 ~90k,
    /// 3 ~180k (the paper's 183,680); cell count grows as its square.
    pub resolution: f64,
    /// Rotor tip radius, m (default 0.3715 = d_tip / 2).
    pub tip_radius: f64,
    /// Rotor radius half-way between the tips, m (default 0.23).
    pub root_radius: f64,
    /// Half-angle of the tip land, degrees (default 5.157, i.e. 0.09 rad).
    pub land_half_angle_deg: f64,
    /// Gap between rotor tip and chamber wall, m (default 0.01).
    pub tip_clearance: f64,
    /// Distance between the rotor centres, m (default 0.86).
    pub centre_distance: f64,
    /// Distance of the ram and door walls from the rotor axis line, m (default 0.22).
    pub bridge_half_height: f64,
    /// Where the sliding interface crosses the tip gap, fraction from the tip, in (0, 1)
    /// (default 0.5).
    pub interface_fraction: f64,
    /// Speed of the left rotor, rpm (default 30, the paper's); it turns clockwise, the right
    /// one counter-clockwise.
    pub rotor_speed_rpm: f64,
    /// Right rotor speed over the left one (default 1).
    pub speed_ratio: f64,
    /// Direction of the left rotor's tips at t = 0, degrees from +x (default 0).
    pub left_tip_angle_deg: f64,
    /// Direction of the right rotor's tips at t = 0, degrees (default 90: a quarter turn of
    /// phase between the rotors).
    pub right_tip_angle_deg: f64,
}

impl Default for MixerSection {
    fn default() -> Self {
        let g = flow::geometry::MixerGeometry::default();
        Self {
            resolution: g.resolution,
            tip_radius: g.rotor.tip_radius,
            root_radius: g.rotor.root_radius,
            land_half_angle_deg: g.rotor.land_half_angle.to_degrees(),
            tip_clearance: g.tip_clearance,
            centre_distance: g.centre_distance,
            bridge_half_height: g.bridge_half_height,
            interface_fraction: g.interface_fraction,
            // The crate's 3.145 rad/s rounds 30 rpm (pi rad/s); the case states the rpm.
            rotor_speed_rpm: 30.0,
            speed_ratio: g.speed_ratio,
            left_tip_angle_deg: g.left_tip_angle.to_degrees(),
            right_tip_angle_deg: g.right_tip_angle.to_degrees(),
        }
    }
}

/// `[flow.couette]`: the circular Couette annulus (inner cylinder turning, a sliding interface
/// in the gap), for validation against the exact power-law solution.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CouetteSection {
    /// Inner cylinder radius, m (default 0.1).
    pub r_inner: f64,
    /// Outer cylinder radius, m (default 0.2).
    pub r_outer: f64,
    /// Sliding interface radius, m, strictly between (default 0.15).
    pub r_interface: f64,
    /// Speed of the inner cylinder, rpm (default 30).
    pub speed_rpm: f64,
    /// Cells across the rotating ring (default 8).
    pub n_radial_rotor: usize,
    /// Cells across the stationary ring (default 8).
    pub n_radial_stator: usize,
    /// Cells around the rotating ring (default 96).
    pub n_theta_rotor: usize,
    /// Cells around the stationary ring (default 120).
    pub n_theta_stator: usize,
}

impl Default for CouetteSection {
    fn default() -> Self {
        let g = flow::geometry::CouetteGeometry::default();
        Self {
            r_inner: g.r_inner,
            r_outer: g.r_outer,
            r_interface: g.r_interface,
            speed_rpm: 30.0,
            n_radial_rotor: g.n_radial_rotor,
            n_radial_stator: g.n_radial_stator,
            n_theta_rotor: g.n_theta_rotor,
            n_theta_stator: g.n_theta_stator,
        }
    }
}

/// `[flow.channel]`: the plane channel driven by a pressure difference (power-law Poiseuille).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ChannelSection {
    /// Channel length, m (default 0.1).
    pub length: f64,
    /// Half the wall distance, m (default 0.01).
    pub half_height: f64,
    /// Inlet minus outlet pressure, Pa (default 1e5).
    pub pressure_drop: f64,
    /// Cells along the channel (default 8).
    pub n_x: usize,
    /// Cells across the channel (default 16).
    pub n_y: usize,
}

impl Default for ChannelSection {
    fn default() -> Self {
        let g = flow::geometry::ChannelGeometry::default();
        Self {
            length: g.length,
            half_height: g.half_height,
            pressure_drop: g.pressure_drop,
            n_x: g.n_x,
            n_y: g.n_y,
        }
    }
}

/// The commented `[flow]` part of the default case; `geometry` picks which geometry subsection
/// is written (all three are valid in any case file).
pub fn flow_case_toml(geometry: &str) -> String {
    let d = FlowSection::default();
    let m = &d.mixer;
    let c = &d.couette;
    let ch = &d.channel;
    let mut s = format!(
        r#"
[flow]
# The CFD stage (paper section 2.1): power-law fluid mu = k gdot^(n-1) on a sliding mesh.
# One n per case: the paper's three fluids (n = 0.2, 0.4, 0.8) are three cases.
geometry = "{geometry}"          # "mixer", "couette" or "channel"
mode = "{mode}"        # "quasi-steady" (no inertia, each position alone) or "transient" (BDF2)
power_law_index = {n:?}       # n, in (0, 2]
consistency = {k:e}        # k, Pa s^n
shear_rate_min = {gmin:e}     # viscosity bound at rest k gdot_min^(n-1), 1/s
shear_rate_max = {gmax:e}      # viscosity stops falling above this shear rate, 1/s
density = {rho:e}           # kg/m^3 (transient mode only)
dt = {dt:e}                # time between steps / positions, s (0.18 deg at 30 rpm)
steps = {steps}                   # 0 = automatic: a half turn for the mixer (999), 1 otherwise
store_every = {every}             # store every k-th step
single_precision = {single}     # store cell fields as f32
tolerance = {tol:e}          # Picard convergence (relative change)
max_iterations = {maxit}          # Picard iterations per solve
lanes = {lanes}                   # quasi-steady: blocks of positions solved at once (0 = automatic: 2)
mirror = {mirror}                # quasi-steady: start a quarter turn later from the mirror image
"#,
        mode = d.mode,
        n = d.power_law_index,
        k = d.consistency,
        gmin = d.shear_rate_min,
        gmax = d.shear_rate_max,
        rho = d.density,
        dt = d.dt,
        steps = d.steps,
        every = d.store_every,
        single = d.single_precision,
        tol = d.tolerance,
        maxit = d.max_iterations,
        lanes = d.lanes,
        mirror = d.mirror,
    );
    let sub = match geometry {
        "couette" => format!(
            r#"
[flow.couette]
r_inner = {:?}               # inner cylinder radius, m
r_outer = {:?}               # outer cylinder radius, m
r_interface = {:?}          # sliding interface radius, m
speed_rpm = {:?}             # inner cylinder speed, rpm
n_radial_rotor = {}            # cells across the rotating ring
n_radial_stator = {}           # cells across the stationary ring
n_theta_rotor = {}            # cells around the rotating ring
n_theta_stator = {}          # cells around the stationary ring
"#,
            c.r_inner,
            c.r_outer,
            c.r_interface,
            c.speed_rpm,
            c.n_radial_rotor,
            c.n_radial_stator,
            c.n_theta_rotor,
            c.n_theta_stator
        ),
        "channel" => format!(
            r#"
[flow.channel]
length = {:?}                # m
half_height = {:?}          # half the wall distance, m
pressure_drop = {:e}       # inlet minus outlet pressure, Pa
n_x = {}                       # cells along
n_y = {}                      # cells across
"#,
            ch.length, ch.half_height, ch.pressure_drop, ch.n_x, ch.n_y
        ),
        _ => format!(
            r#"
[flow.mixer]
resolution = {:?}            # mesh knob: 1 ~20k cells (quick), 1.5 ~45k, 2.12 ~90k, 3 ~180k (paper)
tip_radius = {:?}         # rotor tip radius, m (d_tip / 2)
root_radius = {:?}          # rotor radius between the tips, m
land_half_angle_deg = {:?}  # half-angle of the tip land, degrees
tip_clearance = {:?}        # tip-wall gap, m
centre_distance = {:?}      # distance between the rotor centres, m
bridge_half_height = {:?}   # ram and door walls from the rotor axis line, m
interface_fraction = {:?}    # where the sliding interface crosses the tip gap, from the tip
rotor_speed_rpm = {:?}      # left rotor speed, rpm (clockwise; the right one turns the other way)
speed_ratio = {:?}           # right rotor speed / left
left_tip_angle_deg = {:?}    # left rotor tips at t = 0, degrees from +x
right_tip_angle_deg = {:?}  # right rotor tips at t = 0 (90: a quarter turn of phase)
"#,
            m.resolution,
            m.tip_radius,
            m.root_radius,
            m.land_half_angle_deg,
            m.tip_clearance,
            m.centre_distance,
            m.bridge_half_height,
            m.interface_fraction,
            m.rotor_speed_rpm,
            m.speed_ratio,
            m.left_tip_angle_deg,
            m.right_tip_angle_deg
        ),
    };
    s.push_str(&sub);
    s
}

/// The default case with the `[flow]` geometry set to `geometry` ("mixer", "couette" or
/// "channel") and that geometry's subsection written out: what
/// `dispmix case init --geometry GEOMETRY` writes.
pub fn case_toml_for_geometry(geometry: &str) -> String {
    super::default_case_toml().replace(&flow_case_toml("mixer"), &flow_case_toml(geometry))
}
