//! `facegear.geometry(design)`: the design limits, the unloaded TCA and the tooth surfaces,
//! through the library calls `facegear geometry` makes (its report.json plus the per-position
//! results), the surfaces as NumPy arrays instead of files.

use ::geometry::{Design as GDesign, Flank, Misalignment, ToothSide, ToothSurface};
use numpy::{PyArray1, PyArray3, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::json;

use crate::design::Design;
use crate::error::{from_geometry, FacegearError};

/// A surface as a dict of arrays shaped (rows, cols, …).
fn surface<'py>(py: Python<'py>, s: &ToothSurface) -> PyResult<Bound<'py, PyDict>> {
    let (r, c) = (s.rows, s.cols);
    let grid = |v: Vec<f64>, k: usize| -> PyResult<Bound<'py, PyArray3<f64>>> {
        PyArray1::from_vec(py, v)
            .reshape([r, c, k])
            .map_err(|e| FacegearError::new_err(format!("surface {}: {e}", s.name)))
    };
    let d = PyDict::new(py);
    d.set_item("name", &s.name)?;
    d.set_item("frame", &s.frame)?;
    d.set_item(
        "points_m",
        grid(s.points_m.iter().flatten().copied().collect(), 3)?,
    )?;
    d.set_item(
        "normals",
        grid(s.normals.iter().flatten().copied().collect(), 3)?,
    )?;
    d.set_item(
        "params",
        grid(s.params.iter().flatten().copied().collect(), 2)?,
    )?;
    d.set_item("param_names", s.param_names.to_vec())?;
    let codes: Vec<u8> = s.regions.iter().map(|g| g.code()).collect();
    d.set_item(
        "region_code",
        PyArray1::from_vec(py, codes)
            .reshape([r, c])
            .map_err(|e| FacegearError::new_err(e.to_string()))?,
    )?;
    let right: Vec<bool> = s.sides.iter().map(|&x| x == ToothSide::Right).collect();
    d.set_item(
        "right_side",
        PyArray1::from_vec(py, right)
            .reshape([r, c])
            .map_err(|e| FacegearError::new_err(e.to_string()))?,
    )?;
    Ok(d)
}

/// The report (a dict, SI units) and the tooth surfaces of `design`, as `facegear geometry`.
///
/// Returns `{"report": {...}, "surfaces": {"face_gear_tooth" | "gear_tooth", "pinion_tooth":
/// {"points_m": (rows, cols, 3), "normals": (rows, cols, 3) unit, out of the material,
/// "params": (rows, cols, 2), "param_names", "region_code": (rows, cols), "right_side",
/// "frame", "name"}}}`. The report of a face-gear drive holds the limits, the contact ratio,
/// the TCA of the drive, coast and standard (aligned) drive flanks position by position, the
/// contact path and the unloaded TE of the modified flanks; a spur pair's its radii, centre
/// distance, contact ratio and unloaded TE.
#[pyfunction]
#[pyo3(signature = (design, *, rows = 21, points_per_segment = 16, positions = 32, cycles = 2))]
pub fn geometry<'py>(
    py: Python<'py>,
    design: &Design,
    rows: usize,
    points_per_segment: usize,
    positions: usize,
    cycles: usize,
) -> PyResult<Bound<'py, PyDict>> {
    let name = design.name.clone();
    let computed = crate::interrupt::run(py, |_cancel| match design.design() {
        GDesign::FaceGear(d) => {
            let limits = d.limits().map_err(from_geometry)?;
            let face = d
                .modified_face_tooth_surface(rows, points_per_segment)
                .map_err(from_geometry)?;
            let pin = d
                .modified_pinion_tooth_surface(rows, points_per_segment)
                .map_err(from_geometry)?;
            let path_points = 41;
            let drive = d
                .tca(
                    Flank::Drive.face_gear_side(),
                    positions,
                    cycles,
                    path_points,
                )
                .map_err(from_geometry)?;
            let coast = d
                .tca(
                    Flank::Coast.face_gear_side(),
                    positions,
                    cycles,
                    path_points,
                )
                .map_err(from_geometry)?;
            let mut standard = d.clone();
            standard.misalignment = Misalignment::default();
            let std_drive = standard
                .tca(
                    Flank::Drive.face_gear_side(),
                    positions,
                    cycles,
                    path_points,
                )
                .map_err(from_geometry)?;
            let drive_mod = d
                .unloaded_te(Flank::Drive.face_gear_side(), positions, cycles)
                .map_err(from_geometry)?;
            let coast_mod = d
                .unloaded_te(Flank::Coast.face_gear_side(), positions, cycles)
                .map_err(from_geometry)?;
            let report = json!({
                "kind": "face_gear",
                "config": name,
                "frame": ::geometry::face_gear::FACE_GEAR_FRAME,
                "units": "SI: metres, radians",
                "drive_flank_note": "drive = right flanks (y > 0 side of each tooth), closed by a pinion turning -phi1 about x_f: the flanks the FE loads (geometry::Flank); coast = left flanks",
                "inner_radius_limit_m": limits.inner_radius_limit_m,
                "outer_radius_limit_m": limits.outer_radius_limit_m,
                "limits": limits,
                "inner_radius_m": d.face_gear.inner_radius_m,
                "outer_radius_m": d.face_gear.outer_radius_m,
                "face_pitch_radius_m": d.face_pitch_radius_m(),
                "pinion_pitch_radius_m": d.pinion.pitch_radius_m(),
                "shaper_pitch_radius_m": d.shaper.pitch_radius_m(),
                "top_land_z_m": d.top_land_z_m(),
                "root_z_m": d.root_z_m(),
                "contact_ratio": drive.contact_ratio,
                "unloaded_te_amplitude_rad": drive.unloaded_te_amplitude_rad.max(coast.unloaded_te_amplitude_rad),
                "contact_path": drive.path_summary,
                "misalignment": d.misalignment,
                "drive": drive,
                "coast": coast,
                "standard_drive": std_drive,
                "unloaded_te_modified_flanks": {
                    "pinion_modification": d.pinion_modification,
                    "shaper_modification": d.shaper_modification,
                    "drive": drive_mod,
                    "coast": coast_mod,
                },
            });
            Ok((
                report,
                vec![("face_gear_tooth", face), ("pinion_tooth", pin)],
            ))
        }
        GDesign::Spur(p) => {
            let ps = p
                .modified_pinion_tooth_surface(rows, points_per_segment)
                .map_err(from_geometry)?;
            let gs = p
                .gear
                .tooth_surface(rows, points_per_segment)
                .map_err(from_geometry)?;
            let unloaded = p.unloaded_te(positions, cycles).map_err(from_geometry)?;
            let g = |s: &::geometry::SpurGearDesign| {
                json!({
                    "teeth": s.teeth,
                    "pitch_radius_m": s.pitch_radius_m(),
                    "base_radius_m": s.base_radius_m(),
                    "tip_radius_m": s.tip_radius_m(),
                    "root_radius_m": s.root_radius_m(),
                    "form_radius_m": s.form_radius_m(),
                    "base_pitch_m": s.base_pitch_m(),
                })
            };
            let report = json!({
                "kind": "spur",
                "config": name,
                "frame": "pair frame: pinion centre at the origin, gear centre at (0, a, 0), z along both axes",
                "units": "SI: metres, radians",
                "centre_distance_m": p.centre_distance_m().map_err(from_geometry)?,
                "working_pressure_angle_rad": p.working_pressure_angle_rad().map_err(from_geometry)?,
                "contact_ratio": p.contact_ratio().map_err(from_geometry)?,
                "pinion": g(&p.pinion),
                "gear": g(&p.gear),
                "unloaded_te_modified_flanks": {
                    "pinion_modification": p.pinion_modification,
                    "drive": unloaded,
                },
            });
            Ok((report, vec![("pinion_tooth", ps), ("gear_tooth", gs)]))
        }
    })?;
    let (report, surfaces) = computed;
    let out = PyDict::new(py);
    let text = serde_json::to_string(&report)
        .map_err(|e| FacegearError::new_err(format!("cannot convert the report: {e}")))?;
    out.set_item("report", py.import("json")?.call_method1("loads", (text,))?)?;
    let s = PyDict::new(py);
    for (k, surf) in &surfaces {
        s.set_item(*k, surface(py, surf)?)?;
    }
    out.set_item("surfaces", s)?;
    Ok(out)
}
