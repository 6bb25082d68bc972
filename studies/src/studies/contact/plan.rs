//! The contact's cases: each method ideal, resistive (eta = 8/30) and ideal at u = 16.

use crate::study::{CaseSpec, Options, StudyCase};
use serde::{Deserialize, Serialize};

/// Paper's domain and flow: 10 x 50 cells of unit size, u = 8 along y.
pub const LY: f64 = 50.0;
pub const DX: f64 = 1.0;
pub const U0: f64 = 8.0;
/// Two transits at u = 8.
pub const T_END: f64 = 12.5;
/// The measurement time that is not commensurate with the grid: a quarter of a cell crossing
/// before t = 12.5 (u = 8: 99.75 cells moved; u = 16: 199.5). It is a sample time at both
/// Courant numbers of the plan (8 or 4 samples per crossing).
pub const T_OFF: f64 = T_END - 0.25 * DX / U0;
/// Field strength |B_z|.
pub const B0: f64 = 0.25;
/// Magnetic diffusivity of the resistive variant: grid Rm = u dx / eta = 30.
pub const ETA: f64 = 8.0 / 30.0;

pub use crate::study::Method;

/// One run of the contact scene.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Case {
    pub method: Method,
    /// With eta = 8/30 (`contact_resistive.toml`).
    pub resistive: bool,
    /// Flow speed along y.
    pub velocity: f64,
    /// Material Courant number |u| dt / dx.
    pub courant: f64,
    /// Times of the B_z profiles kept.
    pub snapshots: Vec<f64>,
}

impl StudyCase for Case {
    /// "flip", "ppm_resistive", "flip_u16".
    fn id(&self) -> String {
        let mut id = self.method.name().to_string();
        if self.resistive {
            id.push_str("_resistive");
        }
        if self.velocity != U0 {
            id.push_str(&format!("_u{}", self.velocity));
        }
        id
    }
}

impl Case {
    /// The scene file and overrides of this case.
    pub fn spec(&self) -> CaseSpec {
        let scene = if self.resistive { "contact_resistive.toml" } else { "contact.toml" };
        let snapshots: Vec<String> = self.snapshots.iter().map(|t| format!("{t:?}")).collect();
        CaseSpec::new(self.id(), scene, &[])
            .with(format!("method.kind=\"{}\"", self.method.name()))
            .with(format!("method.courant={:?}", self.courant))
            .with(format!("scene.params.velocity={:?}", self.velocity))
            .with(format!("output.snapshots=[{}]", snapshots.join(", ")))
    }
}

/// Courant number: 8 history samples per cell crossing (4 in the quick variant), so the
/// cell-crossing oscillation of Delta_B is resolved; the paper does not state its time step.
pub fn courant(options: &Options) -> f64 {
    if options.quick {
        0.25
    } else {
        0.125
    }
}

/// Both methods: ideal, resistive, and ideal at u = 16 (same sound speed, same Courant
/// number, same time: four transits).
pub fn plan(options: &Options) -> Vec<Case> {
    let courant = courant(options);
    let case = |method, resistive, velocity| Case { method, resistive, velocity, courant, snapshots: vec![0.0, 6.25, T_OFF, T_END] };
    [Method::Flip, Method::Ppm].into_iter().flat_map(|m| [case(m, false, U0), case(m, true, U0), case(m, false, 2.0 * U0)]).collect()
}
