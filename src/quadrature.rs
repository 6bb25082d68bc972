//! Exact initial states (issue 11): integrals of a scene's initial condition over every cell and
//! every dual cell, by adaptive tensor Gauss-Legendre quadrature through the bilinear map of
//! each cell (Eq. 6).
//!
//! A box of logical coordinates is integrated with `NODES` x `NODES` Gauss points and again as
//! its four quarters; where the two differ by more than `RELATIVE` of the integral of |f| over
//! the whole box the quarters are refined in turn (to `MAX_DEPTH` levels). Gauss points never lie on a box edge,
//! so data that are constant on each cell (jumps on cell edges, or on any dyadic line of a cell)
//! are integrated exactly, and smooth data to round-off. A dual cell is the union of the logical
//! quarters of the cells around a vertex (the dual cells of the PPM remap).
//!
//! The in-plane field: where the scene gives the vector potential A_z, the cell integral of
//! B = curl(A_z z) is a line integral along the cell's edges (Stokes): int B_x dV = -oint A dx,
//! int B_y dV = -oint A dy (counter-clockwise), by adaptive Gauss-Legendre along each edge. A_z
//! is continuous where |B| jumps (the field loop's rim), so these converge where an area
//! quadrature of B could not.

use crate::error::InputError;
use crate::mesh::{bilinear, Mesh};
use crate::physics::Physics;
use crate::scene::InitialCondition;
use crate::state::Vec3Field;
use rayon::prelude::*;

/// Gauss points per direction of one box.
const NODES: usize = 4;
/// Refinement stops where a box and its quarters agree to this fraction of int |f| over the
/// whole box (cell quarter or edge) being integrated.
const RELATIVE: f64 = 1e-13;
/// Deepest refinement of an area (each level halves the box; a jump across a curve, such as
/// the eddy's rim, is refined to this depth and no further) and of an edge.
const MAX_DEPTH: usize = 6;
const MAX_EDGE_DEPTH: usize = 40;

/// Gauss-Legendre nodes and weights of `NODES` points on [0, 1].
fn gauss() -> ([f64; NODES], [f64; NODES]) {
    // Roots of P_4 on [-1, 1]: +-sqrt(3/7 -+ 2/7 sqrt(6/5)), weights (18 +- sqrt(30)) / 36.
    let a = (3.0 / 7.0 - 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt();
    let b = (3.0 / 7.0 + 2.0 / 7.0 * (6.0f64 / 5.0).sqrt()).sqrt();
    let (wa, wb) = ((18.0 + 30f64.sqrt()) / 36.0, (18.0 - 30f64.sqrt()) / 36.0);
    let x = [-b, -a, a, b].map(|r| 0.5 * (1.0 + r));
    (x, [wb, wa, wa, wb].map(|w| 0.5 * w))
}

/// A box of logical coordinates of one cell: `[s0, s1] x [t0, t1]` within the unit square.
#[derive(Clone, Copy)]
struct Box2 {
    s: [f64; 2],
    t: [f64; 2],
}

impl Box2 {
    fn quarters(self) -> [Box2; 4] {
        let (sm, tm) = (0.5 * (self.s[0] + self.s[1]), 0.5 * (self.t[0] + self.t[1]));
        [
            Box2 { s: [self.s[0], sm], t: [self.t[0], tm] },
            Box2 { s: [sm, self.s[1]], t: [self.t[0], tm] },
            Box2 { s: [sm, self.s[1]], t: [tm, self.t[1]] },
            Box2 { s: [self.s[0], sm], t: [tm, self.t[1]] },
        ]
    }
}

/// Gauss-Legendre on one box: the integrals of f and of |f| (componentwise).
fn box_rule<const N: usize>(
    p: &[[f64; 2]; 4],
    b: Box2,
    f: &impl Fn([f64; 2]) -> Result<[f64; N], InputError>,
) -> Result<([f64; N], [f64; N]), InputError> {
    let (x, w) = gauss();
    let (ds, dt) = (b.s[1] - b.s[0], b.t[1] - b.t[0]);
    let (mut sum, mut abs) = ([0.0; N], [0.0; N]);
    for (xi, wi) in x.iter().zip(&w) {
        for (xj, wj) in x.iter().zip(&w) {
            let (s, t) = (b.s[0] + xi * ds, b.t[0] + xj * dt);
            // Jacobian of the bilinear map at (s, t).
            let xs = [(1.0 - t) * (p[1][0] - p[0][0]) + t * (p[2][0] - p[3][0]), (1.0 - t) * (p[1][1] - p[0][1]) + t * (p[2][1] - p[3][1])];
            let xt = [(1.0 - s) * (p[3][0] - p[0][0]) + s * (p[2][0] - p[1][0]), (1.0 - s) * (p[3][1] - p[0][1]) + s * (p[2][1] - p[1][1])];
            let jac = (xs[0] * xt[1] - xs[1] * xt[0]) * ds * dt * wi * wj;
            let v = f(bilinear(p, s, t))?;
            for k in 0..N {
                sum[k] += jac * v[k];
                abs[k] += jac * v[k].abs();
            }
        }
    }
    Ok((sum, abs))
}

/// Adaptive integral of f over a box of the cell with corners p, to the absolute tolerance
/// `tol` per component.
fn integrate_box<const N: usize>(
    p: &[[f64; 2]; 4],
    b: Box2,
    whole: [f64; N],
    tol: [f64; N],
    depth: usize,
    f: &impl Fn([f64; 2]) -> Result<[f64; N], InputError>,
) -> Result<[f64; N], InputError> {
    let mut parts = [[0.0; N]; 4];
    let mut fine = [0.0; N];
    for (q, part) in b.quarters().iter().zip(parts.iter_mut()) {
        let (v, _) = box_rule(p, *q, f)?;
        *part = v;
        for k in 0..N {
            fine[k] += v[k];
        }
    }
    let converged = (0..N).all(|k| (fine[k] - whole[k]).abs() <= tol[k]);
    if converged || depth >= MAX_DEPTH {
        return Ok(fine);
    }
    let mut out = [0.0; N];
    for (q, part) in b.quarters().iter().zip(parts) {
        let v = integrate_box(p, *q, part, tol, depth + 1, f)?;
        for k in 0..N {
            out[k] += v[k];
        }
    }
    Ok(out)
}

/// Integral of f over the logical box `b` of the cell with corners p.
fn integrate<const N: usize>(
    p: &[[f64; 2]; 4],
    b: Box2,
    f: &impl Fn([f64; 2]) -> Result<[f64; N], InputError>,
) -> Result<[f64; N], InputError> {
    let (whole, scale) = box_rule(p, b, f)?;
    integrate_box(p, b, whole, scale.map(|a| RELATIVE * a), 0, f)
}

/// Adaptive Gauss-Legendre integral of a(x) along the segment from `from` to `to`, per unit
/// parameter (multiply by the component of `to - from` for the line integral).
fn edge_integral(from: [f64; 2], to: [f64; 2], a: &impl Fn([f64; 2]) -> f64) -> f64 {
    let (x, w) = gauss();
    let rule = |u0: f64, u1: f64| -> (f64, f64) {
        let (mut sum, mut abs) = (0.0, 0.0);
        for (xi, wi) in x.iter().zip(&w) {
            let u = u0 + xi * (u1 - u0);
            let v = a([from[0] + u * (to[0] - from[0]), from[1] + u * (to[1] - from[1])]);
            sum += wi * (u1 - u0) * v;
            abs += wi * (u1 - u0) * v.abs();
        }
        (sum, abs)
    };
    fn refine(rule: &impl Fn(f64, f64) -> (f64, f64), u0: f64, u1: f64, whole: f64, tol: f64, depth: usize) -> f64 {
        let um = 0.5 * (u0 + u1);
        let ((l, _), (r, _)) = (rule(u0, um), rule(um, u1));
        if ((l + r) - whole).abs() <= tol || depth >= MAX_EDGE_DEPTH {
            return l + r;
        }
        refine(rule, u0, um, l, tol, depth + 1) + refine(rule, um, u1, r, tol, depth + 1)
    }
    let (whole, scale) = rule(0.0, 1.0);
    refine(&rule, 0.0, 1.0, whole, RELATIVE * scale, 0)
}

/// The initial condition integrated over every cell and every dual cell of a mesh.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Integrals {
    /// int rho dV of each cell.
    pub mass: Vec<f64>,
    /// int p / (gamma - 1) dV of each cell (internal energy).
    pub internal: Vec<f64>,
    /// int B dV of each cell (= M_c V_c with M = B, Eq. 10); by Stokes from A_z where the
    /// scene gives it.
    pub flux: Vec3Field,
    /// int rho dV of each dual cell (the quarters of the cells around each vertex).
    pub vertex_mass: Vec<f64>,
    /// int rho u dV of each dual cell.
    pub momentum: Vec3Field,
}

/// The integrands at x (bad input unless the initial condition is physical there); the
/// in-plane field only where it does not come from A_z.
fn sample(init: &dyn InitialCondition, physics: &Physics, stokes: bool, x: [f64; 2]) -> Result<[f64; 8], InputError> {
    let (rho, p, u) = (init.density(x), init.pressure(x), init.velocity(x));
    let at = || format!("at ({:.4}, {:.4})", x[0], x[1]);
    if !(rho > 0.0 && rho.is_finite()) {
        return Err(InputError::new(format!("scene: initial density {rho} is not positive {}", at())));
    }
    if !(p >= 0.0 && p.is_finite()) {
        return Err(InputError::new(format!("scene: initial pressure {p} is negative {}", at())));
    }
    if !u.iter().all(|v| v.is_finite()) {
        return Err(InputError::new(format!("scene: initial velocity is not finite {}", at())));
    }
    let mut b = if physics.field.any() { init.field(x) } else { [0.0; 3] };
    if stokes {
        (b[0], b[1]) = (0.0, 0.0);
    }
    if !b.iter().all(|v| v.is_finite()) {
        return Err(InputError::new(format!("scene: initial field is not finite {}", at())));
    }
    Ok([rho, rho * u[0], rho * u[1], rho * u[2], p / (physics.gamma - 1.0), b[0], b[1], b[2]])
}

/// int B_x dV and int B_y dV of a cell from A_z by Stokes: -oint A dx and -oint A dy.
fn stokes(p: &[[f64; 2]; 4], a: &impl Fn([f64; 2]) -> f64) -> [f64; 2] {
    let mut out = [0.0; 2];
    for k in 0..4 {
        let (from, to) = (p[k], p[(k + 1) % 4]);
        let mean = edge_integral(from, to, a);
        out[0] -= mean * (to[0] - from[0]);
        out[1] -= mean * (to[1] - from[1]);
    }
    out
}

/// Integrate the initial condition over every cell and dual cell of `mesh`.
pub fn integrate_initial(mesh: &Mesh, init: &dyn InitialCondition, physics: &Physics) -> Result<Integrals, InputError> {
    let topo = &mesh.topo;
    let quarters = Box2 { s: [0.0, 1.0], t: [0.0, 1.0] }.quarters();
    let by_potential = physics.field.in_plane() && init.potential([mesh.x[0], mesh.y[0]]).is_some();
    // Per cell: the 8 sampled quantities over each logical quarter (corner k's quarter).
    let per_cell: Vec<[[f64; 8]; 4]> = (0..mesh.ncells())
        .into_par_iter()
        .map(|c| {
            let p = mesh.corners(c);
            let mut q = [[0.0; 8]; 4];
            for (k, b) in quarters.iter().enumerate() {
                q[k] = integrate(&p, *b, &|x| sample(init, physics, by_potential, x))?;
            }
            if by_potential {
                // The in-plane flux of the whole cell by Stokes (only the cell totals of the
                // flux are used).
                let f = stokes(&p, &|x| init.potential(x).unwrap_or(0.0));
                for k in 0..4 {
                    q[k][5] = 0.25 * f[0];
                    q[k][6] = 0.25 * f[1];
                }
            }
            Ok(q)
        })
        .collect::<Result<_, InputError>>()?;
    let mut out = Integrals {
        mass: vec![0.0; mesh.ncells()],
        internal: vec![0.0; mesh.ncells()],
        flux: Vec3Field::zeros(mesh.ncells()),
        vertex_mass: vec![0.0; mesh.nvertices()],
        momentum: Vec3Field::zeros(mesh.nvertices()),
    };
    for (c, q) in per_cell.iter().enumerate() {
        let total = |i: usize| q[0][i] + q[1][i] + q[2][i] + q[3][i];
        out.mass[c] = total(0);
        out.internal[c] = total(4);
        out.flux.set(c, [total(5), total(6), total(7)]);
    }
    for (v, inc) in topo.vertex_cells.iter().enumerate() {
        let (mut m, mut mom) = (0.0, [0.0; 3]);
        for (c, k) in inc.iter() {
            let q = &per_cell[c][k];
            m += q[0];
            for d in 0..3 {
                mom[d] += q[1 + d];
            }
        }
        out.vertex_mass[v] = m;
        out.momentum.set(v, mom);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Boundaries, Side};
    use crate::state::FieldKind;

    /// rho = 4 + exp(x) sin(3 y) (smooth) or a jump at x = 0.6 (a cell edge of the mesh below),
    /// u = (y, x^2, 1), p = 1 + x y, A_z = x^2 y + sin(y).
    struct Test {
        jump: bool,
    }

    impl InitialCondition for Test {
        fn density(&self, x: [f64; 2]) -> f64 {
            if self.jump {
                if x[0] < 0.6 {
                    1.0
                } else {
                    4.0
                }
            } else {
                4.0 + x[0].exp() * (3.0 * x[1]).sin()
            }
        }
        fn pressure(&self, x: [f64; 2]) -> f64 {
            1.0 + x[0] * x[1]
        }
        fn velocity(&self, x: [f64; 2]) -> [f64; 3] {
            [x[1], x[0] * x[0], 1.0]
        }
        fn field(&self, x: [f64; 2]) -> [f64; 3] {
            [x[0] * x[0] + x[1].cos(), -2.0 * x[0] * x[1], 0.5]
        }
        fn potential(&self, x: [f64; 2]) -> Option<f64> {
            Some(x[0] * x[0] * x[1] + x[1].sin())
        }
    }

    fn mesh() -> Mesh {
        Mesh::uniform(6, 5, [[0.0, 1.2], [-0.5, 0.5]], Boundaries { x: [Side::Wall; 2], y: [Side::Periodic; 2] })
    }

    fn physics() -> Physics {
        Physics { gamma: 1.4, gravity: None, mu: None, lambda: None, eta: None, field: FieldKind::InPlane }
    }

    /// int over [x0, x1] x [y0, y1] of f(x) g(y) from antiderivatives.
    fn box_integral(fx: impl Fn(f64) -> f64, gy: impl Fn(f64) -> f64, x: [f64; 2], y: [f64; 2]) -> f64 {
        (fx(x[1]) - fx(x[0])) * (gy(y[1]) - gy(y[0]))
    }

    fn cell_box(m: &Mesh, c: usize) -> ([f64; 2], [f64; 2]) {
        let p = m.corners(c);
        ([p[0][0], p[2][0]], [p[0][1], p[2][1]])
    }

    #[test]
    fn smooth_data_to_1e_10_of_the_closed_form() {
        let (m, physics) = (mesh(), physics());
        let q = integrate_initial(&m, &Test { jump: false }, &physics).unwrap();
        for c in 0..m.ncells() {
            let (x, y) = cell_box(&m, c);
            let area = (x[1] - x[0]) * (y[1] - y[0]);
            let mass = 4.0 * area + box_integral(f64::exp, |y| -(3.0 * y).cos() / 3.0, x, y);
            assert!((q.mass[c] - mass).abs() < 1e-10 * mass, "cell {c}: {} vs {mass}", q.mass[c]);
            let internal = (area + box_integral(|x| x * x / 2.0, |y| y * y / 2.0, x, y)) / 0.4;
            assert!((q.internal[c] - internal).abs() < 1e-10 * internal.abs());
            // Stokes from A_z against the closed form of int B dV.
            let bx = box_integral(|x| x * x * x / 3.0, |y| y, x, y) + box_integral(|x| x, f64::sin, x, y);
            let by = -box_integral(|x| x * x, |y| y * y / 2.0, x, y);
            let f = q.flux.get(c);
            assert!((f[0] - bx).abs() < 1e-12 * area && (f[1] - by).abs() < 1e-12 * area, "{f:?} vs {bx}, {by}");
            assert!((f[2] - 0.5 * area).abs() < 1e-15);
        }
        // Dual cells: the quarters of the cells around each vertex, e.g. the momentum
        // int rho u_y over the dual cell of an interior vertex.
        let v = m.topo.vertex(3, 2);
        let (xv, yv) = (m.x[v], m.y[v]);
        let (x, y) = ([xv - 0.1, xv + 0.1], [yv - 0.1, yv + 0.1]);
        let area = 0.04;
        let mass = 4.0 * area + box_integral(f64::exp, |y| -(3.0 * y).cos() / 3.0, x, y);
        assert!((q.vertex_mass[v] - mass).abs() < 1e-10 * mass);
        let uy = 4.0 * box_integral(|x| x * x * x / 3.0, |y| y, x, y)
            + box_integral(|x| (x * x - 2.0 * x + 2.0) * x.exp(), |y| -(3.0 * y).cos() / 3.0, x, y);
        assert!((q.momentum.y[v] - uy).abs() < 1e-10 * uy.abs(), "{} vs {uy}", q.momentum.y[v]);
    }

    #[test]
    fn piecewise_constant_data_with_jumps_on_cell_edges_are_exact() {
        let (m, physics) = (mesh(), physics());
        let q = integrate_initial(&m, &Test { jump: true }, &physics).unwrap();
        for c in 0..m.ncells() {
            let (x, y) = cell_box(&m, c);
            let rho = if x[0] < 0.6 { 1.0 } else { 4.0 };
            let exact = rho * (x[1] - x[0]) * (y[1] - y[0]);
            assert!((q.mass[c] - exact).abs() <= 4.0 * f64::EPSILON * exact, "cell {c}: {} vs {exact}", q.mass[c]);
        }
        // A dual cell across the jump: half of it at each density.
        let v = m.topo.vertex(3, 2);
        assert!((q.vertex_mass[v] - 0.5 * 0.04 * (1.0 + 4.0)).abs() < 1e-15);
    }

    #[test]
    fn gauss_rule_integrates_polynomials_of_degree_seven() {
        let (x, w) = gauss();
        for d in 0..8 {
            let v: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(d)).sum();
            assert!((v - 1.0 / (d as f64 + 1.0)).abs() < 1e-15, "degree {d}: {v}");
        }
    }

    #[test]
    fn edge_integral_of_a_kink_converges() {
        // |u - 1/3| on [0, 1]: 5/18.
        let v = edge_integral([0.0, 0.0], [1.0, 0.0], &|x| (x[0] - 1.0 / 3.0).abs());
        assert!((v - 5.0 / 18.0).abs() < 1e-14, "{v}");
    }
}
