//! Findings of the diffusion study (no I/O): the wave runs' damping and phase speed, grid Rm
//! against C, the double-interpolation coefficient c_B, eta_num against the flow speed, the
//! resistive ladder, and the RT doubling scans and row 4. Times per step come from the cases'
//! [`Cost`] and are kept in fields that are not serialised (cost, not a finding).

use super::plan::{
    ladder, Case, Method, Rt, Run, Sizes, Skipped, Wave, ALFVEN, ATWOOD, K, LADDER_U, LINEAR_LIMIT, METHODS, ROW3, ROW4, RT_T0, RT_T1,
};
use super::run::{CaseResult, RtResult, WaveResult};
use crate::study::{fit, log_crossing, Cost, Done};
use serde::Serialize;
use std::collections::BTreeMap;
use std::f64::consts::PI;

/// A measured value and its standard error.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Est {
    pub value: f64,
    pub se: f64,
}

impl Est {
    pub fn new(value: f64, se: f64) -> Est {
        Est { value, se }
    }

    /// At least twice its standard error from zero.
    pub fn significant(&self) -> bool {
        self.value.abs() >= 2.0 * self.se
    }

    const NAN: Est = Est { value: f64::NAN, se: f64::NAN };
}

/// What a wave run measured.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct WaveRun {
    #[serde(flatten)]
    pub wave: Wave,
    #[serde(rename = "C")]
    pub c: f64,
    /// Amplitude damping rate and its standard error (least squares of log amplitude).
    pub gamma: f64,
    pub gamma_se: f64,
    /// eta_num = 2 gamma / k^2 and its standard error.
    pub eta_num: f64,
    pub eta_num_se: f64,
    /// U dx / eta_num (NaN at U = 0) and its standard error (relative: that of gamma).
    pub grid_rm: f64,
    pub grid_rm_se: f64,
    /// The two-sigma lower bound of the grid Rm where the damping is not significant (an
    /// inverse quantity: its bound is a lower one, not the framework's "< |x| + 2 se").
    pub grid_rm_bound: Option<f64>,
    /// (omega_num - omega) / (k A): the relative error of the wave speed in the fluid frame,
    /// and its standard error (of the phase fit).
    pub speed_err: f64,
    pub speed_err_se: f64,
    pub steps: f64,
    /// Wall time of the run and per step (s; not serialised: cost).
    #[serde(skip)]
    pub wall_s: f64,
    #[serde(skip)]
    pub time_per_step: f64,
}

impl WaveRun {
    /// The damping is at least twice its standard error.
    pub fn significant(&self) -> bool {
        self.gamma > 2.0 * self.gamma_se
    }

    /// Grid Rm as the tables compute it, U / (N eta_num).
    pub fn grid_rm_per_cell(&self) -> f64 {
        self.wave.u / (self.wave.n as f64 * self.eta_num)
    }

    /// The grid Rm with its standard error (meaningful where the damping is significant).
    pub fn grid_rm_est(&self) -> Est {
        let rm = self.grid_rm_per_cell();
        Est::new(rm, (rm * self.gamma_se / self.gamma).abs())
    }

    pub fn eta_num_est(&self) -> Est {
        Est::new(self.eta_num, self.eta_num_se)
    }

    /// The two-sigma lower bound of the grid Rm where the damping is not significant.
    pub fn grid_rm_bound(&self) -> f64 {
        self.wave.u * self.wave.dx() / (2.0 * (self.gamma.abs() + 2.0 * self.gamma_se) / (K * K))
    }

    /// The same bound, U / (N eta_bound).
    pub fn grid_rm_bound_per_cell(&self) -> f64 {
        self.wave.u / (self.wave.n as f64 * 2.0 * (self.gamma.abs() + 2.0 * self.gamma_se) / (K * K))
    }
}

fn wave_run(wave: Wave, r: &WaveResult, cost: &Cost) -> WaveRun {
    let omega = K * (wave.u + ALFVEN);
    let mut amp = Vec::new();
    let mut phase = Vec::new();
    let mut last: Option<f64> = None;
    for m in &r.modes {
        amp.push((m.t, m.amplitude().ln()));
        // Phase against the exact travelling wave, exp(-i omega t), unwrapped.
        let (sin, cos) = (omega * m.t).sin_cos();
        let (re, im) = (m.u.0 * cos - m.u.1 * sin, m.u.0 * sin + m.u.1 * cos);
        let mut d = im.atan2(re);
        if let Some(p) = last {
            d += 2.0 * PI * ((p - d) / (2.0 * PI)).round();
        }
        last = Some(d);
        phase.push((m.t, d));
    }
    let (slope, se) = fit::line(&amp).map_or((f64::NAN, f64::NAN), |l| (l.slope, l.slope_se));
    let (dphase, dphase_se) = fit::line(&phase).map_or((f64::NAN, f64::NAN), |l| (l.slope, l.slope_se));
    let gamma = -slope;
    let eta_num = 2.0 * gamma / (K * K);
    let grid_rm = if wave.u > 0.0 { wave.u * wave.dx() / eta_num } else { f64::NAN };
    let run = WaveRun {
        wave,
        c: wave.courant(),
        gamma,
        gamma_se: se,
        eta_num,
        eta_num_se: 2.0 * se / (K * K),
        grid_rm,
        grid_rm_se: (grid_rm * se / gamma).abs(),
        grid_rm_bound: None,
        speed_err: -dphase / (K * ALFVEN),
        speed_err_se: dphase_se / (K * ALFVEN),
        steps: r.steps,
        wall_s: cost.wall_s,
        time_per_step: cost.wall_s / r.steps,
    };
    WaveRun { grid_rm_bound: (grid_rm.is_finite() && !run.significant()).then(|| run.grid_rm_bound_per_cell()), ..run }
}

/// The wave runs, found by what they are.
struct Waves<'a>(&'a [WaveRun]);

impl Waves<'_> {
    fn find(&self, m: Method, n: usize, u: f64, dt: f64, eta: f64) -> Option<WaveRun> {
        self.0.iter().find(|w| w.wave.is(m, n, u, dt, eta)).copied()
    }
}

/// One point of the grid-Rm-against-C figure of a mesh.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct GridRmPoint {
    pub method: Method,
    #[serde(rename = "U")]
    pub u: f64,
    #[serde(rename = "C")]
    pub c: f64,
    pub gamma: f64,
    pub gamma_se: f64,
    pub grid_rm: f64,
    pub grid_rm_two_sigma_bound: f64,
}

/// Grid Rm against C on one mesh.
#[derive(Clone, Debug, Serialize)]
pub struct GridRmMesh {
    pub n: usize,
    pub points: Vec<GridRmPoint>,
    /// Mean c_B of the lumped inverse at the first flow speed (the Eq. 29 line C / c_B).
    pub c_b_first_flow: f64,
}

/// c_B = (1 - (c_inverse / c_exact)^2) / (k dx)^2 against C for one inverse, mesh and flow.
#[derive(Clone, Debug, Serialize)]
pub struct CbCurve {
    pub method: Method,
    pub n: usize,
    #[serde(rename = "U")]
    pub u: f64,
    pub points: Vec<CbPoint>,
}

/// c_B at one C, with its standard error from the two phase fits.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct CbPoint {
    #[serde(rename = "C")]
    pub c: f64,
    pub c_b: f64,
    #[serde(rename = "c_b_se")]
    pub se: f64,
}

/// The double-interpolation coefficient over every C, U and mesh.
#[derive(Clone, Debug, Serialize)]
pub struct DoubleInterpolation {
    pub lumped_mean: f64,
    pub lumped_range: (f64, f64),
    pub series_mean: f64,
    pub series_range: (f64, f64),
    /// Standard errors of the means (from each run's, taken as independent) and the largest
    /// error of one run's c_B.
    pub lumped_mean_se: f64,
    pub series_mean_se: f64,
    pub lumped_largest_se: f64,
    pub lumped_over_series: f64,
    /// (mesh, mean c_B of the series inverse and its standard error).
    pub series_by_mesh: Vec<(usize, Est)>,
    pub curves: Vec<CbCurve>,
}

/// eta_num against U at the fixed step dt = dx / 8, one method and mesh.
#[derive(Clone, Debug, Serialize)]
pub struct SweepCurve {
    pub method: Method,
    pub n: usize,
    pub dt: f64,
    pub runs: Vec<WaveRun>,
}

/// One rung of the resistive ladder.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Rung {
    pub rm: f64,
    pub eta: f64,
    pub gamma: f64,
    pub gamma_se: f64,
    /// gamma - gamma(eta = 0).
    pub gamma_added: f64,
}

/// The resistive ladder of one method, mesh and C.
#[derive(Clone, Debug, Serialize)]
pub struct LadderFit {
    pub method: Method,
    pub n: usize,
    #[serde(rename = "C")]
    pub c: f64,
    /// Index of C in the plan's ladder C values.
    pub c_index: usize,
    pub gamma_eta0: f64,
    pub gamma_eta0_se: f64,
    /// Slope of the added damping against eta k^2 / 2 (through the origin), its error.
    pub slope_over_theory: f64,
    pub slope_se: f64,
    /// k'^2 / k^2 of the resistive step's operator on this mesh: for a mode uniform in y the
    /// vertex current and the cell curl make the 3-point Laplacian, k'^2 = (2/dx)^2 sin^2(k dx/2).
    pub discrete_k2_over_k2: f64,
    /// eta* = gamma(0) / (slope k^2 / 2), its Rm and grid Rm; the Rm's standard error (from
    /// those of gamma(0) and the slope), and where gamma(0) is below twice its error the lower
    /// bound of Rm* from gamma(0) + 2 se.
    pub eta_equivalent: f64,
    pub rm_equivalent: f64,
    pub rm_equivalent_se: f64,
    pub rm_equivalent_bound: Option<f64>,
    pub grid_rm_equivalent: f64,
    pub rungs: Vec<Rung>,
}

/// One row of the grid-Rm table: the four methods at one mesh, flow and C.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct TableRow {
    pub n: usize,
    #[serde(rename = "U")]
    pub u: f64,
    #[serde(rename = "C")]
    pub c: f64,
    pub lumped: WaveRun,
    pub series: WaveRun,
    pub exact: WaveRun,
    pub ppm: WaveRun,
}

impl TableRow {
    pub fn exact_over_lumped(&self) -> f64 {
        self.exact.grid_rm_per_cell() / self.lumped.grid_rm_per_cell()
    }

    /// Time per step of a method over the lumped inverse's (cost).
    pub fn cost_over_lumped(&self, m: &WaveRun) -> f64 {
        m.time_per_step / self.lumped.time_per_step
    }
}

/// A grid Rm at the smallest and the largest C of the sweep, with its error; where the
/// damping is below twice its error, `bound` is the two-sigma lower bound of the grid Rm.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct AtC {
    #[serde(rename = "C")]
    pub c: f64,
    pub grid_rm: f64,
    pub grid_rm_se: f64,
    pub bound: Option<f64>,
}

impl AtC {
    fn of(c: f64, r: Option<WaveRun>) -> AtC {
        let e = r.map_or(Est::NAN, |r| r.grid_rm_est());
        AtC { c, grid_rm: e.value, grid_rm_se: e.se, bound: r.filter(|r| !r.significant()).map(|r| r.grid_rm_bound_per_cell()) }
    }

    /// The grid Rm, or its lower bound: what can be compared.
    pub fn at_least(&self) -> f64 {
        self.bound.unwrap_or(self.grid_rm)
    }
}

/// The headline wave numbers: finest mesh, first flow, unless named otherwise.
#[derive(Clone, Debug, Serialize)]
pub struct Headline {
    pub n_fine: usize,
    pub n_coarse: usize,
    #[serde(rename = "U")]
    pub u: f64,
    pub lumped_c_small: AtC,
    pub lumped_c_big: AtC,
    pub ppm_c_small: AtC,
    pub ppm_c_big: AtC,
    /// At the second flow speed, smallest C.
    pub lumped_u2_c_small: AtC,
    pub ppm_u2_c_small: AtC,
    pub lumped_coarse_c_small: AtC,
    /// The smallest C of the sweep from which PPM's grid Rm exceeds FLIP's (NaN: none).
    pub ppm_exceeds_lumped_from_c: f64,
    /// Log-log slopes of grid Rm against C (over the C with a significant damping).
    pub slope_lumped_fine: Est,
    pub slope_exact_fine: Est,
    pub slope_ppm_fine: Est,
    pub slope_lumped_coarse: Est,
    pub slope_ppm_coarse: Est,
    /// Over the rows where both dampings are significant.
    pub exact_over_lumped_range: (f64, f64),
    /// PPM's grid Rm at the second over the first flow speed, below C = 1.
    pub ppm_u_ratio_range: (f64, f64),
    /// eta_num at dt = dx / 8, finest mesh: U = 0, U = 2, the largest U.
    pub sweep_lumped: [Est; 3],
    pub sweep_exact: [Est; 3],
    pub sweep_ppm: [Est; 3],
    /// Time per step over the lumped inverse's (not serialised: cost).
    #[serde(skip)]
    pub cost_exact_range: (f64, f64),
    #[serde(skip)]
    pub cost_series_range: (f64, f64),
}

/// What the wave runs showed.
#[derive(Clone, Debug, Serialize)]
pub struct WaveFindings {
    pub runs: Vec<WaveRun>,
    pub grid_rm: Vec<GridRmMesh>,
    pub double_interpolation: DoubleInterpolation,
    pub sweep: Vec<SweepCurve>,
    pub ladder: Vec<LadderFit>,
    pub ladder_skipped: Vec<Skipped>,
    pub table: Vec<TableRow>,
    pub headline: Headline,
}

/// What an RT run measured.
#[derive(Clone, Debug, Serialize)]
pub struct RtRun {
    #[serde(flatten)]
    pub rt: Rt,
    pub c_actual: f64,
    /// Growth rate of sqrt(enstrophy) on [RT_T0, fit_t1] (NaN for a stopped run) and the
    /// fit's standard error.
    pub gamma: f64,
    pub gamma_se: f64,
    pub fit_t1: f64,
    pub stopped: Option<String>,
    /// Wall time of the run and per step (s; not serialised: cost).
    #[serde(skip)]
    pub wall_s: f64,
    #[serde(skip)]
    pub time_per_step: f64,
}

impl RtRun {
    /// Stopped, or growing faster than the unmagnetised interface.
    pub fn unstable(&self) -> bool {
        self.stopped.is_some() || self.gamma > ATWOOD.sqrt()
    }
}

fn rt_run(rt: Rt, r: &RtResult, cost: &Cost) -> RtRun {
    let c_actual = rt.alfven() * (r.t_done / r.steps) / rt.dy();
    let (wall_s, time_per_step) = (cost.wall_s, cost.wall_s / r.steps);
    if r.stopped.is_some() {
        let stopped = r.stopped.clone();
        return RtRun { rt, c_actual, gamma: f64::NAN, gamma_se: f64::NAN, fit_t1: f64::NAN, stopped, wall_s, time_per_step };
    }
    let t1 = r.enstrophy.iter().find(|&&(t, e)| t > RT_T0 && e.sqrt() > LINEAR_LIMIT).map_or(RT_T1, |&(t, _)| t.min(RT_T1));
    let line = fit::log_line(&r.enstrophy, RT_T0, t1);
    let (gamma, gamma_se) = line.map_or((f64::NAN, f64::NAN), |l| (0.5 * l.slope, 0.5 * l.slope_se));
    RtRun { rt, c_actual, gamma, gamma_se, fit_t1: t1, stopped: None, wall_s, time_per_step }
}

/// The RT runs, found by what they are.
struct Rts<'a>(&'a [RtRun]);

impl Rts<'_> {
    fn find(&self, m: Method, field: f64, nx: usize, c: f64, eta: f64) -> Option<&RtRun> {
        self.0.iter().find(|r| r.rt.is(m, field, nx, c, eta))
    }

    fn gamma(&self, m: Method, field: f64, nx: usize, c: f64, eta: f64) -> f64 {
        self.find(m, field, nx, c, eta).map_or(f64::NAN, |r| r.gamma)
    }

    fn gamma_se(&self, m: Method, field: f64, nx: usize, c: f64, eta: f64) -> f64 {
        self.find(m, field, nx, c, eta).map_or(f64::NAN, |r| r.gamma_se)
    }

    /// (eta, gamma) of a method's eta scan at row 3.
    fn scan(&self, m: Method, nx: usize, c: f64, etas: &[f64]) -> Vec<(f64, f64)> {
        etas.iter().filter_map(|&e| self.find(m, ROW3, nx, c, e).map(|f| (e, f.gamma))).collect()
    }
}

/// The doubling procedure at one mesh and C (row 3): grid Rm = A dy / eta.
#[derive(Clone, Debug, Serialize)]
pub struct RtRm {
    pub nx: usize,
    pub ny: usize,
    #[serde(rename = "C")]
    pub c: f64,
    pub lumped_gamma_eta0: f64,
    /// Standard errors of the three rates at eta = 0.
    pub lumped_gamma_eta0_se: f64,
    pub exact_gamma_eta0_se: f64,
    pub ppm_gamma_eta0_se: f64,
    /// The etas of the scan runs whose rates bracket each crossing (the crossing is
    /// interpolated between them, linearly in log eta).
    pub eta_double_bracket: [f64; 2],
    pub eta_equivalent_bracket: [f64; 2],
    pub ppm_eta_double_bracket: [f64; 2],
    pub eta_double: f64,
    pub rm_double: f64,
    pub grid_rm_double: f64,
    pub exact_gamma_eta0: f64,
    /// The eta at which the exact inverse grows as fast as the lumped one at eta = 0.
    pub eta_equivalent_exact: f64,
    pub rm_equivalent_exact: f64,
    pub grid_rm_equivalent_exact: f64,
    pub ppm_gamma_eta0: f64,
    pub ppm_eta_double: f64,
    pub ppm_grid_rm_double: f64,
    /// The doubling procedure on the exact inverse's own rate.
    pub exact_eta_double: f64,
    pub exact_grid_rm_double: f64,
    /// The first eta > 0 of the scan already doubles the rate: the grid Rm is a lower bound.
    pub exact_grid_rm_double_is_lower_bound: bool,
    /// The etas of the two scan runs whose rates bracket the doubled rate.
    pub exact_eta_double_bracket: [f64; 2],
    pub exact_over_lumped_grid_rm_double: f64,
    pub scan_lumped: Vec<(f64, f64)>,
    pub scan_exact: Vec<(f64, f64)>,
    pub scan_ppm: Vec<(f64, f64)>,
    pub eq29_16c: f64,
}

impl RtRm {
    /// Grid Rm of the two scan runs bracketing the exact inverse's doubled rate.
    pub fn exact_grid_rm_bracket(&self) -> [f64; 2] {
        let scale = self.exact_grid_rm_double * self.exact_eta_double;
        [scale / self.exact_eta_double_bracket[1], scale / self.exact_eta_double_bracket[0]]
    }
}

/// The etas of the first two scan runs (in scan order) whose rates bracket `target`.
fn crossing_bracket(scan: &[(f64, f64)], target: f64) -> [f64; 2] {
    scan.windows(2).find(|w| (w[0].1 - target) * (w[1].1 - target) <= 0.0).map_or([f64::NAN; 2], |w| [w[0].0, w[1].0])
}

fn rt_rm(rts: &Rts, sizes: &Sizes, nx: usize, c: f64) -> RtRm {
    let (alfven3, lambda, dy) = (ROW3.sqrt(), 2.0 * PI, 2.0 * PI / (nx / 2) as f64);
    let scan = rts.scan(Method::Lumped, nx, c, &sizes.rt_eta_lumped);
    let g0 = rts.gamma(Method::Lumped, ROW3, nx, c, 0.0);
    let eta_double = log_crossing(&scan, 2.0 * g0);
    let exact_scan = rts.scan(Method::Exact, nx, c, &sizes.rt_eta_exact);
    let eta_equiv = if exact_scan.is_empty() { f64::NAN } else { log_crossing(&exact_scan, g0) };
    let ppm_scan = rts.scan(Method::Ppm, nx, c, &sizes.rt_eta_ppm);
    let gp0 = rts.gamma(Method::Ppm, ROW3, nx, c, 0.0);
    let eta_double_ppm = if ppm_scan.is_empty() { f64::NAN } else { log_crossing(&ppm_scan, 2.0 * gp0) };
    let ge0 = rts.gamma(Method::Exact, ROW3, nx, c, 0.0);
    // Where the exact scan's first eta > 0 already more than doubles the rate, that eta is
    // only an upper bound.
    let exact_bound = exact_scan.get(1).is_some_and(|p| p.1 >= 2.0 * ge0);
    let bracket = crossing_bracket(&exact_scan, 2.0 * ge0);
    let eta_double_exact = match exact_scan.get(1) {
        Some(p) if exact_bound => p.0,
        _ if exact_scan.is_empty() => f64::NAN,
        _ => log_crossing(&exact_scan, 2.0 * ge0),
    };
    let grid = |e: f64| alfven3 * dy / e;
    let rm = |e: f64| alfven3 * lambda / e;
    RtRm {
        nx,
        ny: nx / 2,
        c,
        lumped_gamma_eta0: g0,
        lumped_gamma_eta0_se: rts.gamma_se(Method::Lumped, ROW3, nx, c, 0.0),
        exact_gamma_eta0_se: rts.gamma_se(Method::Exact, ROW3, nx, c, 0.0),
        ppm_gamma_eta0_se: rts.gamma_se(Method::Ppm, ROW3, nx, c, 0.0),
        eta_double_bracket: crossing_bracket(&scan, 2.0 * g0),
        eta_equivalent_bracket: crossing_bracket(&exact_scan, g0),
        ppm_eta_double_bracket: crossing_bracket(&ppm_scan, 2.0 * gp0),
        eta_double,
        rm_double: rm(eta_double),
        grid_rm_double: grid(eta_double),
        exact_gamma_eta0: ge0,
        eta_equivalent_exact: eta_equiv,
        rm_equivalent_exact: rm(eta_equiv),
        grid_rm_equivalent_exact: grid(eta_equiv),
        ppm_gamma_eta0: gp0,
        ppm_eta_double: eta_double_ppm,
        ppm_grid_rm_double: grid(eta_double_ppm),
        exact_eta_double: eta_double_exact,
        exact_grid_rm_double: grid(eta_double_exact),
        exact_grid_rm_double_is_lower_bound: exact_bound,
        exact_eta_double_bracket: bracket,
        exact_over_lumped_grid_rm_double: grid(eta_double_exact) / grid(eta_double),
        scan_lumped: scan,
        scan_exact: exact_scan,
        scan_ppm: ppm_scan,
        eq29_16c: 16.0 * c,
    }
}

/// Table I row 4 at one C (30 x 15, eta = 0).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Row4 {
    #[serde(rename = "C")]
    pub c: f64,
    pub lumped: f64,
    pub series: f64,
    pub exact: f64,
    pub lumped_se: f64,
    pub series_se: f64,
    pub exact_se: f64,
}

/// What the RT runs showed.
#[derive(Clone, Debug, Serialize)]
pub struct RtFindings {
    pub runs: Vec<RtRun>,
    pub grid_rm: Vec<RtRm>,
    /// Row 4 at the exact inverse's C, and at every C of the plan.
    pub row4: Row4,
    pub row4_by_c: Vec<Row4>,
    pub row4_lumped_range: (f64, f64),
    /// Time per step of row 4 at the exact inverse's C over the lumped one's (cost).
    #[serde(skip)]
    pub row4_cost_exact: f64,
    #[serde(skip)]
    pub row4_cost_series: f64,
    pub lumped_gamma0_range: (f64, f64),
    pub grid_rm_double_range: (f64, f64),
}

/// Everything the report and the figures show.
#[derive(Clone, Debug, Serialize)]
pub struct Findings {
    pub plan: Sizes,
    pub wave: WaveFindings,
    pub rt: RtFindings,
    pub runs: usize,
    /// Summed wall time of the cases (not serialised: cost).
    #[serde(skip)]
    pub wall_s: f64,
}

pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len().max(1) as f64
}

pub fn span(v: &[f64]) -> (f64, f64) {
    (v.iter().copied().fold(f64::INFINITY, f64::min), v.iter().copied().fold(f64::NEG_INFINITY, f64::max))
}

/// Grid Rm against C per mesh, and c_B from the wave speeds at equal U and dt.
fn grid_rm(w: &Waves, sizes: &Sizes) -> (Vec<GridRmMesh>, BTreeMap<String, CbCurve>) {
    let mut c_b: BTreeMap<String, CbCurve> = BTreeMap::new();
    let mut meshes = Vec::new();
    for &n in &sizes.meshes {
        let dx = 1.0 / n as f64;
        let mut points = Vec::new();
        for m in METHODS {
            for &u in &sizes.flows {
                for &c in &sizes.courants {
                    let dt = sizes.sweep_dt(n, u, c);
                    let Some(f) = w.find(m, n, u, dt, 0.0) else { continue };
                    let cc = u * dt / dx;
                    let rm = u * dx / f.eta_num;
                    let bound = u * dx / (2.0 * (f.gamma.abs() + 2.0 * f.gamma_se) / (K * K));
                    points.push(GridRmPoint {
                        method: m,
                        u,
                        c: cc,
                        gamma: f.gamma,
                        gamma_se: f.gamma_se,
                        grid_rm: rm,
                        grid_rm_two_sigma_bound: bound,
                    });
                    if m == Method::Lumped || m == Method::Series {
                        if let Some(e) = w.find(Method::Exact, n, u, dt, 0.0) {
                            let r = (1.0 + f.speed_err) / (1.0 + e.speed_err);
                            let cb = (1.0 - r * r) / (K * dx).powi(2);
                            let dr = ((f.speed_err_se / (1.0 + e.speed_err)).powi(2)
                                + ((1.0 + f.speed_err) * e.speed_err_se / (1.0 + e.speed_err).powi(2)).powi(2))
                            .sqrt();
                            let se = 2.0 * r * dr / (K * dx).powi(2);
                            let curve =
                                c_b.entry(format!("{} n{n} U{u}", m.key())).or_insert(CbCurve { method: m, n, u, points: Vec::new() });
                            curve.points.push(CbPoint { c: cc, c_b: cb, se });
                        }
                    }
                }
            }
        }
        let first: Vec<f64> =
            c_b.get(&format!("lumped n{n} U{}", sizes.flows[0])).map(|v| v.points.iter().map(|p| p.c_b).collect()).unwrap_or_default();
        meshes.push(GridRmMesh { n, points, c_b_first_flow: mean(&first) });
    }
    (meshes, c_b)
}

fn double_interpolation(c_b: BTreeMap<String, CbCurve>, sizes: &Sizes) -> DoubleInterpolation {
    let points = |prefix: &str| -> Vec<CbPoint> {
        c_b.iter().filter(|(k, _)| k.starts_with(prefix)).flat_map(|(_, v)| v.points.iter().copied()).collect()
    };
    let values = |prefix: &str| -> Vec<f64> { points(prefix).iter().map(|p| p.c_b).collect() };
    let mean_se = |prefix: &str| {
        let p = points(prefix);
        p.iter().map(|q| q.se * q.se).sum::<f64>().sqrt() / p.len().max(1) as f64
    };
    let (lumped, series) = (values("lumped"), values("series"));
    let (lumped_mean, series_mean) = (mean(&lumped), mean(&series));
    DoubleInterpolation {
        lumped_mean,
        lumped_range: span(&lumped),
        series_mean,
        series_range: span(&series),
        lumped_mean_se: mean_se("lumped"),
        series_mean_se: mean_se("series"),
        lumped_largest_se: points("lumped").iter().map(|p| p.se).fold(0.0, f64::max),
        lumped_over_series: lumped_mean / series_mean,
        series_by_mesh: sizes
            .meshes
            .iter()
            .map(|&n| {
                let prefix = format!("series n{n} ");
                (n, Est::new(mean(&values(&prefix)), mean_se(&prefix)))
            })
            .collect(),
        curves: c_b.into_values().collect(),
    }
}

fn sweep(w: &Waves, sizes: &Sizes) -> Vec<SweepCurve> {
    let mut curves = Vec::new();
    for &n in &sizes.meshes {
        let dt = sizes.fixed_dt(n);
        for m in METHODS {
            let runs = sizes.sweep.iter().filter_map(|&u| w.find(m, n, u, dt, 0.0)).collect();
            curves.push(SweepCurve { method: m, n, dt, runs });
        }
    }
    curves
}

fn ladder_fits(w: &Waves, sizes: &Sizes) -> Vec<LadderFit> {
    let mut fits = Vec::new();
    for &n in &sizes.ladder_meshes {
        for (ci, &c) in sizes.ladder_c.iter().enumerate() {
            let dt = sizes.sweep_dt(n, LADDER_U, c);
            for m in [Method::Lumped, Method::Exact, Method::Ppm] {
                let Some(base) = w.find(m, n, LADDER_U, dt, 0.0) else { continue };
                let rungs: Vec<Rung> = sizes
                    .ladder_rm
                    .iter()
                    .filter_map(|&rm| {
                        let eta = LADDER_U / rm;
                        w.find(m, n, LADDER_U, dt, eta).map(|f| Rung {
                            rm,
                            eta,
                            gamma: f.gamma,
                            gamma_se: f.gamma_se,
                            gamma_added: f.gamma - base.gamma,
                        })
                    })
                    .collect();
                let xy: Vec<(f64, f64)> = rungs.iter().map(|r| (0.5 * r.eta * K * K, r.gamma_added)).collect();
                let (s, s_se) = fit::through_origin(&xy).map_or((f64::NAN, f64::NAN), |f| (f.slope, f.slope_se));
                let eta_star = base.gamma / (s * 0.5 * K * K);
                let rm = LADDER_U / eta_star;
                let rel = ((base.gamma_se / base.gamma).powi(2) + (s_se / s).powi(2)).sqrt();
                let kdx = K / n as f64;
                fits.push(LadderFit {
                    method: m,
                    n,
                    c: LADDER_U * dt * n as f64,
                    c_index: ci,
                    gamma_eta0: base.gamma,
                    gamma_eta0_se: base.gamma_se,
                    slope_over_theory: s,
                    slope_se: s_se,
                    discrete_k2_over_k2: ((kdx / 2.0).sin() / (kdx / 2.0)).powi(2),
                    eta_equivalent: eta_star,
                    rm_equivalent: rm,
                    rm_equivalent_se: (rm * rel).abs(),
                    rm_equivalent_bound: (!base.significant())
                        .then(|| LADDER_U * s * 0.5 * K * K / (base.gamma.abs() + 2.0 * base.gamma_se)),
                    grid_rm_equivalent: LADDER_U / (n as f64 * eta_star),
                    rungs,
                });
            }
        }
    }
    fits
}

/// The grid-Rm table (every mesh, flow and C with all four methods) and PPM's flow ratios.
fn table(w: &Waves, sizes: &Sizes) -> (Vec<TableRow>, Vec<f64>) {
    let at = |m: Method, n: usize, u: f64, c: f64| w.find(m, n, u, sizes.sweep_dt(n, u, c), 0.0);
    let (mut rows, mut ppm_u_ratio) = (Vec::new(), Vec::new());
    for &n in &sizes.meshes {
        for &u in &sizes.flows {
            for &c in &sizes.courants {
                let (Some(lumped), Some(exact), Some(series), Some(ppm)) =
                    (at(Method::Lumped, n, u, c), at(Method::Exact, n, u, c), at(Method::Series, n, u, c), at(Method::Ppm, n, u, c))
                else {
                    continue;
                };
                let cc = u * sizes.sweep_dt(n, u, c) * n as f64;
                rows.push(TableRow { n, u, c: cc, lumped, series, exact, ppm });
                if u == sizes.flows[0] && c < 0.99 {
                    if let Some(p2) = at(Method::Ppm, n, sizes.flows[1], c) {
                        if p2.significant() && ppm.significant() {
                            ppm_u_ratio.push(p2.grid_rm_per_cell() / ppm.grid_rm_per_cell());
                        }
                    }
                }
            }
        }
    }
    (rows, ppm_u_ratio)
}

fn headline(w: &Waves, sizes: &Sizes, rows: &[TableRow], ppm_u_ratio: &[f64]) -> Headline {
    let at = |m: Method, n: usize, u: f64, c: f64| {
        let dt = sizes.sweep_dt(n, u, c);
        w.find(m, n, u, dt, 0.0).map(|f| (u * dt * n as f64, f))
    };
    let (n_fine, n_coarse, u) = (*sizes.meshes.last().expect("meshes"), sizes.meshes[0], sizes.flows[0]);
    let (c_small, c_big) = (sizes.courants[0], *sizes.courants.last().expect("courants"));
    let c_of = |n, u, c| at(Method::Lumped, n, u, c).map_or(f64::NAN, |p| p.0);
    let at_c = |m, n, u, c| AtC::of(c_of(n, u, c), at(m, n, u, c).map(|p| p.1));
    let slope = |m, n| {
        let pts: Vec<(f64, f64)> = sizes
            .courants
            .iter()
            .filter_map(|&c| at(m, n, u, c))
            .filter(|p| p.1.significant())
            .map(|p| (p.0.ln(), p.1.grid_rm_per_cell().ln()))
            .collect();
        fit::line(&pts).map_or(Est::NAN, |l| Est::new(l.slope, l.slope_se))
    };
    let sweep = |m| {
        let dt = sizes.fixed_dt(n_fine);
        let last = *sizes.sweep.last().expect("sweep");
        match (w.find(m, n_fine, 0.0, dt, 0.0), w.find(m, n_fine, 2.0, dt, 0.0), w.find(m, n_fine, last, dt, 0.0)) {
            (Some(a), Some(b), Some(c)) => [a.eta_num_est(), b.eta_num_est(), c.eta_num_est()],
            _ => [Est::NAN; 3],
        }
    };
    let ratio = |f: &dyn Fn(&TableRow) -> f64| span(&rows.iter().map(f).filter(|x| x.is_finite()).collect::<Vec<_>>());
    let both = |r: &TableRow| if r.exact.significant() && r.lumped.significant() { r.exact_over_lumped() } else { f64::NAN };
    let cross = sizes.courants.iter().find(|&&c| at_c(Method::Ppm, n_fine, u, c).at_least() > at_c(Method::Lumped, n_fine, u, c).grid_rm);
    Headline {
        n_fine,
        n_coarse,
        u,
        lumped_c_small: at_c(Method::Lumped, n_fine, u, c_small),
        lumped_c_big: at_c(Method::Lumped, n_fine, u, c_big),
        ppm_c_small: at_c(Method::Ppm, n_fine, u, c_small),
        ppm_c_big: at_c(Method::Ppm, n_fine, u, c_big),
        lumped_u2_c_small: at_c(Method::Lumped, n_fine, sizes.flows[1], c_small),
        ppm_u2_c_small: at_c(Method::Ppm, n_fine, sizes.flows[1], c_small),
        lumped_coarse_c_small: at_c(Method::Lumped, n_coarse, u, c_small),
        ppm_exceeds_lumped_from_c: cross.map_or(f64::NAN, |&c| c_of(n_fine, u, c)),
        slope_lumped_fine: slope(Method::Lumped, n_fine),
        slope_exact_fine: slope(Method::Exact, n_fine),
        slope_ppm_fine: slope(Method::Ppm, n_fine),
        slope_lumped_coarse: slope(Method::Lumped, n_coarse),
        slope_ppm_coarse: slope(Method::Ppm, n_coarse),
        exact_over_lumped_range: ratio(&both),
        ppm_u_ratio_range: span(ppm_u_ratio),
        sweep_lumped: sweep(Method::Lumped),
        sweep_exact: sweep(Method::Exact),
        sweep_ppm: sweep(Method::Ppm),
        cost_exact_range: ratio(&|r| r.cost_over_lumped(&r.exact)),
        cost_series_range: ratio(&|r| r.cost_over_lumped(&r.series)),
    }
}

fn wave_findings(runs: Vec<WaveRun>, sizes: &Sizes) -> WaveFindings {
    let w = Waves(&runs);
    let (grid_rm, c_b) = grid_rm(&w, sizes);
    let (table, ppm_u_ratio) = table(&w, sizes);
    let headline = headline(&w, sizes, &table, &ppm_u_ratio);
    WaveFindings {
        grid_rm,
        double_interpolation: double_interpolation(c_b, sizes),
        sweep: sweep(&w, sizes),
        ladder: ladder_fits(&w, sizes),
        ladder_skipped: ladder(sizes).1,
        table,
        headline,
        runs,
    }
}

fn rt_findings(runs: Vec<RtRun>, sizes: &Sizes) -> RtFindings {
    let rts = Rts(&runs);
    let grid_rm: Vec<RtRm> = sizes
        .rt_meshes()
        .into_iter()
        .flat_map(|nx| sizes.rt_lumped.iter().filter(move |p| p.0 == nx).map(|&(nx, c)| rt_rm(&rts, sizes, nx, c)).collect::<Vec<_>>())
        .collect();
    let row4 = |c: f64| Row4 {
        c,
        lumped: rts.gamma(Method::Lumped, ROW4, 30, c, 0.0),
        series: rts.gamma(Method::Series, ROW4, 30, c, 0.0),
        exact: rts.gamma(Method::Exact, ROW4, 30, c, 0.0),
        lumped_se: rts.gamma_se(Method::Lumped, ROW4, 30, c, 0.0),
        series_se: rts.gamma_se(Method::Series, ROW4, 30, c, 0.0),
        exact_se: rts.gamma_se(Method::Exact, ROW4, 30, c, 0.0),
    };
    let cost = |m: Method, c: f64| rts.find(m, ROW4, 30, c, 0.0).map_or(f64::NAN, |f| f.time_per_step);
    let c4 = sizes.row4_exact[0];
    let at30 = |f: &dyn Fn(&RtRm) -> f64| span(&grid_rm.iter().filter(|j| j.nx == 30).map(f).collect::<Vec<_>>());
    RtFindings {
        row4: row4(c4),
        row4_by_c: sizes.row4_lumped.iter().map(|&c| row4(c)).collect(),
        row4_lumped_range: span(&sizes.row4_lumped.iter().map(|&c| rts.gamma(Method::Lumped, ROW4, 30, c, 0.0)).collect::<Vec<_>>()),
        row4_cost_exact: cost(Method::Exact, c4) / cost(Method::Lumped, c4),
        row4_cost_series: cost(Method::Series, c4) / cost(Method::Lumped, c4),
        lumped_gamma0_range: at30(&|j| j.lumped_gamma_eta0),
        grid_rm_double_range: at30(&|j| j.grid_rm_double),
        grid_rm,
        runs,
    }
}

/// The findings from every planned case, in plan order.
pub fn analyse(done: &[Done<Case, CaseResult>]) -> Findings {
    let sizes = Sizes::new(done.first().is_some_and(|d| d.case.quick));
    let (mut waves, mut rts) = (Vec::new(), Vec::new());
    for d in done {
        match (&d.case.run, &d.result) {
            (Run::Wave(w), CaseResult::Wave(r)) => waves.push(wave_run(*w, r, &d.cost)),
            (Run::Rt(rt), CaseResult::Rt(r)) => rts.push(rt_run(*rt, r, &d.cost)),
            _ => {}
        }
    }
    Findings {
        wave: wave_findings(waves, &sizes),
        rt: rt_findings(rts, &sizes),
        runs: done.len(),
        wall_s: done.iter().map(|d| d.cost.wall_s).sum(),
        plan: sizes,
    }
}
