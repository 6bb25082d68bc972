//! The galilean cases: frame-velocity sweeps of the eddy (each a case: its stationary run is
//! the reference the moving runs are compared with) and field-loop runs at several speeds.

use crate::study::{CaseSpec, Options, StudyCase};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// The eddy: one revolution in t = 12.5, R = 1, so omega R = 2 pi / 12.5.
pub const REVOLUTION: f64 = 12.5;
pub const OMEGA_R: f64 = 2.0 * PI / REVOLUTION;
/// Height of the eddy box (4 R).
pub const LY: f64 = 4.0;
/// Material Courant number of the fixed step at the largest speed, and of the own steps.
pub const COURANT: f64 = 0.5;
/// Default field-loop speed (sqrt 5), along (2, 1) / sqrt 5.
pub const LOOP_SPEED: f64 = 2.23606797749979;
/// The loop's scene defaults (SPEC 4): |B| = amplitude inside the radius.
pub const LOOP_AMPLITUDE: f64 = 1e-3;
pub const LOOP_RADIUS: f64 = 0.3;
/// The loop's box, [-1, 1] x [-0.5, 0.5].
pub const LOOP_BOX: [f64; 2] = [2.0, 1.0];

/// The analytic loop energy amplitude^2 pi R^2 / 2 (SPEC 4): the loop's yardstick.
pub fn loop_energy() -> f64 {
    0.5 * LOOP_AMPLITUDE * LOOP_AMPLITUDE * PI * LOOP_RADIUS * LOOP_RADIUS
}

pub use crate::study::Method;

/// What an eddy sweep is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Purpose {
    /// The frame-velocity sweep (0 to 4 omega R).
    Sweep,
    /// A stationary and a moving run (U near omega R) for the particles-per-cell and mesh
    /// ladders of the frame difference.
    Ladder,
    /// Two stationary runs that differ only by a tiny perturbation of the second
    /// ([`EddySweep::twin`]): how far the eddy's own dynamics carry a difference that no frame
    /// motion made (the diagnostic of the frame difference against particles per cell).
    Twin,
}

/// The perturbation of a twin's second run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Twin {
    /// The fixed step times (1 + this).
    Step(f64),
    /// FLIP's particles displaced at random by up to this fraction of their spacing
    /// (`method.jitter`, seed 1).
    Jitter(f64),
}

/// The relative change of the step of a step twin: the size of the step difference a frame
/// change brings when each run takes its own step is O(1); this one is a thousandth of it.
pub const TWIN_STEP: f64 = 1e-3;
/// The step of the step rung over the ladders' step.
pub const HALF_STEP: f64 = 0.5;
/// The particle displacement of a jitter twin, in particle spacings.
pub const TWIN_JITTER: f64 = 1e-6;

fn two() -> usize {
    2
}

/// The eddy at several frame velocities with one method: the U = 0 run first, the
/// reference of the others.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EddySweep {
    pub purpose: Purpose,
    pub method: Method,
    /// FLIP's particles per cell (`method.ppc`; `None`: the default [3, 3]).
    pub ppc: Option<[usize; 2]>,
    /// n x n cells.
    pub n: usize,
    pub t_end: f64,
    /// Frame velocities U along y, 0 first.
    pub frames: Vec<f64>,
    /// One fixed step for every U, or (`None`) each run's own step of material Courant
    /// number [`COURANT`].
    pub dt: Option<f64>,
    /// Equal intervals of the revolution at whose ends (moved to the nearest time at which the
    /// largest frame has carried the eddy a whole number of cells) the frame difference is
    /// measured: 2 (half and end) for the sweeps, more for the ladders' histories.
    #[serde(default = "two")]
    pub samples: usize,
    /// The twin's perturbation (only for [`Purpose::Twin`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub twin: Option<Twin>,
}

/// The field loop at one speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LoopRun {
    pub method: Method,
    pub nx: usize,
    pub ny: usize,
    /// The measurement time, when the loop has not moved a whole number of cells at any
    /// swept speed; t_end is commensurate (reported beside it, named so).
    pub t_measure: f64,
    pub t_end: f64,
    /// The window ending at t_measure over which the mean and band are taken: one cell
    /// crossing (at rest: the slowest moving speed's).
    pub window: f64,
    /// Speed over the default sqrt 5 (direction 26.57 degrees).
    pub speed_ratio: f64,
    pub dt: f64,
}

/// One case of the study.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Case {
    Eddy(EddySweep),
    Loop(LoopRun),
}

impl StudyCase for Case {
    /// "eddy_fixed_flip", "eddy_courant_ppm", "loop_flip_x0.25".
    fn id(&self) -> String {
        match self {
            Case::Eddy(e) if e.purpose == Purpose::Sweep => {
                format!("eddy_{}_{}", if e.dt.is_some() { "fixed" } else { "courant" }, e.method.name())
            }
            Case::Eddy(e) if e.purpose == Purpose::Twin => {
                let kind = match e.twin {
                    Some(Twin::Jitter(_)) => "jitter",
                    _ => "step",
                };
                format!("twin_{kind}_n{}_{}", e.n, e.method.name())
            }
            Case::Eddy(e) => {
                let ppc = e.ppc.map_or(String::new(), |p| format!("_ppc{}", p[0] * p[1]));
                let f = e.step_factor();
                let step = if (f - 1.0).abs() > 1e-9 { format!("_dt{f}") } else { String::new() };
                format!("eddy_n{}{ppc}{step}_{}", e.n, e.method.name())
            }
            Case::Loop(l) => format!("loop_{}_x{}", l.method.name(), l.speed_ratio),
        }
    }
}

impl EddySweep {
    /// The run at frame velocity u (the `k`-th run of the case: a twin perturbs its second).
    pub fn spec(&self, u: f64, k: usize) -> CaseSpec {
        let t = self.t_end;
        let twin = if k > 0 { self.twin } else { None };
        let label = format!(
            "eddy {} U{u:.6} {}{}",
            self.method.name(),
            if self.dt.is_some() { "fixed dt" } else { "courant 0.5" },
            twin.map_or(String::new(), |p| format!(" twin {p:?}"))
        );
        let list = std::iter::once(0.0).chain(self.sample_times()).map(|t| format!("{t:?}")).collect::<Vec<_>>().join(", ");
        let s = CaseSpec::new(label, "eddy.toml", &[])
            .with(format!("method.kind=\"{}\"", self.method.name()))
            .with(format!("mesh.nx={}", self.n))
            .with(format!("mesh.ny={}", self.n))
            .with(format!("scene.t_end={t:?}"))
            .with(format!("scene.params.frame_velocity={u:?}"))
            .with(format!("output.snapshots=[{list}]"));
        let s = match self.ppc {
            Some([a, b]) => s.with(format!("method.ppc=[{a}, {b}]")),
            None => s,
        };
        let s = match twin {
            Some(Twin::Jitter(j)) => s.with(format!("method.jitter={j:?}")),
            _ => s,
        };
        let step = if let Some(Twin::Step(f)) = twin { 1.0 + f } else { 1.0 };
        match self.dt {
            Some(dt) => s.with(format!("method.dt={:?}", dt * step)),
            None => s.with(format!("method.courant={COURANT:?}")),
        }
    }

    /// The measurement times after t = 0: the ends of `samples` equal intervals of t_end, each
    /// moved to the nearest time at which the largest frame has carried the eddy a whole
    /// number of cells (so the shift back needs no interpolation; t_end / 2 and t_end are
    /// kept exactly, since every frame carries the eddy an even number of cells by t_end).
    pub fn sample_times(&self) -> Vec<f64> {
        let u = self.frames.iter().copied().fold(0.0, f64::max);
        let cells = u * self.t_end / self.dy();
        (1..=self.samples)
            .map(|k| {
                let f = k as f64 / self.samples as f64;
                if cells > 0.5 {
                    (f * cells).round() / cells * self.t_end
                } else {
                    f * self.t_end
                }
            })
            .collect()
    }

    /// A ladder rung's step over the ladders' own (Courant 0.5 at U + omega R): 1 for every
    /// rung but the step rung, which halves it.
    pub fn step_factor(&self) -> f64 {
        let u = self.frames.iter().copied().fold(0.0, f64::max);
        match (self.purpose, self.dt) {
            (Purpose::Ladder, Some(dt)) => (dt / eddy_dt(self.n, self.t_end, u) * 1e6).round() / 1e6,
            _ => 1.0,
        }
    }

    /// Particles per cell of a FLIP run (the default 9 when not set).
    pub fn particles_per_cell(&self) -> usize {
        self.ppc.map_or(9, |p| p[0] * p[1])
    }

    pub fn dy(&self) -> f64 {
        LY / self.n as f64
    }
}

impl LoopRun {
    pub fn spec(&self) -> CaseSpec {
        CaseSpec::new(format!("loop {} x{}", self.method.name(), self.speed_ratio), "field_loop.toml", &[])
            .with(format!("method.kind=\"{}\"", self.method.name()))
            .with(format!("mesh.nx={}", self.nx))
            .with(format!("mesh.ny={}", self.ny))
            .with(format!("scene.t_end={:?}", self.t_end))
            .with(format!("scene.params.speed={:?}", self.speed_ratio * LOOP_SPEED))
            .with(format!("method.dt={:?}", self.dt))
            .with(format!("output.snapshots=[{:?}, {:?}]", self.t_measure, self.t_end))
    }

    /// The flow velocity (2, 1) times the speed ratio.
    pub fn velocity(&self) -> [f64; 2] {
        [2.0 * self.speed_ratio, self.speed_ratio]
    }

    /// Cells the loop has moved by time t, along x and y.
    pub fn cells_moved(&self, t: f64) -> [f64; 2] {
        let u = self.velocity();
        [u[0] * t * self.nx as f64 / LOOP_BOX[0], u[1] * t * self.ny as f64 / LOOP_BOX[1]]
    }

    /// One cell crossing: the time in which the loop moves one cell in y and two in x, after
    /// which FLIP's particles are back at their offsets; `None` at rest.
    pub fn crossing(&self) -> Option<f64> {
        let uy = self.velocity()[1];
        (uy > 0.0).then(|| LOOP_BOX[1] / self.ny as f64 / uy)
    }
}

/// How far (in cells) the displacement of t is from a whole number of cells, the smaller of
/// its two components: 0 where a particle method is back at its starting offsets in x or y.
pub fn distance_from_whole_cells(cells: [f64; 2]) -> f64 {
    cells.iter().map(|c| (c - c.round()).abs()).fold(f64::INFINITY, f64::min)
}

/// The sizes of a plan.
pub struct Sizes {
    pub n: usize,
    pub t_end: f64,
    pub ratios: Vec<f64>,
    pub loop_mesh: [usize; 2],
    pub loop_t: f64,
    pub loop_t_measure: f64,
    pub loop_speeds: Vec<f64>,
    /// The particles-per-cell ladder of FLIP's frame difference (on n x n cells) and the
    /// mesh ladder of both methods (default ppc), each a stationary and a moving run to t_end.
    pub ppc: Vec<[usize; 2]>,
    pub meshes: Vec<usize>,
    /// Measurement intervals of the ladders and twins (their frame-difference histories).
    pub samples: usize,
}

impl Sizes {
    pub fn new(options: &Options) -> Sizes {
        if options.quick {
            Sizes {
                n: 24,
                t_end: 0.25 * REVOLUTION,
                ratios: vec![0.0, 1.0, 4.0],
                loop_mesh: [32, 16],
                loop_t: 1.0,
                loop_t_measure: 0.95,
                loop_speeds: vec![0.0, 0.5, 1.0, 2.0, 3.0],
                ppc: vec![[2, 2], [3, 3], [4, 4]],
                meshes: vec![16, 24, 32],
                samples: 4,
            }
        } else {
            Sizes {
                n: 50,
                t_end: REVOLUTION,
                ratios: vec![0.0, 0.25, 0.5, 1.0, 2.0, 3.0, 4.0],
                loop_mesh: [64, 32],
                loop_t: 2.0,
                loop_t_measure: 1.9,
                loop_speeds: vec![0.0, 0.25, 0.5, 1.0, 2.0, 3.0],
                ppc: vec![[2, 2], [3, 3], [4, 4], [6, 6], [8, 8]],
                meshes: vec![32, 50, 71, 100],
                samples: 16,
            }
        }
    }

    pub fn frame(&self, r: f64) -> f64 {
        frame(self.n, self.t_end, r)
    }

    pub fn eddy_dt(&self) -> f64 {
        eddy_dt(self.n, self.t_end, self.frame(*self.ratios.last().expect("ratios")))
    }

    /// One step for every loop run: Courant 0.5 at the largest speed, dividing both the
    /// measurement time and t_end.
    pub fn loop_dt(&self) -> f64 {
        let dx = 2.0 / self.loop_mesh[0] as f64;
        let umax = LOOP_SPEED * self.loop_speeds.last().expect("speeds").max(1.0);
        let dt0 = COURANT * dx / umax;
        let gap = self.loop_t - self.loop_t_measure;
        gap / (gap / dt0).ceil()
    }
}

/// The frame velocity nearest r omega R that carries the eddy an even number of cells of an
/// n x n mesh in t_end, so that shifting back by U t needs no interpolation at the half and
/// the end.
pub fn frame(n: usize, t_end: f64, r: f64) -> f64 {
    let dy = LY / n as f64;
    let cells = 2.0 * (r * OMEGA_R * t_end / (2.0 * dy)).round();
    cells * dy / t_end
}

/// One step for every run of a sweep: Courant 0.5 at the largest |u| = U_max + omega R,
/// dividing t_end into an even number of steps.
pub fn eddy_dt(n: usize, t_end: f64, u_max: f64) -> f64 {
    let dt0 = COURANT * (LY / n as f64) / (u_max + OMEGA_R);
    let m = 2.0 * (t_end / (2.0 * dt0)).ceil();
    t_end / m
}

/// A stationary and a moving run (U the even-cell frame nearest omega R) on n x n cells, with
/// one step (Courant 0.5 at U + omega R).
fn ladder(s: &Sizes, method: Method, n: usize, ppc: Option<[usize; 2]>) -> Case {
    ladder_step(s, method, n, ppc, 1.0)
}

/// A ladder rung with `factor` times the ladders' step (the step rung: how much of the frame
/// difference the time discretisation makes).
fn ladder_step(s: &Sizes, method: Method, n: usize, ppc: Option<[usize; 2]>, factor: f64) -> Case {
    let u = frame(n, s.t_end, 1.0);
    Case::Eddy(EddySweep {
        purpose: Purpose::Ladder,
        method,
        ppc,
        n,
        t_end: s.t_end,
        frames: vec![0.0, u],
        dt: Some(eddy_dt(n, s.t_end, u) * factor),
        samples: s.samples,
        twin: None,
    })
}

/// Two stationary runs on the sweep's mesh with the ladders' step (Courant 0.5 at omega R +
/// the ladder's U), the second perturbed by `twin`.
fn twin(s: &Sizes, method: Method, twin: Twin) -> Case {
    let u = frame(s.n, s.t_end, 1.0);
    Case::Eddy(EddySweep {
        purpose: Purpose::Twin,
        method,
        ppc: None,
        n: s.n,
        t_end: s.t_end,
        frames: vec![0.0, 0.0],
        dt: Some(eddy_dt(s.n, s.t_end, u)),
        samples: s.samples,
        twin: Some(twin),
    })
}

/// The eddy sweeps (fixed step, then own steps; FLIP, then PPM), the loop runs, then the
/// ladders: FLIP's particles per cell on the sweep's mesh, and both methods' meshes (the
/// default-ppc FLIP run on the sweep's mesh serves both ladders).
pub fn plan(options: &Options) -> Vec<Case> {
    let s = Sizes::new(options);
    let frames: Vec<f64> = s.ratios.iter().map(|&r| s.frame(r)).collect();
    let mut cases = Vec::new();
    for dt in [Some(s.eddy_dt()), None] {
        for method in Method::ALL {
            let (n, t_end, frames) = (s.n, s.t_end, frames.clone());
            let purpose = Purpose::Sweep;
            cases.push(Case::Eddy(EddySweep { purpose, method, ppc: None, n, t_end, frames, dt, samples: 2, twin: None }));
        }
    }
    for method in Method::ALL {
        for &speed_ratio in &s.loop_speeds {
            let [nx, ny] = s.loop_mesh;
            let (t_measure, t_end, dt) = (s.loop_t_measure, s.loop_t, s.loop_dt());
            let mut l = LoopRun { method, nx, ny, t_measure, t_end, window: 0.0, speed_ratio, dt };
            let slowest = s.loop_speeds.iter().copied().filter(|&r| r > 0.0).fold(f64::INFINITY, f64::min);
            l.window = l.crossing().unwrap_or(LOOP_BOX[1] / ny as f64 / slowest);
            cases.push(Case::Loop(l));
        }
    }
    for &p in &s.ppc {
        let default = p == [3, 3];
        cases.push(ladder(&s, Method::Flip, s.n, (!default).then_some(p)));
    }
    for &n in &s.meshes {
        if n != s.n {
            cases.push(ladder(&s, Method::Flip, n, None));
        }
        cases.push(ladder(&s, Method::Ppm, n, None));
    }
    cases.push(twin(&s, Method::Flip, Twin::Jitter(TWIN_JITTER)));
    cases.push(ladder_step(&s, Method::Flip, s.n, None, HALF_STEP));
    cases.push(twin(&s, Method::Flip, Twin::Step(TWIN_STEP)));
    cases.push(twin(&s, Method::Ppm, Twin::Step(TWIN_STEP)));
    cases
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_carry_the_eddy_an_even_number_of_cells() {
        for quick in [true, false] {
            let s = Sizes::new(&Options { quick });
            for &r in &s.ratios {
                let cells = s.frame(r) * s.t_end / (LY / s.n as f64);
                assert!((cells - 2.0 * (cells / 2.0).round()).abs() < 1e-9, "{cells}");
                assert!((s.frame(r) / OMEGA_R - r).abs() < 0.1 + 0.05 * r);
            }
            let m = s.t_end / s.eddy_dt();
            assert!((m - 2.0 * (m / 2.0).round()).abs() < 1e-9);
        }
    }

    #[test]
    fn the_loop_is_measured_when_it_has_not_moved_whole_cells_at_any_speed() {
        for quick in [true, false] {
            for case in plan(&Options { quick }) {
                let Case::Loop(l) = case else { continue };
                let steps = |t: f64| t / l.dt;
                // The step lands on both times.
                assert!((steps(l.t_measure) - steps(l.t_measure).round()).abs() < 1e-6);
                assert!((steps(l.t_end) - steps(l.t_end).round()).abs() < 1e-6);
                if l.speed_ratio == 0.0 {
                    continue;
                }
                // At least a fifth of a cell from a whole number of cells, in x and in y ...
                let d = distance_from_whole_cells(l.cells_moved(l.t_measure));
                assert!(d >= 0.2 - 1e-9, "quick {quick} speed {}: {d} cells from whole", l.speed_ratio);
                // ... while t_end is commensurate (named so in the report).
                assert!(distance_from_whole_cells(l.cells_moved(l.t_end)) < 1e-9);
                // The window (one crossing) ends at the measurement time and holds samples.
                assert!(l.crossing().expect("moving") > 2.0 * l.dt);
            }
        }
    }

    #[test]
    fn the_ladders_share_the_default_run_and_carry_even_cells() {
        let cases = plan(&Options { quick: false });
        let ids: Vec<String> = cases.iter().map(|c| c.id()).collect();
        for id in ["eddy_n50_flip", "eddy_n50_ppc4_flip", "eddy_n50_ppc64_flip", "eddy_n100_ppm", "eddy_n32_flip"] {
            assert!(ids.iter().any(|i| i == id), "{id}");
        }
        assert!((loop_energy() - 1.4137166941154067e-7).abs() < 1e-20);
        for c in &cases {
            if let Case::Eddy(e) = c {
                let cells = e.frames[e.frames.len() - 1] * e.t_end / e.dy();
                assert!((cells - 2.0 * (cells / 2.0).round()).abs() < 1e-9, "{}", c.id());
            }
        }
    }
}
