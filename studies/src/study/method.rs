//! The two convection back ends, for the studies that set one against the other.

use serde::{Deserialize, Serialize};

/// A convection back end (SPEC 2, step 4) as a study's cases name it; serialised as its
/// `method.kind` ("flip", "ppm").
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    Flip,
    Ppm,
}

impl Method {
    pub const ALL: [Method; 2] = [Method::Flip, Method::Ppm];

    /// Its `method.kind`, also the key in case ids and CSV columns.
    pub fn name(self) -> &'static str {
        match self {
            Method::Flip => "flip",
            Method::Ppm => "ppm",
        }
    }

    /// Its name in figures and reports.
    pub fn title(self) -> &'static str {
        match self {
            Method::Flip => "FLIP",
            Method::Ppm => "PPM",
        }
    }
}
