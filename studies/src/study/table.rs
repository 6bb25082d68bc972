//! One table builder: a header and rows of text, written as Markdown for a report or as CSV
//! for the data beside it. A column `X` beside a column `X_se` is a value with its standard
//! error: where |X| is below twice the error, the value is written as its bound ("< 3e-6",
//! [`format::bound`]), never as a number (issue 11).

use super::format;

/// A table of text cells.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
}

impl Table {
    /// An empty table with these column names.
    pub fn new<S: Into<String>>(header: impl IntoIterator<Item = S>) -> Table {
        Table { header: header.into_iter().map(Into::into).collect(), rows: Vec::new() }
    }

    /// Append a row of text cells (as many as the header has columns).
    pub fn row<S: Into<String>>(mut self, cells: impl IntoIterator<Item = S>) -> Table {
        let row: Vec<String> = cells.into_iter().map(Into::into).collect();
        debug_assert_eq!(row.len(), self.header.len(), "table row width");
        self.rows.push(row);
        self
    }

    /// Append a row of numbers, written in full precision ("1.2345e1").
    pub fn numbers(self, cells: &[f64]) -> Table {
        self.row(cells.iter().map(|v| format!("{v:e}")))
    }

    pub fn is_empty(&self) -> bool {
        self.rows.is_empty()
    }

    /// The rows as written: each value of a column with an `_se` column beside it that is below
    /// twice its error replaced by its bound.
    fn written_rows(&self) -> Vec<Vec<String>> {
        let pairs: Vec<(usize, usize)> = (self.header.iter().enumerate())
            .filter_map(|(j, h)| h.strip_suffix("_se").and_then(|name| self.header.iter().position(|c| c == name)).map(|i| (i, j)))
            .collect();
        let number = |c: &String| c.trim().parse::<f64>().ok();
        (self.rows.iter())
            .map(|r| {
                let mut r = r.clone();
                let width = r.len();
                for &(i, j) in pairs.iter().filter(|p| p.0.max(p.1) < width) {
                    if let Some(b) = number(&r[i]).zip(number(&r[j])).and_then(|(v, se)| format::bound(v, se)) {
                        r[i] = b;
                    }
                }
                r
            })
            .collect()
    }

    /// The table as Markdown (pipes in cells escaped).
    pub fn markdown(&self) -> String {
        let line = |cells: &[String]| format!("| {} |\n", cells.iter().map(|c| c.replace('|', "\\|")).collect::<Vec<_>>().join(" | "));
        let mut s = line(&self.header);
        s.push_str(&format!("|{}\n", "---|".repeat(self.header.len())));
        for r in &self.written_rows() {
            s.push_str(&line(r));
        }
        s
    }

    /// The table as CSV text.
    pub fn csv(&self) -> std::io::Result<String> {
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&self.header)?;
        for r in &self.written_rows() {
            w.write_record(r)?;
        }
        let bytes = w.into_inner().map_err(|e| std::io::Error::other(e.to_string()))?;
        String::from_utf8(bytes).map_err(std::io::Error::other)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markdown_and_csv() {
        let t = Table::new(["a", "b"]).row(["1", "x|y"]).numbers(&[0.5, 12.0]);
        assert_eq!(t.markdown(), "| a | b |\n|---|---|\n| 1 | x\\|y |\n| 5e-1 | 1.2e1 |\n");
        assert_eq!(t.csv().unwrap(), "a,b\n1,x|y\n5e-1,1.2e1\n");
    }

    #[test]
    fn a_value_below_twice_its_error_is_written_as_its_bound() {
        let t = Table::new(["gamma", "gamma_se", "grid_rm", "grid_rm_se", "c"])
            .numbers(&[6.6e-6, 1.3e-3, 3.8e5, 1.9e5, 1.0])
            .row(["> 1870", "1e-3", "x", "", "2"]);
        assert_eq!(t.csv().unwrap(), "gamma,gamma_se,grid_rm,grid_rm_se,c\n< 0.003,1.3e-3,3.8e5,1.9e5,1e0\n> 1870,1e-3,x,,2\n");
        assert!(t.markdown().contains("| < 0.003 | 1.3e-3 |"));
    }
}
