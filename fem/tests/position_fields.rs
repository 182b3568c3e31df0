//! The FE fields of solved mesh positions (`fem::position_fields`): the displacement field is
//! the one the contact was solved with, the nodal contact forces balance the contact solution,
//! and the VTK files parse back with the bodies placed where they mesh. Coarse meshes (half the
//! default counts) and few positions keep each test to seconds in release mode.

use approx::assert_relative_eq;
use fem::cycle::face_gear::face_gear_mesh_cycle;
use fem::cycle::grid_forces::{grid_forces, Member};
use fem::cycle::spur::spur_mesh_cycle;
use fem::cycle::CycleSettings;
use fem::cycle::PositionResult;
use fem::fe_bodies::spur_fe_compliance;
use fem::fe_bodies::{face_gear_fe_bodies, spur_fe_bodies, FeBody};
use fem::mesh::settings::MeshSettings;
use fem::position_fields::{
    body_field, grid_normal_displacement_m, tributary_area_m2, write_face_gear_fields,
    write_spur_fields,
};
use geometry::{Design, FaceGearDrive, SpurPair};
use nalgebra::{DVector, Vector3};

fn spur_pair() -> (SpurPair, MeshSettings) {
    let text = include_str!("../../examples/spur-validation.toml");
    let mesh = match MeshSettings::from_toml_str(text) {
        Ok(m) => m.refined(0.5),
        Err(e) => panic!("{e}"),
    };
    match Design::from_toml_str(text, "spur-validation.toml") {
        Ok(Design::Spur(p)) => (p, mesh),
        other => panic!("spur-validation.toml is not a spur pair: {other:?}"),
    }
}

fn face_drive() -> (FaceGearDrive, MeshSettings) {
    let text = include_str!("../../examples/seed-helicopter.toml");
    let mesh = match MeshSettings::from_toml_str(text) {
        Ok(m) => m.refined(0.5),
        Err(e) => panic!("{e}"),
    };
    match Design::from_toml_str(text, "seed-helicopter.toml") {
        Ok(Design::FaceGear(d)) => (d, mesh),
        other => panic!("seed-helicopter.toml is not a face-gear drive: {other:?}"),
    }
}

/// A parsed legacy VTK unstructured grid: points, cell count, named point/cell arrays.
struct Vtk {
    title: String,
    points: Vec<Vector3<f64>>,
    cells: usize,
    vectors: Vec<(String, Vec<Vector3<f64>>)>,
    scalars: Vec<(String, Vec<f64>)>,
    cell_scalars: Vec<(String, Vec<f64>)>,
}

fn parse_vtk(path: &std::path::Path) -> Vtk {
    let text = match std::fs::read_to_string(path) {
        Ok(t) => t,
        Err(e) => panic!("{}: {e}", path.display()),
    };
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("# vtk DataFile Version 3.0"));
    let title = lines.next().unwrap_or_default().to_string();
    assert_eq!(lines.next(), Some("ASCII"));
    assert_eq!(lines.next(), Some("DATASET UNSTRUCTURED_GRID"));
    let num = |s: &str| -> f64 {
        let v: f64 = s.parse().unwrap_or(f64::NAN);
        assert!(
            v.is_finite(),
            "{}: value {s:?} is not finite",
            path.display()
        );
        v
    };
    let mut out = Vtk {
        title,
        points: Vec::new(),
        cells: 0,
        vectors: Vec::new(),
        scalars: Vec::new(),
        cell_scalars: Vec::new(),
    };
    let (mut n_points, mut in_cells) = (0usize, false);
    while let Some(line) = lines.next() {
        let w: Vec<&str> = line.split_whitespace().collect();
        match w.first().copied() {
            Some("POINTS") => {
                n_points = w[1].parse().unwrap_or(0);
                for _ in 0..n_points {
                    let v: Vec<f64> = lines
                        .next()
                        .unwrap_or_default()
                        .split_whitespace()
                        .map(num)
                        .collect();
                    assert_eq!(v.len(), 3);
                    out.points.push(Vector3::new(v[0], v[1], v[2]));
                }
            }
            Some("CELLS") => {
                out.cells = w[1].parse().unwrap_or(0);
                let size: usize = w[2].parse().unwrap_or(0);
                assert_eq!(size, 9 * out.cells);
                for _ in 0..out.cells {
                    let ids: Vec<usize> = lines
                        .next()
                        .unwrap_or_default()
                        .split_whitespace()
                        .map(|s| s.parse().unwrap_or(usize::MAX))
                        .collect();
                    assert_eq!(ids[0], 8);
                    assert!(ids[1..].iter().all(|&i| i < n_points));
                }
            }
            Some("CELL_TYPES") => {
                for _ in 0..out.cells {
                    assert_eq!(lines.next(), Some("12"));
                }
            }
            Some("POINT_DATA") => {
                assert_eq!(w[1].parse::<usize>().ok(), Some(n_points));
                in_cells = false;
            }
            Some("CELL_DATA") => {
                assert_eq!(w[1].parse::<usize>().ok(), Some(out.cells));
                in_cells = true;
            }
            Some("VECTORS") => {
                let v: Vec<Vector3<f64>> = (0..n_points)
                    .map(|_| {
                        let c: Vec<f64> = lines
                            .next()
                            .unwrap_or_default()
                            .split_whitespace()
                            .map(num)
                            .collect();
                        Vector3::new(c[0], c[1], c[2])
                    })
                    .collect();
                out.vectors.push((w[1].to_string(), v));
            }
            Some("SCALARS") => {
                assert_eq!(lines.next(), Some("LOOKUP_TABLE default"));
                let n = if in_cells { out.cells } else { n_points };
                let v: Vec<f64> = (0..n).map(|_| num(lines.next().unwrap_or("x"))).collect();
                if in_cells {
                    out.cell_scalars.push((w[1].to_string(), v));
                } else {
                    out.scalars.push((w[1].to_string(), v));
                }
            }
            Some(other) => panic!("{}: unexpected line {other:?}", path.display()),
            None => {}
        }
    }
    out
}

/// Largest edge of the body's loaded flank facets [m]: the mesh size where contact acts.
fn flank_mesh_size_m(body: &FeBody) -> f64 {
    let m = &body.body.mesh;
    body.flank_facets
        .iter()
        .map(|&f| {
            let x = m.facet_coords(f);
            (0..4)
                .map(|k| (x[k] - x[(k + 1) % 4]).norm())
                .fold(0.0, f64::max)
        })
        .fold(0.0, f64::max)
}

/// Bound on a contact point's distance to the plane of the nearest flank facet [m] (see the
/// placement checks).
const SAG_BOUND_M: f64 = 1e-4;

/// Distance [m] from x to the plane of the body's loaded-flank facet whose centre is nearest to
/// x, with the facet's nodes at `placed` (the positions read back from the VTK file).
fn distance_to_flank_m(placed: &[Vector3<f64>], body: &FeBody, x: &Vector3<f64>) -> f64 {
    let mut best = (f64::INFINITY, f64::INFINITY);
    for &f in &body.flank_facets {
        let n = body.body.mesh.facet_nodes(f).map(|i| placed[i]);
        let c = (n[0] + n[1] + n[2] + n[3]) * 0.25;
        let d = (x - c).norm();
        if d < best.0 {
            let normal = (n[2] - n[0]).cross(&(n[3] - n[1])).normalize();
            best = (d, normal.dot(&(x - c)).abs());
        }
    }
    best.1
}

/// The checks every position of both drives must pass; returns the largest relative
/// consistency error and the pinion moment of each position.
fn check_position(
    r: &PositionResult,
    bodies: [(&FeBody, &nalgebra::DMatrix<f64>, Member); 2],
) -> (f64, f64) {
    let total: f64 = r.points.iter().map(|p| p.force_n).sum();
    let mut worst: f64 = 0.0;
    let mut moment = f64::NAN;
    for (body, c, member) in bodies {
        let g = match grid_forces(&r.points, member, body.grid_loads.len(), r.position) {
            Ok(g) => g,
            Err(e) => panic!("{e}"),
        };
        let area = tributary_area_m2(body);
        let field = match body_field(body, &g, &area, r.position) {
            Ok(f) => f,
            Err(e) => panic!("{e}"),
        };
        // Consistency: the field's normal displacements at the grid loads are C·g. Both sides
        // come from the same Cholesky factor (C column by column in blocks of 64, the field in
        // one solve of the summed load) and C was symmetrized: round-off of a sparse solve,
        // ~1e-12 relative; 1e-9 leaves room and still catches any wrong sign, index or weight.
        let u = grid_normal_displacement_m(body, &field.displacement_m);
        let cg = c * DVector::from_column_slice(&g);
        let scale = cg.amax();
        assert!(scale > 0.0, "position {}: no load on a body", r.position);
        for (a, (&ua, &ca)) in u.iter().zip(cg.iter()).enumerate() {
            let e = (ua - ca).abs() / scale;
            worst = worst.max(e);
            assert!(
                e < 1e-9,
                "position {} grid {a}: u {ua:e} vs C·g {ca:e}",
                r.position
            );
        }
        // Equilibrium: Σ_n f_n = Σ_a g_a = Σ_i f_i: sums of O(10³) positive terms, round-off
        // 1e-15 each, so 1e-12 relative.
        let nodal: f64 = field.nodal_force_n.iter().sum();
        assert_relative_eq!(nodal, total, max_relative = 1e-12);
        if member == Member::Pinion {
            moment = fem::position_fields::axial_moment_n_m(body, &field);
        }
    }
    (worst, moment)
}

/// The spur validation pair (whole bodies, half the default mesh counts, 3 positions).
#[test]
fn spur_fields_are_the_solved_contact_and_parse_back() {
    let (pair, mesh) = spur_pair();
    let t0 = std::time::Instant::now();
    let bodies = match spur_fe_bodies(&pair, &mesh, [1, 1]) {
        Ok(b) => b,
        Err(e) => panic!("{e}"),
    };
    // The same bodies and grids as the table's compliance: identical matrices (the one meshing
    // and factorizing path, and GEAR_LOADED_FLANK agrees with the table's).
    let (pc, gc, _) = match spur_fe_compliance(&pair, &mesh, [1, 1]) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(
        pc.compliance_m_per_n,
        bodies.pinion_flank.compliance_m_per_n
    );
    assert_eq!(gc.compliance_m_per_n, bodies.gear_flank.compliance_m_per_n);
    eprintln!("bodies in {:.1} s", t0.elapsed().as_secs_f64());
    let torque = 500.0;
    let settings = CycleSettings {
        positions: 3,
        pinion_torque_n_m: torque,
        ..CycleSettings::spur_defaults()
    };
    let res = match spur_mesh_cycle(
        &pair,
        &bodies.pinion_flank,
        &bodies.gear_flank,
        pair.material.youngs_modulus_pa,
        pair.material.poisson_ratio,
        &settings,
    ) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let rb1 = pair.pinion.base_radius_m();
    for r in &res {
        let (worst, moment) = check_position(
            r,
            [
                (
                    &bodies.pinion,
                    &bodies.pinion_flank.compliance_m_per_n,
                    Member::Pinion,
                ),
                (
                    &bodies.gear,
                    &bodies.gear_flank.compliance_m_per_n,
                    Member::Gear,
                ),
            ],
        );
        let total: f64 = r.points.iter().map(|p| p.force_n).sum();
        eprintln!(
            "position {}: consistency {worst:.1e}, pinion moment {moment:.4} N·m (T_p {torque}), Σf·r_b1 {:.4} N·m, residual {:.1e}",
            r.position,
            total * rb1,
            r.residuals.max()
        );
        // Moment about the pinion axis: the contact forces resist the driving torque, so
        // M = −T_p. The solver holds Σ a_i f_i = T_p to its residual (1e-8) with a_i the exact
        // lever of point i; the FE forces act at the grid patches' nodes along the facets' mean
        // normals, whose lever about the axis is r_b1 of the true involute up to the faceting of
        // the flank (chord error (h/2)²/(2ρ) over the profile radius ρ ≈ 10 mm, h ≈ 1.5 mm
        // coarse facets: ≈ 3e-3 of the lever) and the bilinear spread of each point over four
        // patches (the lever is linear in the roll: exact on the interpolation). Measured:
        // 6.2e-4 at worst over the 3 positions; 2e-3 holds the faceting bound with margin and
        // catches a wrong sign, a lost tooth's force or a patch load at the wrong place.
        assert_relative_eq!(-moment, torque, max_relative = 2e-3);
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let written = match write_spur_fields(dir.path(), &bodies, &pair, &res, &|| {}) {
        Ok(w) => w,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(written.files.len(), 2 * res.len() + 2);
    for (r, s) in res.iter().zip(&written.positions) {
        // The writer's own sums (the same equilibrium as above, through its parallel loop).
        assert_relative_eq!(
            s.nodal_force_n[0],
            s.total_normal_force_n,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            s.nodal_force_n[1],
            s.total_normal_force_n,
            max_relative = 1e-12
        );
        let p = parse_vtk(&dir.path().join(format!("pinion_{:03}.vtk", r.position)));
        let g = parse_vtk(&dir.path().join(format!("gear_{:03}.vtk", r.position)));
        for (v, b) in [(&p, &bodies.pinion), (&g, &bodies.gear)] {
            assert_eq!(v.points.len(), b.body.mesh.n_nodes());
            assert_eq!(v.cells, b.body.mesh.n_elements());
            assert_eq!(v.vectors.len(), 1);
            assert_eq!(v.vectors[0].0, "displacement_m");
            assert_eq!(v.vectors[0].1.len(), v.points.len());
            let names: Vec<&str> = v.scalars.iter().map(|s| s.0.as_str()).collect();
            assert_eq!(
                names,
                [
                    "contact_pressure_pa",
                    "contact_force_n",
                    "stress_max_principal_pa",
                    "stress_min_principal_pa",
                    "stress_von_mises_pa"
                ]
            );
            assert!(v.scalars.iter().all(|s| s.1.len() == v.points.len()));
            assert_eq!(v.cell_scalars[0].0, "tooth");
            assert!(v.title.contains("units"));
            // The file's nodal forces (9 digits) add up to the position's total force.
            let f: f64 = v.scalars[1].1.iter().sum();
            assert_relative_eq!(f, s.total_normal_force_n, max_relative = 1e-8);
        }
        // Placement: the pinion's and the gear's nodes nearest to the most loaded contact
        // point (pair frame) lie within one flank mesh size of it (the point is on the pinion
        // flank or the gear's tip edge, its unloaded gap a few µm).
        let top = r
            .points
            .iter()
            .max_by(|a, b| a.force_n.total_cmp(&b.force_n))
            .expect("loaded points");
        for (v, b) in [(&p, &bodies.pinion), (&g, &bodies.gear)] {
            let x = top.point_m.coords;
            let d = v
                .points
                .iter()
                .map(|y| (y - x).norm())
                .fold(f64::INFINITY, f64::min);
            let h = flank_mesh_size_m(b);
            eprintln!(
                "position {}: nearest node {d:.2e} m, mesh size {h:.2e} m",
                r.position
            );
            assert!(
                d < h,
                "nearest node {d} m from the contact, mesh size {h} m"
            );
            // Sharper: the point lies on the body's faceted flank, off the plane of its
            // nearest facet by the unloaded gap (µm) plus the facet's chord sag (h²/(8ρ), ρ ≳
            // 5 mm: ≲ 0.1 mm for these facets); a wrong pose or tooth misses by millimetres.
            let off = distance_to_flank_m(&v.points, b, &x);
            eprintln!("position {}: {off:.2e} m off the flank", r.position);
            assert!(off < SAG_BOUND_M, "{off} m off the flank");
        }
    }
    // The series lists every position with its mesh phase.
    let series = std::fs::read_to_string(dir.path().join("pinion.vtk.series")).expect("series");
    assert!(series.contains("\"file-series-version\""));
    for r in &res {
        assert!(series.contains(&format!("\"pinion_{:03}.vtk\"", r.position)));
    }
    eprintln!("total {:.1} s", t0.elapsed().as_secs_f64());
}

/// The seed face-gear drive at 0.1 mm float (pinion body + face-gear sector, half the default
/// mesh counts, 2 positions): the same checks, the face gear placed at the held angle.
#[test]
fn face_gear_fields_are_the_solved_contact_and_parse_back() {
    let (mut drive, mesh) = face_drive();
    drive.misalignment.float_offset_m = 1e-4;
    let t0 = std::time::Instant::now();
    let bodies = match face_gear_fe_bodies(&drive, &mesh, 1) {
        Ok(b) => b,
        Err(e) => panic!("{e}"),
    };
    eprintln!("bodies in {:.1} s", t0.elapsed().as_secs_f64());
    let torque = 400.0;
    let settings = CycleSettings {
        positions: 2,
        pinion_torque_n_m: torque,
        ..CycleSettings::face_gear_defaults()
    };
    let res = match face_gear_mesh_cycle(
        &drive,
        &bodies.pinion_flank,
        &bodies.face_flank,
        &settings,
        &|| {},
    ) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let base: Vec<PositionResult> = res.iter().map(|r| r.base.clone()).collect();
    for r in &base {
        let (worst, moment) = check_position(
            r,
            [
                (
                    &bodies.pinion,
                    &bodies.pinion_flank.compliance_m_per_n,
                    Member::Pinion,
                ),
                (
                    &bodies.face_gear,
                    &bodies.face_flank.compliance_m_per_n,
                    Member::Gear,
                ),
            ],
        );
        eprintln!(
            "position {}: consistency {worst:.1e}, pinion moment {moment:.4} N·m (T_p {torque}), residual {:.1e}",
            r.position,
            r.residuals.max()
        );
        // The pinion drives with its right flank here; the forces resist the drive: |M| = T_p
        // within the faceting of the flank (as for the spur pair; measured 6.6e-4).
        assert_relative_eq!(moment.abs(), torque, max_relative = 2e-3);
    }
    let dir = tempfile::tempdir().expect("temp dir");
    let written = match write_face_gear_fields(dir.path(), &bodies, &drive, &res, &|| {}) {
        Ok(w) => w,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(written.files.len(), 2 * base.len() + 2);
    for r in &base {
        let p = parse_vtk(&dir.path().join(format!("pinion_{:03}.vtk", r.position)));
        let g = parse_vtk(&dir.path().join(format!("face_gear_{:03}.vtk", r.position)));
        let top = r
            .points
            .iter()
            .max_by(|a, b| a.force_n.total_cmp(&b.force_n))
            .expect("loaded points");
        for (v, b) in [(&p, &bodies.pinion), (&g, &bodies.face_gear)] {
            assert_eq!(v.points.len(), b.body.mesh.n_nodes());
            assert_eq!(v.cells, b.body.mesh.n_elements());
            assert_eq!(v.vectors[0].1.len(), v.points.len());
            assert!(v.scalars.iter().all(|s| s.1.len() == v.points.len()));
            let x = top.point_m.coords;
            let d = v
                .points
                .iter()
                .map(|y| (y - x).norm())
                .fold(f64::INFINITY, f64::min);
            let h = flank_mesh_size_m(b);
            eprintln!(
                "position {}: nearest node {d:.2e} m, mesh size {h:.2e} m",
                r.position
            );
            assert!(
                d < h,
                "nearest node {d} m from the contact, mesh size {h} m"
            );
            // Sharper: the point lies on the body's faceted flank, off the plane of its
            // nearest facet by the unloaded gap (µm) plus the facet's chord sag (h²/(8ρ), ρ ≳
            // 5 mm: ≲ 0.1 mm for these facets); a wrong pose or tooth misses by millimetres.
            let off = distance_to_flank_m(&v.points, b, &x);
            eprintln!("position {}: {off:.2e} m off the flank", r.position);
            assert!(off < SAG_BOUND_M, "{off} m off the flank");
        }
    }
    eprintln!("total {:.1} s", t0.elapsed().as_secs_f64());
}

/// The nodal pressure's definition on a closed form: a uniform pressure p over every grid
/// patch (grid force g_a = p·A_a, A_a the patch's area) must read p_n = p at every node of the
/// loaded flanks, because the patches tile exactly the flank facets whose consistent areas make
/// the tributary areas (Σ_a A_a·v_an = A_n). Both drives' grids are one facet per patch here.
#[test]
fn uniform_patch_pressure_reads_back_exactly_at_the_nodes() {
    let (pair, mesh) = spur_pair();
    let spur = match spur_fe_bodies(&pair, &mesh, [1, 1]) {
        Ok(b) => b,
        Err(e) => panic!("{e}"),
    };
    let (drive, fmesh) = face_drive();
    let face = match face_gear_fe_bodies(&drive, &fmesh, 1) {
        Ok(b) => b,
        Err(e) => panic!("{e}"),
    };
    let p = 1.0e8; // Pa
    for body in [&spur.pinion, &spur.gear, &face.pinion, &face.face_gear] {
        let m = &body.body.mesh;
        // A_a: the area of the flank facet whose nodes the patch load spreads over.
        let area_of = |lp: &fem::solve::LoadPoint| -> f64 {
            let mut nodes: Vec<usize> = lp.weights.iter().map(|w| w.0).collect();
            nodes.sort_unstable();
            let f = body
                .flank_facets
                .iter()
                .find(|&&f| {
                    let mut n = m.facet_nodes(f).to_vec();
                    n.sort_unstable();
                    n == nodes
                })
                .expect("each patch is one flank facet");
            m.facet_normal_area(*f).1
        };
        let g: Vec<f64> = body.grid_loads.iter().map(|lp| p * area_of(lp)).collect();
        assert_eq!(g.len(), body.flank_facets.len());
        let area = tributary_area_m2(body);
        let field = match body_field(body, &g, &area, 0) {
            Ok(f) => f,
            Err(e) => panic!("{e}"),
        };
        let on_flank = area.iter().filter(|&&a| a > 0.0).count();
        assert!(on_flank > 100, "{on_flank} flank nodes");
        for (n, &a) in area.iter().enumerate() {
            if a > 0.0 {
                // Sums of ≤ 4 facet contributions in another order: round-off, 1e-12.
                assert_relative_eq!(field.contact_pressure_pa[n], p, max_relative = 1e-12);
            } else {
                assert_eq!(field.contact_pressure_pa[n], 0.0);
            }
        }
    }
}

/// The contact points' VTK file: one vertex per loaded point with its pressure and force, in
/// the order given (what `facegear stiffness --vtk` writes as `contact_MMM.vtk`).
#[test]
fn contact_points_vtk_holds_each_point_with_its_pressure_and_force() {
    use fem::contact::CandidateOnGrids;
    use fem::cycle::ContactPointResult;
    let point = |x: f64, force_n: f64, pressure_pa: f64| ContactPointResult {
        point_m: nalgebra::Point3::new(x, 0.02, -0.001),
        force_n,
        pressure_pa,
        pinion_tooth: 0,
        grid: CandidateOnGrids {
            pinion_weights: Vec::new(),
            gear_weights: Vec::new(),
            group: 0,
            local_m: [0.0; 2],
            patch_m: [1e-4; 2],
            profile_row: None,
        },
    };
    let s = fem::position_fields::contact_points_vtk(&[
        point(0.01, 12.5, 8.0e8),
        point(0.011, 3.0, 2.5e8),
    ]);
    let lines: Vec<&str> = s.lines().collect();
    assert_eq!(lines[3], "DATASET POLYDATA");
    assert_eq!(lines[4], "POINTS 2 double");
    assert_eq!(lines[5], "1.000000000e-2 2.000000000e-2 -1.000000000e-3");
    assert_eq!(lines[7], "VERTICES 2 4");
    assert_eq!(&lines[8..10], ["1 0", "1 1"]);
    let at = |name: &str| {
        lines
            .iter()
            .position(|l| l.contains(name))
            .expect("the array is in the file")
    };
    let p = at("contact_pressure_pa");
    assert_eq!(&lines[p + 2..p + 4], ["8.000000e8", "2.500000e8"]);
    let f = at("contact_force_n");
    assert_eq!(&lines[f + 2..f + 4], ["1.250000e1", "3.000000e0"]);
    assert_eq!(lines.len(), f + 4);
}
