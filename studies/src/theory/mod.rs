//! Discrete theory of Table I: the normal modes of this code's own linearised operators for
//! the magnetic Rayleigh-Taylor problem (SPEC 4 `rt`, Sec. IV.B), FLIP and PPM.
//!
//! # The model
//! The equilibrium is the code's discrete one: fluid at rest, uniform in y, the cell pressures
//! in the discrete hydrostatic balance sum_c p_c a_cv + m_v g = 0 at every free vertex
//! component (`initial::hydrostatic_pressure`), a uniform field b0 = (0, B_y). A perturbation
//! ~ e^{iky} (k = 2 pi m / L_y, one wavelength for m = 1) reduces every operator to the rows
//! of one column ([`column`](mod@column)): a few hundred amplitudes at 120 x 60. The state is the grid
//! velocity u at the vertices, the accumulated vertex displacement X (the sum of dt u_L over
//! the Lagrangean phases so far) and the cell pressure error pi = (P^n - P0) / p_g0; every
//! other perturbation is a linear function of X, so one step is a fixed matrix on (u, X, pi)
//! and its largest eigenvalue lambda gives the rate gamma = ln|lambda| / dt that a perfect
//! run of this discretisation shows ([`RtModel`], [`rt_discrete_rate`]).
//!
//! One step, as the code takes it (`lagrangean`, `methods/flip`, `methods/ppm`):
//! 1. Wall constraint C (n.u = 0 at x walls); explicit vertex forces: buoyancy g dm_v (the
//!    vertex-mass change of the displaced state; m_v g is balanced by the equilibrium
//!    pressures, so only dm_v is left) and the Maxwell tension -dS_c a_cv with
//!    dS = b0 (x) dB + dB (x) b0 of the projected field change dB (the magnetic pressure
//!    b0.dB is part of the implicit total pressure).
//! 2. The implicit total pressure: p* = P^n - K' D u_L with K' = theta dt rho c^2 / V (about
//!    1.5e5 here, k a / sqrt(kg) = 458) against dt D M^-1 D^H (about 1e-2): p* is the
//!    multiplier that makes the Lagrangean velocity solenoidal up to the divergence the
//!    pressure error asks for, D u_L = (P^n - p*) / K' = V pi / (theta gamma dt), i.e.
//!    u_L = P (C u + dt M^-1 f) + R pi with P the M^-1-weighted projection onto D u = 0 (D the
//!    corner-vector divergence). The sound speed drops out (K' and the error both scale with
//!    p_g0); only the compressibility (gamma / (k a))^2 ~ 2e-6 of the true dynamics is lost.
//! 3. Vertices move by dt u_L: X <- X + dt u_L.
//! 4. The pressure error of the next step. The code's compatible energy update does the work
//!    p* D u_bar with the mean velocity u_bar = (C u + u_L) / 2, and the gas compresses by
//!    dt D u_L: pi' = pi - (dt / V) [(gamma - 1) D u_bar + D u_L]. With D u_L from step 2 the
//!    error relaxes to (gamma - 1) / (2 gamma theta) = 0.2 of itself per step, and it is fed by
//!    the divergence of the start-of-step velocity: in a steady state D u_L = -D(C u) / 4.
//!    PPM's velocities are solenoidal after the first step (a start-up transient only);
//!    FLIP's round trip W makes the grid velocity non-solenoidal in every step, so FLIP's
//!    Lagrangean motion is persistently compressive. This coupling sets FLIP's rows 3-4.
//! 5. Convection:
//!    - PPM ([`remap`]): the remap leaves the velocity (momentum fluxes are second order),
//!      moves mass with the face values of the PPM reconstruction of the equilibrium density
//!      (the mean of the two one-sided values where the limiter leaves a jump), removes b0
//!      times the volume change from B V (the field is then re-projected) and leaves the
//!      pressure as the phase made it (rho e = p / (gamma - 1) is continuous). Vertex masses
//!      are the quarter-sums of the cell masses. The sign-dependent (upwind) part of the
//!      interface fluxes has no component in the mode but seeds its harmonics at first
//!      order: [`upwind`] replays it resolved in y. From the exact (sharp) start the jump
//!      the limiter leaves is the whole density jump, and where the harmonics grow faster
//!      than the mode (row 1 at 30 x 15: m = 2, 3 at 0.82 against 0.68) they carry a growing
//!      share of the enstrophy (43% by t = 12): a perfect run of PPM's discretisation reads
//!      its total enstrophy faster than the mode's rate, by an amount that depends on the
//!      window, and only the replay describes it.
//!    - FLIP ([`flip`]): the particles move with the bilinear image of the vertex
//!      displacement, so the vertex masses change by sum_p m_p grad N_v . xi_p; the velocity
//!      the grid sees next is u + W (u_L - u) with W the mass-weighted bilinear round trip
//!      (increments only, Eq. 30c); the magnetization is sum_p mu_p S_pc of the displaced
//!      particles with moments changed by the lumped increments (Eq. 24), i.e. the
//!      Lagrangean change of M V smoothed by the double interpolation S^T diag(1/N) S of
//!      Eq. 26 (c_B = 1/4 for quadratic splines, SPEC 4), plus the equilibrium moments carried
//!      by the displaced particles; B is the projection of M (Eqs. 11-12). The internal
//!      energy increments go through S too (W_E), and the gathered particle volume changes
//!      the cell pressures (pi' = pi - (dt / V) [(gamma - 1) W_E D u_bar - V_S(u_L)]).
//!
//! # Modelling choices
//! - Time: the step map uses the run's own dt (the rt scenes run at dt_max = 0.05, the Alfven
//!   limit where it is smaller), because FLIP's round trip acts once per step: (I - W) damps
//!   the grid velocity's non-solenoidal part per step, not per unit time, so FLIP has no
//!   time-continuous limit, and the pressure error relaxes per step too. For PPM
//!   [`RtModel::semi_discrete_rate`] gives the dt -> 0 limit; the step map is symplectic
//!   Euler on it (lambda + 1/lambda = 2 + (gamma dt)^2), 1e-4 relative at dt = 0.05.
//! - Dropped as small against the terms kept: the compressibility of the dynamics,
//!   (gamma / (k a))^2 ~ 2e-6; the equilibrium's stratification within each layer (scale
//!   height a^2 / g ~ 2e5); the magnetic part B^2 of the stiffness K' (1e-5 of it); pressure
//!   perturbations of the physical size rho g X or b0 dB in pi (the kinetic, magnetic and
//!   potential energy bookkeeping of both back ends, FLIP's carried magnetic energy), which
//!   change D u_L by 1e-5 of the terms of size p_g0 D u that are kept.
//! - The linearisation is about the equilibrium lattice of particles (jitter 0): the transfer
//!   weights are those of the seeding lattice; what the particles carry beyond what the grid
//!   sees (the null space of the gather) never reaches the grid at first order.
//! - The equilibrium density of PPM: the exact cell averages (issue 11's exact start, the
//!   code's) or, for comparison, the particles' B-spline interpolation PPM started from
//!   before, see [`Equilibrium`]; FLIP's is always its particles'.
//! - The run's initial velocity as the method makes it: FLIP samples it at the particles and
//!   gathers it to the vertices, PPM takes the mass-weighted mean over each dual cell (3.5%
//!   more enstrophy than the gather at 30 x 15). [`RtModel::replay`] (PPM:
//!   [`upwind::UpwindReplay`]) runs the linear problem from it, so that a fit of the model's
//!   own enstrophy history says what a window does to a perfect run ([`measure`]).

pub mod column;
pub mod dense;
pub mod flip;
pub mod measure;
pub mod normal_modes;
pub mod remap;
pub mod upwind;

#[cfg(test)]
mod tests;

pub use normal_modes::{Mode, RtModel, State};

use column::Column;

/// Which method's discretisation the model describes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    Flip,
    Ppm,
}

/// PPM's start: its equilibrium cell densities and its initial vertex velocities.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Equilibrium {
    /// Interpolated from the seeded particles with the B-spline of the method's order, the
    /// velocity gathered from them: the start PPM had before issue 11 (the two cells at the
    /// interface mollified). No PPM run starts from it now; the model keeps it to show what
    /// the start changes (row 1 at 30 x 15: 0.6665 against 0.6800).
    Interpolated,
    /// Exact cell averages of the sharp profile and dual-cell mass-weighted mean velocities
    /// (`quadrature::integrate_initial`, the exact start of issue 11): PPM's start.
    Exact,
}

/// FLIP's inverse of the moment transfer (`method.inverse`).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FlipInverse {
    /// The approximate (row-lumped) inverse of Eq. 24.
    Lumped,
    /// `n` terms of the preconditioned series (one term is the lumped inverse).
    Series(usize),
    /// The least-norm solution of Eq. 21.
    Exact,
}

/// The resolved settings of an rt run that the model needs.
#[derive(Clone, Debug, PartialEq)]
pub struct RtConfig {
    pub nx: usize,
    pub ny: usize,
    pub extent: [[f64; 2]; 2],
    /// g of gravity (-g, 0).
    pub gravity: f64,
    pub rho_light: f64,
    pub rho_heavy: f64,
    /// (kA)^2 / (kg) with A^2 = B^2 / rho_mean (SPEC 4).
    pub field: f64,
    /// Time step of the run and the implicitness of the pressure.
    pub dt: f64,
    pub theta: f64,
    /// Ratio of specific heats.
    pub gamma: f64,
    /// Particles per cell and B-spline order (FLIP; the start of both back ends).
    pub ppc: [usize; 2],
    pub order: usize,
    /// PPM contact steepening.
    pub steepening: bool,
    pub ppm_start: Equilibrium,
    pub inverse: FlipInverse,
    /// Mode number across y (1: one wavelength).
    pub mode: usize,
}

impl RtConfig {
    /// The rt scene's defaults (SPEC 4) on an nx x ny mesh with the field (kA)^2 / kg.
    pub fn paper(nx: usize, ny: usize, field: f64) -> RtConfig {
        let pi = std::f64::consts::PI;
        let mut c = RtConfig {
            nx,
            ny,
            extent: [[0.0, 4.0 * pi], [0.0, 2.0 * pi]],
            gravity: 1.0,
            rho_light: 1.0,
            rho_heavy: 4.0,
            field,
            dt: 0.05,
            theta: 1.0,
            gamma: 5.0 / 3.0,
            ppc: [3, 3],
            order: 2,
            steepening: false,
            ppm_start: Equilibrium::Exact,
            inverse: FlipInverse::Lumped,
            mode: 1,
        };
        c.dt = c.time_step(0.05, 0.5);
        c
    }

    /// Wavenumber of the mode.
    pub fn k(&self) -> f64 {
        2.0 * std::f64::consts::PI * self.mode as f64 / (self.extent[1][1] - self.extent[1][0])
    }

    /// The field B_y of the scene: A^2 = field kg / k^2 and B^2 = A^2 rho_mean.
    pub fn b_y(&self) -> f64 {
        let k = 2.0 * std::f64::consts::PI / (self.extent[1][1] - self.extent[1][0]);
        (self.field * k * self.gravity / (k * k) * 0.5 * (self.rho_light + self.rho_heavy)).sqrt()
    }

    /// The code's time step at rest: dt_max, or the Alfven limit alfven_courant h / A_max if
    /// smaller (the material limit is unbounded without flow).
    pub fn time_step(&self, dt_max: f64, alfven_courant: f64) -> f64 {
        let h = ((self.extent[0][1] - self.extent[0][0]) / self.nx as f64).min((self.extent[1][1] - self.extent[1][0]) / self.ny as f64);
        let a_max = self.b_y() / self.rho_light.min(self.rho_heavy).sqrt();
        if a_max > 0.0 {
            dt_max.min(alfven_courant * h / a_max)
        } else {
            dt_max
        }
    }

    /// The scene's density: light below the interface, heavy above, the mean on it.
    pub fn density(&self, x: f64, x_interface: f64) -> f64 {
        let d = x - x_interface;
        if d.abs() <= 1e-9 * x_interface.abs().max(1.0) {
            0.5 * (self.rho_light + self.rho_heavy)
        } else if d < 0.0 {
            self.rho_light
        } else {
            self.rho_heavy
        }
    }

    /// Exact average of the sharp profile over cell row `i`.
    pub(crate) fn cell_average(&self, col: &Column, i: usize, x_interface: f64) -> f64 {
        let (a, b) = (col.x0 + i as f64 * col.dx, col.x0 + (i + 1) as f64 * col.dx);
        let below = (x_interface.clamp(a, b) - a) / col.dx;
        below * self.rho_light + (1.0 - below) * self.rho_heavy
    }

    /// Chandrasekhar's rate gamma / sqrt(kg) of the continuum (Eq. 38).
    pub fn continuum_rate(&self) -> f64 {
        let atwood = (self.rho_heavy - self.rho_light) / (self.rho_heavy + self.rho_light);
        (atwood - self.field).max(0.0).sqrt() * (self.k() * self.gravity).sqrt()
    }

    /// The settings of a resolved scene file (a run directory's `scene.toml`, every default
    /// written out), with PPM's equilibrium given separately.
    pub fn from_scene(scene: &toml::Table, ppm_start: Equilibrium) -> Result<RtConfig, String> {
        let get = |path: &str| -> Option<&toml::Value> {
            let mut v: Option<&toml::Value> = None;
            let mut t = scene;
            for (n, key) in path.split('.').enumerate() {
                let item = t.get(key)?;
                if n + 1 == path.split('.').count() {
                    v = Some(item);
                } else {
                    t = item.as_table()?;
                }
            }
            v
        };
        let num = |path: &str| get(path).and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)));
        let need = |path: &str| num(path).ok_or_else(|| format!("{path}: missing or not a number"));
        if get("scene.generator").and_then(|v| v.as_str()) != Some("rt") {
            return Err("scene.generator: the discrete theory is for the rt scene".into());
        }
        let pair = |path: &str| -> Result<[f64; 2], String> {
            let a = get(path).and_then(|v| v.as_array()).ok_or_else(|| format!("{path}: missing"))?;
            let f = |k: usize| a.get(k).and_then(|v| v.as_float().or_else(|| v.as_integer().map(|i| i as f64)));
            Ok([f(0).ok_or(format!("{path}: not a pair"))?, f(1).ok_or(format!("{path}: not a pair"))?])
        };
        let extent = {
            let a = get("mesh.extent").and_then(|v| v.as_array()).ok_or("mesh.extent: missing")?;
            let row = |k: usize| -> Result<[f64; 2], String> {
                let r = a.get(k).and_then(|v| v.as_array()).ok_or("mesh.extent: not 2 x 2")?;
                let f = |j: usize| r.get(j).and_then(|v| v.as_float()).ok_or("mesh.extent: not numbers".to_string());
                Ok([f(0)?, f(1)?])
            };
            [row(0)?, row(1)?]
        };
        let gravity = pair("physics.gravity")?;
        if gravity[1] != 0.0 || gravity[0] >= 0.0 {
            return Err("physics.gravity: the model needs gravity along -x".into());
        }
        if num("method.jitter").unwrap_or(0.0) != 0.0 {
            return Err("method.jitter: the model linearises about the seeding lattice (jitter 0)".into());
        }
        if num("method.theta").unwrap_or(1.0) <= 0.0 {
            return Err("method.theta: the incompressible limit needs an implicit pressure (theta > 0)".into());
        }
        // A back end without particles (PPM with an exact start) lists no ppc or order: the
        // seeding defaults then describe the interpolated start it does not use.
        let ppc = if get("method.ppc").is_some() { pair("method.ppc")? } else { [3.0, 3.0] };
        let order = num("method.order").unwrap_or(2.0) as usize;
        if !(1..=2).contains(&order) {
            return Err(format!("method.order = {order}: the model needs order 1 or 2 (a differentiable shape)"));
        }
        let mut c = RtConfig {
            nx: need("mesh.nx")? as usize,
            ny: need("mesh.ny")? as usize,
            extent,
            gravity: -gravity[0],
            rho_light: need("scene.params.rho_light")?,
            rho_heavy: need("scene.params.rho_heavy")?,
            field: need("scene.params.field")?,
            dt: 0.0,
            theta: num("method.theta").unwrap_or(1.0),
            gamma: need("physics.gamma")?,
            ppc: [ppc[0] as usize, ppc[1] as usize],
            order,
            steepening: get("method.steepening").and_then(|v| v.as_bool()).unwrap_or(false),
            ppm_start,
            inverse: match get("method.inverse").and_then(|v| v.as_str()) {
                Some("exact") => FlipInverse::Exact,
                Some("series") => FlipInverse::Series(num("method.series_terms").unwrap_or(2.0) as usize),
                _ => FlipInverse::Lumped,
            },
            mode: 1,
        };
        c.dt = match num("method.dt") {
            Some(dt) => dt,
            None => c.time_step(num("method.dt_max").unwrap_or(f64::INFINITY), num("method.alfven_courant").unwrap_or(0.5)),
        };
        if !c.dt.is_finite() {
            return Err("method.dt_max: the model needs a bounded time step".into());
        }
        Ok(c)
    }
}

/// The growth rate gamma / sqrt(kg) a perfect run of `method` on the configuration's mesh
/// would show: the fastest mode of the linearised step (Table I's discrete theory).
pub fn rt_discrete_rate(cfg: &RtConfig, method: Variant) -> f64 {
    RtModel::new(cfg, method).fastest().rate / (cfg.k() * cfg.gravity).sqrt()
}
