//! The data of the eddy's maps, reduced from the main runs' snapshots in the run part: field
//! lines (contours of A_z), streamlines (contours of psi), vorticity per cell, the particles
//! that started inside the eddy. The moving run is shifted back by U t into the eddy's frame
//! (streamlines excepted: they are those of the velocity as computed).

use super::plan::{FIELD_LINES, MAX_PARTICLES, SNAPSHOTS};
use super::run::snap;
use crate::frames::{shift_rows, Layout};
use crate::study::{Run, Snapshot, StudyError};
use flipmhd::mesh::Geometry;
use flipmhd::output::figures;
use flipmhd::projection::Projection;
use flipmhd::state::Vec3Field;
use serde::{Deserialize, Serialize};

pub type Polyline = Vec<(f64, f64)>;

/// A panel of lines at time t on its mesh.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LinePanel {
    pub t: f64,
    pub layout: Layout,
    pub lines: Vec<Polyline>,
}

/// A panel of cell values (row-major, shifted into the eddy's frame).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FieldPanel {
    pub t: f64,
    pub layout: Layout,
    pub values: Vec<f64>,
}

/// A panel of particles: every `stride`-th of those that started inside the eddy.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ParticlePanel {
    pub t: f64,
    pub layout: Layout,
    pub points: Vec<(f64, f64)>,
    pub stride: usize,
}

/// The maps of the main case; each pair is (stationary, moving), None where a run stopped.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Maps {
    /// The layout of FLIP's stationary run (for the panels of runs that stopped).
    pub layout: Layout,
    pub flip_field_lines_half: [Option<LinePanel>; 2],
    pub flip_field_lines: [Option<LinePanel>; 2],
    pub ppm_field_lines: [Option<LinePanel>; 2],
    pub flip_streamlines: [Option<LinePanel>; 2],
    pub flip_vorticity: [Option<FieldPanel>; 2],
    pub ppm_vorticity: [Option<FieldPanel>; 2],
    pub flip_particles: [Option<ParticlePanel>; 2],
    /// Most particles that started inside the eddy in a panel.
    pub particles_inside: usize,
}

/// The maps of the main runs FLIP stationary, FLIP moving, PPM stationary, PPM moving.
pub fn maps(runs: [Option<&Run>; 4], times: &[f64], u: f64) -> Result<Maps, StudyError> {
    let [Some(flip_s), flip_m, ppm_s, ppm_m] = runs else {
        return Err(StudyError::Trouble(flipmhd::error::Trouble::new(
            flipmhd::error::Place::Solver("eddy maps"),
            "FLIP stationary run",
            f64::NAN,
            "missing:",
        )));
    };
    let t_end = flip_s.settings.t_end;
    let half = times[SNAPSHOTS / 2];
    let layout = flip_s.snapshots.first().map(|s| Layout::of(&s.mesh)).unwrap_or_else(|| Layout::of(&flip_s.settings.mesh()));
    let initial_az = snap(flip_s, 0.0).map(|s| s.az.clone()).unwrap_or_default();
    let (a_lo, a_hi) = initial_az.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    let levels = figures::levels(a_lo, a_hi, FIELD_LINES);
    let at = |r: Option<&Run>, t: f64| r.and_then(|r| snap(r, t).cloned());
    let flip_half = [at(Some(flip_s), half), at(flip_m, half)];
    let flip_end = [at(Some(flip_s), t_end), at(flip_m, t_end)];
    let ppm_end = [at(ppm_s, t_end), at(ppm_m, t_end)];
    let field_lines = |s: &[Option<Snapshot>; 2]| [0, 1].map(|frame| s[frame].as_ref().map(|s| field_line_panel(s, frame, u, &levels)));
    let vorticity = |s: &[Option<Snapshot>; 2]| [0, 1].map(|frame| s[frame].as_ref().map(|s| vorticity_panel(s, frame, u)));
    let streamlines = [0, 1].map(|frame| flip_end[frame].as_ref().map(streamline_panel));
    let flip_particles = [0, 1].map(|frame| flip_end[frame].as_ref().and_then(|s| particle_panel(s, frame, u)));
    let particles_inside = flip_particles.iter().flatten().map(|p| p.1).max().unwrap_or(0);
    Ok(Maps {
        layout,
        flip_field_lines_half: field_lines(&flip_half),
        flip_field_lines: field_lines(&flip_end),
        ppm_field_lines: field_lines(&ppm_end),
        flip_streamlines: {
            let [a, b] = streamlines;
            [a.transpose()?, b.transpose()?]
        },
        flip_vorticity: vorticity(&flip_end),
        ppm_vorticity: vorticity(&ppm_end),
        flip_particles: flip_particles.map(|p| p.map(|p| p.0)),
        particles_inside,
    })
}

/// Contours of a vertex field (`nx + 1` columns, `ny` rows periodic in y), closed across the seam.
fn vertex_contours(l: &Layout, values: &[f64], levels: &[f64]) -> Vec<Polyline> {
    let cols = l.nx + 1;
    let mut v = values.to_vec();
    v.extend_from_slice(&values[..cols]);
    figures::contour_lines(cols, l.ny + 1, &v, levels, |i, j| (l.lo[0] + i * l.d[0], l.lo[1] + j * l.d[1]))
}

/// Field lines (contours of A_z), the moving run shifted back into the eddy's frame.
fn field_line_panel(s: &Snapshot, frame: usize, u: f64, levels: &[f64]) -> LinePanel {
    let l = Layout::of(&s.mesh);
    let az = if frame == 1 { shift_rows(&s.az, l.nx + 1, l.ny, l.frame_rows(u, s.t)) } else { s.az.clone() };
    LinePanel { t: s.t, layout: l, lines: vertex_contours(&l, &az, levels) }
}

/// Streamlines (20 contours of psi) of the velocity as computed.
fn streamline_panel(s: &Snapshot) -> Result<LinePanel, StudyError> {
    let l = Layout::of(&s.mesh);
    let psi = stream_function(s)?;
    let (lo, hi) = psi.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| (a.min(v), b.max(v)));
    Ok(LinePanel { t: s.t, layout: l, lines: vertex_contours(&l, &psi, &figures::levels(lo, hi, 20)) })
}

/// The vorticity, the moving run shifted back into the eddy's frame.
fn vorticity_panel(s: &Snapshot, frame: usize, u: f64) -> FieldPanel {
    let l = Layout::of(&s.mesh);
    let values = if frame == 1 { shift_rows(&s.vorticity, l.nx, l.ny, l.frame_rows(u, s.t)) } else { s.vorticity.clone() };
    FieldPanel { t: s.t, layout: l, values }
}

/// The particles that started inside the eddy (every stride-th, in particle order, at most
/// MAX_PARTICLES), shifted into the eddy's frame; and how many there are.
fn particle_panel(s: &Snapshot, frame: usize, u: f64) -> Option<(ParticlePanel, usize)> {
    let p = s.particles.as_ref()?;
    let l = Layout::of(&s.mesh);
    let shift = if frame == 1 { u * s.t } else { 0.0 };
    let inside: Vec<(f64, f64)> = (0..p.x.len()).filter(|&k| p.label[k] == 1).map(|k| (p.x[k], l.wrap_y(p.y[k] - shift))).collect();
    let count = inside.len();
    let stride = count.div_ceil(MAX_PARTICLES).max(1);
    Some((ParticlePanel { t: s.t, layout: l, points: inside.into_iter().step_by(stride).collect(), stride }, count))
}

/// The stream function psi at vertices, u = (dpsi/dy, -dpsi/dx) in the least-squares sense,
/// from the cell averages of the vertex velocities.
fn stream_function(snap: &Snapshot) -> Result<Vec<f64>, StudyError> {
    let mesh = &snap.mesh;
    let geom = Geometry::new(mesh);
    let nc = mesh.ncells();
    let mut cell = Vec3Field::zeros(nc);
    for c in 0..nc {
        let vs = mesh.topo.cell_vertices[c];
        cell.x[c] = vs.iter().map(|&v| snap.u[0][v]).sum::<f64>() / 4.0;
        cell.y[c] = vs.iter().map(|&v| snap.u[1][v]).sum::<f64>() / 4.0;
    }
    let mut projection = Projection::new(mesh, &geom, [false, false], true).map_err(|_| {
        let place = flipmhd::error::Place::Solver("stream function");
        StudyError::Trouble(flipmhd::error::Trouble::new(place, "potential operator", f64::NAN, "not positive definite:"))
    })?;
    let mut psi = vec![0.0; mesh.nvertices()];
    projection.vector_potential(mesh, &geom, &cell, &mut psi);
    Ok(psi)
}
