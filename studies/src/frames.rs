//! Frame analysis of the confined eddy (Sec. IV.C; SPEC 4): the fields of a run in a moving
//! frame shifted back by U t against another run, and the loss of the pi-rotation symmetry.
//! The eddy runs on a uniform mesh with walls in x and a period in y; fields are row-major
//! (`cols` per row, `rows` rows periodic in y).

use crate::study::Snapshot;
use flipmhd::mesh::Mesh;

/// A uniform snapshot mesh: cells, lower corner, lengths and spacing.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Layout {
    pub nx: usize,
    pub ny: usize,
    pub lo: [f64; 2],
    pub len: [f64; 2],
    pub d: [f64; 2],
}

impl Layout {
    pub fn of(mesh: &Mesh) -> Layout {
        let (lo, len) = mesh.domain();
        let (nx, ny) = (mesh.topo.nx(), mesh.topo.ny());
        Layout { nx, ny, lo, len, d: [len[0] / nx as f64, len[1] / ny as f64] }
    }

    pub fn extent(&self) -> [[f64; 2]; 2] {
        [self.lo, [self.lo[0] + self.len[0], self.lo[1] + self.len[1]]]
    }

    pub fn cell_centre(&self, i: usize, j: usize) -> (f64, f64) {
        (self.lo[0] + (i as f64 + 0.5) * self.d[0], self.lo[1] + (j as f64 + 0.5) * self.d[1])
    }

    /// Wrap a y coordinate into the period.
    pub fn wrap_y(&self, y: f64) -> f64 {
        self.lo[1] + (y - self.lo[1]).rem_euclid(self.len[1])
    }

    /// Rows by which a run in a frame moving with U along y is shifted back at time t.
    pub fn frame_rows(&self, u: f64, t: f64) -> f64 {
        u * t / self.d[1]
    }
}

/// Value of a row-major field in column i at the fractional row s, linear in s.
fn sample_row(values: &[f64], cols: usize, rows: usize, i: usize, s: f64) -> f64 {
    // Snap near-integer rows so that whole-cell shifts are exact.
    let s = if (s - s.round()).abs() < 1e-9 { s.round() } else { s };
    let k = s.floor();
    let f = s - k;
    let j0 = (k as i64).rem_euclid(rows as i64) as usize;
    let j1 = (j0 + 1) % rows;
    let a = values[i + cols * j0];
    if f == 0.0 {
        a
    } else {
        (1.0 - f) * a + f * values[i + cols * j1]
    }
}

/// The field seen `s` rows further up: out(j) = values(j + s), periodic in y.
pub fn shift_rows(values: &[f64], cols: usize, rows: usize, s: f64) -> Vec<f64> {
    let mut out = vec![0.0; values.len()];
    for j in 0..rows {
        for i in 0..cols {
            out[i + cols * j] = sample_row(values, cols, rows, i, j as f64 + s);
        }
    }
    out
}

/// sqrt(d / n); NaN for a vanishing n.
fn norm_ratio(d: f64, n: f64) -> f64 {
    if n > 0.0 {
        (d / n).sqrt()
    } else {
        f64::NAN
    }
}

/// sqrt(sum |a - b|^2 / sum |a|^2) over components (uniform cells); NaN for a vanishing a.
pub fn rel_diff(a: &[&[f64]], b: &[&[f64]]) -> f64 {
    let (mut d, mut n) = (0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        for (p, q) in x.iter().zip(y.iter()) {
            d += (p - q).powi(2);
            n += p * p;
        }
    }
    norm_ratio(d, n)
}

/// Relative L2 differences between a reference run `stat` (frame velocity `u_ref`, 0 for the
/// stationary run) and a run `mov` in the frame moving with `u`, both shifted back into the
/// eddy's frame: of the vorticity, of the in-plane B (cells), and of the field-line
/// displacement delta A_z = A_z - A_z(0) (vertices, each with its mean removed).
pub fn frame_difference(stat: &Snapshot, mov: &Snapshot, stat0: &Snapshot, mov0: &Snapshot, u: f64, u_ref: f64) -> [f64; 3] {
    let l = Layout::of(&stat.mesh);
    let (s, s_ref) = (l.frame_rows(u, mov.t), l.frame_rows(u_ref, stat.t));
    let back = |v: &[f64], cols: usize, s: f64| if s == 0.0 { v.to_vec() } else { shift_rows(v, cols, l.ny, s) };
    let w = back(&mov.vorticity, l.nx, s);
    let bx = back(&mov.b[0], l.nx, s);
    let by = back(&mov.b[1], l.nx, s);
    let (w_r, bx_r, by_r) = (back(&stat.vorticity, l.nx, s_ref), back(&stat.b[0], l.nx, s_ref), back(&stat.b[1], l.nx, s_ref));
    let delta = |a: &Snapshot, a0: &Snapshot| {
        let d: Vec<f64> = a.az.iter().zip(&a0.az).map(|(p, q)| p - q).collect();
        let mean = d.iter().sum::<f64>() / d.len().max(1) as f64;
        d.into_iter().map(|v| v - mean).collect::<Vec<f64>>()
    };
    let (da_s, da_m) = (delta(stat, stat0), delta(mov, mov0));
    let vertex_rows = da_m.len() == (l.nx + 1) * l.ny;
    let da_m = if vertex_rows { back(&da_m, l.nx + 1, s) } else { da_m };
    let da_s = if vertex_rows { back(&da_s, l.nx + 1, s_ref) } else { da_s };
    [rel_diff(&[&w_r], &[&w]), rel_diff(&[&bx_r, &by_r], &[&bx, &by]), rel_diff(&[&da_s], &[&da_m])]
}

/// ||f - R f|| / ||f|| with R the rotation by pi about the eddy centre, carried by the frame
/// (the same definition as the scene's symmetry metrics), over the given cell components.
pub fn symmetry_error(snap: &Snapshot, u: f64, f: &[&[f64]]) -> f64 {
    let l = Layout::of(&snap.mesh);
    let yc = l.wrap_y(l.lo[1] + 0.5 * l.len[1] + u * snap.t);
    let (mut d, mut n) = (0.0, 0.0);
    for values in f {
        for j in 0..l.ny {
            let (_, y) = l.cell_centre(0, j);
            // Image row of the cell centre, as a fractional cell index.
            let s = (2.0 * yc - y - l.lo[1]) / l.d[1] - 0.5;
            for i in 0..l.nx {
                let v = values[i + l.nx * j];
                let r = sample_row(values, l.nx, l.ny, l.nx - 1 - i, s);
                d += (v - r).powi(2);
                n += v * v;
            }
        }
    }
    norm_ratio(d, n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shifting_by_whole_rows_is_exact() {
        let v: Vec<f64> = (0..12).map(|k| k as f64).collect();
        let s = shift_rows(&v, 3, 4, 1.0);
        assert_eq!(s[0], 3.0);
        assert_eq!(s[9], 0.0);
        assert!((rel_diff(&[&v], &[&shift_rows(&s, 3, 4, -1.0)])).abs() < 1e-15);
    }

    #[test]
    fn half_row_shift_interpolates_linearly() {
        let v: Vec<f64> = (0..8).map(|k| (k / 2) as f64).collect();
        let s = shift_rows(&v, 2, 4, 0.5);
        assert_eq!(s[0], 0.5);
        assert_eq!(s[6], 1.5);
    }
}
