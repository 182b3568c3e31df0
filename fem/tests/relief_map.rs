//! The relief map (`fem::relief_map`) on the spur validation pair (`examples/spur-validation.toml`,
//! design load 500 N·m), on its FE bodies.
//!
//! Reduced case, for CI time: the FE bodies at half the config's mesh counts
//! (`MeshSettings::refined(0.5)`, as `position_fields` does), 16 positions per mesh cycle (the
//! loaded TE's third harmonic needs more than 6; 8 positions sample the peak-to-peak too coarsely
//! for a map: neighbouring cells then differ by which position catches the extreme), 11 profile
//! points and 4 axial strips (the flanks are uncrowned, so the load is nearly uniform along the
//! face). Half-space bodies were tried first: without tooth bending the loaded TE is the
//! Hertzian approach alone and the map is not the one a gear engineer reads.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fem::contact::FlankCompliance;
use fem::cycle::spur::spur_mesh_cycle;
use fem::cycle::CycleSettings;
use fem::lte_extrema::{refine_peak_to_peak, ExtremaSettings};
use fem::mesh::settings::MeshSettings;
use fem::relief_map::{grid_values, relief_map, ReliefCase, ReliefGrid, ReliefMap};
use geometry::spur::{SpurGearDesign, SpurPair};
use geometry::{Design, ReliefShape};

const E_PA: f64 = 206e9;
const NU: f64 = 0.3;
/// The validation pair's design load, `[operating] pinion_torque_n_m`.
const DESIGN_TORQUE_N_M: f64 = 500.0;

fn spur() -> SpurPair {
    let text = std::fs::read_to_string(format!(
        "{}/../examples/spur-validation.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    match Design::from_toml_str(&text, "spur.toml").unwrap() {
        Design::Spur(p) => p,
        Design::FaceGear(_) => panic!("a spur file"),
    }
}

/// The FE flank compliances, computed once for the tests of this file.
fn bodies() -> (&'static FlankCompliance, &'static FlankCompliance) {
    static BODIES: std::sync::OnceLock<(FlankCompliance, FlankCompliance)> =
        std::sync::OnceLock::new();
    let b = BODIES.get_or_init(|| fe_flanks(&spur()));
    (&b.0, &b.1)
}

/// The pinion's and the gear's FE flank compliances (half the config's mesh counts).
fn fe_flanks(pair: &SpurPair) -> (FlankCompliance, FlankCompliance) {
    let text = include_str!("../../examples/spur-validation.toml");
    let mesh = MeshSettings::from_toml_str(text).unwrap().refined(0.5);
    let t0 = std::time::Instant::now();
    let b = fem::fe_bodies::spur_fe_bodies(pair, &mesh, [1, 1]).unwrap();
    eprintln!("FE bodies in {:.1} s", t0.elapsed().as_secs_f64());
    (b.pinion_flank, b.gear_flank)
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

fn settings() -> CycleSettings {
    CycleSettings {
        positions: 16,
        pinion_torque_n_m: DESIGN_TORQUE_N_M,
        profile_points: 11,
        axial_points: 4,
        ..CycleSettings::spur_defaults()
    }
}

fn map(
    pair: &SpurPair,
    pin: &FlankCompliance,
    gear: &FlankCompliance,
    grid: &ReliefGrid,
) -> ReliefMap {
    let case = ReliefCase::Spur {
        pair,
        pinion: pin,
        gear,
        settings: settings(),
    };
    let t0 = std::time::Instant::now();
    let m = relief_map(&case, grid, &|_| {}).unwrap();
    eprintln!(
        "{} points in {:.2} s",
        m.points.len(),
        t0.elapsed().as_secs_f64()
    );
    m
}

/// The unrelieved cells are the nominal cycle: their p-p loaded TE over the positions is the p-p
/// of T_p/(r_b1·k_m) over the positions the FE gives for the nominal pair (the two outputs agree,
/// to 1e-12 relative: θ₀ = 0 there). The optimum relief at the design load gives a smaller p-p
/// loaded TE than the unrelieved flank. And the map is a converged quantity: a map at half the
/// coarse spacing over ±1 coarse cell around the coarse minimum finds its minimum within one
/// coarse cell of the coarse one, lower by at most the two maps' error bounds plus the coarse
/// grid's interpolation error there (the second differences about the minimum over 8 per axis:
/// h²·f''/8, the most a minimum between grid points can lie below the grid's least value).
///
/// The coarse grid is chosen from the physics, not tuned to the answer: the amounts span 0 to
/// twice the tooth-pair deflection δ = F_t/(b·c′) at the design load (ISO 6336-1 single-pair
/// stiffness c′ = C_M/q′ of solid standard gears, q′ = 0.04723 + 0.15551/z₁ + 0.25791/z₂
/// mm·µm/N for x = 0, C_M = 0.8: c′ = 13.4 N/(mm·µm), δ = 37.4 µm; Niemann & Winter,
/// Maschinenelemente II §21.7, size C_a ≈ δ), in steps of δ/4; the starts span the double-contact
/// zone at the pinion tip, roll t_H − Δ … t_H + 0.75·Δ in steps of Δ/4 (t_H the highest point of
/// single-pair contact, Δ = (ε_α − 1)·2π/z₁ its roll length: a "long" relief starts at t_H, a
/// "short" one half-way up; the loaded teeth touch earlier than the rigid ones, so the grid
/// reaches Δ below t_H).
#[test]
fn the_map_agrees_with_the_table_its_optimum_beats_no_relief_and_a_finer_map_reproduces_it() {
    let pair = spur();
    let (pin, gear) = bodies();
    let rb1 = pair.pinion.base_radius_m();
    let (z1, z2) = (f64::from(pair.pinion.teeth), f64::from(pair.gear.teeth));
    let q = 0.04723 + 0.15551 / z1 + 0.25791 / z2; // mm·µm/N
    let c_prime_n_per_m2 = 0.8 / q * 1e9; // N/(mm·µm) → N/m²
    let f_t = DESIGN_TORQUE_N_M / pair.pinion.pitch_radius_m();
    let delta_m = f_t / (pair.pinion.face_width_m * c_prime_n_per_m2);
    let eps_a = pair.contact_ratio().unwrap();
    let tau = 2.0 * std::f64::consts::PI / z1;
    let big_delta = (eps_a - 1.0) * tau;
    let t_h = pair.pinion.tip_roll_rad() - big_delta;
    let d_of = |t: f64| 2.0 * rb1 * (1.0 + t * t).sqrt();
    let (sa, st) = (0.25 * delta_m, 0.25 * big_delta);
    let amounts: Vec<f64> = (0..9).map(|i| i as f64 * sa).collect();
    let rolls: Vec<f64> = (0..8).map(|i| t_h - big_delta + i as f64 * st).collect();
    eprintln!(
        "δ = {:.2} µm, ε_α = {eps_a:.4}, t_H = {t_h:.4} rad (d = {:.3} mm), Δ = {big_delta:.4} rad",
        delta_m * 1e6,
        d_of(t_h) * 1e3
    );
    let coarse_grid = ReliefGrid {
        amounts_m: amounts.clone(),
        start_diameters_m: rolls.iter().map(|&t| d_of(t)).collect(),
        crownings_m: None,
        shape: ReliefShape::Linear,
        torques_n_m: vec![DESIGN_TORQUE_N_M],
        peak_to_peak: ExtremaSettings::default(),
    };
    let coarse = map(&pair, pin, gear, &coarse_grid);
    for p in &coarse.points {
        eprintln!(
            "coarse {:.3} µm from d {:.3} mm: p-p {:.4} µm (sampled {:.4}, bound {:.1} nm, {} extra)",
            p.amount_m * 1e6,
            p.start_diameter_m * 1e3,
            p.value_m() * 1e6,
            p.row.loaded_te_peak_to_peak_m * 1e6,
            p.peak_to_peak.error_bound_m * 1e9,
            p.peak_to_peak.extra_solves
        );
    }

    // Consistency: the unrelieved cells against the nominal cycle's k_m.
    let nominal = spur_mesh_cycle(&pair, pin, gear, E_PA, NU, &settings()).unwrap();
    let from_k: Vec<f64> = nominal
        .iter()
        .map(|r| DESIGN_TORQUE_N_M / (rb1 * r.k_mesh_n_per_m))
        .collect();
    let pp = |v: &[f64]| {
        v.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - v.iter().copied().fold(f64::INFINITY, f64::min)
    };
    let pp_from_k = pp(&from_k);
    for s in 0..rolls.len() {
        let p = coarse.at(0, [0, s, 0]).unwrap();
        assert_eq!(p.amount_m, 0.0);
        assert!(p.row.unloaded_te_peak_to_peak_m <= 1e-12);
        let d = (p.row.loaded_te_peak_to_peak_m - pp_from_k).abs();
        assert!(
            d <= 1e-12 * pp_from_k + 1e-15,
            "{:e} vs {pp_from_k:e}",
            p.row.loaded_te_peak_to_peak_m
        );
    }
    let none = *coarse.at(0, [0, 0, 0]).unwrap();
    eprintln!(
        "unrelieved p-p loaded TE {:.4} µm over the positions (from k_m and the load {:.4} µm), refined {:.4} µm",
        none.row.loaded_te_peak_to_peak_m * 1e6,
        pp_from_k * 1e6,
        none.value_m() * 1e6
    );
    // Every cell converged to the stated tolerance.
    let tol = coarse_grid.peak_to_peak.tolerance_m;
    let unconverged: Vec<_> = coarse
        .points
        .iter()
        .filter(|p| !p.peak_to_peak.converged)
        .collect();
    assert!(unconverged.is_empty(), "unconverged cells {unconverged:?}");

    let best = *coarse.minimum(0).unwrap();
    eprintln!("coarse minimum {best:?}");
    assert!(
        best.value_m() < none.value_m() - 1e-6,
        "optimum {:e} m against unrelieved {:e} m",
        best.value_m(),
        none.value_m()
    );
    let [a, s, _] = best.cell;
    assert!(
        a > 0 && a + 1 < amounts.len() && s > 0 && s + 1 < rolls.len(),
        "the coarse minimum lies inside the grid: {:?}",
        best.cell
    );
    let f = |a: usize, s: usize| coarse.at(0, [a, s, 0]).unwrap().value_m();
    let d2a = (f(a - 1, s) - 2.0 * f(a, s) + f(a + 1, s)).abs();
    let d2s = (f(a, s - 1) - 2.0 * f(a, s) + f(a, s + 1)).abs();
    let interpolation_m = (d2a + d2s) / 8.0;

    let fine_grid = ReliefGrid {
        amounts_m: grid_values(best.amount_m - sa, best.amount_m + sa, 5),
        start_diameters_m: (0..5)
            .map(|i| d_of(rolls[s] - st + 0.5 * st * i as f64))
            .collect(),
        ..coarse_grid.clone()
    };
    let fine = map(&pair, pin, gear, &fine_grid);
    for p in &fine.points {
        eprintln!(
            "fine {:.3} µm from d {:.3} mm: p-p {:.4} µm (sampled {:.4}, bound {:.1} nm)",
            p.amount_m * 1e6,
            p.start_diameter_m * 1e3,
            p.value_m() * 1e6,
            p.row.loaded_te_peak_to_peak_m * 1e6,
            p.peak_to_peak.error_bound_m * 1e9
        );
    }
    let fbest = *fine.minimum(0).unwrap();
    let (da, ds) = (
        (fbest.amount_m - best.amount_m).abs() / sa,
        (fbest.start_roll_rad - best.start_roll_rad).abs() / st,
    );
    let drop = best.value_m() - fbest.value_m();
    eprintln!(
        "fine minimum {:.4} µm at {:.3} µm from d {:.3} mm: {da:.2} coarse amount and {ds:.2} coarse start spacings from the coarse one ({:.4} µm); lower by {:.1} nm against the allowance {:.1} nm (bounds {:.1} + {:.1} nm, interpolation {:.1} nm)",
        fbest.value_m() * 1e6,
        fbest.amount_m * 1e6,
        fbest.start_diameter_m * 1e3,
        best.value_m() * 1e6,
        drop * 1e9,
        (best.peak_to_peak.error_bound_m + fbest.peak_to_peak.error_bound_m + interpolation_m) * 1e9,
        best.peak_to_peak.error_bound_m * 1e9,
        fbest.peak_to_peak.error_bound_m * 1e9,
        interpolation_m * 1e9
    );
    assert!(fine.points.iter().all(|p| p.peak_to_peak.converged));
    assert!(da <= 1.0 + 1e-9 && ds <= 1.0 + 1e-9);
    assert!(
        drop >= -tol,
        "the fine map holds the coarse minimum's cell: {drop:e}"
    );
    assert!(
        drop <= best.peak_to_peak.error_bound_m
            + fbest.peak_to_peak.error_bound_m
            + interpolation_m,
        "drop {drop:e} m"
    );
}

/// Why the sampled map was not smooth, and that the refined one is: on cells of the coarse map's
/// valley (the C_a = δ, 1.25·δ reliefs from t_H − Δ/2 and t_H − Δ/4, see above) the p-p over N
/// positions changes with N (N = 16, 32, 64, 128) by much more than the tolerance, because the
/// maximum of e(φ) sits at a kink between positions; the refined p-p from 16 and from 32
/// positions agree within their stated bounds, and no sampled p-p exceeds the refined one plus
/// its bound (a sampled p-p is a lower bound of the cycle's).
#[test]
fn the_sampled_peak_to_peak_depends_on_the_positions_and_the_refined_one_does_not() {
    let pair = spur();
    let (pin, gear) = bodies();
    let rb1 = pair.pinion.base_radius_m();
    let z1 = f64::from(pair.pinion.teeth);
    let big_delta = (pair.contact_ratio().unwrap() - 1.0) * 2.0 * std::f64::consts::PI / z1;
    let t_h = pair.pinion.tip_roll_rad() - big_delta;
    let d_of = |t: f64| 2.0 * rb1 * (1.0 + t * t).sqrt();
    let delta_m = 37.4e-6;
    let mut spread_max: f64 = 0.0;
    for (amount, roll) in [
        (delta_m, t_h - 0.5 * big_delta),
        (1.25 * delta_m, t_h - 0.25 * big_delta),
    ] {
        let m = fem::relief_map::cell_modification(
            &pair.pinion,
            &pair.pinion_modification,
            ReliefShape::Linear,
            amount,
            d_of(roll),
            0.0,
        )
        .unwrap();
        let mut p2 = pair.clone();
        p2.pinion_modification = m;
        let mut sampled = Vec::new();
        let mut refined = Vec::new();
        for n in [16usize, 32, 64, 128] {
            let s = CycleSettings {
                positions: n,
                ..settings()
            };
            let res = spur_mesh_cycle(&p2, pin, gear, E_PA, NU, &s).unwrap();
            let lte: Vec<f64> = res.iter().map(|r| r.loaded_te_m).collect();
            let case = ReliefCase::Spur {
                pair: &pair,
                pinion: pin,
                gear,
                settings: s,
            };
            let r = if n <= 32 {
                Some(
                    refine_peak_to_peak(&lte, n, &ExtremaSettings::default(), &|k, idx| {
                        case.loaded_te_at(m, DESIGN_TORQUE_N_M, k, idx)
                    })
                    .unwrap(),
                )
            } else {
                None
            };
            let sp = r.map_or_else(
                || {
                    lte.iter().copied().fold(f64::NEG_INFINITY, f64::max)
                        - lte.iter().copied().fold(f64::INFINITY, f64::min)
                },
                |r| r.sampled_peak_to_peak_m,
            );
            eprintln!(
                "C_a {:.2} µm from d {:.3} mm, N = {n}: sampled p-p {:.4} µm{}",
                amount * 1e6,
                d_of(roll) * 1e3,
                sp * 1e6,
                r.map_or(String::new(), |r| format!(
                    ", refined {:.4} µm (bound {:.2} nm, {} extra solves, {} levels, max at phase {:.5}, min at {:.5})",
                    r.peak_to_peak_m * 1e6,
                    r.error_bound_m * 1e9,
                    r.extra_solves,
                    r.levels,
                    r.max_phase,
                    r.min_phase
                ))
            );
            sampled.push(sp);
            if let Some(r) = r {
                refined.push(r);
            }
        }
        let spread = sampled.iter().copied().fold(f64::NEG_INFINITY, f64::max)
            - sampled.iter().copied().fold(f64::INFINITY, f64::min);
        spread_max = spread_max.max(spread);
        let (r16, r32) = (refined[0], refined[1]);
        assert!(r16.converged && r32.converged);
        assert!(
            (r16.peak_to_peak_m - r32.peak_to_peak_m).abs()
                <= r16.error_bound_m.max(r32.error_bound_m) + 1e-12,
            "{r16:?} {r32:?}"
        );
        for &sp in &sampled {
            assert!(sp <= r16.peak_to_peak_m + r16.error_bound_m + 1e-12);
        }
    }
    // The sampled p-p's dependence on N is what the refinement removes.
    assert!(
        spread_max > 10.0 * ExtremaSettings::default().tolerance_m,
        "{spread_max:e}"
    );
}

/// A bad grid is refused before any contact is solved, naming the axis and the valid range.
#[test]
fn bad_grids_are_refused_with_the_axis_and_the_range() {
    let pair = spur();
    let pin = half_space_flank(&pair.pinion, -3..=3);
    let gear = half_space_flank(&pair.gear, -6..=6);
    let good = ReliefGrid {
        amounts_m: vec![0.0, 5e-6],
        start_diameters_m: vec![101e-3, 103e-3],
        crownings_m: None,
        shape: ReliefShape::Linear,
        torques_n_m: vec![DESIGN_TORQUE_N_M],
        peak_to_peak: ExtremaSettings::default(),
    };
    let cases = [
        (
            ReliefGrid {
                amounts_m: vec![0.0, 3e-4],
                ..good.clone()
            },
            "amount_m = 0.0003",
        ),
        (
            ReliefGrid {
                amounts_m: vec![5e-6],
                ..good.clone()
            },
            "amount_m = 1.0 ",
        ),
        (
            ReliefGrid {
                start_diameters_m: vec![101e-3, 109e-3],
                ..good.clone()
            },
            "start_diameter_m = 0.109",
        ),
        (
            ReliefGrid {
                start_diameters_m: vec![103e-3, 101e-3],
                ..good.clone()
            },
            "start_diameter_m = 0.101",
        ),
        (
            ReliefGrid {
                crownings_m: Some(vec![-1e-6]),
                ..good.clone()
            },
            "crowning_m = -1e-6",
        ),
        (
            ReliefGrid {
                torques_n_m: vec![0.0],
                ..good.clone()
            },
            "torque_n_m = 0.0",
        ),
    ];
    let case = ReliefCase::Spur {
        pair: &pair,
        pinion: &pin,
        gear: &gear,
        settings: settings(),
    };
    for (grid, want) in cases {
        let e = relief_map(&case, &grid, &|_| {
            panic!("no point is solved for a bad grid")
        })
        .unwrap_err();
        let text = e.to_string();
        eprintln!("{text}");
        assert!(text.contains(want) && text.contains("valid"), "{text}");
    }
}
