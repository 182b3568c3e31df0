//! The 8-node brick ([`fem::element::hex8`]): a symmetric stiffness with six rigid modes, the
//! exact volume of a box, outward face normals.

use nalgebra::{SMatrix, Vector3};

use approx::assert_relative_eq;
use fem::element::hex8::*;
use fem::material::Material;

fn distorted() -> Hex8 {
    let mut coords = CORNERS.map(|c| Vector3::new(c[0], c[1], c[2]));
    let shifts = [
        [0.1, -0.05, 0.02],
        [0.3, 0.1, -0.1],
        [-0.1, 0.2, 0.05],
        [0.05, -0.1, 0.1],
        [-0.2, 0.1, 0.0],
        [0.1, 0.0, 0.2],
        [0.25, 0.3, -0.1],
        [0.0, -0.15, 0.1],
    ];
    for (c, s) in coords.iter_mut().zip(shifts) {
        *c = Vector3::new(
            c[0] * 2e-3 + s[0] * 1e-3,
            c[1] * 1e-3 + s[1] * 1e-3,
            c[2] * 3e-3 + s[2] * 1e-3,
        );
    }
    Hex8 { coords }
}

fn rigid_modes(h: &Hex8) -> Vec<SMatrix<f64, 24, 1>> {
    let mut modes = Vec::new();
    for k in 0..3 {
        let mut m = SMatrix::<f64, 24, 1>::zeros();
        for a in 0..8 {
            m[3 * a + k] = 1.0;
        }
        modes.push(m);
    }
    for k in 0..3 {
        let mut axis = Vector3::zeros();
        axis[k] = 1.0;
        let mut m = SMatrix::<f64, 24, 1>::zeros();
        for a in 0..8 {
            let u = axis.cross(&h.coords[a]);
            for i in 0..3 {
                m[3 * a + i] = u[i];
            }
        }
        modes.push(m);
    }
    modes
}

#[test]
fn element_stiffness_is_symmetric_with_six_rigid_modes() {
    let h = distorted();
    let d = Material::steel().elasticity();
    for f in [Formulation::Incompatible, Formulation::Standard] {
        let k = h.stiffness(&d, f).expect("valid element");
        let scale = k.amax();
        // Symmetric to round-off of a 24×24 sum of products: 1e-13 of the largest entry.
        assert!((k - k.transpose()).amax() <= 1e-13 * scale);
        for m in rigid_modes(&h) {
            let r = k * m;
            // A rigid mode stores no energy: K m vanishes to round-off relative to |K||m|.
            assert!(
                r.amax() <= 1e-11 * scale * m.amax(),
                "{f:?}: {}",
                r.amax() / scale
            );
        }
        // The other 18 eigenvalues are positive: exactly six zero modes.
        let eig = k.symmetric_eigenvalues();
        let mut ev: Vec<f64> = eig.iter().copied().collect();
        ev.sort_by(f64::total_cmp);
        assert!(ev[5].abs() <= 1e-10 * scale);
        assert!(
            ev[6] > 1e-4 * scale,
            "seventh eigenvalue {:e} of {:e}",
            ev[6],
            scale
        );
    }
}

#[test]
fn volume_of_a_box_is_exact() {
    let h = Hex8 {
        coords: CORNERS.map(|c| Vector3::new(c[0] * 1.5, c[1] * 0.5, c[2])),
    };
    // 3 × 1 × 2 box: the trilinear map is exact, so only round-off.
    assert_relative_eq!(h.volume(), 6.0, max_relative = 1e-14);
    assert_relative_eq!(h.min_jacobian().1, 0.75, max_relative = 1e-14);
}

#[test]
fn outward_face_normals() {
    let h = distorted();
    let c = h.position([0.0; 3]);
    for f in FACES {
        let x = f.map(|a| h.coords[a]);
        let n = face_area_vector(&x, [0.0, 0.0]);
        let fc = (x[0] + x[1] + x[2] + x[3]) * 0.25;
        assert!(n.dot(&(fc - c)) > 0.0);
    }
}
