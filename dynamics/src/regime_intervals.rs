//! A sweep's regimes grouped: the regime of each parameter value (its attractors' motions joined
//! in attractor order, `P1+P2` where two coexist), and the intervals of consecutive values with
//! the same regime, in parameter order. Computed from the sweep's rows in memory, so `bifurcation`,
//! `merge` and `run` group them one way.

use serde::Serialize;

use crate::output::RegimeRow;

/// One interval of equal regime in a sweep.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegimeInterval {
    /// First parameter value of the interval (the parameter's unit).
    pub from: f64,
    /// Last parameter value of the interval.
    pub to: f64,
    /// The regime: the motion class (`P1`, `chaotic`, …), or the classes of coexisting
    /// attractors joined by `+` in attractor order.
    pub motion: String,
    /// Number of sweep values in it.
    pub values: usize,
}

/// The regime of each parameter value, in parameter order: the motions of its rows joined by `+`
/// in attractor order (the rows may come in any order).
pub fn value_regimes(rows: &[RegimeRow]) -> Vec<(f64, String)> {
    let mut sorted: Vec<&RegimeRow> = rows.iter().collect();
    sorted.sort_by(|a, b| {
        a.param
            .total_cmp(&b.param)
            .then(a.attractor.cmp(&b.attractor))
    });
    let mut out: Vec<(f64, String)> = Vec::new();
    for r in sorted {
        match out.last_mut() {
            Some((p, m)) if *p == r.param => {
                m.push('+');
                m.push_str(&r.motion);
            }
            _ => out.push((r.param, r.motion.clone())),
        }
    }
    out
}

/// The intervals of equal regime of a sweep's rows, in parameter order.
pub fn regime_intervals(rows: &[RegimeRow]) -> Vec<RegimeInterval> {
    let mut out: Vec<RegimeInterval> = Vec::new();
    for (p, m) in value_regimes(rows) {
        match out.last_mut() {
            Some(last) if last.motion == m => {
                last.to = p;
                last.values += 1;
            }
            _ => out.push(RegimeInterval {
                from: p,
                to: p,
                motion: m,
                values: 1,
            }),
        }
    }
    out
}

/// `regime_intervals.csv`: a header naming the parameter column (with its unit in the name),
/// one row per interval.
pub fn intervals_csv(param_column: &str, intervals: &[RegimeInterval]) -> String {
    let mut s = format!("# regime intervals of a sweep ({param_column}); from/to are the first and last value of each run of equal regime (coexisting attractors joined by +)\n{param_column}_from,{param_column}_to,motion,values\n");
    for r in intervals {
        s.push_str(&format!("{},{},{},{}\n", r.from, r.to, r.motion, r.values));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(param: f64, attractor: usize, motion: &str) -> RegimeRow {
        // Every optional number left out (None), as a row without a labelled run has them.
        let text = format!(
            "param = {param:?}\nattractor = {attractor}\nattractors = 2\nbasin_share = 1.0\nfound_from = \"zero\"\nmotion = \"{motion}\"\nerror = \"\"\n"
        );
        toml::from_str(&text).expect("a regime row")
    }

    #[test]
    fn intervals_group_equal_regimes_in_parameter_order() {
        // Out of order, and two attractors at 3.
        let rows = [
            row(4.0, 0, "P2"),
            row(1.0, 0, "P1"),
            row(3.0, 1, "P2"),
            row(2.0, 0, "P1"),
            row(3.0, 0, "P1"),
            row(5.0, 0, "P2"),
        ];
        let v = regime_intervals(&rows);
        let got: Vec<(f64, f64, &str, usize)> = v
            .iter()
            .map(|r| (r.from, r.to, r.motion.as_str(), r.values))
            .collect();
        assert_eq!(
            got,
            vec![
                (1.0, 2.0, "P1", 2),
                (3.0, 3.0, "P1+P2", 1),
                (4.0, 5.0, "P2", 2)
            ]
        );
        let csv = intervals_csv("speed_rpm", &v);
        assert!(csv.contains("speed_rpm_from,speed_rpm_to,motion,values\n1,2,P1,2\n3,3,P1+P2,1\n"));
    }
}
