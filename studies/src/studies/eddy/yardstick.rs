//! Converged yardsticks (issue 11 item 5), no I/O: a Richardson estimate of a quantity from the
//! three finest rungs of a mesh ladder with its observed order, the reference of each eddy
//! quantity chosen from the four ladders (two methods, two frames: the continuum eddy is the
//! same in both frames), and the mesh on which a ladder's distance from the reference falls
//! to a target distance.

use serde::Serialize;

/// Observed orders taken as a ladder in its asymptotic range: positive and no higher than a
/// smooth-solution order of these second-order schemes could plausibly reach.
pub const ORDER_RANGE: (f64, f64) = (0.5, 4.0);
/// Safety factor of the Richardson uncertainty (Roache's grid convergence index, three meshes).
pub const SAFETY: f64 = 1.25;

/// Why a ladder's three finest rungs do or do not give a Richardson estimate.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Monotone, contracting, order within [`ORDER_RANGE`].
    Converged,
    /// Fewer than three finite rungs.
    TooFewRungs,
    /// The two last changes have opposite signs (or one is zero).
    NotMonotone,
    /// The last change is not smaller than the one before, once the mesh ratios are allowed
    /// for (an order <= 0).
    NotContracting,
    /// Monotone and contracting, but the observed order lies outside [`ORDER_RANGE`].
    OrderOutOfRange,
}

impl Verdict {
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Converged => "converged",
            Verdict::TooFewRungs => "not converged (fewer than three rungs)",
            Verdict::NotMonotone => "not converged (the three finest rungs are not monotone)",
            Verdict::NotContracting => "not converged (the last change is not smaller than the one before)",
            Verdict::OrderOutOfRange => "not converged (observed order outside 0.5 to 4)",
        }
    }
}

/// A Richardson estimate from the three finest rungs (N_c < N_m < N_f cells across) of
/// q(N) = q* + C N^-p.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Richardson {
    pub verdict: Verdict,
    /// The observed order p (where the rungs are monotone and contracting, also when it is
    /// out of range).
    pub order: Option<f64>,
    /// The extrapolated q* where converged, else the finest rung's value.
    pub value: f64,
    /// Converged: SAFETY |q* - q_f| (the grid convergence index as an absolute error); not
    /// converged: |q_f - q_m|, a lower bound on the finest rung's error.
    pub uncertainty: f64,
    pub finest: f64,
    /// q_f - q_m.
    pub last_change: f64,
    /// The order of the triple one rung coarser, where there is one that is monotone and
    /// contracting: a check that the ladder is in its asymptotic range.
    pub order_coarser: Option<f64>,
}

impl Richardson {
    pub fn converged(&self) -> bool {
        self.verdict == Verdict::Converged
    }
}

/// The order p of q(N) = q* + C N^-p through three rungs, if the changes are monotone and
/// contracting: the root of (1 - r2^-p) / (r1^p - 1) = (q_f - q_m) / (q_m - q_c) with
/// r1 = N_m / N_c, r2 = N_f / N_m (unequal ratios allowed), by bisection. The left side falls
/// from ln r2 / ln r1 at p -> 0 to 0 as p grows.
pub fn observed_order(n: [f64; 3], q: [f64; 3]) -> Result<f64, Verdict> {
    let (e_cm, e_mf) = (q[1] - q[0], q[2] - q[1]);
    let rho = e_mf / e_cm;
    if !rho.is_finite() || rho <= 0.0 {
        return Err(Verdict::NotMonotone);
    }
    let (r1, r2) = (n[1] / n[0], n[2] / n[1]);
    let g = |p: f64| (1.0 - r2.powf(-p)) / (r1.powf(p) - 1.0);
    if rho >= r2.ln() / r1.ln() {
        return Err(Verdict::NotContracting);
    }
    let (mut lo, mut hi) = (1e-9, 60.0);
    if rho <= g(hi) {
        return Ok(hi);
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if g(mid) > rho {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Ok(0.5 * (lo + hi))
}

/// The Richardson estimate of a ladder (meshes increasing, values beside them; non-finite
/// values, from stopped runs, are left out).
pub fn richardson(ns: &[usize], values: &[f64]) -> Richardson {
    let pts: Vec<(f64, f64)> = ns.iter().zip(values).filter(|p| p.1.is_finite()).map(|(&n, &q)| (n as f64, q)).collect();
    let k = pts.len();
    let finest = pts.last().map_or(f64::NAN, |p| p.1);
    let last_change = if k >= 2 { pts[k - 1].1 - pts[k - 2].1 } else { f64::NAN };
    let triple = |i: usize| observed_order([pts[i].0, pts[i + 1].0, pts[i + 2].0], [pts[i].1, pts[i + 1].1, pts[i + 2].1]);
    let not = |verdict: Verdict, order: Option<f64>| Richardson {
        verdict,
        order,
        value: finest,
        uncertainty: last_change.abs(),
        finest,
        last_change,
        order_coarser: if k >= 4 { triple(k - 4).ok() } else { None },
    };
    if k < 3 {
        return not(Verdict::TooFewRungs, None);
    }
    match triple(k - 3) {
        Err(v) => not(v, None),
        Ok(p) if !(ORDER_RANGE.0..=ORDER_RANGE.1).contains(&p) => not(Verdict::OrderOutOfRange, Some(p)),
        Ok(p) => {
            let r2 = pts[k - 1].0 / pts[k - 2].0;
            let value = finest + last_change / (r2.powf(p) - 1.0);
            Richardson {
                verdict: Verdict::Converged,
                order: Some(p),
                value,
                uncertainty: SAFETY * (value - finest).abs(),
                ..not(Verdict::Converged, Some(p))
            }
        }
    }
}

/// One ladder's estimate of a quantity.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Estimate {
    /// "FLIP stationary", "PPM moving", ...
    pub ladder: String,
    pub ns: Vec<usize>,
    pub values: Vec<f64>,
    pub richardson: Richardson,
}

/// The reference of one quantity: the converged estimate with the smallest uncertainty; where
/// no ladder converges, the finest rung of the ladder whose last change is smallest relative
/// to its value, flagged as not converged (its uncertainty the last change, a lower bound).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Reference {
    pub quantity: String,
    pub value: f64,
    pub uncertainty: f64,
    pub converged: bool,
    /// The ladder the reference comes from.
    pub source: String,
    pub order: Option<f64>,
    /// Largest minus smallest converged estimate (None with fewer than two).
    pub spread: Option<f64>,
    pub estimates: Vec<Estimate>,
}

pub fn reference(quantity: &str, estimates: Vec<Estimate>) -> Reference {
    let converged: Vec<&Estimate> = estimates.iter().filter(|e| e.richardson.converged()).collect();
    let key = |e: &&Estimate| e.richardson.uncertainty / e.richardson.value.abs().max(f64::MIN_POSITIVE);
    let cmp = |a: &&Estimate, b: &&Estimate| key(a).total_cmp(&key(b));
    let best = converged.iter().copied().min_by(cmp).or_else(|| estimates.iter().filter(|e| e.richardson.finest.is_finite()).min_by(cmp));
    let spread = (converged.len() >= 2).then(|| {
        let v = converged.iter().map(|e| e.richardson.value);
        v.clone().fold(f64::NEG_INFINITY, f64::max) - v.fold(f64::INFINITY, f64::min)
    });
    let (value, uncertainty, ok, source, order) = best.map_or((f64::NAN, f64::NAN, false, String::new(), None), |e| {
        let r = &e.richardson;
        (r.value, r.uncertainty, r.converged(), e.ladder.clone(), r.order)
    });
    Reference { quantity: quantity.to_string(), value, uncertainty, converged: ok, source, order, spread, estimates }
}

/// The mesh (cells across) on which a ladder's distance |q - q_ref| first falls to `target`,
/// interpolated linearly in log distance against log N between the rungs that bracket it:
/// `Some(ns[0])` if the coarsest rung is already there, `None` if no rung is.
pub fn needed_mesh(ns: &[usize], values: &[f64], reference: f64, target: f64) -> Option<f64> {
    let d: Vec<f64> = values.iter().map(|q| (q - reference).abs()).collect();
    if d.first().is_some_and(|&x| x <= target) {
        return ns.first().map(|&n| n as f64);
    }
    (1..ns.len()).find(|&k| d[k] <= target && d[k - 1] > target).map(|k| {
        let (n0, n1) = (ns[k - 1] as f64, ns[k] as f64);
        if d[k] <= 0.0 || target <= 0.0 {
            return n1;
        }
        let f = (d[k - 1] / target).ln() / (d[k - 1] / d[k]).ln();
        (n0.ln() + f * (n1 / n0).ln()).exp()
    })
}
