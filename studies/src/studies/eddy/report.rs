//! The eddy's REPORT.md section, its claims and data tables.

use super::analysis::{Findings, FrameStats, Ladder};
use super::plan::{Method, FRAMES, TIME_GRID, TOLERANCE};
use super::run::RunNumbers;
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
         `frame_difference.csv`, `symmetry_error.csv`, `mesh_sensitivity.csv` and `resolution_totals.csv`. Every number above \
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

pub fn mesh_text(n: Option<usize>, base: usize) -> String {
    match n {
        Some(n) => format!("{n} x {n} ({:.1}x the grid points)", (n as f64 / base as f64).powi(2)),
        None => "none on the ladder".into(),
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

fn equal_text(v: Option<f64>, n: usize) -> String {
    v.map_or("beyond the ladder".into(), |v| format!("N ≈ {v:.0} ({:.1}x the grid points)", (v / n as f64).powi(2)))
}

fn resolution(f: &Findings) -> String {
    let (n, plan) = (f.mesh, f.plan());
    let mut md = String::from("### Accuracy per grid point (Sec. V)\n\n");
    md.push_str(&format!(
        "PPM runs on {ladder} cells across in both frames against FLIP on {n} x {n}; FLIP also runs on {fine} x {fine} to show \
         where the resolved answer lies. **Criterion**: PPM matches FLIP's accuracy on the first mesh where its total Ohmic heat \
         Q = ∫H dt and its time-mean field-energy gain mean(e_mag - e_mag(0)) both reach at least {keep:.0}% of FLIP's. Numerical \
         diffusion lowers both (it smooths the field gradients, Sec. IV.C), and both grow with resolution in each method, so \
         reaching FLIP's value means reaching FLIP's error. The equal-Q mesh interpolates Q linearly in log N between the rungs. \
         The pointwise criterion (relative L2 difference of the H(t) and e_mag(t) histories against FLIP's, on a grid of \
         {TIME_GRID} times, below {tol:.0}%) is reported as well.\n\n",
        ladder = plan.ladder.iter().map(|m| m.to_string()).collect::<Vec<_>>().join(", "),
        fine = plan.fine,
        keep = 100.0 * (1.0 - TOLERANCE),
        tol = 100.0 * TOLERANCE,
    ));
    md.push_str("| Frame | Run | peak H | total heat Q | Q / Q_FLIP | e_mag gain / FLIP's | L2 diff H(t) | L2 diff e_mag(t) | wall s |\n|---|---|---|---|---|---|---|---|---|\n");
    for (frame, lad) in [&f.resolution.stationary, &f.resolution.moving].into_iter().enumerate() {
        md.push_str(&ladder_rows(FRAMES[frame].0, lad, n));
    }
    let (ls, lm) = (&f.resolution.stationary, &f.resolution.moving);
    md.push_str(&format!(
        "\nMatch (Q and gain ≥ {:.0}%): stationary {}, moving {}. Equal total heat: stationary {}, moving {}. Pointwise match (L2 < \
         {:.0}%): stationary {}, moving {}.\n\n",
        100.0 * (1.0 - TOLERANCE),
        mesh_text(ls.match_integral, n),
        mesh_text(lm.match_integral, n),
        equal_text(ls.equal_ohmic_total_mesh, n),
        equal_text(lm.equal_ohmic_total_mesh, n),
        100.0 * TOLERANCE,
        mesh_text(ls.match_pointwise, n),
        mesh_text(lm.match_pointwise, n),
    ));
    md.push_str("![resolution](resolution_totals.png)\n\n![heating on finer meshes](resolution_heating_stationary.png) ![moving](resolution_heating_moving.png)\n\n");
    md
}

fn ladder_rows(fname: &str, lad: &Ladder, n: usize) -> String {
    let (flip, fine): (&RunNumbers, &RunNumbers) = (&lad.flip, &lad.flip_fine);
    let mut md = format!(
        "| {fname} | FLIP {n} x {n} | {} | {} | 1 | 1 | 0 | 0 | {} |\n| {fname} | FLIP {m} x {m} | {} | {} | {} | {} | - | - | {} |\n",
        sci(flip.ohmic_peak),
        sci(flip.ohmic_total),
        fixed(lad.flip_stats[0].wall_s, 1),
        sci(fine.ohmic_peak),
        sci(fine.ohmic_total),
        fixed(fine.ohmic_total / flip.ohmic_total, 3),
        fixed(fine.e_mag_gain_mean / flip.e_mag_gain_mean, 3),
        fixed(lad.flip_stats[1].wall_s, 1),
        m = fine.n,
    );
    for r in &lad.ppm {
        md.push_str(&format!(
            "| {fname} | PPM {m} x {m} | {} | {} | {} | {} | {} | {} | {} |\n",
            sci(r.numbers.ohmic_peak),
            sci(r.numbers.ohmic_total),
            fixed(r.ohmic_total_over_flip, 3),
            fixed(r.e_mag_gain_over_flip, 3),
            fixed(r.ohmic_history_l2_vs_flip, 3),
            fixed(r.e_mag_history_l2_vs_flip, 3),
            fixed(r.wall_s, 1),
            m = r.numbers.n,
        ));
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
    let totals_header =
        ["frame", "n", "ohmic_total_over_flip", "e_mag_gain_over_flip", "ohmic_history_l2_vs_flip", "e_mag_history_l2_vs_flip"];
    let mut totals = Table::new(totals_header);
    for (frame, lad) in [&f.resolution.stationary, &f.resolution.moving].into_iter().enumerate() {
        for r in &lad.ppm {
            totals = totals.numbers(&[
                frame as f64,
                r.numbers.n as f64,
                r.ohmic_total_over_flip,
                r.e_mag_gain_over_flip,
                r.ohmic_history_l2_vs_flip,
                r.e_mag_history_l2_vs_flip,
            ]);
        }
    }
    vec![
        ("frame_difference".into(), fd),
        ("symmetry_error".into(), sym),
        ("mesh_sensitivity".into(), sens),
        ("resolution_ladder".into(), totals),
    ]
}
