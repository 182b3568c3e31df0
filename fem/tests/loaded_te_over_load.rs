//! Loaded transmission error over load (`fem::loaded_te`) on the spur validation pair with
//! half-space flank bodies (`FlankCompliance::half_space`; the compliance does not depend on the
//! load, so it is built once for every torque): the nominal pair's loaded TE is T_p/(r_b1·k_m)
//! at every position (the two outputs agree), and a "long" tip relief, starting inside the
//! single-pair zone, makes the peak-to-peak loaded TE fall from its unloaded value and rise
//! again: an interior minimum over load, as Harris (1958) maps it.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fem::contact::FlankCompliance;
use fem::cycle::spur::spur_mesh_cycle;
use fem::cycle::CycleSettings;
use fem::loaded_te::{least_peak_to_peak, LteRow};
use geometry::spur::{SpurGearDesign, SpurPair};
use geometry::Design;

const E_PA: f64 = 206e9;
const NU: f64 = 0.3;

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

fn study(pair: &SpurPair, torques: &[f64]) -> Vec<LteRow> {
    let pin = half_space_flank(&pair.pinion, -3..=3);
    let gear = half_space_flank(&pair.gear, -6..=6);
    torques
        .iter()
        .map(|&t| {
            let settings = CycleSettings {
                positions: 8,
                pinion_torque_n_m: t,
                ..CycleSettings::spur_defaults()
            };
            let res = spur_mesh_cycle(pair, &pin, &gear, E_PA, NU, &settings).unwrap();
            if pair.pinion_modification.is_none() {
                // Perfect flanks: θ₀ = 0 (to 1e-16 m), so the loaded TE r_b1·θ is
                // T_p/(r_b1·k_m) + r_b1·θ₀ to rounding.
                let rb1 = pair.pinion.base_radius_m();
                for r in &res {
                    let from_k = t / (rb1 * r.k_mesh_n_per_m);
                    let d = r.loaded_te_m - from_k;
                    assert!(d.abs() <= r.unloaded_te_m.abs() + 1e-12 * from_k, "{d:e}");
                }
            }
            LteRow::from_cycle(t, &res).unwrap()
        })
        .collect()
}

/// Nominal flanks: the p-p loaded TE grows with the load (∝ T_p for a nearly linear stiffness).
/// A tip relief alone (10 µm from 0.5 mm past the pitch point) was measured to give its least
/// p-p at the lightest load (0.79 µm at 10 N·m, 0.99 at 100, 3.2 at 250): the entering pair's
/// sharp start at the gear tip is left. With the pinion relieved at both ends, "long" linear tip
/// and root reliefs of 10 µm each starting 0.5 mm inside the single-pair zone (−2.29 … 1.69 mm
/// from the pitch point along the line of action), the p-p loaded TE at the lightest load is
/// about the unloaded TE's, falls as the load closes the relieved gaps, and rises again: its
/// minimum over 20, 250, 1000 N·m is the middle one.
#[test]
fn a_long_tip_relief_gives_an_interior_minimum_of_the_loaded_te_over_load() {
    // Eight positions (the third harmonic needs more than six) and three torques keep it short.
    let torques = [20.0, 250.0, 1000.0];
    let nominal = spur("");
    let p = &nominal.pinion;
    let roll = |x: f64| (p.pitch_radius_m() * p.pressure_angle_rad.sin() + x) / p.base_radius_m();
    let relieved = spur(&format!(
        "\n[modification.pinion]\ntip_relief_m = 1e-5\ntip_relief_start_roll_rad = {}\nroot_relief_m = 1e-5\nroot_relief_start_roll_rad = {}\n",
        roll(1.19e-3),
        roll(-1.79e-3)
    ));
    let plain = study(&nominal, &torques);
    let rows = study(&relieved, &torques);
    for (p, r) in plain.iter().zip(&rows) {
        eprintln!(
            "{:>6.0} N·m: nominal p-p LTE {:.3} µm; relieved p-p LTE {:.3} µm (unloaded {:.3} µm, h1 {:.3} µm), mean k {:.4e} N/m",
            r.torque_n_m, p.loaded_te_peak_to_peak_m * 1e6, r.loaded_te_peak_to_peak_m * 1e6,
            r.unloaded_te_peak_to_peak_m * 1e6, r.loaded_te_harmonics_m[0] * 1e6, r.mean_k_mesh_n_per_m
        );
        assert!(p.unloaded_te_peak_to_peak_m <= 1e-12);
    }
    for w in plain.windows(2) {
        assert!(w[1].loaded_te_peak_to_peak_m > w[0].loaded_te_peak_to_peak_m);
    }
    // At 10 N·m the elastic part is a small fraction of the relief's unloaded TE.
    let first = &rows[0];
    assert!(
        (first.loaded_te_peak_to_peak_m / first.unloaded_te_peak_to_peak_m - 1.0).abs() < 0.2,
        "{first:?}"
    );
    let (t_min, interior) = least_peak_to_peak(&rows).unwrap();
    eprintln!("least p-p loaded TE at {t_min} N·m (interior: {interior})");
    assert!(interior, "minimum at {t_min} N·m");
}
