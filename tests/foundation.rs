//! Foundation contract (issue 2): any quadrilateral mesh, Galilean invariance, hydrostatic
//! balance with the implicit pressure, determinism (the shapes and transfers: methods/flip/tests).

mod common;

use common::*;
use flipmhd::mesh::{inverse_bilinear, Boundaries, Mesh, Side};
use rand::{RngExt, SeedableRng};

const UNIFORM: &str = r#"
[scene]
generator = "uniform"
t_end = 1.0
[scene.params]
density = 1.3
pressure = 0.7
velocity = [0.0, 0.0, 0.0]
[mesh]
nx = 12
ny = 10
"#;

fn walls_periodic() -> Boundaries {
    Boundaries { x: [Side::Wall, Side::Wall], y: [Side::Periodic, Side::Periodic] }
}

#[test]
fn inverse_bilinear_map_round_trips_on_a_perturbed_mesh() {
    let mesh = Mesh::uniform(10, 8, [[0.0, 1.0], [0.0, 0.8]], walls_periodic()).perturbed(0.24, 9);
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    let mut worst: f64 = 0.0;
    for _ in 0..5000 {
        let (xi, eta) = (rng.random_range(0.0..10.0), rng.random_range(0.0..8.0));
        let (i, j, s, t) = mesh.natural_cell(xi, eta);
        let c = mesh.topo.cell(i, j);
        let q = mesh.position(xi, eta);
        let st = inverse_bilinear(&mesh.corners(c), q).expect("Newton converges");
        worst = worst.max((st[0] - s).abs()).max((st[1] - t).abs());
        let found = mesh.locate(q, 0).expect("point located");
        worst = worst.max((found[0] - xi).abs()).max((found[1] - eta).abs());
    }
    assert!(worst < 1e-12, "round trip error {worst:e}");
}

#[test]
fn rest_state_stays_at_rest_on_a_perturbed_mesh() {
    let mut sim = simulation(UNIFORM, &["mesh.perturb=0.2", "method.dt=0.01", "scene.t_end=1.0", "output.snapshots=[]"]);
    run(&mut sim);
    assert_eq!(sim.state().stats.steps, 100);
    let p = particles(&sim);
    for (name, u) in [("ux", &p.ux), ("uy", &p.uy), ("uz", &p.uz)] {
        let m = u.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        assert!(m < 1e-12, "{name} reached {m:e}");
    }
    let vmax = sim.state().grid.u.x.iter().chain(&sim.state().grid.u.y).fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(vmax < 1e-12, "grid velocity {vmax:e}");
}

#[test]
fn lagrangean_mesh_keeps_every_cell_mass() {
    let mut sim = simulation(
        &scene_file("rt.toml"),
        &["mesh.motion=\"lagrangean\"", "scene.params.amplitude=0.05", "scene.t_end=2.0", "output.snapshots=[]"],
    );
    let m0 = sim.state().grid.cmass.clone();
    let x0 = sim.state().settings.mesh().x;
    run(&mut sim);
    assert!(sim.state().stats.steps > 10);
    let moved = sim.state().mesh.x.iter().zip(&x0).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max);
    assert!(moved > 1e-3, "the mesh moved only {moved:e}");
    assert_eq!(sim.state().grid.cmass, m0, "cell masses changed under Lagrangean motion");
}

#[test]
fn uniform_flow_is_galilean_invariant() {
    let mut sim = simulation(
        UNIFORM,
        &["scene.params.velocity=[1.3, -0.7, 0.2]", "method.courant=0.5", "scene.t_end=1e9", "output.snapshots=[]", "output.every=1e8"],
    );
    let u0 = [particles(&sim).ux, particles(&sim).uy, particles(&sim).uz];
    let (m0, e0) = (particles(&sim).mass, particles(&sim).eint);
    let ids0 = particles(&sim).id;
    for _ in 0..1000 {
        sim.advance().unwrap();
    }
    let ids = particles(&sim).id;
    let order: Vec<usize> = ids.iter().map(|&id| ids0.iter().position(|&j| j == id).unwrap()).collect();
    let worst = |now: &[f64], then: &[f64]| {
        now.iter().zip(&order).map(|(v, &k)| (v - then[k]).abs() / then[k].abs().max(1.0)).fold(0.0f64, f64::max)
    };
    assert!(worst(&particles(&sim).mass, &m0) < 1e-12);
    assert!(worst(&particles(&sim).eint, &e0) < 1e-12);
    let p = particles(&sim);
    for ((name, now), then) in [("ux", &p.ux), ("uy", &p.uy), ("uz", &p.uz)].iter().zip(&u0) {
        let w = worst(now, then);
        assert!(w < 1e-12, "{name} drifted by {w:e}");
    }
    // The particles really moved through the grid: about 1000 * 0.5 cells.
    let dist: f64 = sim.state().t * (1.3f64.powi(2) + 0.7f64.powi(2)).sqrt();
    assert!(dist > 10.0 * (1.0 / 12.0) * 40.0);
}

/// The `rt` scene without field or perturbation, in discrete hydrostatic balance.
fn hydrostatic(theta: &str) -> flipmhd::simulation::Simulation {
    simulation(
        &scene_file("rt.toml"),
        &["scene.params.field=0.0", "scene.params.amplitude=0.0", "method.dt=0.05", theta, "output.snapshots=[]"],
    )
}

#[test]
fn hydrostatic_balance_holds_with_the_implicit_pressure() {
    let mut sim = hydrostatic("method.theta=1.0");
    run(&mut sim);
    assert!((sim.state().t - 10.0).abs() < 1e-12);
    assert!(sim.state().stats.acoustic_courant_max > 40.0, "acoustic Courant {}", sim.state().stats.acoustic_courant_max);
    let umax = {
        let p = particles(&sim);
        p.ux.iter().chain(&p.uy).fold(0.0f64, |a, v| a.max(v.abs()))
    };
    // sqrt(g/k) = 1 in the scene's units.
    assert!(umax < 1e-5, "max |u| = {umax:e}");
}

#[test]
fn hydrostatic_balance_holds_with_the_interface_inside_a_cell_row() {
    // An odd number of cells puts a row of particles on the interface; rounding of their
    // positions must not make the row non-uniform in y (no balance would exist).
    for nx in ["mesh.nx=29", "mesh.nx=33"] {
        let mut sim = simulation(
            &scene_file("rt.toml"),
            &["scene.params.field=0.0", "scene.params.amplitude=0.0", "method.dt=0.05", "scene.t_end=2.0", nx, "output.snapshots=[]"],
        );
        run(&mut sim);
        let umax = {
            let p = particles(&sim);
            p.ux.iter().chain(&p.uy).fold(0.0f64, |a, v| a.max(v.abs()))
        };
        assert!(umax < 1e-5, "{nx}: max |u| = {umax:e}");
    }
}

#[test]
fn hydrostatic_balance_blows_up_explicit_at_the_same_step() {
    let mut sim = hydrostatic("method.theta=0.0");
    let err = sim.run(&mut |_, _| {}).expect_err("the explicit scheme at acoustic Courant ~ 80 must fail");
    assert!(err.step < 200, "{err}");
}

#[test]
fn same_bits_on_one_and_two_threads() {
    let run_with = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| {
            let mut sim = simulation(&scene_file("rt.toml"), &["scene.t_end=1.0", "scene.params.amplitude=0.05", "output.snapshots=[]"]);
            run(&mut sim);
            (sim.state().history.rows.clone(), particles(&sim).x, particles(&sim).eint)
        })
    };
    let (a, b) = (run_with(1), run_with(2));
    assert_eq!(a.0.len(), b.0.len());
    for (ra, rb) in a.0.iter().zip(&b.0) {
        assert!(ra.iter().zip(rb).all(|(x, y)| x.to_bits() == y.to_bits()), "history differs");
    }
    assert!(a.1.iter().zip(&b.1).all(|(x, y)| x.to_bits() == y.to_bits()));
    assert!(a.2.iter().zip(&b.2).all(|(x, y)| x.to_bits() == y.to_bits()));
}

#[test]
fn acoustic_wave_at_acoustic_courant_20_stays_bounded_implicit() {
    // dx = 1/32 and a = 1: dt = 20 dx / a.
    let mut sim = simulation(&scene_file("acoustic.toml"), &["method.dt=0.625", "scene.t_end=25.0", "output.snapshots=[]"]);
    run(&mut sim);
    assert_eq!(sim.state().stats.steps, 40);
    assert!(sim.state().stats.acoustic_courant_max > 19.0);
    let state = sim.state();
    let probe = state.probe();
    let m: std::collections::HashMap<String, f64> = sim.state().scene.metrics(&probe).into_iter().collect();
    assert!(m["amplitude_ratio"].is_finite() && m["amplitude_ratio"] <= 1.0, "{m:?}");
    let kinetic = sim.state().history.column("e_kin").unwrap();
    assert!(kinetic.iter().all(|k| *k <= kinetic[0] * (1.0 + 1e-9)), "kinetic energy grew");
    // The explicit scheme at the same step is unstable.
    let mut explicit =
        simulation(&scene_file("acoustic.toml"), &["method.dt=0.625", "method.theta=0.0", "scene.t_end=25.0", "output.snapshots=[]"]);
    let grew = match explicit.run(&mut |_, _| {}) {
        Err(_) => true,
        Ok(()) => explicit.state().history.column("e_kin").unwrap().last().unwrap() > &(1e3 * kinetic[0]),
    };
    assert!(grew, "explicit run at acoustic Courant 20 stayed bounded");
}

#[test]
fn lagrangean_mesh_stops_cleanly_when_a_cell_loses_convexity() {
    let mut sim = simulation(&scene_file("rt.toml"), &["mesh.motion=\"lagrangean\"", "scene.params.amplitude=0.1", "output.snapshots=[]"]);
    let err = sim.run(&mut |_, _| {}).expect_err("the Rayleigh-Taylor spike must tangle a Lagrangean mesh");
    let message = err.to_string();
    assert!(message.contains("convexity") && message.contains(&format!("step {}", err.step)), "{message}");
    assert!(err.t > 1.0 && err.t < sim.state().settings.t_end, "stopped at t = {}", err.t);
    // Stopped cleanly: the state it reports is the last good one, and every cell of it is convex.
    assert_eq!(sim.state().stats.steps + 1, err.step);
    for c in 0..sim.state().mesh.ncells() {
        assert!(flipmhd::mesh::convexity(&sim.state().mesh.corners(c)) > 0.0);
    }
}

/// The time error of the shared Lagrangean phase on a sound wave, from its discrete map: the
/// force takes p* = p^n - theta dt rho c^2 div u^{n+1}, the mesh moves with u^{n+1} and the internal
/// energy takes the work on the mean vertex velocity, so a Fourier mode with a = c k dt obeys
/// v' = (v - i a q) / (1 + theta a^2), q' = q - i a (beta v' + (1 - beta) v), beta = (gamma + 1) / (2 gamma),
/// whose eigenvalues have |lambda|^2 = det = (1 + (1 - beta) a^2) / (1 + theta a^2). The damping of
/// a period is then pi a (theta + beta - 1): first order in dt for theta = 1 and for theta = 1/2
/// alike (the fast wave's first order in work-precision's time-step check).
#[test]
fn acoustic_damping_is_the_discrete_map_of_the_theta_scheme() {
    let beta = (5.0 / 3.0 + 1.0) / (2.0 * 5.0 / 3.0);
    for theta in [1.0, 0.5] {
        for steps in [64usize, 256] {
            let dt = 1.0 / steps as f64;
            let sets = [
                "method.kind=\"ppm\"".to_string(),
                "mesh.nx=128".into(),
                format!("method.dt={dt:?}"),
                format!("method.dt_max={dt:?}"),
                format!("method.theta={theta:?}"),
                "output.snapshots=[]".into(),
            ];
            let sets: Vec<&str> = sets.iter().map(String::as_str).collect();
            let mut sim = simulation(&scene_file("acoustic.toml"), &sets);
            run(&mut sim);
            assert_eq!(sim.state().stats.steps, steps);
            let state = sim.state();
            let probe = state.probe();
            let m: std::collections::HashMap<String, f64> = state.scene.metrics(&probe).into_iter().collect();
            let a = 2.0 * std::f64::consts::PI * dt;
            let model = ((1.0 + (1.0 - beta) * a * a) / (1.0 + theta * a * a)).powf(steps as f64 / 2.0);
            // Measured on 128 cells: within 3.2e-4 of the model (the remap's own damping).
            assert!(
                (m["amplitude_ratio"] - model).abs() < 1.5e-3,
                "theta {theta}, {steps} steps: {} against {model}",
                m["amplitude_ratio"]
            );
        }
    }
}

/// The implicit pressure solved by conjugate gradients on an earlier step's factor gives the
/// direct solve's run to round-off. On the magnetic Rayleigh-Taylor problem (FLIP, smooth) it
/// refactorises at most one solve in ten; on the Brio-Wu shock tube (PPM), where the matrix
/// changes too fast for the iteration, it falls back to direct solves and wastes at most a
/// quarter of an iteration a solve (an iteration costs a quarter of a factorisation at 256^2).
/// On the field loop (acoustic Courant 0.29, a diagonally dominant matrix) the Gauss-Seidel-
/// preconditioned iteration solves every step from p^n in at most 4 iterations, never factorising.
#[test]
fn the_reused_pressure_factor_gives_the_direct_solves_run_to_round_off() {
    for (scene, sets, factorisations, iterations) in [
        ("rt.toml", vec!["scene.t_end=2.0", "method.kind=\"flip\""], 0.1, 5.0),
        ("brio_wu.toml", vec!["method.kind=\"ppm\"", "mesh.nx=200"], 1.0, 0.25),
        ("field_loop.toml", vec!["method.kind=\"flip\"", "mesh.nx=32", "mesh.ny=16", "scene.t_end=0.5"], 0.0, 4.0),
    ] {
        let mut runs = Vec::new();
        for how in ["reuse", "direct"] {
            let mut s = sets.clone();
            let key = format!("method.pressure_solve=\"{how}\"");
            s.extend([key.as_str(), "output.snapshots=[]"]);
            let mut sim = simulation(&scene_file(scene), &s);
            run(&mut sim);
            runs.push(sim);
        }
        let (reuse, direct) = (runs[0].state(), runs[1].state());
        let (r, d) = (reuse.pressure_solves.unwrap(), direct.pressure_solves.unwrap());
        assert_eq!(d.factorisations, d.solves, "{scene}");
        assert_eq!(r.solves, d.solves, "{scene}");
        assert!((r.factorisations as f64) <= factorisations * r.solves as f64, "{scene}: {r:?}");
        assert!((r.iterations as f64) <= iterations * r.solves as f64, "{scene}: {r:?}");
        // Each energy against the total's scale: Rayleigh-Taylor's kinetic energy is the small
        // residue of the hydrostatic balance, so its own round-off is that of the pressures.
        let total = direct.history.column("e_tot").unwrap().iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for col in ["e_kin", "e_int", "e_mag", "e_tot"] {
            let (a, b) = (reuse.history.column(col).unwrap(), direct.history.column(col).unwrap());
            let diff = a.iter().zip(&b).fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
            assert!(diff <= 1e-12 * total, "{scene} {col}: differs by {diff:e} of a total {total:e}");
        }
    }
}
