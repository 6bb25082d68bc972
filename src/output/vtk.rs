//! VTK output beside the .npy snapshots (issue 13 item 5), written with `vtkio` in VTK's XML
//! formats so that a run directory opens in ParaView or VisIt as it is: per snapshot
//! `grid.vts` (a structured grid of the mesh as it is, moved where the mesh moves, with the
//! cell fields as cell data and the vertex fields as point data) and, for a particle back end,
//! `particles.vtp` (poly data, one vertex per particle); `grid.pvd` and `particles.pvd` list
//! the snapshots as time series. Arrays are Float64, so their values equal the .npy ones.

use crate::backend::BackendArrays;
use crate::output::atomic::{write_atomic, write_with};
use crate::output::run::{cell_arrays, vertex_arrays};
use crate::simulation::State;
use std::io;
use std::path::Path;
use vtkio::model::{
    Attribute, Attributes, ByteOrder, DataArray, DataSet, Extent, Piece, PolyDataPiece, StructuredGridPiece, Version, VertexNumbers, Vtk,
};

/// For each point of the structured grid ((nx + 1) x (ny + 1) x 2, x fastest) the mesh vertex
/// it shows: a periodic axis repeats its first vertex at the far side, and the two layers in z
/// show the same vertices.
pub fn grid_points(sim: &State) -> Vec<usize> {
    let topo = &sim.mesh.topo;
    let (nx, ny) = (topo.nx(), topo.ny());
    let mut out = Vec::with_capacity(2 * (nx + 1) * (ny + 1));
    for j in (0..=ny).chain(0..=ny) {
        for i in 0..=nx {
            let wi = topo.axes[0].wrap_vertex(i as isize).map_or(i, |w| w.0);
            let wj = topo.axes[1].wrap_vertex(j as isize).map_or(j, |w| w.0);
            out.push(topo.vertex(wi, wj));
        }
    }
    out
}

fn scalars(name: &str, data: Vec<f64>) -> Attribute {
    Attribute::DataArray(DataArray::scalars(name, 1).with_data(data))
}

fn vectors(name: &str, [x, y, z]: [&[f64]; 3], at: &dyn Fn(usize) -> usize, n: usize) -> Attribute {
    let v: Vec<f64> = (0..n).flat_map(|k| [x[at(k)], y[at(k)], z[at(k)]]).collect();
    Attribute::DataArray(DataArray::vectors(name).with_data(v))
}

fn vtk(title: String, data: DataSet) -> Vtk {
    Vtk { version: Version::new(), byte_order: ByteOrder::LittleEndian, title, file_path: None, data }
}

fn export(path: &Path, file: Vtk) -> io::Result<()> {
    write_with(path, |tmp| file.export(tmp).map_err(|e| io::Error::other(format!("{}: {e:?}", path.display()))))
}

/// `grid.vts` of a snapshot: the mesh as it is (Eq. 6's bilinear map of the logical vertices),
/// the cell fields as cell data and the vertex fields as point data, with the vectors
/// `velocity` (vertices) and `B` (cells, with a field). The grid is one cell thick in z (from
/// 0 to the shortest cell edge): a flat grid reads back from `vtkio` 0.7.0-rc2 with no cells,
/// since its `Extent::num_cells` multiplies by n_z - 1 = 0.
pub fn write_grid(dir: &Path, sim: &State) -> io::Result<()> {
    let topo = &sim.mesh.topo;
    let (nx, ny) = (topo.nx(), topo.ny());
    let thickness = sim.geom.spacing.iter().copied().fold(f64::INFINITY, f64::min);
    let points: Vec<f64> = [0.0, thickness]
        .iter()
        .flat_map(|&z| (0..=ny).flat_map(move |j| (0..=nx).map(move |i| (i, j, z))))
        .flat_map(|(i, j, z)| {
            let p = sim.mesh.position(i as f64, j as f64);
            [p[0], p[1], z]
        })
        .collect();
    let at = grid_points(sim);
    let mut point = vec![vectors("velocity", [&sim.grid.u.x, &sim.grid.u.y, &sim.grid.u.z], &|k| at[k], at.len())];
    point.extend(vertex_arrays(sim).into_iter().map(|(name, v)| scalars(name, at.iter().map(|&k| v[k]).collect())));
    let mut cell: Vec<Attribute> = Vec::new();
    if sim.settings.physics.field.any() {
        let b = &sim.grid.b;
        cell.push(vectors("B", [&b.x, &b.y, &b.z], &|c| c, sim.mesh.ncells()));
    }
    cell.extend(cell_arrays(sim).into_iter().map(|(name, v)| scalars(name, v)));
    let extent = Extent::Ranges([0..=nx as i32, 0..=ny as i32, 0..=1]);
    let piece = StructuredGridPiece { extent: extent.clone(), points: points.into(), data: Attributes { point, cell } };
    let data = DataSet::StructuredGrid { extent, meta: None, pieces: vec![Piece::Inline(Box::new(piece))] };
    export(&dir.join("grid.vts"), vtk(format!("{} ({}), t = {}", sim.settings.generator, sim.backend.name(), sim.t), data))
}

/// `particles.vtp` of a snapshot, for a particle back end: one vertex per particle, every
/// particle array (the .npy `particle_*` names without the prefix) as point data.
pub fn write_particles(dir: &Path, sim: &State) -> io::Result<()> {
    let BackendArrays::Particles(p) = sim.backend.arrays() else { return Ok(()) };
    let n = p.x.len();
    let points: Vec<f64> = (0..n).flat_map(|k| [p.x[k], p.y[k], 0.0]).collect();
    let point = p.columns().into_iter().map(|(name, v)| scalars(name.trim_start_matches("particle_"), v)).collect();
    let verts = VertexNumbers::XML { connectivity: (0..n as u64).collect(), offsets: (1..=n as u64).collect() };
    let piece =
        PolyDataPiece { points: points.into(), verts: Some(verts), data: Attributes { point, cell: Vec::new() }, ..Default::default() };
    let data = DataSet::PolyData { meta: None, pieces: vec![Piece::Inline(Box::new(piece))] };
    export(&dir.join("particles.vtp"), vtk(format!("particles, t = {}", sim.t), data))
}

/// `grid.pvd` (and `particles.pvd` with particles): the snapshots so far as a ParaView time
/// series, `snapshots` = (time, directory relative to the run directory).
pub fn write_series(run: &Path, snapshots: &[(f64, String)], particles: bool) -> io::Result<()> {
    let mut files = vec![("grid.pvd", "grid.vts")];
    if particles {
        files.push(("particles.pvd", "particles.vtp"));
    }
    for (pvd, file) in files {
        let mut text = String::from(
            "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  <Collection>\n",
        );
        for (t, dir) in snapshots {
            text.push_str(&format!("    <DataSet timestep=\"{t:e}\" group=\"\" part=\"0\" file=\"{dir}/{file}\"/>\n"));
        }
        text.push_str("  </Collection>\n</VTKFile>\n");
        write_atomic(&run.join(pvd), text.as_bytes())?;
    }
    Ok(())
}
