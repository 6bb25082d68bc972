//! The linearised step of the rt problem and its normal modes (see [`super`] for the model).
//!
//! The state is (u, X, pi): the grid velocity at the vertices (all 2 (nx + 1) components:
//! FLIP's gather is not constrained; PPM's is), the accumulated vertex displacement, and the
//! cell pressure error pi = (P^n - P0) / p_g0 relative to the gas pressure, the only part
//! of the pressure that moves the fluid (see [`super`], step 2).

use super::column::{phase, Column, Mat, C64};
use super::dense::{eigen, eigenvalues};
use super::flip::ParticleColumn;
use super::remap::{face_densities, mass_change};
use super::{Equilibrium, FlipInverse, RtConfig, Variant};
use nalgebra::DVector;

/// Complex mode amplitudes of the state (u, X, pi).
pub type State = DVector<C64>;

/// The operators of one configuration and method, and the one-step map they make.
pub struct RtModel {
    pub col: Column,
    pub variant: Variant,
    pub dt: f64,
    ny: usize,
    /// The M^-1-weighted projection onto the discretely solenoidal vertex vectors, P.
    proj: Mat,
    /// Explicit acceleration per unit displacement, M^-1 F (vertex vector <- vertex vector).
    accel: Mat,
    /// The step map on the reduced state.
    pub step: Mat,
    /// Vertex-mass and projected field changes per unit vertex displacement.
    mass_of_x: Mat,
    field_of_x: Mat,
    vorticity: Mat,
    particles: ParticleColumn,
    /// Vertex masses of the equilibrium per row.
    pub vertex_mass: Vec<f64>,
    /// FLIP's velocity round trip on vertex vectors (the identity for PPM).
    round_trip: Mat,
    /// The fastest mode, once computed.
    fastest: std::cell::OnceCell<Mode>,
    /// Cell densities of the equilibrium per row.
    pub density: Vec<f64>,
}

/// The growing mode with the largest amplification per step.
#[derive(Clone, Debug)]
pub struct Mode {
    /// Amplification factor per step.
    pub lambda: C64,
    /// gamma = ln|lambda| / dt, in the units of the scene.
    pub rate: f64,
    /// Eigenvector (u, X, pi), unit norm.
    pub vector: State,
}

/// The equilibrium of a method and the perturbations it feels per unit vertex displacement.
struct Linearised {
    density: Vec<f64>,
    vertex_mass: Vec<f64>,
    /// Vertex-mass change (vertex scalar <- vertex vector X).
    vertex_mass_change: Mat,
    /// Magnetization change before the projection (cell vector <- vertex vector X).
    magnetization: Mat,
}

fn linearise(cfg: &RtConfig, variant: Variant, col: &Column, particles: &ParticleColumn, b0: [f64; 2]) -> Linearised {
    let volume = col.dx * col.dy;
    match variant {
        Variant::Flip => Linearised {
            density: particles.cell_densities(volume),
            vertex_mass: particles.vertex_masses(),
            vertex_mass_change: particles.vertex_mass_change(),
            magnetization: flip_magnetization(cfg, col, particles, b0),
        },
        Variant::Ppm => {
            let x_interface = 0.5 * (cfg.extent[0][0] + cfg.extent[0][1]);
            let rho: Vec<f64> = match cfg.ppm_start {
                Equilibrium::Interpolated => particles.cell_densities(volume),
                Equilibrium::Exact => (0..cfg.nx).map(|i| cfg.cell_average(col, i, x_interface)).collect(),
            };
            // The equilibrium (uniform in y) takes a quarter of each adjacent cell's mass.
            let mut vertex_mass = vec![0.0; col.nv()];
            for (i, c) in col.cells.iter().enumerate() {
                for r in c.row {
                    vertex_mass[r] += 0.25 * rho[i] * c.volume;
                }
            }
            let quarters = col.quarters();
            let faces = face_densities(&rho, cfg.steepening);
            let vertex_mass_change = &quarters * mass_change(col, &rho, &faces);
            // Faraday's stretching, then the remap's b0 dV.
            let div = col.divergence();
            let mut magnetization = col.stretching(b0);
            for i in 0..cfg.nx {
                for q in 0..2 * col.nv() {
                    for (a, b) in b0.iter().enumerate() {
                        magnetization[(2 * i + a, q)] -= div[(i, q)] * (b / col.cells[i].volume);
                    }
                }
            }
            Linearised { density: rho, vertex_mass, vertex_mass_change, magnetization }
        }
    }
}

/// FLIP's magnetization change per unit vertex displacement (cell vector <- vertex vector):
/// the Lagrangean change of M V (Faraday's stretching of b0, Eq. 19) as the particles give it
/// back through the inverse (Eq. 24 and its variants), plus the equilibrium moments b0 V_p of
/// the displaced particles; over the cell volume.
fn flip_magnetization(cfg: &RtConfig, col: &Column, particles: &ParticleColumn, b0: [f64; 2]) -> Mat {
    let terms = match cfg.inverse {
        FlipInverse::Lumped => Some(1),
        FlipInverse::Series(n) => Some(n),
        FlipInverse::Exact => None,
    };
    let trip = particles.moment_round_trip(terms);
    let stretch = col.stretching(b0);
    let moved = particles.moved_volume();
    let (nx, nq) = (col.nx, stretch.ncols());
    let mut out = Mat::zeros(2 * nx, nq);
    for a in 0..2 {
        let component = Mat::from_fn(nx, nq, |c, q| stretch[(2 * c + a, q)]);
        let back = &trip * component;
        for c in 0..nx {
            for q in 0..nq {
                out[(2 * c + a, q)] = back[(c, q)] + moved[(c, q)] * (b0[a] / col.cells[c].volume);
            }
        }
    }
    out
}

/// The M^-1-weighted projection of constrained vertex velocities onto the discretely
/// solenoidal ones, D u = 0 (the incompressible limit of the implicit pressure):
/// P = C - M^-1 (DC)^H (DC M^-1 (DC)^H)^-1 DC.
fn solenoidal_projection(col: &Column, vertex_mass: &[f64]) -> Mat {
    let c = col.constraint();
    let dc = col.divergence() * &c;
    let minv = Mat::from_diagonal(&DVector::from_fn(2 * col.nv(), |q, _| C64::new(1.0 / vertex_mass[q / 2], 0.0)));
    let md = &minv * dc.adjoint();
    let a = &dc * &md;
    let lambda = a.lu().solve(&dc).expect("the pressure operator of a k != 0 mode is regular");
    c - md * lambda
}

/// Per-component copy of a vertex scalar operator on vertex vectors.
fn per_component(s: &Mat) -> Mat {
    let mut out = Mat::zeros(2 * s.nrows(), 2 * s.ncols());
    for r in 0..s.nrows() {
        for q in 0..s.ncols() {
            for d in 0..2 {
                out[(2 * r + d, 2 * q + d)] = s[(r, q)];
            }
        }
    }
    out
}

/// A square block matrix from rows of blocks.
fn blocks(rows: &[[&Mat; 3]; 3]) -> Mat {
    let sizes: Vec<usize> = rows.iter().map(|r| r[0].nrows()).collect();
    let n: usize = sizes.iter().sum();
    let mut m = Mat::zeros(n, n);
    let mut r0 = 0;
    for (i, row) in rows.iter().enumerate() {
        let mut c0 = 0;
        for (j, b) in row.iter().enumerate() {
            m.view_mut((r0, c0), (sizes[i], sizes[j])).copy_from(*b);
            c0 += sizes[j];
        }
        r0 += sizes[i];
    }
    m
}

/// Divide each row c of a cell-row operator by V_c.
fn per_volume(col: &Column, m: Mat) -> Mat {
    let mut m = m;
    for (c, cell) in col.cells.iter().enumerate() {
        m.row_mut(c).scale_mut(1.0 / cell.volume);
    }
    m
}

impl RtModel {
    pub fn new(cfg: &RtConfig, variant: Variant) -> RtModel {
        let col = Column::new(cfg.nx, cfg.ny, cfg.extent, cfg.mode);
        let x_interface = 0.5 * (cfg.extent[0][0] + cfg.extent[0][1]);
        let particles = ParticleColumn::new(&col, cfg.ny, cfg.ppc, cfg.order, &|x| cfg.density(x, x_interface));
        let b0 = [0.0, cfg.b_y()];
        let nv = col.nv();
        let lin = linearise(cfg, variant, &col, &particles, b0);
        // Explicit vertex forces per unit displacement: tension of the projected field
        // change and buoyancy g dm_v; divided by the vertex masses.
        let g = [-cfg.gravity, 0.0];
        let field_of_x = col.projection() * &lin.magnetization;
        let mut force = col.tension(b0) * &field_of_x;
        for r in 0..nv {
            for q in 0..2 * nv {
                for d in 0..2 {
                    force[(2 * r + d, q)] += lin.vertex_mass_change[(r, q)] * g[d];
                }
            }
        }
        let accel = Mat::from_fn(2 * nv, 2 * nv, |p, q| force[(p, q)] / lin.vertex_mass[p / 2]);
        let proj = solenoidal_projection(&col, &lin.vertex_mass);
        let round_trip = match variant {
            Variant::Flip => per_component(&particles.velocity_round_trip()),
            Variant::Ppm => Mat::identity(2 * nv, 2 * nv),
        };
        let step = step_map(cfg, variant, &col, &particles, &lin.vertex_mass, (&proj, &accel, &round_trip));
        RtModel {
            vorticity: col.vorticity(),
            col,
            variant,
            dt: cfg.dt,
            ny: cfg.ny,
            proj,
            accel,
            step,
            mass_of_x: lin.vertex_mass_change,
            field_of_x,
            particles,
            vertex_mass: lin.vertex_mass,
            density: lin.density,
            round_trip,
            fastest: std::cell::OnceCell::new(),
        }
    }

    fn nv(&self) -> usize {
        self.col.nv()
    }

    /// The mode of largest amplification per step (computed once).
    pub fn fastest(&self) -> &Mode {
        self.fastest.get_or_init(|| self.solve_fastest())
    }

    fn solve_fastest(&self) -> Mode {
        let (values, vectors) = eigen(&self.step);
        let (k, lambda) = values.iter().copied().enumerate().max_by(|a, b| a.1.norm().total_cmp(&b.1.norm())).expect("non-empty");
        let v = vectors.column(k).into_owned();
        let norm = v.norm();
        Mode { lambda, rate: lambda.norm().ln() / self.dt, vector: v / C64::new(norm, 0.0) }
    }

    /// Eigenvalues gamma^2 of the semi-discrete incompressible dynamics, X'' = P M^-1 F X
    /// (zero on the non-solenoidal displacements).
    pub fn semi_discrete_spectrum(&self) -> Vec<C64> {
        eigenvalues(&(&self.proj * &self.accel))
    }

    /// Semi-discrete growth rate (dt -> 0) of the PPM model: the largest sqrt of
    /// [`Self::semi_discrete_spectrum`] (the pressure error decays within a few steps, so the
    /// slow dynamics is the incompressible one). `None` for FLIP (its round trip acts per step).
    pub fn semi_discrete_rate(&self) -> Option<f64> {
        (self.variant == Variant::Ppm).then(|| self.semi_discrete_spectrum().iter().map(|z| z.sqrt().re).fold(0.0, f64::max))
    }

    /// Semi-discrete acoustic frequencies of the equilibrium at rest with the stiffness
    /// rho c^2 per cell row: du/dt = M^-1 C D^H p, dp/dt = -(rho c^2 / V) D C u, so
    /// omega^2 are the eigenvalues of (rho c^2 / V) D C M^-1 C D^H; sorted.
    pub fn acoustic_frequencies(&self, rho_c2: &[f64]) -> Vec<f64> {
        let c = self.col.constraint();
        let dc = self.col.divergence() * &c;
        let minv = Mat::from_diagonal(&DVector::from_fn(2 * self.nv(), |q, _| C64::new(1.0 / self.vertex_mass[q / 2], 0.0)));
        let op = per_volume(&self.col, &dc * minv * dc.adjoint());
        let op = Mat::from_fn(op.nrows(), op.ncols(), |i, j| op[(i, j)] * rho_c2[i]);
        let mut w: Vec<f64> = eigenvalues(&op).iter().map(|z| z.re.max(0.0).sqrt()).collect();
        w.sort_by(f64::total_cmp);
        w
    }

    /// The state of grid velocities `u` and vertex displacements `x`, at hydrostatic pressure.
    fn state(&self, u: &State, x: &State) -> State {
        let nx = self.col.nx;
        State::from_iterator(u.len() + x.len() + nx, u.iter().chain(x.iter()).copied().chain(std::iter::repeat_n(C64::new(0.0, 0.0), nx)))
    }

    /// The run's velocity start: the rt generator's incompressible interface mode of
    /// amplitude `amplitude` sqrt(g/k), as the method starts from it: sampled at the particles
    /// and gathered to the vertices (FLIP, and PPM's [`Equilibrium::Interpolated`]), or the
    /// mass-weighted mean over each vertex's dual cell (PPM's exact start,
    /// `quadrature::integrate_initial`).
    pub fn velocity_start(&self, cfg: &RtConfig, amplitude: f64) -> State {
        let x_interface = 0.5 * (cfg.extent[0][0] + cfg.extent[0][1]);
        let k = self.col.k;
        let amp = amplitude * (cfg.gravity / k).sqrt();
        let u = match (self.variant, cfg.ppm_start) {
            (Variant::Ppm, Equilibrium::Exact) => self.dual_cell_velocity(cfg, amp, x_interface),
            _ => {
                let field = |x: f64, y: f64| {
                    let d = x - x_interface;
                    let a = amp * (-k * d.abs()).exp();
                    let e = phase(k * y);
                    [e * a, e * C64::new(0.0, -a * d.signum())]
                };
                State::from_vec(self.particles.gather_velocity(&self.col, &field))
            }
        };
        self.state(&u, &State::zeros(2 * self.nv()))
    }

    /// Vertex amplitudes of the interface mode averaged over the dual cells with the exact
    /// density: int rho u dV / int rho dV over [x_r - dx/2, x_r + dx/2] (within the walls) x
    /// [y_j - dy/2, y_j + dy/2]. The density does not vary along y, so the y-average is the
    /// factor sinc(k dy / 2) on e^{iky_j}; along x the profile a e^{-k|x - x_i|} (u_x) and
    /// -i a sign(x - x_i) e^{-k|x - x_i|} (u_y) is integrated in closed form on each side of
    /// the interface, where the density is constant.
    fn dual_cell_velocity(&self, cfg: &RtConfig, amp: f64, x_interface: f64) -> State {
        let (k, dx, x0) = (self.col.k, self.col.dx, self.col.x0);
        let x1 = x0 + self.col.nx as f64 * dx;
        let sinc = (0.5 * k * self.col.dy).sin() / (0.5 * k * self.col.dy);
        // int_a^b e^{-k |x - x_i|} dx with [a, b] on one side of the interface.
        let decay = |a: f64, b: f64| ((-k * (a - x_interface).abs()).exp() - (-k * (b - x_interface).abs()).exp()).abs() / k;
        let mut u = State::zeros(2 * self.nv());
        for r in 0..self.nv() {
            let (a, b) = ((x0 + (r as f64 - 0.5) * dx).max(x0), (x0 + (r as f64 + 0.5) * dx).min(x1));
            let (mut mass, mut ux, mut uy) = (0.0, 0.0, 0.0);
            for (lo, hi, side) in [(a, b.min(x_interface), -1.0), (a.max(x_interface), b, 1.0)] {
                if hi > lo {
                    let rho = cfg.density(0.5 * (lo + hi), x_interface);
                    mass += rho * (hi - lo);
                    ux += rho * decay(lo, hi);
                    uy += side * rho * decay(lo, hi);
                }
            }
            u[2 * r] = C64::new(amp * sinc * ux / mass, 0.0);
            u[2 * r + 1] = C64::new(0.0, -amp * sinc * uy / mass);
        }
        u
    }

    /// A displacement start of the model alone: the vertices (and with them the particles, or
    /// the remapped density) displaced by the continuum mode of interface displacement `eta` /
    /// k, made discretely solenoidal by P, at rest. No run starts from it (a run's displacement
    /// start is [`Self::scene_displacement_start`]); the rt study's perfect runs use it to show
    /// what a window does to a displacement start.
    pub fn displacement_start(&self, cfg: &RtConfig, eta: f64) -> State {
        let x_interface = 0.5 * (cfg.extent[0][0] + cfg.extent[0][1]);
        let k = self.col.k;
        let nv = self.nv();
        let x = State::from_fn(2 * nv, |q, _| {
            let (r, d) = (q / 2, q % 2);
            let s = self.col.x0 + r as f64 * self.col.dx - x_interface;
            let a = eta / k * (-k * s.abs()).exp();
            if d == 0 {
                C64::new(a, 0.0)
            } else {
                C64::new(0.0, -a * if s < 0.0 { -1.0 } else { 1.0 })
            }
        });
        self.state(&State::zeros(2 * nv), &(&self.proj * x))
    }

    /// The rt generator's displacement start (`displacement` X: at rest, the column mass
    /// -(rho_h - rho_l) X cos(ky) / k spread over one cell on either side of the interface):
    /// the start (zero) and the constant forcing per step of the mass perturbation it leaves,
    /// which the flow carries along unchanged at first order. The vertex masses are the
    /// particles' (FLIP), or the quarter-sums of the cell masses the particles interpolate
    /// (PPM, [`Equilibrium::Interpolated`]) or of the exact cell averages.
    pub fn scene_displacement_start(&self, cfg: &RtConfig, eta: f64) -> (State, State) {
        let x_interface = 0.5 * (cfg.extent[0][0] + cfg.extent[0][1]);
        let (k, dx) = (self.col.k, self.col.dx);
        let column = -(cfg.rho_heavy - cfg.rho_light) * eta / k;
        let density = |x: f64, y: f64| {
            if (x - x_interface).abs() < dx {
                phase(k * y) * (column / (2.0 * dx))
            } else {
                C64::new(0.0, 0.0)
            }
        };
        let (vertex, cell) = self.particles.gather_mass(&self.col, &density);
        let dm = match (self.variant, cfg.ppm_start) {
            (Variant::Flip, _) => State::from_vec(vertex),
            (Variant::Ppm, start) => {
                let cell = match start {
                    Equilibrium::Interpolated => State::from_vec(cell),
                    Equilibrium::Exact => State::from_fn(self.col.nx, |i, _| {
                        // The cell's share of [x_i - dx, x_i + dx], its y-average of cos(ky).
                        let (a, b) = (self.col.x0 + i as f64 * dx, self.col.x0 + (i + 1) as f64 * dx);
                        let overlap = (b.min(x_interface + dx) - a.max(x_interface - dx)).max(0.0);
                        let sinc = (k * self.col.dy / 2.0).sin() / (k * self.col.dy / 2.0);
                        C64::new(column / (2.0 * dx) * overlap * self.col.dy * sinc, 0.0)
                    }),
                };
                self.col.quarters() * cell
            }
        };
        let nv = self.nv();
        let dt = C64::new(self.dt, 0.0);
        let push = &self.mass_acceleration(cfg.gravity) * dm * dt;
        let u = match self.variant {
            Variant::Flip => &self.round_trip * &push,
            Variant::Ppm => push.clone(),
        };
        let forcing = State::from_iterator(
            4 * nv + self.col.nx,
            u.iter().copied().chain(push.iter().map(|v| v * dt)).chain(std::iter::repeat_n(C64::new(0.0, 0.0), self.col.nx)),
        );
        (State::zeros(4 * nv + self.col.nx), forcing)
    }

    /// Solenoidal acceleration per unit vertex-mass change, P M^-1 g (vertex vector <- vertex
    /// scalar): the buoyancy of a mass perturbation through the implicit pressure.
    fn mass_acceleration(&self, gravity: f64) -> Mat {
        let nv = self.nv();
        let accel = Mat::from_fn(2 * nv, nv, |p, r| {
            if p % 2 == 0 && p / 2 == r {
                C64::new(-gravity / self.vertex_mass[r], 0.0)
            } else {
                C64::new(0.0, 0.0)
            }
        });
        &self.proj * accel
    }

    /// Change of u_L per unit cell-mass change dm_c over one step (PPM): the buoyancy of the
    /// quarter-shared masses, dt P M^-1 g Q (vertex vector <- cell scalar). Being solenoidal it
    /// leaves the pressure error alone.
    pub(crate) fn mass_forcing(&self, gravity: f64) -> Mat {
        self.mass_acceleration(gravity) * self.col.quarters() * C64::new(self.dt, 0.0)
    }

    /// Grid velocities (all vertex components) of a state.
    pub fn velocity(&self, s: &State) -> State {
        s.rows(0, 2 * self.nv()).into_owned()
    }

    /// Vertex displacements (all components) of a state.
    pub fn displacement(&self, s: &State) -> State {
        s.rows(2 * self.nv(), 2 * self.nv()).into_owned()
    }

    /// Pressure error pi per cell row of a state.
    pub fn pressure_error(&self, s: &State) -> State {
        s.rows(4 * self.nv(), self.col.nx).into_owned()
    }

    /// Vertex-mass perturbation (per vertex row) of a state.
    pub fn vertex_mass_perturbation(&self, s: &State) -> State {
        &self.mass_of_x * self.displacement(s)
    }

    /// Field perturbation dB (cell vectors) of a state.
    pub fn field_perturbation(&self, s: &State) -> State {
        &self.field_of_x * self.displacement(s)
    }

    /// Enstrophy (Eq. 38) of the grid velocities of a state: sum_c V_c w_c^2 over the whole
    /// mesh, (ny / 2) sum_i V_i |w_i|^2 for one mode.
    pub fn enstrophy(&self, s: &State) -> f64 {
        let w = &self.vorticity * self.velocity(s);
        let sum: f64 = w.iter().zip(&self.col.cells).map(|(w, c)| w.norm_sqr() * c.volume).sum();
        0.5 * self.ny as f64 * sum
    }

    /// The enstrophy history of the linear problem from `start` over `steps` steps: (t, E).
    pub fn replay(&self, start: &State, steps: usize) -> Vec<(f64, f64)> {
        self.replay_forced(start, None, steps)
    }

    /// The same with a constant `forcing` added every step (a displacement start).
    pub fn replay_forced(&self, start: &State, forcing: Option<&State>, steps: usize) -> Vec<(f64, f64)> {
        let mut s = start.clone();
        let mut out = vec![(0.0, self.enstrophy(&s))];
        for n in 1..=steps {
            s = &self.step * s;
            if let Some(f) = forcing {
                s += f;
            }
            out.push((n as f64 * self.dt, self.enstrophy(&s)));
        }
        out
    }
}

/// One step on (u, X, pi) (see [`super`]):
/// - u_L = P C (u + dt M^-1 F X) + R pi: the implicit pressure leaves the divergence
///   D u_L = V pi / (theta gamma dt) that the pressure error asks for (K' = theta dt gamma
///   p_g0 / V; the magnetic part B^2 of the stiffness, 1e-5 of it here, is dropped), with
///   R = M^-1 (DC)^H (DC M^-1 (DC)^H)^-1 V / (theta gamma dt);
/// - X' = X + dt u_L;
/// - pi' = pi - (dt / V) [(gamma - 1) D u_bar + D u_L] with u_bar = (C u + u_L) / 2: the
///   compatible work p* D u_bar and the compression p_g0 dV of the gas (PPM: the remap leaves
///   p_g = (gamma - 1) E / V as the phase made it); FLIP gives the specific energy change to
///   the particles and gathers it back (W_E), and its cell pressure changes with the particle
///   volume the cell gathers, pi' = pi - (dt / V) [(gamma - 1) W_E D u_bar - V_S(u_L)];
/// - u' = u_L (PPM) or u + W (u_L - u) (FLIP).
fn step_map(
    cfg: &RtConfig,
    variant: Variant,
    col: &Column,
    particles: &ParticleColumn,
    vertex_mass: &[f64],
    ops: (&Mat, &Mat, &Mat),
) -> Mat {
    let (proj, accel, w) = ops;
    let nv = col.nv();
    let nx = col.nx;
    let dt = C64::new(cfg.dt, 0.0);
    let c = col.constraint();
    let div = col.divergence();
    let dc = &div * &c;
    let minv = Mat::from_diagonal(&DVector::from_fn(2 * nv, |q, _| C64::new(1.0 / vertex_mass[q / 2], 0.0)));
    let md = &minv * dc.adjoint();
    let a = &dc * &md;
    let scale = Mat::from_diagonal(&DVector::from_fn(nx, |i, _| C64::new(col.cells[i].volume / (cfg.theta * cfg.gamma * cfg.dt), 0.0)));
    let r = md * a.lu().solve(&scale).expect("the pressure operator of a k != 0 mode is regular");
    // u_L = lu u + lx X + lp pi.
    let lu = proj * &c;
    let lx = proj * accel * dt;
    let lp = r;
    // D u_bar = D (C u + u_L) / 2.
    let half = C64::new(0.5, 0.0);
    let (du, dx, dp) = ((&dc * (&c + &lu)) * half, (&dc * &lx) * half, (&dc * &lp) * half);
    let gm1 = C64::new(cfg.gamma - 1.0, 0.0);
    let (work, compression) = match variant {
        Variant::Ppm => (Mat::identity(nx, nx), -div.clone()),
        Variant::Flip => (particles.energy_round_trip(), particles.moved_volume()),
    };
    // pi' = pi - (dt / V) [(gamma - 1) work D u_bar - compression u_L].
    let pi_of = |dbar: &Mat, ul: &Mat| per_volume(col, (&work * dbar * gm1 - &compression * ul) * (-dt));
    let (pu, px, pp) = (pi_of(&du, &lu), pi_of(&dx, &lx), pi_of(&dp, &lp) + Mat::identity(nx, nx));
    let id = Mat::identity(2 * nv, 2 * nv);
    let (uu, ux, up) = match variant {
        Variant::Ppm => (lu.clone(), lx.clone(), lp.clone()),
        Variant::Flip => (&id - w + w * &lu, w * &lx, w * &lp),
    };
    let (xu, xx, xp) = (&lu * dt, &id + &lx * dt, &lp * dt);
    blocks(&[[&uu, &ux, &up], [&xu, &xx, &xp], [&pu, &px, &pp]])
}
