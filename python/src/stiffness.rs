//! `facegear.stiffness(design, …)`: k_m(t) tables by FE contact or the analytic
//! potential-energy model, one per (float, torque), by the library's stiffness job
//! ([`fem::job::stiffness::run_stiffness`]), the one `facegear stiffness` runs. What is here is
//! the binding's part: the Python arguments and their refusals, the config's `[fem]` and
//! `[operating]` as the design's config read them ([`config::ConfigFile`]), the metadata lines
//! that say who wrote the table, and Ctrl-C as the job's stop request.

use fem::job::stiffness::{run_stiffness, StiffnessMethod, StiffnessRequest};
use fem::lte_extrema::ExtremaSettings;
use fem::params::FemSection;
use fem::progress::Observer;
use geometry::Design as GDesign;
use pyo3::prelude::*;

use crate::design::Design;
use crate::error::{design_error, from_fem, FacegearError};
use crate::table::Table;

use table::{TableMeta, TableMethod};

/// The job's observer: no progress shown, a stop asked once Ctrl-C requested `cancel`.
struct StopOnCancel<'a>(&'a dynamics::Cancel);

impl Observer for StopOnCancel<'_> {
    fn stop_requested(&self) -> bool {
        self.0.is_requested()
    }
}

/// The method as the Python argument names it.
fn method_name(method: StiffnessMethod) -> &'static str {
    match method {
        StiffnessMethod::Fe => "fe",
        StiffnessMethod::Analytic => "analytic",
    }
}

/// What every table of `stiffness()` states about who wrote it; the job adds the design
/// summary, the torque, the positions and what the method knows.
fn meta(d: &Design, method: StiffnessMethod) -> TableMeta {
    let version = env!("CARGO_PKG_VERSION");
    let name = method_name(method);
    TableMeta {
        source: Some(format!(
            "facegear-python {version} stiffness(method=\"{name}\")"
        )),
        tool_version: Some(version.into()),
        design_file: Some(d.name.clone()),
        ..TableMeta::new(TableMethod::Fe)
    }
}

/// The tables, one per float × torque (floats outer), computed on the calling thread. The FE
/// job takes every torque at once (one compliance for all); the analytic method has no
/// compliance to reuse and runs one job per torque.
fn compute(
    d: &Design,
    method: StiffnessMethod,
    fem_section: &FemSection,
    floats_m: &[f64],
    torques_n_m: &[f64],
    positions: usize,
    cancel: &dynamics::Cancel,
) -> PyResult<Vec<table::StiffnessTable>> {
    let request = |torques: Vec<f64>| StiffnessRequest {
        design: d.design().clone(),
        mesh: fem_section.mesh,
        positions,
        floats_m: match d.design() {
            GDesign::Spur(_) => Vec::new(),
            GDesign::FaceGear(_) => floats_m.to_vec(),
        },
        torques_n_m: torques,
        method,
        meta: meta(d, method),
        keep_bodies: false,
        lte_peak_to_peak: ExtremaSettings::default(),
    };
    let observer = StopOnCancel(cancel);
    let job = |torques: Vec<f64>| {
        run_stiffness(&request(torques), &observer)
            .map_err(|e| from_fem_in(e, &format!("stiffness of {}", d.name)))
    };
    match method {
        StiffnessMethod::Fe => Ok(job(torques_n_m.to_vec())?
            .cases
            .into_iter()
            .map(|c| c.table)
            .collect()),
        StiffnessMethod::Analytic => {
            // One job per torque gives torques outer; the tables are floats outer.
            let mut per_torque = Vec::with_capacity(torques_n_m.len());
            for &t in torques_n_m {
                per_torque.push(job(vec![t])?.cases);
            }
            let floats = per_torque.first().map_or(0, Vec::len);
            let mut per_torque: Vec<_> = per_torque.into_iter().map(Vec::into_iter).collect();
            let mut out = Vec::with_capacity(floats * torques_n_m.len());
            for _ in 0..floats {
                out.extend(
                    per_torque
                        .iter_mut()
                        .filter_map(|cases| cases.next())
                        .map(|c| c.table),
                );
            }
            Ok(out)
        }
    }
}

/// A fem error with what was being computed in front.
fn from_fem_in(e: fem::error::FemError, what: &str) -> PyErr {
    let inner = from_fem(e);
    Python::attach(|py| {
        let msg = format!("{what}: {}", inner.value(py));
        if inner.is_instance_of::<crate::error::DesignError>(py) {
            design_error(msg, None)
        } else {
            FacegearError::new_err(msg)
        }
    })
}

/// Mesh-stiffness tables of `design`, one per float × torque (floats outer), as
/// `facegear stiffness` computes them.
///
/// - `floats_m`: pinion float offsets, m (face-gear designs; default the design's
///   `[misalignment] float_offset_m`; a spur pair takes none).
/// - `torques_n_m`: pinion torques, N·m (default `[operating] pinion_torque_n_m`).
/// - `method`: `"fe"` (FE compliance once, exact contact per position) or `"analytic"`
///   (potential energy; face gears by slicing).
/// - `positions`: positions per mesh cycle (default `[fem] positions`, else 20).
///
/// Runs without the GIL; Ctrl-C stops it before the next table.
#[pyfunction]
#[pyo3(signature = (design, floats_m = None, torques_n_m = None, method = "fe", positions = None))]
pub fn stiffness(
    py: Python<'_>,
    design: &Design,
    floats_m: Option<Vec<f64>>,
    torques_n_m: Option<Vec<f64>>,
    method: &str,
    positions: Option<i64>,
) -> PyResult<Vec<Table>> {
    let method = match method {
        "fe" => StiffnessMethod::Fe,
        "analytic" => StiffnessMethod::Analytic,
        _ => {
            return Err(design_error(
                format!("method = {method:?}: valid \"fe\" or \"analytic\""),
                Some("method".into()),
            ))
        }
    };
    let has_modification = match design.design() {
        GDesign::FaceGear(dr) => {
            !(dr.pinion_modification.is_none() && dr.shaper_modification.is_none())
        }
        GDesign::Spur(p) => !p.pinion_modification.is_none(),
    };
    if has_modification && method == StiffnessMethod::Analytic {
        return Err(design_error(
            format!("{}: [modification] is applied by the FE contact's initial gaps (method=\"fe\"), not by method=\"analytic\" (a potential-energy model of nominal teeth); use method=\"fe\", or remove the section for the nominal analytic stiffness", design.name),
            Some("modification".into()),
        ));
    }
    let fem_section = &design.config.fem;
    let positions = match positions {
        Some(p) if p < 2 => {
            return Err(design_error(
                format!("positions = {p}: at least 2 positions per mesh cycle (e.g. 20)"),
                Some("positions".into()),
            ))
        }
        Some(p) => p as usize,
        None => fem_section.positions,
    };
    let torques = match torques_n_m {
        Some(t) => t,
        None => match &design.config.operating {
            Some(o) => vec![o.pinion_torque_n_m],
            None => {
                return Err(design_error(
                    format!("{}: [operating] pinion_torque_n_m is missing (a positive number is required), or pass torques_n_m", design.name),
                    Some("operating.pinion_torque_n_m".into()),
                ))
            }
        },
    };
    if torques.is_empty() {
        return Err(design_error(
            "torques_n_m = []: give at least one torque".into(),
            Some("torques_n_m".into()),
        ));
    }
    if let Some(t) = torques.iter().find(|t| !(t.is_finite() && **t > 0.0)) {
        return Err(design_error(
            format!("torques_n_m contains {t}: each torque must be a finite number > 0 (N·m)"),
            Some("torques_n_m".into()),
        ));
    }
    let floats = match (design.design(), floats_m) {
        (GDesign::Spur(_), Some(f)) if !f.is_empty() => {
            return Err(design_error(
                format!("floats_m applies to face-gear designs; {} is a spur pair, which has no pinion float", design.name),
                Some("floats_m".into()),
            ))
        }
        (GDesign::Spur(_), _) => vec![0.0],
        (GDesign::FaceGear(dr), None) => vec![dr.misalignment.float_offset_m],
        (GDesign::FaceGear(_), Some(f)) if f.is_empty() => {
            return Err(design_error(
                "floats_m = []: give at least one float (m), or leave it out for the design's".into(),
                Some("floats_m".into()),
            ))
        }
        (GDesign::FaceGear(_), Some(f)) => f,
    };
    if let Some(f) = floats.iter().find(|f| !f.is_finite()) {
        return Err(design_error(
            format!("floats_m contains {f}: not a finite number"),
            Some("floats_m".into()),
        ));
    }
    let source = format!("stiffness of {} ({})", design.name, method_name(method));
    let tables = crate::interrupt::run(py, |cancel| {
        compute(
            design,
            method,
            fem_section,
            &floats,
            &torques,
            positions,
            cancel,
        )
    })?;
    Ok(tables
        .into_iter()
        .map(|table| Table {
            table,
            source: source.clone(),
        })
        .collect())
}
