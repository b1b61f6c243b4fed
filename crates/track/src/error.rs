//! The one error type of the crate.

use thiserror::Error;

/// Everything that can go wrong in `track`: bad input to the interpolant, the zoned field, the
/// tracers or the first-passage-time analysis, and the failures met during a run (a point
/// outside every weight radius or every zone, a time outside the kept flow steps, a nodal fit
/// that no fallback can make well conditioned, a tracer that cannot be put back).
///
/// Every message names the argument at fault and, for a range, the allowed range.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum TrackError {
    /// `nq` is outside QSHEP2D's range.
    #[error(
        "nq = {nq} is out of range: the nodal least-squares fit needs 5 <= nq <= min(40, N - 1), \
         here N = {nodes} nodes so nq <= {max}"
    )]
    InvalidNq {
        /// The requested number of fit nodes.
        nq: usize,
        /// Number of nodes N.
        nodes: usize,
        /// `min(40, N - 1)`.
        max: usize,
    },

    /// `nw` is outside QSHEP2D's range.
    #[error(
        "nw = {nw} is out of range: the Shepard weight radius needs 1 <= nw <= min(40, N - 1), \
         here N = {nodes} nodes so nw <= {max}"
    )]
    InvalidNw {
        /// The requested number of nodes inside a weight radius.
        nw: usize,
        /// Number of nodes N.
        nodes: usize,
        /// `min(40, N - 1)`.
        max: usize,
    },

    /// Fewer nodes than the fit (`nq`) or the weight radius (`nw`) needs.
    #[error(
        "too few nodes: N = {nodes}, but nq = {nq} and nw = {nw} need N >= max(nq, nw) + 1 = {required}"
    )]
    TooFewNodes {
        /// Number of nodes given.
        nodes: usize,
        /// `max(nq, nw) + 1`.
        required: usize,
        /// The fit size asked for.
        nq: usize,
        /// The weight-radius size asked for.
        nw: usize,
    },

    /// A node coordinate is NaN or infinite.
    #[error("node {index} has a non-finite coordinate ({x}, {y})")]
    NonFiniteNode {
        /// Index of the node.
        index: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
    },

    /// Two nodes coincide.
    #[error("nodes {first} and {second} are duplicates: both at ({x}, {y})")]
    DuplicateNodes {
        /// The smaller index.
        first: usize,
        /// The other index.
        second: usize,
        /// The shared x.
        x: f64,
        /// The shared y.
        y: f64,
    },

    /// All nodes lie on one straight line: no quadratic (not even a plane) can be fitted.
    #[error(
        "all {nodes} nodes are collinear (largest distance from their principal line is \
         {spread:e} of their extent): a bivariate fit is singular"
    )]
    CollinearNodes {
        /// Number of nodes.
        nodes: usize,
        /// Largest distance from the principal line over the extent along it.
        spread: f64,
    },

    /// A data value is NaN or infinite.
    #[error("value at node {node}, column {column} is not finite ({value})")]
    NonFiniteValue {
        /// Node index.
        node: usize,
        /// Column index.
        column: usize,
        /// The value.
        value: f64,
    },

    /// A value of a column interpolated in log form is not positive.
    #[error(
        "value at node {node}, column {column} is {value}, but the column is interpolated in log \
         form and must be > 0"
    )]
    NonPositiveLogValue {
        /// Node index.
        node: usize,
        /// Column index.
        column: usize,
        /// The value.
        value: f64,
    },

    /// Put-back counts for a different number of tracers.
    #[error("{got} put-back counts for {tracers} tracers")]
    ProjectionCount {
        /// Tracers.
        tracers: usize,
        /// Counts given.
        got: usize,
    },

    /// A log column index is out of range.
    #[error("log column {column} does not exist: the columns are 0 ..= {} ({columns})", columns - 1)]
    LogColumn {
        /// The index given.
        column: usize,
        /// Number of columns.
        columns: usize,
    },

    /// The value array does not match nodes x columns.
    #[error(
        "values have length {len}, but {nodes} nodes x {columns} columns need {expected} \
         (node-major: the columns of node 0, then of node 1, ...)"
    )]
    ValueLength {
        /// Length given.
        len: usize,
        /// Number of nodes.
        nodes: usize,
        /// Number of columns.
        columns: usize,
        /// `nodes * columns`.
        expected: usize,
    },

    /// Zero value columns.
    #[error("columns = 0: an interpolant needs at least one value column")]
    NoColumns,

    /// The local fit at a node stays ill conditioned after every QSHEP2D fallback.
    #[error(
        "the nodal fit at node {node} is singular: its {equations} nearest nodes are (nearly) \
         collinear, so even with the damped second derivatives the linear part cannot be \
         determined"
    )]
    SingularFit {
        /// Node whose fit failed.
        node: usize,
        /// Number of equations in the last attempt.
        equations: usize,
    },

    /// The query point is outside the weight radius of every node.
    #[error("point ({x}, {y}) lies outside the weight radius of every node: Q is undefined there")]
    OutsideSupport {
        /// Query x.
        x: f64,
        /// Query y.
        y: f64,
    },

    /// A query coordinate is NaN or infinite.
    #[error("query point ({x}, {y}) is not finite")]
    NonFiniteQuery {
        /// Query x.
        x: f64,
        /// Query y.
        y: f64,
    },

    /// No stress signals.
    #[error("signals is empty: the first-passage analysis needs at least one trajectory")]
    NoSignals,

    /// A signal too short to hold one injection.
    #[error(
        "signal {trajectory} has {len} samples: a signal needs at least 2 (an injection at one \
         sample and one later sample to watch)"
    )]
    SignalTooShort {
        /// Trajectory index.
        trajectory: usize,
        /// Its length.
        len: usize,
    },

    /// A signal sample is NaN or infinite.
    #[error("signal {trajectory}, sample {index} is not finite ({value})")]
    NonFiniteSample {
        /// Trajectory index.
        trajectory: usize,
        /// Sample index.
        index: usize,
        /// The sample.
        value: f64,
    },

    /// The sampling interval is not a positive finite number.
    #[error("dt = {dt} is invalid: the sampling interval must be finite and > 0")]
    InvalidTimeStep {
        /// The interval given.
        dt: f64,
    },

    /// No thresholds.
    #[error("thresholds is empty: give at least one critical stress")]
    NoThresholds,

    /// A threshold is NaN or infinite.
    #[error("threshold {index} is not finite ({value})")]
    NonFiniteThreshold {
        /// Index in the threshold list.
        index: usize,
        /// The threshold.
        value: f64,
    },

    /// A log-spaced grid was asked with a bad range or count.
    #[error(
        "log-spaced grid from {min} to {max} with {count} points is invalid: it needs \
         0 < min < max (finite) and count >= 2, or count = 1 with min = max"
    )]
    InvalidThresholdRange {
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
        /// Number of points.
        count: usize,
    },

    /// Bootstrap resample count out of range.
    #[error("resamples = {resamples} is invalid: the bootstrap needs resamples >= 2")]
    InvalidResamples {
        /// The count given.
        resamples: usize,
    },

    /// Confidence level out of range.
    #[error("confidence = {confidence} is invalid: it must lie strictly between 0 and 1")]
    InvalidConfidence {
        /// The level given.
        confidence: f64,
    },

    /// A zoned field was given no zones.
    #[error("zones is empty: a zoned field needs at least one zone")]
    NoZones,

    /// A rigid motion with a non-finite centre, angle or angular velocity.
    #[error(
        "rigid motion with centre ({cx}, {cy}), initial angle {angle0} rad and angular velocity \
         {omega} rad/s is invalid: all must be finite"
    )]
    InvalidMotion {
        /// Centre x.
        cx: f64,
        /// Centre y.
        cy: f64,
        /// Initial angle, rad.
        angle0: f64,
        /// Angular velocity, rad/s.
        omega: f64,
    },

    /// A flow step gave value arrays for a different number of zones.
    #[error("a flow step has values for {got} zones, but the field has {expected}")]
    ZoneCount {
        /// Zones of the field.
        expected: usize,
        /// Value arrays given.
        got: usize,
    },

    /// The values of one zone in a flow step are bad (wrong length, not finite).
    #[error("zone {zone}: {source}")]
    ZoneValues {
        /// Zone index.
        zone: usize,
        /// What is wrong with them.
        source: Box<TrackError>,
    },

    /// A nodal fit of one zone failed when all were computed up front.
    #[error("zone {zone}: {source}")]
    ZoneFit {
        /// Zone index.
        zone: usize,
        /// The geometry's error.
        source: Box<TrackError>,
    },

    /// A time that does not increase, or is not finite.
    #[error(
        "time {time} does not follow {previous}: flow steps and tracer steps need finite, \
         strictly increasing times"
    )]
    NonIncreasingTime {
        /// The last time accepted.
        previous: f64,
        /// The time given.
        time: f64,
    },

    /// A flow step time is NaN or infinite.
    #[error("time {time} is not finite")]
    NonFiniteTime {
        /// The time given.
        time: f64,
    },

    /// The field was queried before any flow step was pushed.
    #[error("the zoned field holds no flow step yet: push one before evaluating")]
    NoFlowStep,

    /// A query time outside the stored steps.
    #[error(
        "time {time} lies outside the stored flow steps [{start}, {end}]: the field interpolates \
         linearly between its two latest steps and never extrapolates"
    )]
    TimeOutsideWindow {
        /// Query time.
        time: f64,
        /// Oldest stored step.
        start: f64,
        /// Newest stored step.
        end: f64,
    },

    /// A point that no zone's region contains.
    #[error("point ({x}, {y}) at time {time} lies in no zone")]
    OutsideZones {
        /// Absolute x.
        x: f64,
        /// Absolute y.
        y: f64,
        /// Query time.
        time: f64,
    },

    /// An evaluation inside one zone failed (its interpolant's error, with the absolute point).
    #[error("zone {zone} at the absolute point ({x}, {y}): {source}")]
    InZone {
        /// Zone index.
        zone: usize,
        /// Absolute x.
        x: f64,
        /// Absolute y.
        y: f64,
        /// The interpolant's error (its coordinates are the zone frame's).
        source: Box<TrackError>,
    },

    /// Something failed for one tracer.
    #[error("tracer {tracer}: {source}")]
    AtTracer {
        /// Tracer index.
        tracer: usize,
        /// What failed.
        source: Box<TrackError>,
    },

    /// No tracers.
    #[error("no tracers: give at least one position, or a count >= 1 to seed")]
    NoTracers,

    /// A tracer given outside the fluid (or at a non-finite position).
    #[error("tracer {tracer} at ({x}, {y}) is not in the fluid at time {time}")]
    TracerOutsideFluid {
        /// Tracer index.
        tracer: usize,
        /// Its x.
        x: f64,
        /// Its y.
        y: f64,
        /// The time the domain was tested at.
        time: f64,
    },

    /// Rejection sampling found too few fluid points in the bounding box.
    #[error(
        "seeding placed only {placed} of {requested} tracers in {attempts} attempts: the fluid \
         covers (almost) none of the domain's bounding box"
    )]
    SeedingFailed {
        /// Tracers asked for.
        requested: usize,
        /// Tracers placed.
        placed: usize,
        /// Points drawn.
        attempts: usize,
    },

    /// A point put back by the domain's projection is still outside the fluid.
    #[error(
        "the point ({x}, {y}) was put back to ({px}, {py}) at time {time}, which is still \
         outside the fluid: the domain's nearest-boundary projection is inconsistent with its \
         inside test, or the wall offset is larger than the fluid gap"
    )]
    ProjectionFailed {
        /// The point outside.
        x: f64,
        /// Its y.
        y: f64,
        /// The projected x.
        px: f64,
        /// The projected y.
        py: f64,
        /// The time.
        time: f64,
    },

    /// Zero sub-steps per flow step.
    #[error("substeps = 0 is invalid: take at least one tracer step per flow step")]
    InvalidSubsteps,

    /// A wall offset that is not a small positive fraction.
    #[error(
        "wall_offset = {offset} is invalid: it is a fraction of the domain's bounding-box \
         diagonal and must be finite with 0 < wall_offset < 0.01"
    )]
    InvalidWallOffset {
        /// The offset given.
        offset: f64,
    },

    /// An annulus with bad radii.
    #[error(
        "annulus with radii {inner} and {outer} (centre ({cx}, {cy})) is invalid: it needs \
         finite 0 <= inner < outer and a finite centre"
    )]
    InvalidAnnulus {
        /// Centre x.
        cx: f64,
        /// Centre y.
        cy: f64,
        /// Inner radius.
        inner: f64,
        /// Outer radius.
        outer: f64,
    },

    /// A rectangle with bad corners.
    #[error(
        "rectangle from ({x0}, {y0}) to ({x1}, {y1}) is invalid: it needs finite corners with \
         x0 < x1 and y0 < y1"
    )]
    InvalidRectangle {
        /// Lower x.
        x0: f64,
        /// Lower y.
        y0: f64,
        /// Upper x.
        x1: f64,
        /// Upper y.
        y1: f64,
    },

    /// A step record for a different number of tracers than a history holds.
    #[error("a step record has {got} tracers, but the history holds {expected}")]
    RecordLength {
        /// Tracers of the history.
        expected: usize,
        /// Tracers of the record.
        got: usize,
    },
}
