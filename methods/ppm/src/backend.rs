//! The PPM back end: the grid state persists between steps; after the Lagrangean phase it is
//! remapped from the moved mesh to the Eulerian mesh ([`crate::remap`]) and its B is
//! re-projected by the shared projection at the start of the next step.
//!
//! Energy: the remap conserves mass, internal energy, volume-integrated B and momentum, but
//! the kinetic energy of the remapped momentum and the magnetic energy of the remapped (and
//! re-projected) field are less than what went in, and with gravity the potential energy of
//! the remapped mass differs from what went in. With `remap_energy = "total"` each cell's
//! share of these changes is put into its internal energy (kinetic, magnetic and potential
//! energy are remapped as cell quantities too, and the difference with the energies of the
//! remapped momentum, field and mass is the local change), so total energy is conserved; with
//! `"internal"` they are only counted and reported as numerical dissipation.

use crate::reconstruct::Reconstruction;
use crate::remap::{CellField, Parity, Remap, RemapOptions};
use flipmhd::backend::{Backend, BackendArrays, Ctx, Method, Moved};
use flipmhd::checkpoint::{decode, encode};
use flipmhd::diagnostics::{grid_totals, Totals};
use flipmhd::error::{InputError, Trouble};
use flipmhd::mesh::{Geometry, Mesh};
use flipmhd::quadrature::integrate_initial;
use flipmhd::scene::{params_table, parse_table, InitialCondition, Settings};
use flipmhd::state::GridState;
use serde::{Deserialize, Serialize};

/// What the PPM remap does with the kinetic and magnetic energy it loses.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "lowercase")]
pub enum RemapEnergy {
    /// Put it into internal energy (total energy conserved).
    #[default]
    Total,
    /// Remap internal energy only; the loss is reported as numerical dissipation.
    Internal,
}

/// PPM's own `[method]` keys.
#[derive(Clone, Debug, Default, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct Options {
    /// Contact steepening of the cell reconstruction.
    pub steepening: bool,
    pub remap_energy: RemapEnergy,
}

impl Options {
    /// Parse and check the keys (unknown ones are bad input naming them).
    pub fn parse(keys: &toml::Table, _settings: &Settings) -> Result<Options, InputError> {
        parse_table("method", keys)
    }
}

/// The registry entry of the PPM back end (`method.kind = "ppm"`).
pub struct PpmMethod;

impl Method for PpmMethod {
    fn name(&self) -> &'static str {
        "ppm"
    }

    fn build(&self, keys: &toml::Table, settings: &Settings) -> Result<Box<dyn Backend>, InputError> {
        Ok(Box::new(Ppm::new(Options::parse(keys, settings)?)))
    }
}

pub struct Ppm {
    options: Options,
    state: GridState,
    remap: Option<Remap>,
    energy: RemapEnergy,
    /// Cell integrals being remapped: internal, kinetic and magnetic energy, B V.
    e_int: Vec<f64>,
    e_kin: Vec<f64>,
    e_mag: Vec<f64>,
    e_pot: Vec<f64>,
    bv: [Vec<f64>; 3],
    momentum: [Vec<f64>; 3],
    /// Kinetic and magnetic energy of the remapped momentum and field, per cell.
    e_kin_after: Vec<f64>,
    e_mag_after: Vec<f64>,
    e_pot_after: Vec<f64>,
    /// Energy lost so far by the momentum remap, the field remap and the re-projection.
    kinetic_loss: f64,
    remap_magnetic_loss: f64,
    projection_magnetic_loss: f64,
    /// Potential energy the remap released (moving mass down a gravity field).
    remap_potential_loss: f64,
}

impl Ppm {
    pub fn new(options: Options) -> Ppm {
        Ppm {
            energy: options.remap_energy,
            options,
            state: GridState::default(),
            remap: None,
            e_int: Vec::new(),
            e_kin: Vec::new(),
            e_mag: Vec::new(),
            e_pot: Vec::new(),
            bv: [Vec::new(), Vec::new(), Vec::new()],
            momentum: [Vec::new(), Vec::new(), Vec::new()],
            e_kin_after: Vec::new(),
            e_mag_after: Vec::new(),
            e_pot_after: Vec::new(),
            kinetic_loss: 0.0,
            remap_magnetic_loss: 0.0,
            projection_magnetic_loss: 0.0,
            remap_potential_loss: 0.0,
        }
    }

    /// Kinetic energy of each cell: a quarter of its mass at each corner's velocity, so that
    /// the cell energies add up to the vertex kinetic energy when vertex masses are the
    /// quarter-sums of the cell masses.
    fn cell_kinetic(mesh: &Mesh, grid: &GridState, out: &mut [f64]) {
        for (c, o) in out.iter_mut().enumerate() {
            let vs = &mesh.topo.cell_vertices[c];
            *o = vs
                .iter()
                .map(|&v| {
                    let u = grid.u.get(v);
                    0.125 * grid.cmass[c] * (u[0] * u[0] + u[1] * u[1] + u[2] * u[2])
                })
                .sum();
        }
    }

    /// Potential energy of each cell, -m_c g . x at the mean of its corners, so that the cell
    /// energies add up to that of the vertex masses when these are the quarter-sums.
    fn cell_potential(mesh: &Mesh, grid: &GridState, g: [f64; 2], out: &mut [f64]) {
        for (c, o) in out.iter_mut().enumerate() {
            let p = mesh.corners(c);
            let x = [0.25 * (p[0][0] + p[1][0] + p[2][0] + p[3][0]), 0.25 * (p[0][1] + p[1][1] + p[2][1] + p[3][1])];
            *o = -grid.cmass[c] * (g[0] * x[0] + g[1] * x[1]);
        }
    }

    fn cell_magnetic(geom: &Geometry, grid: &GridState, out: &mut [f64]) {
        for (c, o) in out.iter_mut().enumerate() {
            let b = grid.b.get(c);
            *o = 0.5 * (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) * geom.volume[c];
        }
    }
}

/// Vertex masses as the quarter-sums of the cell masses (the dual cells of the remap).
fn dual_masses(mesh: &Mesh, grid: &mut GridState) {
    for (v, inc) in mesh.topo.vertex_cells.iter().enumerate() {
        grid.vmass[v] = inc.iter().map(|(c, _)| 0.25 * grid.cmass[c]).sum();
    }
}

impl Backend for Ppm {
    fn name(&self) -> &'static str {
        PpmMethod.name()
    }

    fn options(&self) -> toml::Table {
        params_table(&self.options)
    }

    /// The exact initial state (issue 11): cell mass, internal energy and magnetization from
    /// the integrals of the initial condition over each cell, vertex velocity the mass-weighted
    /// mean over each dual cell; the vertex masses are the quarter-sums of the cell masses, the
    /// dual cells the remap moves.
    fn initialize(&mut self, ctx: &Ctx, init: &dyn InitialCondition, grid: &mut GridState) -> Result<(), InputError> {
        let (mesh, geom) = (ctx.mesh, ctx.geom);
        let exact = integrate_initial(mesh, init, ctx.physics)?;
        for c in 0..mesh.ncells() {
            grid.cmass[c] = exact.mass[c];
            grid.eint[c] = exact.internal[c] / exact.mass[c];
            let f = exact.flux.get(c);
            grid.m.set(c, [f[0] / geom.volume[c], f[1] / geom.volume[c], f[2] / geom.volume[c]]);
        }
        for v in 0..mesh.nvertices() {
            let (p, m) = (exact.momentum.get(v), exact.vertex_mass[v]);
            grid.u.set(v, [p[0] / m, p[1] / m, p[2] / m]);
        }
        dual_masses(mesh, grid);
        let m = &self.options;
        let (nc, nv) = (mesh.ncells(), mesh.nvertices());
        let reconstruction = Reconstruction { monotone: true, contact_steepening: m.steepening };
        self.remap = Some(Remap::new(mesh.topo.clone(), RemapOptions { cells: reconstruction, velocity: Reconstruction::default() }));
        self.e_int = vec![0.0; nc];
        self.e_kin = vec![0.0; nc];
        self.e_mag = vec![0.0; nc];
        self.e_pot = vec![0.0; nc];
        self.e_pot_after = vec![0.0; nc];
        self.bv = [vec![0.0; nc], vec![0.0; nc], vec![0.0; nc]];
        self.e_kin_after = vec![0.0; nc];
        self.e_mag_after = vec![0.0; nc];
        self.momentum = [vec![0.0; nv], vec![0.0; nv], vec![0.0; nv]];
        Ok(())
    }

    fn balance(&mut self, ctx: &Ctx, grid: &mut GridState, p_gas: &[f64]) -> Result<(), InputError> {
        for c in 0..grid.cmass.len() {
            grid.eint[c] = ctx.physics.internal_energy(grid.cmass[c] / ctx.geom.volume[c], p_gas[c]);
        }
        Ok(())
    }

    /// The projected grid of t = 0 is the state (its magnetization is its field).
    fn start(&mut self, _ctx: &Ctx, grid: &GridState) {
        self.state = grid.clone();
        self.state.m.copy_from(&grid.b);
    }

    fn to_grid(&mut self, ctx: &Ctx, grid: &mut GridState) -> Result<(), Trouble> {
        grid.copy_from(&self.state);
        if ctx.physics.field.in_plane() {
            grid.m.copy_from(&self.state.b);
        }
        Ok(())
    }

    /// The remapped field has been re-projected: its magnetic energy loss is numerical
    /// dissipation (into internal energy with `remap_energy = "total"`).
    fn projected(&mut self, ctx: &Ctx, grid: &mut GridState) -> Result<(), Trouble> {
        if ctx.physics.field.in_plane() {
            for c in 0..grid.cmass.len() {
                let (before, after) = (self.state.b.get(c), grid.b.get(c));
                let e = |b: [f64; 3]| 0.5 * (b[0] * b[0] + b[1] * b[1] + b[2] * b[2]) * ctx.geom.volume[c];
                let loss = e(before) - e(after);
                self.projection_magnetic_loss += loss;
                if self.energy == RemapEnergy::Total {
                    grid.eint[c] += loss / grid.cmass[c];
                }
            }
            self.state.b.copy_from(&grid.b);
            self.state.eint.copy_from_slice(&grid.eint);
        }
        Ok(())
    }

    /// The grid is the state: the Lagrangean solution replaces it.
    fn to_particles(&mut self, _ctx: &Ctx, moved: &Moved, _start: &GridState) -> Result<(), Trouble> {
        self.state.copy_from(moved.state);
        Ok(())
    }

    fn convect(&mut self, ctx: &Ctx, moved: &Moved) -> Result<(), Trouble> {
        let s = &mut self.state;
        let field = ctx.physics.field.any();
        for c in 0..s.cmass.len() {
            self.e_int[c] = s.cmass[c] * s.eint[c];
        }
        Self::cell_kinetic(moved.mesh, s, &mut self.e_kin);
        let kinetic_before: f64 = self.e_kin.iter().sum();
        let gravity = ctx.physics.gravity;
        if let Some(g) = gravity {
            Self::cell_potential(moved.mesh, s, g, &mut self.e_pot);
        }
        if field {
            Self::cell_magnetic(moved.geom, s, &mut self.e_mag);
            for (d, bv) in self.bv.iter_mut().enumerate() {
                for c in 0..bv.len() {
                    bv[c] = [&s.b.x, &s.b.y, &s.b.z][d][c] * moved.geom.volume[c];
                }
            }
        }
        for (d, mom) in self.momentum.iter_mut().enumerate() {
            let u = [&s.u.x, &s.u.y, &s.u.z][d];
            for v in 0..mom.len() {
                mom[v] = s.vmass[v] * u[v];
            }
        }
        {
            let [bx, by, bz] = &mut self.bv;
            // The energies always, the field where the scene has one, the potential energy
            // where it has gravity: the quantities remapped are a prefix of this list.
            let mut cells = [
                CellField { integral: &mut self.e_int, parity: Parity::Scalar },
                CellField { integral: &mut self.e_kin, parity: Parity::Scalar },
                CellField { integral: &mut self.e_mag, parity: Parity::Scalar },
                CellField { integral: bx, parity: Parity::Component(0) },
                CellField { integral: by, parity: Parity::Component(1) },
                CellField { integral: bz, parity: Parity::Component(2) },
                CellField { integral: &mut self.e_pot, parity: Parity::Scalar },
            ];
            if !field {
                cells.swap(2, 6);
            }
            let n = 2 + if field { 4 } else { 0 } + usize::from(gravity.is_some());
            let [px, py, pz] = &mut self.momentum;
            let remap = self.remap.as_mut().expect("initialised");
            remap.remap(moved.mesh, ctx.mesh, &mut s.cmass, &mut cells[..n], &mut s.vmass, [px, py, pz]);
        }
        let topo = &ctx.mesh.topo;
        for v in 0..s.vmass.len() {
            let m = s.vmass[v];
            let mut u = [self.momentum[0][v] / m, self.momentum[1][v] / m, self.momentum[2][v] / m];
            topo.constraint[v].apply(&mut u);
            s.u.set(v, u);
        }
        let geom = ctx.geom;
        for c in 0..s.cmass.len() {
            s.eint[c] = self.e_int[c] / s.cmass[c];
            if field {
                let b = [self.bv[0][c] / geom.volume[c], self.bv[1][c] / geom.volume[c], self.bv[2][c] / geom.volume[c]];
                s.b.set(c, b);
                s.m.set(c, b);
            }
        }
        // Energy the remap dissipated, cell by cell.
        Self::cell_kinetic(ctx.mesh, s, &mut self.e_kin_after);
        self.kinetic_loss += kinetic_before - self.e_kin_after.iter().sum::<f64>();
        let total = self.energy == RemapEnergy::Total;
        if field {
            Self::cell_magnetic(geom, s, &mut self.e_mag_after);
        }
        if let Some(g) = gravity {
            Self::cell_potential(ctx.mesh, s, g, &mut self.e_pot_after);
        }
        for c in 0..s.cmass.len() {
            let magnetic = if field { self.e_mag[c] - self.e_mag_after[c] } else { 0.0 };
            let potential = if gravity.is_some() { self.e_pot[c] - self.e_pot_after[c] } else { 0.0 };
            self.remap_magnetic_loss += magnetic;
            self.remap_potential_loss += potential;
            if total {
                s.eint[c] += (self.e_kin[c] - self.e_kin_after[c] + magnetic + potential) / s.cmass[c];
            }
        }
        Ok(())
    }

    fn totals(&self, ctx: &Ctx, grid: &GridState) -> Totals {
        grid_totals(ctx.mesh, ctx.geom, grid, ctx.physics)
    }

    fn counters(&self) -> Vec<(&'static str, f64)> {
        vec![
            ("remap_kinetic_energy_loss", self.kinetic_loss),
            ("remap_magnetic_energy_loss", self.remap_magnetic_loss),
            ("projection_magnetic_energy_loss", self.projection_magnetic_loss),
            ("remap_potential_energy_loss", self.remap_potential_loss),
            ("remap_energy_to_internal", if self.energy == RemapEnergy::Total { 1.0 } else { 0.0 }),
        ]
    }

    fn arrays(&self) -> BackendArrays {
        BackendArrays::Grid
    }

    /// The grid state (its magnetization is its field), the energy counters and the axis the
    /// next remap sweeps first (the sweeps alternate).
    fn save(&self) -> Vec<u8> {
        let losses = [self.kinetic_loss, self.remap_magnetic_loss, self.projection_magnetic_loss, self.remap_potential_loss];
        encode(&(&self.state, losses, self.remap.as_ref().map_or(0, |r| r.first_axis())))
    }

    fn restore(&mut self, ctx: &Ctx, bytes: &[u8]) -> Result<(), InputError> {
        let (state, losses, first_axis): (GridState, [f64; 4], usize) = decode(bytes, "PPM state")?;
        if !state.fits(ctx.mesh.ncells(), ctx.mesh.nvertices()) || first_axis > 1 {
            return Err(InputError::new("PPM state: the grid arrays do not fit the mesh"));
        }
        if let Some(r) = self.remap.as_mut() {
            r.set_first_axis(first_axis);
        }
        self.state = state;
        [self.kinetic_loss, self.remap_magnetic_loss, self.projection_magnetic_loss, self.remap_potential_loss] = losses;
        Ok(())
    }
}
