//! The three mutually perpendicular initial orientations of the paper's campaign (section 3.2).

use crate::error::SdError;

/// The agglomerate `positions` turned into orientation `k` (0, 1 or 2), a proper rotation:
///
/// ```text
/// k = 0:  (x, y, z) -> (x, y, z)      body x along the flow, body y along the gradient
/// k = 1:  (x, y, z) -> (y, z, x)      body y along the flow, body z along the gradient
/// k = 2:  (x, y, z) -> (z, x, y)      body z along the flow, body x along the gradient
/// ```
///
/// (cyclic permutations of the coordinates: rotations by 0, 120 and 240 degrees about
/// `(1, 1, 1)`). In the simple shear `u_x = gdot y` of the default ramp, the flow direction
/// is the lab `x` axis and the gradient direction the lab `y` axis; each orientation puts a
/// different one of three mutually perpendicular body axes along the flow (and along the
/// gradient, and the vorticity). Units are kept (any). `k > 2` is an error.
pub fn rotate_to_orientation(positions: &[[f64; 3]], k: usize) -> Result<Vec<[f64; 3]>, SdError> {
    let perm: fn(&[f64; 3]) -> [f64; 3] = match k {
        0 => |p| *p,
        1 => |p| [p[1], p[2], p[0]],
        2 => |p| [p[2], p[0], p[1]],
        _ => {
            return Err(SdError::invalid(
                "orientation",
                format!("must be 0, 1 or 2, got {k}"),
            ))
        }
    };
    Ok(positions.iter().map(perm).collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn orientations_are_rotations_putting_perpendicular_axes_along_the_flow() {
        let body = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let mut along_flow = Vec::new();
        for k in 0..3 {
            let r = rotate_to_orientation(&body, k).unwrap();
            // Columns r[axis] are the images of the body axes: orthonormal, right-handed.
            let det = r[0][0] * (r[1][1] * r[2][2] - r[1][2] * r[2][1])
                - r[0][1] * (r[1][0] * r[2][2] - r[1][2] * r[2][0])
                + r[0][2] * (r[1][0] * r[2][1] - r[1][1] * r[2][0]);
            assert_eq!(det, 1.0);
            // Which body axis lands on the lab x (flow) axis.
            along_flow.push((0..3).find(|&b| r[b][0] == 1.0).unwrap());
        }
        assert_eq!(along_flow, vec![0, 1, 2]);
        // Distances are kept.
        let p = [[0.3, -1.2, 2.0], [1.0, 0.5, -0.7]];
        let q = rotate_to_orientation(&p, 2).unwrap();
        let d = |a: &[[f64; 3]]| {
            ((a[0][0] - a[1][0]).powi(2)
                + (a[0][1] - a[1][1]).powi(2)
                + (a[0][2] - a[1][2]).powi(2))
            .sqrt()
        };
        assert_eq!(d(&p), d(&q));
        assert!(rotate_to_orientation(&p, 3).is_err());
    }
}
