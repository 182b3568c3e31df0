//! facegear `fem`: the mesh stiffness of gear pairs by three-dimensional finite elements and
//! static contact by influence coefficients, and the stiffness table that `dynamics` reads.
//!
//! # Method
//!
//! 1. **Meshes** ([`mesh`]): structured hexahedral meshes that follow the tooth surfaces of
//!    `geometry`. A spur body ([`mesh::spur::spur_body`]) is built from the rack-generated
//!    transverse profile (involute, trochoidal fillet, root land) tooth pitch by tooth pitch
//!    (a tooth block over a rim block, graded toward the flanks), extruded along the face
//!    width; whole (every tooth, fine on the teeth that come into contact, conforming coarse
//!    teeth elsewhere) or a sector cut through the middles of the tooth spaces. A face-gear
//!    sector ([`mesh::face_gear::face_gear_sector`]) stacks sections of the shaper-generated
//!    teeth across the toothed annulus on a rim whose base is held. Density: the `[fem]` keys of
//!    [`mesh::settings::MeshSettings`].
//! 2. **Element** ([`element::hex8`]): the 8-node brick with the nine Wilson–Taylor incompatible
//!    modes, Taylor-corrected (Abaqus/CalculiX C3D8I), 2×2×2 Gauss, statically condensed:
//!    bending accuracy close to the 20-node brick at a third of its dofs.
//! 3. **Assembly and solution** ([`assembly`], [`boundary`], [`solve`]): K_ff (held dofs
//!    eliminated) assembled directly into the upper triangle of a faer CSC matrix and factorized
//!    once per body by faer's sparse Cholesky (AMD ordering, supernodal); a
//!    [`solve::FactorizedBody`] then gives compliance (influence-coefficient) matrices at surface
//!    load points with many right-hand sides per solve, and displacement fields.
//! 4. **Contact** ([`contact`]): the influence-coefficient method (Conry & Seireg; Vijayakar's
//!    split into a coarse FE compliance and an analytic near field), solved exactly by an
//!    active set. Each body's compliance on a coarse flank grid ([`contact::FlankCompliance`]
//!    for a spur flank, [`contact::FaceFlankCompliance`] at the face gear's flank facets) is
//!    computed once ([`fe_bodies`]) and does not depend on the mesh position or the float; at
//!    each position [`contact::candidate_compliance`] interpolates it at the contact candidates
//!    and adds the Love near field.
//! 5. **Mesh cycles** ([`cycle`]): [`cycle::spur`] runs the spur cycle (candidates on the whole
//!    active flank and both tip edges, gaps in closed form), [`cycle::face_gear`] the face-gear
//!    cycle (axial strips through the TCA point, the pinion's tip edge and the face gear's top
//!    edge; gaps from `geometry`'s `gap_m` and `face_top_edge_gap`); both solve each position
//!    through the one candidate solve and result of [`cycle`] and write k_m(t) as the table of
//!    [`cycle::table`]. [`position_fields`] puts a solved position's contact forces back on the
//!    FE bodies (displacement and nodal pressure, VTK for ParaView). Tooth modifications
//!    (`geometry::modification`) enter the initial gaps of both cycles (the spur pair's modified
//!    pinion point in closed form, the face gear's `modified_gap_root` and top edge), so the
//!    tables' `unloaded_te_m` is the unloaded TE of the modified flanks; [`loaded_te`] sums the
//!    loaded TE over load from cycles solved on the one compliance, and [`relief_map`] the
//!    peak-to-peak loaded TE over a grid of tip reliefs (the sizing map) on it.
//! 6. **Jobs** ([`job`]): [`job::stiffness::run_stiffness`] is the stiffness job of `facegear
//!    stiffness` (floats × torques on one compliance, FE or analytic), reporting its stages to a
//!    [`progress::Observer`]; one 1-D minimiser serves every module ([`minimum`], Brent, shared with the geometry crate).
//! 7. **Stresses** ([`stress`]): the tooth-root stress of both members at every position (one
//!    displacement solve per body for all positions, Gauss-point stress extrapolated and
//!    averaged at the fillet nodes) and the stress fields of `--vtk`.
//! 8. **References beside the FE** ([`mod@reference`], none of which builds an FE body):
//!    [`reference::analytic`] (potential-energy mesh stiffness), [`reference::iso6336`]
//!    (ISO 6336-1 Method B), [`reference::iso6336_strength`] (ISO 6336-3 σ_F0 with Y_F, Y_S;
//!    ISO 6336-2 σ_H0), [`reference::validate`] and [`reference::iso_comparison`] (comparison
//!    with published curves and with ISO), [`reference::torque_split`]; and [`samples`] (patch
//!    test, cantilever against Timoshenko), [`export`] (VTK for ParaView, Abaqus/CalculiX `.inp`
//!    to cross-check in an independent solver).
//!
//! | item | what it is |
//! |---|---|
//! | [`mesh::HexMesh`] | nodes (m), 8-node connectivity, named node and facet sets |
//! | [`element::Hex8`], [`element::Formulation`] | the brick and its kinematics (C3D8I / C3D8) |
//! | [`material::Material`] | isotropic linear elasticity (E, ν) |
//! | [`boundary::Constraints`] | held dofs (bore tied to a held rigid hub, face-gear base) |
//! | [`solve::FactorizedBody`] | mesh + Cholesky factor: `compliance(&[LoadPoint])`, `displacement` |
//! | [`solve::LoadPoint`] | a unit force spread on nodes (node, facet point, facet patch) |
//! | [`contact::ContactProblem`] | C, gaps, approach, load: one mesh position |
//! | [`cycle::PositionResult`] | one solved mesh position: k_m, TEs, tooth forces, loaded points |
//! | [`job::stiffness::StiffnessRequest`] | design, mesh, positions, floats, torques, method → [`job::stiffness::StiffnessRun`] |
//!
//! # Conventions
//!
//! - SI units everywhere (m, N, Pa, rad); compliance in m/N, stiffness in N/m.
//! - Frames: each body in its own `geometry` frame (spur: z the axis, tooth 0 centred on +y;
//!   face gear: S_2, tooth 0 centred on x_2); tooth k is tooth 0 turned by +2πk/N about the
//!   axis.
//! - Element node order and faces as VTK_HEXAHEDRON / Abaqus C3D8 (faces S1..S6); facet normals
//!   point out of the material.
//! - A held rigid hub holds the bore nodes; the rigid rotation of the hub is the contact
//!   problem's rigid approach, not an FE dof ([`boundary::rigid_rotation_displacement`]).
//! - k_m is the normal contact force over the normal approach of the flanks (the dynamics spec).
//!
//! # References
//!
//! - E. L. Wilson, R. L. Taylor, W. P. Doherty, J. Ghaboussi, "Incompatible displacement models",
//!   in Numerical and Computer Methods in Structural Mechanics, Academic Press 1973; R. L. Taylor,
//!   P. J. Beresford, E. L. Wilson, Int. J. Numer. Methods Eng. 10 (1976) 1211–1219.
//! - T. F. Conry, A. Seireg, J. Appl. Mech. 38 (1971) 387–392; S. Vijayakar, Int. J. Numer.
//!   Methods Eng. 31 (1991) 525–545.
//! - F. L. Litvin, A. Fuentes, Gear Geometry and Applied Theory, 2nd ed., CUP 2004 (the surfaces).
//! - S. P. Timoshenko, J. N. Goodier, Theory of Elasticity; G. R. Cowper, J. Appl. Mech. 33
//!   (1966) 335–340 (the cantilever reference).
//! - ISO 6336-1:2019 Method B.
#![warn(missing_docs)]
pub mod assembly;
pub mod boundary;
pub mod contact;
pub mod cycle;
pub mod element;
pub mod error;
pub mod export;
pub mod export_ccx;
pub mod export_contact;
pub mod export_contact_face_gear;
pub mod export_crosscheck;
pub mod fe_bodies;
pub mod job;
pub mod loaded_te;
pub mod lte_extrema;
pub mod material;
pub mod mesh;
/// The workspace's one 1-D minimiser (Brent), from the geometry crate, where the unloaded contact of
/// modified flanks uses it too.
pub use geometry::minimum;
pub mod params;
pub mod position_fields;
pub mod progress;
pub mod quadrature;
pub mod reference;
pub mod relief_map;
pub mod samples;
pub mod single_loads;
pub mod single_pair;
pub mod solve;
pub mod stress;
pub mod table_meta;
