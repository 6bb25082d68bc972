//! Implicit total pressure (gas + magnetic + bulk viscous) of the theta scheme.
//!
//! With the corner vectors D_cv = a_cv, vertex masses M (walls remove the constrained
//! components) and the explicit vertex forces f:
//!   u^{n+1} = u^n + dt M^-1 (D^T p* + f),
//!   p*      = p^n - K' D u^{n+1},   K'_c = (theta dt rho c^2 + lambda rho) / V_c,
//! where c^2 = gamma p / rho + B^2 / rho is the fast-magnetosonic stiffness. Eliminating
//! u^{n+1} gives the symmetric positive-definite cell system
//!   (K'^-1 + dt D M^-1 D^T) p* = K'^-1 p^n - D (u^n + dt M^-1 f),
//! so that the step is not limited by the sound or fast speed.
//!
//! Below an acoustic Courant number of about 0.4 the matrix is diagonally dominant (nearly
//! K'^-1) and conjugate gradients preconditioned with a symmetric Gauss-Seidel sweep solve it
//! to round-off in a few iterations, with no factor ([`DOMINANT`]). Otherwise: the matrix
//! changes little from step to step (the Eulerian mesh is fixed; dt, K' and M move with the
//! flow), so it is not refactorised every step: conjugate gradients preconditioned with the
//! factor of an earlier step's matrix solve it to round-off in a few iterations, and the matrix
//! is refactorised when they take more than [`REFACTOR_AFTER`] iterations, and solved directly
//! for a while where even a factor one step old is not close enough ([`Plan`]).

use crate::mesh::{FixedGeometry, Geometry, Topology};
use crate::parallel;
pub use crate::scene::file::PressureSolve;
use crate::solvers::gauss_seidel::{GaussSeidel, Grid};
use crate::solvers::{colour_dissection, CgReport, FactorSize, NotPositiveDefinite, Pattern, SparseCholesky};
use crate::state::Vec3Field;
use std::sync::Arc;

pub struct PressureSystem {
    topo: Arc<Topology>,
    /// The terms of every value of the matrix.
    terms: Terms,
    solver: SparseCholesky,
    rhs: Vec<f64>,
    how: PressureSolve,
    plan: Plan,
    counts: SolveCounts,
    /// The sweep that preconditions the diagonally dominant systems (with `Reuse`).
    smoother: Option<GaussSeidel>,
}

/// Matrix values at least this many are assembled in parallel (the same arithmetic either way).
const PARALLEL_VALUES: usize = 16384;

/// One term dt / m_v (a_kv . a_lv) of a value of dt D M^-1 D^T: the vertex v and its two
/// (incident cell, corner) pairs k and l.
#[derive(Clone, Copy, Debug)]
struct Term {
    vertex: u32,
    cells: [u32; 2],
    corners: [u8; 2],
}

/// The terms of each matrix value (`terms[start[e]..start[e + 1]]` for value e) in the order
/// of a scatter over the vertices, and the cell whose K'^-1 the value starts from (diagonal
/// values; `u32::MAX` for the others): each value is summed on its own, in parallel, with the
/// bits of the scatter.
#[derive(Clone, Debug)]
struct Terms {
    start: Vec<u32>,
    terms: Vec<Term>,
    diagonal_of: Vec<u32>,
}

impl Terms {
    /// Every term dt / m_v (a_kv . a_lv) of the lower triangle in the order of a scatter over
    /// the vertices, but those that the fixed geometry `fixed` makes zero: on a square-celled
    /// Cartesian mesh the corner vectors of the cells on either side of an edge are orthogonal
    /// at its vertices, so that the red cells (i + j even) couple only to red ones, and the
    /// black to black, but along walls (there the constrained component drops out).
    fn scatter_order(topo: &Topology, fixed: Option<FixedGeometry>) -> Vec<Term> {
        let mut terms = Vec::new();
        for (v, inc) in topo.vertex_cells.iter().enumerate() {
            let fix = topo.constraint[v].fix;
            for k in 0..inc.len {
                for l in 0..inc.len {
                    let (ck, cl) = (inc.cell[k], inc.cell[l]);
                    let zero = |g: FixedGeometry| g.orthogonal((ck, inc.corner[k]), (cl, inc.corner[l]), [!fix[0], !fix[1]]);
                    if ck >= cl && (ck == cl || !fixed.is_some_and(zero)) {
                        terms.push(Term {
                            vertex: v as u32,
                            cells: [ck as u32, cl as u32],
                            corners: [inc.corner[k] as u8, inc.corner[l] as u8],
                        });
                    }
                }
            }
        }
        terms
    }

    /// The terms (in the scatter's order) grouped by the value of `pattern` they add to.
    fn new(nc: usize, terms: Vec<Term>, pattern: &Pattern) -> Terms {
        let nnz = pattern.nnz();
        let mut by_value: Vec<(usize, Term)> =
            terms.into_iter().map(|t| (pattern.position(t.cells[0] as usize, t.cells[1] as usize), t)).collect();
        // A stable sort keeps each value's terms in the scatter's order.
        by_value.sort_by_key(|&(e, _)| e);
        let mut start = vec![0u32; nnz + 1];
        for &(e, _) in &by_value {
            start[e + 1] += 1;
        }
        for e in 0..nnz {
            start[e + 1] += start[e];
        }
        let mut diagonal_of = vec![u32::MAX; nnz];
        for c in 0..nc {
            diagonal_of[pattern.position(c, c)] = c as u32;
        }
        Terms { start, terms: by_value.into_iter().map(|(_, t)| t).collect(), diagonal_of }
    }
}

/// Relative residual ||b - A p*|| / ||b|| at which the preconditioned iteration stops: that of
/// the direct solve is 1e-16 to 1e-15 here, and 32 eps keeps the increments below the
/// pressures' last digits.
pub const TOLERANCE: f64 = 32.0 * f64::EPSILON;

/// A solve that needs more iterations than this makes the next one refactorise. An iteration
/// (two triangular solves with the factor and a product with the matrix) costs about a
/// quarter of a numeric factorisation and its solves at 256^2 cells and a seventh at 1024^2
/// (`cargo bench --bench phases -- pressure`, one thread: factorisation 55 ms and 1.74 s,
/// triangular solves 16 ms and 296 ms). Step after step the iteration reaches [`TOLERANCE`] in
/// 3 iterations, and in 4 once the factor is a few steps old (field loop, Rayleigh-Taylor).
pub const REFACTOR_AFTER: usize = 4;

/// A solve that has not converged after this many iterations refactorises at once.
pub const MAX_ITERATIONS: usize = 8;

/// A matrix whose off-diagonal absolute row sums are at most this fraction of its diagonal is
/// solved by conjugate gradients preconditioned with a symmetric Gauss-Seidel sweep, without a
/// factor (at an acoustic Courant number of 0.3 the fraction is ~0.25). Field loop 128 x 64
/// (acoustic Courant 0.29, 2 threads): 3 iterations a solve, the pressure phase 2.8 ms a step
/// against 3.65-4.14 ms with the reused factor (interleaved runs); from a fraction ~0.7
/// (Courant 0.6) the sweep needs about twice the iterations and the factor is the better bet.
pub const DOMINANT: f64 = 0.5;

/// A sweep-preconditioned solve that has not converged after this many iterations is
/// handed to the factor.
pub const SMOOTHED_MAX_ITERATIONS: usize = 12;

/// How the pressure system has been solved so far.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SolveCounts {
    pub solves: usize,
    pub factorisations: usize,
    pub iterations: usize,
}

/// Longest run of direct solves after the iteration has failed on a fresh factor.
pub const MAX_BACKOFF: usize = 64;

/// When the next solves refactorise. Where the matrix changes too fast for a factor one step
/// old (a shock), the iteration is not tried again for 1, 2, 4, ... [`MAX_BACKOFF`] solves.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Plan {
    /// Solves since the last factorisation.
    pub age: usize,
    /// Direct solves to come before the iteration is tried again.
    pub direct: usize,
    /// The length of the last such run.
    pub backoff: usize,
}

impl Plan {
    /// After an iteration that took `iterations` (or did not converge).
    fn iterated(&mut self, iterations: usize, converged: bool) {
        if converged && iterations <= REFACTOR_AFTER {
            self.backoff = 0;
        } else if self.age == 1 || !converged {
            self.backoff = (2 * self.backoff).clamp(1, MAX_BACKOFF);
            self.direct = self.backoff;
        } else {
            self.direct = 1;
        }
    }
}

/// What a checkpoint keeps of the system between steps: the matrix whose factor preconditions
/// the next solve, and the plan of the next solves.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SavedSystem {
    pub factored: Option<Vec<f64>>,
    pub plan: Plan,
    pub counts: SolveCounts,
}

impl PressureSystem {
    /// The system eliminated in the nested-dissection order of the cell grid: its factorisation
    /// is 18-25% faster than in faer's minimum-degree order at 256^2 and 1024^2 (notes/pressure.md).
    /// On a mesh that stays put, `fixed` is its geometry: the values that it makes zero are
    /// left out of the pattern, and the red and the black cells are dissected apart (at 256^2,
    /// periodic: 4.0e8 -> 1.1e8 operations a factorisation, into two blocks; walls in x:
    /// 2.5e8 -> 1.4e8).
    pub fn new(topo: Arc<Topology>, how: PressureSolve, fixed: Option<FixedGeometry>) -> PressureSystem {
        let nc = topo.ncells();
        let terms = Terms::scatter_order(&topo, fixed);
        let pattern = Pattern::from_entries(nc, terms.iter().map(|t| (t.cells[0] as usize, t.cells[1] as usize)));
        let terms = Terms::new(nc, terms, &pattern);
        let grid = Grid { extent: topo.axes.map(|a| a.cells), periodic: topo.axes.map(|a| a.periodic) };
        let order = colour_dissection(grid.extent, grid.periodic, terms.terms.iter().map(|t| (t.cells[0] as usize, t.cells[1] as usize)));
        let smoother = (how == PressureSolve::Reuse).then(|| GaussSeidel::new(&pattern, grid));
        PressureSystem {
            smoother,
            solver: SparseCholesky::with_order(pattern, Some(&order)),
            terms,
            rhs: vec![0.0; nc],
            how,
            plan: Plan::default(),
            counts: SolveCounts::default(),
            topo,
        }
    }

    /// Solves, factorisations and preconditioned iterations so far.
    pub fn counts(&self) -> SolveCounts {
        self.counts
    }

    /// The state a resumed run needs for the same bits.
    pub fn save(&self) -> SavedSystem {
        SavedSystem { factored: self.solver.factored_values().map(<[f64]>::to_vec), plan: self.plan, counts: self.counts }
    }

    /// Continue from [`Self::save`]: the same factor, bit for bit.
    pub fn restore(&mut self, saved: &SavedSystem) -> Result<(), &'static str> {
        if let Some(values) = &saved.factored {
            if values.len() != self.solver.values.len() {
                return Err("the pressure system");
            }
            self.solver.factorize_values(values).map_err(|_| "the saved pressure matrix")?;
        }
        self.plan = saved.plan;
        self.counts = saved.counts;
        Ok(())
    }

    /// Size of the factor of the system.
    pub fn factor_size(&self) -> FactorSize {
        self.solver.factor_size()
    }

    /// Solve for p* given p^n (total), K', vertex masses, the constrained predictor
    /// w = u^n + dt M^-1 f (in-plane components) and the step. Returns p* in `pstar`.
    #[allow(clippy::too_many_arguments)]
    pub fn solve(
        &mut self,
        geom: &Geometry,
        dt: f64,
        stiffness: &[f64],
        p_old: &[f64],
        vmass: &[f64],
        predictor: &Vec3Field,
        pstar: &mut [f64],
    ) -> Result<(), NotPositiveDefinite> {
        self.assemble(geom, dt, stiffness, vmass);
        self.right_hand_side(geom, stiffness, p_old, predictor);
        self.counts.solves += 1;
        self.plan.age += 1;
        if let Some(gs) = self.smoother.as_mut() {
            if gs.dominance(&self.solver.values) <= DOMINANT {
                gs.take(&self.solver.values);
                pstar.copy_from_slice(p_old);
                let report = gs.solve(&self.rhs, pstar, TOLERANCE, SMOOTHED_MAX_ITERATIONS);
                self.counts.iterations += report.iterations;
                if report.converged {
                    return Ok(());
                }
            }
        }
        if self.how == PressureSolve::Reuse && self.solver.factored_values().is_some() && self.plan.direct == 0 {
            // From p^n: p* = p^n - K' D u^{n+1} differs from it by the step's compression.
            let report = self.iterate(p_old, pstar);
            self.counts.iterations += report.iterations;
            self.plan.iterated(report.iterations, report.converged);
            if report.converged {
                return Ok(());
            }
        }
        self.factorize()?;
        self.counts.factorisations += 1;
        self.plan.age = 0;
        self.plan.direct = self.plan.direct.saturating_sub(1);
        self.solver.solve_in_place(&mut self.rhs);
        pstar.copy_from_slice(&self.rhs);
        Ok(())
    }

    /// Conjugate gradients preconditioned with the last factor, for the assembled matrix and
    /// right-hand side, from `guess` into `pstar`.
    pub fn iterate(&mut self, guess: &[f64], pstar: &mut [f64]) -> CgReport {
        pstar.copy_from_slice(guess);
        self.solver.solve_preconditioned(&self.rhs, pstar, TOLERANCE, MAX_ITERATIONS)
    }

    /// Numeric factorisation of the assembled matrix.
    pub fn factorize(&mut self) -> Result<(), NotPositiveDefinite> {
        self.solver.factorize()
    }

    /// p* from the factorised matrix: the right-hand side and the triangular solves.
    pub fn substitute(&mut self, geom: &Geometry, stiffness: &[f64], p_old: &[f64], predictor: &Vec3Field, pstar: &mut [f64]) {
        self.right_hand_side(geom, stiffness, p_old, predictor);
        self.solver.solve_in_place(&mut self.rhs);
        pstar.copy_from_slice(&self.rhs);
    }

    /// The right-hand side K'^-1 p^n - D w.
    pub fn right_hand_side(&mut self, geom: &Geometry, stiffness: &[f64], p_old: &[f64], predictor: &Vec3Field) {
        let topo = &self.topo;
        for c in 0..topo.ncells() {
            let a = &geom.corner[c];
            let vs = &topo.cell_vertices[c];
            let mut div = 0.0;
            for k in 0..4 {
                div += a[k][0] * predictor.x[vs[k]] + a[k][1] * predictor.y[vs[k]];
            }
            self.rhs[c] = p_old[c] / stiffness[c] - div;
        }
    }

    /// The matrix K'^-1 + dt D M^-1 D^T of the current geometry and stiffness.
    pub fn assemble(&mut self, geom: &Geometry, dt: f64, stiffness: &[f64], vmass: &[f64]) {
        let (topo, t) = (&self.topo, &self.terms);
        let value = |(e, out): (usize, &mut f64)| {
            let c = t.diagonal_of[e];
            let mut sum = if c != u32::MAX { 1.0 / stiffness[c as usize] } else { 0.0 };
            for term in &t.terms[t.start[e] as usize..t.start[e + 1] as usize] {
                let v = term.vertex as usize;
                let fix = topo.constraint[v].fix;
                let w = dt / vmass[v];
                let ak = geom.corner[term.cells[0] as usize][term.corners[0] as usize];
                let al = geom.corner[term.cells[1] as usize][term.corners[1] as usize];
                let mut s = 0.0;
                for d in 0..2 {
                    if !fix[d] {
                        s += ak[d] * al[d];
                    }
                }
                sum += w * s;
            }
            *out = sum;
        };
        parallel::for_each_indexed(&mut self.solver.values, PARALLEL_VALUES, value);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::{Boundaries, Mesh, Side};

    type Inputs = (PressureSystem, Geometry, f64, [Vec<f64>; 3], Vec3Field);

    /// The system of an `n[0] x n[1]` mesh of unit density and sound speed at acoustic Courant
    /// number `courant` (the Laplacian part beside K'^-1 grows as its square), with a pressure
    /// and a velocity that vary from cell to cell; periodic in x, walls in y.
    fn system(n: [usize; 2], courant: f64, how: PressureSolve) -> Inputs {
        let bounds = Boundaries { x: [Side::Periodic, Side::Periodic], y: [Side::Wall, Side::Wall] };
        system_on(Mesh::uniform(n[0], n[1], [[0.0, 1.0], [0.0, 0.7]], bounds), courant, how, true)
    }

    /// The same on a given mesh, pruned by its geometry where `prune`.
    fn system_on(mesh: Mesh, courant: f64, how: PressureSolve, prune: bool) -> Inputs {
        let geom = Geometry::new(&mesh);
        let h = geom.spacing.iter().copied().fold(f64::INFINITY, f64::min);
        let dt = courant * h;
        let (nc, nv) = (mesh.ncells(), mesh.nvertices());
        let wobble = |k: usize, a: f64| 1.0 + a * ((k as f64) * 0.37).sin();
        let stiffness = (0..nc).map(|c| dt * wobble(c, 0.2) / geom.volume[c]).collect();
        let p_old = (0..nc).map(|c| wobble(c, 0.1)).collect();
        let vmass =
            (0..nv).map(|v| mesh.topo.vertex_cells[v].iter().map(|(c, _)| 0.25 * geom.volume[c]).sum::<f64>() * wobble(v, 0.3)).collect();
        let mut predictor = Vec3Field::zeros(nv);
        for v in 0..nv {
            let mut w = [(mesh.y[v] * 9.0).sin(), (mesh.x[v] * 7.0).cos(), 0.0];
            mesh.topo.constraint[v].apply(&mut w);
            predictor.set(v, w);
        }
        (
            PressureSystem::new(mesh.topo.clone(), how, prune.then(|| FixedGeometry::of(&mesh, &geom))),
            geom,
            dt,
            [stiffness, p_old, vmass],
            predictor,
        )
    }

    /// Below an acoustic Courant number of ~0.4 the sweep-preconditioned iteration reaches the
    /// tolerance from a poor guess in a few iterations with no factor (a symmetric sweep on a
    /// matrix of dominance ~0.25 leaves ~0.25^2 of the error, so ~25 digits in 6-8), agrees
    /// with the direct solve to round-off and gives the same bits on 1 and 2 threads (its loops
    /// run in parallel from 4096 rows a colour); above it the factor solves, as before.
    #[test]
    fn the_sweep_preconditioned_solve_agrees_with_the_direct_one() {
        for (n, courant, most) in [([24, 17], 0.3, 8), ([97, 70], 0.3, 8), ([160, 110], 0.3, 8), ([97, 70], 2.0, 0)] {
            let solve = |how: PressureSolve, threads: usize| {
                let (mut sys, geom, dt, [k, p, m], w) = system(n, courant, how);
                let mut out = vec![0.0; k.len()];
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
                pool.install(|| sys.solve(&geom, dt, &k, &p, &m, &w, &mut out)).expect("positive definite");
                (out, sys.counts())
            };
            let (direct, _) = solve(PressureSolve::Direct, 1);
            let (swept, counts) = solve(PressureSolve::Reuse, 1);
            let (swept2, _) = solve(PressureSolve::Reuse, 2);
            let scale = direct.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let err = direct.iter().zip(&swept).fold(0.0f64, |a, (d, g)| a.max((d - g).abs()));
            assert_eq!(swept, swept2, "{n:?} Courant {courant}: 1 and 2 threads");
            assert_eq!(counts.factorisations, usize::from(most == 0), "{n:?} Courant {courant}: {counts:?}");
            assert!(counts.iterations <= most && (most == 0 || counts.iterations > 0), "{n:?} Courant {courant}: {counts:?}");
            assert!(err <= 1e-12 * scale, "{n:?} Courant {courant}: error {err:e} of {scale:e}");
        }
    }

    /// On square cells (a spacing of 0.08, which the positions round) the values that couple
    /// the red and the black cells are round-off of zero and left out: the solution is that of
    /// the whole matrix to round-off, in a factor of far fewer operations; periodic, the two
    /// colours are two blocks, solved side by side with the same bits on 1 and 2 threads.
    /// Rectangular cells keep every value.
    #[test]
    fn square_cells_split_the_system_by_colour_with_the_same_solution() {
        let periodic = [Side::Periodic, Side::Periodic];
        let walls = [Side::Wall, Side::Wall];
        for (x, extent, blocks, fewer) in [(periodic, 4.0, 2, 3.0), (walls, 4.0, 1, 1.4), (periodic, 3.0, 1, 1.0)] {
            let mesh = || Mesh::uniform(50, 50, [[0.0, extent], [0.0, 4.0]], Boundaries { x, y: periodic });
            let solve = |prune: bool, threads: usize| {
                let (mut sys, geom, dt, [k, p, m], w) = system_on(mesh(), 2.0, PressureSolve::Direct, prune);
                let mut out = vec![0.0; k.len()];
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("pool");
                pool.install(|| sys.solve(&geom, dt, &k, &p, &m, &w, &mut out)).expect("positive definite");
                (out, sys.solver.blocks(), sys.factor_size(), sys.solver.pattern().nnz())
            };
            let ((whole, one, full, nnz_full), (split, parts, pruned, nnz)) = (solve(false, 1), solve(true, 1));
            assert_eq!(split, solve(true, 2).0, "x {x:?}, {extent} wide: 1 and 2 threads");
            let scale = whole.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            let err = whole.iter().zip(&split).fold(0.0f64, |a, (u, v)| a.max((u - v).abs()));
            let label = format!("x {x:?}, {extent} wide");
            assert!(err <= 1e-13 * scale, "{label}: {err:e} of {scale:e}");
            assert_eq!((one, parts), (1, blocks), "{label}");
            assert!(full.flops >= fewer * pruned.flops, "{label}: {full:?} against {pruned:?}");
            assert_eq!(nnz == nnz_full, fewer == 1.0, "{label}: {nnz} of {nnz_full} values");
        }
    }

    #[test]
    fn the_plan_backs_off_where_a_fresh_factor_is_not_close_enough_and_returns_where_it_is() {
        let mut plan = Plan { age: 1, ..Plan::default() };
        // A fresh factor that needs too many iterations: 1, 2, 4 direct solves, doubling.
        for expected in [1, 2, 4] {
            plan.iterated(REFACTOR_AFTER + 1, true);
            assert_eq!(plan.direct, expected);
            plan.direct = 0;
        }
        // No convergence doubles it too, up to the cap.
        for _ in 0..10 {
            plan.iterated(MAX_ITERATIONS, false);
            plan.direct = 0;
        }
        assert_eq!(plan.backoff, MAX_BACKOFF);
        // A cheap iteration ends the back-off; an old factor that has drifted is refactorised once.
        plan.iterated(REFACTOR_AFTER, true);
        assert_eq!((plan.direct, plan.backoff), (0, 0));
        plan.age = 7;
        plan.iterated(REFACTOR_AFTER + 1, true);
        assert_eq!((plan.direct, plan.backoff), (1, 0));
    }
}
