//! Manufacturing errors (`[errors]`, `geometry::errors`) in the FE cycle's gaps, against
//! physics: a single pitch deviation steps the unloaded TE by its size while its tooth carries
//! the unloaded contact, a runout gives the once-per-revolution TE of the translated pinion
//! (checked against an exact translation of its involutes), and perfect teeth keep the
//! one-cycle table bit for bit.
//!
//! The bodies are elastic half-spaces on each flank (`FlankCompliance::half_space`), so a
//! position solves in milliseconds; the spur validation pair of `examples/spur-validation.toml`
//! (m = 4 mm, z = 25/40, b = 20 mm, α = 20°). A table with errors spans one pinion revolution
//! (25 mesh cycles): 4 positions per cycle keep each test to seconds.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fem::contact::FlankCompliance;
use fem::cycle::spur::spur_mesh_cycle;
use fem::cycle::table::cycle_table;
use fem::cycle::CycleSettings;
use fem::cycle::PositionResult;
use geometry::spur::{SpurGearDesign, SpurPair, ToothSide};
use geometry::Design;
use nalgebra::{Point3, Translation3, Vector2};
use std::f64::consts::PI;

const E_PA: f64 = 206e9;
const NU: f64 = 0.3;
/// Positions per mesh cycle (a revolution is 25 cycles).
const PER_CYCLE: usize = 4;

fn spur(extra: &str) -> SpurPair {
    let text = std::fs::read_to_string(format!(
        "{}/../examples/spur-validation.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
        + extra;
    match Design::from_toml_str(&text, "spur.toml").unwrap() {
        Design::Spur(p) => p,
        Design::FaceGear(_) => panic!("a spur file"),
    }
}

fn half_space_flank(g: &SpurGearDesign, teeth: std::ops::RangeInclusive<i32>) -> FlankCompliance {
    let (tf, ta) = (g.form_roll_rad(), g.tip_roll_rad());
    let rolls: Vec<f64> = (0..=10).map(|i| tf + (ta - tf) * i as f64 / 10.0).collect();
    let half = 0.5 * g.face_width_m;
    let zs: Vec<f64> = (0..=6)
        .map(|i| -half + 2.0 * half * i as f64 / 6.0)
        .collect();
    FlankCompliance::half_space(
        g.base_radius_m(),
        teeth.collect(),
        g.teeth,
        rolls,
        zs,
        E_PA,
        NU,
    )
}

fn cycle(pair: &SpurPair) -> Vec<PositionResult> {
    let settings = CycleSettings {
        positions: PER_CYCLE,
        ..CycleSettings::spur_defaults()
    };
    let pin = half_space_flank(&pair.pinion, -3..=3);
    let gear = half_space_flank(&pair.gear, -6..=6);
    spur_mesh_cycle(pair, &pin, &gear, E_PA, NU, &settings).unwrap()
}

fn errors_section(body: &str) -> String {
    format!("\n[errors]\n{body}\n")
}

/// A single pitch deviation f of pinion tooth 7 (its flank f ahead; tooth 8's spacing −f closes
/// the circle): over the revolution the FE's unloaded TE is −f, to 1e-9 m, exactly at the
/// positions where tooth 7 carries the load, on ⌊ε_α·N⌋ or ⌈ε_α·N⌉ consecutive positions of its
/// engagement (ε_α = 1.66: 6 or 7 of 4 per cycle), and zero (≤ 1e-12 m, the perfect involutes)
/// everywhere else; the geometry's unloaded TCA (its own search) gives the same TE to 1e-9 m.
#[test]
fn a_single_pitch_deviation_steps_the_unloaded_te_during_its_teeths_engagement() {
    let f = 5e-6;
    let mut dev = vec!["0.0".to_string(); 25];
    dev[7] = format!("{f:e}");
    dev[8] = format!("{:e}", -f);
    let pair = spur(&errors_section(&format!(
        "pinion_pitch_deviations_m = [{}]",
        dev.join(", ")
    )));
    let fe = cycle(&pair);
    assert_eq!(fe.len(), 25 * PER_CYCLE, "one pinion revolution");
    let table = cycle_table(&fe, table::TableMeta::default()).unwrap();
    assert_eq!(table.meta.cycles, 25);
    assert_eq!(table.cycles().unwrap(), 25);
    let geo = pair.unloaded_te(PER_CYCLE, 25).unwrap();
    let mut stepped = Vec::new();
    for (m, r) in fe.iter().enumerate() {
        assert!(
            (r.unloaded_te_m - geo.points[m].unloaded_te_m).abs() < 1e-9,
            "position {m}: FE {} geometry {}",
            r.unloaded_te_m,
            geo.points[m].unloaded_te_m
        );
        // The pair frame's tooth k of cycle c is the pinion's tooth k − c (fem::spur_gaps).
        let c = (m / PER_CYCLE) as i32;
        let carries_7 = r
            .tooth_force_n
            .iter()
            .any(|&(k, force)| (k - c).rem_euclid(25) == 7 && force > 0.0);
        if (r.unloaded_te_m + f).abs() < 1e-9 {
            assert!(carries_7, "position {m}: TE −f but tooth 7 does not bear");
            stepped.push(m);
        } else {
            assert!(
                r.unloaded_te_m.abs() <= 1e-12,
                "position {m}: TE {}",
                r.unloaded_te_m
            );
        }
    }
    let eps = pair.contact_ratio().unwrap() * PER_CYCLE as f64;
    assert!(
        (eps.floor() as usize..=eps.ceil() as usize).contains(&stepped.len()),
        "{} stepped positions, ε_α·N = {eps}",
        stepped.len()
    );
    assert!(
        stepped.windows(2).all(|w| w[1] == w[0] + 1),
        "one engagement: {stepped:?}"
    );
}

/// The smallest separation over the flanks of the pinion translated by `d` (in the pair frame)
/// from the gear, both at the conjugate angles: the exact kinematics of an eccentric pinion,
/// searched as `geometry`'s unloaded TCA does (scan of the roll, then golden section).
fn translated_least_gap(pair: &SpurPair, phi1: f64, d: Vector2<f64>) -> f64 {
    let (n1, n2) = (f64::from(pair.pinion.teeth), f64::from(pair.gear.teeth));
    let phi2 = phi1 * n1 / n2;
    let g_inv = pair.gear_pose(phi2).unwrap().inverse();
    let pitch2 = 2.0 * PI / n2;
    let (tf, ta) = (pair.pinion.form_roll_rad(), pair.pinion.tip_roll_rad());
    let c = (phi1 / (2.0 * PI / n1)).floor() as i32;
    let gap = |k: i32, t: f64| -> f64 {
        let (p, _) = pair.pinion.involute_point(ToothSide::Left, t);
        let pose = Translation3::new(d.x, d.y, 0.0)
            * pair.pinion_pose(phi1 + 2.0 * PI * f64::from(k) / n1);
        let q = g_inv * (pose * Point3::new(p.x, p.y, 0.0));
        let i = (q.x.atan2(q.y) / pitch2).ceil();
        let (s, co) = (i * pitch2).sin_cos();
        let qr = Vector2::new(co * q.x - s * q.y, s * q.x + co * q.y);
        match pair.gear.involute_normal_distance(ToothSide::Left, qr) {
            Some((g, foot))
                if foot >= pair.gear.form_roll_rad() && foot <= pair.gear.tip_roll_rad() =>
            {
                g
            }
            _ => f64::INFINITY,
        }
    };
    let mut best = f64::INFINITY;
    for k in -c - 3..=-c + 3 {
        let n = 200;
        let h = (ta - tf) / n as f64;
        let (mut t0, mut g0) = (tf, f64::INFINITY);
        for s in 0..=n {
            let t = tf + h * s as f64;
            let g = gap(k, t);
            if g < g0 {
                (t0, g0) = (t, g);
            }
        }
        if !g0.is_finite() {
            continue;
        }
        let (mut a, mut b) = ((t0 - h).max(tf), (t0 + h).min(ta));
        let r = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..60 {
            let (x1, x2) = (b - r * (b - a), a + r * (b - a));
            if gap(k, x1) < gap(k, x2) {
                b = x2;
            } else {
                a = x1;
            }
        }
        best = best.min(gap(k, 0.5 * (a + b)).min(g0));
    }
    best
}

/// A pinion runout e = 20 µm: the FE's unloaded TE over the revolution is −e·sin(Φ₁ + ψ + α_t)
/// (geometry::errors) to e²/r_b1 = 8.5e-9 m (the FE's TE is r_b1·θ₀ with θ₀ = h/a, and the
/// closing rate a carries the runout's own rate r_b1·dδ₁/dφ₁ = e·cos(…): a second-order
/// term), whose first shaft-order harmonic has amplitude e to the same relative e/r_b1; where
/// the eccentricity lies on the centre line (Φ₁ + ψ = 0) the TE is −e·sin α_t, the issue's
/// e·sin α_t, to the same bound. The rotation that
/// models it matches the exact kinematics of the translated pinion (its involutes searched
/// directly) to 1e-3·e + 1e-10 m: the gap of a translated involute differs from the rotated one
/// by the second-order slide d_t²/(2ρ) ≤ (20 µm)²/(2·9 mm) = 2.2e-8 m ≈ 1.1e-3·e at the
/// smallest radius of curvature ρ on the path, which sets the tolerance.
#[test]
fn a_pinion_runout_gives_a_once_per_revolution_te_of_amplitude_e() {
    let e = 20e-6;
    let n = 25 * PER_CYCLE;
    // ψ puts the eccentricity on the centre line at position 30: Φ₁ = 2π·30/100.
    let psi = -2.0 * PI * 30.0 / n as f64;
    let pair = spur(&errors_section(&format!(
        "pinion_runout_m = {e:e}\npinion_runout_phase_rad = {psi:e}"
    )));
    let alpha = pair.working_pressure_angle_rad().unwrap();
    let fe = cycle(&pair);
    assert_eq!(fe.len(), n);
    let second_order = e * e / pair.pinion.base_radius_m();
    let (mut re, mut im) = (0.0, 0.0);
    for (m, r) in fe.iter().enumerate() {
        let phi1 = 2.0 * PI * m as f64 / n as f64;
        let want = -e * (phi1 + psi + alpha).sin();
        assert!(
            (r.unloaded_te_m - want).abs() < second_order,
            "position {m}: {} against {want}",
            r.unloaded_te_m
        );
        let exact = translated_least_gap(
            &pair,
            phi1,
            e * Vector2::new(
                // d = e·(cos(Φ+ψ)·û + sin(Φ+ψ)·v̂), û = +y toward the gear, v̂ = −x.
                -(phi1 + psi).sin(),
                (phi1 + psi).cos(),
            ),
        );
        assert!(
            (r.unloaded_te_m - exact).abs() < 1e-3 * e + 1e-10,
            "position {m}: rotation model {} exact translation {exact}",
            r.unloaded_te_m
        );
        re += r.unloaded_te_m * phi1.cos();
        im += r.unloaded_te_m * phi1.sin();
    }
    let amplitude = 2.0 * (re * re + im * im).sqrt() / n as f64;
    assert!(
        (amplitude - e).abs() < second_order,
        "shaft-order amplitude {amplitude}"
    );
    assert!((fe[30].unloaded_te_m + e * alpha.sin()).abs() < second_order);
}

/// An `[errors]` section of zeros is perfect teeth: the table is the one-cycle table of no
/// section bit for bit (no `cycles` metadata), with |unloaded TE| ≤ 1e-12 m everywhere.
#[test]
fn zero_errors_keep_the_one_cycle_table_bit_for_bit() {
    let nominal = cycle(&spur(""));
    let zero = cycle(&spur(&errors_section(
        "pinion_runout_m = 0.0\ngear_runout_m = 0.0\ngear_pitch_deviations_m = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
    )));
    assert_eq!(nominal.len(), PER_CYCLE);
    let (a, b) = (
        cycle_table(&nominal, table::TableMeta::default()).unwrap(),
        cycle_table(&zero, table::TableMeta::default()).unwrap(),
    );
    assert_eq!(a.to_csv_string(), b.to_csv_string());
    assert_eq!(b.meta.cycles, 1);
    for r in &zero {
        assert!(r.unloaded_te_m.abs() <= 1e-12, "{}", r.unloaded_te_m);
    }
}
