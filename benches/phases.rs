//! The core phases of one step, apart: the projection solve (Eqs. 11-12), the vector
//! potential, the implicit pressure solve, the rest of the Lagrangean phase, and the
//! diagnostics of a history row; at 64^2, 256^2 and 1024^2 cells on 1 and 2 threads.
//!
//! The scene is the magnetic Rayleigh-Taylor problem (`rt`: in-plane field, gravity, walls in
//! x, periodic in y) on an n x n mesh with a large interface perturbation, a magnetization that
//! is not solenoidal (as FLIP's particles give it) and resistivity, so that every phase does
//! its full work. The state is sampled point-wise from the scene; no back end is involved.
//!
//! `cargo bench -p flipmhd --bench phases` (all, a few minutes); a filter such as
//! `cargo bench -p flipmhd --bench phases -- pressure/.*/256` runs one group and size.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode};
use flipmhd::diagnostics::{enstrophy, grid_totals, Diagnostics};
use flipmhd::lagrangean::pressure::{PressureSolve, PressureSystem};
use flipmhd::lagrangean::{LagrangeanPhase, StepParams};
use flipmhd::mesh::{centroid, FixedGeometry, Geometry, Mesh};
use flipmhd::projection::Projection;
use flipmhd::scene::{file, resolve, Settings};
use flipmhd::state::{GridState, Vec3Field};
use std::time::Duration;

const SCENE: &str = r#"
[scene]
generator = "rt"
[scene.params]
amplitude = 0.05
[physics]
eta = 1e-3
"#;

const SIZES: [usize; 3] = [64, 256, 1024];
const THREADS: [usize; 2] = [1, 2];

/// Everything the phases read: the mesh, the state and the solvers built on them.
struct Fixture {
    settings: Settings,
    mesh: Mesh,
    geom: Geometry,
    grid: GridState,
    projection: Projection,
    dt: f64,
}

fn fixture(n: usize) -> Fixture {
    let sets = vec![format!("mesh.nx={n}"), format!("mesh.ny={n}")];
    let resolved = resolve(&file::parse("phases", SCENE, &sets).expect("scene")).expect("resolved");
    let (settings, scene) = (resolved.settings, resolved.scene);
    let mesh = settings.mesh();
    let geom = Geometry::new(&mesh);
    let physics = &settings.physics;
    let mut grid = GridState::new(mesh.ncells(), mesh.nvertices());
    for c in 0..mesh.ncells() {
        let x = centroid(&mesh.corners(c));
        let rho = scene.density(x);
        grid.cmass[c] = rho * geom.volume[c];
        grid.eint[c] = physics.internal_energy(rho, scene.pressure(x));
        let b = scene.field(x);
        grid.b.set(c, b);
        // A magnetization with a gradient part, as the particles give it.
        let bump = 0.1 * b[1] * (x[0]).sin() * (2.0 * x[1]).cos();
        grid.m.set(c, [b[0] + bump, b[1] - bump, b[2]]);
    }
    for v in 0..mesh.nvertices() {
        grid.u.set(v, scene.velocity([mesh.x[v], mesh.y[v]]));
        grid.vmass[v] = mesh.topo.vertex_cells[v].iter().map(|(c, _)| 0.25 * grid.cmass[c]).sum();
    }
    let mut projection = Projection::new(&mesh, &geom, settings.phi_dirichlet, true).expect("projection");
    let mut b = grid.b.clone();
    projection.project(&geom, &grid.m, &mut b);
    grid.b = b;
    let h = geom.spacing.iter().copied().fold(f64::INFINITY, f64::min);
    let umax = (0..mesh.nvertices()).map(|v| grid.u.get(v)[0].hypot(grid.u.get(v)[1])).fold(0.0, f64::max);
    let dt = (0.5 * h / umax).min(settings.method.dt_max.unwrap_or(f64::INFINITY));
    Fixture { settings, mesh, geom, grid, projection, dt }
}

/// Run `f` in a pool of `threads` threads.
fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool")
}

fn configure(group: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>, n: usize) {
    group.sample_size(10).warm_up_time(Duration::from_millis(500));
    group.measurement_time(Duration::from_secs(if n >= 1024 { 8 } else { 2 }));
    if n >= 1024 {
        group.sampling_mode(SamplingMode::Flat);
    }
}

fn projection(c: &mut Criterion) {
    let mut group = c.benchmark_group("projection");
    for n in SIZES {
        configure(&mut group, n);
        let mut f = fixture(n);
        let mut b = f.grid.b.clone();
        let mut az = vec![0.0; f.mesh.nvertices()];
        for threads in THREADS {
            let pool = pool(threads);
            group.bench_function(BenchmarkId::new(format!("project/{threads}t"), n), |bench| {
                pool.install(|| bench.iter(|| f.projection.project(&f.geom, &f.grid.m, &mut b)))
            });
            group.bench_function(BenchmarkId::new(format!("vector_potential/{threads}t"), n), |bench| {
                pool.install(|| bench.iter(|| f.projection.vector_potential(&f.mesh, &f.geom, &f.grid.b, &mut az)))
            });
        }
    }
    group.finish();
}

/// The inputs of the pressure solve as the Lagrangean phase forms them.
struct PressureInputs {
    stiffness: Vec<f64>,
    ptot: Vec<f64>,
    predictor: Vec3Field,
}

fn pressure_inputs(f: &Fixture) -> PressureInputs {
    let physics = &f.settings.physics;
    let nc = f.mesh.ncells();
    let (mut stiffness, mut ptot) = (vec![0.0; nc], vec![0.0; nc]);
    for c in 0..nc {
        let vol = f.geom.volume[c];
        let rho = f.grid.cmass[c] / vol;
        let p = physics.pressure(rho, f.grid.eint[c]);
        let b = f.grid.b.get(c);
        let b2 = b[0] * b[0] + b[1] * b[1] + b[2] * b[2];
        ptot[c] = p + 0.5 * b2;
        stiffness[c] = f.dt * (physics.gamma * p + b2) / vol;
    }
    let g = physics.gravity.unwrap_or([0.0; 2]);
    let mut predictor = f.grid.u.clone();
    for v in 0..f.mesh.nvertices() {
        let mut w = predictor.get(v);
        w[0] += f.dt * g[0];
        w[1] += f.dt * g[1];
        f.mesh.topo.constraint[v].apply(&mut w);
        predictor.set(v, w);
    }
    PressureInputs { stiffness, ptot, predictor }
}

/// The pressure solve as a step does it (`solve`: the same matrix every time here, so after the
/// first it iterates once on its own factor), its parts apart (assembly, numeric
/// factorisation, triangular solves), and the preconditioned iteration on a nearby factor.
fn pressure(c: &mut Criterion) {
    let mut group = c.benchmark_group("pressure");
    for n in SIZES {
        configure(&mut group, n);
        let f = fixture(n);
        let inputs = pressure_inputs(&f);
        let mut sys = PressureSystem::new(f.mesh.topo.clone(), PressureSolve::Reuse, Some(FixedGeometry::of(&f.mesh, &f.geom)));
        let mut pstar = vec![0.0; f.mesh.ncells()];
        for threads in THREADS {
            let pool = pool(threads);
            let (stiffness, vmass) = (&inputs.stiffness, &f.grid.vmass);
            group.bench_function(BenchmarkId::new(format!("solve/{threads}t"), n), |bench| {
                pool.install(|| {
                    bench.iter(|| {
                        sys.solve(&f.geom, f.dt, stiffness, &inputs.ptot, vmass, &inputs.predictor, &mut pstar).expect("positive definite")
                    })
                })
            });
            group.bench_function(BenchmarkId::new(format!("assemble/{threads}t"), n), |bench| {
                pool.install(|| bench.iter(|| sys.assemble(&f.geom, f.dt, stiffness, vmass)))
            });
            group.bench_function(BenchmarkId::new(format!("factorize/{threads}t"), n), |bench| {
                pool.install(|| bench.iter(|| sys.factorize().expect("positive definite")))
            });
            group.bench_function(BenchmarkId::new(format!("substitute/{threads}t"), n), |bench| {
                pool.install(|| bench.iter(|| sys.substitute(&f.geom, stiffness, &inputs.ptot, &inputs.predictor, &mut pstar)))
            });
            // The step's usual path: the factor is of an earlier matrix (here one whose K' is 1%
            // larger), which preconditions conjugate gradients on the current one.
            let earlier: Vec<f64> = stiffness.iter().map(|k| 1.01 * k).collect();
            sys.assemble(&f.geom, f.dt, &earlier, vmass);
            sys.factorize().expect("positive definite");
            sys.assemble(&f.geom, f.dt, stiffness, vmass);
            group.bench_function(BenchmarkId::new(format!("iterate/{threads}t"), n), |bench| {
                pool.install(|| {
                    bench.iter(|| {
                        sys.right_hand_side(&f.geom, stiffness, &inputs.ptot, &inputs.predictor);
                        sys.iterate(&inputs.ptot, &mut pstar)
                    })
                })
            });
        }
    }
    group.finish();
}

/// The whole Lagrangean phase, and the phase without its pressure solve (theta = 0: the
/// same kernels with the pressure explicit).
fn lagrangean(c: &mut Criterion) {
    let mut group = c.benchmark_group("lagrangean");
    for n in SIZES {
        configure(&mut group, n);
        let f = fixture(n);
        let physics = &f.settings.physics;
        let (mut lag_mesh, mut lag_geom, mut lag) = (f.mesh.clone(), f.geom.clone(), f.grid.clone());
        for (name, theta) in [("phase", 1.0), ("rest", 0.0)] {
            let mut phase =
                LagrangeanPhase::new(f.mesh.topo.clone(), physics, theta, PressureSolve::Reuse, Some(FixedGeometry::of(&f.mesh, &f.geom)));
            let params = StepParams { dt: f.dt, theta };
            for threads in THREADS {
                let pool = pool(threads);
                group.bench_function(BenchmarkId::new(format!("{name}/{threads}t"), n), |bench| {
                    pool.install(|| {
                        bench.iter(|| {
                            phase
                                .advance(physics, params, &f.mesh, &f.geom, &f.grid, &mut lag_mesh, &mut lag_geom, &mut lag)
                                .expect("phase")
                        })
                    })
                });
            }
        }
    }
    group.finish();
}

/// What a history row computes: the totals, the enstrophy, the Ohmic heating and div B.
fn diagnostics(c: &mut Criterion) {
    let mut group = c.benchmark_group("diagnostics");
    for n in SIZES {
        configure(&mut group, n);
        let f = fixture(n);
        let physics = &f.settings.physics;
        let mut diag = Diagnostics::new(&f.mesh, f.settings.phi_dirichlet);
        for threads in THREADS {
            let pool = pool(threads);
            group.bench_function(BenchmarkId::new(format!("row/{threads}t"), n), |bench| {
                pool.install(|| {
                    bench.iter(|| {
                        let t = grid_totals(&f.mesh, &f.geom, &f.grid, physics);
                        let w = enstrophy(&f.mesh, &f.geom, &f.grid.u);
                        let h = diag.ohmic(&f.mesh, &f.geom, physics, &f.grid.b);
                        let d = diag.divb(&f.mesh, &f.geom, physics, &f.grid.b);
                        (t, w, h, d)
                    })
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, projection, pressure, lagrangean, diagnostics);
criterion_main!(benches);
