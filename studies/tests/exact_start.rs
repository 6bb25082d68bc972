//! Exact initial states (issue 11 item 1): FLIP's initial moments reproduce the exact cell
//! averages of the field on the grid, PPM starts from them, and the field loop's start energy
//! against the analytic loop energy amplitude^2 pi R^2 / 2.

use flipmhd::quadrature::integrate_initial;
use flipmhd::scene::{file, resolve};
use flipmhd::simulation::Simulation;
use flipmhd_studies::methods::simulation;

fn field_loop(sets: &[String]) -> Simulation {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/field_loop.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let mut sets = sets.to_vec();
    sets.push("output.snapshots=[]".into());
    simulation(resolve(&file::parse("field_loop", &text, &sets).unwrap()).unwrap()).unwrap()
}

fn mesh(nx: usize, method: &str, moments: Option<&str>) -> Vec<String> {
    let mut sets = vec![format!("mesh.nx={nx}"), format!("mesh.ny={}", nx / 2), format!("method.kind=\"{method}\"")];
    if let Some(m) = moments {
        sets.push(format!("method.init_moments=\"{m}\""));
    }
    sets
}

/// The grid's magnetic energy at t = 0 over the analytic loop energy.
fn start_energy(sim: &Simulation) -> f64 {
    sim.state().totals0.e_mag / (1e-6 * std::f64::consts::PI * 0.09 / 2.0)
}

#[test]
fn flip_moments_reproduce_the_exact_cell_averages() {
    let sim = field_loop(&mesh(32, "flip", None));
    let s = sim.state();
    let exact = integrate_initial(s.mesh, s.scene, &s.settings.physics).unwrap();
    let m = &s.grid.m;
    let scale = (0..m.len()).map(|c| m.x[c].abs().max(m.y[c].abs())).fold(0.0, f64::max);
    let worst = (0..m.len())
        .map(|c| {
            let v = s.geom.volume[c];
            (m.x[c] - exact.flux.x[c] / v).abs().max((m.y[c] - exact.flux.y[c] / v).abs())
        })
        .fold(0.0, f64::max);
    // The least-norm solve's tolerance is 1e-13 of the right-hand side.
    assert!(worst < 1e-11 * scale, "grid M against the cell averages: {worst:e} of {scale:e}");
}

#[test]
fn field_loop_start_energy_from_the_exact_averages() {
    let mut deficits = Vec::new();
    for nx in [32, 64] {
        let ppm = start_energy(&field_loop(&mesh(nx, "ppm", None)));
        let flip = start_energy(&field_loop(&mesh(nx, "flip", None)));
        let interpolated = start_energy(&field_loop(&mesh(nx, "flip", Some("interpolated"))));
        // Both methods start from the same exact magnetization, and it keeps more of the loop
        // than the particles' interpolation of the point values.
        assert!((ppm - flip).abs() < 1e-9, "{nx}: ppm {ppm} flip {flip}");
        assert!(ppm > interpolated + 0.03, "{nx}: exact {ppm} interpolated {interpolated}");
        deficits.push(1.0 - ppm);
    }
    // Cell averages of a field whose magnitude jumps at the rim lose the energy of the
    // sub-cell variance of the cut cells, first order in h: about 4 h / (3 pi R) (straight cuts,
    // uniformly distributed fractions), 0.044 at 64 x 32 (measured 0.0446). The issue's
    // "within 1e-3 at 64 x 32" is not reachable by cell averages.
    let ratio = deficits[1] / deficits[0];
    assert!((0.4..0.6).contains(&ratio), "deficits {deficits:?}");
    let model = 4.0 / (3.0 * std::f64::consts::PI * 0.3 * 32.0);
    assert!((deficits[1] / model - 1.0).abs() < 0.05, "64 x 32 deficit {} against {model}", deficits[1]);
}
