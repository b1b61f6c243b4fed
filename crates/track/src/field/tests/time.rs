//! Interpolation in time between the two kept steps, in a fast-turning rotor zone and in the
//! stator: values linear in time and quadratic in space (the viscosity: linear in time, its log
//! quadratic in space, as it is interpolated in log form) are reproduced exactly at every
//! intermediate time, if and only if the blending is done in the zone frame.

use crate::field::{
    Disk, Everywhere, FlowSample, GradientSource, RigidMotion, VelocityField, Zone, ZonedField,
};
use crate::shepard::ShepardParams;
use crate::testing::{annulus_nodes, max_difference};

const OMEGA: f64 = 3.0;
const DT: f64 = 0.1;

/// A zone-frame flow linear in t and quadratic in xi (relative to the origin): velocity
/// `w(xi, t)`, its exact gradient, and a viscosity `(1 + t) exp(xi_x^2 / 2 - 0.3 xi_x xi_y)`.
fn zone_frame(xi: [f64; 2], t: f64) -> FlowSample {
    let (x, y) = (xi[0], xi[1]);
    let (a, b) = (1.0 + 0.5 * t, -0.3 + t);
    FlowSample {
        velocity: [
            a * (0.4 + x * x - 0.5 * x * y) + b * y,
            a * (-0.2 * y * y + 0.7 * x) + b * x * y,
        ],
        gradient: [
            [a * (2.0 * x - 0.5 * y), a * (-0.5 * x) + b],
            [a * 0.7 + b * y, a * (-0.4 * y) + b * x],
        ],
        viscosity: (1.0 + t) * (0.5 * x * x - 0.3 * x * y).exp(),
    }
}

/// Two zones: a rotor disk of radius 1 about the origin turning at OMEGA (0.3 rad per step),
/// and a stator. Each stores the zone-frame flow above, in absolute components at time t.
fn zoned(source: GradientSource) -> (ZonedField, Vec<RigidMotion>) {
    let rotor = Zone::new(
        annulus_nodes([0.0, 0.0], 0.0, 1.05, 0.08, 5),
        ShepardParams::default(),
        RigidMotion::rotating([0.0, 0.0], 0.2, OMEGA),
        Disk {
            centre: [0.0, 0.0],
            radius: 1.0,
        },
    )
    .unwrap();
    let stator = Zone::new(
        annulus_nodes([0.0, 0.0], 0.95, 2.0, 0.08, 6),
        ShepardParams::default(),
        RigidMotion::STATIONARY,
        Everywhere,
    )
    .unwrap();
    let motions = vec![rotor.motion(), stator.motion()];
    (
        ZonedField::new(vec![rotor, stator])
            .unwrap()
            .with_gradient_source(source),
        motions,
    )
}

/// The absolute flow at (x, t) in a zone of motion `m`: `R(theta) w(xi)`, `R G R^T`.
fn absolute(m: &RigidMotion, x: [f64; 2], t: f64) -> FlowSample {
    zone_frame(m.to_zone(x, t), t).rotated(m.rotation(t))
}

fn values(field: &ZonedField, motions: &[RigidMotion], t: f64) -> Vec<Vec<f64>> {
    field
        .zones()
        .iter()
        .zip(motions)
        .map(|(zone, m)| {
            let g = zone.geometry();
            (0..g.len())
                .flat_map(|k| absolute(m, m.to_absolute(g.point(k), t), t).to_columns())
                .collect()
        })
        .collect()
}

#[test]
fn zone_frame_data_linear_in_time_are_exact_between_steps() {
    for source in [GradientSource::Columns, GradientSource::Differentiated] {
        let (mut field, motions) = zoned(source);
        let mut worst = [0.0f64; 2];
        for n in 0..4 {
            let t1 = n as f64 * DT;
            let v = values(&field, &motions, t1);
            field.push_step(t1, &v).unwrap();
            if n == 0 {
                continue;
            }
            let t0 = (n - 1) as f64 * DT;
            assert_eq!(field.times(), vec![t0, t1], "two steps kept");
            for j in 0..=8 {
                let t = (t0 + (t1 - t0) * j as f64 / 8.0).min(t1);
                for i in 0..60 {
                    let a = 0.37 * i as f64;
                    let r = 0.05 + 1.8 * (i as f64 / 59.0);
                    let x = [r * a.cos(), r * a.sin()];
                    let (z, _) = field.zone_at(x, t).unwrap();
                    let got = field.sample(x, t).unwrap();
                    worst[z] = worst[z].max(max_difference(&got, &absolute(&motions[z], x, t)));
                }
            }
        }
        println!(
            "linear-in-time data ({source:?}): max error rotor {:.2e}, stator {:.2e}",
            worst[0], worst[1]
        );
        assert!(worst[0] < 1e-11 && worst[1] < 1e-11, "{worst:?}");
    }
}

#[test]
fn blending_absolute_components_would_not_be_exact() {
    // The control: at mid-step, the average of the two steps' absolute values (turned by
    // their own angles) differs from the zone-frame blend by O((omega dt)^2) -- so the exact
    // agreement above is a property of blending in the zone frame, not of the data.
    let m = RigidMotion::rotating([0.0, 0.0], 0.2, OMEGA);
    let (t0, t1, t) = (0.0, DT, 0.5 * DT);
    let x = [0.6, 0.1];
    let xi = m.to_zone(x, t);
    let naive = FlowSample::blend(
        &zone_frame(xi, t0).rotated(m.rotation(t0)),
        &zone_frame(xi, t1).rotated(m.rotation(t1)),
        0.5,
    );
    let gap = max_difference(&naive, &absolute(&m, x, t));
    println!("absolute-frame blend at mid-step: error {gap:.2e}");
    assert!(gap > 1e-3, "{gap}");
}

#[test]
fn the_stored_times_read_one_step_and_others_are_refused() {
    let (mut field, motions) = zoned(GradientSource::Columns);
    let x = [0.3, 0.4];
    assert_eq!(field.sample(x, 0.0), Err(crate::TrackError::NoFlowStep));
    let v0 = values(&field, &motions, 0.0);
    field.push_step(0.0, &v0).unwrap();
    assert!(field.sample(x, 0.0).is_ok(), "one step: its own time only");
    assert!(matches!(
        field.sample(x, 1e-9),
        Err(crate::TrackError::TimeOutsideWindow { .. })
    ));
    let v1 = values(&field, &motions, DT);
    field.push_step(DT, &v1).unwrap();
    let v2 = values(&field, &motions, 2.0 * DT);
    field.push_step(2.0 * DT, &v2).unwrap();
    let e = field.sample(x, 0.5 * DT).unwrap_err();
    assert_eq!(
        e,
        crate::TrackError::TimeOutsideWindow {
            time: 0.5 * DT,
            start: DT,
            end: 2.0 * DT
        }
    );
    assert!(e.to_string().contains("never extrapolates"));
    // At a stored time the value is that step's alone: identical to a field holding only it.
    let (mut alone, _) = zoned(GradientSource::Columns);
    alone.push_step(2.0 * DT, &v2).unwrap();
    assert_eq!(
        field.sample(x, 2.0 * DT).unwrap(),
        alone.sample(x, 2.0 * DT).unwrap()
    );
}
