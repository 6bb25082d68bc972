//! The figures (issue 12), quoted as measured on this machine kind (2 cores, release
//! build): the "before" numbers of this code, the Athena++ reference runs, the bandwidth
//! bound, and the targets.

/// Athena++ (HLLD, van Leer integrator), one core: the field loop to t = 2.
#[derive(Clone, Copy, Debug)]
pub struct AthenaLoop {
    pub reconstruction: &'static str,
    pub nx: usize,
    pub ny: usize,
    pub wall_s: f64,
    /// Magnetic energy kept at t = 2.
    pub kept: f64,
}

pub const ATHENA_LOOP: [AthenaLoop; 4] = [
    AthenaLoop { reconstruction: "PLM", nx: 128, ny: 64, wall_s: 3.1, kept: 0.791 },
    AthenaLoop { reconstruction: "PPM", nx: 128, ny: 64, wall_s: 7.0, kept: 0.884 },
    AthenaLoop { reconstruction: "PPM", nx: 256, ny: 128, wall_s: 54.0, kept: 0.940 },
    AthenaLoop { reconstruction: "PLM", nx: 512, ny: 256, wall_s: 205.0, kept: 0.938 },
];

/// Athena++'s zone-cycles per second on one core, PLM and PPM.
pub const ATHENA_ZONE_CYCLES_PLM: f64 = 2.8e6;
pub const ATHENA_ZONE_CYCLES_PPM: f64 = 1.25e6;

/// The bandwidth bound of a FLIP step per core: ~10 doubles a particle streamed a few times at
/// 14.6 GB/s; and the bound with the quadratic weights and the 9-point scatter and gather.
pub const BANDWIDTH_BOUND_PER_CORE: f64 = 50e6;
pub const QUADRATIC_BOUND_PER_CORE: (f64, f64) = (20e6, 40e6);

/// This code before issue 12's work (the numbers).
pub const BEFORE_LOOP_FLIP_64: &str = "4.4 s (about 270 steps of 16-23 ms)";
pub const BEFORE_LOOP_FLIP_128: &str = "30 s";
pub const BEFORE_LOOP_PPM_128: &str = "15 s";
pub const BEFORE_STEP_256: &str = "1.4-1.8 M particle-steps/s (336-429 ms a step)";
pub const BEFORE_EDDY_RATIO: [&str; 2] = ["1.52", "1.44"];
pub const BEFORE_SPEEDUP: &str = "1.50 (eddy 256 x 256, FLIP)";
/// The paper's FLIP over PPM ("PLUTO") cost per step.
pub const PAPER_EDDY_RATIO: f64 = 1.75;

/// The targets.
pub const TARGET_PARTICLE_STEPS_256: f64 = 10e6;
pub const TARGET_LOOP_FLIP_128_S: f64 = 3.1;
pub const TARGET_LOOP_FLIP_64_S: f64 = 0.5;
pub const TARGET_LOOP_PPM_128_S: f64 = 7.0;
pub const TARGET_EDDY_RATIO: f64 = 1.3;
pub const TARGET_EXPONENT: f64 = 1.1;
pub const TARGET_SPEEDUP: f64 = 1.8;
