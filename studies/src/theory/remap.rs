//! The PPM back end's remap in the linear, small-displacement limit.
//!
//! After the Lagrangean phase the remap carries each face's swept volume back with the
//! density of the donor cell's parabola averaged over the swept part; as the displacement
//! of a step tends to zero that average tends to the donor parabola's value at the face, so
//! the first-order flux through a face is (swept volume) x (face value of the equilibrium's
//! reconstruction). Consequences for the rt equilibrium (uniform in y, no flow):
//! - Faces normal to y see a uniform line: the face value is the cell's density.
//! - Faces normal to x see the equilibrium profile rho(x) reconstructed by PPM with the
//!   CW84 limiter. Where the profile jumps (the interface cells) the limiter leaves different
//!   values on the two sides of a face, so the true first-order flux is upwind: rho_bar dV +
//!   (Delta/2) |dV| with rho_bar the mean of the two one-sided values. The |dV| part is even
//!   in the mode's sign: for a mode cos(ky) it has no cos(ky) component (only the mean and
//!   the even harmonics), so the mode sees the mean face value rho_bar; the even part is a
//!   mass dipole across the interface face that seeds the mean and the even harmonics. The
//!   mode's model keeps rho_bar; [`super::upwind`] puts the even part back in a y-resolved
//!   replay: the harmonics it seeds grow faster than the mode in the unmagnetised rows and
//!   feed back into it (see there).
//! - Velocities: momentum and dual mass both move by first-order amounts, but the momentum
//!   flux is (dual mass flux) x (velocity) = second order: the remap leaves the velocity as
//!   the Lagrangean phase made it.
//! - The field: B = b0 + dB with b0 uniform, so the flux of B V is b0 dV at every face; the
//!   remap subtracts b0 times the cell's volume change (the re-projection follows).
//! - Internal energy: rho e = p / (gamma - 1) is continuous in the hydrostatic profile; it
//!   only enters through the pressure, which the incompressible limit replaces by the
//!   constraint (see the module documentation).

use super::column::{Column, Mat};
use flipmhd_ppm::reconstruct::{End, Parabolas, Reconstruction};

/// The two one-sided values (below, above) of the PPM reconstruction of the cell densities
/// `rho` at each face normal to x (face f is the low face of cell row f, f = 0..=nx; mirror
/// images across the walls, as the remap's scalar rows).
pub fn face_values(rho: &[f64], steepening: bool) -> Vec<(f64, f64)> {
    let n = rho.len();
    let mut row = Parabolas::with_capacity(n);
    let options = Reconstruction { monotone: true, contact_steepening: steepening };
    row.build(rho.iter().map(|&r| (1.0, r)), [End::Mirror, End::Mirror], options);
    (0..=n)
        .map(|f| {
            let low = if f == 0 { row.cell(0).left } else { row.cell(f - 1).right };
            let high = if f == n { row.cell(n - 1).right } else { row.cell(f).left };
            (low, high)
        })
        .collect()
}

/// The mean of the two one-sided face values: the face density the mode sees.
pub fn face_densities(rho: &[f64], steepening: bool) -> Vec<f64> {
    face_values(rho, steepening).iter().map(|(a, b)| 0.5 * (a + b)).collect()
}

/// Cell mass change of the remap after the vertices were displaced by X (cell scalar <-
/// vertex vector): minus the sum over the cell's faces of the swept volume, (X_k + X_l)/2 .
/// n_f L_f for the face from corner k to corner l, times the face density.
pub fn mass_change(col: &Column, rho: &[f64], x_faces: &[f64]) -> Mat {
    let mut m = Mat::zeros(col.nx, 2 * col.nv());
    for (i, c) in col.cells.iter().enumerate() {
        for e in 0..4 {
            let (k, l) = (e, (e + 1) % 4);
            let edge = c.edge[e];
            let normal = [edge[1], -edge[0]];
            // A face normal to x is an edge along y: the high-x face (1 -> 2) and the low-x
            // face (3 -> 0) of the cell.
            let density = if edge[1].abs() > edge[0].abs() {
                if normal[0] > 0.0 {
                    x_faces[i + 1]
                } else {
                    x_faces[i]
                }
            } else {
                rho[i]
            };
            for corner in [k, l] {
                for d in 0..2 {
                    m[(i, 2 * c.row[corner] + d)] -= c.phase[corner] * (0.5 * normal[d] * density);
                }
            }
        }
    }
    m
}
