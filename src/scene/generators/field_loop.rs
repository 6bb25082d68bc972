//! `field_loop`: advection of a weak magnetic field loop (Gardiner & Stone 2005).
//!
//! A periodic box [-1, 1] x [-0.5, 0.5] (128 x 64 cells), rho = p = 1, gamma = 5/3, uniform
//! velocity `speed` (cos angle, sin angle): by default (2, 1), so the loop crosses the box
//! twice in x and in y by t_end = 2. The field is B = curl(A_z z) = (dA/dy, -dA/dx) of
//! A_z = amplitude * max(radius - r, 0) about the centre of the box: |B| = amplitude inside
//! the loop, circling it, zero outside (and zero at the centre itself).
//! Figures of merit: the fraction of magnetic energy kept, and the L1 error of the vertex
//! potential A_z against the translated initial loop.

use super::measure::{final_over_initial, vertex_volumes};
use crate::error::InputError;
use crate::scene::{params_table, parse_params, positive, Defaults, Generator, InitialCondition, Probe, Scene, Settings};
use crate::simulation::History;
use crate::state::FieldKind;
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
struct Params {
    /// Peak A_z per unit distance from the rim, = |B| inside the loop.
    amplitude: f64,
    radius: f64,
    speed: f64,
    /// Direction of the velocity from the x axis, degrees.
    angle: f64,
}

impl Default for Params {
    fn default() -> Self {
        Params { amplitude: 1e-3, radius: 0.3, speed: 5f64.sqrt(), angle: 0.5f64.atan().to_degrees() }
    }
}

pub struct FieldLoop;

struct FieldLoopScene {
    p: Params,
    centre: [f64; 2],
    /// Periods of the box.
    period: [f64; 2],
    velocity: [f64; 2],
}

impl Generator for FieldLoop {
    fn name(&self) -> &'static str {
        "field_loop"
    }

    fn defaults(&self, params: &toml::Table) -> Result<Defaults, InputError> {
        parse_params::<Params>(params)?;
        let mut d = Defaults::periodic_box(128, 64, [[-1.0, 1.0], [-0.5, 0.5]], 2.0);
        d.field = FieldKind::InPlane;
        d.snapshots = vec![0.0, 1.0, 2.0];
        Ok(d)
    }

    fn build(&self, params: &toml::Table, s: &Settings) -> Result<Box<dyn Scene>, InputError> {
        let p: Params = parse_params(params)?;
        positive("amplitude", p.amplitude)?;
        positive("radius", p.radius)?;
        if !(p.speed >= 0.0 && p.speed.is_finite()) {
            return Err(InputError::new(format!("scene.params.speed = {} must not be negative", p.speed)));
        }
        if !p.angle.is_finite() {
            return Err(InputError::new(format!("scene.params.angle = {} must be finite", p.angle)));
        }
        let [x, y] = s.extent;
        let period = [x[1] - x[0], y[1] - y[0]];
        if 2.0 * p.radius >= period[0].min(period[1]) {
            return Err(InputError::new(format!(
                "scene.params.radius = {} must be less than half the shorter side of the box ({})",
                p.radius,
                0.5 * period[0].min(period[1])
            )));
        }
        if !(s.boundaries.periodic(0) && s.boundaries.periodic(1)) {
            return Err(InputError::new("mesh.boundary: the field loop needs a periodic box"));
        }
        let (sin, cos) = p.angle.to_radians().sin_cos();
        Ok(Box::new(FieldLoopScene {
            centre: [0.5 * (x[0] + x[1]), 0.5 * (y[0] + y[1])],
            period,
            velocity: [p.speed * cos, p.speed * sin],
            p,
        }))
    }
}

impl FieldLoopScene {
    /// Offset of x from the loop centre at time t (nearest periodic image).
    fn offset(&self, x: [f64; 2], t: f64) -> [f64; 2] {
        [0, 1].map(|d| {
            let l = self.period[d];
            let r = x[d] - self.centre[d] - self.velocity[d] * t;
            r - l * (r / l).round()
        })
    }

    /// The exact A_z: the initial loop translated by u t.
    fn potential(&self, x: [f64; 2], t: f64) -> f64 {
        let [dx, dy] = self.offset(x, t);
        self.p.amplitude * (self.p.radius - dx.hypot(dy)).max(0.0)
    }

    /// L1 error of the vertex potential against the exact one, both with their (dual-volume)
    /// mean removed, relative to the L1 norm of the exact one.
    fn potential_error(&self, probe: &Probe) -> f64 {
        let mesh = probe.mesh;
        let vol = vertex_volumes(mesh, probe.geom);
        let exact: Vec<f64> = (0..mesh.nvertices()).map(|v| self.potential([mesh.x[v], mesh.y[v]], probe.t)).collect();
        let total: f64 = vol.iter().sum();
        let mean = |a: &[f64]| a.iter().zip(&vol).map(|(a, v)| a * v).sum::<f64>() / total;
        let (m_num, m_exact) = (mean(probe.az), mean(&exact));
        let mut error = 0.0;
        let mut norm = 0.0;
        for v in 0..exact.len() {
            error += ((probe.az[v] - m_num) - (exact[v] - m_exact)).abs() * vol[v];
            norm += (exact[v] - m_exact).abs() * vol[v];
        }
        error / norm
    }
}

impl InitialCondition for FieldLoopScene {
    fn density(&self, _x: [f64; 2]) -> f64 {
        1.0
    }
    fn pressure(&self, _x: [f64; 2]) -> f64 {
        1.0
    }
    fn velocity(&self, _x: [f64; 2]) -> [f64; 3] {
        [self.velocity[0], self.velocity[1], 0.0]
    }
    /// curl(A_z z) with grad A_z = -amplitude (x - c) / r inside the loop.
    fn field(&self, x: [f64; 2]) -> [f64; 3] {
        let [dx, dy] = self.offset(x, 0.0);
        let r = dx.hypot(dy);
        if r >= self.p.radius || r == 0.0 {
            return [0.0; 3];
        }
        let a = self.p.amplitude / r;
        [-a * dy, a * dx, 0.0]
    }
    fn potential(&self, x: [f64; 2]) -> Option<f64> {
        Some(self.potential(x, 0.0))
    }
}

impl Scene for FieldLoopScene {
    fn params(&self) -> toml::Table {
        params_table(&self.p)
    }

    fn metrics(&self, probe: &Probe) -> Vec<(String, f64)> {
        if probe.az.is_empty() {
            return Vec::new();
        }
        vec![("az_l1_rel".into(), self.potential_error(probe))]
    }

    fn history_metrics(&self, history: &History) -> Vec<(String, f64)> {
        final_over_initial(history, "e_mag").map(|r| vec![("e_mag_fraction_kept".into(), r)]).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::Geometry;
    use crate::scene::Resolved;
    use crate::state::GridState;

    fn load() -> Resolved {
        crate::scene::load(&std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("studies/scenes/field_loop.toml"), &[]).unwrap()
    }

    #[test]
    fn field_is_the_curl_of_the_potential_divergence_free_with_constant_magnitude() {
        let r = load();
        let scene = FieldLoopScene { p: Params::default(), centre: [0.0, 0.0], period: [2.0, 1.0], velocity: [2.0, 1.0] };
        let a = |x: [f64; 2]| scene.potential(x, 0.0);
        let h = 1e-6;
        for x in [[0.1, 0.05], [-0.2, 0.13], [0.01, -0.25], [0.25, 0.1]] {
            let b = r.scene.field(x);
            // |B| = amplitude inside the loop.
            assert!((b[0].hypot(b[1]) - 1e-3).abs() < 1e-15);
            // B = (dA/dy, -dA/dx) by central differences of the analytic A_z.
            let dady = (a([x[0], x[1] + h]) - a([x[0], x[1] - h])) / (2.0 * h);
            let dadx = (a([x[0] + h, x[1]]) - a([x[0] - h, x[1]])) / (2.0 * h);
            assert!((b[0] - dady).abs() < 1e-12 && (b[1] + dadx).abs() < 1e-12);
            // div B = d(-a y / r)/dx + d(a x / r)/dy = a x y / r^3 - a x y / r^3 = 0.
            let bx = |x: [f64; 2]| r.scene.field(x)[0];
            let by = |x: [f64; 2]| r.scene.field(x)[1];
            let div = (bx([x[0] + h, x[1]]) - bx([x[0] - h, x[1]]) + by([x[0], x[1] + h]) - by([x[0], x[1] - h])) / (2.0 * h);
            assert!(div.abs() < 1e-9, "div B = {div}");
        }
        assert_eq!(r.scene.field([0.0, 0.0]), [0.0; 3]);
        assert_eq!(r.scene.field([0.35, 0.0]), [0.0; 3]);
    }

    #[test]
    fn translated_exact_potential_has_zero_error_and_wraps() {
        let r = load();
        let mesh = r.settings.mesh();
        let geom = Geometry::new(&mesh);
        let scene = FieldLoopScene { p: Params::default(), centre: [0.0, 0.0], period: [2.0, 1.0], velocity: [2.0, 1.0] };
        let t = 0.3;
        // A constant offset is removed with the mean (to the round-off of adding 0.5 to
        // values of order 1e-4).
        let az: Vec<f64> = (0..mesh.nvertices()).map(|v| scene.potential([mesh.x[v], mesh.y[v]], t) + 0.5).collect();
        let grid = GridState::new(mesh.ncells(), mesh.nvertices());
        let probe = Probe { t, mesh: &mesh, geom: &geom, grid: &grid, initial: &grid, physics: &r.settings.physics, az: &az };
        let error = r.scene.metrics(&probe)[0].1;
        assert!(error < 1e-10, "{error}");
        // At t = 0.45 the centre is at (0.9, 0.45): the point (-0.95, -0.45) lies 0.15 x 0.1
        // from it across both seams.
        let expected = 1e-3 * (0.3 - 0.15f64.hypot(0.1));
        assert!((scene.potential([-0.95, -0.45], 0.45) - expected).abs() < 1e-15);
    }

    #[test]
    fn shipped_scene_file_resolves() {
        let r = load();
        let s = &r.settings;
        assert_eq!((s.nx, s.ny, s.t_end), (128, 64, 2.0));
        assert_eq!(s.extent, [[-1.0, 1.0], [-0.5, 0.5]]);
        assert_eq!(s.physics.field, FieldKind::InPlane);
        let u = r.scene.velocity([0.0, 0.0]);
        assert!((u[0] - 2.0).abs() < 1e-14 && (u[1] - 1.0).abs() < 1e-14);
    }
}
