//! `facegear.stiffness(design, …)`: k_m(t) tables by FE contact or the analytic
//! potential-energy model, one per (float, torque), through the same library calls as
//! `facegear stiffness` (the job itself lives in the CLI: `cli/src/commands/stiffness.rs`;
//! what is repeated here is its glue: defaults, the refusals, the metadata lines).

use fem::cycle::CycleSettings;
use fem::reference::analytic::{face_gear_mesh_stiffness, spur_mesh_stiffness, FaceGearOptions, SpurOptions};
use fem::cycle::face_gear::{face_gear_mesh_cycle};
use fem::cycle::table::face_cycle_table;
use fem::mesh::settings::MeshSettings;
use fem::cycle::spur::{spur_mesh_cycle_with_progress};
use fem::cycle::table::cycle_table;
use geometry::Design as GDesign;
use pyo3::prelude::*;

use crate::design::Design;
use crate::error::{design_error, from_fem, FacegearError};
use crate::table::Table;

use fem::stress::cycle::{append_stress_columns, CycleStress};
use table::{DesignSummary, TableMeta, TableMethod};

/// One table to compute.
#[derive(Clone, Copy)]
struct Case {
    float_m: f64,
    torque_n_m: f64,
}

/// What every table of `stiffness()` states before its method adds its own fields.
fn meta(d: &Design, method: &str, case: Case, positions: usize) -> TableMeta {
    let version = env!("CARGO_PKG_VERSION");
    TableMeta {
        source: Some(format!(
            "facegear-python {version} stiffness(method=\"{method}\")"
        )),
        tool_version: Some(version.into()),
        design_file: Some(d.name.clone()),
        design: Some(DesignSummary::of_design(&d.design)),
        pinion_torque_n_m: Some(case.torque_n_m),
        positions: Some(positions),
        ..TableMeta::new(if method == "analytic" {
            TableMethod::Analytic
        } else {
            TableMethod::Fe
        })
    }
}

/// The tables, one per float × torque (floats outer), computed on the calling thread.
fn compute(
    d: &Design,
    method: &str,
    cases: &[Case],
    positions: usize,
    cancel: &dynamics::Cancel,
) -> PyResult<Vec<table::StiffnessTable>> {
    let mut out = Vec::with_capacity(cases.len());
    let fem_err = |what: String| move |e: fem::error::FemError| from_fem_in(e, &what);
    match (&d.design, method) {
        (GDesign::Spur(pair), "analytic") => {
            let bore = d.number("fem", "bore_radius_ratio")?.unwrap_or(0.5);
            for &c in cases {
                if cancel.is_requested() {
                    break;
                }
                let opts = SpurOptions {
                    pinion_bore_ratio: bore,
                    gear_bore_ratio: bore,
                    positions,
                    pinion_torque_n_m: c.torque_n_m,
                    ..SpurOptions::default()
                };
                let m = spur_mesh_stiffness(pair, &opts)
                    .map_err(fem_err(format!("analytic stiffness of {}", d.name)))?;
                let md = TableMeta {
                    float_offset_m: Some(0.0),
                    ..meta(d, method, c, positions)
                };
                out.push(m.to_table(md).map_err(from_fem)?);
            }
        }
        (GDesign::FaceGear(drive), "analytic") => {
            for &c in cases {
                if cancel.is_requested() {
                    break;
                }
                let mut dr = drive.clone();
                dr.misalignment.float_offset_m = c.float_m;
                let opts = FaceGearOptions {
                    positions,
                    pinion_torque_n_m: c.torque_n_m,
                    ..FaceGearOptions::default()
                };
                let m = face_gear_mesh_stiffness(&dr, &opts).map_err(fem_err(format!(
                    "analytic face-gear stiffness of {}, float {:e} m",
                    d.name, c.float_m
                )))?;
                out.push(
                    m.to_table(meta(d, method, c, positions))
                        .map_err(from_fem)?,
                );
            }
        }
        (GDesign::Spur(pair), _) => {
            let mesh = MeshSettings::from_toml_str(&d.text)
                .map_err(fem_err(format!("[fem] of {}", d.name)))?;
            let bodies = fem::fe_bodies::spur_fe_bodies(pair, &mesh, [1, 1])
                .map_err(fem_err(format!("FE compliance of {}", d.name)))?;
            let stats = bodies.stats;
            // The fillets' stress operators once for every table (as `facegear stiffness`).
            let fillets = CycleStress::new(&bodies.pinion, &bodies.gear)
                .map_err(fem_err(format!("root-stress operators of {}", d.name)))?;
            for &c in cases {
                if cancel.is_requested() {
                    break;
                }
                let settings = CycleSettings {
                    positions,
                    pinion_torque_n_m: c.torque_n_m,
                    ..CycleSettings::spur_defaults()
                };
                let res = spur_mesh_cycle_with_progress(
                    pair,
                    &bodies.pinion_flank,
                    &bodies.gear_flank,
                    pair.material.youngs_modulus_pa,
                    pair.material.poisson_ratio,
                    &settings,
                    &|| {},
                )
                .map_err(fem_err(format!("contact cycle of {}", d.name)))?;
                let md = fem::table_meta::fe_spur(
                    &meta(d, method, c, positions),
                    &mesh,
                    &stats,
                    &settings,
                );
                let stresses = fillets
                    .positions(&bodies.pinion, &bodies.gear, &res)
                    .map_err(fem_err(format!("root stresses of {}", d.name)))?;
                let mut table = cycle_table(&res, md).map_err(from_fem)?;
                append_stress_columns(&mut table, &stresses).map_err(from_fem)?;
                out.push(table);
            }
        }
        (GDesign::FaceGear(drive), _) => {
            let mesh = MeshSettings::from_toml_str(&d.text)
                .map_err(fem_err(format!("[fem] of {}", d.name)))?;
            let bodies = fem::fe_bodies::face_gear_fe_bodies(drive, &mesh, 1)
                .map_err(fem_err(format!("FE compliance of {}", d.name)))?;
            let stats = bodies.stats;
            let fillets = CycleStress::new(&bodies.pinion, &bodies.face_gear)
                .map_err(fem_err(format!("root-stress operators of {}", d.name)))?;
            for &c in cases {
                if cancel.is_requested() {
                    break;
                }
                let mut dr = drive.clone();
                dr.misalignment.float_offset_m = c.float_m;
                let settings = CycleSettings {
                    positions,
                    pinion_torque_n_m: c.torque_n_m,
                    ..CycleSettings::face_gear_defaults()
                };
                let res = face_gear_mesh_cycle(
                    &dr,
                    &bodies.pinion_flank,
                    &bodies.face_flank,
                    &settings,
                    &|| {},
                )
                .map_err(fem_err(format!(
                    "FE face-gear contact cycle of {}, float {:e} m",
                    d.name, c.float_m
                )))?;
                let md = fem::table_meta::fe_face_gear(
                    &meta(d, method, c, positions),
                    &mesh,
                    &stats,
                    &settings,
                    c.float_m,
                );
                let base: Vec<fem::cycle::PositionResult> =
                    res.iter().map(|r| r.base.clone()).collect();
                let stresses = fillets
                    .positions(&bodies.pinion, &bodies.face_gear, &base)
                    .map_err(fem_err(format!("root stresses of {}", d.name)))?;
                let mut table = face_cycle_table(&res, md).map_err(from_fem)?;
                append_stress_columns(&mut table, &stresses).map_err(from_fem)?;
                out.push(table);
            }
        }
    }
    Ok(out)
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
    if method != "fe" && method != "analytic" {
        return Err(design_error(
            format!("method = {method:?}: valid \"fe\" or \"analytic\""),
            Some("method".into()),
        ));
    }
    let has_modification = match &design.design {
        GDesign::FaceGear(dr) => {
            !(dr.pinion_modification.is_none() && dr.shaper_modification.is_none())
        }
        GDesign::Spur(p) => !p.pinion_modification.is_none(),
    };
    if has_modification {
        return Err(design_error(
            format!("{}: [modification] is not applied by the Python stiffness() yet (the CLI's `facegear stiffness --method fe` applies it; the analytic models never do); geometry() gives the unloaded TE of the modified flanks; remove the section to compute the nominal stiffness", design.name),
            Some("modification".into()),
        ));
    }
    let positions = match positions {
        Some(p) if p < 2 => {
            return Err(design_error(
                format!("positions = {p}: at least 2 positions per mesh cycle (e.g. 20)"),
                Some("positions".into()),
            ))
        }
        Some(p) => p as usize,
        None => match design.number("fem", "positions")? {
            None => 20,
            Some(p) if p >= 2.0 && p.fract() == 0.0 => p as usize,
            Some(p) => {
                return Err(design_error(
                    format!(
                        "{}: [fem] positions = {p} must be a whole number >= 2",
                        design.name
                    ),
                    Some("fem.positions".into()),
                ))
            }
        },
    };
    let torques = match torques_n_m {
        Some(t) => t,
        None => vec![design.number("operating", "pinion_torque_n_m")?.ok_or_else(|| {
            design_error(
                format!("{}: [operating] pinion_torque_n_m is missing (a positive number is required), or pass torques_n_m", design.name),
                Some("operating.pinion_torque_n_m".into()),
            )
        })?],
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
    let floats = match (&design.design, floats_m) {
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
    let cases: Vec<Case> = floats
        .iter()
        .flat_map(|&float_m| {
            torques.iter().map(move |&torque_n_m| Case {
                float_m,
                torque_n_m,
            })
        })
        .collect();
    let source = format!("stiffness of {} ({method})", design.name);
    let tables = crate::interrupt::run(py, |cancel| {
        compute(design, method, &cases, positions, cancel)
    })?;
    Ok(tables
        .into_iter()
        .map(|table| Table {
            table,
            source: source.clone(),
        })
        .collect())
}
