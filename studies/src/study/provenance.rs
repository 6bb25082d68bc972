//! Provenance: the commit and date a report is rendered at ([`provenance`]), the commit and
//! date each case was computed at ([`Computed`], kept in the case's record), and the cases of
//! a report counted by commit ([`CasesComputed`]) for its header: a report re-rendered from
//! stored cases names the commits its numbers come from, not only the commit of the render.

use serde::{Deserialize, Serialize};

/// The git commit checked out and the UTC date, for report headers.
pub fn provenance() -> (String, String) {
    (crate::run::commit(), now())
}

/// The UTC date and time to the minute, e.g. "2026-12-15 12:29 UTC" (the text orders as the
/// times do).
pub fn now() -> String {
    let format = time::format_description::parse_borrowed::<2>("[year]-[month]-[day] [hour]:[minute] UTC").expect("a valid date format");
    time::OffsetDateTime::now_utc().format(&format).unwrap_or_default()
}

/// Where and when a case was computed: the commit checked out when it finished (12 hex digits
/// of `git rev-parse`, "unknown" outside a checkout) and the UTC date ([`now`]). Records
/// written before it was kept have none.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Computed {
    pub commit: String,
    pub date: String,
}

impl Computed {
    /// A case finishing now at `commit`.
    pub fn now(commit: &str) -> Computed {
        Computed { commit: commit.to_string(), date: now() }
    }
}

/// The cases computed at one commit (`commit: None`: records that name none), with the
/// earliest and the latest date among them.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Group {
    pub commit: Option<String>,
    pub cases: usize,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub last: Option<String>,
}

/// A report's cases counted by the commit they were computed at: the recorded commits in the
/// order of their earliest case, then the cases whose records name no commit.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
#[serde(transparent)]
pub struct CasesComputed(pub Vec<Group>);

impl CasesComputed {
    /// The count of the records' provenance (`None`: a record without one).
    pub fn of<'a>(records: impl IntoIterator<Item = Option<&'a Computed>>) -> CasesComputed {
        records
            .into_iter()
            .map(|c| Group {
                commit: c.map(|c| c.commit.clone()),
                cases: 1,
                first: c.map(|c| c.date.clone()),
                last: c.map(|c| c.date.clone()),
            })
            .fold(CasesComputed::default(), CasesComputed::with)
    }

    /// The count of both reports' cases together.
    pub fn merge(self, other: &CasesComputed) -> CasesComputed {
        other.0.iter().cloned().fold(self, CasesComputed::with)
    }

    /// This count with `group` added to the group of its commit.
    fn with(mut self, group: Group) -> CasesComputed {
        match self.0.iter_mut().find(|g| g.commit == group.commit) {
            Some(g) => {
                g.cases += group.cases;
                g.first = g.first.take().into_iter().chain(group.first).min();
                g.last = g.last.take().into_iter().chain(group.last).max();
            }
            None => self.0.push(group),
        }
        // Recorded commits by their earliest case (no record of theirs lacks a date), then none.
        self.0.sort_by(|a, b| (a.commit.is_none(), &a.first).cmp(&(b.commit.is_none(), &b.first)));
        self
    }

    /// The header line, e.g. "_Cases computed at: commit `0f7fc79ef2f0` (52 cases,
    /// 2026-12-15 10:02 UTC to 2026-12-15 11:25 UTC); commit not recorded (3 cases)._".
    pub fn line(&self) -> String {
        let groups: Vec<String> = self
            .0
            .iter()
            .map(|g| {
                let cases = if g.cases == 1 { "1 case".to_string() } else { format!("{} cases", g.cases) };
                match (&g.commit, &g.first, &g.last) {
                    (None, _, _) => format!("commit not recorded ({cases})"),
                    (Some(c), Some(first), Some(last)) if first != last => format!("commit `{c}` ({cases}, {first} to {last})"),
                    (Some(c), Some(date), _) => format!("commit `{c}` ({cases}, {date})"),
                    (Some(c), None, _) => format!("commit `{c}` ({cases})"),
                }
            })
            .collect();
        format!("_Cases computed at: {}._", if groups.is_empty() { "no cases".to_string() } else { groups.join("; ") })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(commit: &str, date: &str) -> Computed {
        Computed { commit: commit.into(), date: date.into() }
    }

    #[test]
    fn cases_are_counted_by_commit_earliest_first_and_unrecorded_last() {
        let (a1, a2, b) = (at("aaa", "2026-12-15 11:00 UTC"), at("aaa", "2026-12-15 12:00 UTC"), at("bbb", "2026-12-14 09:30 UTC"));
        let count = CasesComputed::of([Some(&a2), None, Some(&b), Some(&a1), None]);
        assert_eq!(
            count.line(),
            "_Cases computed at: commit `bbb` (1 case, 2026-12-14 09:30 UTC); \
             commit `aaa` (2 cases, 2026-12-15 11:00 UTC to 2026-12-15 12:00 UTC); commit not recorded (2 cases)._"
        );
        assert_eq!(CasesComputed::of([None]).line(), "_Cases computed at: commit not recorded (1 case)._");
        // Two reports together: the groups of one commit add up, their dates span both.
        let other = CasesComputed::of([Some(&at("aaa", "2026-12-15 13:00 UTC")), None]);
        let both = count.merge(&other);
        assert_eq!(both.0.iter().map(|g| g.cases).collect::<Vec<_>>(), [1, 3, 3]);
        assert_eq!((both.0[1].first.as_deref(), both.0[1].last.as_deref()), (Some("2026-12-15 11:00 UTC"), Some("2026-12-15 13:00 UTC")));
    }
}
