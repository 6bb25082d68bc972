//! Conservative remap of cell and vertex quantities from the moved (Lagrangean) mesh back to
//! the Eulerian mesh by fluxes through the regions the mesh faces sweep, with
//! piecewise-parabolic reconstruction (CW84, see [`crate::reconstruct`]).
//!
//! # Dimensional splitting
//! One call makes two sweeps whose order alternates between calls (x then y, then y then x).
//! The vertices move from their moved positions (x_L, y_L) to the Eulerian ones (x_E, y_E)
//! one coordinate per sweep: an x-first call goes through (x_E, y_L), a y-first call through
//! (x_L, y_E). Only the intermediate mesh has to be valid, so the target need not be
//! rectilinear, but the faces across the sweep are then tilted by more than the Lagrangean
//! distortion (see below).
//!
//! # Cell quantities
//! In a sweep along axis a, a cell line is the row of cells along a; the faces between its
//! cells are the "along" faces; the faces between neighbouring lines are the "across" faces.
//! Every face sweeps the signed area of the quadrilateral between its old and new positions;
//! by the shoelace formula the four swept areas of a cell add up exactly to the change of its
//! area, so the volume fluxes are exactly consistent with the two meshes.
//! - Along faces: each quantity is divided by the cell volumes into a density, reconstructed
//!   along the line in the volume coordinate (cell widths are the cell volumes), and the
//!   flux is the integral of the upwind parabolas over the swept volume: the swept area times
//!   the mean of the donor's parabola over the swept fraction, continued into further cells
//!   if a face sweeps more than its donor (Courant numbers above one stay conservative).
//! - Across faces (the constant-y lines in an x-sweep, which the Lagrangean distortion
//!   tilts slightly): swept area times the donor (upwind) cell's average density.
//!
//! Walls carry no flux (wall vertices slide along the wall: their coordinate normal to it is
//! that of the wall in both meshes) and reflect the reconstruction: ghost cells mirror the
//! cells, with the sign changed for the component of a vector normal to the wall
//! ([`Parity::Component`]). Periodic lines wrap; corner coordinates carry the period shifts
//! of the topology, and each face's swept area is computed once, so whatever one cell gains
//! its neighbour loses to the last bit.
//!
//! # Vertex momentum on the dual mesh
//! The dual cell of a vertex spans the quarters of its (up to four) cells, so its mass is the
//! quarter-sum of their masses. The dual mass fluxes are built from the cell mass fluxes of
//! the same sweep by a half-index shift: the flux between vertices k and k+1 of vertex line l
//! is the mean of the four cell-mass fluxes through the along faces k and k+1 of the cell
//! lines l-1 and l (the two faces bounding the cells the dual face crosses); the flux between
//! vertex lines l-1 and l is the mean of the across fluxes through the faces above and below
//! the two cells the dual face crosses. Fluxes beyond walls count as zero. The dual masses
//! then change exactly as the quarter-sums of the cell masses do, so vertex masses that were
//! quarter-sums of the cell masses stay so. Momentum moves with the dual mass flux: along the
//! line, times the velocity's parabola reconstructed in the dual mass coordinate (widths are
//! the vertex masses) and averaged over the swept mass fraction of the donor vertex; across,
//! times the donor vertex's velocity. A uniform velocity is therefore preserved exactly. At
//! walls the velocity component normal to the wall (every component at a no-slip wall) is
//! mirrored with opposite sign.
//!
//! Nothing is clipped or corrected afterwards: the kinetic energy the remap dissipates is the
//! difference of sum(p^2 / 2m) before and after the call, and wall vertices may receive
//! momentum normal to the wall, which the caller's boundary constraint removes.
//!
//! Every line and every mesh entity is computed independently (rayon over lines and cells),
//! so results do not depend on the number of threads.

use crate::reconstruct::{End, Parabolas, Reconstruction};
use flipmhd::mesh::{area, Axis, Mesh, Side, Topology};
use rayon::prelude::*;
use std::sync::Arc;

/// Reconstruction options for the two kinds of remapped quantity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RemapOptions {
    /// Cell densities (mass, internal energy, magnetic field, ...).
    pub cells: Reconstruction,
    /// Vertex velocity in the dual mass coordinate.
    pub velocity: Reconstruction,
}

/// How a cell quantity reflects at a wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Parity {
    /// Scalar: ghost cells mirror the cells next to the wall.
    Scalar,
    /// Component `d` of a vector: mirrored with opposite sign across walls normal to axis `d`.
    Component(usize),
}

/// A cell-integrated quantity to remap: on entry its integrals over the cells of the moved
/// mesh, on return over the cells of the target mesh.
#[derive(Debug)]
pub struct CellField<'a> {
    pub integral: &'a mut [f64],
    pub parity: Parity,
}

/// Vertex coordinates of one stage of the remap, `[x, y]`.
type Coords<'a> = [&'a [f64]; 2];

/// Preallocated conservative remap between two meshes of one topology.
///
/// The cell quantities of a sweep (mass first, then the caller's fields) share the widths
/// (cell volumes) and the swept volumes, and the three momentum components share theirs
/// (vertex masses, dual mass fluxes): each line's width-only reconstruction factors are
/// computed once per sweep and reused by all of them.
#[derive(Debug)]
pub struct Remap {
    topo: Arc<Topology>,
    options: RemapOptions,
    first_axis: usize,
    /// Cell volumes at the start of the current sweep.
    volume: Vec<f64>,
    /// Densities of the cell quantities being swept, mass first: quantity q at q * ncells.
    density: Vec<f64>,
    /// Volume each cell gains through its low along face (per cell line, faces 0..=n).
    swept_along: Vec<f64>,
    /// Volume each cell gains through its low across face.
    swept_across: Vec<f64>,
    /// Transfers of the cell quantities through the along faces, line by line: face k of
    /// line l for quantity q at (l * quantities + q) * faces + k.
    cell_along: Vec<f64>,
    /// Transfers of the cell quantities through the low across faces: quantity q at q * ncells.
    cell_across: Vec<f64>,
    /// Dual mass each vertex gains through its low along dual face (per vertex line).
    dual_mass_along: Vec<f64>,
    /// Dual mass each vertex gains through its low across dual face.
    dual_mass_across: Vec<f64>,
    /// The three velocity components: component d at d * nvertices.
    velocity: Vec<f64>,
    /// Momentum transfers through the along dual faces, laid out as `cell_along`.
    momentum_along: Vec<f64>,
    /// Momentum transfers through the low across dual faces: component d at d * nvertices.
    momentum_across: Vec<f64>,
    rows: Vec<Parabolas>,
}

impl Remap {
    pub fn new(topo: Arc<Topology>, options: RemapOptions) -> Remap {
        let (nx, ny) = (topo.nx(), topo.ny());
        let (nvx, nvy) = (topo.axes[0].vertices(), topo.axes[1].vertices());
        let (ncells, nvertices) = (topo.ncells(), topo.nvertices());
        let dual_faces = (nvy * (nvx + 1)).max(nvx * (nvy + 1));
        let longest = nvx.max(nvy);
        Remap {
            topo,
            options,
            first_axis: 0,
            volume: vec![0.0; ncells],
            density: Vec::new(),
            swept_along: vec![0.0; (ny * (nx + 1)).max(nx * (ny + 1))],
            swept_across: vec![0.0; ncells],
            cell_along: Vec::new(),
            cell_across: Vec::new(),
            dual_mass_along: vec![0.0; dual_faces],
            dual_mass_across: vec![0.0; nvertices],
            velocity: vec![0.0; 3 * nvertices],
            momentum_along: vec![0.0; 3 * dual_faces],
            momentum_across: vec![0.0; 3 * nvertices],
            rows: (0..longest).map(|_| Parabolas::with_capacity(longest)).collect(),
        }
    }

    /// Room for `quantities` cell quantities (mass included): allocated by the first remap,
    /// or when a call brings more fields than any before.
    fn reserve_cell_quantities(&mut self, quantities: usize) {
        let cells = self.topo.ncells();
        let faces = self.swept_along.len();
        if self.density.len() < quantities * cells {
            self.density.resize(quantities * cells, 0.0);
            self.cell_across.resize(quantities * cells, 0.0);
            self.cell_along.resize(quantities * faces, 0.0);
        }
    }

    pub fn options(&self) -> RemapOptions {
        self.options
    }

    /// Axis (0 = x, 1 = y) the next call sweeps first.
    pub fn first_axis(&self) -> usize {
        self.first_axis
    }

    /// Continue the alternation from a checkpoint: the next remap sweeps `axis` (0 or 1) first.
    pub fn set_first_axis(&mut self, axis: usize) {
        assert!(axis < 2, "axis {axis}");
        self.first_axis = axis;
    }

    /// Remap from mesh `from` (the moved mesh) to mesh `to` (the Eulerian mesh): cell masses
    /// `mass` and the other cell integrals `cells`, vertex masses and the three components of
    /// vertex momentum, all in place. The vertex masses are updated with the dual mass fluxes;
    /// if they are the quarter-sums of the cell masses on entry, they are on return.
    ///
    /// Both meshes must have this topology, their wall vertices must lie on the walls, and
    /// the intermediate mesh (one coordinate from each) must have positive cell volumes; a
    /// vertex must not be wrapped across a periodic seam between the two meshes.
    pub fn remap(
        &mut self,
        from: &Mesh,
        to: &Mesh,
        mass: &mut [f64],
        cells: &mut [CellField<'_>],
        vertex_mass: &mut [f64],
        mut momentum: [&mut [f64]; 3],
    ) {
        self.check_sizes(from, to, mass, cells, vertex_mass, &momentum);
        let first = self.first_axis;
        let second = 1 - first;
        let old: Coords = [&from.x, &from.y];
        let target: Coords = [&to.x, &to.y];
        let mut middle = old;
        middle[first] = target[first];
        self.sweep(first, old, middle, mass, cells, vertex_mass, &mut momentum);
        self.sweep(second, middle, target, mass, cells, vertex_mass, &mut momentum);
        self.first_axis = second;
    }

    fn check_sizes(&self, from: &Mesh, to: &Mesh, mass: &[f64], cells: &[CellField<'_>], vertex_mass: &[f64], momentum: &[&mut [f64]; 3]) {
        for mesh in [from, to] {
            assert!(mesh.topo.axes == self.topo.axes && mesh.topo.boundaries == self.topo.boundaries, "mesh topology");
        }
        let (ncells, nvertices) = (self.topo.ncells(), self.topo.nvertices());
        assert_eq!(mass.len(), ncells);
        assert!(cells.iter().all(|f| f.integral.len() == ncells), "cell field length");
        assert_eq!(vertex_mass.len(), nvertices);
        assert!(momentum.iter().all(|p| p.len() == nvertices), "momentum length");
    }

    /// One sweep along `axis`: every vertex moves from `old` to `new` in that coordinate only.
    #[allow(clippy::too_many_arguments)]
    fn sweep(
        &mut self,
        axis: usize,
        old: Coords,
        new: Coords,
        mass: &mut [f64],
        cells: &mut [CellField<'_>],
        vertex_mass: &mut [f64],
        momentum: &mut [&mut [f64]; 3],
    ) {
        let quantities = 1 + cells.len();
        self.reserve_cell_quantities(quantities);
        let topo = &*self.topo;
        let sweep = Sweep::new(topo, axis);
        let (ncells, nvertices) = (topo.ncells(), topo.nvertices());
        let cell_faces = sweep.cells.lines * sweep.cells.faces();
        let dual_faces = sweep.vertices.lines * sweep.vertices.faces();
        cell_volumes(topo, old, &mut self.volume);
        swept_volumes(topo, &sweep, old, new, &mut self.swept_along[..cell_faces], &mut self.swept_across);

        // Cell quantities: mass, then the fields.
        let density = &mut self.density[..quantities * ncells];
        specific(mass, &self.volume, &mut density[..ncells]);
        for (field, d) in cells.iter().zip(density[ncells..].chunks_mut(ncells)) {
            specific(field.integral, &self.volume, d);
        }
        let parity = |q: usize| if q == 0 { Parity::Scalar } else { cells[q - 1].parity };
        let cell_lines = Along { lines: &sweep.cells, quantities };
        let (cell_along, cell_across) = (&mut self.cell_along[..quantities * cell_faces], &mut self.cell_across[..quantities * ncells]);
        let ends = |q: usize| sweep.cell_ends(parity(q));
        let options = self.options.cells;
        let swept = &self.swept_along[..cell_faces];
        line_transfers(&mut self.rows, cell_lines, (&self.volume, &*density), ends, options, swept, cell_along);
        for (q, across) in cell_across.chunks_mut(ncells).enumerate() {
            donor_transfers(&sweep.cells, &density[q * ncells..(q + 1) * ncells], &self.swept_across, across);
        }
        let cell_along = &*cell_along;
        apply_transfers(cell_lines.of(0, cell_along), &cell_across[..ncells], mass);
        for (q, field) in cells.iter_mut().enumerate() {
            let across = &cell_across[(q + 1) * ncells..(q + 2) * ncells];
            apply_transfers(cell_lines.of(q + 1, cell_along), across, field.integral);
        }

        // Dual masses and momentum.
        let (dual_along, dual_across) = (&mut self.dual_mass_along[..dual_faces], &mut self.dual_mass_across);
        dual_mass_along(&sweep, cell_lines.of(0, cell_along), dual_along);
        dual_mass_across(&sweep, &cell_across[..ncells], dual_across);
        let velocity = &mut self.velocity;
        for (p, u) in momentum.iter().zip(velocity.chunks_mut(nvertices)) {
            specific(p, vertex_mass, u);
        }
        let vertex_lines = Along { lines: &sweep.vertices, quantities: 3 };
        let (momentum_along, momentum_across) = (&mut self.momentum_along[..3 * dual_faces], &mut self.momentum_across);
        let ends = |component: usize| sweep.velocity_ends(component);
        let options = self.options.velocity;
        line_transfers(&mut self.rows, vertex_lines, (&*vertex_mass, &velocity[..]), ends, options, dual_along, momentum_along);
        for (d, p) in momentum.iter_mut().enumerate() {
            let (u, across) = (&velocity[d * nvertices..(d + 1) * nvertices], &mut momentum_across[d * nvertices..(d + 1) * nvertices]);
            donor_transfers(&sweep.vertices, u, dual_across, across);
            apply_transfers(vertex_lines.of(d, momentum_along), across, p);
        }
        apply_transfers(Along { lines: &sweep.vertices, quantities: 1 }.of(0, dual_along), dual_across, vertex_mass);
    }
}

/// Index arithmetic of one family of mesh entities (cells or vertices) in a sweep: entity
/// `k` along the sweep axis in line `l` across it.
#[derive(Clone, Copy, Debug)]
struct Lines {
    axis: usize,
    /// Entities along a line.
    along: usize,
    /// Number of lines.
    lines: usize,
    /// Whether the lines wrap around across the sweep.
    periodic_across: bool,
    /// Row length of the stored (x-major) layout.
    stride: usize,
}

impl Lines {
    /// Faces per line: the low face of every entity plus the high face of the last one.
    fn faces(&self) -> usize {
        self.along + 1
    }

    #[inline]
    fn index(&self, k: usize, l: usize) -> usize {
        if self.axis == 0 {
            k + self.stride * l
        } else {
            l + self.stride * k
        }
    }

    /// Neighbour of entity (k, l) in the previous line; `None` at a wall.
    #[inline]
    fn below(&self, k: usize, l: usize) -> Option<usize> {
        match (l, self.periodic_across) {
            (0, false) => None,
            (0, true) => Some(self.index(k, self.lines - 1)),
            _ => Some(self.index(k, l - 1)),
        }
    }

    /// Neighbour of entity (k, l) in the next line; `None` at a wall.
    #[inline]
    fn above(&self, k: usize, l: usize) -> Option<usize> {
        if l + 1 < self.lines {
            Some(self.index(k, l + 1))
        } else if self.periodic_across {
            Some(self.index(k, 0))
        } else {
            None
        }
    }

    /// `f(i, k, l, &mut out[i])` for every entity i = (k, l), in parallel over the rows of the
    /// stored layout (no index division per entity).
    #[inline]
    fn for_each(&self, out: &mut [f64], f: impl Fn(usize, usize, usize, &mut f64) + Sync) {
        let stride = self.stride;
        out.par_chunks_mut(stride).enumerate().for_each(|(r, row)| {
            for (a, o) in row.iter_mut().enumerate() {
                let (k, l) = if self.axis == 0 { (a, r) } else { (r, a) };
                f(r * stride + a, k, l, o);
            }
        });
    }
}

/// The geometry of one sweep along `axis`.
#[derive(Clone, Copy, Debug)]
struct Sweep {
    axis: usize,
    along: Axis,
    across: Axis,
    sides: [Side; 2],
    cells: Lines,
    vertices: Lines,
}

impl Sweep {
    fn new(topo: &Topology, axis: usize) -> Sweep {
        let (along, across) = (topo.axes[axis], topo.axes[1 - axis]);
        let lines = |along: usize, lines: usize, stride: usize| Lines { axis, along, lines, periodic_across: across.periodic, stride };
        Sweep {
            axis,
            along,
            across,
            sides: topo.boundaries.side(axis),
            cells: lines(along.cells, across.cells, topo.nx()),
            vertices: lines(along.vertices(), across.vertices(), topo.axes[0].vertices()),
        }
    }

    /// Row ends for a cell quantity of parity `parity`.
    fn cell_ends(&self, parity: Parity) -> [End; 2] {
        let odd = parity == Parity::Component(self.axis);
        self.sides.map(|side| end(side, odd))
    }

    /// Row ends for velocity component `component`: odd across a wall normal to it, and for
    /// every component at a no-slip wall.
    fn velocity_ends(&self, component: usize) -> [End; 2] {
        self.sides.map(|side| end(side, component == self.axis || side == Side::Noslip))
    }
}

fn end(side: Side, odd: bool) -> End {
    match side {
        Side::Periodic => End::Periodic,
        _ if odd => End::MirrorOdd,
        _ => End::Mirror,
    }
}

/// Corner coordinates of cell `c` at one stage, period shifts applied.
#[inline]
fn corners(topo: &Topology, xy: Coords, c: usize) -> [[f64; 2]; 4] {
    let vs = &topo.cell_vertices[c];
    let shift = &topo.cell_shift[c];
    std::array::from_fn(|k| [xy[0][vs[k]] + shift[k][0], xy[1][vs[k]] + shift[k][1]])
}

fn cell_volumes(topo: &Topology, xy: Coords, volume: &mut [f64]) {
    volume.par_iter_mut().enumerate().for_each(|(c, v)| *v = area(&corners(topo, xy, c)));
}

/// Volume cell `c` gains while its low face normal to axis `normal` moves from `old` to
/// `new`: the signed area of the quadrilateral the edge sweeps, ordered so that the four
/// edges of a cell add up to the change of its shoelace area.
#[inline]
fn low_face_gain(topo: &Topology, old: Coords, new: Coords, c: usize, normal: usize) -> f64 {
    let (p, q) = if normal == 0 { (3, 0) } else { (0, 1) };
    let (a, b) = (corners(topo, old, c), corners(topo, new, c));
    area(&[a[p], b[p], b[q], a[q]])
}

/// Swept volumes of all along faces (per cell line, zero at walls, the periodic seam twice)
/// and of the low across face of every cell.
fn swept_volumes(topo: &Topology, sweep: &Sweep, old: Coords, new: Coords, along: &mut [f64], across: &mut [f64]) {
    let lines = sweep.cells;
    let n = lines.along;
    along.par_chunks_mut(lines.faces()).enumerate().for_each(|(r, gains)| {
        for (k, gain) in gains.iter_mut().enumerate() {
            let wall = !sweep.along.periodic && (k == 0 || k == n);
            *gain = if wall { 0.0 } else { low_face_gain(topo, old, new, lines.index(k % n, r), sweep.axis) };
        }
    });
    lines.for_each(across, |c, k, l, gain| {
        *gain = match lines.below(k, l) {
            Some(_) => low_face_gain(topo, old, new, c, 1 - sweep.axis),
            None => 0.0,
        };
    });
}

/// `amount / measure` entity by entity (a density per volume, or a velocity per mass; zero
/// where the measure vanishes).
fn specific(amount: &[f64], measure: &[f64], out: &mut [f64]) {
    out.par_iter_mut().zip(amount).zip(measure).for_each(|((o, &a), &m)| *o = if m != 0.0 { a / m } else { 0.0 });
}

/// The along-face transfers of `quantities` quantities on one family of lines, stored line by
/// line (face k of line l for quantity q at (l * quantities + q) * faces + k).
#[derive(Clone, Copy)]
struct Along<'a> {
    lines: &'a Lines,
    quantities: usize,
}

impl<'a> Along<'a> {
    /// The transfers of quantity `q` in `data`.
    fn of<'d>(self, q: usize, data: &'d [f64]) -> AlongOf<'a, 'd> {
        AlongOf { lines: self.lines, data, stride: self.quantities * self.lines.faces(), offset: q * self.lines.faces() }
    }
}

/// The along-face transfers of one quantity: line l's faces at `data[l * stride + offset..]`.
#[derive(Clone, Copy)]
struct AlongOf<'a, 'd> {
    lines: &'a Lines,
    data: &'d [f64],
    stride: usize,
    offset: usize,
}

impl AlongOf<'_, '_> {
    #[inline]
    fn line(&self, l: usize) -> &[f64] {
        let start = l * self.stride + self.offset;
        &self.data[start..start + self.lines.faces()]
    }
}

/// Transfers through the along faces of every line for every quantity: line `l` gets the
/// widths `width` of its entities once, then each quantity q is reconstructed on them from
/// `values[q * entities..]` with row ends `ends(q)`, and face `k` of line `l` sweeps
/// `swept[l * faces + k]` of the width coordinate from the low to the high side.
fn line_transfers(
    rows: &mut [Parabolas],
    along: Along<'_>,
    (width, values): (&[f64], &[f64]),
    ends: impl Fn(usize) -> [End; 2] + Sync,
    options: Reconstruction,
    swept: &[f64],
    transfer: &mut [f64],
) {
    let (lines, quantities) = (along.lines, along.quantities);
    let faces = lines.faces();
    let entities = width.len();
    let periodic = ends(0)[0] == End::Periodic;
    rows.par_iter_mut().zip(transfer.par_chunks_mut(quantities * faces)).zip(swept.par_chunks(faces)).enumerate().for_each(
        |(l, ((row, transfer), swept))| {
            row.set_widths((0..lines.along).map(|k| width[lines.index(k, l)]), periodic);
            for (q, transfer) in transfer.chunks_mut(faces).enumerate() {
                let value = &values[q * entities..(q + 1) * entities];
                row.reconstruct((0..lines.along).map(|k| value[lines.index(k, l)]), ends(q), options);
                for (face, (t, &s)) in transfer.iter_mut().zip(swept).enumerate() {
                    *t = row.transfer(face, s);
                }
            }
        },
    );
}

/// Donor-cell transfers through the low across face of every entity: `swept[i]` moves from
/// the entity below into entity `i` carrying the upwind entity's `value`.
fn donor_transfers(lines: &Lines, value: &[f64], swept: &[f64], transfer: &mut [f64]) {
    lines.for_each(transfer, |i, k, l, t| {
        let s = swept[i];
        *t = match lines.below(k, l) {
            Some(below) if s > 0.0 => s * value[below],
            Some(_) => s * value[i],
            None => 0.0,
        };
    });
}

/// q_i += (gain through the low faces) - (gain of the neighbours through their low faces).
fn apply_transfers(along: AlongOf<'_, '_>, across: &[f64], q: &mut [f64]) {
    let lines = along.lines;
    lines.for_each(q, |i, k, l, q| {
        let line = along.line(l);
        let above = lines.above(k, l).map_or(0.0, |a| across[a]);
        *q += line[k] - line[k + 1] + across[i] - above;
    });
}

/// Dual mass through the low along dual face of every vertex (half-index shift): the dual
/// face of vertex k crosses the cells k-1 of the two cell lines around the vertex line, and
/// its flux is the mean of the mass fluxes through the four along faces of those cells.
fn dual_mass_along(sweep: &Sweep, cell_along: AlongOf<'_, '_>, dual_along: &mut [f64]) {
    dual_along.par_chunks_mut(sweep.vertices.faces()).enumerate().for_each(|(l, dual)| {
        let cell_lines = [sweep.across.wrap_cell(l as isize - 1), sweep.across.wrap_cell(l as isize)];
        for (k, flux) in dual.iter_mut().enumerate() {
            *flux = match sweep.along.wrap_cell(k as isize - 1) {
                Some(c) => {
                    let faces_of = |r: usize| cell_along.line(r)[c] + cell_along.line(r)[c + 1];
                    0.25 * cell_lines.iter().flatten().map(|&r| faces_of(r)).sum::<f64>()
                }
                None => 0.0,
            };
        }
    });
}

/// Dual mass through the low across dual face of every vertex: the face between vertex lines
/// l-1 and l crosses the cells of line l-1 on either side of the vertex, and its flux is the
/// mean of the mass fluxes through the across faces below and above those two cells.
fn dual_mass_across(sweep: &Sweep, cell_across: &[f64], dual_across: &mut [f64]) {
    let cells = &sweep.cells;
    sweep.vertices.for_each(dual_across, |_, k, l, flux| {
        *flux = match sweep.across.wrap_cell(l as isize - 1) {
            Some(r) => {
                let columns = [sweep.along.wrap_cell(k as isize - 1), sweep.along.wrap_cell(k as isize)];
                let faces_of = |c: usize| cell_across[cells.index(c, r)] + cells.above(c, r).map_or(0.0, |a| cell_across[a]);
                0.25 * columns.iter().flatten().map(|&c| faces_of(c)).sum::<f64>()
            }
            None => 0.0,
        };
    });
}

#[cfg(test)]
mod tests {
    use super::*;
    use flipmhd::mesh::{convexity, Boundaries, Mesh};
    use rand::{RngExt, SeedableRng};

    fn walls_periodic() -> Boundaries {
        Boundaries { x: [Side::Wall; 2], y: [Side::Periodic; 2] }
    }

    fn periodic() -> Boundaries {
        Boundaries { x: [Side::Periodic; 2], y: [Side::Periodic; 2] }
    }

    /// Every vertex displaced by up to `amplitude` cell widths in each direction, wall
    /// vertices only along their wall.
    fn moved(mesh: &Mesh, amplitude: f64, seed: u64) -> Mesh {
        let cart = mesh.cartesian.unwrap();
        let topo = &mesh.topo;
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let mut m = mesh.clone();
        m.cartesian = None;
        for v in 0..mesh.nvertices() {
            let fixed = topo.constraint[v].fix;
            let d = [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)];
            for (dim, coord) in [&mut m.x, &mut m.y].into_iter().enumerate() {
                if !fixed[dim] {
                    coord[v] += amplitude * d[dim] * cart.spacing[dim];
                }
            }
        }
        for c in 0..m.ncells() {
            assert!(convexity(&m.corners(c)) > 0.0, "moved cell {c} is not convex");
        }
        m
    }

    /// The mesh moved rigidly by `d` (the Lagrangean step of a uniform translation).
    fn translated(mesh: &Mesh, d: [f64; 2]) -> Mesh {
        let mut m = mesh.clone();
        m.cartesian = None;
        m.x.iter_mut().for_each(|x| *x += d[0]);
        m.y.iter_mut().for_each(|y| *y += d[1]);
        m
    }

    fn volumes(mesh: &Mesh) -> Vec<f64> {
        (0..mesh.ncells()).map(|c| area(&mesh.corners(c))).collect()
    }

    fn quarter_sums(topo: &Topology, cell_mass: &[f64]) -> Vec<f64> {
        topo.vertex_cells.iter().map(|inc| inc.iter().map(|(c, _)| 0.25 * cell_mass[c]).sum()).collect()
    }

    /// Cell and vertex state: mass, internal energy, B (integrals), vertex mass and momentum.
    #[derive(Clone, Debug, PartialEq)]
    struct State {
        mass: Vec<f64>,
        energy: Vec<f64>,
        field: [Vec<f64>; 3],
        vertex_mass: Vec<f64>,
        momentum: [Vec<f64>; 3],
    }

    impl State {
        /// Cell densities from `density(c)` = (rho, rho I, B) and vertex velocities from
        /// `velocity(v)`, on the cells of `mesh`; vertex masses are the quarter-sums.
        fn new(mesh: &Mesh, density: impl Fn(usize) -> [f64; 5], velocity: impl Fn(usize) -> [f64; 3]) -> State {
            let vol = volumes(mesh);
            let cell = |q: usize| -> Vec<f64> { (0..mesh.ncells()).map(|c| density(c)[q] * vol[c]).collect() };
            let mass = cell(0);
            let vertex_mass = quarter_sums(&mesh.topo, &mass);
            let momentum = std::array::from_fn(|d| (0..mesh.nvertices()).map(|v| vertex_mass[v] * velocity(v)[d]).collect());
            State { energy: cell(1), field: [cell(2), cell(3), cell(4)], mass, vertex_mass, momentum }
        }

        fn remap(&mut self, remap: &mut Remap, from: &Mesh, to: &Mesh) {
            let [bx, by, bz] = &mut self.field;
            let mut cells = [
                CellField { integral: &mut self.energy, parity: Parity::Scalar },
                CellField { integral: bx, parity: Parity::Component(0) },
                CellField { integral: by, parity: Parity::Component(1) },
                CellField { integral: bz, parity: Parity::Component(2) },
            ];
            let [px, py, pz] = &mut self.momentum;
            remap.remap(from, to, &mut self.mass, &mut cells, &mut self.vertex_mass, [px, py, pz]);
        }

        /// Totals of the conserved quantities with the scale to judge them by (sum of |q|).
        fn totals(&self) -> Vec<(f64, f64)> {
            let [bx, by, bz] = &self.field;
            let [px, py, pz] = &self.momentum;
            [&self.mass, &self.energy, bx, by, bz, &self.vertex_mass, px, py, pz]
                .iter()
                .map(|q| (q.iter().sum(), q.iter().map(|x| x.abs()).sum()))
                .collect()
        }

        fn velocity(&self, d: usize) -> Vec<f64> {
            self.momentum[d].iter().zip(&self.vertex_mass).map(|(p, m)| p / m).collect()
        }
    }

    fn random_state(mesh: &Mesh, seed: u64) -> State {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
        let cells: Vec<[f64; 5]> = (0..mesh.ncells())
            .map(|_| {
                [
                    1.0 + 0.5 * rng.random_range(-1.0..1.0),
                    2.0 + rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                ]
            })
            .collect();
        let velocities: Vec<[f64; 3]> = (0..mesh.nvertices())
            .map(|_| [rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0)])
            .collect();
        State::new(mesh, |c| cells[c], |v| velocities[v])
    }

    fn assert_conserved(before: &State, after: &State, tol: f64) {
        for (q, ((b, scale), (a, _))) in before.totals().into_iter().zip(after.totals()).enumerate() {
            assert!((a - b).abs() <= tol * scale, "quantity {q}: {b} -> {a} (scale {scale})");
        }
    }

    fn check_conservation(boundaries: Boundaries) {
        let eulerian = Mesh::uniform(16, 12, [[-1.0, 1.0], [0.0, 1.5]], boundaries);
        let mut remap = Remap::new(eulerian.topo.clone(), RemapOptions::default());
        for seed in [1, 2, 3] {
            let lagrangean = moved(&eulerian, 0.3, seed);
            let before = random_state(&lagrangean, 10 + seed);
            let mut state = before.clone();
            state.remap(&mut remap, &lagrangean, &eulerian);
            assert_conserved(&before, &state, 1e-12);
            for (m, q) in state.vertex_mass.iter().zip(quarter_sums(&eulerian.topo, &state.mass)) {
                assert!((m - q).abs() <= 1e-12 * q, "vertex mass {m} vs quarter sum {q}");
            }
        }
    }

    #[test]
    fn conserves_everything_with_walls_in_x() {
        check_conservation(walls_periodic());
    }

    #[test]
    fn conserves_everything_when_fully_periodic() {
        check_conservation(periodic());
    }

    fn check_constant_state(boundaries: Boundaries, density: [f64; 5], velocity: [f64; 3]) {
        let eulerian = Mesh::uniform(14, 10, [[0.0, 2.0], [-0.5, 1.0]], boundaries);
        let mut remap = Remap::new(eulerian.topo.clone(), RemapOptions::default());
        for seed in [4, 5] {
            let lagrangean = moved(&eulerian, 0.3, seed);
            let mut state = State::new(&lagrangean, |_| density, |_| velocity);
            state.remap(&mut remap, &lagrangean, &eulerian);
            let vol = volumes(&eulerian);
            let cell_quantities = [&state.mass, &state.energy, &state.field[0], &state.field[1], &state.field[2]];
            for (q, integral) in cell_quantities.iter().enumerate() {
                for (c, v) in vol.iter().enumerate() {
                    assert!((integral[c] / v - density[q]).abs() <= 1e-13, "quantity {q} in cell {c}");
                }
            }
            for (d, &u) in velocity.iter().enumerate() {
                assert!(state.velocity(d).iter().all(|w| (w - u).abs() <= 1e-13), "velocity {d}");
            }
        }
    }

    #[test]
    fn constant_state_is_exact_with_walls_in_x() {
        check_constant_state(walls_periodic(), [1.3, 0.7, 0.0, 0.2, -0.4], [0.0, 0.5, -0.25]);
    }

    #[test]
    fn constant_state_is_exact_when_fully_periodic() {
        check_constant_state(periodic(), [1.3, 0.7, 0.3, 0.2, -0.4], [0.1, 0.5, -0.25]);
    }

    /// Repeated Lagrangean translations by `courant` cells, each remapped back.
    fn advect(eulerian: &Mesh, state: &mut State, remap: &mut Remap, courant: [f64; 2], steps: usize) {
        let cart = eulerian.cartesian.unwrap();
        let lagrangean = translated(eulerian, [courant[0] * cart.spacing[0], courant[1] * cart.spacing[1]]);
        for _ in 0..steps {
            state.remap(remap, &lagrangean, eulerian);
        }
    }

    fn range(values: &[f64]) -> (f64, f64) {
        values.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| (lo.min(v), hi.max(v)))
    }

    fn assert_within(values: &[f64], (lo, hi): (f64, f64), what: &str) {
        let tol = 1e-12 * (hi - lo);
        let (min, max) = range(values);
        assert!(min >= lo - tol && max <= hi + tol, "{what}: [{min}, {max}] outside [{lo}, {hi}]");
    }

    /// Advect square waves of density, energy density and two velocity components; no new
    /// extrema may appear.
    fn check_square_wave(eulerian: &Mesh, inside: impl Fn([f64; 2]) -> bool, courant: [f64; 2], steps: usize) {
        let centre = |c: usize| {
            let p = eulerian.corners(c);
            [0.25 * (p[0][0] + p[1][0] + p[2][0] + p[3][0]), 0.25 * (p[0][1] + p[1][1] + p[2][1] + p[3][1])]
        };
        let vertex = |v: usize| [eulerian.x[v], eulerian.y[v]];
        let cell_values = |c: usize| if inside(centre(c)) { [1.0, 2.0, 0.0, 0.5, 1.0] } else { [0.1, 3.0, 0.0, 0.5, -1.0] };
        let velocity = |v: usize| if inside(vertex(v)) { [0.0, 1.0, -0.5] } else { [0.0, -0.5, 2.0] };
        let mut state = State::new(eulerian, cell_values, velocity);
        let mut remap = Remap::new(eulerian.topo.clone(), RemapOptions::default());
        advect(eulerian, &mut state, &mut remap, courant, steps);
        let vol = volumes(eulerian);
        let density = |q: &[f64]| q.iter().zip(&vol).map(|(q, v)| q / v).collect::<Vec<_>>();
        assert_within(&density(&state.mass), (0.1, 1.0), "density");
        assert_within(&density(&state.energy), (2.0, 3.0), "energy density");
        assert_within(&density(&state.field[2]), (-1.0, 1.0), "B_z");
        assert_within(&state.velocity(1), (-0.5, 1.0), "u_y");
        assert_within(&state.velocity(2), (-0.5, 2.0), "u_z");
        let (lo, hi) = range(&density(&state.mass));
        assert!(hi - lo > 0.5, "the wave is still there: [{lo}, {hi}]");
    }

    #[test]
    fn square_wave_in_1d_stays_monotone() {
        let eulerian = Mesh::uniform(64, 2, [[0.0, 1.0], [0.0, 1.0 / 32.0]], periodic());
        check_square_wave(&eulerian, |p| (0.25..0.75).contains(&p[0]), [0.5, 0.0], 200);
    }

    #[test]
    fn square_wave_in_2d_stays_monotone() {
        let eulerian = Mesh::uniform(32, 32, [[0.0, 1.0], [0.0, 1.0]], periodic());
        let block = |p: [f64; 2]| (0.25..0.6).contains(&p[0]) && (0.3..0.7).contains(&p[1]);
        check_square_wave(&eulerian, block, [0.5, 0.5], 100);
    }

    #[test]
    fn square_wave_along_walls_stays_monotone() {
        let eulerian = Mesh::uniform(8, 40, [[0.0, 1.0], [0.0, 5.0]], walls_periodic());
        check_square_wave(&eulerian, |p| (1.0..3.0).contains(&p[1]), [0.0, 0.5], 120);
    }

    /// L1 error and range of the density of a square wave advected 200 steps at Courant 0.5.
    fn square_wave_error(options: RemapOptions) -> (f64, (f64, f64)) {
        let n = 64;
        let h = 1.0 / n as f64;
        let eulerian = Mesh::uniform(n, 2, [[0.0, 1.0], [0.0, 2.0 * h]], periodic());
        let square = |x: f64| if (0.25..0.75).contains(&x.rem_euclid(1.0)) { 1.0 } else { 0.1 };
        let centre = |c: usize| 0.5 * (eulerian.corners(c)[0][0] + eulerian.corners(c)[1][0]);
        let mut state = State::new(&eulerian, |c| [square(centre(c)), 1.0, 0.0, 0.0, 0.0], |_| [0.0; 3]);
        let mut remap = Remap::new(eulerian.topo.clone(), options);
        let steps = 200;
        advect(&eulerian, &mut state, &mut remap, [0.5, 0.0], steps);
        let vol = volumes(&eulerian);
        let density: Vec<f64> = state.mass.iter().zip(&vol).map(|(m, v)| m / v).collect();
        let shift = 0.5 * h * steps as f64;
        let error = (0..eulerian.ncells()).map(|c| (density[c] - square(centre(c) - shift)).abs() * vol[c]).sum();
        (error, range(&density))
    }

    #[test]
    fn contact_steepening_sharpens_an_advected_square_wave() {
        let steep = Reconstruction { monotone: true, contact_steepening: true };
        let (plain, _) = square_wave_error(RemapOptions::default());
        let (steepened, (lo, hi)) = square_wave_error(RemapOptions { cells: steep, ..RemapOptions::default() });
        println!("square wave L1 error: plain {plain}, steepened {steepened}");
        assert!(steepened < 0.7 * plain, "steepened {steepened} vs plain {plain}");
        assert!(lo >= 0.1 - 1e-12 && hi <= 1.0 + 1e-12, "no new extrema: [{lo}, {hi}]");
    }

    /// Mean of sin(2 pi x) over [x0, x1].
    fn mean_sine(x0: f64, x1: f64) -> f64 {
        let k = 2.0 * std::f64::consts::PI;
        ((k * x0).cos() - (k * x1).cos()) / (k * (x1 - x0))
    }

    /// L1 errors of the density and of a transverse velocity component after advecting sine
    /// waves once around a periodic unit box of `n` cells per side at Courant number 0.5: along
    /// x on a strip of 2 cell rows (`diagonal = false`), or diagonally on `n x n` cells, where
    /// the profiles are products of sines.
    fn sine_errors(n: usize, diagonal: bool, options: RemapOptions) -> [f64; 2] {
        let h = 1.0 / n as f64;
        let (rows, courant, component) = if diagonal { (n, [0.5, 0.5], 2) } else { (2, [0.5, 0.0], 1) };
        let eulerian = Mesh::uniform(n, rows, [[0.0, 1.0], [0.0, rows as f64 * h]], periodic());
        let profile = |x: [f64; 2], y: [f64; 2]| {
            if diagonal {
                mean_sine(x[0], x[1]) * mean_sine(y[0], y[1])
            } else {
                mean_sine(x[0], x[1])
            }
        };
        let exact_density: Vec<f64> = (0..eulerian.ncells())
            .map(|c| {
                let p = eulerian.corners(c);
                1.0 + 0.5 * profile([p[0][0], p[2][0]], [p[0][1], p[2][1]])
            })
            .collect();
        let exact_velocity: Vec<f64> = (0..eulerian.nvertices())
            .map(|v| {
                let (x, y) = (eulerian.x[v], eulerian.y[v]);
                0.5 * profile([x - 0.5 * h, x + 0.5 * h], [y - 0.5 * h, y + 0.5 * h])
            })
            .collect();
        let velocity = |v: usize| std::array::from_fn(|d| if d == component { exact_velocity[v] } else { 0.0 });
        let mut state = State::new(&eulerian, |c| [exact_density[c], 1.0, 0.0, 0.0, 0.0], velocity);
        let mut remap = Remap::new(eulerian.topo.clone(), options);
        advect(&eulerian, &mut state, &mut remap, courant, 2 * n);
        let vol = volumes(&eulerian);
        let area: f64 = vol.iter().sum();
        let density_error: f64 = (0..eulerian.ncells()).map(|c| (state.mass[c] - exact_density[c] * vol[c]).abs()).sum();
        let u = state.velocity(component);
        let velocity_error: f64 = u.iter().zip(&exact_velocity).map(|(a, b)| (a - b).abs() * h * h).sum();
        [density_error / area, velocity_error / area]
    }

    /// Observed L1 orders of density and velocity between 32 and 64 and between 64 and 128 cells.
    fn observed_orders(diagonal: bool, options: RemapOptions) -> [[f64; 2]; 2] {
        let e: Vec<[f64; 2]> = [32, 64, 128].iter().map(|&n| sine_errors(n, diagonal, options)).collect();
        println!("diagonal {diagonal}: L1 errors at 32, 64, 128 cells (density, velocity): {e:?}");
        std::array::from_fn(|i| std::array::from_fn(|q| (e[i][q] / e[i + 1][q]).log2()))
    }

    fn unlimited() -> RemapOptions {
        let reconstruction = Reconstruction { monotone: false, contact_steepening: false };
        RemapOptions { cells: reconstruction, velocity: reconstruction }
    }

    fn check_smooth_convergence(diagonal: bool) {
        let limited = observed_orders(diagonal, RemapOptions::default());
        let unlimited = observed_orders(diagonal, unlimited());
        println!("diagonal {diagonal}: observed L1 orders, limited {limited:?}, unlimited {unlimited:?}");
        for orders in limited.iter().chain(&unlimited) {
            assert!(orders.iter().all(|&p| p > 2.0), "orders {orders:?}");
        }
        for orders in &unlimited {
            assert!(orders.iter().all(|&p| p > 2.8), "unlimited PPM is third order: {orders:?}");
        }
    }

    #[test]
    fn smooth_advection_in_1d_converges_faster_than_second_order() {
        check_smooth_convergence(false);
    }

    #[test]
    fn smooth_diagonal_advection_converges_faster_than_second_order() {
        check_smooth_convergence(true);
    }

    /// Integral of `f` over a convex quadrilateral by 4 x 4 Gauss points on its bilinear map.
    fn integrate(p: &[[f64; 2]; 4], f: impl Fn([f64; 2]) -> f64) -> f64 {
        let nodes = [0.069_431_844_202_973_7, 0.330_009_478_207_571_9, 0.669_990_521_792_428_1, 0.930_568_155_797_026_3];
        let weights = [0.173_927_422_568_726_9, 0.326_072_577_431_273_1, 0.326_072_577_431_273_1, 0.173_927_422_568_726_9];
        let mut sum = 0.0;
        for (&s, &ws) in nodes.iter().zip(&weights) {
            for (&t, &wt) in nodes.iter().zip(&weights) {
                let ds = [0, 1].map(|d| (1.0 - t) * (p[1][d] - p[0][d]) + t * (p[2][d] - p[3][d]));
                let dt = [0, 1].map(|d| (1.0 - s) * (p[3][d] - p[0][d]) + s * (p[2][d] - p[1][d]));
                sum += ws * wt * f(flipmhd::mesh::bilinear(p, s, t)) * (ds[0] * dt[1] - ds[1] * dt[0]);
            }
        }
        sum
    }

    /// L1 error of the density after one remap from a smoothly distorted periodic mesh of
    /// `n x n` cells (vertices displaced by up to 0.3 cells) to the Cartesian mesh.
    fn distorted_remap_error(n: usize) -> f64 {
        use std::f64::consts::PI;
        let k = 2.0 * PI;
        let rho = |q: [f64; 2]| 1.0 + 0.5 * (k * q[0]).sin() * (k * q[1]).sin() + 0.3 * (k * q[0]).cos();
        let eulerian = Mesh::uniform(n, n, [[0.0, 1.0], [0.0, 1.0]], periodic());
        let h = 1.0 / n as f64;
        let mut lagrangean = eulerian.clone();
        lagrangean.cartesian = None;
        for v in 0..eulerian.nvertices() {
            let (x, y) = (eulerian.x[v], eulerian.y[v]);
            lagrangean.x[v] += 0.3 * h * (k * x).sin() * (k * y).cos();
            lagrangean.y[v] += 0.3 * h * (k * (x + 0.25)).cos() * (k * y).sin();
        }
        let vol = volumes(&lagrangean);
        let densities: Vec<f64> = (0..lagrangean.ncells()).map(|c| integrate(&lagrangean.corners(c), rho) / vol[c]).collect();
        let mut state = State::new(&lagrangean, |c| [densities[c], 1.0, 0.0, 0.0, 0.0], |_| [0.0; 3]);
        let mut remap = Remap::new(eulerian.topo.clone(), RemapOptions::default());
        state.remap(&mut remap, &lagrangean, &eulerian);
        (0..eulerian.ncells()).map(|c| (state.mass[c] - integrate(&eulerian.corners(c), rho)).abs()).sum()
    }

    #[test]
    fn remap_from_a_smoothly_distorted_mesh_converges() {
        let e: Vec<f64> = [32, 64, 128].iter().map(|&n| distorted_remap_error(n)).collect();
        let orders: Vec<f64> = e.windows(2).map(|w| (w[0] / w[1]).log2()).collect();
        println!("one remap from a distorted mesh, L1 density errors at 32, 64, 128: {e:?}, orders {orders:?}");
        assert!(orders.iter().all(|&p| p > 2.5), "orders {orders:?}");
    }

    #[test]
    fn results_do_not_depend_on_the_thread_count() {
        let eulerian = Mesh::uniform(20, 16, [[0.0, 1.0], [0.0, 1.0]], walls_periodic());
        let lagrangean = moved(&eulerian, 0.3, 9);
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                let mut remap = Remap::new(eulerian.topo.clone(), RemapOptions::default());
                let mut state = random_state(&lagrangean, 21);
                state.remap(&mut remap, &lagrangean, &eulerian);
                state.remap(&mut remap, &lagrangean, &eulerian);
                state
            })
        };
        assert_eq!(run(1), run(2));
    }

    #[test]
    fn sweep_order_alternates() {
        let eulerian = Mesh::uniform(4, 4, [[0.0, 1.0], [0.0, 1.0]], periodic());
        let mut remap = Remap::new(eulerian.topo.clone(), RemapOptions::default());
        let mut state = random_state(&eulerian, 1);
        assert_eq!(remap.first_axis(), 0);
        state.remap(&mut remap, &eulerian, &eulerian);
        assert_eq!(remap.first_axis(), 1);
        state.remap(&mut remap, &eulerian, &eulerian);
        assert_eq!(remap.first_axis(), 0);
    }
}
