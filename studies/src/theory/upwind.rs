//! PPM's remap with the sign-dependent (upwind) part of the interface fluxes: a y-resolved
//! replay of the linear problem.
//!
//! Where the limiter leaves two different values (rho_lo, rho_hi) on the sides of a face
//! normal to x, the remap's first-order mass flux through it is rho_bar A - (Delta / 2) |A|
//! (A the swept volume, Delta = rho_hi - rho_lo): linear in the amplitude's scale but not in
//! its sign, so the Fourier modes across y no longer decouple. [`super::remap`] keeps the
//! linear part; this replay adds the |A| part back: the modes m = 1..M (M < ny / 2) each
//! take the linear step of [`RtModel`], the swept volumes of the flagged faces are formed in
//! y, the corrections -(Delta / 2) |A| to the mass fluxes accumulate cell by cell, and their
//! modal amplitudes drive each mode through the buoyancy of the quarter-shared masses. The
//! mean (m = 0) part of the correction moves no fluid (walls in x, incompressible) and is
//! dropped. The problem is homogeneous of degree one, so it has growth rates like a linear
//! one, but the rate depends on the mode's shape, which this replay finds by running it.
//!
//! From PPM's exact start the interface lies on a face and the limiter flattens both cells
//! next to it, so Delta is the whole jump rho_heavy - rho_light. At 30 x 15 without a field
//! the harmonics m = 2, 3 (discrete rates 0.821, 0.826 against the mode's 0.680) then carry
//! 15% of the enstrophy by t = 4 and 43% by t = 12; the total reads 0.712 on [4, 14] (the run:
//! 0.711), the mode's own share 0.684 (the harmonics feed back into it through |A|), and the
//! asymptotic rate of the degree-one step is 0.823. With (kA)^2/kg = 0.1675 the harmonics are
//! slower than the mode (m = 2: 0.29) and the total reads the mode's rate within 0.2%.

use super::column::{phase, Mat, C64};
use super::normal_modes::{RtModel, State};
use super::remap::face_values;
use super::{RtConfig, Variant};

/// The replay's modes and the faces with a jump.
pub struct UpwindReplay {
    models: Vec<RtModel>,
    forcing: Vec<Mat>,
    /// (face f, Delta_f / 2) for the faces normal to x with a one-sided jump.
    faces: Vec<(usize, f64)>,
    ny: usize,
    dy: f64,
    y0: f64,
}

impl UpwindReplay {
    /// Modes m = 1..=`modes` (at most (ny - 1) / 2) of the PPM model of `cfg`.
    pub fn new(cfg: &RtConfig, modes: usize) -> UpwindReplay {
        let m_max = modes.min((cfg.ny - 1) / 2);
        let models: Vec<RtModel> = (1..=m_max)
            .map(|m| {
                let mut c = cfg.clone();
                c.mode = m;
                RtModel::new(&c, Variant::Ppm)
            })
            .collect();
        let forcing = models.iter().map(|m| m.mass_forcing(cfg.gravity)).collect();
        let faces = face_values(&models[0].density, cfg.steepening)
            .iter()
            .enumerate()
            .filter(|(f, (lo, hi))| *f > 0 && *f < cfg.nx && (hi - lo).abs() > 1e-12)
            .map(|(f, (lo, hi))| (f, 0.5 * (hi - lo)))
            .collect();
        let dy = (cfg.extent[1][1] - cfg.extent[1][0]) / cfg.ny as f64;
        UpwindReplay { models, forcing, faces, ny: cfg.ny, dy, y0: 0.0 }
    }

    /// Faces with a jump and Delta / 2.
    pub fn faces(&self) -> &[(usize, f64)] {
        &self.faces
    }

    /// Enstrophy histories (t, total, mode 1) from `start` (a state of mode 1) over `steps`.
    pub fn replay(&self, start: &State, steps: usize) -> Vec<(f64, f64, f64)> {
        self.replay_forced(start, None, steps)
    }

    /// The same with a constant `forcing` of mode 1 added every step (a displacement start,
    /// [`RtModel::scene_displacement_start`]).
    pub fn replay_forced(&self, start: &State, forcing: Option<&State>, steps: usize) -> Vec<(f64, f64, f64)> {
        let nx = self.models[0].col.nx;
        let mut states: Vec<State> = self.models.iter().map(|m| State::zeros(m.step.nrows())).collect();
        states[0] = start.clone();
        let mut correction = vec![vec![0.0; self.ny]; nx];
        let mut out = Vec::with_capacity(steps + 1);
        let record = |states: &[State], t: f64, out: &mut Vec<(f64, f64, f64)>| {
            let e: Vec<f64> = self.models.iter().zip(states).map(|(m, s)| m.enstrophy(s)).collect();
            out.push((t, e.iter().sum(), e[0]));
        };
        record(&states, 0.0, &mut out);
        let dt = self.models[0].dt;
        for n in 1..=steps {
            let modal: Vec<Vec<C64>> = (0..self.models.len()).map(|k| self.analyse(&correction, k + 1)).collect();
            let mut swept = vec![vec![0.0; self.ny]; self.faces.len()];
            for (k, model) in self.models.iter().enumerate() {
                let kick = &self.forcing[k] * nalgebra::DVector::from_column_slice(&modal[k]);
                let mut next = &model.step * &states[k];
                if let (0, Some(f)) = (k, forcing) {
                    next += f;
                }
                let nu = kick.len();
                for q in 0..nu {
                    next[q] += kick[q];
                    next[nu + q] += kick[q] * C64::new(dt, 0.0);
                }
                // This step's x-displacement at the flagged faces' vertex rows, in y.
                let u = model.velocity(&next);
                let km = model.col.k;
                for (f, (face, _)) in self.faces.iter().enumerate() {
                    for j in 0..self.ny {
                        let y = self.y0 + j as f64 * self.dy;
                        let at = |y: f64| (u[2 * face] * phase(km * y)).re * dt;
                        swept[f][j] += 0.5 * self.dy * (at(y) + at(y + self.dy));
                    }
                }
                states[k] = next;
            }
            for (f, &(face, half_jump)) in self.faces.iter().enumerate() {
                for j in 0..self.ny {
                    let c = half_jump * swept[f][j].abs();
                    correction[face - 1][j] += c;
                    correction[face][j] -= c;
                }
            }
            record(&states, n as f64 * dt, &mut out);
        }
        out
    }

    /// Amplitudes (Re convention: field = Re(a e^{iky})) of mode `m` of a cell field in y.
    fn analyse(&self, field: &[Vec<f64>], m: usize) -> Vec<C64> {
        let k = self.models[m - 1].col.k;
        field
            .iter()
            .map(|row| {
                let s: C64 = row.iter().enumerate().map(|(j, &v)| phase(-k * (self.y0 + (j as f64 + 0.5) * self.dy)) * v).sum();
                s * C64::new(2.0 / self.ny as f64, 0.0)
            })
            .collect()
    }
}
