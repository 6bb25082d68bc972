//! The report's tables: errors per rung, cost per step, every run.

use super::analysis::{Findings, Ladder, Rung};
use super::measures::MEASURES;
use super::plan::{RT_ATWOOD, RT_FIELD};
use super::report::{fixed2, sci2, secs};
use super::run::Measured;
use crate::study::format::measured;
use crate::study::Table;
use flipmhd::scene::generators::rt_growth_rate;

/// Errors and wall times per rung, one column per method; a windowed measure's cell gives its
/// mean, the band over the window and the value at the measurement time.
pub fn error_table(ladders: &[Ladder]) -> String {
    let mut ns: Vec<f64> = ladders.iter().flat_map(|l| l.n.iter().copied()).collect();
    ns.sort_by(f64::total_cmp);
    ns.dedup();
    let header = std::iter::once("n".to_string()).chain(ladders.iter().map(|l| l.method.label().to_string()));
    let mut t = Table::new(header);
    for n in &ns {
        let cells = ladders.iter().map(|l| match l.n.iter().position(|m| m == n) {
            Some(k) => match (l.bands.get(k), l.error_se.get(k)) {
                (Some(b), _) => format!("{} [{}, {}]; {} ({})", sci2(b.mean), sci2(b.min), sci2(b.max), sci2(b.at_t1), secs(l.wall_s[k])),
                (None, Some(se)) => format!("{} ({})", measured(l.error[k], *se), secs(l.wall_s[k])),
                (None, None) => format!("{} ({})", sci2(l.error[k]), secs(l.wall_s[k])),
            },
            None => String::new(),
        });
        t = t.row(std::iter::once(n.to_string()).chain(cells));
    }
    t = t.row(
        std::iter::once("order (fit; finest pair)".to_string())
            .chain(ladders.iter().map(|l| format!("{}; {}", measured(l.order_fit, l.order_fit_se), fixed2(l.order_finest_pair)))),
    );
    t = t.row(std::iter::once("wall time ~ n^k, k".to_string()).chain(ladders.iter().map(|l| fixed2(l.wall_exponent()))));
    let legend = if ladders.iter().any(|l| !l.bands.is_empty()) {
        "Cells: time mean over the window [band min, max]; value at the measurement time (wall time of the run)."
    } else if ladders.iter().any(|l| !l.error_se.is_empty()) {
        "Cells: error ± its standard error from the fit, or a bound (< |error| + 2 se) where the error is not at least \
         twice its standard error (wall time of the run)."
    } else {
        "Cells: error (wall time of the run)."
    };
    let legend = format!(
        "{legend} Order: least-squares fit ± its standard error (a bound where the order is not at least twice it; with \
         two rungs the fit has no error); between the two finest rungs."
    );
    format!("{}\n{legend}\n", t.markdown())
}

/// Time per step of every run.
pub fn cost_table(f: &Findings) -> Table {
    f.rungs().fold(Table::new(["Problem", "Method", "n", "mesh", "steps", "time per step", "(per cell)"]), |t, r| {
        let per_step = r.time_per_step();
        t.row([
            r.problem.key().to_string(),
            r.method.key().to_string(),
            r.n.to_string(),
            format!("{} x {}", r.result.nx, r.result.ny),
            r.result.steps.to_string(),
            format!("{:.3} ms", 1e3 * per_step),
            format!("({:.2} us)", 1e6 * per_step / (r.result.nx * r.result.ny) as f64),
        ])
    })
}

/// Every run: mesh, steps, cost, every error measure and the further numbers measured.
pub fn runs_table(f: &Findings) -> Table {
    let cell = |x: f64| if x.is_finite() { format!("{x:e}") } else { String::new() };
    let rows: Vec<(&Rung, Vec<(&str, f64)>)> = f.rungs().map(|r| (r, extras(r))).collect();
    let mut extra_keys: Vec<&str> = Vec::new();
    for (_, e) in &rows {
        for (k, _) in e {
            if !extra_keys.contains(k) {
                extra_keys.push(k);
            }
        }
    }
    let base = [
        "problem",
        "method",
        "n",
        "nx",
        "ny",
        "steps",
        "dt_min",
        "dt_max",
        "wall_s",
        "time_per_step_s",
        "cpu_s",
        "load_average_1min",
        "repeats",
        "status",
    ];
    let header = base.iter().copied().chain(MEASURES.iter().map(|m| m.key())).chain(extra_keys.iter().copied());
    rows.iter().fold(Table::new(header), |t, (r, extra)| {
        let mut row = vec![
            r.problem.key().to_string(),
            r.method.key().to_string(),
            r.n.to_string(),
            r.result.nx.to_string(),
            r.result.ny.to_string(),
            r.result.steps.to_string(),
            cell(r.result.dt_min),
            cell(r.result.dt_max),
            cell(r.cost.wall_s),
            cell(r.time_per_step()),
            r.cost.cpu_s.map_or(String::new(), cell),
            r.cost.load.map_or(String::new(), cell),
            r.cost.repeats.to_string(),
            r.result.stopped.as_ref().map_or("completed".to_string(), |m| format!("stopped: {m}")),
        ];
        row.extend(MEASURES.iter().map(|m| if m.problem() == r.problem { cell(r.error(*m)) } else { String::new() }));
        row.extend(extra_keys.iter().map(|k| extra.iter().find(|e| e.0 == *k).map_or(String::new(), |e| cell(e.1))));
        t.row(row)
    })
}

/// The numbers of a run besides its error measures.
fn extras(r: &Rung) -> Vec<(&'static str, f64)> {
    match &r.result.measured {
        Some(Measured::Alfven { phase_speed_rel_err, amplitude_ratio, .. }) => {
            vec![("phase_speed_rel_err", *phase_speed_rel_err), ("amplitude_ratio", *amplitude_ratio)]
        }
        Some(Measured::Wave(w)) => vec![
            ("wave_error_rms_staggered", w.rms_staggered),
            ("wave_error_rms_t0", w.rms_t0),
            ("wave_error_rms_vs_start", w.rms_vs_start),
            ("l1_rel", w.l1_rel),
        ],
        Some(Measured::FieldLoop(e)) => vec![
            ("e_mag_fraction_kept_own_start", e.e_mag_fraction_kept),
            ("e_mag_over_analytic_t0", e.energy_start),
            ("e_mag_over_analytic_t_measure", e.samples.last().map_or(f64::NAN, |s| s.energy)),
            ("e_mag_over_analytic_t_end", e.energy_end),
        ],
        Some(Measured::Contact(e)) => vec![
            ("bz_l1_exact_at_t0", e.exact_at_t0),
            ("bz_max_error_exact", e.max_error_exact),
            ("delta_b_mean_second_transit_per_area", e.delta_b_mean_second_transit_per_area),
            ("delta_b_mean_ratio", e.delta_b_mean_ratio),
        ],
        Some(Measured::Rt { growth_rate, growth_rate_se, fit_t0, fit_t1 }) => {
            let (th, thp) = (rt_growth_rate(RT_ATWOOD, RT_FIELD, None), rt_growth_rate(RT_ATWOOD, RT_FIELD, Some(r.result.ny)));
            vec![
                ("growth_rate", *growth_rate),
                ("growth_rate_se", *growth_rate_se),
                ("growth_rate_theory_k", th),
                ("growth_rate_theory_kprime", thp),
                ("error_vs_kprime", ((growth_rate - thp) / thp).abs()),
                ("fit_t0", *fit_t0),
                ("fit_t1", *fit_t1),
            ]
        }
        None => Vec::new(),
    }
}
