//! Root stress and contact pressure against their references (issue 12, item 3):
//! the tooth-like cantilever against beam theory with ISO 6336-3's Y_S, and the spur
//! validation case against ISO 6336-3 σ_F0 (root) and ISO 6336-2 σ_H0 (contact).

use fem::cycle::spur::spur_mesh_cycle;
use fem::cycle::CycleSettings;
use fem::mesh::settings::MeshSettings;
use fem::reference::iso6336_strength::nominal_stresses;
use fem::stress::cycle::CycleStress;
use fem::stress::samples::FilletedCantilever;
use geometry::Design;

/// The end-loaded cantilever (L = 100 mm, h = b = 10 mm, 1 kN, 40 × 4 × 4 C3D8I): at mid-span,
/// five heights from the clamp, the recovered bending stress at the top and bottom fibres
/// against the elasticity solution σ_xx = ∓6P(L − x)/(b h²) (Timoshenko & Goodier §21: linear in
/// x and y, exact away from the ends). Band 1 %: the clamp's disturbance decays over about one
/// height, and the element bends exactly in pure bending; what is left is the shear's
/// parasitic part on four elements over the height.
#[test]
fn cantilever_bending_stress_against_the_elasticity_solution() {
    use fem::boundary::Constraints;
    use fem::element::Formulation;
    use fem::samples::Cantilever;
    use fem::solve::FactorizedBody;
    let c = Cantilever::reference([40, 4, 4]);
    let mesh = c.mesh();
    let mut cons = Constraints::free(mesh.n_nodes());
    cons.hold_set(&mesh, "x0").expect("clamp");
    let loads: Vec<_> = c
        .unit_tip_loads(&mesh)
        .expect("tip")
        .into_iter()
        .map(|(p, s)| (p, s * c.force_n))
        .collect();
    let body = FactorizedBody::new(
        mesh.clone(),
        c.material,
        Formulation::Incompatible,
        &cons,
        faer::Par::Seq,
    )
    .expect("factorizes");
    let u = body.displacement(&loads).expect("solves");
    let sigma =
        fem::stress::recovery::nodal_stress(&mesh, &c.material, Formulation::Incompatible, &u)
            .expect("stress");
    let x = 0.5 * c.length_m;
    let exact = 6.0 * c.force_n * (c.length_m - x) / (c.width_m * c.height_m.powi(2));
    let mut seen = 0;
    for (n, p) in mesh.nodes_m.iter().enumerate() {
        if (p.x - x).abs() > 1e-9 {
            continue;
        }
        let want = if p.y.abs() < 1e-9 {
            exact
        } else if (p.y - c.height_m).abs() < 1e-9 {
            -exact
        } else {
            continue;
        };
        seen += 1;
        let got = sigma[n][0];
        assert!((got / want - 1.0).abs() < 0.01, "{got} vs {want} at {p:?}");
    }
    assert_eq!(seen, 10); // 5 nodes across the width on each fibre
}

/// The tooth-like cantilever with fillets ([`FilletedCantilever::tooth_like`]: s = 4 mm,
/// h_t = 6 mm, ρ = 1 mm, b = 8 mm, 1 kN lateral tip load): the largest σ₁ on the tension fillet
/// converges (every count ×2 and the fillet's elements ×2: change < 3 %) and is antisymmetric
/// with the compression fillet (pure bending at the root: |σ₃| = σ₁ within 1 %); against beam
/// theory with ISO 6336-3's Y_S at the 30° section the converged FE is about 21 % higher, which
/// is printed here: this slender straight tooth under a purely lateral load is outside the
/// gear-tooth family Y_S is fitted to. The like-with-like check against ISO is the basic-rack
/// tooth of `rack_tooth_root_stress.rs` (within 1 % of σ_F0), which also takes the 21 % apart.
#[test]
fn filleted_cantilever_root_stress_converges() {
    let c = FilletedCantilever::tooth_like();
    let r = c.solve().expect("solves");
    let fine = FilletedCantilever {
        fillet_elements: 24,
        refine: 2,
        ..c
    }
    .solve()
    .expect("solves");
    let iso = r.nominal_pa * r.stress_correction_factor;
    let change = fine.fe_tension_pa / r.fe_tension_pa - 1.0;
    println!(
        "cantilever: FE sigma1 {:.2} MPa ({} dofs), refined {:.2} MPa ({} dofs, {:+.2} %); sigma3 {:.2} MPa; nominal 6Fh_F/(b s_F^2) {:.2} MPa x Y_S {:.4} = {:.2} MPa; refined FE / ISO {:.4}, FE K {:.4}",
        r.fe_tension_pa * 1e-6,
        r.dofs,
        fine.fe_tension_pa * 1e-6,
        fine.dofs,
        100.0 * change,
        r.fe_compression_pa * 1e-6,
        r.nominal_pa * 1e-6,
        r.stress_correction_factor,
        iso * 1e-6,
        fine.fe_tension_pa / iso,
        fine.fe_tension_pa / r.nominal_pa
    );
    assert!(r.fe_tension_pa.is_finite() && r.fe_tension_pa > 0.0);
    assert!(change.abs() < 0.03, "{change}");
    assert!((-r.fe_compression_pa / r.fe_tension_pa - 1.0).abs() < 0.01);
}

/// The spur validation case (`examples/spur-validation.toml`, its own mesh, whole bodies,
/// 20 positions, 500 N·m): the largest root stress over the cycle of each member against ISO
/// 6336-3 Method B σ_F0 = F_t/(b m) Y_F Y_S (load at the outer point of single contact), band
/// ±10 %; the contact pressure where a pair passes the pitch point against Hertz with that
/// pair's own load (band ±10 %) and against ISO 6336-2 σ_H0 (band ±15 %). The README's
/// "Stresses" explains the differences. About 10 s of the suite (one run of the case).
#[test]
fn spur_validation_case_against_iso_6336() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/spur-validation.toml"
    );
    let text = std::fs::read_to_string(path).expect("example config");
    let Ok(Design::Spur(pair)) = Design::from_toml_str(&text, path) else {
        panic!("spur-validation.toml is not a spur pair");
    };
    let mesh = MeshSettings::from_toml_str(&text).expect("[fem]");
    let bodies = fem::fe_bodies::spur_fe_bodies(&pair, &mesh, [1, 1]).expect("FE bodies");
    let settings = CycleSettings {
        positions: 20,
        pinion_torque_n_m: 500.0,
        ..CycleSettings::spur_defaults()
    };
    let res = spur_mesh_cycle(
        &pair,
        &bodies.pinion_flank,
        &bodies.gear_flank,
        pair.material.youngs_modulus_pa,
        pair.material.poisson_ratio,
        &settings,
    )
    .expect("cycle");
    let stress = CycleStress::new(&bodies.pinion, &bodies.gear)
        .expect("operators")
        .positions(&bodies.pinion, &bodies.gear, &res)
        .expect("stresses");
    let iso = nominal_stresses(&pair, 500.0).expect("ISO");
    let max_p = stress
        .iter()
        .map(|s| s.pinion.tension_pa)
        .fold(0.0, f64::max);
    let max_g = stress.iter().map(|s| s.gear.tension_pa).fold(0.0, f64::max);
    let (rp, rg) = (max_p / iso.root_stress_pa[0], max_g / iso.root_stress_pa[1]);
    println!(
        "root: FE {:.1} / {:.1} MPa, ISO sigma_F0 {:.1} / {:.1} MPa ({:+.2} %, {:+.2} %)",
        max_p * 1e-6,
        max_g * 1e-6,
        iso.root_stress_pa[0] * 1e-6,
        iso.root_stress_pa[1] * 1e-6,
        100.0 * (rp - 1.0),
        100.0 * (rg - 1.0)
    );
    assert!((rp - 1.0).abs() < 0.10 && (rg - 1.0).abs() < 0.10);
    // The stress is linear in the load: σ/W is the same order at every position, and every
    // row's tension is positive and its compression negative.
    for s in &stress {
        assert!(s.pinion.tension_pa > 0.0 && s.pinion.compression_pa < 0.0);
        assert!(s.gear.tension_pa > 0.0 && s.gear.compression_pa < 0.0);
    }
    // The pair closest to the pitch point (its load-weighted contact radius on the pinion), and
    // its largest patch pressure in the middle half of the face width: Hertz's line contact is
    // the plane solution, which holds away from the face ends (at the ends of equal-length
    // bodies the pressure rises: that peak is the table's max_contact_pressure_pa, reported
    // beside it).
    let r1 = pair.pinion.pitch_radius_m();
    let b = pair.pinion.face_width_m;
    let mut best: Option<(f64, f64, f64, f64)> = None; // (|R − r1|, pair force, mid, max)
    for r in &res {
        for &(k, f) in &r.tooth_force_n {
            let pts: Vec<_> = r.points.iter().filter(|p| p.pinion_tooth == k).collect();
            if pts.is_empty() || f <= 0.0 {
                continue;
            }
            let rad = pts
                .iter()
                .map(|p| p.force_n * p.point_m.coords.xy().norm())
                .sum::<f64>()
                / f;
            let mid = pts
                .iter()
                .filter(|p| p.point_m.z.abs() < 0.25 * b)
                .map(|p| p.pressure_pa)
                .fold(0.0, f64::max);
            let pmax = pts.iter().map(|p| p.pressure_pa).fold(0.0, f64::max);
            if best.is_none_or(|b| (rad - r1).abs() < b.0) {
                best = Some(((rad - r1).abs(), f, mid, pmax));
            }
        }
    }
    let (dr, f_pair, p_fe, p_edge) = best.expect("a loaded pair");
    let a_w = pair.working_pressure_angle_rad().expect("angle");
    let u = f64::from(pair.gear.teeth) / f64::from(pair.pinion.teeth);
    let d1 = 2.0 * r1;
    let hertz = iso.zone_factor
        * iso.elasticity_factor_sqrt_pa
        * (f_pair * a_w.cos() / (d1 * b) * (u + 1.0) / u).sqrt();
    println!(
        "contact at the pitch point (contact radius {:.3} mm off): FE {:.1} MPa mid-face ({:.1} MPa at the face ends), Hertz with the pair's {:.0} N {:.1} MPa ({:+.2} %), ISO sigma_H0 {:.1} MPa ({:+.2} %)",
        dr * 1e3,
        p_fe * 1e-6,
        p_edge * 1e-6,
        f_pair,
        hertz * 1e-6,
        100.0 * (p_fe / hertz - 1.0),
        iso.contact_stress_pa * 1e-6,
        100.0 * (p_fe / iso.contact_stress_pa - 1.0)
    );
    // 20 positions sample the path of contact every p_b/20 = 0.59 mm, i.e. the contact radius
    // every ≈ 0.2 mm near the pitch point (× sin α_w): the nearest pair is within that.
    assert!(dr < 0.2e-3, "{dr}");
    assert!((p_fe / hertz - 1.0).abs() < 0.10);
    assert!((p_fe / iso.contact_stress_pa - 1.0).abs() < 0.15);
}
