//! The PPM back end against the contract (issue 4): conservation with the remap's energy
//! kept in internal energy, exactness for a uniform state, and the velocity-dependent
//! diffusion of a contact discontinuity that FLIP does not have.

mod common;

use common::*;
use flipmhd::simulation::Simulation;

fn drift(sim: &Simulation, name: &str) -> f64 {
    let c = sim.state().history.column(name).unwrap();
    c.iter().map(|v| (v - c[0]).abs()).fold(0.0, f64::max)
}

#[test]
fn remap_conserves_mass_momentum_energy_and_flux() {
    // A field loop moving diagonally through a periodic box, on a perturbed Eulerian mesh.
    for perturb in ["0.0", "0.15"] {
        let p = format!("mesh.perturb={perturb}");
        let mut sim = simulation(
            &scene_file("field_loop.toml"),
            &["method.kind=\"ppm\"", "mesh.nx=32", "mesh.ny=16", "scene.t_end=0.5", "output.snapshots=[]", p.as_str()],
        );
        run(&mut sim);
        let t0 = sim.state().totals0;
        assert!(drift(&sim, "mass") / t0.mass < 1e-12);
        let pscale = t0.mass * 5f64.sqrt();
        for c in ["px", "py", "pz"] {
            assert!(drift(&sim, c) / pscale < 1e-12, "{c}");
        }
        assert!(drift(&sim, "e_tot") / t0.e_tot() < 1e-12, "energy drift {:e}", drift(&sim, "e_tot") / t0.e_tot());
        for c in ["flux_x", "flux_y", "flux_z"] {
            assert!(drift(&sim, c) / sim.state().flux_scale < 1e-12, "{c}");
        }
        // The remap did dissipate: the kinetic and magnetic energy went into internal energy.
        let counters: std::collections::HashMap<_, _> = sim.state().backend.counters().into_iter().collect();
        assert!(counters["remap_magnetic_energy_loss"] > 0.0);
    }
}

#[test]
fn uniform_flow_is_remapped_exactly() {
    let scene = "[scene]\ngenerator = \"uniform\"\n[scene.params]\ndensity = 1.7\npressure = 0.4\nvelocity = [0.9, -0.6, 0.3]\nfield = [0.1, 0.2, 0.3]\n[mesh]\nnx = 16\nny = 12\n";
    let mut sim = simulation(scene, &["method.kind=\"ppm\"", "scene.t_end=2.0", "output.snapshots=[]"]);
    run(&mut sim);
    assert!(sim.state().stats.steps > 50);
    let g = &sim.state().grid;
    let worst = |v: &[f64], x: f64| v.iter().map(|a| (a - x).abs() / x.abs()).fold(0.0, f64::max);
    let rho: Vec<f64> = (0..g.cmass.len()).map(|c| g.cmass[c] / sim.state().geom.volume[c]).collect();
    assert!(worst(&rho, 1.7) < 1e-13);
    assert!(worst(&g.u.x, 0.9) < 1e-13 && worst(&g.u.y, -0.6) < 1e-13 && worst(&g.u.z, 0.3) < 1e-13);
    assert!(worst(&g.b.x, 0.1) < 1e-13 && worst(&g.b.y, 0.2) < 1e-13 && worst(&g.b.z, 0.3) < 1e-13);
    let e0 = 0.4 / ((5.0 / 3.0 - 1.0) * 1.7);
    assert!(worst(&g.eint, e0) < 1e-13);
}

/// Mean of Delta_B over the first and second half of the run.
fn halves(sim: &Simulation) -> (f64, f64) {
    let t = sim.state().history.column("t").unwrap();
    let d = sim.state().history.column("delta_b").unwrap();
    let half = sim.state().settings.t_end / 2.0;
    let mean = |f: &dyn Fn(f64) -> bool| {
        let v: Vec<f64> = t.iter().zip(&d).filter(|(t, _)| f(**t)).map(|(_, d)| *d).collect();
        v.iter().sum::<f64>() / v.len() as f64
    };
    (mean(&|t| t < half), mean(&|t| t >= half))
}

#[test]
fn eulerian_remap_diffuses_the_contact_with_the_flow_speed() {
    let run_contact = |method: &str, u: f64| {
        let sets = [format!("method.kind=\"{method}\""), format!("scene.params.velocity={u}"), "output.snapshots=[]".to_string()];
        let refs: Vec<&str> = sets.iter().map(|s| s.as_str()).collect();
        let mut sim = simulation(&scene_file("contact.toml"), &refs);
        run(&mut sim);
        sim
    };
    let (ppm8, ppm16, flip8, flip16) =
        (run_contact("ppm", 8.0), run_contact("ppm", 16.0), run_contact("flip", 8.0), run_contact("flip", 16.0));
    let growth = |s: &Simulation| {
        let (a, b) = halves(s);
        b / a
    };
    // PPM: the mean grows, and faster when the fluid moves faster through the grid.
    assert!(growth(&ppm8) > 1.05, "ppm u=8 {}", growth(&ppm8));
    assert!(growth(&ppm16) > growth(&ppm8), "ppm u=16 {} vs u=8 {}", growth(&ppm16), growth(&ppm8));
    // After each transit the profile is back where it started, so what remains of Delta_B is
    // diffusion: it rises from transit to transit with PPM and stays at round-off with FLIP.
    let at_transits = |s: &Simulation| {
        let t = s.state().history.column("t").unwrap();
        let d = s.state().history.column("delta_b").unwrap();
        let transit = s.state().settings.t_end / 2.0;
        (0..3)
            .map(|k| {
                let i =
                    (0..t.len()).min_by(|&a, &b| (t[a] - k as f64 * transit).abs().total_cmp(&(t[b] - k as f64 * transit).abs())).unwrap();
                d[i]
            })
            .collect::<Vec<f64>>()
    };
    let p = at_transits(&ppm8);
    assert!(p[0] == 0.0 && p[1] > 0.1 && p[2] > p[1], "ppm Delta_B after each transit {p:?}");
    // FLIP stays five orders below: 4.6e-6 after the first transit with the exact start (whose
    // moments reproduce the sharp cell averages), 2e-7 after the second.
    let f = at_transits(&flip8);
    assert!(f.iter().all(|v| *v < 1e-5), "flip Delta_B after each transit {f:?}");
    // FLIP: no growth at either speed.
    assert!((growth(&flip8) - 1.0).abs() < 0.05 && (growth(&flip16) - 1.0).abs() < 0.05);
    // Both record their cost.
    for s in [&ppm8, &flip8] {
        assert!(s.state().stats.wall_s > 0.0 && s.state().stats.steps > 0);
    }
}
