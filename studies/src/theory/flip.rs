//! FLIP's particle <-> grid transfers linearised about the rt equilibrium, in the Fourier mode
//! of [`super::column`].
//!
//! The particles sit on the seeding lattice (ppc_x x ppc_y per cell at offsets (a + 1/2) /
//! ppc) with masses rho(x_p) V_p and moments b0 V_p. In the linear problem they are displaced
//! by xi_p = sum_v N_v(x_p) X_v, the bilinear image (Eq. 6) of the accumulated vertex
//! displacement X (particles keep their natural coordinates through the phase, Eq. 23), and
//! their moments change by the lumped increments of Eq. 24. Every transfer below is a sum
//! over the particles of one column (cells (i, 0)) with the phases of the targets: by the
//! translation invariance in y that is the mode amplitude of the sum over all particles.

use super::column::{phase, Column, Mat, C64};

/// Quadratic (order 2) or linear (order 1) B-spline and its derivative (Eqs. 7-8).
fn spline(order: usize, x: f64) -> (f64, f64) {
    let a = x.abs();
    match order {
        1 => ((1.0 - a).max(0.0), if a < 1.0 { -x.signum() } else { 0.0 }),
        _ => {
            if a < 0.5 {
                (0.75 - a * a, -2.0 * x)
            } else if a < 1.5 {
                (0.5 * (1.5 - a) * (1.5 - a), -(1.5 - a) * x.signum())
            } else {
                (0.0, 0.0)
            }
        }
    }
}

/// Cells along one axis that a point at natural coordinate `xi` touches: (unwrapped index,
/// folded index, weight, d weight / d xi). Walls mirror the ghost cells into the domain, a
/// periodic axis wraps, as the code's stencils do.
fn stencil_1d(order: usize, cells: usize, periodic: bool, xi: f64) -> Vec<(isize, usize, f64, f64)> {
    let n = cells as isize;
    let first = if order == 1 { (xi - 0.5).floor() as isize } else { xi.floor() as isize - 1 };
    (0..=order as isize)
        .map(|k| {
            let c = first + k;
            let (w, dw) = spline(order, c as f64 + 0.5 - xi);
            let folded = if periodic {
                c.rem_euclid(n)
            } else if c < 0 {
                (-1 - c).min(n - 1)
            } else if c >= n {
                (2 * n - 1 - c).max(0)
            } else {
                c
            };
            (c, folded as usize, w, -dw)
        })
        .collect()
}

/// One particle of the column: its mass and volume, its four vertices (row, phase e^{iky_v},
/// bilinear weight, weight gradient) and its cells (row, phase e^{iky_c}, spline weight,
/// weight gradient).
#[derive(Clone, Debug)]
struct Particle {
    x: f64,
    y: f64,
    mass: f64,
    volume: f64,
    vertices: Vec<(usize, C64, f64, [f64; 2])>,
    cells: Vec<(usize, C64, f64, [f64; 2])>,
}

/// The particles of one column and the grid operators built from them.
#[derive(Clone, Debug)]
pub struct ParticleColumn {
    particles: Vec<Particle>,
    nv: usize,
    nx: usize,
}

impl ParticleColumn {
    /// Particles on the seeding lattice of column 0 with the density profile `density(x)`.
    pub fn new(col: &Column, ny: usize, ppc: [usize; 2], order: usize, density: &dyn Fn(f64) -> f64) -> ParticleColumn {
        let mut particles = Vec::new();
        let vol_p = col.dx * col.dy / (ppc[0] * ppc[1]) as f64;
        for i in 0..col.nx {
            for b in 0..ppc[1] {
                for a in 0..ppc[0] {
                    let (s, t) = ((a as f64 + 0.5) / ppc[0] as f64, (b as f64 + 0.5) / ppc[1] as f64);
                    let (xi, eta) = (i as f64 + s, t);
                    let x = col.x0 + xi * col.dx;
                    let w = [(1.0 - s) * (1.0 - t), s * (1.0 - t), s * t, (1.0 - s) * t];
                    let ds = [-(1.0 - t), 1.0 - t, t, -t];
                    let dt = [-(1.0 - s), -s, s, 1.0 - s];
                    let corners = [(i, 0.0), (i + 1, 0.0), (i + 1, 1.0), (i, 1.0)];
                    let vertices = (0..4)
                        .map(|k| (corners[k].0, phase(col.k * corners[k].1 * col.dy), w[k], [ds[k] / col.dx, dt[k] / col.dy]))
                        .collect();
                    let sx = stencil_1d(order, col.nx, false, xi);
                    let sy = stencil_1d(order, ny, true, eta);
                    let mut cells = Vec::new();
                    for &(cy, _, wy, dwy) in &sy {
                        for &(_, fx, wx, dwx) in &sx {
                            let ph = phase(col.k * (cy as f64 + 0.5) * col.dy);
                            cells.push((fx, ph, wx * wy, [dwx * wy / col.dx, wx * dwy / col.dy]));
                        }
                    }
                    particles.push(Particle { x, y: col.y0 + eta * col.dy, mass: density(x) * vol_p, volume: vol_p, vertices, cells });
                }
            }
        }
        ParticleColumn { particles, nv: col.nv(), nx: col.nx }
    }

    /// Vertex amplitudes of a particle field gathered mass-weighted (Eq. 30c), per
    /// component: `field(x, y)` gives the complex values at a particle (the real field is their
    /// real part, y measured from the mesh's low edge).
    pub fn gather_velocity(&self, col: &Column, field: &dyn Fn(f64, f64) -> [C64; 2]) -> Vec<C64> {
        let mv = self.vertex_masses();
        let mut u = vec![C64::new(0.0, 0.0); 2 * self.nv];
        for p in &self.particles {
            let f = field(p.x, p.y - col.y0);
            for &(r, ph, w, _) in &p.vertices {
                for d in 0..2 {
                    u[2 * r + d] += ph.conj() * f[d] * (p.mass * w / mv[r]);
                }
            }
        }
        u
    }

    /// Vertex and cell amplitudes of a particle density perturbation `density(x, y)` (complex
    /// values at a particle, y from the mesh's low edge) carried as particle masses d rho V_p:
    /// sum_p dm_p N_v (the vertex masses) and sum_p dm_p S_pc (the cell masses).
    pub fn gather_mass(&self, col: &Column, density: &dyn Fn(f64, f64) -> C64) -> (Vec<C64>, Vec<C64>) {
        let mut vertex = vec![C64::new(0.0, 0.0); self.nv];
        let mut cell = vec![C64::new(0.0, 0.0); self.nx];
        for p in &self.particles {
            let dm = density(p.x, p.y - col.y0) * p.volume;
            for &(r, ph, w, _) in &p.vertices {
                vertex[r] += ph.conj() * dm * w;
            }
            for &(c, ph, w, _) in &p.cells {
                cell[c] += ph.conj() * dm * w;
            }
        }
        (vertex, cell)
    }

    /// Vertex masses sum_p m_p N_v(x_p) (Eq. 30c), per vertex row.
    pub fn vertex_masses(&self) -> Vec<f64> {
        let mut m = vec![0.0; self.nv];
        for p in &self.particles {
            for &(r, _, w, _) in &p.vertices {
                m[r] += p.mass * w;
            }
        }
        m
    }

    /// Cell densities sum_p m_p S_pc / V_c (Eq. 7a), per cell row.
    pub fn cell_densities(&self, volume: f64) -> Vec<f64> {
        let mut m = vec![0.0; self.nx];
        for p in &self.particles {
            for &(c, _, w, _) in &p.cells {
                m[c] += p.mass * w;
            }
        }
        m.iter().map(|v| v / volume).collect()
    }

    /// N_c = sum_p S_pc (Eq. 24), per cell row.
    pub fn weight_sums(&self) -> Vec<f64> {
        let mut n = vec![0.0; self.nx];
        for p in &self.particles {
            for &(c, _, w, _) in &p.cells {
                n[c] += w;
            }
        }
        n
    }

    /// Particle displacements from the vertex displacements, component `d` (particle <-
    /// vertex vector): xi_p = sum_v N_v(x_p) X_v.
    fn to_particles(&self, d: usize) -> Mat {
        let mut m = Mat::zeros(self.particles.len(), 2 * self.nv);
        for (q, p) in self.particles.iter().enumerate() {
            for &(r, ph, w, _) in &p.vertices {
                m[(q, 2 * r + d)] += ph * w;
            }
        }
        m
    }

    /// Vertex-mass change of displaced particles (vertex scalar <- vertex vector X):
    /// sum_p m_p grad N_v(x_p) . xi_p.
    pub fn vertex_mass_change(&self) -> Mat {
        let mut out = Mat::zeros(self.nv, 2 * self.nv);
        for d in 0..2 {
            let mut scatter = Mat::zeros(self.nv, self.particles.len());
            for (q, p) in self.particles.iter().enumerate() {
                for &(r, ph, _, g) in &p.vertices {
                    scatter[(r, q)] += ph.conj() * (p.mass * g[d]);
                }
            }
            out += scatter * self.to_particles(d);
        }
        out
    }

    /// FLIP's velocity round trip (vertex scalar <- vertex scalar, per component): a grid
    /// change interpolated to the particles and gathered back, mass-weighted (Eq. 30c),
    /// W_vv' = sum_p m_p N_v N_v' / m_v.
    pub fn velocity_round_trip(&self) -> Mat {
        let mv = self.vertex_masses();
        let mut w = Mat::zeros(self.nv, self.nv);
        for p in &self.particles {
            for &(r, ph, nr, _) in &p.vertices {
                for &(s, ps, ns, _) in &p.vertices {
                    w[(r, s)] += ph.conj() * ps * (p.mass * nr * ns / mv[r]);
                }
            }
        }
        w
    }

    /// What the grid sees of a cell increment r after it is given to the particles and gathered
    /// back (cell scalar <- cell scalar): with A = S^T S (unit weights) and the row sums
    /// D = diag(N_c) (Eq. 24), the lumped inverse gives A D^-1 r (Eq. 26's double
    /// interpolation), `terms` terms of the preconditioned series give (I - (I - A D^-1)^terms) r,
    /// and the exact (least-norm) inverse gives r itself (`terms` = None).
    pub fn moment_round_trip(&self, terms: Option<usize>) -> Mat {
        let id = Mat::identity(self.nx, self.nx);
        let Some(terms) = terms else { return id };
        let nsum = self.weight_sums();
        let a = self.cell_round_trip(&|_| 1.0);
        let lumped = Mat::from_fn(self.nx, self.nx, |c, d| a[(c, d)] / nsum[d]);
        let rest = &id - &lumped;
        let mut power = id.clone();
        for _ in 0..terms {
            power = &rest * power;
        }
        id - power
    }

    /// What the grid's cell internal energy sees of a grid change dE of it: the specific change
    /// dE_c / m_c interpolated to the particles with S and gathered back mass-weighted (cell
    /// scalar <- cell scalar), sum_p m_p S_pc S_pc' / m_c'.
    pub fn energy_round_trip(&self) -> Mat {
        let mut mc = vec![0.0; self.nx];
        for p in &self.particles {
            for &(c, _, w, _) in &p.cells {
                mc[c] += p.mass * w;
            }
        }
        let a = self.cell_round_trip(&|p| p.mass);
        Mat::from_fn(self.nx, self.nx, |c, d| a[(c, d)] / mc[d])
    }

    /// sum_p w_p S_pc S_pc' with the mode's phases (cell scalar <- cell scalar).
    fn cell_round_trip(&self, weight: &dyn Fn(&Particle) -> f64) -> Mat {
        let mut gather = Mat::zeros(self.particles.len(), self.nx);
        let mut scatter = Mat::zeros(self.nx, self.particles.len());
        for (q, p) in self.particles.iter().enumerate() {
            for &(c, ph, w, _) in &p.cells {
                gather[(q, c)] += ph * w;
                scatter[(c, q)] += ph.conj() * (w * weight(p));
            }
        }
        scatter * gather
    }

    /// Volume of the particles gathered into each cell, sum_p V_p S_pc, changed by their
    /// displacement (cell scalar <- vertex vector X): sum_p V_p grad S_pc . xi_p. The
    /// equilibrium moments b0 V_p move with it.
    pub fn moved_volume(&self) -> Mat {
        let mut out = Mat::zeros(self.nx, 2 * self.nv);
        for d in 0..2 {
            let mut moved = Mat::zeros(self.nx, self.particles.len());
            for (q, p) in self.particles.iter().enumerate() {
                for &(c, ph, _, g) in &p.cells {
                    moved[(c, q)] += ph.conj() * (p.volume * g[d]);
                }
            }
            out += moved * self.to_particles(d);
        }
        out
    }
}
