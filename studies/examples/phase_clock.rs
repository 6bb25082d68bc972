//! Phase clock of one performance case: `cargo run --release -p flipmhd-studies --example
//! phase_clock -- FAMILY METHOD N THREADS [STEPS]` (FAMILY: scaling, field_loop, eddy,
//! compute_probe, stream_probe or else the oblique Alfven wave) prints ms a step per phase and the bits'
//! fingerprint (for before/after checks of a change that must keep the bits), and the
//! implicit pressure's solve counts.
use flipmhd_studies::studies::performance::{run_case, Case, Family, Method};

fn main() {
    let a: Vec<String> = std::env::args().collect();
    let family = match a[1].as_str() {
        "scaling" => Family::Scaling,
        "field_loop" => Family::FieldLoop,
        "eddy" => Family::Eddy,
        "compute_probe" => Family::ComputeProbe,
        "stream_probe" => Family::StreamProbe,
        _ => Family::AlfvenOblique,
    };
    let method = if a[2] == "ppm" { Method::Ppm } else { Method::Flip };
    let steps = a.get(5).map(|s| s.parse().expect("steps"));
    let case = Case { family, method, n: a[3].parse().expect("n"), threads: a[4].parse().expect("threads"), steps, quick: false, round: 0 };
    let r = run_case(&case, false).expect("run");
    let per = |s: f64| 1e3 * s / r.steps as f64;
    print!("wall {:.3} s {} steps {:.3} ms/step |", r.wall_s, r.steps, per(r.wall_s));
    for p in &r.phases {
        print!(" {} {:.3}", p.key, per(p.wall_s));
    }
    if let Some(c) = r.pressure {
        print!(" | pressure solves {} factorisations {} iterations {}", c.solves, c.factorisations, c.iterations);
    }
    println!(" | {}", r.fingerprint);
}
