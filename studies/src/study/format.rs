//! Number formatting for report text: one place for fixed decimals, percentages, scientific
//! notation, "value ± error" and the bound a value below twice its error becomes (issue 11).

/// x with `digits` decimals, "n/a" when it is not finite.
pub fn fixed(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$}")
    } else {
        "n/a".into()
    }
}

/// A relative change as a signed percentage with one decimal, "n/a" when not finite.
pub fn signed_pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:+.1}%", 100.0 * x)
    } else {
        "n/a".into()
    }
}

/// A relative change as a signed whole percentage ("+192%"), "n/a" when not finite.
pub fn signed_pct0(x: f64) -> String {
    if x.is_finite() {
        format!("{:+.0}%", 100.0 * x)
    } else {
        "n/a".into()
    }
}

/// x in scientific notation with `digits` decimals in the mantissa ("5.7e-6").
pub fn sci(x: f64, digits: usize) -> String {
    if x.is_finite() {
        format!("{x:.digits$e}")
    } else {
        "n/a".into()
    }
}

/// A measured value with its standard error, as report text: "0.683 ± 0.004" (the error to
/// two significant digits, the value to the same decimal place), or, when |value| is not at
/// least twice its error, the bound "< 3e-6" on |value| (|value| + 2 se, rounded up to one
/// significant digit): such a value is not a measurement.
pub fn measured(value: f64, se: f64) -> String {
    if !value.is_finite() || !(se >= 0.0) {
        return "n/a".into();
    }
    if value.abs() < 2.0 * se {
        return format!("< {}", round_up_1(value.abs() + 2.0 * se));
    }
    if se == 0.0 {
        return format!("{value}");
    }
    let decimals = (1 - se.log10().floor() as i32).max(0) as usize;
    if value.abs() >= 1e-3 && value.abs() < 1e5 && decimals <= 6 {
        format!("{value:.decimals$} ± {se:.decimals$}")
    } else {
        let e = value.abs().log10().floor() as i32;
        let scale = 10f64.powi(e);
        let d = (e - se.log10().floor() as i32 + 1).max(0) as usize;
        format!("({:.d$} ± {:.d$})e{e}", value / scale, se / scale)
    }
}

/// The bound a value below twice its standard error is quoted as ("< 3e-6", as
/// [`measured`] writes it); `None` for a measurement (|value| >= 2 se) or a value or error that
/// is not finite.
pub fn bound(value: f64, se: f64) -> Option<String> {
    (value.is_finite() && se.is_finite() && value.abs() < 2.0 * se).then(|| measured(value, se))
}

/// Marks every value of a findings document that is below twice its standard error as a bound:
/// beside an object's `value` with its `se` a key `bound`, beside a key `X` with its sibling
/// `X_se` a key `X_bound`, holding the bound's text ([`bound`]). A study that knows a better
/// bound (a lower bound of an inverse quantity, say) writes its own non-null `X_bound` and it is
/// kept. The raw value stays beside its bound, for whoever recomputes from it.
pub fn mark_bounds(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(o) => {
            let marks: Vec<(String, String)> = o
                .iter()
                .filter_map(|(key, se)| {
                    let name = if key == "se" { "value" } else { key.strip_suffix("_se")? };
                    let mark = if key == "se" { "bound".to_string() } else { format!("{name}_bound") };
                    let unmarked = o.get(&mark).is_none_or(serde_json::Value::is_null);
                    let text = bound(o.get(name)?.as_f64()?, se.as_f64()?)?;
                    unmarked.then_some((mark, text))
                })
                .collect();
            for (mark, text) in marks {
                o.insert(mark, serde_json::Value::String(text));
            }
            o.values_mut().for_each(mark_bounds);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(mark_bounds),
        _ => {}
    }
}

/// x > 0 rounded up to one significant digit ("3e-6", "0.04", "200").
fn round_up_1(x: f64) -> String {
    if !(x > 0.0) {
        return "0".into();
    }
    let e = x.log10().floor() as i32;
    let scale = 10f64.powi(e);
    let mut m = (x / scale * (1.0 - 1e-12)).ceil();
    let mut e = e;
    if m >= 10.0 {
        m = 1.0;
        e += 1;
    }
    if (-3..=4).contains(&e) {
        let v = m * 10f64.powi(e);
        let d = (-e).max(0) as usize;
        format!("{v:.d$}")
    } else {
        format!("{m}e{e}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn values_below_twice_their_error_become_bounds() {
        assert_eq!(measured(6.0e-8, 1.2e-6), "< 3e-6");
        assert_eq!(measured(-0.01, 0.02), "< 0.05");
        assert_eq!(measured(0.0, 0.5), "< 1");
        assert_eq!(measured(2.7e-6, 3.7e-4), "< 8e-4");
    }

    #[test]
    fn findings_mark_their_bounds_and_keep_a_study_s_own() {
        let mut v = serde_json::json!({
            "sweep": [{"value": -4.5e-8, "se": 1.1e-6}, {"value": 2.6e-5, "se": 1.2e-6}],
            "run": {"gamma": 6.6e-6, "gamma_se": 1.3e-3, "grid_rm": 3.8e5, "grid_rm_se": 7.4e7, "grid_rm_bound": 1870.0,
                    "eta_num": 1e-9, "eta_num_se": 1e-8, "eta_num_bound": null, "speed": f64::NAN, "speed_se": 1.0},
        });
        mark_bounds(&mut v);
        assert_eq!(v["sweep"][0]["bound"], "< 3e-6");
        assert!(v["sweep"][1].get("bound").is_none());
        assert_eq!((&v["run"]["gamma_bound"], &v["run"]["grid_rm_bound"]), (&"< 0.003".into(), &1870.0.into()));
        assert_eq!(v["run"]["eta_num_bound"], "< 3e-8");
        assert!(v["run"].get("speed_bound").is_none() && bound(0.5, 0.2).is_none() && bound(f64::NAN, 1.0).is_none());
    }

    #[test]
    fn measurements_carry_their_error() {
        assert_eq!(measured(0.6831, 0.0042), "0.6831 ± 0.0042");
        assert_eq!(measured(13.708, 0.25), "13.71 ± 0.25");
        assert_eq!(measured(123.4, 5.6), "123.4 ± 5.6");
        assert_eq!(measured(6.0e-8, 1.2e-8), "(6.0 ± 1.2)e-8");
        assert_eq!(measured(f64::NAN, 1.0), "n/a");
        assert_eq!(
            (fixed(1.23456, 2), signed_pct(0.1234), signed_pct0(1.92), sci(5.70e-6, 1)),
            ("1.23".into(), "+12.3%".into(), "+192%".into(), "5.7e-6".into())
        );
        assert_eq!(fixed(f64::NAN, 2), "n/a");
    }
}
