//! The typed metadata of the FE tables, built in one place for every caller (`facegear
//! stiffness`, `facegear validate`, the Python binding): what the FE method is, its element,
//! body model, mesh sizes, flank patches, contact grid and the definition of k_m. The caller
//! starts from a [`TableMeta`] with what it knows (source, design, positions, the design's
//! modifications) and these functions add what the FE run knows.

use table::{MeshSize, TableMeta, TableMethod};

use crate::cycle::CycleSettings;
use crate::fe_bodies::FeRunStats;
use crate::mesh::settings::MeshSettings;
use crate::solve::FactorStats;

/// The finite element of both bodies.
pub const ELEMENT: &str = "C3D8I (8-node hexahedron, Wilson-Taylor incompatible modes)";

fn size(s: &FactorStats) -> MeshSize {
    MeshSize {
        nodes: s.n_nodes,
        elements: s.n_elements,
        free_dofs: s.n_free_dofs,
    }
}

/// `base` completed for a spur pair's FE cycle at `settings` (float 0: a spur pair has none).
pub fn fe_spur(
    base: &TableMeta,
    mesh: &MeshSettings,
    stats: &FeRunStats,
    settings: &CycleSettings,
) -> TableMeta {
    TableMeta {
        method: TableMethod::Fe,
        method_detail: Some("hex8 incompatible-modes (C3D8I) compliance at flank facet patches, Love half-space near-field correction, exact active-set contact (Conry-Seireg)".into()),
        element: Some(ELEMENT.into()),
        body_model: Some(format!("{:?}", mesh.model).to_lowercase()),
        sector_teeth: Some(mesh.sector_teeth),
        mesh_pinion: Some(size(&stats.pinion)),
        mesh_gear: Some(size(&stats.gear)),
        flank_patches: Some(stats.patches),
        contact_grid: Some(format!(
            "{} profile x {} axial points per pair",
            settings.profile_points, settings.axial_points
        )),
        float_offset_m: Some(0.0),
        pinion_torque_n_m: Some(settings.pinion_torque_n_m),
        k_mesh_definition: Some("T_p / (r_b1^2 * (theta - theta_0)), gear held".into()),
        ..base.clone()
    }
}

/// `base` completed for a face-gear drive's FE cycle at `settings` and float `float_offset_m`.
pub fn fe_face_gear(
    base: &TableMeta,
    mesh: &MeshSettings,
    stats: &FeRunStats,
    settings: &CycleSettings,
    float_offset_m: f64,
) -> TableMeta {
    TableMeta {
        method: TableMethod::Fe,
        method_detail: Some("hex8 incompatible-modes (C3D8I) compliance of the spur pinion (flank facet patches) and the face gear (the body of `body_model`, flank facets), Love half-space near-field correction, exact active-set contact (Conry-Seireg), gaps from the geometry's gap_m".into()),
        element: Some(ELEMENT.into()),
        body_model: Some(crate::fe_bodies::face_gear_body_model(mesh)),
        mesh_pinion: Some(size(&stats.pinion)),
        mesh_gear: Some(size(&stats.gear)),
        flank_patches: Some(stats.patches),
        contact_grid: Some(format!(
            "{} profile points x axial strips every face/{} (following the contact)",
            settings.profile_points, settings.axial_points
        )),
        float_offset_m: Some(float_offset_m),
        pinion_torque_n_m: Some(settings.pinion_torque_n_m),
        k_mesh_definition: Some("T_p / (r_b1^2 * (theta - theta_0)), face gear held".into()),
        ..base.clone()
    }
}
