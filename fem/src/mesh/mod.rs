//! Structured hexahedral meshes: the mesh type, a node-merging builder, the box (for the
//! reference problems) and the gear bodies that follow the tooth surfaces of `geometry`.

pub mod blank;
pub mod block;
pub mod builder;
pub mod face_gear;
pub mod face_gear_whole;
pub mod settings;
pub mod spur;

use crate::element::hex8::{face_area_vector, FACES};
use crate::element::Hex8;
use crate::error::FemError;
use nalgebra::Vector3;
use std::collections::{BTreeMap, HashMap};

/// One face of one element: `face` indexes [`FACES`] (Abaqus face S(face+1)).
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub struct Facet {
    /// element index
    pub element: usize,
    /// local face 0..6 (S1..S6)
    pub face: usize,
}

/// A hexahedral mesh with named node and facet sets.
///
/// Sets the builders create: `"hub"` (nodes tied to the rigid hub, or held), flank facet sets
/// named by the builders (see [`crate::mesh`] submodules).
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
pub struct HexMesh {
    /// node coordinates (m)
    pub nodes_m: Vec<Vector3<f64>>,
    /// 8-node connectivity in VTK/Abaqus order
    pub elements: Vec<[usize; 8]>,
    /// named node sets (sorted, unique node indices)
    pub node_sets: BTreeMap<String, Vec<usize>>,
    /// named facet sets
    pub facet_sets: BTreeMap<String, Vec<Facet>>,
}

impl HexMesh {
    /// Number of nodes.
    pub fn n_nodes(&self) -> usize {
        self.nodes_m.len()
    }

    /// Number of elements.
    pub fn n_elements(&self) -> usize {
        self.elements.len()
    }

    /// The element `e` as a [`Hex8`].
    ///
    /// # Panics
    /// If `e` is out of range or the connectivity names a missing node (a broken mesh).
    pub fn element(&self, e: usize) -> Hex8 {
        Hex8 {
            coords: self.elements[e].map(|n| self.nodes_m[n]),
        }
    }

    /// Global node indices of a facet, in the outward order of [`FACES`].
    pub fn facet_nodes(&self, f: Facet) -> [usize; 4] {
        let el = &self.elements[f.element];
        FACES[f.face].map(|a| el[a])
    }

    /// Corner coordinates of a facet (m).
    pub fn facet_coords(&self, f: Facet) -> [Vector3<f64>; 4] {
        self.facet_nodes(f).map(|n| self.nodes_m[n])
    }

    /// Outward unit normal and area (m²) of a facet (its bilinear map, at its centre and by 2×2
    /// Gauss respectively).
    pub fn facet_normal_area(&self, f: Facet) -> (Vector3<f64>, f64) {
        let x = self.facet_coords(f);
        let n = face_area_vector(&x, [0.0, 0.0]);
        let area: f64 = crate::quadrature::gauss_square(2)
            .iter()
            .map(|&(st, w)| face_area_vector(&x, st).norm() * w)
            .sum();
        (n.normalize(), area)
    }

    /// Checks that det J > 0 at every Gauss point (and the centre) of every element.
    ///
    /// # Errors
    /// [`FemError::NonPositiveJacobian`] naming the first bad element.
    pub fn check_jacobians(&self) -> Result<(), FemError> {
        for e in 0..self.elements.len() {
            let (gauss_point, det_j) = self.element(e).min_jacobian();
            if !(det_j.is_finite() && det_j > 0.0) {
                return Err(FemError::NonPositiveJacobian {
                    element: e,
                    gauss_point,
                    det_j,
                });
            }
        }
        Ok(())
    }

    /// Quality summary: the smallest scaled Jacobian min det J(Gauss) / det J(centre) over all
    /// elements (1 for parallelepipeds, ≤ 0 for inverted elements) and the element where it is.
    pub fn min_scaled_jacobian(&self) -> (usize, f64) {
        let mut worst = (0, f64::INFINITY);
        for e in 0..self.elements.len() {
            let h = self.element(e);
            let c = h.jacobian([0.0; 3]).determinant();
            let (_, m) = h.min_jacobian();
            let q = m / c;
            if q < worst.1 {
                worst = (e, q);
            }
        }
        worst
    }

    /// All boundary facets (faces that belong to one element only).
    pub fn boundary_facets(&self) -> Vec<Facet> {
        let mut seen: HashMap<[usize; 4], (Facet, u32)> = HashMap::new();
        for e in 0..self.elements.len() {
            for face in 0..6 {
                let f = Facet { element: e, face };
                let mut key = self.facet_nodes(f);
                key.sort_unstable();
                seen.entry(key).and_modify(|v| v.1 += 1).or_insert((f, 1));
            }
        }
        let mut out: Vec<Facet> = seen
            .into_values()
            .filter(|v| v.1 == 1)
            .map(|v| v.0)
            .collect();
        out.sort_unstable();
        out
    }

    /// A node set by name.
    ///
    /// # Errors
    /// [`FemError::MissingSet`] if there is none.
    pub fn node_set(&self, name: &str) -> Result<&[usize], FemError> {
        self.node_sets
            .get(name)
            .map(Vec::as_slice)
            .ok_or_else(|| FemError::MissingSet {
                name: name.to_string(),
            })
    }

    /// A facet set by name.
    ///
    /// # Errors
    /// [`FemError::MissingSet`] if there is none.
    pub fn facet_set(&self, name: &str) -> Result<&[Facet], FemError> {
        self.facet_sets
            .get(name)
            .map(Vec::as_slice)
            .ok_or_else(|| FemError::MissingSet {
                name: name.to_string(),
            })
    }

    /// The nodes of a facet set (sorted, unique).
    ///
    /// # Errors
    /// [`FemError::MissingSet`] if there is no such set.
    pub fn facet_set_nodes(&self, name: &str) -> Result<Vec<usize>, FemError> {
        let mut nodes: Vec<usize> = self
            .facet_set(name)?
            .iter()
            .flat_map(|&f| self.facet_nodes(f))
            .collect();
        nodes.sort_unstable();
        nodes.dedup();
        Ok(nodes)
    }

    /// Total volume (m³).
    pub fn volume_m3(&self) -> f64 {
        (0..self.elements.len())
            .map(|e| self.element(e).volume())
            .sum()
    }
}
