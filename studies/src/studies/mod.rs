//! The study drivers; a new study is one folder here plus one line in `STUDIES`
//! (`&Typed(name::Study)`; see `crate::study` and the worked example `contact`).

pub mod contact;
pub mod diffusion;
pub mod eddy;
pub mod galilean;
pub mod performance;
pub mod rt;
pub mod stiff;
pub mod work_precision;

use crate::study::{Entry, Typed};

static STUDIES: &[&dyn Entry] = &[
    &Typed(contact::Contact),
    &Typed(rt::Rt),
    &Typed(eddy::Eddy),
    &Typed(stiff::Stiff),
    &Typed(diffusion::Diffusion),
    &Typed(galilean::Galilean),
    &Typed(work_precision::WorkPrecision),
    &Typed(performance::Performance),
];

/// The study of a given name.
pub fn find(name: &str) -> Option<&'static dyn Entry> {
    STUDIES.iter().copied().find(|s| s.name() == name)
}

/// Every study, in order.
pub fn all() -> &'static [&'static dyn Entry] {
    STUDIES
}

#[cfg(test)]
mod tests {
    use crate::study::Options;

    #[test]
    fn plans_have_unique_file_safe_ids() {
        // Quick and full plans may share ids (contact) and cases (rt): a stored record is loaded only
        // for the very case planned (`study::store::load`), so they never mix.
        for study in super::all() {
            let quick = study.plan(&Options { quick: true }).expect("a quick plan");
            let full = study.plan(&Options { quick: false }).expect("a full plan");
            for plan in [&quick, &full] {
                let mut ids: Vec<&str> = plan.iter().map(|(id, _)| id.as_str()).collect();
                assert!(ids
                    .iter()
                    .all(|id| !id.is_empty() && id.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "_.-".contains(c))));
                ids.sort_unstable();
                ids.dedup();
                assert_eq!(ids.len(), plan.len(), "{}: duplicate case ids", study.name());
            }
        }
    }
}
