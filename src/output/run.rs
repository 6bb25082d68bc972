//! What a run writes (SPEC 6): the resolved scene.toml, history.csv, summary.json, .npy
//! snapshots and figures, each file written atomically into the run directory ([`RunDir`]).

use crate::backend::BackendArrays;
use crate::diagnostics::vorticity;
use crate::error::InputError;
use crate::mesh::{centroid, Side};
use crate::output::atomic::write_atomic;
use crate::output::figures::{self, Axis, ColorScale, Colormap, LinePlot, MapFigure, MapPanel, Series};
use crate::output::space::{npy_size, Need};
use crate::scene::file::{Motion, RunTable};
use crate::scene::Settings;
use crate::simulation::{History, State};
use serde_json::{json, Map, Value};
use std::io;
use std::path::{Path, PathBuf};

/// The files that mark a directory as a run's (a fresh run may replace such a directory).
const RUN_FILES: [&str; 4] = ["scene.toml", "history.csv", "summary.json", crate::checkpoint::FILE_NAME];

/// A run directory, written in place while the run goes (snapshots as they are taken; the
/// checkpoint and history.csv at each checkpoint; everything at the end), each file
/// atomically ([`write_atomic`]: temporary sibling, flushed, renamed), so that a run that is
/// stopped, killed or fails to write leaves every file it had written whole.
pub struct RunDir {
    path: PathBuf,
    /// Created by [`RunDir::prepare`] (removed again by [`RunDir::abandon`]).
    created: bool,
}

impl RunDir {
    /// Where a new run goes, checked before anything is computed: created if absent; refused
    /// (bad input, nothing changed) where it cannot be created or written, or where it holds
    /// files and is not a run directory. An earlier run there is replaced by [`RunDir::begin`].
    pub fn prepare(target: &Path) -> Result<RunDir, InputError> {
        let shown = target.display();
        let created = !target.exists();
        if created {
            std::fs::create_dir_all(target).map_err(|e| InputError::new(format!("output directory {shown}: cannot be created: {e}")))?;
        } else if !target.is_dir() {
            return Err(InputError::new(format!("output directory {shown}: exists and is not a directory")));
        }
        let dir = RunDir { path: target.to_path_buf(), created };
        dir.check_writable()?;
        let mut entries = std::fs::read_dir(target).map_err(|e| InputError::new(format!("output directory {shown}: {e}")))?;
        if entries.next().is_some() && !RUN_FILES.iter().any(|f| target.join(f).is_file()) {
            return Err(InputError::new(format!("output directory {shown}: holds files and is not a run directory (no scene.toml)")));
        }
        Ok(dir)
    }

    /// A run directory to continue, checked as writable (bad input if it is not one).
    pub fn existing(target: &Path) -> Result<RunDir, InputError> {
        if !target.is_dir() {
            return Err(InputError::new(format!("run directory {}: no such directory", target.display())));
        }
        let dir = RunDir { path: target.to_path_buf(), created: false };
        dir.check_writable()?;
        Ok(dir)
    }

    /// The run continues here: remove the temporaries of atomic writes that a killed run left.
    pub fn resume(&self) -> io::Result<()> {
        sweep_temporaries(&self.path)
    }

    /// A file created and removed again: a read-only or unwritable directory is found here,
    /// before the run computes anything.
    fn check_writable(&self) -> Result<(), InputError> {
        crate::output::space::writable(&self.path)
    }

    /// The run starts writing: an earlier run's files are removed.
    pub fn begin(&self) -> io::Result<()> {
        for entry in std::fs::read_dir(&self.path)? {
            let path = entry?.path();
            if path.is_dir() {
                std::fs::remove_dir_all(&path)?;
            } else {
                std::fs::remove_file(&path)?;
            }
        }
        Ok(())
    }

    /// Nothing is written after all (numerical trouble in the initial state): remove the
    /// directory if [`RunDir::prepare`] created it.
    pub fn abandon(self) {
        if self.created {
            let _ = std::fs::remove_dir_all(&self.path);
        }
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Remove the temporaries of atomic writes that a killed run left (hidden files, in the run
/// directory and its snapshot directories).
fn sweep_temporaries(dir: &Path) -> io::Result<()> {
    for entry in std::fs::read_dir(dir)? {
        let entry = entry?;
        let path = entry.path();
        if entry.file_type()?.is_dir() {
            sweep_temporaries(&path)?;
        } else if entry.file_name().to_string_lossy().starts_with('.') {
            std::fs::remove_file(&path)?;
        }
    }
    Ok(())
}

/// history.csv text.
pub fn history_csv(history: &History) -> io::Result<Vec<u8>> {
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&history.columns)?;
    for row in &history.rows {
        w.write_record(row.iter().map(|v| format!("{v:e}")))?;
    }
    w.into_inner().map_err(|e| io::Error::other(e.to_string()))
}

/// The resolved scene with the run's provenance.
pub fn scene_toml(settings: &Settings, run: RunTable) -> String {
    let mut file = settings.to_file();
    file.run = Some(run);
    let notes: String = settings.fixed_defaults.iter().map(|n| format!("# {n}\n")).collect();
    notes + &toml::to_string_pretty(&file).expect("scene serialises")
}

/// An array as .npy bytes with the given shape (C order).
pub fn npy_bytes(shape: &[u64], data: &[f64]) -> io::Result<Vec<u8>> {
    use npyz::WriterBuilder;
    let mut buf = Vec::new();
    {
        let mut w = npyz::WriteOptions::new().default_dtype().shape(shape).writer(&mut buf).begin_nd()?;
        w.extend(data.iter().copied())?;
        w.finish()?;
    }
    Ok(buf)
}

/// Momentum components that the boundaries and gravity conserve.
pub fn conserved_momentum(settings: &Settings) -> [bool; 3] {
    let b = &settings.boundaries;
    let noslip = b.x.contains(&Side::Noslip) || b.y.contains(&Side::Noslip);
    let g = settings.physics.gravity.unwrap_or([0.0; 2]);
    // A no-slip wall holds the tangential momentum; a wall or gravity along d the normal one.
    [b.periodic(0) && !noslip && g[0] == 0.0, b.periodic(1) && !noslip && g[1] == 0.0, !noslip]
}

/// Write the cell, vertex and back-end arrays of the current state into `dir`, as .npy and
/// as VTK ([`crate::output::vtk`]).
pub fn write_snapshot(dir: &Path, sim: &State) -> io::Result<()> {
    std::fs::create_dir_all(dir)?;
    let mesh = &sim.mesh;
    let topo = &mesh.topo;
    let (nx, ny) = (topo.nx() as u64, topo.ny() as u64);
    let (nvx, nvy) = (topo.axes[0].vertices() as u64, topo.axes[1].vertices() as u64);
    let centres: Vec<[f64; 2]> = (0..mesh.ncells()).map(|c| centroid(&mesh.corners(c))).collect();
    let mut cells: Vec<(&str, Vec<f64>)> =
        vec![("cell_x", centres.iter().map(|c| c[0]).collect()), ("cell_y", centres.iter().map(|c| c[1]).collect())];
    cells.extend(cell_arrays(sim));
    for (name, data) in &cells {
        write_atomic(&dir.join(format!("{name}.npy")), &npy_bytes(&[ny, nx], data)?)?;
    }
    let mut vertices: Vec<(&str, Vec<f64>)> = vec![("x", mesh.x.clone()), ("y", mesh.y.clone())];
    vertices.extend(vertex_arrays(sim));
    for (name, data) in &vertices {
        write_atomic(&dir.join(format!("{name}.npy")), &npy_bytes(&[nvy, nvx], data)?)?;
    }
    if let BackendArrays::Particles(p) = sim.backend.arrays() {
        for (name, data) in p.columns() {
            write_atomic(&dir.join(format!("{name}.npy")), &npy_bytes(&[data.len() as u64], &data)?)?;
        }
    }
    crate::output::vtk::write_grid(dir, sim)?;
    crate::output::vtk::write_particles(dir, sim)
}

/// What the run will write from now on, at least ([`crate::output::space`]): each snapshot
/// still to come, as its .npy arrays and their VTK versions (the same Float64 values again,
/// base64 in XML, so at least as many bytes), and `checkpoints` checkpoints of
/// `checkpoint_bytes`. Figures and the history are left out (a lower bound).
pub fn need(sim: &State, checkpoint_bytes: u64, checkpoints: u64) -> Need {
    let (nc, nv) = (sim.mesh.ncells(), sim.mesh.nvertices());
    let cells = (2 + cell_arrays(sim).len()) as u64 * npy_size(nc);
    let vertices = (2 + vertex_arrays(sim).len()) as u64 * npy_size(nv);
    let particles: u64 = match sim.backend.arrays() {
        BackendArrays::Particles(p) => p.columns().iter().map(|(_, d)| npy_size(d.len())).sum(),
        BackendArrays::Grid => 0,
    };
    Need {
        snapshots: sim.settings.output.snapshots.len().saturating_sub(sim.snapshot),
        snapshot_bytes: 2 * (cells + vertices + particles),
        checkpoint_bytes,
        checkpoints,
    }
}

/// The cell arrays of a snapshot under their .npy names (C order over [ny, nx]).
pub fn cell_arrays(sim: &State) -> Vec<(&'static str, Vec<f64>)> {
    let (mesh, g, physics) = (sim.mesh, sim.grid, &sim.settings.physics);
    let nc = mesh.ncells();
    let rho: Vec<f64> = (0..nc).map(|c| g.cmass[c] / sim.geom.volume[c]).collect();
    let p: Vec<f64> = (0..nc).map(|c| physics.pressure(rho[c], g.eint[c])).collect();
    let mut vort = vec![0.0; nc];
    vorticity(mesh, sim.geom, &g.u, &mut vort);
    let mut cells = vec![("rho", rho), ("p", p), ("eint", g.eint.clone()), ("vorticity", vort)];
    if physics.field.any() {
        cells.extend([("bx", g.b.x.clone()), ("by", g.b.y.clone()), ("bz", g.b.z.clone())]);
        cells.extend([("mx", g.m.x.clone()), ("my", g.m.y.clone()), ("mz", g.m.z.clone())]);
    }
    cells
}

/// The vertex arrays of a snapshot under their .npy names (one value per mesh vertex).
pub fn vertex_arrays(sim: &State) -> Vec<(&'static str, Vec<f64>)> {
    let g = sim.grid;
    let mut vertices = vec![("ux", g.u.x.clone()), ("uy", g.u.y.clone()), ("uz", g.u.z.clone()), ("vmass", g.vmass.clone())];
    if sim.settings.physics.field.in_plane() {
        vertices.push(("az", sim.az.to_vec()));
    }
    vertices
}

/// Largest |x(t) - x(0)| of a history column, relative to |x(0)| when `relative`.
fn drift(history: &History, name: &str, relative: bool) -> f64 {
    let Some(col) = history.column(name) else { return 0.0 };
    let Some(&x0) = col.first() else { return 0.0 };
    let d = col.iter().map(|x| (x - x0).abs()).fold(0.0, f64::max);
    if relative {
        if x0 != 0.0 {
            d / x0.abs()
        } else {
            d
        }
    } else {
        d
    }
}

/// How a run ended.
pub enum Status<'a> {
    Completed,
    /// Numerical trouble stopped it (the message names step, place and quantity).
    Stopped(&'a str),
    /// A signal stopped it after a step, with a checkpoint to resume from.
    Interrupted(&'a str),
}

/// summary.json of a run.
pub fn summary(sim: &State, status: &Status) -> Value {
    let s = &sim.settings;
    let h = &sim.history;
    let mut m = Map::new();
    m.insert("scene".into(), json!(s.generator));
    m.insert("method".into(), json!(sim.backend.name()));
    m.insert("nx".into(), json!(s.nx));
    m.insert("ny".into(), json!(s.ny));
    m.insert("steps".into(), json!(sim.stats.steps));
    m.insert("t_end".into(), json!(sim.t));
    m.insert("t_end_requested".into(), json!(s.t_end));
    m.insert("wall_s".into(), json!(sim.stats.wall_s));
    m.insert("time_per_step_s".into(), json!(if sim.stats.steps > 0 { sim.stats.wall_s / sim.stats.steps as f64 } else { 0.0 }));
    m.insert("threads".into(), json!(rayon::current_num_threads()));
    match status {
        Status::Completed => {
            m.insert("status".into(), json!("completed"));
        }
        Status::Stopped(msg) => {
            m.insert("status".into(), json!("stopped"));
            m.insert("message".into(), json!(msg));
        }
        Status::Interrupted(msg) => {
            m.insert("status".into(), json!("interrupted"));
            m.insert("message".into(), json!(msg));
        }
    }
    m.insert("mass_rel".into(), json!(drift(h, "mass", true)));
    let cons = conserved_momentum(s);
    let names = ["px", "py", "pz"];
    let mom = (0..3).filter(|&d| cons[d]).map(|d| drift(h, names[d], false)).fold(0.0, f64::max);
    m.insert("momentum_abs".into(), json!(mom));
    m.insert("momentum_conserved_components".into(), json!((0..3).filter(|&d| cons[d]).map(|d| names[d]).collect::<Vec<_>>()));
    m.insert("energy_rel".into(), json!(drift(h, "e_tot", true)));
    let flux = ["flux_x", "flux_y", "flux_z"];
    let fscale = sim.flux_scale;
    let fdrift = flux.iter().map(|n| drift(h, n, false)).fold(0.0, f64::max);
    // Relative to the total absolute flux at t = 0 (the net flux may vanish, as in contact).
    m.insert("flux_rel".into(), json!(if fscale > 0.0 { fdrift / fscale } else { fdrift }));
    m.insert("divb_max".into(), json!(sim.stats.divb_max));
    m.insert("dt_min".into(), json!(if sim.stats.dt_min.is_finite() { sim.stats.dt_min } else { 0.0 }));
    m.insert("dt_max".into(), json!(sim.stats.dt_max));
    m.insert("alfven_courant_max".into(), json!(sim.stats.alfven_courant_max));
    m.insert("acoustic_courant_max".into(), json!(sim.stats.acoustic_courant_max));
    m.insert("dt_limiters".into(), json!(sim.stats.limiters));
    // A fixed step is the user's choice: above the explicit tension limit it is flagged.
    if let (Some(dt), true) = (s.method.dt, sim.stats.tension_dt_limit.is_finite()) {
        m.insert("tension_dt_limit".into(), json!(sim.stats.tension_dt_limit));
        m.insert("dt_over_tension_limit".into(), json!(dt > sim.stats.tension_dt_limit));
    }
    m.insert("poisson_solves".into(), json!(sim.poisson_solves));
    if let Some(c) = sim.pressure_solves {
        m.insert("pressure_solves".into(), json!(c.solves));
        m.insert("pressure_factorisations".into(), json!(c.factorisations));
        m.insert("pressure_iterations".into(), json!(c.iterations));
    }
    for (k, v) in sim.backend.counters() {
        m.insert(k.into(), json!(v));
    }
    let mut metrics = Map::new();
    for (k, v) in sim.scene.metrics(&sim.probe()) {
        metrics.insert(k, json!(v));
    }
    for (k, v) in sim.scene.history_metrics(h) {
        metrics.insert(k, json!(v));
    }
    m.insert("metrics".into(), Value::Object(metrics));
    Value::Object(m)
}

/// Figures of a single run, each only where it means something for the scene: the density
/// (with the particles where the back end has them; not drawn when the density is uniform
/// and there is nothing else to show), the magnetic field where the scene carries one (field
/// lines for an in-plane field, B_z where it is not zero) and the energy history, with a run
/// that stopped marked at the time it stopped. On a tube (a mesh at most 4 cells across and
/// 20 times longer) the density and field are profiles along it, not maps.
pub fn run_figures(dir: &Path, sim: &State, status: &Status) -> io::Result<()> {
    let topo = &sim.mesh.topo;
    let (thin, long) = (topo.nx().min(topo.ny()), topo.nx().max(topo.ny()));
    if thin <= 4 && long >= 20 * thin {
        profile_figures(dir, sim)?;
    } else {
        density_figure(dir, sim)?;
        field_figure(dir, sim)?;
    }
    energy_figure(dir, sim, status)
}

/// density.png and (with a field) field.png of a tube: profiles along it, each value the mean
/// over the cells across the tube.
fn profile_figures(dir: &Path, sim: &State) -> io::Result<()> {
    let topo = &sim.mesh.topo;
    let along = if topo.nx() >= topo.ny() { 0 } else { 1 };
    let (n, across) = if along == 0 { (topo.nx(), topo.ny()) } else { (topo.ny(), topo.nx()) };
    let cell = |k: usize, a: usize| if along == 0 { topo.cell(k, a) } else { topo.cell(a, k) };
    let mean = |v: &dyn Fn(usize) -> f64, k: usize| (0..across).map(|a| v(cell(k, a))).sum::<f64>() / across as f64;
    let centre = |c: usize| centroid(&sim.mesh.corners(c))[along];
    let profile = |v: &dyn Fn(usize) -> f64| (0..n).map(|k| (mean(&centre, k), mean(v, k))).collect::<Vec<_>>();
    let axis = || Axis::linear(format!("{} (code units)", ["x", "y"][along]));
    let name = format!("{} ({}), t = {:.3}", sim.settings.generator, sim.backend.name(), sim.t);
    let across_note = if across > 1 { format!(", mean over the {across} cells across") } else { String::new() };
    let rho = |c: usize| sim.grid.cmass[c] / sim.geom.volume[c];
    LinePlot::new(format!("density{across_note}: {name}"), axis(), Axis::linear("density (code units)"))
        .series(Series::new("density", profile(&rho)))
        .write(&dir.join("density"))?;
    if !sim.settings.physics.field.any() {
        return Ok(());
    }
    let b = &sim.grid.b;
    let mut plot = LinePlot::new(format!("magnetic field{across_note}: {name}"), axis(), Axis::linear("B (code units)"));
    for (label, component) in [("B_x", &b.x), ("B_y", &b.y), ("B_z", &b.z)] {
        if component.iter().any(|&v| v != 0.0) {
            plot.push(Series::new(label, profile(&|c: usize| component[c])));
        }
    }
    if plot.all_series().is_empty() {
        return Ok(());
    }
    plot.write(&dir.join("field"))
}

/// Label of both axes of a run's maps (the scenes are in code units).
const X_CODE: &str = "x (code units)";
const Y_CODE: &str = "y (code units)";

/// Shown region of a run's maps.
fn map_extent(sim: &State) -> [[f64; 2]; 2] {
    let (lo, len) = sim.mesh.domain();
    [lo, [lo[0] + len[0], lo[1] + len[1]]]
}

fn cell_quads(sim: &State) -> Vec<[[f64; 2]; 4]> {
    (0..sim.mesh.ncells()).map(|c| sim.mesh.corners(c)).collect()
}

/// density.png: the density, the particles (at most about 40000, coloured by their label)
/// and, on a Lagrangean or small mesh, the cell edges.
fn density_figure(dir: &Path, sim: &State) -> io::Result<()> {
    let nc = sim.mesh.ncells();
    let rho: Vec<f64> = (0..nc).map(|c| sim.grid.cmass[c] / sim.geom.volume[c]).collect();
    let mut points = Vec::new();
    let mut stride = 1;
    if let BackendArrays::Particles(p) = sim.backend.arrays() {
        stride = (p.x.len() / 40000).max(1);
        points = (0..p.x.len()).step_by(stride).map(|k| ((p.x[k], p.y[k]), p.label[k] as usize)).collect();
    }
    let lagrangean = sim.settings.motion == Motion::Lagrangean;
    let (lo, hi) = rho.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &r| (a.min(r), b.max(r)));
    let uniform = hi - lo <= 1e-9 * hi.abs();
    let mut labels: Vec<usize> = points.iter().map(|p| p.1).collect();
    labels.sort_unstable();
    labels.dedup();
    // Particles of one kind only would cover the density and tell nothing the map does not.
    if labels.len() < 2 {
        points.clear();
    }
    if uniform && points.is_empty() && !lagrangean {
        return Ok(());
    }
    // A uniform density is one colour (its value in the caption), not round-off stretched
    // over the whole scale.
    let scale = if uniform {
        ColorScale::new(Colormap::Sequential, "density (code units)", 0.99 * lo, 1.01 * hi)
    } else {
        ColorScale::fit(Colormap::Sequential, "density (code units)", [&rho[..]])
    };
    let mut panel = MapPanel::new(format!("density, t = {:.3}", sim.t), map_extent(sim)).cells(cell_quads(sim)).field(rho, &scale);
    if lagrangean || nc <= 2500 {
        panel = panel.mesh();
    }
    let mut figure = MapFigure::new(format!("{} ({})", sim.settings.generator, sim.backend.name()), X_CODE, Y_CODE).panel(panel);
    // The particles beside the density, not over it.
    if !points.is_empty() {
        let shown = if stride > 1 { format!(" (1 in {stride})") } else { String::new() };
        figure = figure.panel(MapPanel::new(format!("particles{shown}, t = {:.3}", sim.t), map_extent(sim)).particles(points));
        for &l in &labels {
            figure = figure.key_particles(format!("particles with label {l}"), l);
        }
    }
    figure.write(&dir.join("density"))
}

/// field.png, for a scene with a magnetic field: field lines (contours of A_z) for an
/// in-plane field and B_z where it is not zero everywhere.
fn field_figure(dir: &Path, sim: &State) -> io::Result<()> {
    let field = sim.settings.physics.field;
    if !field.any() {
        return Ok(());
    }
    let extent = map_extent(sim);
    let mut figure =
        MapFigure::new(format!("{} ({}): magnetic field, t = {:.3}", sim.settings.generator, sim.backend.name(), sim.t), X_CODE, Y_CODE);
    if field.in_plane() && sim.az.len() == sim.mesh.nvertices() {
        let lines = az_contours(sim);
        if !lines.is_empty() {
            figure = figure.panel(MapPanel::new("field lines (contours of A_z)", extent).lines(lines, 0)).key_line("field line", 0);
        }
    }
    let bz = &sim.grid.b.z;
    if bz.iter().any(|&v| v != 0.0) {
        let scale = ColorScale::fit(Colormap::Diverging, "B_z (code units)", [&bz[..]]);
        figure = figure.panel(MapPanel::new("B_z", extent).cells(cell_quads(sim)).field(bz.clone(), &scale));
    }
    if figure.panels().is_empty() {
        return Ok(());
    }
    figure.write(&dir.join("field"))
}

/// Twenty contours of the vertex potential A_z over the logical vertices (a periodic axis
/// repeats its first vertex at the end), placed by the mesh's own map (Eq. 6).
fn az_contours(sim: &State) -> Vec<Vec<(f64, f64)>> {
    let topo = &sim.mesh.topo;
    let (nx, ny) = (topo.nx(), topo.ny());
    let mut values = Vec::with_capacity((nx + 1) * (ny + 1));
    for j in 0..=ny {
        for i in 0..=nx {
            let (Some((wi, _)), Some((wj, _))) = (topo.axes[0].wrap_vertex(i as isize), topo.axes[1].wrap_vertex(j as isize)) else {
                return Vec::new();
            };
            values.push(sim.az[topo.vertex(wi, wj)]);
        }
    }
    let (lo, hi) = values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    if !(hi > lo) {
        return Vec::new();
    }
    figures::contour_lines(nx + 1, ny + 1, &values, &figures::levels(lo, hi, 20), |i, j| {
        let p = sim.mesh.position(i, j);
        (p[0], p[1])
    })
}

/// energy.png: the change of each energy the scene has since t = 0, and where the run
/// stopped.
fn energy_figure(dir: &Path, sim: &State, status: &Status) -> io::Result<()> {
    let h = &sim.history;
    let t = h.column("t").unwrap_or_default();
    let physics = &sim.settings.physics;
    let mut plot = LinePlot::new("energy change since t = 0", Axis::linear("t (code units)"), Axis::linear("E(t) - E(0) (code units)"));
    let names = [
        ("e_kin", "kinetic", true),
        ("e_int", "internal", true),
        ("e_mag", "magnetic", physics.field.any()),
        ("e_pot", "potential (gravity)", physics.gravity.is_some()),
        ("e_tot", "total", true),
    ];
    for (column, name, present) in names {
        let Some(v) = h.column(column).filter(|_| present) else { continue };
        let v0 = v.first().copied().unwrap_or(0.0);
        plot.push(Series::new(name, t.iter().zip(&v).map(|(&a, &b)| (a, b - v0)).collect()));
    }
    if let Status::Stopped(_) = status {
        plot.push(Series::stopped(format!("run stopped at t = {:.4}", sim.t), vec![sim.t]).color(3));
    }
    plot.write(&dir.join("energy"))
}
