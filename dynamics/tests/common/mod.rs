//! Shared builders of the dynamics integration tests.
#![allow(dead_code)]

use dynamics::{DynamicsParams, Model, StiffnessTable};

/// The bundled example's parameters.
pub fn seed_params() -> DynamicsParams {
    dynamics::samples::seed_params().expect("the bundled config is valid")
}

/// A table of constant stiffness k (two rows).
pub fn constant_table(k_n_per_m: f64) -> StiffnessTable {
    StiffnessTable::new(
        dynamics::TableMeta::default(),
        vec![0.0, 0.5],
        vec![k_n_per_m, k_n_per_m],
        None,
        vec![],
    )
    .expect("valid constant table")
}

/// The bundled example's synthetic table.
pub fn synthetic_table() -> StiffnessTable {
    dynamics::samples::SyntheticMeshStiffness::bundled_example()
        .table()
        .expect("valid synthetic table")
}

/// Builds a model.
pub fn model(params: &DynamicsParams, table: &StiffnessTable) -> Model {
    Model::new(params, table, "test table").expect("valid model")
}

/// Parameters with all damping zero.
pub fn undamped(mut p: DynamicsParams) -> DynamicsParams {
    p.support_damping_ratio = 0.0;
    p.mesh_damping_ratio = 0.0;
    p
}
