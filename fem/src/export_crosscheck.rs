//! The CalculiX cross-check of the contact model as a job (a spur pair, or a face-gear drive:
//! [`face_crosscheck_reference`], whose contact mesh [`face_contact_mesh`] describes): facegear's own FE cycle on a
//! mesh refined for CalculiX's contact, then one contact deck per position
//! ([`crate::export_contact`]) placed where that cycle placed the bodies.
//!
//! # The contact mesh
//!
//! CalculiX meets the flanks as the facets of the mesh: chords of the involute, inside the
//! material by the sagitta s = h²/(8ρ) of an element of length h on a flank of curvature radius
//! ρ. At the pitch point of the spur validation case (ρ = r·sin α: ρ₁ = 17.1 mm, ρ₂ = 27.4 mm)
//! its 10 flank elements (h ≈ 0.77 mm on the gear's 7.7 mm involute) leave s₁ + s₂ ≈ 7 µm, a quarter of the loaded approach
//! (≈ 28 µm at 500 N·m on the whole bodies), and one element across the 0.5 mm Hertz band
//! (2b, b = √(4·w·R*/(π·E*)) at w = 530 N/mm). facegear's influence
//! coefficients do not see the facets (the gaps are in closed form and the near field is
//! analytic), so only the CalculiX side needs more. The cross-check raises the fine teeth's
//! `flank_elements` until the profile element is at most `flank_element_m` (0.2 mm by default:
//! s₁ + s₂ ≈ 0.5 µm, under 2 % of the approach, and two to three elements across the contact
//! band) and runs *both* codes on that mesh, so the bodies are the same and only the contact
//! model differs.
//!
//! ```text
//! L_flank = r_b·(t_a² − t_f²)/2            involute arc length, form roll t_f to tip roll t_a
//! flank_elements = max(config, ⌈max(L_flank,1, L_flank,2)/h_max⌉)
//! ```

use crate::cycle::face_gear::{face_gear_mesh_cycle, FacePositionResult};
use crate::cycle::spur::spur_mesh_cycle_with_progress;
use crate::cycle::CycleSettings;
use crate::cycle::PositionResult;
use crate::error::FemError;
use crate::export_contact::{spur_contact_deck, ContactDeck, ContactDeckSettings, ContactPosition};
use crate::export_contact_face_gear::{face_gear_contact_deck, loaded_sense, FacePlacement};
use crate::fe_bodies::{face_gear_fe_bodies, spur_fe_bodies};
use crate::material::Material;
use crate::mesh::settings::MeshSettings;
use geometry::{FaceGearDrive, SpurGearDesign, SpurPair};

/// The involute's arc length from the form point to the tip \[m\].
pub fn flank_length_m(g: &SpurGearDesign) -> f64 {
    let (tf, ta) = (g.form_roll_rad(), g.tip_roll_rad());
    g.base_radius_m() * (ta * ta - tf * tf) / 2.0
}

/// `mesh` with `flank_elements` raised so that no flank element of either body is longer than
/// `flank_element_m` (see the module doc); the other counts unchanged.
///
/// # Errors
/// [`FemError::InvalidSetting`] for a non-positive or non-finite element size.
pub fn contact_mesh(
    pair: &SpurPair,
    mesh: &MeshSettings,
    flank_element_m: f64,
) -> Result<MeshSettings, FemError> {
    if !(flank_element_m.is_finite() && flank_element_m > 0.0) {
        return Err(FemError::InvalidSetting {
            key: "--flank-element-mm",
            value: flank_element_m * 1e3,
            valid: "> 0 (mm)",
        });
    }
    let longest = flank_length_m(&pair.pinion).max(flank_length_m(&pair.gear));
    let n = (longest / flank_element_m).ceil() as usize;
    let out = MeshSettings {
        flank_elements: mesh.flank_elements.max(n),
        ..*mesh
    };
    out.validate()?;
    Ok(out)
}

/// facegear's side of the cross-check: the refined mesh and its cycle.
#[derive(Debug, Clone)]
pub struct SpurCrosscheck {
    /// The mesh both codes use ([`contact_mesh`] of the config's `[fem]`).
    pub mesh: MeshSettings,
    /// The longest flank element of that mesh \[m\].
    pub flank_element_m: f64,
    /// facegear's solution at every position of the cycle.
    pub facegear: Vec<PositionResult>,
    /// Positions N of the cycle.
    pub positions: usize,
    /// Pinion torque T_p \[N·m\].
    pub pinion_torque_n_m: f64,
    /// Pinion and gear free dofs of facegear's FE bodies.
    pub free_dofs: [usize; 2],
}

/// Runs facegear's FE cycle (bodies, compliance, contact at `positions` positions) on the
/// contact mesh; `progress` is called after each solved position.
///
/// # Errors
/// As [`contact_mesh`], [`spur_fe_bodies`] and [`spur_mesh_cycle_with_progress`].
pub fn spur_crosscheck_reference(
    pair: &SpurPair,
    mesh: &MeshSettings,
    flank_element_m: f64,
    positions: usize,
    pinion_torque_n_m: f64,
    progress: &(dyn Fn() + Sync),
) -> Result<SpurCrosscheck, FemError> {
    let mesh = contact_mesh(pair, mesh, flank_element_m)?;
    let bodies = spur_fe_bodies(pair, &mesh, [1, 1])?;
    let settings = CycleSettings {
        positions,
        pinion_torque_n_m,
        ..CycleSettings::spur_defaults()
    };
    let facegear = spur_mesh_cycle_with_progress(
        pair,
        &bodies.pinion_flank,
        &bodies.gear_flank,
        pair.material.youngs_modulus_pa,
        pair.material.poisson_ratio,
        &settings,
        progress,
    )?;
    let longest = flank_length_m(&pair.pinion).max(flank_length_m(&pair.gear));
    Ok(SpurCrosscheck {
        flank_element_m: longest / mesh.flank_elements as f64,
        mesh,
        facegear,
        positions,
        pinion_torque_n_m,
        free_dofs: [
            bodies.stats.pinion.n_free_dofs,
            bodies.stats.gear.n_free_dofs,
        ],
    })
}

impl SpurCrosscheck {
    /// The CalculiX deck of position m: the bodies placed at facegear's unloaded contact
    /// θ₀ = unloaded TE / r_b1, the penalty K = `penalty_factor`·100·E/h
    /// ([`ContactDeckSettings::for_load`]), step 1 started from facegear's k_m.
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] for m out of range or a non-positive `penalty_factor`;
    /// as [`spur_contact_deck`].
    pub fn deck(
        &self,
        pair: &SpurPair,
        m: usize,
        penalty_factor: f64,
    ) -> Result<ContactDeck, FemError> {
        let r = self.facegear.get(m).ok_or(FemError::InvalidSetting {
            key: "--position",
            value: m as f64,
            valid: "0 <= position < positions",
        })?;
        if !(penalty_factor.is_finite() && penalty_factor > 0.0) {
            return Err(FemError::InvalidSetting {
                key: "--penalty-factor",
                value: penalty_factor,
                valid: "> 0",
            });
        }
        let material = Material::new(pair.material.youngs_modulus_pa, pair.material.poisson_ratio)?;
        let rb = pair.pinion.base_radius_m();
        let expected = self.pinion_torque_n_m / (rb * rb * r.k_mesh_n_per_m);
        let mut s = ContactDeckSettings::for_load(material, self.flank_element_m, expected)?;
        s.penalty_pa_per_m *= penalty_factor;
        let at = ContactPosition {
            position: m,
            positions: self.positions,
            unloaded_rotation_rad: r.unloaded_te_m / rb,
            pinion_torque_n_m: self.pinion_torque_n_m,
        };
        spur_contact_deck(pair, &self.mesh, &at, &s)
    }
}

/// The face-gear contact mesh: `mesh` with `flank_elements` raised so that no profile element
/// of the pinion's involute (form to tip) or of the face gear's tooth height (root to top land,
/// an upper bound of its flank) is longer than `flank_element_m`, and `face_width_elements`
/// (pinion, b) and `face_radial_elements` (face gear, R_out − R_in) raised so that no element
/// along the contact's long axis is longer than `axial_element_m`. Along that axis the unloaded
/// gap of the localized contact grows as z²/(2R) and the facets interpolate it linearly between
/// nodes, off by up to h²/(8R): the seed's gap grows to the loaded approach (≈ 25 µm) about
/// 5 mm from the contact centre, R ≈ 0.5 m, so h = 2 mm is off by 1 µm (4 % of the approach) at
/// most, and less where the pressure is.
///
/// # Errors
/// [`FemError::InvalidSetting`] for a non-positive or non-finite element size.
pub fn face_contact_mesh(
    drive: &FaceGearDrive,
    mesh: &MeshSettings,
    flank_element_m: f64,
    axial_element_m: f64,
) -> Result<MeshSettings, FemError> {
    for (key, h) in [
        ("--flank-element-mm", flank_element_m),
        ("--axial-element-mm", axial_element_m),
    ] {
        if !(h.is_finite() && h > 0.0) {
            return Err(FemError::InvalidSetting {
                key,
                value: h * 1e3,
                valid: "> 0 (mm)",
            });
        }
    }
    let profile = face_profile_length_m(drive);
    let n = |len: f64, h: f64| (len / h).ceil() as usize;
    let out = MeshSettings {
        flank_elements: mesh.flank_elements.max(n(profile, flank_element_m)),
        face_width_elements: mesh
            .face_width_elements
            .max(n(drive.pinion.face_width_m, axial_element_m)),
        face_radial_elements: mesh.face_radial_elements.max(n(
            drive.face_gear.outer_radius_m - drive.face_gear.inner_radius_m,
            axial_element_m,
        )),
        ..*mesh
    };
    out.validate()?;
    Ok(out)
}

/// The longer of the pinion's involute (form to tip) and the face gear's tooth height \[m\].
fn face_profile_length_m(drive: &FaceGearDrive) -> f64 {
    flank_length_m(&drive.pinion).max(drive.top_land_z_m() - drive.root_z_m())
}

/// The tooth both face-gear bodies are centred on, as `facegear stiffness` centres them
/// (pairs −1..=3 in the fine teeth).
pub const FACE_CENTRE_TOOTH: i32 = 1;

/// facegear's side of a face-gear cross-check: the refined mesh, the drive (its float set) and
/// its cycle.
#[derive(Debug, Clone)]
pub struct FaceCrosscheck {
    /// The drive, its `float_offset_m` the one cross-checked.
    pub drive: FaceGearDrive,
    /// The mesh both codes use ([`face_contact_mesh`]).
    pub mesh: MeshSettings,
    /// The longest profile element of that mesh \[m\].
    pub flank_element_m: f64,
    /// The longest element along the contact's long axis (pinion face width, face-gear radius) \[m\].
    pub axial_element_m: f64,
    /// facegear's solution at every position of the cycle.
    pub facegear: Vec<FacePositionResult>,
    /// Positions N of the cycle.
    pub positions: usize,
    /// Pinion torque T_p \[N·m\].
    pub pinion_torque_n_m: f64,
    /// Pinion and face-gear sector free dofs of facegear's FE bodies.
    pub free_dofs: [usize; 2],
}

/// Runs facegear's face-gear FE cycle on the contact mesh ([`face_contact_mesh`]);
/// `progress` is called after each solved position.
///
/// # Errors
/// As [`face_contact_mesh`], [`face_gear_fe_bodies`] and [`face_gear_mesh_cycle`].
pub fn face_crosscheck_reference(
    drive: &FaceGearDrive,
    mesh: &MeshSettings,
    element_m: [f64; 2],
    positions: usize,
    pinion_torque_n_m: f64,
    progress: &(dyn Fn() + Sync),
) -> Result<FaceCrosscheck, FemError> {
    let mesh = face_contact_mesh(drive, mesh, element_m[0], element_m[1])?;
    let bodies = face_gear_fe_bodies(drive, &mesh, FACE_CENTRE_TOOTH)?;
    let settings = CycleSettings {
        positions,
        pinion_torque_n_m,
        ..CycleSettings::face_gear_defaults()
    };
    let facegear = face_gear_mesh_cycle(
        drive,
        &bodies.pinion_flank,
        &bodies.face_flank,
        &settings,
        progress,
    )?;
    Ok(FaceCrosscheck {
        drive: drive.clone(),
        flank_element_m: face_profile_length_m(drive) / mesh.flank_elements as f64,
        axial_element_m: (drive.pinion.face_width_m / mesh.face_width_elements as f64).max(
            (drive.face_gear.outer_radius_m - drive.face_gear.inner_radius_m)
                / mesh.face_radial_elements as f64,
        ),
        mesh,
        facegear,
        positions,
        pinion_torque_n_m,
        free_dofs: [
            bodies.stats.pinion.n_free_dofs,
            bodies.stats.gear.n_free_dofs,
        ],
    })
}

impl FaceCrosscheck {
    /// The CalculiX deck of position m: the bodies placed at facegear's unloaded contact
    /// ([`crate::export_contact_face_gear`]), K = `penalty_factor`·100·E/h, step 1 started
    /// from facegear's k_m.
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] for m out of range or a non-positive `penalty_factor`;
    /// as [`loaded_sense`] and [`face_gear_contact_deck`].
    pub fn deck(&self, m: usize, penalty_factor: f64) -> Result<ContactDeck, FemError> {
        let r = self.facegear.get(m).ok_or(FemError::InvalidSetting {
            key: "--position",
            value: m as f64,
            valid: "0 <= position < positions",
        })?;
        if !(penalty_factor.is_finite() && penalty_factor > 0.0) {
            return Err(FemError::InvalidSetting {
                key: "--penalty-factor",
                value: penalty_factor,
                valid: "> 0",
            });
        }
        let d = &self.drive;
        let material = Material::new(d.material.youngs_modulus_pa, d.material.poisson_ratio)?;
        let rb = d.pinion.base_radius_m();
        let expected = self.pinion_torque_n_m / (rb * rb * r.base.k_mesh_n_per_m);
        let mut s = ContactDeckSettings::for_load(material, self.flank_element_m, expected)?;
        s.penalty_pa_per_m *= penalty_factor;
        let place = FacePlacement {
            at: ContactPosition {
                position: m,
                positions: self.positions,
                unloaded_rotation_rad: r.base.unloaded_te_m / rb,
                pinion_torque_n_m: self.pinion_torque_n_m,
            },
            pinion_angle_rad: r.base.pinion_angle_rad,
            face_gear_angle_rad: r.face_gear_angle_rad,
            loaded_sense: loaded_sense(d, r.base.pinion_angle_rad, r.face_gear_angle_rad)?,
            centre: FACE_CENTRE_TOOTH,
        };
        face_gear_contact_deck(d, &self.mesh, &place, &s)
    }
}
