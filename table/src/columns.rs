//! The columns of a stiffness table: names with their units, as the contract
//! (`docs/dynamics-model.md`) states them. The three the dynamics reads come first; the others
//! are written by the FE and analytic methods and read by the plots, the float study, the
//! dynamic stresses and R_g.

/// A column of a stiffness table: its name in the header, its SI unit (`1` for a
/// dimensionless column) and what it holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Column {
    /// The header name.
    pub name: &'static str,
    /// The unit, SI (`1`: dimensionless).
    pub unit: &'static str,
    /// What the column holds.
    pub meaning: &'static str,
}

/// Mesh phase φ, in [0, C) with C the table's `cycles`, strictly increasing (required).
pub const MESH_PHASE: Column = Column {
    name: "mesh_phase",
    unit: "1",
    meaning: "mesh phase in [0, cycles), strictly increasing",
};
/// Mesh stiffness k_m, normal contact force over normal approach, > 0 (required).
pub const K_MESH: Column = Column {
    name: "k_mesh_n_per_m",
    unit: "N/m",
    meaning: "mesh stiffness, finite and > 0",
};
/// Static transmission error e along the contact normal (optional; absent: e = 0).
pub const STATIC_TE: Column = Column {
    name: "static_te_m",
    unit: "m",
    meaning: "static (unloaded) transmission error along the line of action",
};
/// Loaded transmission error (FE tables).
pub const LOADED_TE: Column = Column {
    name: "loaded_te_m",
    unit: "m",
    meaning: "loaded transmission error",
};
/// Unloaded transmission error (FE tables).
pub const UNLOADED_TE: Column = Column {
    name: "unloaded_te_m",
    unit: "m",
    meaning: "unloaded transmission error",
};
/// Tooth pairs in contact.
pub const PAIRS_IN_CONTACT: Column = Column {
    name: "pairs_in_contact",
    unit: "1",
    meaning: "number of tooth pairs that carry load",
};
/// Largest contact pressure.
pub const MAX_CONTACT_PRESSURE: Column = Column {
    name: "max_contact_pressure_pa",
    unit: "Pa",
    meaning: "largest contact pressure over the contact",
};
/// Relative residual of the contact solve (FE tables).
pub const CONTACT_RESIDUAL: Column = Column {
    name: "contact_residual",
    unit: "1",
    meaning: "largest relative residual of the contact conditions",
};
/// Face-gear radius of the load centre (face-gear tables): R_g of the dynamics.
pub const LOAD_CENTRE_RADIUS: Column = Column {
    name: "load_centre_radius_m",
    unit: "m",
    meaning: "face-gear radius of the contact's load centre",
};
/// Face-gear radius of the unloaded (TCA) contact point (FE face-gear tables).
pub const TCA_CONTACT_RADIUS: Column = Column {
    name: "tca_contact_radius_m",
    unit: "m",
    meaning: "face-gear radius of the unloaded contact point",
};
/// Normal approach of the flanks (analytic face-gear tables).
pub const APPROACH: Column = Column {
    name: "approach_m",
    unit: "m",
    meaning: "normal approach of the flanks",
};
/// Loaded width along the face (analytic face-gear tables).
pub const LOADED_WIDTH: Column = Column {
    name: "loaded_width_m",
    unit: "m",
    meaning: "width of the loaded band along the face",
};
/// Share of the load at the face gear's top edge (analytic face-gear tables).
pub const FACE_TOP_EDGE_SHARE: Column = Column {
    name: "face_top_edge_share",
    unit: "1",
    meaning: "share of the load carried at the face gear's top edge",
};
/// Prefix of the load-share columns (`load_share_pinion_tooth_<k>`, `load_share_pair_<k>`).
pub const LOAD_SHARE_PREFIX: &str = "load_share";

/// Every named column above.
pub const KNOWN: [Column; 13] = [
    MESH_PHASE,
    K_MESH,
    STATIC_TE,
    LOADED_TE,
    UNLOADED_TE,
    PAIRS_IN_CONTACT,
    MAX_CONTACT_PRESSURE,
    CONTACT_RESIDUAL,
    LOAD_CENTRE_RADIUS,
    TCA_CONTACT_RADIUS,
    APPROACH,
    LOADED_WIDTH,
    FACE_TOP_EDGE_SHARE,
];

/// The contract's unit of column `name`: a [`KNOWN`] column's, `1` for a load share, else
/// `None` (a column this crate does not know, e.g. the root stresses, states its own).
pub fn unit_of(name: &str) -> Option<&'static str> {
    KNOWN
        .iter()
        .find(|c| c.name == name)
        .map(|c| c.unit)
        .or_else(|| name.starts_with(LOAD_SHARE_PREFIX).then_some("1"))
}
