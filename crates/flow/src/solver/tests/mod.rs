mod couette;
mod factorisation;
mod matrix_free;
mod mixer;
mod poiseuille;
mod threads;
mod transient;

/// A coarse power-law Couette geometry (4 + 4 radial layers, 48 and 60 cells around) for tests
/// that compare solver variants rather than discretisation errors.
fn small_couette() -> crate::geometry::CouetteGeometry {
    crate::geometry::CouetteGeometry {
        n_radial_rotor: 4,
        n_radial_stator: 4,
        n_theta_rotor: 48,
        n_theta_stator: 60,
        ..Default::default()
    }
}
