//! A new flow step into the two-step window.

use std::sync::Arc;

use super::sample::{COLUMNS, VISCOSITY};
use super::zoned::{Step, ZonedField};
use crate::error::TrackError;
use crate::shepard::ShepardField;

impl ZonedField {
    /// Adds the flow step at `time`: `values[z]` holds zone z's node-major columns
    /// (`values[z][k * 7 + c]`, column c of node k in the order the zone's points were given;
    /// [`super::COLUMNS`]), absolute-frame components at the node's position at `time`.
    ///
    /// The two latest steps are kept: the first two pushes allocate, every later one overwrites
    /// the oldest step's values in place ([`ShepardField::set_values`]); the geometry (search
    /// trees, nodal fits) is never rebuilt. This serves both a stored run (push the stored steps
    /// one after the other) and a run beside the flow solver (push each step as it is solved).
    ///
    /// # Errors
    ///
    /// [`TrackError::NonFiniteTime`], [`TrackError::NonIncreasingTime`],
    /// [`TrackError::ZoneCount`], [`TrackError::ZoneValues`] (a zone's values have the wrong
    /// length, are not finite, or a viscosity is not positive: it is interpolated in log form,
    /// [`super::VISCOSITY`]). Every check is made before anything changes: on error the
    /// field is unchanged.
    pub fn push_step<V: AsRef<[f64]>>(
        &mut self,
        time: f64,
        values: &[V],
    ) -> Result<(), TrackError> {
        if !time.is_finite() {
            return Err(TrackError::NonFiniteTime { time });
        }
        if let Some(previous) = self.latest_time() {
            if time <= previous {
                return Err(TrackError::NonIncreasingTime { previous, time });
            }
        }
        if values.len() != self.zones.len() {
            return Err(TrackError::ZoneCount {
                expected: self.zones.len(),
                got: values.len(),
            });
        }
        let in_zone = |zone: usize| {
            move |e| TrackError::ZoneValues {
                zone,
                source: Box::new(e),
            }
        };

        if self.steps.len() < 2 {
            let fields = self
                .zones
                .iter()
                .zip(values)
                .enumerate()
                .map(|(z, (zone, v))| {
                    ShepardField::with_log_columns(
                        Arc::clone(zone.geometry()),
                        v.as_ref().to_vec(),
                        COLUMNS,
                        &[VISCOSITY],
                    )
                    .map_err(in_zone(z))
                })
                .collect::<Result<Vec<_>, _>>()?;
            let rotations = self.rotations_at(time);
            self.steps.push(Step {
                time,
                fields,
                rotations,
            });
            return Ok(());
        }
        // Checked and copied in one pass per zone, made current only once every zone passed.
        for (z, (field, v)) in self.steps[0].fields.iter_mut().zip(values).enumerate() {
            field.stage_values(v.as_ref()).map_err(in_zone(z))?;
        }
        let mut oldest = self.steps.remove(0);
        for field in oldest.fields.iter_mut() {
            field.commit_staged();
        }
        oldest.time = time;
        oldest.rotations = self.rotations_at(time);
        self.steps.push(oldest);
        Ok(())
    }
}
