//! The mesh-density keys of the config's `[fem]` section, with their defaults.
//!
//! ```toml
//! [fem]
//! model = "whole"               # or "sector" (then sector_teeth applies)
//! sector_teeth = 5              # teeth in a sector model, centred on the contact zone
//! bore_radius_ratio = 0.5       # bore radius / root radius, bore tied to the rigid hub
//! fine_teeth = 5                # teeth meshed fine (centred on the contact zone), rest coarse
//! face_width_elements = 8       # elements across the face width
//! rim_elements = 6              # radial layers from the bore to the root
//! rim_grading = 1.35            # size ratio of successive rim layers (bore side largest)
//! tooth_half_width_elements = 4 # from the tooth's centre line to each flank
//! flank_elements = 8            # along the involute, form point to tip
//! fillet_elements = 3           # along the upper fillet (tooth block)
//! lower_fillet_elements = 2     # along the lower fillet (rim block)
//! root_land_elements = 2        # along the root land, fillet to space middle
//! flank_grading = 2.0           # ≥ 1: element size at the tooth centre line / at the flank
//! coarse_ratio = 0.5            # element counts of the coarse teeth relative to the fine ones
//! face_sector_teeth = 5         # face gear: teeth of the sector (its base held)
//! face_radial_elements = 10     # face gear: elements from the inner to the outer radius
//! face_rim_depth_modules = 2.5  # face gear: rim depth below the root, in modules
//! contact_profile_patches = 0   # spur flank compliance patches along the profile (0: per element)
//! contact_face_patches = 0      # and across the face width; each divides its element count
//! face_gear_model = "whole"     # face gear: "whole" (on its [face_gear_blank]) or "sector"
//! face_coarse_teeth = 8         # whole face gear: coarse teeth either side of the fine ones,
//!                               # or "all" (every other tooth of the gear, coarse)
//! ```
//! The face gear's body: `"whole"` ([`crate::mesh::face_gear_whole`]) meshes `fine_teeth` fine
//! teeth centred on the contact zone, `face_coarse_teeth` coarse teeth on either side and the
//! rest of the ring without teeth, on the ring, web and hub of `[face_gear_blank]`
//! ([`crate::mesh::blank::FaceGearBlank`]), held at the hub's bore; `"sector"`
//! ([`crate::mesh::face_gear`]) meshes `face_sector_teeth` teeth on a rim
//! `face_rim_depth_modules` deep with its base held (the blank is not read).
//! The defaults are the coarsest mesh we use: on the spur validation case (m = 4 mm, z = 25/40,
//! b = 20 mm, whole bodies) 68 445 + 100 035 dofs, mean mesh stiffness against refinement
//! (measured, `fem/examples/spur_stiffness.rs`, with the flank compliance's patch grid refined
//! with the mesh, one patch per facet, as before the grid was held):
//!
//! ```text
//! counts × 0.5 (12k + 18k dofs)     4.0138e8 N/m   +4.5 %
//! default       (68k + 100k dofs)   3.8415e8 N/m    0
//! counts × 1.5  (233k + 343k dofs)  3.7900e8 N/m   −1.3 %
//! counts × 2    (490k + 713k dofs)  3.7602e8 N/m   −2.1 %
//! face width × 2 only               3.8346e8 N/m   −0.2 %
//! tooth counts × 2 only             3.8056e8 N/m   −0.9 %
//! rim and root counts × 2 only      3.8077e8 N/m   −0.9 %
//! ```
//! The face width is the least sensitive direction, the tooth and the rim the most, so
//! `examples/spur-validation.toml` sets a finer mesh there and a coarser one across the face:
//! face width 6, rim 8 (grading 1.3), lower fillet 3, root land 3, half width 5, flank 10,
//! fillet 4 (102k + 153k dofs): 3.8091e8 N/m, −0.98 % at its own × 1.5 and −1.54 % at × 2
//! (647k + 943k dofs). The observed order is about 0.6 in the element size for both meshes.
//!
//! That order is the patch grid's, not the FE's: a patch of one facet is a load the FE does not
//! resolve, and refined with the mesh it keeps that error. [`MeshSettings::refined`] therefore
//! holds the grid (`contact_profile_patches`, `contact_face_patches`: 0 is one patch per element
//! of this mesh; the refined mesh gets the unrefined counts), and the FE alone converges:
//!
//! ```text
//! spur case, grid held at 5 × 3 patches      ×1 3.8082e8  ×1.5 3.7811e8  ×2 3.7717e8 N/m
//!   observed order 2.0, Richardson limit 3.7596e8 N/m
//! reduced case (fem/tests/spur_contact_convergence.rs), grid held at 10 patches
//!                                            ×1 3.7357e8  ×2 3.6705e8    ×3 3.6563e8 N/m
//!   observed order 1.73, limit 3.6423e8 N/m; one patch per facet: order 0.46
//! ```
//! The grid itself has an error that is not converged (README, mesh convergence).
//!
//! Every key is optional; `[fem]` as a whole (these keys and `positions`) is
//! [`crate::params::FemSection`], which refuses any other key.

use crate::error::FemError;
use serde::{Deserialize, Serialize};

/// Whole body or sector.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum BodyModel {
    /// Every tooth meshed, the whole rim.
    #[default]
    Whole,
    /// `sector_teeth` teeth, cut through the middles of the tooth spaces, cut faces free.
    Sector,
}

/// How many coarse teeth the whole face gear carries beside its fine ones (`[fem]
/// face_coarse_teeth`): a count on either side (TOML integer; the ring beyond them is meshed
/// without teeth), or every other tooth of the gear (TOML `"all"`: the N₂ − `fine_teeth` teeth
/// split as evenly as they go, the larger half on the side of increasing tooth index), the
/// reference the lumped ring is measured against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoarseTeeth {
    /// this many coarse teeth on either side of the fine ones
    PerSide(usize),
    /// every tooth that is not fine is meshed coarse: no toothless ring
    All,
}

impl CoarseTeeth {
    /// The coarse teeth (before, after) the fine ones of a gear with `teeth` teeth.
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] (`fem.face_coarse_teeth`) when more teeth are asked for than
    /// the gear has beside its `fine_teeth` fine ones.
    pub fn sides(self, teeth: usize, fine_teeth: usize) -> Result<(usize, usize), FemError> {
        let rest = teeth.saturating_sub(fine_teeth);
        match self {
            CoarseTeeth::All => Ok((rest / 2, rest - rest / 2)),
            CoarseTeeth::PerSide(c) if 2 * c <= rest => Ok((c, c)),
            CoarseTeeth::PerSide(c) => Err(FemError::InvalidSetting {
                key: "fem.face_coarse_teeth",
                value: c as f64,
                valid: "at most (N₂ − fine_teeth)/2 coarse teeth on either side, or \"all\"",
            }),
        }
    }
}

impl std::fmt::Display for CoarseTeeth {
    /// In words, for the table's metadata: `2 x 4 coarse teeth, the rest of the ring toothless`
    /// or `every other tooth coarse`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CoarseTeeth::PerSide(c) => {
                write!(f, "2 x {c} coarse teeth, the rest of the ring toothless")
            }
            CoarseTeeth::All => write!(f, "every other tooth coarse"),
        }
    }
}

impl Serialize for CoarseTeeth {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            CoarseTeeth::PerSide(c) => s.serialize_u64(*c as u64),
            CoarseTeeth::All => s.serialize_str("all"),
        }
    }
}

impl<'de> Deserialize<'de> for CoarseTeeth {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl serde::de::Visitor<'_> for V {
            type Value = CoarseTeeth;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("a count of coarse teeth on either side (0, 1, 2, …) or \"all\"")
            }
            fn visit_i64<E: serde::de::Error>(self, v: i64) -> Result<CoarseTeeth, E> {
                usize::try_from(v)
                    .map(CoarseTeeth::PerSide)
                    .map_err(|_| E::invalid_value(serde::de::Unexpected::Signed(v), &self))
            }
            fn visit_u64<E: serde::de::Error>(self, v: u64) -> Result<CoarseTeeth, E> {
                usize::try_from(v)
                    .map(CoarseTeeth::PerSide)
                    .map_err(|_| E::invalid_value(serde::de::Unexpected::Unsigned(v), &self))
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<CoarseTeeth, E> {
                if v == "all" {
                    Ok(CoarseTeeth::All)
                } else {
                    Err(E::invalid_value(serde::de::Unexpected::Str(v), &self))
                }
            }
        }
        d.deserialize_any(V)
    }
}

/// Mesh density and body-model keys of `[fem]`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct MeshSettings {
    /// whole body or sector
    pub model: BodyModel,
    /// teeth of a sector model
    pub sector_teeth: usize,
    /// bore radius over root radius (dimensionless), in (0, 1)
    pub bore_radius_ratio: f64,
    /// teeth meshed with the fine density
    pub fine_teeth: usize,
    /// elements across the face width
    pub face_width_elements: usize,
    /// radial element layers in the rim
    pub rim_elements: usize,
    /// size ratio of successive rim layers, bore side largest (≥ 1)
    pub rim_grading: f64,
    /// elements from tooth centre line to flank
    pub tooth_half_width_elements: usize,
    /// elements along the involute
    pub flank_elements: usize,
    /// elements along the upper fillet
    pub fillet_elements: usize,
    /// elements along the lower fillet
    pub lower_fillet_elements: usize,
    /// elements along the root land (half space)
    pub root_land_elements: usize,
    /// element size at the tooth centre line over that at the flank (geometric, ≥ 1)
    pub flank_grading: f64,
    /// coarse/fine element-count ratio, in (0, 1]
    pub coarse_ratio: f64,
    /// face gear: teeth of the sector model
    pub face_sector_teeth: usize,
    /// face gear: elements across the toothed annulus (inner to outer radius)
    pub face_radial_elements: usize,
    /// face gear: depth of the rim below the root over the module (dimensionless)
    pub face_rim_depth_modules: f64,
    /// spur flank compliance grid: coarse patches along the profile (0: one per flank element)
    pub contact_profile_patches: usize,
    /// spur flank compliance grid: coarse patches across the face width (0: one per element)
    pub contact_face_patches: usize,
    /// face gear: whole body on its blank, or sector with its base held
    pub face_gear_model: BodyModel,
    /// whole face gear: coarse teeth on either side of the fine ones (the rest of the ring is
    /// meshed without teeth), or all the other teeth
    pub face_coarse_teeth: CoarseTeeth,
    /// whole face gear: the blank, read from `[face_gear_blank]` (not a `[fem]` key)
    #[serde(skip)]
    pub face_gear_blank: crate::mesh::blank::FaceGearBlank,
}

impl Default for MeshSettings {
    fn default() -> Self {
        Self {
            model: BodyModel::Whole,
            sector_teeth: 5,
            bore_radius_ratio: 0.5,
            fine_teeth: 5,
            face_width_elements: 8,
            rim_elements: 6,
            rim_grading: 1.35,
            tooth_half_width_elements: 4,
            flank_elements: 8,
            fillet_elements: 3,
            lower_fillet_elements: 2,
            root_land_elements: 2,
            flank_grading: 2.0,
            coarse_ratio: 0.5,
            face_sector_teeth: 5,
            face_radial_elements: 10,
            face_rim_depth_modules: 2.5,
            contact_profile_patches: 0,
            contact_face_patches: 0,
            face_gear_model: BodyModel::Whole,
            // Within 0.5 % of the all-toothed body in mean k_m (the seed at 400 N·m: −0.31 % at
            // 0 mm, −0.36 % at 0.1 mm float; 4 teeth: −0.70 / −0.80 %; README, the face-gear body).
            face_coarse_teeth: CoarseTeeth::PerSide(8),
            face_gear_blank: crate::mesh::blank::FaceGearBlank::default(),
        }
    }
}

impl MeshSettings {
    /// Every key, in the order of the fields (checked against a serialized default in the
    /// tests of [`crate::params`]).
    pub const KEYS: [&'static str; 21] = [
        "model",
        "sector_teeth",
        "bore_radius_ratio",
        "fine_teeth",
        "face_width_elements",
        "rim_elements",
        "rim_grading",
        "tooth_half_width_elements",
        "flank_elements",
        "fillet_elements",
        "lower_fillet_elements",
        "root_land_elements",
        "flank_grading",
        "coarse_ratio",
        "face_sector_teeth",
        "face_radial_elements",
        "face_rim_depth_modules",
        "contact_profile_patches",
        "contact_face_patches",
        "face_gear_model",
        "face_coarse_teeth",
    ];

    /// Every count times `factor`, rounded, at least 1 (a refinement study: factor 2 halves the
    /// element size everywhere). A refinement (factor ≥ 1) keeps the spur flank compliance
    /// grid's physical size: a grid of one patch per facet (`0`) becomes the unrefined mesh's
    /// patch counts, so that the FE is refined under the same coarse patches (a patch of one
    /// facet is a load the FE does not resolve, and refining it with the mesh keeps that error;
    /// README, mesh convergence). A coarsening (factor < 1) cannot carry the finer grid and
    /// leaves the patch counts as they are (0: one patch per facet of the coarser mesh).
    pub fn refined(&self, factor: f64) -> Self {
        let keep = |patches: usize, elements: usize| {
            if patches == 0 && factor >= 1.0 {
                elements
            } else {
                patches
            }
        };
        let f = |n: usize| ((n as f64 * factor).round() as usize).max(1);
        Self {
            face_width_elements: f(self.face_width_elements),
            face_radial_elements: f(self.face_radial_elements),
            rim_elements: f(self.rim_elements),
            tooth_half_width_elements: f(self.tooth_half_width_elements),
            flank_elements: f(self.flank_elements),
            fillet_elements: f(self.fillet_elements),
            lower_fillet_elements: f(self.lower_fillet_elements),
            root_land_elements: f(self.root_land_elements),
            rim_grading: self.rim_grading.powf(1.0 / factor),
            contact_profile_patches: keep(self.contact_profile_patches, self.flank_elements),
            contact_face_patches: keep(self.contact_face_patches, self.face_width_elements),
            ..*self
        }
    }

    /// Flank facets per coarse patch of the spur flank compliance grid, [along the profile,
    /// across the face width]: `flank_elements / contact_profile_patches` and
    /// `face_width_elements / contact_face_patches` (1 for a count of 0).
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] when a patch count does not divide its element count (a
    /// patch is a whole number of facets).
    pub fn contact_patch_group(&self) -> Result<[usize; 2], FemError> {
        let group = |key: &'static str, patches: usize, elements: usize| {
            if patches == 0 {
                Ok(1)
            } else if elements.is_multiple_of(patches) {
                Ok(elements / patches)
            } else {
                Err(FemError::InvalidSetting {
                    key,
                    value: patches as f64,
                    valid: "0 (one patch per element) or a divisor of the element count \
                            (flank_elements, face_width_elements): a patch is whole facets",
                })
            }
        };
        Ok([
            group(
                "fem.contact_profile_patches",
                self.contact_profile_patches,
                self.flank_elements,
            )?,
            group(
                "fem.contact_face_patches",
                self.contact_face_patches,
                self.face_width_elements,
            )?,
        ])
    }

    /// Checks every range.
    ///
    /// # Errors
    /// [`FemError::InvalidSetting`] naming the key.
    pub fn validate(&self) -> Result<(), FemError> {
        let count = |key: &'static str, v: usize, min: usize| {
            if v < min || v > 1000 {
                Err(FemError::InvalidSetting {
                    key,
                    value: v as f64,
                    valid: "an element count in [1, 1000] (sector_teeth >= 1)",
                })
            } else {
                Ok(())
            }
        };
        count("fem.sector_teeth", self.sector_teeth, 1)?;
        count("fem.fine_teeth", self.fine_teeth, 0)?;
        count("fem.face_width_elements", self.face_width_elements, 1)?;
        count("fem.rim_elements", self.rim_elements, 1)?;
        count(
            "fem.tooth_half_width_elements",
            self.tooth_half_width_elements,
            1,
        )?;
        count("fem.flank_elements", self.flank_elements, 1)?;
        count("fem.fillet_elements", self.fillet_elements, 1)?;
        count("fem.lower_fillet_elements", self.lower_fillet_elements, 1)?;
        count("fem.root_land_elements", self.root_land_elements, 1)?;
        count("fem.face_sector_teeth", self.face_sector_teeth, 1)?;
        count("fem.face_radial_elements", self.face_radial_elements, 1)?;
        count(
            "fem.contact_profile_patches",
            self.contact_profile_patches,
            0,
        )?;
        count("fem.contact_face_patches", self.contact_face_patches, 0)?;
        self.contact_patch_group()?;
        if let CoarseTeeth::PerSide(c) = self.face_coarse_teeth {
            count("fem.face_coarse_teeth", c, 0)?;
        }
        let real = |key: &'static str, v: f64, lo: f64, hi: f64, valid: &'static str| {
            if v.is_finite() && v >= lo && v <= hi {
                Ok(())
            } else {
                Err(FemError::InvalidSetting {
                    key,
                    value: v,
                    valid,
                })
            }
        };
        real(
            "fem.bore_radius_ratio",
            self.bore_radius_ratio,
            0.05,
            0.95,
            "[0.05, 0.95]",
        )?;
        real("fem.rim_grading", self.rim_grading, 1.0, 3.0, "[1, 3]")?;
        real(
            "fem.flank_grading",
            self.flank_grading,
            1.0,
            10.0,
            "[1, 10]",
        )?;
        real("fem.coarse_ratio", self.coarse_ratio, 0.01, 1.0, "(0, 1]")?;
        real(
            "fem.face_rim_depth_modules",
            self.face_rim_depth_modules,
            0.5,
            20.0,
            "[0.5, 20]",
        )?;
        Ok(())
    }
}
