//! Tests of the spur mesh cycle (`fem::cycle::spur`): the pitch-point contact, the half-space cycle and
//! the FE cycle against ISO 6336-1.

use fem::contact::FlankCompliance;
use fem::cycle::spur_gaps::Spur;
use fem::cycle::CycleSettings;

use fem::cycle::spur::*;
use fem::cycle::table::cycle_table;
use fem::fe_bodies::spur_fe_compliance;
use geometry::spur::SpurGearDesign;

use crate::example_designs::spur_validation_pair as validation_pair;

fn half_space_flank(g: &SpurGearDesign, teeth: std::ops::RangeInclusive<i32>) -> FlankCompliance {
    let (tf, ta) = (g.form_roll_rad(), g.tip_roll_rad());
    let rolls: Vec<f64> = (0..=10).map(|i| tf + (ta - tf) * i as f64 / 10.0).collect();
    let zs: Vec<f64> = (0..=6).map(|i| -0.01 + 0.02 * i as f64 / 6.0).collect();
    FlankCompliance::half_space(
        g.base_radius_m(),
        teeth.collect(),
        g.teeth,
        rolls,
        zs,
        206e9,
        0.3,
    )
}

/// On the line of centres' symmetric position (φ₁ = φ₂ = 0) the pinion's loaded flank and the
/// gear's loaded flank touch where the line of action crosses them, and turning the pinion
/// forward (gear held) closes the gap at the rate r_b1 (involute: the normal is tangent to
/// the base circle).
#[test]
fn mating_flank_touches_at_the_pitch_point() {
    let pair = validation_pair();
    let spur = Spur::new(&pair);
    let mut best = (f64::INFINITY, 0.0, 0);
    for s in 0..=2000 {
        let t = pair.pinion.form_roll_rad()
            + (pair.pinion.tip_roll_rad() - pair.pinion.form_roll_rad()) * s as f64 / 2000.0;
        for j in -2..=2 {
            if let Ok(Some((d, _))) = spur.pinion_gap([0.0, 0.0], 0, t, 0.0, j) {
                if d.abs() < best.0.abs() {
                    best = (d, t, j);
                }
            }
        }
    }
    // Zero backlash, perfect involutes: the gap closes to the sampling resolution
    // (Δt = 3e-4 rad: the curvature term (r_b Δt)²/(2R*) < 1e-7 m).
    assert!(best.0.abs() < 1e-7, "closest gap {best:?}");
    let (t, j) = (best.1, best.2);
    let eps = 1e-6;
    let hp = spur
        .pinion_gap([eps, 0.0], 0, t, 0.0, j)
        .ok()
        .flatten()
        .map(|v| v.0)
        .unwrap_or(f64::NAN);
    let hm = spur
        .pinion_gap([-eps, 0.0], 0, t, 0.0, j)
        .ok()
        .flatten()
        .map(|v| v.0)
        .unwrap_or(f64::NAN);
    let a = (hm - hp) / (2.0 * eps);
    // a = r_b1 exactly where the two normals coincide (on the line of action); the sampled
    // point is within Δt of it, where the normals differ by O(Δt) rad: 1e-4 relative.
    approx::assert_relative_eq!(a, pair.pinion.base_radius_m(), max_relative = 1e-4);
}

/// The half-space bodies: every position satisfies equilibrium and complementarity to 1e-8,
/// perfect involutes close all pairs at once (unloaded TE 0), and the number of loaded pairs
/// follows the contact ratio.
#[test]
fn half_space_spur_cycle() {
    let pair = validation_pair();
    let pin = half_space_flank(&pair.pinion, -3..=3);
    let gear = half_space_flank(&pair.gear, -6..=6);
    let settings = CycleSettings {
        positions: 10,
        ..CycleSettings::spur_defaults()
    };
    let res = match spur_mesh_cycle(&pair, &pin, &gear, 206e9, 0.3, &settings) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let mut two = 0;
    for r in &res {
        eprintln!(
            "phase {:.2}: k {:.3e} N/m, TE0 {:.2e}, TE {:.3e} m, pairs {}, pmax {:.0} MPa, forces {:?}, n {}, it {}",
            r.mesh_phase, r.k_mesh_n_per_m, r.unloaded_te_m, r.loaded_te_m, r.pairs_in_contact,
            r.max_pressure_pa * 1e-6, r.tooth_force_n, r.candidates, r.iterations
        );
        // The 1e-8 on equilibrium and complementarity.
        assert!(r.residuals.max() < 1e-8, "{:?}", r.residuals);
        // Torque carried: Σ a_i p_i = T is in the residual. The normal forces sum to T / r_b1
        // up to the lever arms of the loaded points: on the flanks within ±3 b (≈ 0.8 mm) of
        // the line of action they differ from r_b1 by < 1e-3; at a tip edge (contact off the
        // line of action, along the mating flank's normal) by up to 1 %.
        let total: f64 = r.tooth_force_n.iter().map(|t| t.1).sum();
        let f_nominal = settings.pinion_torque_n_m / pair.pinion.base_radius_m();
        approx::assert_relative_eq!(total, f_nominal, max_relative = 1e-2);
        // Perfect involutes: the first contact is at θ₀ = 0 to the closest-point search's tolerance.
        assert!(
            r.unloaded_te_m.abs() < 1e-9,
            "unloaded TE {}",
            r.unloaded_te_m
        );
        if r.pairs_in_contact == 2 {
            two += 1;
        }
    }
    // ε_α = 1.663: two pairs over 66 % of the cycle unloaded, loaded a bit more (early entry,
    // late exit): 6..=8 of 10 positions.
    assert!((6..=8).contains(&two), "{two} positions with two pairs");
}

/// The spur validation case with the FE compliance of whole bodies at the mesh of
/// `examples/spur-validation.toml` (8 positions to keep the test short; the compliance
/// dominates): equilibrium and complementarity to 1e-8 at every position, zero unloaded TE,
/// and the mean k_m within the 20 % of ISO 6336-1 Method B c_γα·b = 3.90e8 N/m
/// (measured: −2.3 % at 20 positions).
#[test]
fn fe_spur_cycle_against_iso() {
    let pair = validation_pair();
    let text = include_str!("../../examples/spur-validation.toml");
    let mesh = match fem::mesh::settings::MeshSettings::from_toml_str(text) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    let (pc, gc, stats) = match spur_fe_compliance(&pair, &mesh, [1, 1]) {
        Ok(v) => v,
        Err(e) => panic!("{e}"),
    };
    // 5 fine teeth × (10 profile × 6 axial) flank facets on each body.
    assert_eq!(stats.patches, [300, 300]);
    let settings = CycleSettings {
        positions: 8,
        ..CycleSettings::spur_defaults()
    };
    let res = match spur_mesh_cycle(&pair, &pc, &gc, 206e9, 0.3, &settings) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    for r in &res {
        assert!(
            r.residuals.max() < 1e-8,
            "position {}: {:?}",
            r.position,
            r.residuals
        );
        assert!(r.unloaded_te_m.abs() < 1e-9);
    }
    let table = match cycle_table(&res, table::TableMeta::default()) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let iso = 3.90e8; // data/reference: ISO 6336-1 B c_γα·b of this pair
    let mean = table.mean_k_mesh_n_per_m();
    approx::assert_relative_eq!(mean, iso, max_relative = 0.20);
    // Every load share column sums to 1 at each position (the forces are all counted).
    for row in 0..res.len() {
        let s: f64 = table
            .extra_columns
            .iter()
            .filter(|(n, _)| n.starts_with("load_share"))
            .map(|(_, c)| c[row])
            .sum();
        approx::assert_relative_eq!(s, 1.0, max_relative = 1e-12);
    }
}
