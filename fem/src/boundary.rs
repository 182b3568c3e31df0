//! Boundary conditions: held degrees of freedom (Dirichlet u = 0) and the rigid hub.
//!
//! A held dof is removed from the system (elimination), so the factorized matrix is K_ff, the
//! stiffness of the free dofs. The rigid hub of a gear ties its bore nodes to a rigid body that
//! turns about the gear axis. For the contact compliance the hub is held: the rigid rotation of
//! the hub (and so of the whole unloaded body) is the contact problem's rigid approach, added
//! there as [`rigid_rotation_displacement`] of the contact points, not a dof of the FE system.

use crate::error::FemError;
use crate::mesh::HexMesh;
use nalgebra::{Rotation3, Unit, Vector3};

/// Which dofs are held at zero: one flag per dof, dof = 3·node + component.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Constraints {
    held: Vec<bool>,
}

/// The numbering of the free dofs: `free[dof]` is the row of dof in K_ff, or `None` if held.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DofMap {
    /// row in K_ff of each global dof (3·node + component), `None` if held
    pub free: Vec<Option<usize>>,
    /// number of free dofs
    pub n_free: usize,
}

impl Constraints {
    /// No dof held, for a mesh of `n_nodes` nodes.
    pub fn free(n_nodes: usize) -> Self {
        Self {
            held: vec![false; 3 * n_nodes],
        }
    }

    /// Holds all three components of a node.
    ///
    /// # Errors
    /// [`FemError::NodeOutOfRange`].
    pub fn hold_node(&mut self, node: usize) -> Result<(), FemError> {
        for c in 0..3 {
            self.hold_dof(node, c)?;
        }
        Ok(())
    }

    /// Holds one component (0 = x, 1 = y, 2 = z) of a node.
    ///
    /// # Errors
    /// [`FemError::NodeOutOfRange`].
    ///
    /// # Panics
    /// If `component > 2` (a programming error).
    pub fn hold_dof(&mut self, node: usize, component: usize) -> Result<(), FemError> {
        assert!(component < 3, "component {component} > 2");
        let nodes = self.held.len() / 3;
        if node >= nodes {
            return Err(FemError::NodeOutOfRange { node, nodes });
        }
        self.held[3 * node + component] = true;
        Ok(())
    }

    /// Holds every node of a named node set (e.g. the hub: the bore tied to a held rigid hub;
    /// the face gear's base).
    ///
    /// # Errors
    /// [`FemError::MissingSet`] / [`FemError::NodeOutOfRange`].
    pub fn hold_set(&mut self, mesh: &HexMesh, name: &str) -> Result<(), FemError> {
        for &n in mesh.node_set(name)? {
            self.hold_node(n)?;
        }
        Ok(())
    }

    /// Whether a dof is held.
    pub fn is_held(&self, dof: usize) -> bool {
        self.held.get(dof).copied().unwrap_or(false)
    }

    /// Number of held dofs.
    pub fn n_held(&self) -> usize {
        self.held.iter().filter(|&&h| h).count()
    }

    /// The free-dof numbering.
    pub fn dof_map(&self) -> DofMap {
        let mut n_free = 0;
        let free = self
            .held
            .iter()
            .map(|&h| {
                if h {
                    None
                } else {
                    n_free += 1;
                    Some(n_free - 1)
                }
            })
            .collect();
        DofMap { free, n_free }
    }
}

/// Displacement (m) of a point x (m) of a rigid body turned by `angle_rad` about the axis
/// through `axis_point_m` along `axis` (right-hand rule), exact (finite rotation):
///
/// ```text
/// u = R(axis, θ)(x − c) − (x − c)
/// ```
/// For small θ this is θ a × (x − c): the rigid approach of a contact point per unit hub
/// rotation is (a × (x − c)) · n.
pub fn rigid_rotation_displacement(
    axis_point_m: &Vector3<f64>,
    axis: &Unit<Vector3<f64>>,
    angle_rad: f64,
    x_m: &Vector3<f64>,
) -> Vector3<f64> {
    let r = x_m - axis_point_m;
    Rotation3::from_axis_angle(axis, angle_rad) * r - r
}
