//! The pseudo-arclength stepping loop of one branch ([`crate::continuation`]): tangent
//! predictor, corrector, step-size control, the events located between consecutive points,
//! and the ends of a branch (the interval, `max_points`, a switched branch rejoining an orbit
//! of half its period, a switched branch lost).

use crate::branch_switching::{rejoin_parameter, SPLIT_TOLERANCE};
use crate::continuation::{BranchPoint, ExtVector, Tracer};
use crate::continuation_events::{locate_events, BifurcationKind, BifurcationPoint};
use crate::error::Result;
use crate::relative_coordinates::NREL;

/// What [`trace`] returns.
pub(crate) struct Traced {
    pub(crate) points: Vec<BranchPoint>,
    pub(crate) bifurcations: Vec<BifurcationPoint>,
    pub(crate) complete: bool,
    pub(crate) rejoined_at: Option<f64>,
    pub(crate) lost_at: Option<f64>,
}

/// Pseudo-arclength steps from `first` (its tangent gives the direction) until the branch
/// leaves [lo, hi] (the last point corrected onto that end), `max_points` is reached, or, with
/// `half` (the tracer of half the period), the branch meets an orbit of half its period.
pub(crate) fn trace(
    tracer: &Tracer<'_>,
    first: BranchPoint,
    lo: f64,
    hi: f64,
    half: Option<&Tracer<'_>>,
) -> Result<Traced> {
    let settings = &tracer.settings;
    let mut e_s = ExtVector::zeros();
    e_s[NREL] = 1.0;
    let mut points = vec![first];
    let mut bifurcations = Vec::new();
    let mut ds = settings.initial_step;
    let mut complete = false;
    let mut rejoined_at = None;
    let mut lost_at = None;
    let mut last_split = match half {
        Some(h) => Some(h.split(&points[0])?),
        None => None,
    };
    while points.len() < settings.max_points {
        let last = points.last().expect("the branch has its start point");
        let (z, t) = (last.z, last.tangent);
        let pred = z + t * ds;
        let p_pred = tracer.param_of(&pred);
        let step = if p_pred > hi || p_pred < lo {
            // The last step: onto the end of the interval it leaves through.
            let end = if p_pred > hi { hi } else { lo };
            let frac = (end / tracer.p_scale - z[NREL]) / (pred[NREL] - z[NREL]);
            let guess = z + (pred - z) * frac;
            tracer
                .correct_near(&guess, &e_s, end / tracer.p_scale, &t, Some(&last.jacobian))?
                .map(|(pt, it)| (pt, it, true))
        } else {
            tracer
                .correct_near(&pred, &t, t.dot(&pred), &t, Some(&last.jacobian))?
                .map(|(pt, it)| (pt, it, false))
        };
        let accepted = match step {
            Some((pt, it, end)) if pt.tangent.dot(&t) >= 0.95 || ds <= settings.min_step => {
                Some((pt, it, end))
            }
            _ => None,
        };
        let Some((pt, it, end)) = accepted else {
            ds *= 0.5;
            if ds < settings.min_step && half.is_some() {
                // A switched branch that is lost ends there; the run keeps the others.
                lost_at = Some(tracer.param_of(&z));
                break;
            }
            if ds < settings.min_step {
                return Err(tracer.degenerate(
                    tracer.param_of(&z),
                    format!(
                        "continuation lost the branch: the arclength step fell below {:.1e}",
                        settings.min_step
                    ),
                ));
            }
            continue;
        };
        let mut events = locate_events(tracer, last, &pt)?;
        let mut rejoined = false;
        if let Some(h) = half {
            let d = h.split(&pt)?;
            if let Some(d_prev) = &last_split {
                if d.dot(d_prev) < 0.0 || d.norm() <= SPLIT_TOLERANCE {
                    rejoined = true;
                    rejoined_at = Some(rejoin_parameter(
                        last.param_value,
                        d_prev,
                        pt.param_value,
                        &d,
                    ));
                }
            }
            last_split = Some(d);
        }
        if rejoined {
            // Through an n-orbit the 2n-branch is a parabola p − p* ≈ κ ε² in its split ε, so
            // its tangent's parameter component vanishes there: that zero is the parent's
            // period doubling (reported on the parent), not a fold.
            events.retain(|e| e.kind != BifurcationKind::Fold);
        }
        bifurcations.extend(events);
        points.push(pt);
        if end || rejoined {
            complete = true;
            break;
        }
        if it <= 2 {
            ds = (ds * 1.5).min(settings.max_step);
        } else if it >= 5 {
            ds = (ds * 0.5).max(settings.min_step);
        }
    }
    Ok(Traced {
        points,
        bifurcations,
        complete,
        rejoined_at,
        lost_at,
    })
}
