//! The eddy's REPORT.md section, its claims and data tables.

use super::analysis::{Findings, FrameStats, Ladder, QUANTITIES};
use super::plan::{Method, FRAMES};
use super::yardstick::{Estimate, Reference, ORDER_RANGE, SAFETY};
use crate::study::format::measured;
use crate::study::{fixed, signed_pct, Section, Table};

mod claims;

pub fn report(f: &Findings) -> Section {
    let mut md = intro(f);
    md.push_str(&runs_table(f));
    md.push_str(&frames_text(f));
    md.push_str(&sensitivity(f));
    md.push_str(&resolution(f));
    if !f.stopped.is_empty() {
        let v: Vec<String> = f.stopped.iter().map(|(l, m)| format!("{l}: {m}")).collect();
        md.push_str(&format!("**Runs that stopped early:** {}.\n\n", v.join("; ")));
    }
    md.push_str(
        "Data: every figure has a CSV of the same name (heating histories; for the maps the cells' centres and values), plus \
         `frame_difference.csv`, `symmetry_error.csv`, `mesh_sensitivity.csv`, `resolution_ladder.csv` (every rung) and `references.csv`. Every number above \
         is in `summary.json`.\n",
    );
    Section { markdown: md, claims: claims::claims(f), tables: tables(f) }
}

pub fn sci(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.3e}")
    } else {
        "n/a".into()
    }
}

fn intro(f: &Findings) -> String {
    let n = f.mesh;
    let s =
        f.flip_setup.clone().unwrap_or(super::run::FlipSetup { ppc: [0, 0], jitter: 0.0, order: 0, inverse: String::new(), courant: 0.0 });
    let mut md = format!(
        "The confined eddy of Sec. IV.C: a disk of radius R = 1 in rigid rotation (one revolution in t = {}) inside a 4 x 4 box \
         with walls in x and a period in y, in a weak uniform field B = (0, B0) with A/a = 1e-3, Re = 25000, Rm = 125, on {n} x \
         {n} cells{}. Each method runs in the stationary frame (`eddy.toml`) and in a frame moving with U = omega Ly / (2 pi) = \
         {:.4} along y (`eddy_moving.toml`), which carries the eddy once across the period per revolution. FLIP starts with {} x \
         {} particles per cell (jitter {}), B-splines of order {}, {} inverse; material Courant number {}.\n\n",
        f.revolution,
        if f.quick { " (quick variant: the paper's mesh, shorter ladders)" } else { "" },
        f.frame_velocity,
        s.ppc[0],
        s.ppc[1],
        s.jitter,
        s.order,
        s.inverse,
        s.courant,
    );
    md.push_str(
        "**Frames in the maps.** Field lines, particles and vorticity of the moving run are drawn in the eddy's frame: shifted \
         back by U t, periodically in y. At one revolution U t = Ly, so this is also the run as computed; at half a revolution \
         the shift is Ly / 2. Streamlines (Fig. 13) are those of the velocity as computed in each frame, so in (b) the imposed \
         uniform flow dominates, as in the paper's Fig. 13b.\n\n",
    );
    md.push_str("### FLIP (Figs. 9-15)\n\n");
    md.push_str("![Fig. 9](fig09_field_lines_half.png)\n\n![Fig. 10](fig10_field_lines.png)\n\n![Fig. 11](fig11_particles.png)\n\n");
    md.push_str("![Fig. 12](fig12_vorticity.png)\n\n![Fig. 13](fig13_streamlines.png)\n\n");
    md.push_str("![Fig. 14](fig14_heating_stationary.png) ![Fig. 15](fig15_heating_moving.png)\n\n");
    md.push_str(
        "The short dips in every H(t) curve (FLIP and PPM) fall on the snapshot times (near the quarters of a revolution): an \
         output time forces one short step, and the recorded H, evaluated inside the Lagrangean phase of each step, reads lower \
         after a short step. It is a property of the diagnostic, not of the flow.\n\n",
    );
    md.push_str("### PPM, the paper's PLUTO (Figs. 16-19)\n\n");
    md.push_str(
        "![Fig. 16](fig16_ppm_field_lines.png)\n\n![Fig. 17](fig17_ppm_vorticity.png)\n\n![Figs. 18-19](fig18_19_ppm_heating.png)\n\n",
    );
    md
}

/// The main runs' numbers and the frame comparison table.
fn runs_table(f: &Findings) -> String {
    let mut md = String::from("### Heating, frame difference, symmetry and cost\n\n");
    md.push_str(
        "| Run | peak H | t of peak | H(T) | total heat Q = ∫H dt | e_mag(T)/e_mag(0) | symmetry error ω | symmetry error B | wall s | steps | ms/step |\n\
         |---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    let runs = [(Method::Flip, 0), (Method::Flip, 1), (Method::Ppm, 0), (Method::Ppm, 1)];
    for (k, (m, frame)) in runs.into_iter().enumerate() {
        let s = f.main_run(m, frame);
        md.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} | {} | {} | {} |\n",
            s.label,
            sci(s.ohmic_peak),
            fixed(s.ohmic_peak_time, 2),
            sci(s.ohmic_end),
            sci(s.ohmic_total),
            fixed(s.e_mag_final_over_initial, 3),
            sci(s.symmetry_error_vorticity),
            sci(s.symmetry_error_b),
            fixed(f.cost.wall_s[k], 2),
            s.steps,
            fixed(1e3 * f.cost.per_step[k], 2)
        ));
    }
    let (fl, pp) = (&f.frames.flip, &f.frames.ppm);
    let (fs, fm, ps, pm) = (&f.runs.flip_stationary, &f.runs.flip_moving, &f.runs.ppm_stationary, &f.runs.ppm_moving);
    md.push_str(&format!(
        "\n| Method | peak H moving / stationary | total heat moving / stationary | frame difference ω (T/2, T) | frame difference B (T/2, T) | frame difference δA_z (T/2, T) |\n|---|---|---|---|---|---|\n\
         | FLIP | {} | {} | {}, {} | {}, {} | {}, {} |\n| PPM | {} | {} | {}, {} | {}, {} | {}, {} |\n\n",
        fixed(fm.ohmic_peak / fs.ohmic_peak, 3),
        fixed(fm.ohmic_total / fs.ohmic_total, 3),
        fixed(fl.frame_difference_vorticity_half, 3),
        fixed(fl.frame_difference_vorticity, 3),
        fixed(fl.frame_difference_b_half, 3),
        fixed(fl.frame_difference_b, 3),
        fixed(fl.frame_difference_delta_az_half, 3),
        fixed(fl.frame_difference_delta_az, 3),
        fixed(pm.ohmic_peak / ps.ohmic_peak, 3),
        fixed(pm.ohmic_total / ps.ohmic_total, 3),
        fixed(pp.frame_difference_vorticity_half, 3),
        fixed(pp.frame_difference_vorticity, 3),
        fixed(pp.frame_difference_b_half, 3),
        fixed(pp.frame_difference_b, 3),
        fixed(pp.frame_difference_delta_az_half, 3),
        fixed(pp.frame_difference_delta_az, 3),
    ));
    md
}

/// FLIP over PPM wall time: both frames, stationary, per step.
pub fn cost_ratios(f: &Findings) -> (f64, f64, f64) {
    let w = f.cost.wall_s;
    ((w[0] + w[1]) / (w[2] + w[3]), w[0] / w[2], f.cost.per_step[0] / f.cost.per_step[2])
}

fn frames_text(f: &Findings) -> String {
    let (cost_ratio, cost_stationary, step_ratio) = cost_ratios(f);
    let whole = f.snapshot_times.iter().all(|&t| {
        let dy = f.maps.as_ref().map_or(4.0 / f.mesh as f64, |m| m.layout.d[1]);
        let rows = t * f.frame_velocity / dy;
        (rows - rows.round()).abs() < 1e-9
    });
    format!(
        "PPM's peak heating is {:.2} of FLIP's in the stationary frame and {:.2} in the moving frame. The frame difference is \
         the relative L2 difference over the cells between the stationary run and the moving run shifted back by U t (linear \
         interpolation, periodic in y; at the snapshot times of the {n} x {n} mesh the shift is {}), for the vorticity, for the \
         in-plane B (cells) and for the field-line displacement δA_z = A_z - A_z(0) (vertices, mean removed). The symmetry \
         error is ||f - R_pi f|| / ||f|| with R_pi the rotation by pi about the eddy centre carried by the frame (the scene's \
         metric, at t = T in the table). Cost: FLIP / PPM wall time {:.2} over both frames ({:.2} stationary), {:.2} per step; \
         one timing of each run, the four made one after another on {} threads.\n\n\
         ![frame difference](frame_difference.png) ![symmetry error](symmetry_error.png)\n\n",
        f.ppm_over_flip_peak.stationary,
        f.ppm_over_flip_peak.moving,
        if whole { "a whole number of cells, so no interpolation" } else { "a fraction of a cell at some times, interpolated" },
        cost_ratio,
        cost_stationary,
        step_ratio,
        rayon::current_num_threads(),
        n = f.mesh,
    )
}

fn sensitivity(f: &Findings) -> String {
    let mut md = String::from(
        "**Mesh sensitivity of the frame comparison** (both methods, both frames, one revolution; FLIP | PPM in each cell; \
         frame differences and moving-frame symmetry errors at t = T):\n\n\
         | Mesh | peak H moving vs stationary | frame difference ω | frame difference B | frame difference δA_z | symmetry error ω (moving) | symmetry error B (moving) |\n\
         |---|---|---|---|---|---|---|\n",
    );
    for s in &f.mesh_sensitivity {
        md.push_str(&format!(
            "| {0} x {0}{1} | {2} \\| {3} | {4} \\| {5} | {6} \\| {7} | {8} \\| {9} | {10} \\| {11} | {12} \\| {13} |\n",
            s.n,
            if s.n == f.mesh { " (figures)" } else { "" },
            signed_pct(s.peak_diff[0]),
            signed_pct(s.peak_diff[1]),
            fixed(s.fd[0][0], 3),
            fixed(s.fd[1][0], 3),
            fixed(s.fd[0][1], 3),
            fixed(s.fd[1][1], 3),
            fixed(s.fd[0][2], 3),
            fixed(s.fd[1][2], 3),
            fixed(s.sym[0][0], 3),
            fixed(s.sym[1][0], 3),
            fixed(s.sym[0][1], 3),
            fixed(s.sym[1][1], 3),
        ));
    }
    let list = |keep: &dyn Fn(&FrameStats) -> bool| {
        let v: Vec<String> = f.mesh_sensitivity.iter().filter(|s| keep(s)).map(|s| format!("{0} x {0}", s.n)).collect();
        if v.is_empty() {
            "none".to_string()
        } else {
            v.join(", ")
        }
    };
    md.push_str(&format!(
        "\nPPM's frame difference exceeds FLIP's in all three fields on: {}. FLIP's peak heating agrees between the frames within \
         10% on: {} (PPM's on: {}). The moving-frame symmetry error is larger with PPM on: {}. Data: `mesh_sensitivity.csv`.\n\n",
        list(&|s| (0..3).all(|q| s.fd[1][q] > s.fd[0][q])),
        list(&|s| s.peak_diff[0].abs() < 0.1),
        list(&|s| s.peak_diff[1].abs() < 0.1),
        list(&|s| s.sym[1][0] > s.sym[0][0] && s.sym[1][1] > s.sym[0][1]),
    ));
    md
}

/// A reference as report text: "5.9e-4 ± 2.1e-5 (order 1.8)" or "≈ 5.6e-4 (not converged ...)".
pub fn reference_text(r: &Reference) -> String {
    if r.converged {
        format!("{} (Richardson, order {:.2}, from {})", measured(r.value, r.uncertainty), r.order.unwrap_or(f64::NAN), r.source)
    } else {
        format!("≈ {} (not converged: {} finest rung, last change {})", sci(r.value), r.source, sci(r.uncertainty))
    }
}

/// An estimate in a table cell: the extrapolated value and order, or the verdict.
fn estimate_cell(e: &Estimate) -> String {
    let r = &e.richardson;
    let coarser = match r.order_coarser {
        Some(p) => format!("; one rung coarser {p:.2}"),
        None if e.ns.len() >= 4 => "; one rung coarser not monotone and contracting".into(),
        None => String::new(),
    };
    if r.converged() {
        format!("{} (p = {:.2}{coarser})", sci(r.value), r.order.unwrap_or(f64::NAN))
    } else {
        let p = r.order.map_or(String::new(), |p| format!(", p = {p:.2}"));
        format!("{}: finest {}, last change {}{p}{coarser}", r.verdict.text(), sci(r.finest), sci(r.last_change))
    }
}

/// "N ≈ 118 (5.6x the grid points)", "at most 50 x 50 (1x)", "beyond 200 x 200".
pub fn needed_text(n: Option<f64>, ns: &[usize], base: usize) -> String {
    match n {
        Some(v) if ns.first().is_some_and(|&c| v <= c as f64) => {
            format!("at most {0} x {0} ({1:.1}x the grid points)", ns[0], (v / base as f64).powi(2))
        }
        Some(v) => format!("N ≈ {v:.0} ({:.1}x the grid points)", (v / base as f64).powi(2)),
        None => format!(
            "beyond {0} x {0} (more than {1:.0}x the grid points)",
            ns.last().unwrap_or(&0),
            (*ns.last().unwrap_or(&0) as f64 / base as f64).powi(2)
        ),
    }
}

fn resolution(f: &Findings) -> String {
    let (n, plan) = (f.mesh, f.plan());
    let list = |v: &[usize]| v.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", ");
    let mut md = String::from("### Accuracy per grid point against a converged reference (Sec. V)\n\n");
    md.push_str(&format!(
        "FLIP runs on {} and PPM on {} cells across, both frames, one revolution. **Reference.** For each quantity, each of the \
         four ladders (two methods, two frames; the continuum eddy is the same in both frames) gives a Richardson estimate from its \
         three finest rungs, q(N) = q* + C N^-p with the observed order p solved on the unequal mesh ratios. A ladder converges \
         where its three finest rungs are monotone, the last change is smaller than the one before, and {:.1} ≤ p ≤ {:.1}; its \
         uncertainty is {SAFETY} |q* - q_finest| (the grid convergence index). The reference is the converged estimate with the \
         smallest relative uncertainty; where no ladder converges it is the finest rung of the ladder with the smallest last \
         change, named not converged. **Accuracy.** FLIP's accuracy on {n} x {n} is its distance from the reference; PPM needs \
         the mesh on which its own distance falls to FLIP's (log-log interpolation between rungs), in the total heat Q and the \
         time-mean field-energy gain both (numerical diffusion lowers both).\n\n",
        list(&plan.flip_ladder),
        list(&plan.ladder),
        ORDER_RANGE.0,
        ORDER_RANGE.1,
    ));
    md.push_str("| Quantity | Reference | FLIP stationary | FLIP moving | PPM stationary | PPM moving |\n|---|---|---|---|---|---|\n");
    for (k, r) in f.resolution.references.iter().enumerate() {
        let cells: Vec<String> = r.estimates.iter().map(estimate_cell).collect();
        md.push_str(&format!("| {} | {} | {} |\n", QUANTITIES[k].1, reference_text(r), cells.join(" | ")));
    }
    md.push_str("\n| Frame | Run | peak H | t of peak | total heat Q | e_mag gain | L2 diff H(t) vs finest rung | wall s |\n|---|---|---|---|---|---|---|---|\n");
    for (frame, lad) in [&f.resolution.stationary, &f.resolution.moving].into_iter().enumerate() {
        md.push_str(&ladder_rows(FRAMES[frame].0, lad));
    }
    md.push_str(&accuracy_table(f));
    md.push_str(
        "![resolution](resolution_totals.png) ![distance from the reference](resolution_error.png)\n\n\
         ![heating on finer meshes](resolution_heating_stationary.png) ![moving](resolution_heating_moving.png)\n\n",
    );
    md
}

fn accuracy_table(f: &Findings) -> String {
    let n = f.mesh;
    let mut md = format!(
        "\n| Frame | Quantity | Reference | FLIP {n} x {n}: distance (relative) | PPM distance on {} | PPM needs |\n|---|---|---|---|---|---|\n",
        f.resolution.stationary.meshes(Method::Ppm).iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", ")
    );
    for (frame, lad) in [&f.resolution.stationary, &f.resolution.moving].into_iter().enumerate() {
        let ns = lad.meshes(Method::Ppm);
        for a in &lad.accuracy {
            let k = QUANTITIES.iter().position(|q| q.0 == a.quantity).unwrap_or(0);
            md.push_str(&format!(
                "| {} | {} | {}{} | {} ({}){} | {} | {}{} |\n",
                FRAMES[frame].0,
                QUANTITIES[k].1,
                sci(a.reference),
                if a.reference_converged { "" } else { " (not converged)" },
                sci(a.flip_distance),
                fixed(a.flip_distance_relative, 3),
                if a.flip_distance_resolved { "" } else { ", within the reference's uncertainty" },
                a.ppm_distance.iter().map(|d| sci(*d)).collect::<Vec<_>>().join(", "),
                needed_text(a.needed_mesh, &ns, n),
                match a.needed_mesh_range {
                    _ if !a.counts() => "; does not count (not converged or within the reference's uncertainty)".to_string(),
                    [lo, hi] => format!("; over the reference's uncertainty {} to {}", range_end(lo, n), range_end(hi, n)),
                },
            ));
        }
    }
    let (ls, lm) = (&f.resolution.stationary, &f.resolution.moving);
    md.push_str(&format!(
        "\nPPM needs for FLIP's {n} x {n} accuracy in the quantities whose reference converged ({}): stationary {}, moving {}.\n\n",
        counted(ls),
        needed_text(ls.needed_mesh, &ls.meshes(Method::Ppm), n),
        needed_text(lm.needed_mesh, &lm.meshes(Method::Ppm), n),
    ));
    md
}

/// The names of the quantities a frame's count uses ("none" without one).
pub fn counted(l: &Ladder) -> String {
    let v: Vec<&str> = l.needed_from.iter().filter_map(|q| QUANTITIES.iter().find(|x| x.0 == q).map(|x| x.1)).collect();
    if v.is_empty() {
        "none".into()
    } else {
        v.join(", ")
    }
}

/// One end of a needed-mesh range as grid points over the paper's mesh.
fn range_end(n: Option<f64>, base: usize) -> String {
    n.map_or("beyond the ladder".into(), |v| format!("{:.1}x", (v / base as f64).powi(2)))
}

fn ladder_rows(fname: &str, lad: &Ladder) -> String {
    let mut md = String::new();
    for (name, rungs) in [("FLIP", &lad.flip), ("PPM", &lad.ppm)] {
        for r in rungs {
            md.push_str(&format!(
                "| {fname} | {name} {m} x {m} | {} | {} | {} | {} | {} | {} |\n",
                sci(r.numbers.ohmic_peak),
                fixed(r.numbers.ohmic_peak_time, 2),
                sci(r.numbers.ohmic_total),
                sci(r.numbers.e_mag_gain_mean),
                fixed(r.ohmic_history_l2_vs_finest, 3),
                fixed(r.wall_s, 1),
                m = r.numbers.n,
            ));
        }
    }
    md
}

/// The CSV tables: frame difference and symmetry over time, mesh sensitivity, resolution totals.
fn tables(f: &Findings) -> Vec<(String, Table)> {
    let s = &f.series;
    let fd = s.frame_difference.iter().fold(Table::new(s.frame_difference_columns), |t, r| t.numbers(r));
    let sym = s.symmetry_error.iter().fold(Table::new(s.symmetry_error_columns), |t, r| t.numbers(r));
    let sens_header = [
        "n",
        "flip_peak_diff",
        "ppm_peak_diff",
        "flip_fd_vorticity",
        "flip_fd_b",
        "flip_fd_delta_az",
        "ppm_fd_vorticity",
        "ppm_fd_b",
        "ppm_fd_delta_az",
        "flip_moving_sym_vorticity",
        "flip_moving_sym_b",
        "ppm_moving_sym_vorticity",
        "ppm_moving_sym_b",
    ];
    let sens = f.mesh_sensitivity.iter().fold(Table::new(sens_header), |t, s| {
        let mut r = vec![s.n as f64, s.peak_diff[0], s.peak_diff[1]];
        r.extend(s.fd[0]);
        r.extend(s.fd[1]);
        r.extend(s.sym[0]);
        r.extend(s.sym[1]);
        t.numbers(&r)
    });
    let totals_header = [
        "frame",
        "method_0flip_1ppm",
        "n",
        "ohmic_peak",
        "ohmic_peak_time",
        "ohmic_total",
        "e_mag_gain_mean",
        "ohmic_history_l2_vs_finest",
    ];
    let mut totals = Table::new(totals_header);
    for (frame, lad) in [&f.resolution.stationary, &f.resolution.moving].into_iter().enumerate() {
        for (m, rungs) in [&lad.flip, &lad.ppm].into_iter().enumerate() {
            for r in rungs {
                let x = &r.numbers;
                totals = totals.numbers(&[
                    frame as f64,
                    m as f64,
                    x.n as f64,
                    x.ohmic_peak,
                    x.ohmic_peak_time,
                    x.ohmic_total,
                    x.e_mag_gain_mean,
                    r.ohmic_history_l2_vs_finest,
                ]);
            }
        }
    }
    let refs_header = ["quantity", "value", "uncertainty", "converged", "order", "source"];
    let references = f.resolution.references.iter().fold(Table::new(refs_header), |t, r| {
        t.row([
            r.quantity.clone(),
            format!("{:e}", r.value),
            format!("{:e}", r.uncertainty),
            r.converged.to_string(),
            r.order.map_or("".into(), |p| format!("{p}")),
            r.source.clone(),
        ])
    });
    vec![
        ("frame_difference".into(), fd),
        ("symmetry_error".into(), sym),
        ("mesh_sensitivity".into(), sens),
        ("resolution_ladder".into(), totals),
        ("references".into(), references),
    ]
}
