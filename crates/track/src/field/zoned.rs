//! The zoned, time-dependent interpolated flow field: its parts and how a point finds its zone.

use super::motion::Rotation;
use super::zone::Zone;
use crate::error::TrackError;
use crate::shepard::ShepardField;

/// Which velocity gradient the field reports.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GradientSource {
    /// The interpolated gradient columns `du/dx, du/dy, dv/dx, dv/dy` of the nodes (the flow
    /// solver's own gradients, interpolated like any other value, as the paper does). Default.
    #[default]
    Columns,
    /// The analytic gradient of the interpolated velocity (the Shepard gradient of the `u`, `v`
    /// columns): consistent with the velocity the tracers move with, about twice the cost.
    Differentiated,
}

/// One stored flow step: its time and one interpolant per zone.
#[derive(Debug)]
pub(super) struct Step {
    pub(super) time: f64,
    pub(super) fields: Vec<ShepardField>,
    /// Per zone `R(theta(time))`: computed once per step, so that a query at a step time (every
    /// explicit Euler query) needs no sine or cosine to find its zone.
    pub(super) rotations: Vec<Rotation>,
}

/// A flow field given on nodes grouped in rigidly moving zones, at a sequence of times, and
/// interpolated in space (modified quadratic Shepard, per zone, in the zone's frame) and in time
/// (linearly between the two steps it keeps).
///
/// - Zones ([`Zone`]): nodes fixed in the zone frame, a [`super::RigidMotion`], a
///   [`super::Region`]. The first zone whose region contains a point owns it (`zone_at`); its
///   interpolant alone is used, so values never mix across a sliding interface.
/// - Steps ([`ZonedField::push_step`]): per zone the seven node columns ([`super::COLUMNS`]),
///   absolute-frame components at the nodes' positions at that time. Only the two latest steps
///   are kept; a third push overwrites the oldest in place.
/// - Evaluation ([`super::VelocityField::sample`], `evaluate.rs`): at any time between the
///   two kept steps.
#[derive(Debug)]
pub struct ZonedField {
    pub(super) zones: Vec<Zone>,
    /// At most two, oldest first.
    pub(super) steps: Vec<Step>,
    pub(super) gradient: GradientSource,
}

impl ZonedField {
    /// A field on `zones` (tried in this order), holding no step yet.
    ///
    /// # Errors
    ///
    /// [`TrackError::NoZones`].
    pub fn new(zones: Vec<Zone>) -> Result<Self, TrackError> {
        if zones.is_empty() {
            return Err(TrackError::NoZones);
        }
        Ok(Self {
            zones,
            steps: Vec::with_capacity(2),
            gradient: GradientSource::default(),
        })
    }

    /// The same field reporting the gradient from `source`.
    pub fn with_gradient_source(mut self, source: GradientSource) -> Self {
        self.gradient = source;
        self
    }

    /// Where the gradient comes from.
    pub fn gradient_source(&self) -> GradientSource {
        self.gradient
    }

    /// The zones.
    pub fn zones(&self) -> &[Zone] {
        &self.zones
    }

    /// The times of the kept steps, oldest first (none, one or two).
    pub fn times(&self) -> Vec<f64> {
        self.steps.iter().map(|s| s.time).collect()
    }

    /// The newest step's time.
    pub fn latest_time(&self) -> Option<f64> {
        self.steps.last().map(|s| s.time)
    }

    /// Computes the nodal fits of every zone now instead of on first use: once per mesh (a
    /// fraction of a second for the paper's ~360k nodes), after which a step no longer pays for
    /// the fits of the regions its tracers enter for the first time; and every locally
    /// degenerate neighbourhood is found before the run rather than when a tracer reaches it.
    ///
    /// # Errors
    ///
    /// [`TrackError::ZoneFit`]: the lowest zone's [`crate::shepard::ShepardGeometry::prepare_all`]
    /// error (a singular fit, its node index in that zone's numbering).
    pub fn prepare_fits(&self) -> Result<(), TrackError> {
        self.zones.iter().enumerate().try_for_each(|(zone, z)| {
            z.geometry().prepare_all().map_err(|e| TrackError::ZoneFit {
                zone,
                source: Box::new(e),
            })
        })
    }

    /// The zone owning the absolute point `p` at time `t`, and `p` in that zone's frame.
    pub fn zone_at(&self, p: [f64; 2], t: f64) -> Option<(usize, [f64; 2])> {
        if let Some(step) = self.steps.iter().find(|s| s.time == t) {
            return self.zones.iter().zip(&step.rotations).enumerate().find_map(
                |(z, (zone, &r))| {
                    let xi = zone.motion().to_zone_with(r, p);
                    zone.contains(xi).then_some((z, xi))
                },
            );
        }
        self.zones.iter().enumerate().find_map(|(z, zone)| {
            let xi = zone.motion().to_zone(p, t);
            zone.contains(xi).then_some((z, xi))
        })
    }

    /// `R(theta(t))` of zone `z`: the kept step's if `t` is a step time, else computed.
    pub(super) fn rotation(&self, z: usize, t: f64) -> Rotation {
        match self.steps.iter().find(|s| s.time == t) {
            Some(step) => step.rotations[z],
            None => self.zones[z].motion().rotation(t),
        }
    }

    /// Per zone `R(theta(t))`, for a new step at time `t`.
    pub(super) fn rotations_at(&self, t: f64) -> Vec<Rotation> {
        self.zones.iter().map(|z| z.motion().rotation(t)).collect()
    }

    /// The rotation that carries a step's absolute-frame values at time `step_time` to time `t`
    /// in zone `z`: `R(theta(t) - theta(step_time)) = R(omega (t - step_time))`.
    pub(super) fn turn(&self, z: usize, step_time: f64, t: f64) -> Rotation {
        Rotation::new(self.zones[z].motion().omega * (t - step_time))
    }
}
