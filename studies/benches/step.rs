//! One whole computation step (particles -> grid with the projection, the Lagrangean phase,
//! grid -> particles, convection) for each back end at 64^2, 256^2 and 1024^2 cells, 9
//! particles per cell for FLIP, on 1 and 2 threads. The scene is a uniform flow with an
//! oblique in-plane field, so that every transfer does its full work, and the implicit pressure
//! is solved directly (`method.pressure_solve = "direct"`: a numeric factorisation every step;
//! in a uniform flow the default iteration would start at its answer, p* = p^n, and do none).
//! Throughput: particle-steps/s = 9 n^2 / (time per step).
//!
//! `cargo bench -p flipmhd-studies --bench step`; a filter such as `-- 'step/flip/.*/256'`
//! runs one size. The 1024^2 cases take about a minute each (criterion's 10 samples).

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, SamplingMode, Throughput};
use flipmhd::scene::{file, resolve};
use flipmhd::simulation::Simulation;
use std::time::Duration;

const SCENE: &str = r#"
[scene]
generator = "uniform"
t_end = 1e9
[scene.params]
density = 1.0
pressure = 1.0
velocity = [0.7, 0.3, 0.0]
field = [0.05, 0.02, 0.0]
[method]
pressure_solve = "direct"
[output]
every = 1e8
snapshots = []
"#;

fn simulation(n: usize, method: &str) -> Simulation {
    let sets = vec![format!("mesh.nx={n}"), format!("mesh.ny={n}"), format!("method.kind=\"{method}\"")];
    let f = file::parse("bench", SCENE, &sets).expect("scene");
    flipmhd_studies::methods::simulation(resolve(&f).expect("resolved")).expect("initial state")
}

fn step(c: &mut Criterion) {
    let mut group = c.benchmark_group("step");
    group.sample_size(10).warm_up_time(Duration::from_secs(1));
    for method in ["flip", "ppm"] {
        for n in [64usize, 256, 1024] {
            group.measurement_time(Duration::from_secs(if n >= 1024 { 20 } else { 5 }));
            group.sampling_mode(if n >= 1024 { SamplingMode::Flat } else { SamplingMode::Auto });
            // Particle-steps for FLIP, cell-steps for PPM.
            let per_cell = if method == "flip" { 9 } else { 1 };
            group.throughput(Throughput::Elements((per_cell * n * n) as u64));
            // Built on first use: criterion calls a routine only when its id passes the filter, so a
            // filtered run does not pay for the starts it skips (FLIP's 1024^2 exact start is ~44 s).
            let mut sim: Option<Simulation> = None;
            for threads in [1usize, 2] {
                let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool");
                group.bench_with_input(BenchmarkId::new(format!("{method}/{threads}t"), n), &n, |b, _| {
                    let sim = sim.get_or_insert_with(|| simulation(n, method));
                    pool.install(|| b.iter(|| sim.advance().expect("step")))
                });
            }
        }
    }
    group.finish();
}

criterion_group!(benches, step);
criterion_main!(benches);
