//! Columns interpolated in log form (the viscosity): positive where the linear form undershoots
//! below zero, `exp(quadratic)` reproduced exactly, bad input named.

use std::sync::Arc;

use super::{jittered_points, random_points};
use crate::shepard::{ShepardField, ShepardGeometry, ShepardParams};
use crate::TrackError;

/// A shear-thinning-like drop over four decades across a front of width ~ the node spacing:
/// `mu = 1e-4 + (1 - tanh((x - 0.5 - 0.1 sin 6y) / 0.02)) / 2`, Pa s.
fn steep(p: [f64; 2]) -> f64 {
    1e-4 + 0.5 * (1.0 - ((p[0] - 0.5 - 0.1 * (6.0 * p[1]).sin()) / 0.02).tanh())
}

#[test]
fn a_steep_drop_goes_negative_in_linear_form_never_in_log_form() {
    let points = jittered_points(60, 3);
    let values: Vec<f64> = points.iter().map(|&p| steep(p)).collect();
    let geometry = Arc::new(ShepardGeometry::new(points, ShepardParams::default()).unwrap());
    let linear = ShepardField::new(Arc::clone(&geometry), values.clone(), 1).unwrap();
    let log = ShepardField::with_log_columns(geometry, values, 1, &[0]).unwrap();
    assert_eq!(log.log_columns(), vec![0]);

    let queries = random_points(20_000, 4);
    let (mut negative, mut lowest_log) = (0, f64::INFINITY);
    for &p in &queries {
        let a = linear.evaluate(p).unwrap()[0];
        let b = log.evaluate_with_gradient(p).unwrap();
        if a <= 0.0 {
            negative += 1;
        }
        assert!(b.values[0].is_finite() && b.gradients[0].iter().all(|g| g.is_finite()));
        lowest_log = lowest_log.min(b.values[0]);
    }
    println!(
        "linear form: {negative} of {} samples <= 0; log form: lowest {lowest_log:.3e}",
        queries.len()
    );
    assert!(negative > 0, "the linear form must undershoot here");
    assert!(lowest_log > 0.0, "{lowest_log}");
}

/// `q` and its gradient: a quadratic spanning several units, so `exp(q)` spans decades.
fn quadratic(p: [f64; 2]) -> (f64, [f64; 2]) {
    let (x, y) = (p[0], p[1]);
    (
        -2.0 + 3.0 * x - 4.0 * y + 1.5 * x * x - 2.5 * x * y + 3.0 * y * y,
        [3.0 + 3.0 * x - 2.5 * y, -4.0 - 2.5 * x + 6.0 * y],
    )
}

#[test]
fn the_log_form_reproduces_the_exponential_of_a_quadratic() {
    let points = random_points(500, 8);
    // Column 0 in log form, column 1 (the same data) linear: only the first is exact.
    let values: Vec<f64> = points
        .iter()
        .flat_map(|&p| {
            let f = quadratic(p).0.exp();
            [f, f]
        })
        .collect();
    let field = ShepardField::with_log_columns(
        Arc::new(ShepardGeometry::new(points.clone(), ShepardParams::default()).unwrap()),
        values,
        2,
        &[0],
    )
    .unwrap();
    let (mut worst, mut worst_gradient, mut worst_linear) = (0.0f64, 0.0f64, 0.0f64);
    for &p in random_points(3000, 9)
        .iter()
        .chain(points.iter().step_by(5))
    {
        let s = field.evaluate_with_gradient(p).unwrap();
        let (q, dq) = quadratic(p);
        let f = q.exp();
        worst = worst.max((s.values[0] - f).abs() / f);
        // Relative to f |grad q| (|grad q| <= 10 on the unit square).
        for (g, dq) in s.gradients[0].iter().zip(dq) {
            worst_gradient = worst_gradient.max((g - f * dq).abs() / (f * 10.0));
        }
        worst_linear = worst_linear.max((s.values[1] - f).abs() / f);
    }
    println!("relative error: log form {worst:.1e} (gradient {worst_gradient:.1e}), linear {worst_linear:.1e}");
    assert!(worst < 1e-12, "{worst}");
    assert!(worst_gradient < 1e-10, "{worst_gradient}");
    assert!(
        worst_linear > 1e-6,
        "the linear form is not exact here: {worst_linear}"
    );
}

#[test]
fn log_columns_need_positive_values_and_existing_indices() {
    let points = random_points(50, 1);
    let geometry = Arc::new(ShepardGeometry::new(points, ShepardParams::default()).unwrap());
    let mut values = vec![1.0; 100];
    values[2 * 17 + 1] = 0.0;
    let e =
        ShepardField::with_log_columns(Arc::clone(&geometry), values.clone(), 2, &[1]).unwrap_err();
    assert_eq!(
        e,
        TrackError::NonPositiveLogValue {
            node: 17,
            column: 1,
            value: 0.0
        }
    );
    assert!(e.to_string().contains("must be > 0"), "{e}");
    // The same value in a linear column is fine.
    let mut field = ShepardField::with_log_columns(Arc::clone(&geometry), values, 2, &[0]).unwrap();
    // A later step is checked too, and leaves the field unchanged.
    let mut next = vec![2.0; 100];
    next[2 * 40] = -1.0;
    assert!(matches!(
        field.set_values(&next),
        Err(TrackError::NonPositiveLogValue {
            node: 40,
            column: 0,
            ..
        })
    ));
    assert!((field.node_value(40, 0) - 1.0).abs() < 1e-15);
    let e = ShepardField::with_log_columns(geometry, vec![1.0; 100], 2, &[2]).unwrap_err();
    assert_eq!(
        e,
        TrackError::LogColumn {
            column: 2,
            columns: 2
        }
    );
    assert!(e.to_string().contains("0 ..= 1"), "{e}");
}

#[test]
fn a_new_step_reports_the_lowest_bad_value_and_leaves_the_field_unchanged() {
    // Bad values scattered over nodes whose storage (Z) order differs from the caller's: the
    // one-pass stage-and-check must name the same value as the separate check.
    let points = random_points(3000, 12);
    let geometry = Arc::new(ShepardGeometry::new(points, ShepardParams::default()).unwrap());
    let good: Vec<f64> = (0..6000).map(|i| 1.0 + (i % 7) as f64).collect();
    let mut field =
        ShepardField::with_log_columns(Arc::clone(&geometry), good.clone(), 2, &[1]).unwrap();
    let before = field.evaluate([0.5, 0.5]).unwrap();
    for bad in [
        vec![
            (2 * 2999 + 1, -1.0),
            (2 * 1500, f64::NAN),
            (2 * 1700 + 1, 0.0),
        ],
        vec![(2 * 10, f64::INFINITY), (2 * 9 + 1, -3.0)],
        vec![(1, 0.0)],
    ] {
        let mut values = good.clone();
        for &(i, v) in &bad {
            values[i] = v;
        }
        // By message: a NaN value is not equal to itself.
        let expected = field.check_values(&values).unwrap_err().to_string();
        assert_eq!(field.set_values(&values).unwrap_err().to_string(), expected);
        assert_eq!(field.evaluate([0.5, 0.5]).unwrap(), before, "unchanged");
    }
    // A good step then takes effect.
    let next: Vec<f64> = good.iter().map(|v| 2.0 * v).collect();
    field.set_values(&next).unwrap();
    let fresh = ShepardField::with_log_columns(geometry, next, 2, &[1]).unwrap();
    assert_eq!(
        field.evaluate([0.5, 0.5]).unwrap(),
        fresh.evaluate([0.5, 0.5]).unwrap()
    );
}
