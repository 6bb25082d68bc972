//! The eddy's claims against the paper.

use super::super::analysis::{Findings, Ladder, ACCURACY, QUANTITIES};
use super::super::plan::{Method, PAPER_PEAK_TIME};
use super::{cost_ratios, counted, needed_text, reference_text, sci};
use crate::study::{fixed, signed_pct, Agreement, Claim};

/// How close to the paper's t = 7.5 FLIP's peak must come for "the same peak time".
const PEAK_TIME_TOLERANCE: f64 = 0.5;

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
    let peak_time = &f.resolution.references[3];
    let finest_times = peak_time.estimates.iter().map(|e| e.richardson.finest);
    let (t_lo, t_hi) = (finest_times.clone().fold(f64::INFINITY, f64::min), finest_times.fold(f64::NEG_INFINITY, f64::max));
    let peak_time_near = [fs, fm].iter().all(|r| (r.ohmic_peak_time - PAPER_PEAK_TIME).abs() <= PEAK_TIME_TOLERANCE);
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
            agree: match (frames_agree, peak_time_near) {
                (true, true) => Agreement::Yes,
                (true, false) => Agreement::Partly,
                _ if flip_peak_diff.abs() < ppm_peak_diff.abs() => Agreement::Partly,
                _ => Agreement::No,
            },
            note: format!(
                "FLIP's peak heating is frame-independent to {:.0}% (PPM's to {:.0}%); its peak comes at t = {:.1} on {n} x {n} ('yes' needs both frames within {PEAK_TIME_TOLERANCE} of the paper's {PAPER_PEAK_TIME}). The peak time from the ladders: {} (the finest rungs of the four ladders give {t_lo:.2} to {t_hi:.2}: the peak jumps between the secondary eddies' maxima from mesh to mesh); FLIP's {n} x {n} peak time is {:.1} from it.",
                100.0 * flip_peak_diff.abs(),
                100.0 * ppm_peak_diff.abs(),
                0.5 * (fs.ohmic_peak_time + fm.ohmic_peak_time),
                reference_text(peak_time),
                (fs.ohmic_peak_time - peak_time.value).abs(),
                n = f.mesh,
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
    let peak = &f.resolution.references[2];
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
            note: format!(
                "PPM heats less, as the paper says, but by a factor of {:.1}, not 10: this PPM remap (split sweeps on a rectilinear mesh, re-projected B) smears the current sheets less than the paper's PLUTO did, or the paper's FLIP heated more; the paper gives too little to tell which. Against the converged peak heating ({}) FLIP's stationary peak is {:.2} of it, PPM's {:.2}: both are under-resolved on {n} x {n}.",
                1.0 / s,
                reference_text(peak),
                fs.ohmic_peak / peak.value,
                ps.ohmic_peak / peak.value,
                n = f.mesh,
            ),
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

/// Grid points over the paper's mesh PPM needs in a frame (infinite beyond the ladder).
fn needed_ratio(lad: &Ladder) -> f64 {
    lad.needed_grid_point_ratio.unwrap_or(f64::INFINITY)
}

fn grid_points_claim(f: &Findings) -> Claim {
    let n = f.mesh;
    let (ls, lm) = (&f.resolution.stationary, &f.resolution.moving);
    let (rs, rm) = (needed_ratio(ls), needed_ratio(lm));
    // The yardstick holds where a quantity's reference converged and FLIP's distance from it
    // exceeds the reference's uncertainty, in both frames.
    let sound = [ls, lm].iter().all(|l| !l.needed_from.is_empty());
    let dist = |l: &Ladder| {
        l.accuracy
            .iter()
            .map(|a| {
                format!(
                    "{} {}",
                    if a.quantity == "ohmic_total" { "Q" } else { "gain" },
                    signed_pct(a.flip_distance_relative).trim_start_matches('+')
                )
            })
            .collect::<Vec<_>>()
            .join(", ")
    };
    let refs: Vec<String> =
        ACCURACY.iter().map(|&k| format!("{} {}", QUANTITIES[k].1, reference_text(&f.resolution.references[k]))).collect();
    Claim {
        statement: "PLUTO needs more than twice the grid points for FLIP's accuracy".into(),
        paper: "> 2x".into(),
        flip: format!("{n} x {n}: distance from the reference stationary {}, moving {}", dist(ls), dist(lm)),
        ppm: format!(
            "reaches FLIP's distance in {} at {} (stationary), {} (moving)",
            counted(ls),
            needed_text(ls.needed_mesh, &ls.meshes(Method::Ppm), n),
            needed_text(lm.needed_mesh, &lm.meshes(Method::Ppm), n)
        ),
        agree: match (sound, rs.min(rm) > 2.0, rs.max(rm) > 2.0) {
            (true, true, _) => Agreement::Yes,
            (true, false, true) | (false, true, _) => Agreement::Partly,
            _ => Agreement::No,
        },
        note: format!(
            "measured against the converged reference, not against FLIP at {n} x {n}: {}. {}",
            refs.join("; "),
            if sound {
                format!(
                    "The count uses the quantities whose reference converged with FLIP's distance beyond its uncertainty ({}); the others are in the accuracy table, named not converged.",
                    counted(ls)
                )
            } else {
                "No accuracy quantity has a converged reference that resolves FLIP's distance: the count is what this ladder shows, not a converged one ('partly' at best).".to_string()
            }
        ),
    }
}
