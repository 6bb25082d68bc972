//! The stiff cases: each family's stiffness parameters, each with both methods.

use crate::study::{CaseSpec, Options, StudyCase};
use serde::{Deserialize, Serialize};

pub use crate::study::Method;

/// What a case stresses, with the meaning of its parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Family {
    /// a/u of the eddy (implicit pressure).
    LowMach,
    /// 2 p / B^2 of the eddy (explicit tension).
    LowBeta,
    /// e_int / e_mag of the eddy.
    ColdPlasma,
    /// rho_heavy / rho_light of the Rayleigh-Taylor interface.
    DensityContrast,
    /// The material Courant number of the eddy.
    Courant,
    /// Sod and Brio-Wu (no parameter).
    ShockTube,
}

impl Family {
    /// The family as the report names it.
    pub fn label(self) -> &'static str {
        match self {
            Family::LowMach => "low Mach (a/u)",
            Family::LowBeta => "low beta (2p/B^2)",
            Family::ColdPlasma => "cold plasma (e_int/e_mag)",
            Family::DensityContrast => "density contrast (RT)",
            Family::Courant => "material Courant number",
            Family::ShockTube => "shock tube",
        }
    }
}

/// One run: a stiff case with one method, its scene file and overrides.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub family: Family,
    /// The case's name in the table ("low_mach_1e2").
    pub label: String,
    /// The value of the family's stiffness parameter (0 for the shock tubes).
    pub parameter: f64,
    pub method: Method,
    pub scene: String,
    pub sets: Vec<String>,
    /// The eddy cases' mesh, n x n cells (`None` for the other scenes).
    pub eddy_cells: Option<usize>,
}

impl StudyCase for Case {
    /// "low_mach_1e2_flip".
    fn id(&self) -> String {
        format!("{}_{}", self.label, self.method.name())
    }
}

impl Case {
    /// The scene file and overrides of this case.
    pub fn spec(&self) -> CaseSpec {
        let method = format!("method.kind=\"{}\"", self.method.name());
        self.sets.iter().fold(CaseSpec::new(self.id(), &self.scene, &[&method]), |s, e| s.with(e.clone()))
    }
}

/// Eddy mesh: n x n cells.
pub fn eddy_cells(options: &Options) -> usize {
    if options.quick {
        24
    } else {
        32
    }
}

/// A(lfven)/a of the eddy for plasma beta 2 p / B^2 (gamma = 5/3).
fn alfven_ratio(beta: f64) -> f64 {
    (2.0 / (5.0 / 3.0 * beta)).sqrt()
}

/// A stiff case before its method is chosen.
struct Stiff {
    family: Family,
    label: String,
    parameter: f64,
    scene: &'static str,
    sets: Vec<String>,
}

/// The eddy cases: low Mach, low beta, cold plasma, material Courant numbers.
fn eddy_cases(quick: bool, n: usize) -> Vec<Stiff> {
    let eddy = |extra: Vec<String>| {
        let mut v = vec![format!("mesh.nx={n}"), format!("mesh.ny={n}"), "output.snapshots=[]".to_string()];
        v.extend(extra);
        v
    };
    let case = |family, label: String, parameter, sets| Stiff { family, label, parameter, scene: "eddy.toml", sets };
    let mut out = Vec::new();
    let revolution_part = if quick { 1.0 } else { 3.125 };
    for a_over_u in [1e2, 1e3, 1e4] {
        let sets = eddy(vec![format!("scene.params.mach={}", 1.0 / a_over_u), format!("scene.t_end={revolution_part}")]);
        out.push(case(Family::LowMach, format!("low_mach_{a_over_u:.0e}"), a_over_u, sets));
    }
    // Low beta: the explicit tension limits dt ~ h / A; run a fixed number of Alfven times.
    let h = 4.0 / n as f64;
    let a = 4.0 * 2.0 * std::f64::consts::PI / 12.5;
    let alfven_times = if quick { 60.0 } else { 200.0 };
    for beta in [1e-2, 1e-3, 1e-4] {
        let t_end = alfven_times * h / (alfven_ratio(beta) * a);
        let sets = eddy(vec![format!("scene.params.alfven_ratio={}", alfven_ratio(beta)), format!("scene.t_end={t_end}")]);
        out.push(case(Family::LowBeta, format!("low_beta_{beta:.0e}"), beta, sets));
    }
    // Cold plasma: internal energy p / (gamma - 1) = 1e-6 B^2 / 2, i.e. beta = 1e-6 (gamma - 1).
    let beta_cold = 1e-6 * (5.0 / 3.0 - 1.0);
    let t_cold = alfven_times * h / (alfven_ratio(beta_cold) * a);
    let sets = eddy(vec![format!("scene.params.alfven_ratio={}", alfven_ratio(beta_cold)), format!("scene.t_end={t_cold}")]);
    out.push(case(Family::ColdPlasma, "cold_plasma_1e-6".into(), 1e-6, sets));
    out
}

/// Every stiff case, in table order.
fn stiff_cases(options: &Options) -> Vec<Stiff> {
    let quick = options.quick;
    let n = eddy_cells(options);
    let mut out = eddy_cases(quick, n);
    for contrast in [1e2, 1e3, 1e4] {
        out.push(Stiff {
            family: Family::DensityContrast,
            label: format!("density_contrast_{contrast:.0e}"),
            parameter: contrast,
            scene: "rt.toml",
            sets: vec![
                format!("scene.params.rho_heavy={contrast}"),
                "scene.params.field=0.0".into(),
                "scene.params.amplitude=0.01".into(),
                format!("scene.t_end={}", if quick { 1.0 } else { 3.0 }),
                "output.snapshots=[]".into(),
            ],
        });
    }
    let revolution_part = if quick { 1.0 } else { 3.125 };
    for courant in [1.0, 2.0] {
        out.push(Stiff {
            family: Family::Courant,
            label: format!("courant_{courant}"),
            parameter: courant,
            scene: "eddy.toml",
            sets: vec![
                format!("mesh.nx={n}"),
                format!("mesh.ny={n}"),
                "output.snapshots=[]".to_string(),
                format!("method.courant={courant}"),
                format!("scene.t_end={revolution_part}"),
            ],
        });
    }
    for (label, scene) in [("sod", "sod.toml"), ("brio_wu", "brio_wu.toml")] {
        let mut sets = vec!["output.snapshots=[]".to_string()];
        if quick {
            sets.push(format!("mesh.nx={}", if label == "sod" { 100 } else { 200 }));
        }
        out.push(Stiff { family: Family::ShockTube, label: label.into(), parameter: 0.0, scene, sets });
    }
    out
}

/// Each stiff case with FLIP, then with PPM.
pub fn plan(options: &Options) -> Vec<Case> {
    let n = eddy_cells(options);
    stiff_cases(options)
        .into_iter()
        .flat_map(|s| {
            Method::ALL.map(|method| Case {
                family: s.family,
                label: s.label.clone(),
                parameter: s.parameter,
                method,
                scene: s.scene.to_string(),
                sets: s.sets.clone(),
                eddy_cells: (s.scene == "eddy.toml").then_some(n),
            })
        })
        .collect()
}
