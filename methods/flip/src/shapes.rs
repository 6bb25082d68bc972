//! B-spline shape functions in natural coordinates (Eqs. 6-8).
//!
//! Cell quantities use the tensor-product B-spline `S^(n)` of order n centred on the cell
//! centres `i + 1/2`. Next to a wall the part of a particle's shape that falls outside is
//! folded back by mirroring the ghost cells into the domain, and across a periodic seam it
//! wraps; either way the weights of every point form a partition of unity (Eq. 7b).
//! Vertex quantities use the bilinear weights of Eq. 6 (the order-1 spline on vertices), the
//! same weights that carry a particle with the moving mesh, so that the grid momentum and the
//! particle displacements agree exactly.

use flipmhd::mesh::Axis;

/// Largest supported B-spline order.
pub const MAX_ORDER: usize = 2;

/// B-spline of order `n` (0 = nearest grid point, 1 = hat, 2 = quadratic), support (n+1)/2.
#[inline]
pub fn bspline(order: usize, x: f64) -> f64 {
    let a = x.abs();
    match order {
        // Nearest grid point on the half-open interval (-1/2, 1/2], so that a point on a cell
        // edge belongs to exactly one cell.
        0 => {
            if x > -0.5 && x <= 0.5 {
                1.0
            } else {
                0.0
            }
        }
        1 => (1.0 - a).max(0.0),
        2 => {
            if a < 0.5 {
                0.75 - a * a
            } else if a < 1.5 {
                0.5 * (1.5 - a) * (1.5 - a)
            } else {
                0.0
            }
        }
        _ => panic!("B-spline order {order} not supported"),
    }
}

/// The cells along one axis that a point at natural coordinate `xi` touches, with weights:
/// `(index, weight)` for `order + 1` entries (an index may repeat after folding at a wall).
#[inline]
pub fn cell_stencil_1d(order: usize, axis: Axis, xi: f64) -> ([usize; MAX_ORDER + 1], [f64; MAX_ORDER + 1]) {
    match order {
        0 => stencil_1d::<0>(axis, xi),
        1 => stencil_1d::<1>(axis, xi),
        _ => stencil_1d::<2>(axis, xi),
    }
}

/// [`cell_stencil_1d`] for a fixed order (the spline's branches and the loop resolved at
/// compile time; the same arithmetic, so the same bits).
#[inline(always)]
fn stencil_1d<const ORDER: usize>(axis: Axis, xi: f64) -> ([usize; MAX_ORDER + 1], [f64; MAX_ORDER + 1]) {
    let n = axis.cells as isize;
    // First cell whose centre is within reach: centres at c + 1/2.
    let first = match ORDER {
        0 => floor(xi),
        1 => floor(xi - 0.5),
        _ => floor(xi) - 1,
    };
    let mut idx = [0usize; MAX_ORDER + 1];
    let mut w = [0.0; MAX_ORDER + 1];
    for k in 0..=ORDER {
        let c = first + k as isize;
        w[k] = bspline(ORDER, c as f64 + 0.5 - xi);
        idx[k] = fold_cell(axis, c, n);
    }
    (idx, w)
}

/// `x.floor() as isize`, exactly (NaN and out-of-range values saturate alike), without the
/// libm call that `f64::floor` is on the x86-64 baseline (no SSE4.1 `roundsd`).
#[inline]
pub fn floor(x: f64) -> isize {
    let t = x as isize;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// Map a logical cell index (possibly a ghost) into the domain: wrap across periodic seams,
/// mirror across walls.
#[inline]
fn fold_cell(axis: Axis, c: isize, n: isize) -> usize {
    if axis.periodic {
        // `c.rem_euclid(n)`, without the integer division for the period either side that a
        // stencil reaches (a division per stencil point was most of the weights' cost).
        if (0..n).contains(&c) {
            c as usize
        } else if (-n..0).contains(&c) {
            (c + n) as usize
        } else if (n..2 * n).contains(&c) {
            (c - n) as usize
        } else {
            c.rem_euclid(n) as usize
        }
    } else if c < 0 {
        (-1 - c).min(n - 1) as usize
    } else if c >= n {
        (2 * n - 1 - c).max(0) as usize
    } else {
        c as usize
    }
}

/// Reach of the cell stencil in cells on either side of the cell holding the point.
pub fn reach(order: usize) -> usize {
    if order == 0 {
        0
    } else {
        1
    }
}

/// Tensor-product cell weights of a point: up to `(order+1)^2` `(cell, weight)` entries.
#[derive(Clone, Copy, Debug)]
pub struct CellStencil {
    pub ix: [usize; MAX_ORDER + 1],
    pub wx: [f64; MAX_ORDER + 1],
    pub iy: [usize; MAX_ORDER + 1],
    pub wy: [f64; MAX_ORDER + 1],
    pub len: usize,
}

impl CellStencil {
    #[inline]
    pub fn new(order: usize, axes: [Axis; 2], xi: f64, eta: f64) -> CellStencil {
        match order {
            0 => CellStencil::of_order::<0>(axes, xi, eta),
            1 => CellStencil::of_order::<1>(axes, xi, eta),
            _ => CellStencil::of_order::<2>(axes, xi, eta),
        }
    }

    /// [`CellStencil::new`] for a fixed order, for loops that choose the order once.
    #[inline(always)]
    pub fn of_order<const ORDER: usize>(axes: [Axis; 2], xi: f64, eta: f64) -> CellStencil {
        let (ix, wx) = stencil_1d::<ORDER>(axes[0], xi);
        let (iy, wy) = stencil_1d::<ORDER>(axes[1], eta);
        CellStencil { ix, wx, iy, wy, len: ORDER + 1 }
    }

    /// Visit every `(cell, weight)` of the stencil; `nx` is the number of cells along x.
    #[inline]
    pub fn for_each(&self, nx: usize, mut f: impl FnMut(usize, f64)) {
        for b in 0..self.len {
            for a in 0..self.len {
                f(self.ix[a] + nx * self.iy[b], self.wx[a] * self.wy[b]);
            }
        }
    }
}

/// Bilinear vertex weights of a point (Eq. 6): the four corners of its cell, counter-clockwise.
#[inline]
pub fn vertex_weights(s: f64, t: f64) -> [f64; 4] {
    [(1.0 - s) * (1.0 - t), s * (1.0 - t), s * t, (1.0 - s) * t]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn floor_is_f64_floor() {
        let mut xs = vec![0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 1e-300, -1e-300, 2.5, -2.5, 1e18, -1e18, 1e30, -1e30];
        xs.extend([f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, f64::MIN, f64::EPSILON, 1.0 - f64::EPSILON / 2.0]);
        xs.extend((0..2000).map(|k| (k as f64 - 1000.0) * 0.0137));
        for x in xs {
            assert_eq!(floor(x), x.floor() as isize, "x = {x:e}");
        }
    }

    #[test]
    fn stencil_folds_the_images_of_every_cell() {
        // The weight a cell receives is the spline summed over the cell's images: periodic
        // shifts, or mirror images across the two walls.
        for order in 0..=2 {
            for &periodic in &[true, false] {
                let axis = Axis { cells: 5, periodic };
                for k in 0..=200 {
                    let xi = (5.0 * k as f64 / 200.0).min(5.0 - 1e-15);
                    let (idx, w) = cell_stencil_1d(order, axis, xi);
                    let mut dense = [0.0; 5];
                    for a in 0..=order {
                        dense[idx[a]] += w[a];
                    }
                    for i in 0..5 {
                        let c = i as f64 + 0.5;
                        let images = if periodic { [c, c - 5.0, c + 5.0] } else { [c, -c, 10.0 - c] };
                        let direct: f64 = images.iter().map(|&x| bspline(order, x - xi)).sum();
                        assert!((direct - dense[i]).abs() < 1e-15, "order {order} periodic {periodic} xi {xi} cell {i}");
                    }
                }
            }
        }
    }
}
