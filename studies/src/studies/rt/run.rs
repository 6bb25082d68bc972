//! One rt case in memory, reduced to what the analysis and the figures need: the history
//! columns of its fits and energies, and for the figure runs the kept frames (vertex nodes,
//! vector potential, density, heavy-fluid particles and how many particles each cell holds).

use super::plan::{Case, Purpose, Variant, NX};
use crate::study::{run_case, Run, Snapshot, StudyCase, StudyError};
use crate::theory::upwind::UpwindReplay;
use crate::theory::{self, Equilibrium, RtConfig, RtModel, State};
use serde::{Deserialize, Serialize};

/// How many particles the cells of a frame hold: smallest and largest count, by the
/// quadrilateral containing each particle and by the core's `Mesh::locate`, and how many
/// particles the two disagree on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct CellCounts {
    pub polygon: (usize, usize),
    pub locate: (usize, usize),
    pub disagreements: usize,
}

/// One kept snapshot of a figure run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Frame {
    pub t: f64,
    /// Cells along x and y.
    pub nx: usize,
    pub ny: usize,
    /// Vertex positions with the periodic images unwrapped, (nx + 1) x (ny + 1) nodes, node
    /// (i along x, j along y) at i (ny + 1) + j; and the vector potential A_z there.
    pub x: Vec<f64>,
    pub y: Vec<f64>,
    pub az: Vec<f64>,
    /// Cell density, cell (i, j) at i + nx j.
    pub rho: Vec<f64>,
    /// Positions of the heavy-fluid particles (label 1), FLIP only.
    pub heavy: Vec<[f64; 2]>,
    /// FLIP only.
    pub counts: Option<CellCounts>,
}

impl Frame {
    /// Node (i along x, j along y).
    pub fn node(&self, i: usize, j: usize) -> [f64; 2] {
        let n = i * (self.ny + 1) + j;
        [self.x[n], self.y[n]]
    }

    /// Corners of cell (i, j), counter-clockwise from node (i, j) (as `Mesh::corners`).
    pub fn corners(&self, i: usize, j: usize) -> [[f64; 2]; 4] {
        [self.node(i, j), self.node(i + 1, j), self.node(i + 1, j + 1), self.node(i, j + 1)]
    }

    /// Lower corner and lengths of the domain.
    pub fn domain(&self) -> ([f64; 2], [f64; 2]) {
        let (lo, hi) = (self.node(0, 0), self.node(self.nx, self.ny));
        (lo, [hi[0] - lo[0], hi[1] - lo[1]])
    }
}

/// The discrete theory of a Table I run (`crate::theory`): the linearised step of this
/// code's operators on the run's own mesh, time step and start.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Discrete {
    /// The fastest mode's growth rate gamma / sqrt(kg): what a perfect run of this
    /// discretisation shows once the start-up transient has decayed.
    pub rate: f64,
    /// The enstrophy of the perfect run from the run's own (velocity) start, at the run's
    /// sample times: the linear replay of the step (FLIP), with the upwind part of the
    /// interface fluxes and the harmonics it seeds (PPM, [`UpwindReplay`]).
    pub replay: Vec<f64>,
    /// The perfect run's enstrophy of the mode (m = 1) alone (PPM's harmonics left out).
    pub replay_mode: Vec<f64>,
    /// The same from the interface displacement of the continuum mode, at rest (Table I rows
    /// 1-2 at 30 x 15 only; empty otherwise).
    pub replay_displacement: Vec<f64>,
}

/// What an rt case gave: history columns (those its purpose needs; the others empty).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct CaseResult {
    pub t: Vec<f64>,
    pub enstrophy: Vec<f64>,
    pub e_kin: Vec<f64>,
    pub e_tot: Vec<f64>,
    pub e_mag: Vec<f64>,
    pub dt: Vec<f64>,
    pub frames: Vec<Frame>,
    /// Table I runs: (t, enstrophy of the mode m = 1 across y) at the snapshot times.
    pub mode: Vec<(f64, f64)>,
    /// Table I runs of FLIP, PPM and FLIP with the exact inverse.
    pub discrete: Option<Discrete>,
    /// The detector's message, for the Lagrangean run continued until its mesh fails.
    pub stopped: Option<String>,
}

impl CaseResult {
    /// (t, value) samples of a column of this result.
    pub fn samples(&self, column: &[f64]) -> Vec<(f64, f64)> {
        self.t.iter().copied().zip(column.iter().copied()).collect()
    }

    /// The frame kept nearest to time t.
    pub fn frame_at(&self, t: f64) -> &Frame {
        self.frames.iter().min_by(|a, b| (a.t - t).abs().total_cmp(&(b.t - t).abs())).expect("a figure run keeps frames")
    }
}

/// Run a case. Numerical trouble is the case's error (exit 1), except for the run continued
/// until its Lagrangean mesh fails, which records where it stopped.
pub fn run(case: &Case, progress: bool) -> Result<CaseResult, StudyError> {
    let run = run_case(&case.spec(), progress)?;
    let run = if case.purpose == Purpose::LagFailure { run } else { run.completed()? };
    let column = |name: &str| {
        run.history.column(name).ok_or_else(|| StudyError::Numerical { case: case.id(), trouble: format!("no {name} in the history") })
    };
    let t = column("t")?;
    let mut r = CaseResult { stopped: run.stopped.clone(), ..CaseResult::default() };
    match case.purpose {
        Purpose::Table { row } => {
            r.enstrophy = column("enstrophy")?;
            r.e_kin = column("e_kin")?;
            r.mode = run.snapshots.iter().map(|s| (s.t, mode_enstrophy(s))).collect();
            if case.variant != Variant::Lag {
                r.discrete = Some(discrete(case, &run, row, t.len())?);
            }
        }
        Purpose::Eta { .. } => {
            r.enstrophy = column("enstrophy")?;
            r.e_kin = column("e_kin")?;
        }
        Purpose::Figure => {
            r.enstrophy = column("enstrophy")?;
            r.e_tot = column("e_tot")?;
            r.e_mag = column("e_mag")?;
            r.frames = run.snapshots.iter().map(frame).collect();
        }
        Purpose::ShortStep => {
            r.e_tot = column("e_tot")?;
            r.e_mag = column("e_mag")?;
            r.dt = column("dt")?;
        }
        Purpose::LagFailure => {}
    }
    r.t = if case.purpose == Purpose::LagFailure { t.last().copied().into_iter().collect() } else { t };
    Ok(r)
}

/// Modes across y in PPM's perfect run (the harmonics its upwind interface fluxes seed).
const HARMONICS: usize = 7;

/// The discrete theory of a Table I run from its resolved scene: PPM's equilibrium is the
/// exact cell averages where its start has no particles (no `method.ppc`), else the particles'
/// interpolation; the replays have as many samples as the run's history.
fn discrete(case: &Case, run: &Run, row: usize, samples: usize) -> Result<Discrete, StudyError> {
    let scene = toml::Table::try_from(run.settings.to_file())
        .map_err(|e| StudyError::Numerical { case: case.id(), trouble: format!("resolved scene: {e}") })?;
    let particles = scene.get("method").and_then(|m| m.get("ppc")).is_some();
    let start = if particles { Equilibrium::Interpolated } else { Equilibrium::Exact };
    let cfg = RtConfig::from_scene(&scene, start).map_err(|e| StudyError::Numerical { case: case.id(), trouble: e })?;
    let variant = if case.variant == Variant::Ppm { theory::Variant::Ppm } else { theory::Variant::Flip };
    let model = RtModel::new(&cfg, variant);
    let steps = samples.saturating_sub(1);
    let upwind = (variant == theory::Variant::Ppm).then(|| UpwindReplay::new(&cfg, HARMONICS));
    // (total, mode m = 1) enstrophy of the perfect run.
    let replay_of = |start: &State| -> (Vec<f64>, Vec<f64>) {
        match &upwind {
            Some(u) => u.replay(start, steps).into_iter().map(|p| (p.1, p.2)).unzip(),
            None => model.replay(start, steps).into_iter().map(|p| (p.1, p.1)).unzip(),
        }
    };
    let (replay, replay_mode) = replay_of(&model.velocity_start(&cfg, case.amplitude));
    let replay_displacement =
        if row < 2 && case.nx == NX { replay_of(&model.displacement_start(&cfg, case.amplitude)).0 } else { Vec::new() };
    Ok(Discrete { rate: model.fastest().rate / (cfg.k() * cfg.gravity).sqrt(), replay, replay_mode, replay_displacement })
}

/// Enstrophy of the mode m = 1 across y (one wavelength): with the cell vorticity w(i, j)
/// (i along x, j along y) and its amplitude W_i = (2 / ny) sum_j w(i, j) e^{-2 pi i j / ny}
/// in cell row i, (ny / 2) sum_i V_i |W_i|^2 (the whole enstrophy sum_c V_c w_c^2 for a pure
/// mode; the discrete theory's normalisation).
fn mode_enstrophy(s: &Snapshot) -> f64 {
    let m = &s.mesh;
    let (nx, ny) = (m.topo.nx(), m.topo.ny());
    let area = |c: usize| {
        let p = m.corners(c);
        0.5 * (0..4).map(|k| p[k][0] * p[(k + 1) % 4][1] - p[(k + 1) % 4][0] * p[k][1]).sum::<f64>()
    };
    (0..nx)
        .map(|i| {
            let (mut re, mut im, mut volume) = (0.0, 0.0, 0.0);
            for j in 0..ny {
                let c = m.topo.cell(i, j);
                let phase = 2.0 * std::f64::consts::PI * j as f64 / ny as f64;
                re += s.vorticity[c] * phase.cos();
                im -= s.vorticity[c] * phase.sin();
                volume += area(c);
            }
            let scale = 2.0 / ny as f64;
            0.5 * ny as f64 * (volume / ny as f64) * scale * scale * (re * re + im * im)
        })
        .sum()
}

/// The frame of a snapshot.
fn frame(s: &Snapshot) -> Frame {
    let m = &s.mesh;
    let t = &m.topo;
    let (nx, ny) = (t.nx(), t.ny());
    let (nvx, nvy) = (t.axes[0].vertices(), t.axes[1].vertices());
    let mut f = Frame { t: s.t, nx, ny, rho: s.rho.clone(), ..Frame::default() };
    for i in 0..=nx {
        for j in 0..=ny {
            let v = t.vertex(i % nvx, j % nvy);
            let shift = [if i >= nvx { t.period[0] } else { 0.0 }, if j >= nvy { t.period[1] } else { 0.0 }];
            f.x.push(m.x[v] + shift[0]);
            f.y.push(m.y[v] + shift[1]);
            f.az.push(s.az.get(v).copied().unwrap_or(f64::NAN));
        }
    }
    if let Some(p) = &s.particles {
        f.heavy = p.x.iter().zip(&p.y).zip(&p.label).filter(|(_, &l)| l > 0).map(|((&x, &y), _)| [x, y]).collect();
        f.counts = Some(cell_counts(s));
    }
    f
}

/// The particles per cell of a snapshot, by the quadrilateral test and by `Mesh::locate`.
fn cell_counts(s: &Snapshot) -> CellCounts {
    let (by_polygon, by_locate) = (particle_cells(s), particle_cells_locate(s));
    let n = s.mesh.ncells();
    CellCounts {
        polygon: per_cell_range(&by_polygon, n),
        locate: per_cell_range(&by_locate, n),
        disagreements: by_polygon.iter().zip(&by_locate).filter(|(a, b)| a != b).count(),
    }
}

/// The cell of each particle: the cell whose quadrilateral contains it (crossing-number test,
/// with the periodic images).
fn particle_cells(s: &Snapshot) -> Vec<Option<usize>> {
    let Some((x, y)) = s.particles.as_ref().map(|p| (&p.x, &p.y)) else { return Vec::new() };
    let m = &s.mesh;
    let period = m.topo.period;
    let shifts: Vec<[f64; 2]> = [0.0, -1.0, 1.0]
        .iter()
        .flat_map(|&a| [0.0, -1.0, 1.0].map(move |b| [a, b]))
        .filter(|d| (d[0] == 0.0 || m.topo.axes[0].periodic) && (d[1] == 0.0 || m.topo.axes[1].periodic))
        .map(|d| [d[0] * period[0], d[1] * period[1]])
        .collect();
    let inside = |p: &[[f64; 2]; 4], q: [f64; 2]| {
        let mut c = false;
        for k in 0..4 {
            let (a, b) = (p[k], p[(k + 1) % 4]);
            if (a[1] > q[1]) != (b[1] > q[1]) && q[0] < a[0] + (q[1] - a[1]) * (b[0] - a[0]) / (b[1] - a[1]) {
                c = !c;
            }
        }
        c
    };
    let corners: Vec<[[f64; 2]; 4]> = (0..m.ncells()).map(|c| m.corners(c)).collect();
    x.iter()
        .zip(y)
        .map(|(&px, &py)| (0..m.ncells()).find(|&c| shifts.iter().any(|d| inside(&corners[c], [px + d[0], py + d[1]]))))
        .collect()
}

/// The cell of each particle by `Mesh::locate` (natural coordinates), to cross-check the core.
fn particle_cells_locate(s: &Snapshot) -> Vec<Option<usize>> {
    let Some((x, y)) = s.particles.as_ref().map(|p| (&p.x, &p.y)) else { return Vec::new() };
    let m = &s.mesh;
    let mut hint = 0;
    x.iter()
        .zip(y)
        .map(|(&x, &y)| {
            m.locate([x, y], hint).map(|nat| {
                let (i, j, _, _) = m.natural_cell(nat[0], nat[1]);
                hint = m.topo.cell(i, j);
                hint
            })
        })
        .collect()
}

/// Smallest and largest number of particles per cell.
fn per_cell_range(cells: &[Option<usize>], ncells: usize) -> (usize, usize) {
    let mut count = vec![0usize; ncells];
    for c in cells.iter().flatten() {
        count[*c] += 1;
    }
    (count.iter().copied().min().unwrap_or(0), count.iter().copied().max().unwrap_or(0))
}
