//! A structured box mesh: the cantilever and patch-test meshes of [`crate::samples`].

use super::builder::MeshBuilder;
use super::{Facet, HexMesh};
use nalgebra::Vector3;

/// A box [0, L_x] × [0, L_y] × [0, L_z] (m) divided into n_x × n_y × n_z equal bricks.
///
/// Node sets `"x0"`, `"x1"`, `"y0"`, `"y1"`, `"z0"`, `"z1"` (the nodes on each face) and the
/// facet sets of the same names (outward faces).
///
/// # Panics
/// If a division count is 0 (a programming error in the caller).
pub fn block(lengths_m: [f64; 3], divisions: [usize; 3]) -> HexMesh {
    assert!(divisions.iter().all(|&n| n > 0), "block: zero divisions");
    let [nx, ny, nz] = divisions;
    let h = [
        lengths_m[0] / nx as f64,
        lengths_m[1] / ny as f64,
        lengths_m[2] / nz as f64,
    ];
    let hmin = h.iter().copied().fold(f64::INFINITY, f64::min);
    let mut b = MeshBuilder::new(1e-6 * hmin);
    let mut id = vec![0usize; (nx + 1) * (ny + 1) * (nz + 1)];
    let at = |i: usize, j: usize, k: usize| i + (nx + 1) * (j + (ny + 1) * k);
    for k in 0..=nz {
        for j in 0..=ny {
            for i in 0..=nx {
                let x = Vector3::new(i as f64 * h[0], j as f64 * h[1], k as f64 * h[2]);
                id[at(i, j, k)] = b.node(x);
                let n = id[at(i, j, k)];
                for (name, on) in [
                    ("x0", i == 0),
                    ("x1", i == nx),
                    ("y0", j == 0),
                    ("y1", j == ny),
                    ("z0", k == 0),
                    ("z1", k == nz),
                ] {
                    if on {
                        b.add_nodes_to_set(name, [n]);
                    }
                }
            }
        }
    }
    for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                let e = b.element([
                    id[at(i, j, k)],
                    id[at(i + 1, j, k)],
                    id[at(i + 1, j + 1, k)],
                    id[at(i, j + 1, k)],
                    id[at(i, j, k + 1)],
                    id[at(i + 1, j, k + 1)],
                    id[at(i + 1, j + 1, k + 1)],
                    id[at(i, j + 1, k + 1)],
                ]);
                // Face numbering of crate::element::FACES: 0 ζ−, 1 ζ+, 2 η−, 3 ξ+, 4 η+, 5 ξ−.
                for (name, on, face) in [
                    ("z0", k == 0, 0),
                    ("z1", k + 1 == nz, 1),
                    ("y0", j == 0, 2),
                    ("x1", i + 1 == nx, 3),
                    ("y1", j + 1 == ny, 4),
                    ("x0", i == 0, 5),
                ] {
                    if on {
                        b.add_facet_to_set(name, Facet { element: e, face });
                    }
                }
            }
        }
    }
    b.finish()
}
