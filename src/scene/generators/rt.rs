//! `rt`: magnetic Rayleigh-Taylor instability (Sec. IV.B, Table I, Figs. 5-8).
//!
//! Heavy fluid above light fluid against gravity g = (-g, 0), walls in x, periodic in y with
//! one wavelength across the domain (k = 2 pi / Ly). The parameters are in units of
//! sqrt(k g): sound speed k a / sqrt(kg) with a^2 = gamma p_i / rho_mean at the interface,
//! field strength (kA)^2 / (kg) with A^2 = B^2 / rho_mean and B parallel to the interface.
//! The interface velocity carries a single incompressible mode of amplitude
//! `amplitude * sqrt(g/k)`; a start at rest with the interface displaced by
//! `displacement / k` is its alternative (see [`Params`]). Growth rates follow Chandrasekhar
//! (Eq. 38):
//! gamma^2 / (kg) = A_t - (kA)^2 / (kg).

use crate::error::InputError;
use crate::mesh::{Boundaries, Side};
use crate::scene::{params_table, parse_params, positive, Defaults, Generator, InitialCondition, Scene, Settings};
use crate::state::FieldKind;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Chandrasekhar's growth rate gamma / sqrt(kg) of the sharp interface, gamma^2 / (kg) =
/// A_t - (kA)^2 / (kg) (zero where the field stabilises); with `cells_per_wavelength` the
/// magnetic term uses the discrete wavenumber k' = sin(k dy/2) / (dy/2).
pub fn growth_rate(atwood: f64, field: f64, cells_per_wavelength: Option<usize>) -> f64 {
    let r = cells_per_wavelength.map_or(1.0, |n| {
        let x = PI / n as f64;
        x.sin() / x
    });
    (atwood - field * r * r).max(0.0).sqrt()
}

#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
enum Pressure {
    Hydrostatic,
    Constant,
}

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
struct Params {
    rho_light: f64,
    rho_heavy: f64,
    /// (kA)^2 / (kg).
    field: f64,
    /// k a / sqrt(kg).
    sound: f64,
    /// Interface velocity in units of sqrt(g/k).
    amplitude: f64,
    pressure: Pressure,
    /// Interface displacement X in units of 1/k (0: none), x_i + X cos(k (y - y0)) / k, as its
    /// linear density perturbation -(rho_heavy - rho_light) X cos(k (y - y0)) / k spread evenly
    /// over one cell width on either side of the interface (a sharp displaced interface would
    /// move no particle of a lattice for X below its spacing). The layers keep the continuum
    /// hydrostatic pressure of the undisplaced state: a density that varies along y has no
    /// discrete hydrostatic balance, so none is solved; the y-uniform part of the mismatch
    /// relaxes in the first steps.
    displacement: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            rho_light: 1.0,
            rho_heavy: 4.0,
            field: 0.262,
            sound: 458.0,
            amplitude: 1e-3,
            pressure: Pressure::Hydrostatic,
            displacement: 0.0,
        }
    }
}

pub struct RayleighTaylor;

struct RtScene {
    p: Params,
    k: f64,
    g: f64,
    x_interface: f64,
    y0: f64,
    p_interface: f64,
    b_y: f64,
    /// Half-width of the displacement's density perturbation: one cell along x.
    half_width: f64,
}

impl Generator for RayleighTaylor {
    fn name(&self) -> &'static str {
        "rt"
    }

    fn defaults(&self, params: &toml::Table) -> Result<Defaults, InputError> {
        let p: Params = parse_params(params)?;
        Ok(Defaults {
            t_end: 10.0,
            nx: 30,
            ny: 15,
            extent: [[0.0, 4.0 * PI], [0.0, 2.0 * PI]],
            boundaries: Boundaries { x: [Side::Wall; 2], y: [Side::Periodic; 2] },
            gamma: 5.0 / 3.0,
            gravity: Some([-1.0, 0.0]),
            mu: None,
            lambda: None,
            eta: None,
            field: if p.field > 0.0 { FieldKind::InPlane } else { FieldKind::None },
            dt_max: Some(0.05),
            snapshots: vec![0.0, 2.8 / 0.512, 4.67 / 0.512, 10.0],
            every: None,
            phi_dirichlet: [false; 2],
        })
    }

    fn build(&self, params: &toml::Table, s: &Settings) -> Result<Box<dyn Scene>, InputError> {
        let p: Params = parse_params(params)?;
        positive("rho_light", p.rho_light)?;
        positive("rho_heavy", p.rho_heavy)?;
        positive("sound", p.sound)?;
        if p.field < 0.0 {
            return Err(InputError::new(format!("scene.params.field = {} must not be negative", p.field)));
        }
        if !p.displacement.is_finite() {
            return Err(InputError::new(format!("scene.params.displacement = {} must be finite", p.displacement)));
        }
        let g = match s.physics.gravity {
            Some([gx, gy]) if gx < 0.0 && gy == 0.0 => -gx,
            _ => return Err(InputError::new("physics.gravity: the rt scene needs gravity along -x, [-g, 0]")),
        };
        let ly = s.extent[1][1] - s.extent[1][0];
        let k = 2.0 * PI / ly;
        let kg = k * g;
        let rho_mean = 0.5 * (p.rho_light + p.rho_heavy);
        let a = p.sound * kg.sqrt() / k;
        let p_interface = a * a * rho_mean / s.physics.gamma;
        let alfven2 = p.field * kg / (k * k);
        Ok(Box::new(RtScene {
            k,
            g,
            x_interface: 0.5 * (s.extent[0][0] + s.extent[0][1]),
            y0: s.extent[1][0],
            p_interface,
            b_y: (alfven2 * rho_mean).sqrt(),
            half_width: (s.extent[0][1] - s.extent[0][0]) / s.nx as f64,
            p,
        }))
    }
}

impl RtScene {
    /// The undisplaced layers.
    fn layers(&self, x: [f64; 2]) -> f64 {
        let d = x[0] - self.x_interface;
        // A sample on the interface (an odd number of cells puts a row of particles there) gets
        // the mean density, whatever the rounding of its position: the row stays uniform in y,
        // as the discrete hydrostatic balance needs.
        if d.abs() <= 1e-9 * self.x_interface.abs().max(1.0) {
            0.5 * (self.p.rho_light + self.p.rho_heavy)
        } else if d < 0.0 {
            self.p.rho_light
        } else {
            self.p.rho_heavy
        }
    }

    /// The displacement's density perturbation at `x`.
    fn displaced(&self, x: [f64; 2]) -> f64 {
        if self.p.displacement == 0.0 || (x[0] - self.x_interface).abs() >= self.half_width {
            return 0.0;
        }
        let column = -(self.p.rho_heavy - self.p.rho_light) * self.p.displacement / self.k * (self.k * (x[1] - self.y0)).cos();
        column / (2.0 * self.half_width)
    }
}

impl InitialCondition for RtScene {
    fn density(&self, x: [f64; 2]) -> f64 {
        self.layers(x) + self.displaced(x)
    }

    fn pressure(&self, x: [f64; 2]) -> f64 {
        match self.p.pressure {
            Pressure::Constant => self.p_interface,
            Pressure::Hydrostatic => self.p_interface + self.layers(x) * self.g * (self.x_interface - x[0]),
        }
    }

    fn velocity(&self, x: [f64; 2]) -> [f64; 3] {
        let amp = self.p.amplitude * (self.g / self.k).sqrt();
        let d = x[0] - self.x_interface;
        let decay = (-self.k * d.abs()).exp();
        let phase = self.k * (x[1] - self.y0);
        [amp * phase.cos() * decay, amp * d.signum() * phase.sin() * decay, 0.0]
    }

    fn field(&self, _x: [f64; 2]) -> [f64; 3] {
        [0.0, self.b_y, 0.0]
    }

    fn hydrostatic(&self) -> bool {
        self.p.pressure == Pressure::Hydrostatic && self.p.displacement == 0.0
    }

    fn label(&self, x: [f64; 2]) -> u32 {
        u32::from(x[0] >= self.x_interface)
    }
}

impl Scene for RtScene {
    fn params(&self) -> toml::Table {
        params_table(&self.p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene(displacement: f64) -> RtScene {
        let p = Params { displacement, ..Params::default() };
        RtScene { k: 1.0, g: 1.0, x_interface: 2.0 * PI, y0: 0.0, p_interface: 1e5, b_y: 0.0, half_width: 4.0 * PI / 30.0, p }
    }

    #[test]
    fn displacement_is_the_interface_mass_of_a_displaced_column() {
        // Without a displacement the layers are as before; with one, each column's mass changes
        // by -(rho_heavy - rho_light) X cos(ky) / k within one cell of the interface, and the
        // pressure stays that of the undisplaced layers.
        let (plain, moved) = (scene(0.0), scene(1e-3));
        assert!(plain.hydrostatic() && !moved.hydrostatic());
        let n = 30_000;
        let (lo, hi) = (plain.x_interface - 1.0, plain.x_interface + 1.0);
        for y in [0.0, 0.7, 2.0] {
            let column = |s: &RtScene| {
                (0..n).map(|i| s.density([lo + (i as f64 + 0.5) * (hi - lo) / n as f64, y])).sum::<f64>() * (hi - lo) / n as f64
            };
            let expected = -3.0 * 1e-3 * f64::cos(y);
            let got = column(&moved) - column(&plain);
            // Midpoint quadrature: the edges of the spread fall between the points (4e-7).
            assert!((got - expected).abs() < 1e-6, "y {y}: {got} against {expected}");
            for x in [lo, plain.x_interface - 0.1, hi] {
                assert_eq!(moved.pressure([x, y]), plain.pressure([x, y]));
            }
        }
        assert_eq!(plain.density([plain.x_interface + 0.1, 0.3]), 4.0);
    }
}
