//! Factors of time that scale a load: λ(t), multiplying the load's nominal value.
//!
//! ```text
//!   constant:         λ(t) = 1
//!   ramp = T:         λ(t) = min(t / T, 1)
//!   table = [[t, λ]]: λ piecewise linear through the rows, constant beyond the first and last
//! ```
//!
//! A load is applied at the end of each step (the implicit scheme balances f_ext(t_{n+1})), so
//! a ramp turns a quasi-static run into load stepping: each step adds λ(t_{n+1}) − λ(t_n) of
//! the load, and a step that fails and is cut in time is cut in load as well.

use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum TimeFunction {
    /// λ = 1 at all times.
    #[default]
    Constant,
    /// From 0 at t = 0 to 1 at t = T (s), then 1.
    Ramp(f64),
    /// (t, λ) rows, times strictly increasing.
    Table(Vec<[f64; 2]>),
}

impl TimeFunction {
    /// λ(t).
    pub fn at(&self, t: f64) -> f64 {
        match self {
            TimeFunction::Constant => 1.0,
            TimeFunction::Ramp(duration) => (t / duration).clamp(0.0, 1.0),
            TimeFunction::Table(rows) => {
                let k = rows.partition_point(|r| r[0] <= t);
                if k == 0 {
                    rows[0][1]
                } else if k == rows.len() {
                    rows[k - 1][1]
                } else {
                    let ([t0, v0], [t1, v1]) = (rows[k - 1], rows[k]);
                    v0 + (v1 - v0) * (t - t0) / (t1 - t0)
                }
            }
        }
    }

    /// Why the function is not usable, if it is not.
    pub fn check(&self) -> Result<(), String> {
        match self {
            TimeFunction::Constant => Ok(()),
            TimeFunction::Ramp(d) if d.is_finite() && *d > 0.0 => Ok(()),
            TimeFunction::Ramp(_) => Err("a ramp needs a positive, finite duration (s)".into()),
            TimeFunction::Table(rows) => {
                if rows.is_empty() {
                    return Err("a table needs at least one [time, factor] row".into());
                }
                if rows.iter().flatten().any(|v| !v.is_finite()) {
                    return Err("a table's times and factors must be finite".into());
                }
                if let Some(w) = rows.windows(2).find(|w| w[1][0] <= w[0][0]) {
                    return Err(format!("a table's times must increase (row at t = {} follows t = {})", w[1][0], w[0][0]));
                }
                Ok(())
            }
        }
    }

    pub fn is_constant(&self) -> bool {
        matches!(self, TimeFunction::Constant)
    }
}

#[cfg(test)]
mod tests {
    use super::TimeFunction;

    #[test]
    fn ramp_and_table() {
        let r = TimeFunction::Ramp(2.0);
        assert_eq!([r.at(-1.0), r.at(0.0), r.at(0.5), r.at(2.0), r.at(9.0)], [0.0, 0.0, 0.25, 1.0, 1.0]);
        let t = TimeFunction::Table(vec![[1.0, 0.0], [2.0, 4.0], [4.0, 0.0]]);
        assert_eq!([t.at(0.0), t.at(1.0), t.at(1.5), t.at(2.0), t.at(3.0), t.at(4.0), t.at(5.0)], [0.0, 0.0, 2.0, 4.0, 2.0, 0.0, 0.0]);
        assert_eq!(TimeFunction::Table(vec![[0.0, 3.0]]).at(7.0), 3.0);
        assert_eq!(TimeFunction::Constant.at(1e9), 1.0);
    }

    #[test]
    fn bad_functions_say_why() {
        assert!(TimeFunction::Ramp(0.0).check().unwrap_err().contains("positive"));
        assert!(TimeFunction::Table(vec![]).check().unwrap_err().contains("at least one"));
        assert!(TimeFunction::Table(vec![[0.0, 1.0], [0.0, 2.0]]).check().unwrap_err().contains("increase"));
        assert!(TimeFunction::Table(vec![[0.0, f64::NAN]]).check().unwrap_err().contains("finite"));
        assert!(TimeFunction::Ramp(1.0).check().is_ok());
    }

    #[test]
    fn reads_from_toml() {
        #[derive(serde::Deserialize)]
        struct T {
            a: TimeFunction,
            b: TimeFunction,
            c: TimeFunction,
        }
        let t: T = toml::from_str("a = \"constant\"\nb = { ramp = 0.5 }\nc = { table = [[0, 0], [1, 2]] }").unwrap();
        assert_eq!(t.a, TimeFunction::Constant);
        assert_eq!(t.b, TimeFunction::Ramp(0.5));
        assert_eq!(t.c, TimeFunction::Table(vec![[0.0, 0.0], [1.0, 2.0]]));
    }
}
