//! The distribution of the largest fragment `max(P_frag) / P_parent` (paper Fig. 9).

use crate::error::SdError;

/// Classes of the largest-fragment fraction: five of width 0.2 on `(0, 1]`.
pub const FRAGMENT_CLASSES: usize = 5;

/// Histogram of `max(P_frag) / P_parent` over runs, in [`FRAGMENT_CLASSES`] classes of width
/// 0.2: class `k` holds `k/5 <= r < (k+1)/5`, the last also `r = 1` (an agglomerate that did
/// not lose any particle).
#[derive(Clone, Debug, PartialEq)]
pub struct FragmentPdf {
    /// Class edges `0, 0.2, ..., 1`.
    pub edges: [f64; FRAGMENT_CLASSES + 1],
    /// Runs per class.
    pub counts: [usize; FRAGMENT_CLASSES],
    /// Fraction of runs per class (sums to 1).
    pub fraction: [f64; FRAGMENT_CLASSES],
    /// Probability density per class, `fraction / 0.2` (integrates to 1).
    pub density: [f64; FRAGMENT_CLASSES],
    /// Runs counted.
    pub runs: usize,
}

/// The class of `largest / parent`, exactly (integer arithmetic, so that `r = 0.6` falls in
/// `[0.6, 0.8)` and not, by rounding, in `[0.4, 0.6)`).
pub fn fragment_class(largest: usize, parent: usize) -> usize {
    (FRAGMENT_CLASSES * largest / parent).min(FRAGMENT_CLASSES - 1)
}

/// The PDF of the largest-fragment fraction over runs; each run is given by its fragment sizes
/// (primary particles per fragment, in any order; their sum is the parent size).
pub fn largest_fragment_pdf(runs: &[Vec<usize>]) -> Result<FragmentPdf, SdError> {
    if runs.is_empty() {
        return Err(SdError::invalid("runs", "need at least one run"));
    }
    let mut counts = [0usize; FRAGMENT_CLASSES];
    for (k, sizes) in runs.iter().enumerate() {
        let parent: usize = sizes.iter().sum();
        let largest = sizes.iter().copied().max().unwrap_or(0);
        if parent == 0 || largest == 0 {
            return Err(SdError::invalid(
                format!("runs[{k}]"),
                format!("fragment sizes must include a positive one, got {sizes:?}"),
            ));
        }
        counts[fragment_class(largest, parent)] += 1;
    }
    let width = 1.0 / FRAGMENT_CLASSES as f64;
    let fraction = counts.map(|c| c as f64 / runs.len() as f64);
    Ok(FragmentPdf {
        edges: std::array::from_fn(|k| k as f64 * width),
        counts,
        fraction,
        density: fraction.map(|f| f / width),
        runs: runs.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn classes_are_exact_at_the_edges() {
        assert_eq!(fragment_class(1, 5), 1); // 0.2 opens class 1
        assert_eq!(fragment_class(3, 5), 3); // 0.6 opens class 3
        assert_eq!(fragment_class(29, 48), 3); // 0.604
        assert_eq!(fragment_class(28, 48), 2); // 0.583
        assert_eq!(fragment_class(48, 48), 4); // unbroken: last class
        assert_eq!(fragment_class(1, 384), 0);
        assert_eq!(fragment_class(4, 5), 4); // 0.8
        assert_eq!(fragment_class(79, 100), 3);
    }

    #[test]
    fn pdf_sums_to_one_and_integrates_to_one() {
        let runs = vec![
            vec![24, 24],        // 0.5 -> class 2
            vec![30, 10, 8],     // 0.625 -> 3
            vec![47, 1],         // 0.979 -> 4
            vec![1, 1, 1, 9],    // 0.75 -> 3
            vec![12],            // unbroken -> 4
            vec![2, 3, 2, 3, 2], // 0.25 -> 1
        ];
        let pdf = largest_fragment_pdf(&runs).unwrap();
        assert_eq!(pdf.counts, [0, 1, 1, 2, 2]);
        assert!((pdf.fraction.iter().sum::<f64>() - 1.0).abs() < 1e-15);
        assert!((pdf.density.iter().sum::<f64>() * 0.2 - 1.0).abs() < 1e-14);
        assert_eq!(pdf.edges[0], 0.0);
        assert_eq!(pdf.edges[5], 1.0);
        assert_eq!(pdf.runs, 6);
    }

    #[test]
    fn empty_input_is_an_error() {
        assert!(largest_fragment_pdf(&[]).is_err());
        let err = largest_fragment_pdf(&[vec![3], vec![]])
            .unwrap_err()
            .to_string();
        assert!(err.starts_with("runs[1]"), "{err}");
    }
}
