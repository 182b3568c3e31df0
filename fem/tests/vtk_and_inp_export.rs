//! The VTK and Abaqus/CalculiX `.inp` writers ([`fem::export`]): counts, NaN refusal, sets and
//! faces.

use fem::element::Formulation;
use fem::material::Material;
use nalgebra::Vector3;

use fem::export::*;
use fem::mesh::block::block;

#[test]
fn vtk_has_the_counts_and_rejects_nan() {
    let m = block([1.0, 1.0, 1.0], [2, 1, 1]);
    let u = vec![Vector3::new(1.0, 0.0, 0.0); m.n_nodes()];
    let p = vec![0.5; m.n_nodes()];
    let f = VtkFields {
        point_vectors: vec![("displacement_m", &u)],
        point_scalars: vec![("contact_pressure_pa", &p)],
        cell_scalars: vec![],
    };
    let s = vtk_string(&m, "t", &f).expect("valid");
    assert!(s.contains("POINTS 12 double"));
    assert!(s.contains("CELLS 2 18"));
    assert_eq!(
        s.matches("\n12\n").count() + usize::from(s.contains("CELL_TYPES 2\n12\n")),
        2
    );
    let bad = vec![f64::NAN; m.n_nodes()];
    let f2 = VtkFields {
        point_scalars: vec![("x", &bad)],
        ..Default::default()
    };
    assert!(vtk_string(&m, "t", &f2).is_err());
    let short = vec![0.0; 3];
    let f3 = VtkFields {
        point_scalars: vec![("x", &short)],
        ..Default::default()
    };
    assert!(vtk_string(&m, "t", &f3).is_err());
}

#[test]
fn inp_names_sets_and_faces() {
    let m = block([1.0, 1.0, 1.0], [2, 1, 1]);
    let model = InpModel {
        mesh: &m,
        material: Material::steel(),
        formulation: Formulation::Incompatible,
        held_sets: vec!["x0".into()],
        nodal_forces_n: vec![(1, 1, 10.0)],
        surfaces: vec!["x1".into()],
        heading: "test".into(),
    };
    let s = inp_string(&model).expect("valid");
    assert!(s.contains("*ELEMENT, TYPE=C3D8I, ELSET=EALL\n1, 1, 2, 5, 4, 7, 8, 11, 10\n"));
    // The x = 1 face of element 2 is local face 3 (ξ = +1), Abaqus S4.
    assert!(s.contains("*SURFACE, NAME=X1, TYPE=ELEMENT\n2, S4\n"));
    assert!(s.contains("X0, 1, 3, 0.0"));
    assert!(s.contains("*CLOAD\n2, 2, 1.000000000000e1\n"));
}
