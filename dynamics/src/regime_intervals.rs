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
