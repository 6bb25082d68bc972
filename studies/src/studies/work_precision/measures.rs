//! The error measures: what each reads from a run, its name and its definition. A transport
//! measure (the loop's energy and A_z, the contact's B_z) is read over a window, the last cell
//! crossing before a time when the flow has not moved a whole number of cells on any rung
//! (issue 11): its value is the time mean, with the band (min, max) and the value at the
//! measurement time beside it. The reading at the commensurate end (t = 2, t = 12.5), where
//! FLIP's particles are back at their starting offsets, is a measure of its own, named so.

use super::plan::{Problem, CONTACT_T_MEASURE, LOOP_T_MEASURE, RT_ATWOOD, RT_FIELD};
use super::run::Measured;
use crate::study::sampled;
use flipmhd::scene::generators::rt_growth_rate;
use serde::Serialize;

/// An error measure of a problem.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    AlfvenL1,
    /// The regression tests' error norm of the oblique Alfven wave after one period.
    AlfvenObliqueRms,
    /// The same of the oblique fast wave.
    FastObliqueRms,
    /// 1 - E_mag / E_analytic over the window before t = 1.9.
    LoopEmag,
    /// 1 - E_mag / E_analytic at t = 2.
    LoopEmagCommensurate,
    /// L1 error of A_z over the window before t = 1.9.
    LoopAz,
    LoopAzCommensurate,
    /// L1 error of B_z against the exact cell averages over the window before t = 12.396.
    ContactBz,
    /// The same at t = 12.5 (the profile back at its starting place).
    ContactBzCommensurate,
    /// L1 change of B_z from the run's own start to t = 12.5.
    ContactBzTransport,
    RtGrowth,
}

pub const MEASURES: [Measure; 11] = [
    Measure::AlfvenL1,
    Measure::AlfvenObliqueRms,
    Measure::FastObliqueRms,
    Measure::LoopEmag,
    Measure::LoopEmagCommensurate,
    Measure::LoopAz,
    Measure::LoopAzCommensurate,
    Measure::ContactBz,
    Measure::ContactBzCommensurate,
    Measure::ContactBzTransport,
    Measure::RtGrowth,
];

/// A windowed measure on one rung: time mean, band and the value at the measurement time.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Band {
    pub t0: f64,
    pub t1: f64,
    pub mean: f64,
    pub min: f64,
    pub max: f64,
    /// The value at t1, the measurement time.
    pub at_t1: f64,
}

/// A measure's value on one rung, with its band for a windowed measure and its standard error
/// for a fitted one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Value {
    pub value: f64,
    pub band: Option<Band>,
    pub se: Option<f64>,
}

impl Value {
    fn plain(value: f64) -> Value {
        Value { value, band: None, se: None }
    }

    /// The time mean over the window [t0, t1] of the samples (t, value); NaN without samples.
    fn windowed(samples: &[(f64, f64)], (t0, t1): (f64, f64)) -> Value {
        match sampled::window(samples, t0, t1) {
            Some(w) => {
                let at_t1 = sampled::at(samples, t1).map_or(f64::NAN, |p| p.1);
                Value { value: w.mean, band: Some(Band { t0, t1, mean: w.mean, min: w.min, max: w.max, at_t1 }), se: None }
            }
            None => Value::plain(f64::NAN),
        }
    }
}

impl Measure {
    pub fn key(self) -> &'static str {
        match self {
            Measure::AlfvenL1 => "alfven_l1",
            Measure::AlfvenObliqueRms => "alfven_oblique_rms",
            Measure::FastObliqueRms => "fast_oblique_rms",
            Measure::LoopEmag => "loop_emag",
            Measure::LoopEmagCommensurate => "loop_emag_commensurate",
            Measure::LoopAz => "loop_az",
            Measure::LoopAzCommensurate => "loop_az_commensurate",
            Measure::ContactBz => "contact_bz",
            Measure::ContactBzCommensurate => "contact_bz_commensurate",
            Measure::ContactBzTransport => "contact_bz_transport",
            Measure::RtGrowth => "rt_growth",
        }
    }

    pub fn problem(self) -> Problem {
        match self {
            Measure::AlfvenL1 => Problem::Alfven,
            Measure::AlfvenObliqueRms => Problem::AlfvenOblique,
            Measure::FastObliqueRms => Problem::FastOblique,
            Measure::LoopEmag | Measure::LoopEmagCommensurate | Measure::LoopAz | Measure::LoopAzCommensurate => Problem::FieldLoop,
            Measure::ContactBz | Measure::ContactBzCommensurate | Measure::ContactBzTransport => Problem::Contact,
            Measure::RtGrowth => Problem::Rt,
        }
    }

    /// The headline measures get figures and wall-time readings; the commensurate readings
    /// stand beside them in the tables.
    pub fn headline(self) -> bool {
        !matches!(
            self,
            Measure::LoopEmagCommensurate | Measure::LoopAzCommensurate | Measure::ContactBzCommensurate | Measure::ContactBzTransport
        )
    }

    /// Short name (the y axis).
    pub fn name(self) -> &'static str {
        match self {
            Measure::AlfvenL1 => "L1 error of u_z after one period (relative)",
            Measure::AlfvenObliqueRms | Measure::FastObliqueRms => "error norm after one period (rms of the L1 errors)",
            Measure::LoopEmag => "1 - E_mag / E_analytic, mean over the last cell crossing before t = 1.9",
            Measure::LoopEmagCommensurate => "1 - E_mag / E_analytic at t = 2 (commensurate)",
            Measure::LoopAz => "L1 error of A_z (relative), mean over the last cell crossing before t = 1.9",
            Measure::LoopAzCommensurate => "L1 error of A_z at t = 2 (relative; commensurate)",
            Measure::ContactBz => "L1 error of B_z (relative), mean over the last cell crossing before t = 12.396",
            Measure::ContactBzCommensurate => "L1 error of B_z after two transits, t = 12.5 (relative; commensurate)",
            Measure::ContactBzTransport => "L1 change of B_z over two transits, t = 12.5 (relative; commensurate)",
            Measure::RtGrowth => "|gamma - gamma_theory| / gamma_theory",
        }
    }

    pub fn definition(self) -> &'static str {
        match self {
            Measure::AlfvenL1 => {
                "L1 error of u_z at the vertices after one period (t = 1) against the exact travelling wave, relative to the \
                 L1 norm of the exact perturbation (run metric `l1_rel`)"
            }
            Measure::AlfvenObliqueRms | Measure::FastObliqueRms => {
                "the error norm of the Eulerian regression tests after one period: the square root of the sum of squares of \
                 the volume-mean L1 errors of rho, the three momenta, the total energy and the three field components at cell \
                 centres against the exact state (the start, one period on), the momenta at cell centres as rho_c times the \
                 mean of the corner velocities (run metric `wave_error_rms`; not relative: the amplitude is 1e-6)"
            }
            Measure::LoopEmag => {
                "the magnetic energy lost against the analytic loop energy amplitude^2 pi R^2 / 2 = 1.4137e-7, 1 - E_mag(t) / \
                 E_analytic, as its time mean over the last cell crossing before t = 1.9 (t in [1.9 - 2/n, 1.9], 9 samples: \
                 the flow crosses a cell in y, two in x, so every offset of the loop within a cell comes round once); at t = \
                 1.9 it has moved 1.9 n cells in x and 0.95 n in y, 0.2 to 0.8 of a cell off a whole number on every rung"
            }
            Measure::LoopEmagCommensurate => {
                "1 - E_mag(t = 2) / E_analytic: at t = 2 the loop has crossed the box twice and moved a whole number of cells on \
                 every mesh, so FLIP's particles sit at their starting offsets"
            }
            Measure::LoopAz => {
                "L1 error of the vertex A_z against the initial loop translated by u t (means removed), relative to the L1 norm \
                 of the exact A_z, as its time mean over the same window as the energy"
            }
            Measure::LoopAzCommensurate => "the same L1 error of A_z at t = 2 (commensurate; run metric `az_l1_rel`)",
            Measure::ContactBz => {
                "L1 error of B_z over all cells against the exact cell averages of the sharp +-b0 profile carried at u = 8 \
                 (relative to b0), as its time mean over the last cell crossing before t = 12.5 - 5/48 = 12.396 (t in \
                 [12.396 - 6.25/ny, 12.396], 9 samples), when the profile is ny/60 cells short of two transits: a third or two \
                 thirds of a cell off a whole number on every rung"
            }
            Measure::ContactBzCommensurate => {
                "L1 error of B_z over all cells at t = 12.5 (two transits) against the exact solution, the sharp +-b0 profile \
                 back at its starting place (its jumps lie on cell edges, so its cell averages are exactly +-b0), relative to \
                 its L1 norm b0 (commensurate: FLIP's particles sit at their starting offsets)"
            }
            Measure::ContactBzTransport => {
                "L1 difference of B_z over all cells between t = 12.5 and the run's own initial grid profile (t = 0), \
                 relative to b0 (commensurate; the exact change is 0)"
            }
            Measure::RtGrowth => {
                "relative error of the growth rate for (kA)^2/kg = 0.1675 against Chandrasekhar's gamma/sqrt(kg) = \
                 sqrt(0.6 - 0.1675) = 0.6576 (continuum k); gamma is half the log-slope of the enstrophy (Eq. 38) on \
                 t in [4, 8], ended where sqrt(enstrophy) first exceeds 0.05, as in the `rt` study"
            }
        }
    }

    /// The value of a run on rung n (NaN for a stopped run).
    pub fn value(self, measured: Option<&Measured>, n: usize) -> Value {
        let window = |t: f64| (self.problem().window(n).map_or(t, |w| w.0), t);
        match (self, measured) {
            (Measure::AlfvenL1, Some(Measured::Alfven { l1_rel, .. })) => Value::plain(*l1_rel),
            (Measure::AlfvenObliqueRms | Measure::FastObliqueRms, Some(Measured::Wave(w))) => Value::plain(w.rms),
            (Measure::LoopEmag, Some(Measured::FieldLoop(e))) => {
                let s: Vec<(f64, f64)> = e.samples.iter().map(|s| (s.t, 1.0 - s.energy)).collect();
                Value::windowed(&s, window(LOOP_T_MEASURE))
            }
            (Measure::LoopEmagCommensurate, Some(Measured::FieldLoop(e))) => Value::plain(1.0 - e.energy_end),
            (Measure::LoopAz, Some(Measured::FieldLoop(e))) => {
                let s: Vec<(f64, f64)> = e.samples.iter().map(|s| (s.t, s.az_l1_rel)).collect();
                Value::windowed(&s, window(LOOP_T_MEASURE))
            }
            (Measure::LoopAzCommensurate, Some(Measured::FieldLoop(e))) => Value::plain(e.az_l1_rel),
            (Measure::ContactBz, Some(Measured::Contact(e))) => {
                let s: Vec<(f64, f64)> = e.samples.iter().map(|s| (s.t, s.value)).collect();
                Value::windowed(&s, window(CONTACT_T_MEASURE))
            }
            (Measure::ContactBzCommensurate, Some(Measured::Contact(e))) => Value::plain(e.exact),
            (Measure::ContactBzTransport, Some(Measured::Contact(e))) => Value::plain(e.transport),
            (Measure::RtGrowth, Some(Measured::Rt { growth_rate, growth_rate_se, .. })) => {
                let theory = rt_growth_rate(RT_ATWOOD, RT_FIELD, None);
                Value { se: Some(growth_rate_se / theory), ..Value::plain(((growth_rate - theory) / theory).abs()) }
            }
            _ => Value::plain(f64::NAN),
        }
    }
}
