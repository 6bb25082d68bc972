//! The diffusion cases: Alfven-wave runs (the C sweep, the flow sweep at a fixed step, the
//! resistive ladder) and Rayleigh-Taylor runs (the doubling scans of row 3, the stability
//! probes, row 4), each with a fixed time step so that C is exactly the value plotted.

use crate::study::{CaseSpec, Options, StudyCase};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Wave number of the Alfven wave (one wavelength across the unit box).
pub const K: f64 = 2.0 * PI;
/// Alfven speed of the wave scene (B0 = 1, rho = 1).
pub const ALFVEN: f64 = 1.0;
/// Relative amplitude of the wave.
pub const AMPLITUDE: f64 = 1e-4;
/// Cells across y of the wave box (the wave does not vary in y).
pub const THIN: usize = 4;
/// Largest eta dt / dx^2 of an explicit resistive step that a ladder run may use (the core's
/// own limiter, 0.2 h^2 / eta, is bypassed by the fixed time step).
pub const RESISTIVE_LIMIT: f64 = 0.2;
/// Flow speed of the resistive ladder.
pub const LADDER_U: f64 = 2.0;
/// Atwood number of the RT scene, and its fit window (as the `rt` study's slow rows).
pub const ATWOOD: f64 = 0.6;
pub const RT_AMPLITUDE: f64 = 1e-6;
pub const RT_T0: f64 = 12.0;
pub const RT_T1: f64 = 24.0;
pub const LINEAR_LIMIT: f64 = 0.05;
/// The paper's row 3 and row 4 fields and its computed growth rate of row 4.
pub const ROW3: f64 = 0.60;
pub const ROW4: f64 = 0.62;
pub const PAPER_ROW4: f64 = 0.072;
/// The paper's lumped row-3 rate (Table I) and its doubling grid Rm (Sec. IV.B).
pub const PAPER_ROW3: f64 = 0.098;

/// A convection back end with, for FLIP, its inverse of Eq. 21.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    Lumped,
    Series,
    Exact,
    Ppm,
}

pub const METHODS: [Method; 4] = [Method::Lumped, Method::Series, Method::Exact, Method::Ppm];

impl Method {
    pub fn key(self) -> &'static str {
        match self {
            Method::Lumped => "lumped",
            Method::Series => "series",
            Method::Exact => "exact",
            Method::Ppm => "ppm",
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Method::Lumped => "FLIP lumped",
            Method::Series => "FLIP series (2 terms)",
            Method::Exact => "FLIP exact",
            Method::Ppm => "PPM",
        }
    }

    /// Palette index of the method's curves.
    pub fn color(self) -> usize {
        match self {
            Method::Lumped => 0,
            Method::Series => 3,
            Method::Exact => 2,
            Method::Ppm => 1,
        }
    }

    /// The CSV code of the method (0 lumped, 1 series, 2 exact, 3 ppm).
    pub fn code(self) -> f64 {
        self as usize as f64
    }

    /// The back end's overrides.
    fn overrides(self, s: CaseSpec) -> CaseSpec {
        match self {
            Method::Ppm => s.with("method.kind=\"ppm\""),
            _ => s.with("method.kind=\"flip\"").with(format!("method.inverse=\"{}\"", self.key())),
        }
    }
}

/// Sizes of one variant (quick or full).
#[derive(Clone, Debug, Serialize)]
pub struct Sizes {
    /// Wave runs: nominal length, snapshot intervals (odd and prime: with a stride of whole
    /// steps between snapshots, see [`stride`], neither the spacing nor the end is a whole
    /// number of cells moved unless every step is, at C = 1).
    pub t_end: f64,
    pub intervals: usize,
    pub meshes: Vec<usize>,
    pub flows: Vec<f64>,
    pub courants: Vec<f64>,
    /// Flow speeds at the fixed step dt = dx / 8.
    pub sweep: Vec<f64>,
    /// Resistive ladder: physical Rm = U lambda / eta, at U = 2 and these C, meshes.
    pub ladder_rm: Vec<f64>,
    pub ladder_c: Vec<f64>,
    pub ladder_meshes: Vec<usize>,
    /// RT: (mesh, C) of the lumped ladders, C of the exact ladder and of PPM, and the etas.
    pub rt_lumped: Vec<(usize, f64)>,
    pub rt_exact: Vec<f64>,
    /// Single eta = 0 runs of row 3 probing the stability of a method at larger C.
    pub rt_probe: Vec<(Method, f64)>,
    pub rt_ppm: Vec<f64>,
    pub rt_eta_lumped: Vec<f64>,
    pub rt_eta_exact: Vec<f64>,
    pub rt_eta_ppm: Vec<f64>,
    /// Row 4: C of the lumped, series and exact runs (30 x 15).
    pub row4_lumped: Vec<f64>,
    pub row4_series: Vec<f64>,
    pub row4_exact: Vec<f64>,
    /// Series inverse on row 3 at the exact ladder's C (eta = 0), for the table.
    pub rt_series_row3: bool,
}

impl Sizes {
    pub fn new(quick: bool) -> Sizes {
        if quick {
            // Sized for CI (about 20 s of CPU): one wave mesh, the exact inverse's RT runs at
            // C = 0.5 (stable there in the full plan) and a shorter eta scan.
            Sizes {
                t_end: 1.0,
                intervals: 7,
                meshes: vec![16],
                flows: vec![2.0, 4.0],
                courants: vec![0.2, 0.5, 1.0],
                sweep: vec![0.0, 2.0, 4.0, 8.0],
                ladder_rm: vec![100.0, 300.0, 1000.0, 3000.0],
                ladder_c: vec![1.0],
                ladder_meshes: vec![16],
                rt_lumped: vec![(30, 0.5), (30, 1.0)],
                rt_exact: vec![0.5],
                rt_probe: vec![],
                rt_ppm: vec![0.5],
                rt_eta_lumped: vec![0.0, 0.1, 0.2, 0.4],
                rt_eta_exact: vec![0.0, 1e-4, 1e-3, 0.02],
                rt_eta_ppm: vec![0.0, 0.01, 0.03],
                row4_lumped: vec![0.5, 1.0],
                row4_series: vec![0.5],
                row4_exact: vec![0.5],
                rt_series_row3: false,
            }
        } else {
            let mut rt_lumped: Vec<(usize, f64)> = [0.1, 0.2, 0.3, 0.5, 0.7, 1.0].iter().map(|&c| (30, c)).collect();
            rt_lumped.extend([(60, 0.3), (60, 1.0)]);
            Sizes {
                t_end: 2.0,
                intervals: 17,
                meshes: vec![16, 32],
                flows: vec![2.0, 4.0],
                courants: vec![0.1, 0.2, 0.35, 0.5, 0.7, 1.0],
                sweep: vec![0.0, 1.0, 2.0, 3.0, 4.0, 6.0, 8.0],
                ladder_rm: vec![30.0, 100.0, 300.0, 1000.0, 3000.0],
                ladder_c: vec![0.1, 1.0],
                ladder_meshes: vec![16, 32],
                rt_lumped,
                rt_exact: vec![0.1, 0.3],
                rt_probe: vec![(Method::Exact, 0.5), (Method::Ppm, 0.5), (Method::Ppm, 1.0)],
                rt_ppm: vec![0.1, 0.3],
                rt_eta_lumped: vec![0.0, 0.03, 0.1, 0.2, 0.4],
                rt_eta_exact: vec![0.0, 1e-4, 3e-4, 1e-3, 0.005, 0.01, 0.02, 0.04],
                rt_eta_ppm: vec![0.0, 0.003, 0.01, 0.03],
                row4_lumped: vec![0.1, 0.2, 0.3, 0.5, 0.7, 1.0],
                row4_series: vec![0.1, 0.3, 1.0],
                row4_exact: vec![0.1, 0.3],
                rt_series_row3: true,
            }
        }
    }

    /// The step of the C sweep at mesh n, flow u and Courant number c: C dx / U.
    pub fn sweep_dt(&self, n: usize, u: f64, c: f64) -> f64 {
        c / (n as f64 * u)
    }

    /// The fixed step dt = dx / 8 of the flow sweep at mesh n.
    pub fn fixed_dt(&self, n: usize) -> f64 {
        1.0 / (8.0 * n as f64)
    }

    /// The meshes of the RT lumped ladders, in plan order.
    pub fn rt_meshes(&self) -> Vec<usize> {
        let mut v: Vec<usize> = self.rt_lumped.iter().map(|p| p.0).collect();
        v.dedup();
        v
    }
}

/// One Alfven-wave run: method, cells per wavelength, flow speed, fixed step, resistivity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wave {
    pub method: Method,
    pub n: usize,
    pub u: f64,
    pub dt: f64,
    pub eta: f64,
    /// Steps between snapshots, and snapshot intervals: the run ends at intervals x stride x dt.
    pub stride: usize,
    pub intervals: usize,
}

impl Wave {
    pub fn dx(&self) -> f64 {
        1.0 / self.n as f64
    }

    /// C = U dt / dx.
    pub fn courant(&self) -> f64 {
        self.u * self.dt / self.dx()
    }

    pub fn t_end(&self) -> f64 {
        (self.intervals * self.stride) as f64 * self.dt
    }

    /// Cells the flow has moved at the end of the run (FLIP's particles sit at their starting
    /// offsets where this is a whole number).
    pub fn cells_moved(&self) -> f64 {
        self.u * self.t_end() / self.dx()
    }

    /// Whether this is the run (method, n, u, dt, eta) (dt to a relative 1e-9).
    pub fn is(&self, method: Method, n: usize, u: f64, dt: f64, eta: f64) -> bool {
        self.method == method && self.n == n && key(self.u) == key(u) && (self.dt / dt - 1.0).abs() < 1e-9 && key(self.eta) == key(eta)
    }

    fn spec(&self, id: String) -> CaseSpec {
        let times: Vec<String> = (0..=self.intervals).map(|j| format!("{:?}", (j * self.stride) as f64 * self.dt)).collect();
        let s = CaseSpec::new(id, "expr.toml", &[])
            .with("scene.params.rho=1.0")
            .with("scene.params.p=0.6")
            .with(format!("scene.params.ux={:?}", self.u))
            .with("scene.params.uy=0.0")
            .with(format!("scene.params.uz=\"{:.12}*cos(TAU*x)\"", AMPLITUDE * ALFVEN))
            .with("scene.params.bx=1.0")
            .with(format!("scene.params.bz=\"0-{:.12}*cos(TAU*x)\"", AMPLITUDE))
            .with(format!("mesh.nx={}", self.n))
            .with(format!("mesh.ny={THIN}"))
            .with(format!("mesh.extent=[[0.0, 1.0], [0.0, {:?}]]", THIN as f64 / self.n as f64))
            .with(format!("scene.t_end={:?}", self.t_end()))
            .with(format!("method.dt={:?}", self.dt))
            .with(format!("output.snapshots=[{}]", times.join(", ")));
        let s = self.method.overrides(s);
        if self.eta > 0.0 {
            s.with(format!("physics.eta={:?}", self.eta))
        } else {
            s
        }
    }
}

/// One Rayleigh-Taylor run (Table I's scene at a field row).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rt {
    pub method: Method,
    /// (kA)^2 / kg.
    pub field: f64,
    pub nx: usize,
    /// Alfven Courant number A dt / dy asked for (A^2 = field, in units sqrt(g/k)).
    pub c: f64,
    pub eta: f64,
}

impl Rt {
    pub fn dy(&self) -> f64 {
        2.0 * PI / (self.nx / 2) as f64
    }

    pub fn alfven(&self) -> f64 {
        self.field.sqrt()
    }

    /// The step asked for: C dy / A, shortened to divide t_end.
    pub fn dt(&self) -> f64 {
        let dt0 = self.c * self.dy() / self.alfven();
        RT_T1 / (RT_T1 / dt0).ceil()
    }

    /// Whether this is the run (method, field, nx, c, eta).
    pub fn is(&self, method: Method, field: f64, nx: usize, c: f64, eta: f64) -> bool {
        self.method == method && key(self.field) == key(field) && self.nx == nx && key(self.c) == key(c) && key(self.eta) == key(eta)
    }

    fn spec(&self, id: String) -> CaseSpec {
        let s = CaseSpec::new(id, "rt.toml", &[])
            .with(format!("scene.params.field={:?}", self.field))
            .with(format!("scene.params.amplitude={RT_AMPLITUDE:e}"))
            .with(format!("scene.t_end={RT_T1:?}"))
            .with(format!("mesh.nx={}", self.nx))
            .with(format!("mesh.ny={}", self.nx / 2))
            .with("output.snapshots=[]")
            // dt = dt_max unless the explicit resistive limit 0.2 dy^2 / eta is shorter; the
            // Alfven limiter is lifted so that C reaches 1.
            .with(format!("method.dt_max={:?}", self.dt()))
            .with("method.alfven_courant=100.0");
        let s = self.method.overrides(s);
        if self.eta > 0.0 {
            s.with(format!("physics.eta={:?}", self.eta))
        } else {
            s
        }
    }
}

/// A run of either scene.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Run {
    Wave(Wave),
    Rt(Rt),
}

/// A planned case: a run and the plan it belongs to (a quick record never passes for a full one).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub run: Run,
    pub quick: bool,
}

/// A number as an exact key (to 1e-6) for comparing planned values.
pub fn key(x: f64) -> i64 {
    (x * 1e6).round() as i64
}

impl StudyCase for Case {
    /// "wave_lumped_n32_u2_dt3.125e-3_eta0e0", "quick_rt_exact_f0.6_n30_c0.3_eta1e-4".
    fn id(&self) -> String {
        let quick = if self.quick { "quick_" } else { "" };
        match self.run {
            Run::Wave(w) => format!("{quick}wave_{}_n{}_u{}_dt{:e}_eta{:e}", w.method.key(), w.n, w.u, w.dt, w.eta),
            Run::Rt(r) => format!("{quick}rt_{}_f{}_n{}_c{}_eta{:e}", r.method.key(), r.field, r.nx, r.c, r.eta),
        }
    }
}

impl Case {
    /// The scene file and overrides of this case.
    pub fn spec(&self) -> CaseSpec {
        match self.run {
            Run::Wave(w) => w.spec(self.id()),
            Run::Rt(r) => r.spec(self.id()),
        }
    }
}

/// A resistive-ladder rung left out: its explicit resistive number eta dt / dx^2 would exceed
/// [`RESISTIVE_LIMIT`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Skipped {
    pub n: usize,
    #[serde(rename = "C")]
    pub c: f64,
    pub rm: f64,
    pub eta_dt_over_dx2: f64,
}

/// A resistive-ladder rung of the plan: mesh, step and eta.
#[derive(Clone, Copy, Debug)]
pub struct Rung {
    pub n: usize,
    pub dt: f64,
    pub eta: f64,
}

/// The ladder rungs of the plan, and those skipped.
pub fn ladder(sizes: &Sizes) -> (Vec<Rung>, Vec<Skipped>) {
    let (mut rungs, mut skipped) = (Vec::new(), Vec::new());
    for &n in &sizes.ladder_meshes {
        for &c in &sizes.ladder_c {
            let dt = sizes.sweep_dt(n, LADDER_U, c);
            for &rm in &sizes.ladder_rm {
                let eta = LADDER_U / rm;
                let number = eta * dt * (n * n) as f64;
                if number > RESISTIVE_LIMIT {
                    skipped.push(Skipped { n, c, rm, eta_dt_over_dx2: number });
                } else {
                    rungs.push(Rung { n, dt, eta });
                }
            }
        }
    }
    (rungs, skipped)
}

/// Distance of x from the nearest whole number.
pub fn off_grid(x: f64) -> f64 {
    (x - x.round()).abs()
}

/// Steps between snapshots for a run at Courant number c and step dt: the stride nearest the
/// nominal t_end / (intervals dt) whose snapshot spacing and end are at least 0.12 cell from a
/// whole number of cells moved (the one farthest from it if none is). At C = 1 every step moves one
/// cell, so no stride helps: the nominal one is kept.
fn stride(sizes: &Sizes, c: f64, dt: f64) -> usize {
    let nominal = sizes.t_end / (sizes.intervals as f64 * dt);
    let score = |s: usize| off_grid(c * s as f64).min(off_grid(c * (s * sizes.intervals) as f64));
    let mut candidates: Vec<usize> = ((nominal.round() as usize).saturating_sub(4).max(1)..=nominal.round() as usize + 4).collect();
    candidates.sort_by(|a, b| (*a as f64 - nominal).abs().total_cmp(&(*b as f64 - nominal).abs()));
    let best = candidates.iter().copied().fold(candidates[0], |b, s| if score(s) > score(b) + 1e-9 { s } else { b });
    candidates.into_iter().find(|&s| score(s) >= 0.12).unwrap_or(best)
}

/// The wave runs, each once, in plan order: the C sweep, the flow sweep, the ladder.
fn waves(sizes: &Sizes) -> Vec<Wave> {
    let mut waves: Vec<Wave> = Vec::new();
    let mut push = |method, n, u, dt, eta| {
        if !waves.iter().any(|w| w.is(method, n, u, dt, eta)) {
            let stride = stride(sizes, u * dt * n as f64, dt);
            waves.push(Wave { method, n, u, dt, eta, stride, intervals: sizes.intervals });
        }
    };
    for &n in &sizes.meshes {
        for &u in &sizes.flows {
            for &c in &sizes.courants {
                for m in METHODS {
                    push(m, n, u, sizes.sweep_dt(n, u, c), 0.0);
                }
            }
        }
        for &u in &sizes.sweep {
            for m in METHODS {
                push(m, n, u, sizes.fixed_dt(n), 0.0);
            }
        }
    }
    for r in ladder(sizes).0 {
        for m in [Method::Lumped, Method::Exact, Method::Ppm] {
            push(m, r.n, LADDER_U, r.dt, r.eta);
        }
    }
    waves
}

/// The RT runs in plan order.
fn rts(sizes: &Sizes) -> Vec<Rt> {
    let mut rts = Vec::new();
    let row3 = |method, nx, c, eta| Rt { method, field: ROW3, nx, c, eta };
    for &(nx, c) in &sizes.rt_lumped {
        rts.extend(sizes.rt_eta_lumped.iter().map(|&eta| row3(Method::Lumped, nx, c, eta)));
    }
    for &c in &sizes.rt_exact {
        rts.extend(sizes.rt_eta_exact.iter().map(|&eta| row3(Method::Exact, 30, c, eta)));
    }
    rts.extend(sizes.rt_probe.iter().map(|&(m, c)| row3(m, 30, c, 0.0)));
    for &c in &sizes.rt_ppm {
        rts.extend(sizes.rt_eta_ppm.iter().map(|&eta| row3(Method::Ppm, 30, c, eta)));
    }
    for (m, cs) in [(Method::Lumped, &sizes.row4_lumped), (Method::Series, &sizes.row4_series), (Method::Exact, &sizes.row4_exact)] {
        rts.extend(cs.iter().map(|&c| Rt { method: m, field: ROW4, nx: 30, c, eta: 0.0 }));
    }
    if sizes.rt_series_row3 {
        rts.extend(sizes.rt_exact.iter().map(|&c| row3(Method::Series, 30, c, 0.0)));
    }
    rts
}

/// Every case: the wave runs, then the RT runs.
pub fn plan(options: &Options) -> Vec<Case> {
    let sizes = Sizes::new(options.quick);
    let quick = options.quick;
    let waves = waves(&sizes).into_iter().map(|w| Case { run: Run::Wave(w), quick });
    waves.chain(rts(&sizes).into_iter().map(|r| Case { run: Run::Rt(r), quick })).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wave_samples_are_off_the_grid_below_c_1() {
        for quick in [true, false] {
            let cases = plan(&Options { quick });
            let waves: Vec<Wave> = cases.iter().filter_map(|c| if let Run::Wave(w) = c.run { Some(w) } else { None }).collect();
            for w in waves.iter().filter(|w| w.u > 0.0 && w.courant() < 0.99) {
                let (spacing, end) = (off_grid(w.courant() * w.stride as f64), off_grid(w.cells_moved()));
                assert!(spacing >= 0.1 && end >= 0.1, "{w:?}: snapshot spacing {spacing}, end {end} cells off the grid");
                assert!((w.t_end() / Sizes::new(quick).t_end - 1.0).abs() < 0.15, "{w:?}");
            }
            // At C = 1 every step moves a whole cell: the plan keeps such runs (PPM's exact shift).
            assert!(waves.iter().any(|w| (w.courant() - 1.0).abs() < 1e-12));
        }
    }
}
