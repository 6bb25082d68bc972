//! Findings of the rt study (no I/O): Table I's growth rates, their convergence with the mesh,
//! the resistivity scan, the energy error, and the numbers of Figs. 5-8.

use super::plan::{self, Case, Growth, Purpose, Variant, ATWOOD, FIG_AMPLITUDE, FIG_DT, KA, LINEAR_LIMIT, NX, PAPER, ROWS};
use super::run::{CaseResult, Frame};
use crate::study::{fit, log_crossing, Done};
use flipmhd::scene::generators::rt_growth_rate;
use serde::Serialize;
use std::f64::consts::PI;

/// A growth rate of sqrt(E) (half the least-squares slope of ln E) over [t0, t1], with its
/// standard error from the residuals.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Rate {
    pub value: f64,
    pub se: f64,
    pub t0: f64,
    pub t1: f64,
}

impl Rate {
    /// The rate of `samples` over [t0, t1]; NaN with fewer than three points.
    pub fn of(samples: &[(f64, f64)], t0: f64, t1: f64) -> Rate {
        let line = fit::log_line(samples, t0, t1).filter(|l| l.n >= 3);
        line.map_or(Rate { value: f64::NAN, se: f64::NAN, t0, t1 }, |l| Rate { value: 0.5 * l.slope, se: 0.5 * l.slope_se, t0, t1 })
    }

    /// Whether the rate is a measurement: at least twice its standard error.
    pub fn measured(&self) -> bool {
        self.value.abs() >= 2.0 * self.se
    }
}

/// How the window of a fit was chosen.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WindowRule {
    /// The longest stretch of the linear phase on which a perfect run of the discretisation
    /// (the discrete theory's replay of the same start) grows at its fastest mode's rate
    /// within [`SETTLE_TOL`] locally (over [`LOCAL_SPAN`]): the same rule for every method.
    Settled,
    /// The class's fixed window, ended early at the end of the linear phase: runs without a
    /// discrete theory (no remap, a physical resistivity) or whose perfect run does not settle
    /// (a neutral discretisation: nothing grows).
    Fixed,
}

/// A perfect run of the discretisation has settled where its local rate is within this of
/// the mode's.
pub const SETTLE_TOL: f64 = 2e-3;
/// The span of the local rate.
pub const LOCAL_SPAN: f64 = 1.0;
/// A settled window is at least this long.
pub const MIN_WINDOW: f64 = 2.0;

/// A growth run's rates: the headline window (its rule), and the class's fixed window.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Fit {
    /// The headline: sqrt of the enstrophy of the perturbed mode (m = 1 across y, from the
    /// snapshots; the whole enstrophy where the run kept none) over the headline window.
    pub enstrophy: Rate,
    /// sqrt of the whole enstrophy (Eq. 38) and of the kinetic energy over the same window.
    pub total: Rate,
    pub kinetic: Rate,
    pub rule: WindowRule,
    /// sqrt of the whole enstrophy over the fixed window of the class (the former study's
    /// reading).
    pub fixed: Rate,
    /// sqrt of the whole enstrophy from the window's start to the end of the linear phase.
    pub to_linear_end: Rate,
    /// The discrete theory's rate, and what its perfect run reads on the headline window (the
    /// headline's measure) and on the fixed window (the whole enstrophy); None without a
    /// discrete theory.
    pub discrete: Option<f64>,
    pub perfect: Option<f64>,
    pub perfect_fixed: Option<f64>,
    /// The discrete theory does not grow (its fastest mode grows less than e-fold over the
    /// run): the fit then reads the window, not a growth, and is reported as a bound.
    pub not_growing: bool,
}

impl Fit {
    /// The headline rate's error against the discrete theory (relative).
    pub fn against_discrete(&self) -> f64 {
        self.discrete.map_or(f64::NAN, |d| self.enstrophy.value / d - 1.0)
    }
}

/// One row of Table I at 30 x 15.
#[derive(Clone, Debug, Serialize)]
pub struct TableRow {
    pub field: f64,
    /// Chandrasekhar with k, and with k' in the magnetic term.
    pub theory_k: f64,
    pub theory_kprime: f64,
    pub paper: f64,
    pub flip: Fit,
    pub ppm: Fit,
    /// The Lagrangean mesh without remap.
    pub lag: Fit,
    /// FLIP with the exact inverse (full plan only).
    pub exact: Option<Fit>,
}

impl TableRow {
    pub fn fit(&self, v: Variant) -> Option<&Fit> {
        match v {
            Variant::Flip => Some(&self.flip),
            Variant::Ppm => Some(&self.ppm),
            Variant::Lag => Some(&self.lag),
            Variant::Exact => self.exact.as_ref(),
        }
    }

    /// The headline enstrophy rate of a variant, NaN where it was not run.
    pub fn rate(&self, v: Variant) -> f64 {
        self.fit(v).map_or(f64::NAN, |f| f.enstrophy.value)
    }

    /// The discrete theory of a variant, NaN without one.
    pub fn discrete(&self, v: Variant) -> f64 {
        self.fit(v).and_then(|f| f.discrete).unwrap_or(f64::NAN)
    }
}

/// Rows 1-2 on one mesh.
#[derive(Clone, Debug, Serialize)]
pub struct Resolution {
    pub field: f64,
    pub method: Variant,
    pub nx: usize,
    pub ny: usize,
    pub theory_k: f64,
    pub theory_kprime: f64,
    pub fit: Fit,
    /// (enstrophy rate - theory_kprime) / theory_kprime.
    pub error_rel: f64,
}

/// Error against the k' theory at 60 x 30 over that at 30 x 15 (first order: 0.5).
#[derive(Clone, Copy, Debug, Serialize)]
pub struct ErrorRatios {
    pub flip_row1: f64,
    pub flip_row2: f64,
    pub ppm_row1: f64,
    pub ppm_row2: f64,
}

/// The 0.60 row against a physical resistivity: the paper's doubling estimate and the eta at
/// which other variants reach FLIP's eta = 0 rate, as magnetic Reynolds numbers.
#[derive(Clone, Debug, Serialize)]
pub struct Resistivity {
    /// (eta, enstrophy rate on the scan's fixed window), eta = 0 first.
    pub flip: Vec<(f64, Rate)>,
    pub ppm: Vec<(f64, Rate)>,
    pub flip_exact: Vec<(f64, Rate)>,
    pub eta_double_flip: f64,
    pub eta_equivalent_flip_exact: f64,
    pub eta_equivalent_ppm: f64,
    pub rm_double: f64,
    pub grid_rm_double: f64,
    pub rm_equivalent_exact: f64,
    pub grid_rm_equivalent_exact: f64,
    /// Eq. 29 with the Alfven Courant number, and Eq. 28's diffusivity dx^2 / (16 dt).
    pub eq29_16c_alfven: f64,
    pub eq28_eta: f64,
    /// FLIP's discrete theory of row 3 at 30 x 15 against the time step (dt, rate): the
    /// lumped inverse's spurious growth does not scale like Eq. 28's dx^2 / (16 dt).
    pub lumped_rate_by_dt: Vec<(f64, f64)>,
}

/// The energy error (E_tot - E_tot(0)) / (E_mag - E_mag(0)) of the figure runs.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Energy {
    /// Largest |error| for 1 <= t <= 5: FLIP, PPM, FLIP on the Lagrangean mesh.
    pub max_t1_5: [f64; 3],
    /// Largest |error| for 1 <= t <= Fig. 6's time: FLIP, PPM.
    pub max_to_fig6: [f64; 2],
    /// |error| at Fig. 7's time: FLIP, PPM.
    pub at_fig7: [f64; 2],
    /// The run ended at kAt = 4.67 exactly: its last (short) step, the change of E_tot in it
    /// and per step before it (mean of the ten before), over the magnetic-energy change.
    pub short_dt: f64,
    pub short_jump: f64,
    pub short_before: f64,
}

/// A quantity of the four kAt = 2.8 runs.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Meshes {
    pub flip_eulerian: f64,
    pub flip_lagrangean: f64,
    pub ppm_eulerian: f64,
    pub lagrangean_no_remap: f64,
}

/// The numbers of Figs. 5-8.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct FigureNumbers {
    /// Initial interface velocity of the figure runs, units of sqrt(g/k).
    pub amplitude: f64,
    pub t_fig6: f64,
    pub t_fig7: f64,
    pub kat_fig6: f64,
    pub kat_fig7: f64,
    /// Penetration of the heavy fluid below the interface, in units of 1/k.
    pub spike_fig6: f64,
    pub spike_fig7: f64,
    /// Particles per cell at Fig. 7's time: Lagrangean mesh (quadrilateral test and
    /// `Mesh::locate`, and their disagreements), Eulerian mesh.
    pub lagrangean_ppc: (usize, usize),
    pub lagrangean_ppc_locate: (usize, usize),
    pub locate_disagreements: usize,
    pub eulerian_ppc: (usize, usize),
    /// Where the continued Lagrangean run lost convexity (None: it did not by t = 12).
    pub lag_failure_t: Option<f64>,
    pub lag_failure_kat: Option<f64>,
    /// Magnetic-energy change from t = 0 and enstrophy at Fig. 7's time.
    pub delta_e_mag: Meshes,
    pub enstrophy: Meshes,
}

/// Samples (t, value) of one drawn curve.
pub type Curve = Vec<(f64, f64)>;

/// What the figures draw.
#[derive(Clone, Debug, Default)]
pub struct Curves {
    /// sqrt(E / E(first step)) of the Table I runs at 30 x 15: (row, FLIP, PPM).
    pub enstrophy: Vec<(f64, Curve, Curve)>,
    /// Energy error series: FLIP, PPM, FLIP on the Lagrangean mesh.
    pub energy: [Curve; 3],
    /// Frames: FLIP and PPM at t = 0, Fig. 6, Fig. 7; FLIP and no-remap on the Lagrangean mesh.
    pub flip: [Frame; 3],
    pub ppm: [Frame; 3],
    pub flip_lag: Frame,
    pub ppm_lag: Frame,
}

/// A perfect run's reading of a window (relative to its discrete theory), by start.
#[derive(Clone, Debug, Serialize)]
pub struct StartReading {
    pub field: f64,
    pub method: Variant,
    pub discrete: f64,
    /// (t0, t1, velocity start's reading / discrete, displacement start's / discrete).
    pub windows: Vec<(f64, f64, f64, f64)>,
}

/// The windows of [`StartReading`]: early ones, the fixed window of rows 1-2, a late one.
pub const START_WINDOWS: [[f64; 2]; 5] = [[0.0, 2.0], [1.0, 3.0], [2.0, 5.0], [4.0, 8.0], [6.0, 12.0]];

/// Everything the report says.
#[derive(Clone, Debug, Serialize)]
pub struct Findings {
    pub quick: bool,
    /// Start amplitudes, end times and fixed windows of rows 1-2, rows 3-4 and the
    /// resistivity scan; every window ends where sqrt(enstrophy) first exceeds `linear_limit`.
    pub rows_1_2: Growth,
    pub rows_3_4: Growth,
    pub scan: Growth,
    pub linear_limit: f64,
    pub settle_tol: f64,
    pub local_span: f64,
    pub min_window: f64,
    pub resolutions: Vec<usize>,
    pub table1: Vec<TableRow>,
    pub resolution: Vec<Resolution>,
    pub error_ratio_30_to_60: ErrorRatios,
    pub row2_over_row4_flip: f64,
    pub row4_over_row2_flip: f64,
    pub resistivity: Resistivity,
    /// What a start and a window do to a perfect run's reading (rows 1-2 at 30 x 15).
    pub starts: Vec<StartReading>,
    pub energy: Energy,
    pub figures: FigureNumbers,
    #[serde(skip)]
    pub curves: Curves,
}

impl Findings {
    /// The enstrophy rate of a variant in Table I row `r` at 30 x 15.
    pub fn g(&self, v: Variant, r: usize) -> f64 {
        self.table1[r].rate(v)
    }

    /// The fit of rows 1-2 on an nx mesh.
    pub fn resolved(&self, field: f64, method: Variant, nx: usize) -> Option<&Fit> {
        self.resolution.iter().find(|e| e.field == field && e.method == method && e.nx == nx).map(|e| &e.fit)
    }
}

/// Chandrasekhar's rate with k (None) or with k' at ny cells per wavelength.
pub fn theory(field: f64, ny: Option<usize>) -> f64 {
    rt_growth_rate(ATWOOD, field, ny)
}

/// The last sample before sqrt(E) first exceeds the linear limit (the run's last sample if
/// it never does).
fn linear_end(samples: &[(f64, f64)]) -> f64 {
    let mut last = samples.first().map_or(0.0, |p| p.0);
    for p in samples {
        if p.1.sqrt() > LINEAR_LIMIT {
            break;
        }
        last = p.0;
    }
    last
}

/// The longest stretch of consecutive samples up to `end` (the later one of equal length),
/// at least MIN_WINDOW long, on which the perfect run's local rate (its fit over LOCAL_SPAN
/// about each sample) is within SETTLE_TOL of the discrete rate.
fn settled_window(perfect: &[(f64, f64)], rate: f64, end: f64) -> Option<(f64, f64)> {
    let (first, last) = (perfect.first()?.0, perfect.last()?.0);
    let h = 0.5 * LOCAL_SPAN;
    let settled =
        |t: f64| t - h >= first && t + h <= last && t <= end && (Rate::of(perfect, t - h, t + h).value / rate - 1.0).abs() < SETTLE_TOL;
    let mut best: Option<(f64, f64)> = None;
    let mut open: Option<f64> = None;
    for (k, p) in perfect.iter().enumerate() {
        let ok = settled(p.0);
        if ok && open.is_none() {
            open = Some(p.0);
        }
        let closes = open.is_some() && (!ok || k + 1 == perfect.len());
        if closes {
            let t1 = if ok { p.0 } else { perfect[k - 1].0 };
            let t0 = open.take().expect("open");
            if best.is_none_or(|b| t1 - t0 >= b.1 - b.0) {
                best = Some((t0, t1));
            }
        }
    }
    best.filter(|b| b.1 - b.0 >= MIN_WINDOW - 1e-9)
}

/// Fit a growth run of class `class`: the settled window where the discrete theory's
/// perfect run settles (its end up to the end of the linear phase), else the fixed window
/// ended at the end of the linear phase; and, beside them, the rate to the end of the linear
/// phase from the window's start.
pub fn fit_growth(r: &CaseResult, class: Growth) -> Fit {
    let (e, k) = (r.samples(&r.enstrophy), r.samples(&r.e_kin));
    let end = linear_end(&e);
    let [f0, f1] = class.fixed;
    // The headline measures the perturbed mode alone where the run kept it.
    let with_mode = !r.mode.is_empty();
    let headline = if with_mode { r.mode.clone() } else { e.clone() };
    let perfect_total = r.discrete.as_ref().map(|d| r.samples(&d.replay));
    let perfect = r.discrete.as_ref().map(|d| if with_mode { r.samples(&d.replay_mode) } else { r.samples(&d.replay) });
    // A discretisation grows if its fastest mode grows e-fold over the run.
    let grows = |d: &&super::run::Discrete| d.rate * class.t_end > 1.0;
    let settled = r.discrete.as_ref().filter(grows).zip(perfect.as_ref()).and_then(|(d, p)| settled_window(p, d.rate, end));
    let (rule, t0, t1) = settled.map_or((WindowRule::Fixed, f0, f1.min(end)), |(t0, t1)| (WindowRule::Settled, t0, t1));
    Fit {
        enstrophy: Rate::of(&headline, t0, t1),
        total: Rate::of(&e, t0, t1),
        kinetic: Rate::of(&k, t0, t1),
        rule,
        fixed: Rate::of(&e, f0, f1.min(end)),
        to_linear_end: Rate::of(&e, t0, end),
        discrete: r.discrete.as_ref().map(|d| d.rate),
        perfect: perfect.as_ref().map(|p| Rate::of(p, t0, t1).value),
        perfect_fixed: perfect_total.as_ref().map(|p| Rate::of(p, f0, f1.min(end)).value),
        not_growing: r.discrete.as_ref().is_some_and(|d| !grows(&d)),
    }
}

/// The finished cases, looked up by what they are.
struct Cases<'a>(&'a [Done<Case, CaseResult>]);

impl<'a> Cases<'a> {
    fn find(&self, p: impl Fn(&Case) -> bool) -> Option<&'a CaseResult> {
        self.0.iter().find(|d| p(&d.case)).map(|d| &d.result)
    }

    fn table(&self, v: Variant, row: usize, nx: usize) -> Option<&'a CaseResult> {
        self.find(|c| c.variant == v && c.purpose == Purpose::Table { row } && c.nx == nx)
    }

    fn eta(&self, v: Variant, eta: f64) -> &'a CaseResult {
        self.find(|c| c.variant == v && c.purpose == Purpose::Eta { eta }).expect("the plan has every resistivity run")
    }

    fn figure(&self, v: Variant, lagrangean: bool) -> &'a CaseResult {
        self.find(|c| c.variant == v && c.purpose == Purpose::Figure && c.lagrangean == lagrangean).expect("the plan has every figure run")
    }

    fn purpose(&self, p: Purpose) -> &'a CaseResult {
        self.find(|c| c.purpose == p).expect("the plan has the run")
    }
}

/// The findings of every planned case.
pub fn analyse(done: &[Done<Case, CaseResult>]) -> Findings {
    let cases = Cases(done);
    let quick = cases.table(Variant::Exact, 0, NX).is_none();
    let options = crate::study::Options { quick };
    let resolutions = plan::resolutions(&options);
    let table1 = table(&cases);
    let (resolution, error_ratio_30_to_60) = convergence(&cases, &resolutions);
    let g = |v: Variant, r: usize| table1[r].rate(v);
    let row2_over_row4_flip = g(Variant::Flip, 1) / g(Variant::Flip, 3);
    let row4_over_row2_flip = g(Variant::Flip, 3) / g(Variant::Flip, 1);
    let resistivity = resistivity(&cases, &options);
    let starts = starts(&cases);
    let (energy, energy_curves) = energy(&cases);
    let figures = figure_numbers(&cases);
    let (ff, fp) = (cases.figure(Variant::Flip, false), cases.figure(Variant::Ppm, false));
    let frames = |r: &CaseResult| [0.0, plan::t_fig6(), plan::t_fig7()].map(|t| r.frame_at(t).clone());
    let curves = Curves {
        enstrophy: enstrophy_curves(&cases),
        energy: energy_curves,
        flip: frames(ff),
        ppm: frames(fp),
        flip_lag: cases.figure(Variant::Flip, true).frame_at(plan::t_fig7()).clone(),
        ppm_lag: cases.figure(Variant::Lag, true).frame_at(plan::t_fig7()).clone(),
    };
    Findings {
        quick,
        rows_1_2: plan::FAST,
        rows_3_4: plan::SLOW,
        scan: plan::SCAN,
        linear_limit: LINEAR_LIMIT,
        settle_tol: SETTLE_TOL,
        local_span: LOCAL_SPAN,
        min_window: MIN_WINDOW,
        resolutions,
        table1,
        resolution,
        error_ratio_30_to_60,
        row2_over_row4_flip,
        row4_over_row2_flip,
        resistivity,
        starts,
        energy,
        figures,
        curves,
    }
}

fn table(cases: &Cases) -> Vec<TableRow> {
    let ny0 = NX / 2;
    ROWS.iter()
        .enumerate()
        .map(|(r, &f)| {
            let class = if r < 2 { plan::FAST } else { plan::SLOW };
            let fit_of = |v: Variant| cases.table(v, r, NX).map(|c| fit_growth(c, class));
            let need = |v: Variant| fit_of(v).expect("the plan has every Table I run");
            TableRow {
                field: f,
                theory_k: theory(f, None),
                theory_kprime: theory(f, Some(ny0)),
                paper: PAPER[r],
                flip: need(Variant::Flip),
                ppm: need(Variant::Ppm),
                lag: need(Variant::Lag),
                exact: fit_of(Variant::Exact),
            }
        })
        .collect()
}

/// Rows 1-2 on every mesh, and the error ratio from 30 x 15 to 60 x 30.
fn convergence(cases: &Cases, resolutions: &[usize]) -> (Vec<Resolution>, ErrorRatios) {
    let mut entries = Vec::new();
    let mut ratio = [[f64::NAN; 2]; 2];
    for (r, &field) in ROWS.iter().enumerate().take(2) {
        for (m, method) in [Variant::Flip, Variant::Ppm].into_iter().enumerate() {
            let mut errors = Vec::new();
            for &nx in resolutions {
                let ft = fit_growth(cases.table(method, r, nx).expect("the plan has every resolution run"), plan::FAST);
                let (th, th_p) = (theory(field, None), theory(field, Some(nx / 2)));
                let error_rel = (ft.enstrophy.value - th_p) / th_p;
                errors.push(error_rel.abs());
                entries.push(Resolution { field, method, nx, ny: nx / 2, theory_k: th, theory_kprime: th_p, fit: ft, error_rel });
            }
            ratio[m][r] = errors[1] / errors[0];
        }
    }
    (entries, ErrorRatios { flip_row1: ratio[0][0], flip_row2: ratio[0][1], ppm_row1: ratio[1][0], ppm_row2: ratio[1][1] })
}

fn resistivity(cases: &Cases, options: &crate::study::Options) -> Resistivity {
    let scan = |v: Variant, list: Variant| -> Vec<(f64, Rate)> {
        plan::etas(options, list).iter().map(|&e| (e, fit_growth(cases.eta(v, e), plan::SCAN).enstrophy)).collect()
    };
    let (flip, ppm) = (scan(Variant::Flip, Variant::Flip), scan(Variant::Ppm, Variant::Flip));
    let flip_exact = scan(Variant::Exact, Variant::Exact);
    let g0 = flip.first().map_or(f64::NAN, |p| p.1.value);
    let values = |s: &[(f64, Rate)]| s.iter().map(|p| (p.0, p.1.value)).collect::<Vec<_>>();
    let eta_double_flip = log_crossing(&values(&flip), 2.0 * g0);
    let eta_equivalent_flip_exact = log_crossing(&values(&flip_exact), g0);
    let eta_equivalent_ppm = log_crossing(&values(&ppm), g0);
    let lambda = 2.0 * PI; // wavelength = Ly with k = 1
    let dy = lambda / (NX / 2) as f64;
    let alfven = ROWS[2].sqrt(); // A = sqrt(0.6) sqrt(g/k)
    let rm = |eta: f64| alfven * lambda / eta;
    let grid_rm = |eta: f64| alfven * dy / eta;
    Resistivity {
        eta_double_flip,
        eta_equivalent_flip_exact,
        eta_equivalent_ppm,
        rm_double: rm(eta_double_flip),
        grid_rm_double: grid_rm(eta_double_flip),
        rm_equivalent_exact: rm(eta_equivalent_flip_exact),
        grid_rm_equivalent_exact: grid_rm(eta_equivalent_flip_exact),
        eq29_16c_alfven: 16.0 * alfven * FIG_DT / dy,
        eq28_eta: dy * dy / (16.0 * FIG_DT),
        lumped_rate_by_dt: [0.1, 0.05, 0.025, 0.0125]
            .iter()
            .map(|&dt| {
                let cfg = crate::theory::RtConfig { dt, ..crate::theory::RtConfig::paper(NX, NX / 2, ROWS[2]) };
                (dt, crate::theory::rt_discrete_rate(&cfg, crate::theory::Variant::Flip))
            })
            .collect(),
        flip,
        ppm,
        flip_exact,
    }
}

/// What the velocity and the displacement start read on each of [`START_WINDOWS`] in a
/// perfect run of rows 1-2 at 30 x 15 (relative to the discrete rate).
fn starts(cases: &Cases) -> Vec<StartReading> {
    let mut out = Vec::new();
    for (r, &field) in ROWS.iter().enumerate().take(2) {
        for method in [Variant::Flip, Variant::Ppm] {
            let Some(c) = cases.table(method, r, NX) else { continue };
            let Some(d) = c.discrete.as_ref() else { continue };
            let (v, x) = (c.samples(&d.replay), c.samples(&d.replay_displacement));
            let read = |s: &[(f64, f64)], [a, b]: [f64; 2]| Rate::of(s, a, b).value / d.rate;
            let windows = START_WINDOWS.iter().map(|&w| (w[0], w[1], read(&v, w), read(&x, w))).collect();
            out.push(StartReading { field, method, discrete: d.rate, windows });
        }
    }
    out
}

/// (t, (E_tot - E_tot(0)) / (E_mag - E_mag(0))) after the first sample.
fn energy_error(r: &CaseResult) -> Vec<(f64, f64)> {
    let (et, em) = (&r.e_tot, &r.e_mag);
    r.t.iter().zip(et.iter().zip(em)).skip(1).map(|(&t, (&e, &m))| (t, (e - et[0]) / (m - em[0]))).collect()
}

fn max_abs(s: &[(f64, f64)], a: f64, b: f64) -> f64 {
    s.iter().filter(|p| p.0 >= a && p.0 <= b).map(|p| p.1.abs()).fold(0.0, f64::max)
}

/// The sample of s nearest to t.
fn nearest(s: &[(f64, f64)], t: f64) -> f64 {
    s.iter().min_by(|a, b| (a.0 - t).abs().total_cmp(&(b.0 - t).abs())).map_or(f64::NAN, |p| p.1)
}

fn energy(cases: &Cases) -> (Energy, [Vec<(f64, f64)>; 3]) {
    let (t6, t7) = (plan::t_fig6(), plan::t_fig7());
    let (ef, ep, efl) = (
        energy_error(cases.figure(Variant::Flip, false)),
        energy_error(cases.figure(Variant::Ppm, false)),
        energy_error(cases.figure(Variant::Flip, true)),
    );
    let short = cases.purpose(Purpose::ShortStep);
    let (et, em) = (&short.e_tot, &short.e_mag);
    let n = et.len();
    let dm = em[n - 1] - em[0];
    let e = Energy {
        max_t1_5: [max_abs(&ef, 1.0, 5.0), max_abs(&ep, 1.0, 5.0), max_abs(&efl, 1.0, 5.0)],
        max_to_fig6: [max_abs(&ef, 1.0, t6), max_abs(&ep, 1.0, t6)],
        at_fig7: [nearest(&ef, t7).abs(), nearest(&ep, t7).abs()],
        short_dt: short.dt[n - 1],
        short_jump: (et[n - 1] - et[n - 2]) / dm,
        short_before: (et[n - 2] - et[n - 12]) / 10.0 / dm,
    };
    (e, [ef, ep, efl])
}

/// Penetration of the heavy fluid below the interface (x = 2 pi), in units of 1/k.
fn spike(f: &Frame) -> f64 {
    f.heavy.iter().map(|p| 2.0 * PI - p[0]).fold(f64::NEG_INFINITY, f64::max)
}

fn figure_numbers(cases: &Cases) -> FigureNumbers {
    let (t6, t7) = (plan::t_fig6(), plan::t_fig7());
    let (ff, fp, fl, pl) = (
        cases.figure(Variant::Flip, false),
        cases.figure(Variant::Ppm, false),
        cases.figure(Variant::Flip, true),
        cases.figure(Variant::Lag, true),
    );
    let counts = |r: &CaseResult| r.frame_at(t7).counts.unwrap_or_default();
    let (lag, eul) = (counts(fl), counts(ff));
    let failure = cases.purpose(Purpose::LagFailure);
    let at = |r: &CaseResult, column: &[f64], t: f64| nearest(&r.samples(column), t);
    let dmag = |r: &CaseResult| at(r, &r.e_mag, t7) - at(r, &r.e_mag, 0.0);
    let ens = |r: &CaseResult| at(r, &r.enstrophy, t7);
    let lag_failure_t = failure.stopped.as_ref().and_then(|_| failure.t.last().copied());
    FigureNumbers {
        amplitude: FIG_AMPLITUDE,
        t_fig6: t6,
        t_fig7: t7,
        kat_fig6: t6 * KA,
        kat_fig7: t7 * KA,
        spike_fig6: spike(ff.frame_at(t6)),
        spike_fig7: spike(ff.frame_at(t7)),
        lagrangean_ppc: lag.polygon,
        lagrangean_ppc_locate: lag.locate,
        locate_disagreements: lag.disagreements,
        eulerian_ppc: eul.polygon,
        lag_failure_t,
        lag_failure_kat: lag_failure_t.map(|t| t * KA),
        delta_e_mag: Meshes { flip_eulerian: dmag(ff), flip_lagrangean: dmag(fl), ppm_eulerian: dmag(fp), lagrangean_no_remap: dmag(pl) },
        enstrophy: Meshes { flip_eulerian: ens(ff), flip_lagrangean: ens(fl), ppm_eulerian: ens(fp), lagrangean_no_remap: ens(pl) },
    }
}

/// sqrt(E / E(first step)) of the Table I runs at 30 x 15.
fn enstrophy_curves(cases: &Cases) -> Vec<(f64, Curve, Curve)> {
    let curve = |r: &CaseResult| {
        let e0 = r.enstrophy.get(1).copied().unwrap_or(1.0).max(1e-300);
        r.t.iter().zip(&r.enstrophy).skip(1).map(|(&t, &e)| (t, (e / e0).sqrt())).collect::<Vec<_>>()
    };
    ROWS.iter()
        .enumerate()
        .map(|(r, &f)| {
            let get = |v: Variant| cases.table(v, r, NX).expect("the plan has every Table I run");
            (f, curve(get(Variant::Flip)), curve(get(Variant::Ppm)))
        })
        .collect()
}
