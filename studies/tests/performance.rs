//! The `performance` study, quick plan (tiny meshes, a few steps): the exponent fit recovers a
//! known slope, the phase times tile the steps' wall time, the bits are equal on 1 and 2
//! threads, the phase clock changes no bit of a run, and bad cases are refused. No assertion
//! here is on a speed.

use flipmhd::simulation::{Event, State};
use flipmhd_studies::studies::performance::{analyse, check, exponent_fit, Case, CaseResult, Family, Method, Performance};
use flipmhd_studies::study::{execute, simulation, CaseSpec, Context, Done, Options, Study};

#[test]
fn the_exponent_fit_recovers_a_known_slope_from_synthetic_timings() {
    // t = 2e-8 cells^1.25 with +-3% alternating noise, 64^2 .. 1024^2.
    let pts: Vec<(usize, f64)> = (0..5)
        .map(|k| 64usize << k)
        .map(|n| n * n)
        .enumerate()
        .map(|(k, c)| (c, 2e-8 * (c as f64).powf(1.25) * if k % 2 == 0 { 1.03 } else { 0.97 }))
        .collect();
    let l = exponent_fit(&pts).expect("a fit");
    assert!((l.slope - 1.25).abs() < 2.0 * l.slope_se && l.slope_se > 0.0 && l.slope_se < 0.05, "{l:?}");
    // Without noise the slope is exact; a doubled cost per cell shifts only the intercept.
    let exact: Vec<(usize, f64)> = pts.iter().map(|&(c, _)| (c, 3e-7 * c as f64)).collect();
    let doubled: Vec<(usize, f64)> = exact.iter().map(|&(c, t)| (c, 2.0 * t)).collect();
    let (a, b) = (exponent_fit(&exact).unwrap(), exponent_fit(&doubled).unwrap());
    assert!((a.slope - 1.0).abs() < 1e-12 && (b.slope - 1.0).abs() < 1e-12 && (b.intercept - a.intercept - 2f64.ln()).abs() < 1e-12);
    assert!(exponent_fit(&pts[..1]).is_none());
}

#[test]
fn bad_cases_are_refused_with_one_line_and_exit_status_2() {
    let good = Case { family: Family::Scaling, method: Method::Flip, n: 16, threads: 1, steps: Some(2), quick: true, round: 0 };
    assert!(check(&good).is_ok());
    for bad in [
        Case { threads: 0, ..good.clone() },
        Case { threads: 1000, ..good.clone() },
        Case { steps: Some(0), ..good.clone() },
        Case { n: 2, ..good },
    ] {
        let err = Performance.run(&bad, false).err().unwrap_or_else(|| panic!("{bad:?} runs"));
        assert_eq!(err.exit_status(), 2, "{err}");
        assert_eq!(err.to_string().lines().count(), 1, "{err}");
    }
}

fn quiet(_: Event, _: &State) {}

/// Run a spec to its end, with or without the phase clock: its history rows and final grid.
fn bits(spec: &CaseSpec, clock: bool) -> (Vec<Vec<u64>>, Vec<u64>) {
    let mut sim = simulation(spec).expect("the scene starts");
    if clock {
        sim.time_phases();
    }
    sim.run(&mut quiet).expect("the run completes");
    let s = sim.state();
    assert_eq!(s.phases.is_on(), clock);
    assert_eq!(s.phases.total().is_zero(), !clock);
    let rows = s.history.rows.iter().map(|r| r.iter().map(|x| x.to_bits()).collect()).collect();
    let g = s.grid;
    let grid = [&g.cmass, &g.u.x, &g.u.y, &g.b.x, &g.b.y, &g.b.z, &g.eint].iter().flat_map(|a| a.iter().map(|x| x.to_bits())).collect();
    (rows, grid)
}

#[test]
fn the_phase_clock_changes_no_bit_of_a_run() {
    for kind in ["flip", "ppm"] {
        let spec = CaseSpec::new(
            "loop",
            "field_loop.toml",
            &["mesh.nx=16", "mesh.ny=8", "scene.t_end=0.3", "output.snapshots=[]", format!("method.kind=\"{kind}\"").as_str()],
        );
        assert_eq!(bits(&spec, false), bits(&spec, true), "{kind}");
    }
}

#[test]
fn performance_quick() {
    let out = std::env::temp_dir().join(format!("flipmhd-performance-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let study = flipmhd_studies::studies::find("performance").expect("performance study registered");
    assert!(!study.paper());
    let report = execute(study, &Context { quick: true, out: out.clone(), progress: false }).expect("the study runs");
    // The typed findings from the stored records, as the renderer made them.
    let plan = Performance.plan(&Options { quick: true });
    let done: Vec<Done<Case, CaseResult>> = plan
        .iter()
        .map(|c| {
            let id = flipmhd_studies::study::StudyCase::id(c);
            let text = std::fs::read_to_string(out.join("cases").join(format!("{id}.json"))).expect("a stored case");
            serde_json::from_str(&text).expect("a stored case parses")
        })
        .collect();
    let f = analyse(&done);
    assert_eq!(f.rows.len(), plan.len());

    // The phases are disjoint stretches inside the timed steps, and they cover them: over all
    // cases at least 80% of the steps' wall time is inside a phase.
    let (mut phases, mut wall) = (0.0, 0.0);
    for d in &done {
        let x = &d.result;
        assert!(x.phases_s() <= x.wall_s * (1.0 + 1e-9), "{}: phases {} > wall {}", d.id, x.phases_s(), x.wall_s);
        assert_eq!(x.step_wall_s.len(), x.steps);
        assert_eq!(x.threads, d.case.threads);
        assert!(x.load_start.is_finite() && x.cpu_s > 0.0 && x.start_wall_s > 0.0);
        if let Some(k) = d.case.steps {
            assert_eq!(x.steps, k, "{}", d.id);
        }
        if d.case.family.probe() {
            assert!(x.phases.is_empty() && x.pressure.is_none() && x.step_wall_s.iter().all(|&t| t > 0.0), "{}", d.id);
            continue;
        }
        let sort = x.phase("sort");
        assert_eq!(sort > 0.0, d.case.method == Method::Flip, "{}: FLIP, and only FLIP, sorts", d.id);
        assert!(x.phase("pressure") > 0.0 && x.phase("projection") > 0.0, "{}", d.id);
        phases += x.phases_s();
        wall += x.wall_s;
    }
    assert!(phases >= 0.8 * wall, "phases {phases} s of {wall} s");

    // 1 and 2 threads: the same bits for every pair of the plan.
    assert_eq!(f.speedups.len(), 4 + 4 * 2, "scaling pairs, and the eddy pairs of each of the quick plan's two rounds");
    // The machine probes: a speed-up each, from the quick plan's one round, with the
    // repetitions' errors (at the quick sizes, tens of microseconds a repetition, a fork-join
    // may cost more than it saves: no bound on the value).
    assert_eq!(f.ceilings.len(), 2);
    for c in &f.ceilings {
        assert!(c.rounds == 1 && c.speedup.value > 0.0 && c.speedup.se.is_finite() && c.one_s.value > 0.0, "{c:?}");
        let bits: Vec<&str> = f.rows.iter().filter(|r| r.family == c.family).map(|r| r.fingerprint.as_str()).collect();
        assert!(bits.len() == 2 && bits[0] == bits[1], "{:?}: the same work on 1 and 2 threads, other bits", c.family);
    }
    assert!(
        f.speedups.iter().all(|s| s.bits_equal),
        "{:?}",
        f.speedups.iter().filter(|s| !s.bits_equal).map(|s| (s.family, s.method, s.n)).collect::<Vec<_>>()
    );

    // The eddy's FLIP over PPM: both frames on 1 and 2 threads, each the mean over the two
    // rounds with an error from their spread.
    assert_eq!(f.eddy.len(), 4);
    for e in &f.eddy {
        assert!(e.rounds == 2 && e.ratio.value > 0.0 && e.ratio.se.is_finite() && e.flip_step_s.se.is_finite(), "{e:?}");
    }
    // Each method at its faster thread count: no thread count's time is below the chosen one.
    for family in [Family::Eddy, Family::EddyMoving] {
        let b = f.eddy_best(family).expect("both thread counts");
        for e in f.eddy.iter().filter(|e| e.family == family) {
            assert!(b.flip_step_s.value <= e.flip_step_s.value && b.ppm_step_s.value <= e.ppm_step_s.value, "{b:?} {e:?}");
        }
        assert!((b.ratio.value - b.flip_step_s.value / b.ppm_step_s.value).abs() <= 1e-12 * b.ratio.value);
    }

    // Accuracy: the loop keeps a fraction of its energy; the wave's error is small.
    for r in &f.rows {
        match r.family {
            Family::FieldLoop | Family::FieldLoopDirect => {
                assert!(r.accuracy.is_some_and(|a| a > 0.1 && a < 1.01), "{}: {:?}", r.id, r.accuracy)
            }
            Family::AlfvenOblique => assert!(r.accuracy.is_some_and(|a| a > 0.0 && a < 1e-6), "{}: {:?}", r.id, r.accuracy),
            _ => assert!(r.accuracy.is_none()),
        }
    }
    // Before and after: the direct solve factorises every step, the iteration almost never, and
    // the two keep the same loop energy to round-off.
    for r in f.rows.iter().filter(|r| r.family == Family::FieldLoop) {
        let d = f.row(Family::FieldLoopDirect, r.method, r.n, 2).expect("the direct twin of every field-loop case");
        let (pd, pr) = (d.pressure.expect("counts"), r.pressure.expect("counts"));
        assert_eq!(pd.factorisations, pd.solves, "{}", d.id);
        assert!(pr.factorisations * 10 <= pr.solves, "{}: {pr:?}", r.id);
        let (a, b) = (r.accuracy.unwrap(), d.accuracy.unwrap());
        assert!((a - b).abs() <= 1e-10 * b, "{}: energy kept {a} against {b} with the direct solve", r.id);
    }
    // The field loop's top quick rung ran in two rounds: the same bits each time, and a wall
    // time over the rounds with an error from their spread.
    for m in [Method::Flip, Method::Ppm] {
        let rounds = f.rounds(Family::FieldLoop, m, 32, 2);
        assert_eq!(rounds.iter().map(|r| r.round).collect::<Vec<_>>(), [0, 1], "{m:?}");
        assert!(rounds.iter().all(|r| r.fingerprint == rounds[0].fingerprint), "{m:?}: the rounds' bits differ");
        let (wall, k) = f.total_wall(Family::FieldLoop, m, 32, 2).expect("rounds");
        assert!(k == 2 && wall.value > 0.0 && wall.se.is_finite(), "{m:?}: {wall:?}");
        assert_eq!(f.ladder(Family::FieldLoop, m, 2).len(), 2, "{m:?}: the ladder holds the first round only");
    }
    let fits = f.exponents.iter().filter(|e| e.fit.is_some()).count();
    assert_eq!(fits, 4, "FLIP and PPM on 1 and 2 threads");

    // The report: the targets (the quick plan has none of the full plan's meshes, so only the
    // bit check is measured), the load, the figures.
    assert_eq!(f.targets.iter().filter(|t| t.met.is_some()).count(), 1);
    assert!(f.targets.iter().find(|t| t.what.contains("bits")).is_some_and(|t| t.met == Some(true)));
    let text = std::fs::read_to_string(out.join("REPORT.md")).expect("REPORT.md");
    assert!(text.contains("Load average over the cases") && text.contains("not measured") && report.markdown.contains("## Targets"));
    for stem in ["cost_per_step", "throughput", "speedup", "phases_flip", "phases_ppm", "accuracy_field_loop", "accuracy_alfven_oblique"] {
        assert!(out.join(format!("{stem}.png")).is_file() && out.join(format!("{stem}.csv")).is_file(), "{stem}");
    }
    for table in ["cases", "phases", "targets"] {
        assert!(out.join(format!("{table}.csv")).is_file(), "{table}");
    }
    let _ = std::fs::remove_dir_all(&out);
}
