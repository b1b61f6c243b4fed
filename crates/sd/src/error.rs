//! The crate's error type.

use crate::contact::ContactError;

/// Everything that can go wrong setting up or solving a Stokesian-dynamics problem.
#[derive(Debug, thiserror::Error)]
pub enum SdError {
    /// An argument is out of its allowed range; `name` is the argument as the caller wrote it.
    #[error("{name}: {message}")]
    InvalidArgument { name: String, message: String },
    /// Two spheres overlap: their surface gap (centre distance minus two radii) is negative
    /// beyond the tolerance.
    #[error("{}", overlap_message(*i, *j, *gap_over_a, *radius))]
    Overlap {
        i: usize,
        j: usize,
        /// Surface gap over radius (negative).
        gap_over_a: f64,
        /// The radius in metres, when known (to state the gap in metres too).
        radius: Option<f64>,
    },
    /// A value that must be finite is NaN or infinite; `name` says which (with its index).
    #[error("{name} is not finite ({value})")]
    NotFinite { name: String, value: f64 },
    /// The velocity gradient has a trace: the imposed flow is not incompressible.
    #[error(
        "velocity gradient is not traceless (trace {trace:e} 1/s against norm {norm:e} 1/s): \
         Stokes flow needs div u = 0"
    )]
    NotTraceless { trace: f64, norm: f64 },
    /// A dense Cholesky factorisation met a pivot that is not positive: the matrix is not
    /// symmetric positive definite.
    #[error("{matrix} is not positive definite: Cholesky pivot {index} of {dim} is not positive")]
    NotPositiveDefinite {
        /// Which matrix failed.
        matrix: &'static str,
        /// faer's `LltError::NonPositivePivot { index }`.
        index: usize,
        /// The matrix dimension.
        dim: usize,
    },
    /// Arrays that must have one entry per particle disagree in length.
    #[error("{name} has {got} entries, expected {expected} (one per particle)")]
    LengthMismatch {
        name: &'static str,
        got: usize,
        expected: usize,
    },
    /// A contact-model parameter is out of range (see [`ContactError`]).
    #[error("contact.{0}")]
    Contact(#[from] ContactError),
    /// A time integration left its range of validity (an overlap beyond the limit, a
    /// non-finite velocity): the time step is too large for the contact stiffness or the flow.
    #[error("the DEM run diverged at step {step} (t = {time:e} s): {message}")]
    Diverged {
        step: usize,
        time: f64,
        message: String,
    },
}

fn overlap_message(i: usize, j: usize, gap_over_a: f64, radius: Option<f64>) -> String {
    match radius {
        Some(a) => format!(
            "spheres {i} and {j} overlap: surface gap {:.4e} m ({gap_over_a:.4e} radii)",
            gap_over_a * a
        ),
        None => format!("spheres {i} and {j} overlap: surface gap {gap_over_a:.4e} radii"),
    }
}

impl SdError {
    /// The same error with the radius filled in (the engine works in units of the radius).
    pub(crate) fn with_radius(self, a: f64) -> Self {
        match self {
            SdError::Overlap {
                i,
                j,
                gap_over_a,
                radius: None,
            } => SdError::Overlap {
                i,
                j,
                gap_over_a,
                radius: Some(a),
            },
            other => other,
        }
    }

    pub(crate) fn invalid(name: impl Into<String>, message: impl Into<String>) -> Self {
        SdError::InvalidArgument {
            name: name.into(),
            message: message.into(),
        }
    }
}

/// Checks that every component of a list of 3-vectors is finite, naming the first offender.
pub(crate) fn check_finite_vectors(name: &str, values: &[[f64; 3]]) -> Result<(), SdError> {
    for (i, v) in values.iter().enumerate() {
        for (c, &x) in v.iter().enumerate() {
            if !x.is_finite() {
                return Err(SdError::NotFinite {
                    name: format!("{name}[{i}][{c}]"),
                    value: x,
                });
            }
        }
    }
    Ok(())
}
