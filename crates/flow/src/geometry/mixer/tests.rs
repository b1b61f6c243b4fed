use std::f64::consts::PI;

use super::*;
use crate::mesh::MeshQuality;

impl MixerCounts {
    fn cells(&self) -> usize {
        2 * self.n_theta * self.n_rotor_layers
            + 2 * self.n_lobe * self.n_gap_layers
            + self.n_bridge * (2 * self.n_gap_layers + self.n_arc)
    }
}

/// Fluid area: two lobe discs, the bridge strip outside them, minus the two rotors.
fn fluid_area(g: &MixerGeometry) -> f64 {
    let rc = g.lobe_radius();
    let a = 0.5 * g.centre_distance;
    let h = g.bridge_half_height;
    let n = 200_000;
    let dy = 2.0 * h / n as f64;
    let strip: f64 = (0..n)
        .map(|i| {
            let y = -h + (i as f64 + 0.5) * dy;
            (2.0 * a - 2.0 * (rc * rc - y * y).sqrt()) * dy
        })
        .sum();
    2.0 * PI * rc * rc + strip - 2.0 * g.rotor.area()
}

#[test]
fn default_mixer_mesh_is_valid_and_closed() {
    let g = MixerGeometry::default();
    let mesh = g.mesh().unwrap();
    let counts = g.counts();
    println!("{counts:?}, {} cells", mesh.n_cells());
    assert_eq!(mesh.n_cells(), counts.cells());
    assert!((18_000..24_000).contains(&mesh.n_cells()));
    assert!(counts.n_rotor_layers + counts.n_gap_layers >= 14);
    for angles in [[0.0, 0.0, 0.0], [0.0, -0.3, 1.1], [0.0, 2.0, -4.0]] {
        let pose = mesh.pose(&angles);
        let area: f64 = pose.cell_volume.iter().sum();
        let exact = fluid_area(&g);
        let closure = pose.worst_closure(&mesh);
        let q = MeshQuality::measure(&mesh, &pose);
        println!("angles {angles:?}: area {area:.6} vs {exact:.6}, closure {closure:.1e}, {q:?}");
        assert!((area - exact).abs() < 1e-3 * exact);
        assert!(closure < 1e-12);
        // The worst links are interface segments in the tip gap, where cells are ~30 times longer
        // than thick: centroids across a segment are up to half a cell width apart sideways but
        // only a layer apart radially. They stay clear of degenerate (90 degrees).
        assert!(q.max_non_orthogonality < 88.0);
        assert!(q.mean_non_orthogonality < 12.0);
    }
}

#[test]
fn half_turn_period_at_30_rpm() {
    let g = MixerGeometry::default();
    assert!((g.half_turn_period().unwrap() - PI / 3.145).abs() < 1e-15);
    let uneven = MixerGeometry {
        speed_ratio: 1.2,
        ..Default::default()
    };
    assert!(uneven.half_turn_period().is_none());
}

#[test]
fn paper_resolution_gives_about_180k_cells() {
    let g = MixerGeometry {
        resolution: 3.0,
        ..Default::default()
    };
    let cells = g.counts().cells();
    println!("resolution 3: {cells} cells");
    assert!((165_000..200_000).contains(&cells));
}

#[test]
fn impossible_mixers_name_the_parameter() {
    let touching = MixerGeometry {
        centre_distance: 0.7,
        ..Default::default()
    };
    let e = touching.mesh().unwrap_err().to_string();
    assert!(e.contains("centre_distance") && e.contains("touch"), "{e}");
    let overlap = MixerGeometry {
        centre_distance: 0.76,
        ..Default::default()
    };
    let e = overlap.mesh().unwrap_err().to_string();
    assert!(
        e.contains("centre_distance") && e.contains("interface"),
        "{e}"
    );
    let ram = MixerGeometry {
        bridge_half_height: 0.38,
        ..Default::default()
    };
    let e = ram.mesh().unwrap_err().to_string();
    assert!(e.contains("bridge_half_height"), "{e}");
    let root = MixerGeometry {
        rotor: RotorProfile {
            root_radius: 0.4,
            ..Default::default()
        },
        ..Default::default()
    };
    let e = root.mesh().unwrap_err().to_string();
    assert!(e.contains("rotor.root_radius"), "{e}");
}
