//! Analytic mesh stiffness in milliseconds, beside the FE: the potential-energy method for spur
//! pairs, and face gears sliced along their face width into pinion–rack pairs.
//!
//! | item | what |
//! |---|---|
//! | [`tooth_beam`] | bending, shear, compression of a tooth (non-uniform cantilever), Hertz (Yang & Lin), fillet foundation (Sainsot et al.) |
//! | [`spur::spur_mesh_stiffness`] | k_m(φ) of a spur pair over one mesh cycle |
//! | [`face_gear::face_gear_mesh_stiffness`] | k_m(φ) of a face-gear drive, sliced into pinion–rack pairs on the geometry's gap field |
//! | [`slice_springs`] | the slices' piecewise-linear springs, their exact approach and the gap minimiser |
//!
//! # Conventions
//!
//! SI units. k_m is the normal contact force over the normal approach of the flanks (along the
//! line of action), as in `docs/dynamics-model.md`; a table is written with
//! [`table::StiffnessTable`].
//!
//! # References
//!
//! - Yang, D. C. H., Lin, J. Y., ASME J. Mech. Trans. Autom. Des. 109 (1987) 189–196.
//! - Tian, X., "Dynamic simulation for system response of gearbox including localized gear
//!   faults", M.Sc. thesis, University of Alberta, 2004.
//! - Sainsot, P., Velex, P., Duverger, O., ASME J. Mech. Des. 126 (2004) 748–752.
//! - Ma, H., Song, R., Pang, X., Wen, B., Eng. Fail. Anal. 44 (2014) 179–194.

pub mod face_gear;
pub mod slice_springs;
pub mod spur;
pub mod tooth_beam;

pub use face_gear::{face_gear_mesh_stiffness, FaceGearOptions, FaceMeshStiffness};
pub use spur::{spur_mesh_stiffness, SpurMeshModel, SpurMeshStiffness, SpurOptions};

use crate::error::FemError;
use table::{columns, ColumnUnit, StiffnessTable, TableMeta, TableMethod};

impl SpurMeshStiffness {
    /// The stiffness table of this cycle (spec format) with `meta` completed by the method's
    /// own fields (method, contact ratio, mean and pitch-point pair stiffness, phase origin, the
    /// columns' units), and the extra columns `pairs_in_contact`, `load_share_pair_1..3`,
    /// `max_contact_pressure_pa`.
    ///
    /// # Errors
    /// [`FemError::Table`] if the table does not validate (it does for any model built
    /// by [`spur_mesh_stiffness`]).
    pub fn to_table(&self, mut meta: TableMeta) -> Result<StiffnessTable, FemError> {
        meta.method = TableMethod::Analytic;
        meta.method_detail =
            Some("potential energy (Yang & Lin 1987, Tian 2004, Sainsot et al. 2004)".into());
        meta.contact_ratio = Some(self.contact_ratio);
        meta.mean_k_mesh_n_per_m = Some(self.mean_n_per_m);
        meta.pitch_point_pair_stiffness_n_per_m = Some(self.pitch_point_pair_stiffness_n_per_m);
        meta.phase_origin = Some(
            "a new pair enters contact at the gear tip (start of the double-contact zone)".into(),
        );
        if meta.units.is_empty() {
            meta.units = vec![
                ColumnUnit::of(columns::MESH_PHASE),
                ColumnUnit::of(columns::K_MESH),
                ColumnUnit::of(columns::PAIRS_IN_CONTACT),
                ColumnUnit {
                    column: format!("{}_pair_*", columns::LOAD_SHARE_PREFIX),
                    unit: "1".into(),
                    note: None,
                },
                ColumnUnit::of(columns::MAX_CONTACT_PRESSURE),
            ];
        }
        let share = |j: usize| self.load_share.iter().map(|s| s[j]).collect::<Vec<f64>>();
        let extra = vec![
            (
                "pairs_in_contact".to_string(),
                self.pairs_in_contact
                    .iter()
                    .map(|&n| f64::from(n))
                    .collect(),
            ),
            ("load_share_pair_1".to_string(), share(0)),
            ("load_share_pair_2".to_string(), share(1)),
            ("load_share_pair_3".to_string(), share(2)),
            (
                "max_contact_pressure_pa".to_string(),
                self.max_contact_pressure_pa.clone(),
            ),
        ];
        Ok(StiffnessTable::new(
            meta,
            self.mesh_phase.clone(),
            self.k_mesh_n_per_m.clone(),
            None,
            extra,
        )?)
    }
}
