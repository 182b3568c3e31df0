//! The stiffness job: a typed request (design, mesh, positions, floats, torques, method) → the
//! stiffness tables and what goes beside them, in memory. `facegear stiffness`, `facegear
//! validate --method fe` and the end-to-end tests call it; the caller writes the files.
//!
//! `--method fe`: the FE bodies of both members are meshed, factorized and their flank
//! compliance computed once ([`crate::fe_bodies`]); the bodies are linear-elastic and do not
//! depend on the float or the load, so every (float, torque) case is a contact cycle
//! ([`crate::cycle`]) on that one compliance, then the root stresses ([`crate::stress::cycle`])
//! and the table ([`crate::cycle::table`], metadata by [`crate::table_meta`]). Several torques
//! give the loaded TE over load ([`crate::loaded_te`]), its peak-to-peak refined between the
//! positions on the same compliance ([`crate::job::lte_summary`]). `analytic`: the potential-energy model
//! of [`crate::reference::analytic`] per float.
//!
//! ```text
//! cases = floats × torques        (a spur pair: its one float 0 × torques)
//! wall_time_s of case c = time from the start of the job to the end of case c's stresses
//! ```

use std::time::Instant;

use geometry::{Design, FaceGearDrive, SpurPair};
use table::{DesignSummary, StiffnessTable, TableMeta, TableMethod};

use crate::cycle::face_gear::{face_gear_mesh_cycle, FacePositionResult};
use crate::cycle::spur::spur_mesh_cycle_with_progress;
use crate::cycle::table::{cycle_table, face_cycle_table};
use crate::cycle::CycleSettings;
use crate::cycle::PositionResult;
use crate::error::FemError;
use crate::fe_bodies::{
    face_gear_fe_bodies_observed, spur_fe_bodies_observed, FaceGearFeBodies, FeBody, FeRunStats,
    SpurFeBodies,
};
use crate::job::lte_summary::lte_summary_row;
use crate::loaded_te::LteSummaryRow;
use crate::lte_extrema::ExtremaSettings;
use crate::mesh::settings::MeshSettings;
use crate::progress::{Observer, Stage, StageCounter};
use crate::reference::analytic::{
    face_gear_mesh_stiffness, spur_mesh_stiffness, FaceGearOptions, SpurOptions,
};
use crate::reference::iso6336::{Iso6336Pair, Iso6336Stiffness};
use crate::stress::cycle::{append_stress_columns, CycleStress, PositionStress};

/// How the stiffness is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StiffnessMethod {
    /// FE compliance of both bodies + exact contact at every position.
    Fe,
    /// The potential-energy tooth model ([`crate::reference::analytic`]).
    Analytic,
}

/// What the stiffness job computes.
#[derive(Debug, Clone)]
pub struct StiffnessRequest {
    /// The validated design.
    pub design: Design,
    /// The FE mesh settings (`[fem]`; the analytic method reads its bore radius ratio).
    pub mesh: MeshSettings,
    /// Positions over one mesh cycle (≥ 2).
    pub positions: usize,
    /// Pinion floats \[m\] of a face-gear drive, one case each; empty: the design's own float
    /// (a spur pair takes none).
    pub floats_m: Vec<f64>,
    /// Pinion torques \[N·m\], one case each (≥ 1; several only with [`StiffnessMethod::Fe`]).
    pub torques_n_m: Vec<f64>,
    /// The method.
    pub method: StiffnessMethod,
    /// The metadata the caller knows (source, tool version, design file); the job adds the
    /// design summary, the torque, the positions, the modification rows and what the method
    /// knows.
    pub meta: TableMeta,
    /// Keep the factorized FE bodies in the run (for the VTK fields of a solved position).
    pub keep_bodies: bool,
    /// The refinement of each torque's peak-to-peak loaded TE between the positions, when
    /// several torques are run ([`crate::job::lte_summary`]; `max_levels` 0: the sampled
    /// peak-to-peak alone, no extra solves).
    pub lte_peak_to_peak: ExtremaSettings,
}

/// One (float, torque) case of the job.
#[derive(Debug, Clone)]
pub struct StiffnessCase {
    /// The pinion float \[m\] (0 for a spur pair).
    pub float_offset_m: f64,
    /// The pinion torque \[N·m\].
    pub torque_n_m: f64,
    /// The stiffness table.
    pub table: StiffnessTable,
    /// The solved positions (FE; empty for the analytic method).
    pub positions: Vec<PositionResult>,
    /// The face-gear positions with their load centres (FE face gears; empty otherwise).
    pub face_positions: Vec<FacePositionResult>,
    /// The root stresses at every position (FE; empty otherwise).
    pub stresses: Vec<PositionStress>,
    /// Wall time of the root stresses \[s\].
    pub stress_s: f64,
    /// The analytic spur pair's pitch-point single-pair stiffness \[N/m\].
    pub pitch_point_pair_n_per_m: Option<f64>,
}

/// The factorized FE bodies of a run.
#[derive(Debug, Clone)]
pub enum FeBodies {
    /// Both spur bodies.
    Spur(SpurFeBodies),
    /// The pinion and the face gear.
    FaceGear(FaceGearFeBodies),
}

/// What the stiffness job returns.
#[derive(Debug, Clone)]
pub struct StiffnessRun {
    /// The cases, floats outer, torques inner.
    pub cases: Vec<StiffnessCase>,
    /// FE sizes and the compliance time (FE).
    pub stats: Option<FeRunStats>,
    /// The bodies, when asked for ([`StiffnessRequest::keep_bodies`]).
    pub bodies: Option<FeBodies>,
    /// The loaded TE over load, one row per torque, when more than one torque was run, each
    /// with its peak-to-peak refined between the positions ([`crate::job::lte_summary`]).
    pub lte: Vec<LteSummaryRow>,
    /// The refinement's settings of `lte` (the request's).
    pub lte_peak_to_peak: ExtremaSettings,
    /// ISO 6336-1 Method B of a spur pair.
    pub iso: Option<Iso6336Stiffness>,
    /// Wall time of the whole job \[s\].
    pub total_s: f64,
}

/// The metadata rows that state a design's tooth modifications and manufacturing errors (none
/// for nominal flanks, so their tables stay as they were).
pub fn modification_metadata(design: &Design) -> Vec<(String, String)> {
    let (pinion, shaper) = match design {
        Design::Spur(p) => (p.pinion_modification, None),
        Design::FaceGear(d) => (d.pinion_modification, Some(d.shaper_modification)),
    };
    let mut rows = Vec::new();
    if !pinion.is_none() {
        rows.push(("modification_pinion".to_string(), format!("{pinion:?}")));
    }
    if let Some(s) = shaper.filter(|s| !s.is_none()) {
        rows.push(("modification_shaper".to_string(), format!("{s:?}")));
    }
    if !rows.is_empty() {
        rows.push(("modification_units".to_string(), "removal along the flank normal in m, rolls in rad, from [modification.*] (geometry::modification); the initial gaps of the FE contact include it".to_string()));
    }
    let errors = match design {
        Design::Spur(p) => &p.errors,
        Design::FaceGear(d) => &d.errors,
    };
    if !errors.is_none() {
        if let Some(s) = &errors.iso_sample {
            rows.push((
                "errors_iso_1328".to_string(),
                format!(
                    "ISO 1328-1:2013 class {} sample, seed {}: f_pT pinion {:e} m, gear {:e} m (reference circle)",
                    s.class, s.seed, s.pinion_tolerance_m, s.gear_tolerance_m
                ),
            ));
        }
        let f = |v: &[f64]| {
            v.iter()
                .map(|x| format!("{x:e}"))
                .collect::<Vec<_>>()
                .join(" ")
        };
        for (name, m) in [("pinion", &errors.pinion), ("gear", &errors.gear)] {
            if !m.pitch_deviations_m.is_empty() {
                rows.push((
                    format!("errors_{name}_pitch_deviations_m"),
                    f(&m.pitch_deviations_m),
                ));
            }
            if m.runout_m != 0.0 {
                rows.push((
                    format!("errors_{name}_runout"),
                    format!("{:e} m at phase {} rad", m.runout_m, m.runout_phase_rad),
                ));
            }
        }
        rows.push(("errors_units".to_string(), "single pitch deviations along the line of action in m (tooth 0, 1, …), runout eccentricity in m and phase in rad, from [errors] (geometry::errors); each tooth pair's FE gaps are taken with the members turned by the rotation its errors imply, over one pinion revolution (metadata cycles)".to_string()));
    }
    rows
}

/// Runs the stiffness job, telling `observer` the progress of each stage.
///
/// # Errors
/// [`FemError::InvalidSetting`] for no torque, several torques with the analytic method or
/// with 6 positions or fewer, a peak-to-peak refinement setting out of range, or floats for a
/// spur pair; the FE, contact, stress and analytic errors of each case; [`FemError::Stopped`]
/// when the observer asks to stop ([`Observer::stop_requested`], asked before each case).
pub fn run_stiffness(
    request: &StiffnessRequest,
    observer: &dyn Observer,
) -> Result<StiffnessRun, FemError> {
    let t0 = Instant::now();
    let torques = &request.torques_n_m;
    if torques.is_empty() {
        return Err(FemError::InvalidSetting {
            key: "pinion torques",
            value: 0.0,
            valid: "at least one torque",
        });
    }
    if torques.len() > 1 && request.method == StiffnessMethod::Analytic {
        return Err(FemError::InvalidSetting {
            key: "pinion torques",
            value: torques.len() as f64,
            valid: "one torque with the analytic method (it has no compliance to reuse)",
        });
    }
    check_loaded_te_positions(request.method, request.positions, torques.len())?;
    // Checked before any work whether or not several torques use it, so a bad value is an
    // error, not an ignored input.
    request.lte_peak_to_peak.check()?;
    let mut meta = request.meta.clone();
    meta.method = match request.method {
        StiffnessMethod::Fe => TableMethod::Fe,
        StiffnessMethod::Analytic => TableMethod::Analytic,
    };
    meta.design = Some(DesignSummary::of_design(&request.design));
    meta.pinion_torque_n_m = Some(torques[0]);
    meta.positions = Some(request.positions);
    meta.extras = modification_metadata(&request.design);
    let mut run = match (&request.design, request.method) {
        (Design::Spur(pair), method) => {
            if !request.floats_m.is_empty() {
                return Err(FemError::InvalidSetting {
                    key: "pinion floats",
                    value: request.floats_m.len() as f64,
                    valid: "none for a spur pair (it has no pinion float)",
                });
            }
            match method {
                StiffnessMethod::Fe => run_fe(request, &meta, t0, observer)?,
                StiffnessMethod::Analytic => spur_analytic(pair, request, meta)?,
            }
        }
        (Design::FaceGear(_), StiffnessMethod::Fe) => run_fe(request, &meta, t0, observer)?,
        (Design::FaceGear(drive), StiffnessMethod::Analytic) => {
            face_gear_analytic(drive, request, &meta, observer)?
        }
    };
    run.total_s = t0.elapsed().as_secs_f64();
    Ok(run)
}

/// The floats of a face-gear request: the given ones, else the design's.
fn floats_of(drive: &FaceGearDrive, request: &StiffnessRequest) -> Vec<f64> {
    if request.floats_m.is_empty() {
        vec![drive.misalignment.float_offset_m]
    } else {
        request.floats_m.clone()
    }
}

/// The loaded TE over several FE torques resolves the first [`crate::loaded_te::HARMONICS`]
/// mesh harmonics (Nyquist: more than 2·HARMONICS positions per mesh cycle): checked by the job
/// and by its callers before any work (the CLI before it makes its output folder).
///
/// # Errors
/// [`FemError::InvalidSetting`] for `positions` ≤ 6 with several torques and the FE method.
pub fn check_loaded_te_positions(
    method: StiffnessMethod,
    positions: usize,
    torques: usize,
) -> Result<(), FemError> {
    const _: () = assert!(
        crate::loaded_te::HARMONICS == 3,
        "the refusal below says 6 positions"
    );
    if torques > 1 && method == StiffnessMethod::Fe && positions <= 2 * crate::loaded_te::HARMONICS
    {
        return Err(FemError::InvalidSetting {
            key: "positions",
            value: positions as f64,
            valid: ">= 7 positions per mesh cycle with several torques (more than 6: the loaded-TE summary resolves 3 mesh harmonics; e.g. 8)",
        });
    }
    Ok(())
}

/// [`FemError::Stopped`] before the case (`float_m`, `torque`) when the observer asks to stop.
fn stop_point(observer: &dyn Observer, float_m: f64, torque: f64) -> Result<(), FemError> {
    if observer.stop_requested() {
        return Err(FemError::Stopped {
            before: format!("float {float_m:e} m, torque {torque} N·m"),
        });
    }
    Ok(())
}

/// The wall time of a case for the table, rounded to 10 ms.
fn rounded_wall_s(t0: Instant) -> f64 {
    (t0.elapsed().as_secs_f64() * 100.0).round() / 100.0
}

impl FeBodies {
    /// Both members' bodies: the pinion and the gear (or face gear).
    fn members(&self) -> (&FeBody, &FeBody) {
        match self {
            FeBodies::Spur(b) => (&b.pinion, &b.gear),
            FeBodies::FaceGear(b) => (&b.pinion, &b.face_gear),
        }
    }

    fn stats(&self) -> FeRunStats {
        match self {
            FeBodies::Spur(b) => b.stats,
            FeBodies::FaceGear(b) => b.stats,
        }
    }
}

/// The FE job of either design: the bodies and their compliance once, the fillets' stress
/// operators once, then per (float, torque) case the contact cycle, the root stresses, the
/// table and, over several torques, the loaded TE.
fn run_fe(
    request: &StiffnessRequest,
    meta: &TableMeta,
    t0: Instant,
    observer: &dyn Observer,
) -> Result<StiffnessRun, FemError> {
    let mesh = request.mesh;
    let (bodies, floats, iso) = match &request.design {
        Design::Spur(pair) => (
            FeBodies::Spur(spur_fe_bodies_observed(pair, &mesh, [1, 1], observer)?),
            vec![0.0],
            Some(Iso6336Pair::from_spur_pair(pair)?.stiffness()?),
        ),
        Design::FaceGear(drive) => (
            FeBodies::FaceGear(face_gear_fe_bodies_observed(drive, &mesh, 1, observer)?),
            floats_of(drive, request),
            None,
        ),
    };
    let stats = bodies.stats();
    let (pinion, gear) = bodies.members();
    // The fillets' stress-recovery operators, once for every float and torque (crate::stress).
    let fillets = CycleStress::new(pinion, gear)?;
    let several = request.torques_n_m.len() > 1;
    let mut cases = Vec::with_capacity(floats.len() * request.torques_n_m.len());
    let mut lte = Vec::new();
    for &float_m in &floats {
        for &torque in &request.torques_n_m {
            stop_point(observer, float_m, torque)?;
            let (positions, face_positions, meta_case) =
                fe_cycle(&bodies, request, meta, float_m, torque, observer)?;
            let ts = Instant::now();
            let stresses = fillets.positions(pinion, gear, &positions)?;
            let stress_s = ts.elapsed().as_secs_f64();
            let meta_case = TableMeta {
                wall_time_s: Some(rounded_wall_s(t0)),
                ..meta_case
            };
            let mut table = if face_positions.is_empty() {
                cycle_table(&positions, meta_case)?
            } else {
                face_cycle_table(&face_positions, meta_case)?
            };
            append_stress_columns(&mut table, &stresses)?;
            if several {
                lte.push(lte_summary_row(
                    &bodies,
                    &request.design,
                    float_m,
                    torque,
                    request.positions,
                    &positions,
                    &request.lte_peak_to_peak,
                )?);
            }
            cases.push(StiffnessCase {
                float_offset_m: float_m,
                torque_n_m: torque,
                table,
                positions,
                face_positions,
                stresses,
                stress_s,
                pitch_point_pair_n_per_m: None,
            });
        }
    }
    Ok(StiffnessRun {
        cases,
        stats: Some(stats),
        bodies: request.keep_bodies.then_some(bodies),
        lte,
        lte_peak_to_peak: request.lte_peak_to_peak,
        iso,
        total_s: 0.0,
    })
}

/// One contact cycle on the bodies' compliance at `float_m` and `torque`: the positions (and the
/// face gear's, with their load centres) and the case's table metadata (without its wall time).
fn fe_cycle(
    bodies: &FeBodies,
    request: &StiffnessRequest,
    meta: &TableMeta,
    float_m: f64,
    torque: f64,
    observer: &dyn Observer,
) -> Result<(Vec<PositionResult>, Vec<FacePositionResult>, TableMeta), FemError> {
    let mesh = request.mesh;
    match (bodies, &request.design) {
        (FeBodies::Spur(b), Design::Spur(pair)) => {
            let settings = CycleSettings {
                positions: request.positions,
                pinion_torque_n_m: torque,
                ..CycleSettings::spur_defaults()
            };
            let count = (request.positions * pair.errors.table_cycles()) as u64;
            let stage = StageCounter::new(observer, Stage::Positions, count);
            let tick = || stage.advance(1);
            let res = spur_mesh_cycle_with_progress(
                pair,
                &b.pinion_flank,
                &b.gear_flank,
                pair.material.youngs_modulus_pa,
                pair.material.poisson_ratio,
                &settings,
                &tick,
            )?;
            let meta = crate::table_meta::fe_spur(meta, &mesh, &b.stats, &settings);
            Ok((res, Vec::new(), meta))
        }
        (FeBodies::FaceGear(b), Design::FaceGear(drive)) => {
            let settings = CycleSettings {
                positions: request.positions,
                pinion_torque_n_m: torque,
                ..CycleSettings::face_gear_defaults()
            };
            let mut d = drive.clone();
            d.misalignment.float_offset_m = float_m;
            let count = (request.positions * d.errors.table_cycles()) as u64;
            let stage = StageCounter::new(observer, Stage::Positions, count);
            let tick = || stage.advance(1);
            let res = face_gear_mesh_cycle(&d, &b.pinion_flank, &b.face_flank, &settings, &tick)?;
            let base: Vec<PositionResult> = res.iter().map(|r| r.base.clone()).collect();
            let meta = crate::table_meta::fe_face_gear(meta, &mesh, &b.stats, &settings, float_m);
            Ok((base, res, meta))
        }
        _ => Err(FemError::InvalidSetting {
            key: "FE bodies",
            value: 0.0,
            valid: "the bodies of the request's design",
        }),
    }
}

fn spur_analytic(
    pair: &SpurPair,
    request: &StiffnessRequest,
    mut meta: TableMeta,
) -> Result<StiffnessRun, FemError> {
    let torque = request.torques_n_m[0];
    let bore = request.mesh.bore_radius_ratio;
    let opts = SpurOptions {
        pinion_bore_ratio: bore,
        gear_bore_ratio: bore,
        positions: request.positions,
        pinion_torque_n_m: torque,
        ..SpurOptions::default()
    };
    let m = spur_mesh_stiffness(pair, &opts)?;
    meta.float_offset_m = Some(0.0);
    let table = m.to_table(meta)?;
    let iso = Iso6336Pair::from_spur_pair(pair)?.stiffness()?;
    Ok(StiffnessRun {
        cases: vec![StiffnessCase {
            float_offset_m: 0.0,
            torque_n_m: torque,
            table,
            positions: Vec::new(),
            face_positions: Vec::new(),
            stresses: Vec::new(),
            stress_s: 0.0,
            pitch_point_pair_n_per_m: Some(m.pitch_point_pair_stiffness_n_per_m),
        }],
        stats: None,
        bodies: None,
        lte: Vec::new(),
        lte_peak_to_peak: ExtremaSettings::default(),
        iso: Some(iso),
        total_s: 0.0,
    })
}

fn face_gear_analytic(
    drive: &FaceGearDrive,
    request: &StiffnessRequest,
    meta: &TableMeta,
    observer: &dyn Observer,
) -> Result<StiffnessRun, FemError> {
    let torque = request.torques_n_m[0];
    let mut cases = Vec::new();
    for float_m in floats_of(drive, request) {
        stop_point(observer, float_m, torque)?;
        let mut d = drive.clone();
        d.misalignment.float_offset_m = float_m;
        let opts = FaceGearOptions {
            positions: request.positions,
            pinion_torque_n_m: torque,
            ..FaceGearOptions::default()
        };
        let m = face_gear_mesh_stiffness(&d, &opts)?;
        cases.push(StiffnessCase {
            float_offset_m: float_m,
            torque_n_m: torque,
            table: m.to_table(meta.clone())?,
            positions: Vec::new(),
            face_positions: Vec::new(),
            stresses: Vec::new(),
            stress_s: 0.0,
            pitch_point_pair_n_per_m: None,
        });
    }
    Ok(StiffnessRun {
        cases,
        stats: None,
        bodies: None,
        lte: Vec::new(),
        lte_peak_to_peak: ExtremaSettings::default(),
        iso: None,
        total_s: 0.0,
    })
}
