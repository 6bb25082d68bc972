//! The eddy's claims against the paper.

use super::super::analysis::Findings;
use super::super::plan::TOLERANCE;
use super::{cost_ratios, mesh_text, sci};
use crate::study::{fixed, signed_pct, Agreement, Claim};

pub fn claims(f: &Findings) -> Vec<Claim> {
    let mut v = frame_claims(f);
    v.extend(heating_claims(f));
    v.push(cost_claim(f));
    v.push(grid_points_claim(f));
    v
}

fn frame_claims(f: &Findings) -> Vec<Claim> {
    let (fs, fm, ps, pm) = (&f.runs.flip_stationary, &f.runs.flip_moving, &f.runs.ppm_stationary, &f.runs.ppm_moving);
    let (fl, pp) = (&f.frames.flip, &f.frames.ppm);
    let (flip_peak_diff, ppm_peak_diff) = (fl.ohmic_peak_relative_difference, pp.ohmic_peak_relative_difference);
    let frames_agree = flip_peak_diff.abs() < 0.10 && flip_peak_diff.abs() < ppm_peak_diff.abs();
    let fd_wins = [
        (pp.frame_difference_vorticity, fl.frame_difference_vorticity),
        (pp.frame_difference_b, fl.frame_difference_b),
        (pp.frame_difference_delta_az, fl.frame_difference_delta_az),
    ]
    .iter()
    .filter(|(p, q)| p > q)
    .count();
    // FLIP moving's vorticity symmetry error at the first snapshot after the start.
    let sym_first = f.series.symmetry_error.get(1).map_or(f64::NAN, |r| r[3]);
    let t_first = f.snapshot_times.get(1).copied().unwrap_or(f64::NAN);
    vec![
        Claim {
            statement: "FLIP: stationary and moving runs agree closely (same peak heating, at t = 7.5; same H at t = 12.5)".into(),
            paper: "same peak at t = 7.5 in both frames".into(),
            flip: format!(
                "peak {} at t = {} vs {} at t = {} ({}); H(T) {} vs {}",
                sci(fs.ohmic_peak),
                fixed(fs.ohmic_peak_time, 2),
                sci(fm.ohmic_peak),
                fixed(fm.ohmic_peak_time, 2),
                signed_pct(flip_peak_diff),
                sci(fs.ohmic_end),
                sci(fm.ohmic_end)
            ),
            ppm: format!("peak {} vs {} ({})", sci(ps.ohmic_peak), sci(pm.ohmic_peak), signed_pct(ppm_peak_diff)),
            agree: if frames_agree {
                Agreement::Yes
            } else if flip_peak_diff.abs() < ppm_peak_diff.abs() {
                Agreement::Partly
            } else {
                Agreement::No
            },
            note: format!(
                "FLIP's peak heating is frame-independent to {:.0}% (PPM's to {:.0}%), but it comes at t = {:.1}, not 7.5: the peak time is set by the growth of the secondary eddies, which depends on the unrecorded details of the paper's initial state and mesh.",
                100.0 * flip_peak_diff.abs(),
                100.0 * ppm_peak_diff.abs(),
                0.5 * (fs.ohmic_peak_time + fm.ohmic_peak_time)
            ),
        },
        Claim {
            statement: "FLIP's fields differ very little between the frames; PLUTO's differ much more".into(),
            paper: "very small differences (Figs. 10, 12) vs a much greater effect of the frame motion in the Eulerian runs".into(),
            flip: format!(
                "rel. L2 frame difference at t = T: vorticity {}, B {}, field lines δA_z {} (T/2: {}, {}, {})",
                fixed(fl.frame_difference_vorticity, 3),
                fixed(fl.frame_difference_b, 3),
                fixed(fl.frame_difference_delta_az, 3),
                fixed(fl.frame_difference_vorticity_half, 3),
                fixed(fl.frame_difference_b_half, 3),
                fixed(fl.frame_difference_delta_az_half, 3)
            ),
            ppm: format!(
                "at T: {}, {}, {} (T/2: {}, {}, {})",
                fixed(pp.frame_difference_vorticity, 3),
                fixed(pp.frame_difference_b, 3),
                fixed(pp.frame_difference_delta_az, 3),
                fixed(pp.frame_difference_vorticity_half, 3),
                fixed(pp.frame_difference_b_half, 3),
                fixed(pp.frame_difference_delta_az_half, 3)
            ),
            agree: match fd_wins {
                3 if fl.frame_difference_delta_az < 0.1 => Agreement::Yes,
                1..=3 => Agreement::Partly,
                _ => Agreement::No,
            },
            note: format!(
                "the moving run shifted back by U t against the stationary run; PPM's difference exceeds FLIP's in {fd_wins} of the 3 fields at t = T{}. \
                 FLIP's differences are no small noise either: its moving run carries grid-scale vorticity noise from the particles crossing the cells \
                 (the symmetry error of its vorticity is {} already at t = {}), and the unstable shear layer amplifies it, as the paper itself argues.",
                if fd_wins < 3 { " (the sharper FLIP fields are penalised more by an L2 norm for the same displacement)" } else { "" },
                fixed(sym_first, 3),
                fixed(t_first, 2)
            ),
        },
    ]
}

fn heating_claims(f: &Findings) -> Vec<Claim> {
    let (fs, fm, ps, pm) = (&f.runs.flip_stationary, &f.runs.flip_moving, &f.runs.ppm_stationary, &f.runs.ppm_moving);
    let (fl, pp) = (&f.frames.flip, &f.frames.ppm);
    let (s, m) = (f.ppm_over_flip_peak.stationary, f.ppm_over_flip_peak.moving);
    let ppm_peak_diff = pp.ohmic_peak_relative_difference;
    let sym_holds = pm.symmetry_error_vorticity > fm.symmetry_error_vorticity && pm.symmetry_error_b > fm.symmetry_error_b;
    vec![
        Claim {
            statement: "PLUTO's peak Ohmic heating is about 10% of FLIP's".into(),
            paper: "≈ 0.10".into(),
            flip: format!("peak {} (stationary), {} (moving)", sci(fs.ohmic_peak), sci(fm.ohmic_peak)),
            ppm: format!("{} = {s:.2} of FLIP's (stationary), {m:.2} (moving)", sci(ps.ohmic_peak)),
            agree: if (0.05..=0.2).contains(&s) {
                Agreement::Yes
            } else if s < 0.7 {
                Agreement::Partly
            } else {
                Agreement::No
            },
            note: format!("PPM heats less, as the paper says, but by a factor of {:.1}, not 10: this PPM remap (split sweeps on a rectilinear mesh, re-projected B) smears the current sheets less than the paper's PLUTO did, or the paper's FLIP heated more; the paper gives too little to tell which.", 1.0 / s),
        },
        Claim {
            statement: "PLUTO's heating drops by 40-50% in the moving frame; FLIP's does not".into(),
            paper: "-40% (Fig. 19 caption), -50% (text)".into(),
            flip: format!("peak {}, total heat {}", signed_pct(fl.ohmic_peak_relative_difference), signed_pct(fl.ohmic_total_relative_difference)),
            ppm: format!("peak {}, total heat {}", signed_pct(ppm_peak_diff), signed_pct(pp.ohmic_total_relative_difference)),
            agree: if (-0.6..=-0.3).contains(&ppm_peak_diff) {
                Agreement::Yes
            } else if ppm_peak_diff < -0.1 {
                Agreement::Partly
            } else {
                Agreement::No
            },
            note: "the moving frame adds numerical diffusion to PPM (the fluid crosses more cells per revolution), so its heating drops; the drop is smaller than the paper's, consistent with a less diffusive remap.".into(),
        },
        Claim {
            statement: "PLUTO in the moving frame loses the pi-rotation symmetry (Figs. 16b, 17b); FLIP keeps it (Figs. 10b, 11b, 12b)".into(),
            paper: "symmetry lost with PLUTO, kept with FLIP (qualitative)".into(),
            flip: format!(
                "||f - R_pi f||/||f|| at T, moving: vorticity {}, B {}; stationary {:.0e}",
                fixed(fm.symmetry_error_vorticity, 3),
                fixed(fm.symmetry_error_b, 3),
                fs.symmetry_error_vorticity.max(fs.symmetry_error_b)
            ),
            ppm: format!(
                "moving: vorticity {}, B {}; stationary {:.0e}",
                fixed(pm.symmetry_error_vorticity, 3),
                fixed(pm.symmetry_error_b, 3),
                ps.symmetry_error_vorticity.max(ps.symmetry_error_b)
            ),
            agree: match (sym_holds, fm.symmetry_error_b < 0.1) {
                (true, true) => Agreement::Yes,
                (true, false) => Agreement::Partly,
                _ => Agreement::No,
            },
            note: "both stationary runs keep the symmetry to round-off; in the moving frame PPM loses more of it than FLIP, but FLIP's moving run loses a sizeable part too (see symmetry_error.png): the unstable shear layer amplifies the asymmetric particle sampling.".into(),
        },
    ]
}

fn cost_claim(f: &Findings) -> Claim {
    let (fs, fm, ps, pm) = (&f.runs.flip_stationary, &f.runs.flip_moving, &f.runs.ppm_stationary, &f.runs.ppm_moving);
    let (cost_ratio, _, step_ratio) = cost_ratios(f);
    let (w, p) = (f.cost.wall_s, f.cost.per_step);
    Claim {
        statement: format!("Cost: FLIP ~300 s vs PLUTO ~170 s on 50 x 50 (FLIP 1.75x); here on {0} x {0}", f.mesh),
        paper: "1.75".into(),
        flip: format!("{} s + {} s ({} + {} steps, {} ms/step)", fixed(w[0], 2), fixed(w[1], 2), fs.steps, fm.steps, fixed(1e3 * p[0], 2)),
        ppm: format!(
            "{} s + {} s ({} + {} steps, {} ms/step); FLIP/PPM wall {:.2}, per step {:.2}",
            fixed(w[2], 2),
            fixed(w[3], 2),
            ps.steps,
            pm.steps,
            fixed(1e3 * p[2], 2),
            cost_ratio,
            step_ratio
        ),
        agree: if (1.75 / 1.25..=1.75 * 1.25).contains(&cost_ratio) {
            Agreement::Yes
        } else if cost_ratio > 1.0 {
            Agreement::Partly
        } else {
            Agreement::No
        },
        note: format!(
            "one timing of each run (the four made one after another on {} threads; the machine is shared with other work, so expect tens of percent of noise). FLIP also takes more steps ({} vs {} stationary): the material Courant limit follows the largest grid velocity, which PPM's remap probably smooths.",
            rayon::current_num_threads(),
            fs.steps,
            ps.steps
        ),
    }
}

fn grid_points_claim(f: &Findings) -> Claim {
    let n = f.mesh;
    let (ls, lm) = (&f.resolution.stationary, &f.resolution.moving);
    let (rs, found_s) = ls.points_ratio();
    let (rm, found_m) = lm.points_ratio();
    let need = |r: f64, found: bool| if found { format!("{r:.1}x") } else { format!("more than {r:.1}x") };
    let eq = |v: Option<f64>| v.map_or("beyond the ladder".into(), |v| format!("N ≈ {v:.0} ({:.1}x)", (v / n as f64).powi(2)));
    Claim {
        statement: "PLUTO needs more than twice the grid points for FLIP's accuracy".into(),
        paper: "> 2x".into(),
        flip: format!("{n} x {n}: total heat Q {} (stationary), {} (moving)", sci(ls.flip.ohmic_total), sci(lm.flip.ohmic_total)),
        ppm: format!(
            "Q and field-energy gain ≥ {:.0}% of FLIP's at {} stationary, {} moving; equal Q at {} (stationary), {} (moving)",
            100.0 * (1.0 - TOLERANCE),
            mesh_text(ls.match_integral, n),
            mesh_text(lm.match_integral, n),
            eq(ls.equal_ohmic_total_mesh),
            eq(lm.equal_ohmic_total_mesh)
        ),
        agree: if rs.min(rm) > 2.0 || (!found_s && !found_m && rs > 2.0) {
            Agreement::Yes
        } else if rs.min(rm) > 1.0 {
            Agreement::Partly
        } else {
            Agreement::No
        },
        note: format!(
            "by the Q-and-gain criterion PPM needs {} (stationary) and {} (moving) FLIP's grid points. The pointwise criterion (relative L2 difference of H(t) and e_mag(t) below {:.0}%) is met: stationary {}, moving {}{}",
            need(rs, found_s),
            need(rm, found_m),
            100.0 * TOLERANCE,
            mesh_text(ls.match_pointwise, n),
            mesh_text(lm.match_pointwise, n),
            if ls.match_pointwise.is_none() || lm.match_pointwise.is_none() {
                format!(
                    "; the histories' shape is set by the unstable shear layer and does not converge pointwise (FLIP's own two frames differ by {:.0}% in H(t)).",
                    100.0 * f.frames.flip.ohmic_history_l2
                )
            } else {
                ".".into()
            }
        ),
    }
}
