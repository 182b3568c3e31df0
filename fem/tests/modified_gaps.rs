//! The FE contact's initial gaps with tooth modifications (`fem::cycle::spur` with
//! `geometry::modification`), against physics: the unloaded TE of the FE cycle against the
//! geometry's unloaded TCA of the same modification, a tip relief larger than the loaded approach
//! taking the load off the relieved zone, a crown shrinking the contact to the Hertz ellipse, and
//! a zero modification giving the nominal table bit for bit.
//!
//! The bodies are elastic half-spaces on each flank (`FlankCompliance::half_space`: Love's
//! rectangles on the coarse grid plus the near field), so the contact is Hertz's and every
//! position solves in milliseconds; the spur validation pair of `examples/spur-validation.toml`
//! (m = 4 mm, z = 25/40, b = 20 mm, α = 20°).

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fem::contact::FlankCompliance;
use fem::cycle::spur::spur_mesh_cycle;
use fem::cycle::table::cycle_table;
use fem::cycle::CycleSettings;
use fem::cycle::PositionResult;
use geometry::spur::{SpurGearDesign, SpurPair};
use geometry::Design;
use std::f64::consts::PI;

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

fn cycle(pair: &SpurPair, settings: &CycleSettings) -> Vec<PositionResult> {
    let pin = half_space_flank(&pair.pinion, -3..=3);
    let gear = half_space_flank(&pair.gear, -6..=6);
    spur_mesh_cycle(pair, &pin, &gear, E_PA, NU, settings).unwrap()
}

/// The pinion roll where the line of action is at distance x from the pitch point (x > 0 toward
/// the pinion tip): ρ₁ = r₁·sin α + x, t = ρ₁/r_b1.
fn roll_at(pair: &SpurPair, x_m: f64) -> f64 {
    let p = &pair.pinion;
    (p.pitch_radius_m() * p.pressure_angle_rad.sin() + x_m) / p.base_radius_m()
}

/// Where the line of action leaves the pinion tip and where the highest point of single-tooth
/// contact lies, as distances from the pitch point \[m\] (the path ends at the pinion tip; the
/// next pair enters one base pitch p_b earlier, so two pairs bear beyond E − (L − p_b)).
fn path(pair: &SpurPair) -> (f64, f64) {
    let p = &pair.pinion;
    let g = &pair.gear;
    let alpha = p.pressure_angle_rad;
    let recess = (p.tip_radius_m().powi(2) - p.base_radius_m().powi(2)).sqrt()
        - p.pitch_radius_m() * alpha.sin();
    let approach = (g.tip_radius_m().powi(2) - g.base_radius_m().powi(2)).sqrt()
        - g.pitch_radius_m() * alpha.sin();
    let pb = 2.0 * PI * p.base_radius_m() / f64::from(p.teeth);
    let length = recess + approach;
    (recess, recess - (length - pb))
}

/// Where each loaded pinion tooth of a solved position touches, as the distance x from the pitch
/// point along the line of action \[m\] (the force-weighted mean roll of its loaded points,
/// s = r_b1·t²/2 on the pinion flank grid: x = r_b1·t − r₁·sin α).
fn tooth_contacts(pair: &SpurPair, r: &PositionResult) -> Vec<(i32, f64)> {
    let p = &pair.pinion;
    let rb1 = p.base_radius_m();
    let mut out: Vec<(i32, f64, f64)> = Vec::new();
    for q in &r.points {
        let t = (2.0 * q.grid.local_m[0] / rb1).sqrt();
        match out.iter_mut().find(|e| e.0 == q.pinion_tooth) {
            Some(e) => {
                e.1 += q.force_n * t;
                e.2 += q.force_n;
            }
            None => out.push((q.pinion_tooth, q.force_n * t, q.force_n)),
        }
    }
    out.iter()
        .map(|&(k, ft, f)| {
            (
                k,
                rb1 * ft / f - p.pitch_radius_m() * p.pressure_angle_rad.sin(),
            )
        })
        .collect()
}

/// A zero modification ([modification.pinion] with every amount 0) gives the nominal table bit
/// for bit, and the nominal flanks have zero unloaded TE (≤ 1e-12 m) at every position.
#[test]
fn a_zero_modification_gives_the_nominal_table_bit_for_bit() {
    let settings = CycleSettings {
        positions: 6,
        ..CycleSettings::spur_defaults()
    };
    let nominal = cycle(&spur(""), &settings);
    let zero = cycle(
        &spur(
            "\n[modification.pinion]\ntip_relief_m = 0.0\ncrowning_m = 0.0\nlead_slope_m = 0.0\n",
        ),
        &settings,
    );
    let meta = table::TableMeta::default;
    let (a, b) = (
        cycle_table(&nominal, meta()).unwrap(),
        cycle_table(&zero, meta()).unwrap(),
    );
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(bits(&a.k_mesh_n_per_m), bits(&b.k_mesh_n_per_m));
    assert_eq!(a.extra_columns.len(), b.extra_columns.len());
    for ((na, ca), (nb, cb)) in a.extra_columns.iter().zip(&b.extra_columns) {
        assert_eq!(na, nb);
        assert_eq!(bits(ca), bits(cb), "{na}");
    }
    for r in &nominal {
        assert!(
            r.unloaded_te_m.abs() <= 1e-12,
            "unloaded TE {}",
            r.unloaded_te_m
        );
    }
}

/// The FE cycle's unloaded TE (r_b1·θ₀, the first contact of its candidate points) against the
/// geometry's unloaded TCA of the same modified flanks (golden-section least separation), for a
/// 10 µm linear tip relief starting 1 mm before the pitch point (inside the single-pair zone,
/// −2.29 … 1.69 mm) with a 5 µm crown, at 16 positions. The FE minimises over its candidate lattice, the geometry
/// over the whole flank, so 0 ≤ TE_FE − TE_geometry ≤ bound, with the bound what the lattice can
/// miss: the crown at the nearest strip centre, C_β·(Δz/b)² (16 strips: 19.5 nm), plus the
/// relief's slope over half a profile step, (C_a/L_relief)·Δs/2 (≤ 70 nm at 500 N·m), plus
/// 1 nm for the golden-section search.
#[test]
fn the_fe_unloaded_te_is_the_geometrys_unloaded_tca() {
    let base = spur("");
    let (recess, _) = path(&base);
    let start = roll_at(&base, -1.0e-3);
    let ca = 1e-5;
    let cb = 5e-6;
    let pair = spur(&format!(
        "\n[modification.pinion]\ntip_relief_m = {ca:e}\ntip_relief_start_roll_rad = {start}\ncrowning_m = {cb:e}\n"
    ));
    let settings = CycleSettings {
        positions: 16,
        ..CycleSettings::spur_defaults()
    };
    let fe = cycle(&pair, &settings);
    let geo = pair.unloaded_te(settings.positions, 1).unwrap();
    let b = pair.pinion.face_width_m;
    let dz = b / settings.axial_points as f64;
    let rb1 = pair.pinion.base_radius_m();
    // The profile step of the candidate lattice: 2·3 Hertz half-widths of the whole load on one
    // pair at the pitch point over 20 intervals (fem::cycle::spur).
    let p = &pair.pinion;
    let (rho1, rho2) = (
        p.pitch_radius_m() * p.pressure_angle_rad.sin(),
        pair.gear.pitch_radius_m() * p.pressure_angle_rad.sin(),
    );
    let r_star = rho1 * rho2 / (rho1 + rho2);
    let e_star = E_PA / (2.0 * (1.0 - NU * NU));
    let line_load = settings.pinion_torque_n_m / rb1 / b;
    let hertz_b = (4.0 * line_load * r_star / (PI * e_star)).sqrt();
    let ds = 2.0 * settings.window_half_widths * hertz_b / (settings.profile_points - 1) as f64;
    let relief_length = rb1 * (p.tip_roll_rad() - start) * 0.5 * (p.tip_roll_rad() + start);
    let bound = cb * (dz / b).powi(2) + ca / relief_length * 0.5 * ds + 1e-9;
    let mut worst: f64 = 0.0;
    for (r, g) in fe.iter().zip(&geo.points) {
        assert!((r.pinion_angle_rad - g.phi1_rad).abs() < 1e-15);
        let d = r.unloaded_te_m - g.unloaded_te_m;
        eprintln!(
            "phi1 {:.5}: FE {:.4e} m, geometry {:.4e} m, difference {d:.2e} m (bound {bound:.2e})",
            g.phi1_rad, r.unloaded_te_m, g.unloaded_te_m
        );
        assert!(
            d >= -1e-9 && d <= bound,
            "FE {} vs geometry {}",
            r.unloaded_te_m,
            g.unloaded_te_m
        );
        worst = worst.max(d.abs());
    }
    // The relief is seen (the nominal flanks' TE is ≤ 1e-12 m): up to δ at the end of the
    // single-pair zone, 10 µm·2.69/10.52 = 2.6 µm, less the curvature term.
    assert!(geo.peak_to_peak_m > 0.5e-6, "p-p {}", geo.peak_to_peak_m);
    eprintln!(
        "unloaded TE p-p {:.3e} m (geometry), worst FE − geometry {worst:.2e} m, recess {recess:.4e} m",
        geo.peak_to_peak_m
    );
}

/// A linear tip relief of 20 µm from the highest point of single-tooth contact to the tip, at a
/// light load (20 N·m, 16 positions): wherever a nominal two-pair position has a tooth in the
/// relieved zone whose relief exceeds four times the loaded approach (x located from the nominal
/// contact), the relieved design carries no load at all on that tooth and one pair bears, so k_m
/// there is a single pair's: with the single-pair zone's positions it lies on one curve k(x) of
/// the bearing tooth's contact position x, rising monotonically with x (measured 5.01e8 N/m at
/// x = −8.9 mm to 5.16e8 at −2.2 mm, then 5.17–5.19e8 in the single-pair zone, −1.5 … 1.5 mm;
/// the nominal two-pair value is 9.7e8), and within 5 % of the single-pair zone's; the nominal
/// pair carries about half the load on that tooth there.
#[test]
fn a_tip_relief_beyond_the_loaded_approach_takes_the_load_off_the_relieved_zone() {
    let base = spur("");
    let (recess, hpstc) = path(&base);
    let relieved = spur(&format!(
        "\n[modification.pinion]\ntip_relief_m = 2e-5\ntip_relief_start_roll_rad = {}\n",
        roll_at(&base, hpstc)
    ));
    let settings = CycleSettings {
        positions: 16,
        pinion_torque_n_m: 20.0,
        ..CycleSettings::spur_defaults()
    };
    let nominal = cycle(&base, &settings);
    let modified = cycle(&relieved, &settings);
    let share = |r: &PositionResult, k: i32| {
        let total: f64 = r.tooth_force_n.iter().map(|t| t.1).sum();
        r.tooth_force_n
            .iter()
            .find(|t| t.0 == k)
            .map_or(0.0, |t| t.1)
            / total
    };
    // The relief at x, and the loaded approach of the lightest single pair (F/k).
    let relief = |x: f64| 2e-5 * (x - hpstc) / (recess - hpstc);
    let mut single = (f64::INFINITY, f64::NEG_INFINITY);
    let mut relieved_k: Vec<(f64, f64)> = Vec::new();
    let mut single_points: Vec<(f64, f64)> = Vec::new();
    for (n, r) in nominal.iter().zip(&modified) {
        let contacts = tooth_contacts(&base, n);
        eprintln!(
            "phase {:.3}: nominal k {:.4e} N/m, contacts (tooth, x m) {contacts:.5?}; relieved k {:.4e} N/m, forces {:?}, TE0 {:.1e} m",
            n.mesh_phase, n.k_mesh_n_per_m, r.k_mesh_n_per_m, r.tooth_force_n, r.unloaded_te_m
        );
        // The relief starts where single contact ends: the unrelieved pair touches first
        // everywhere, so the unloaded TE stays zero.
        assert!(r.unloaded_te_m.abs() <= 1e-12, "TE0 {}", r.unloaded_te_m);
        if n.pairs_in_contact == 1 {
            single = (
                single.0.min(n.k_mesh_n_per_m),
                single.1.max(n.k_mesh_n_per_m),
            );
            single_points.push((contacts[0].1, n.k_mesh_n_per_m));
            continue;
        }
        let approach = n.loaded_te_m - n.unloaded_te_m;
        for &(k, x) in &contacts {
            // A tooth whose relief exceeds the approach of the pair alone (twice the shared one)
            // by a factor of two can never close.
            if x > hpstc && relief(x) > 4.0 * approach {
                assert!(
                    share(n, k) > 0.3 && share(n, k) < 0.7,
                    "nominal share {}",
                    share(n, k)
                );
                assert_eq!(share(r, k), 0.0, "relieved tooth {k} bears at x = {x}");
                assert_eq!(r.pairs_in_contact, 1);
                // The bearing tooth's contact (the other one of the nominal pair).
                let xb = contacts.iter().find(|c| c.0 != k).map_or(f64::NAN, |c| c.1);
                relieved_k.push((xb, r.k_mesh_n_per_m));
            }
        }
    }
    assert!(
        relieved_k.len() >= 3,
        "{} relieved positions",
        relieved_k.len()
    );
    eprintln!("single-pair k range {single:?}, relieved two-pair positions {relieved_k:?}");
    let mut curve = relieved_k.clone();
    curve.extend(single_points);
    curve.sort_by(|a, b| a.0.total_cmp(&b.0));
    for w in curve.windows(2) {
        assert!(
            w[1].1 > w[0].1,
            "a single pair's k(x) is not monotonic: {w:?}"
        );
    }
    for &(_, k) in &relieved_k {
        assert!(
            k > 0.95 * single.0 && k < 1.01 * single.1,
            "relieved k {k:e} vs single-pair {single:?}"
        );
    }
}

/// The Hertz ellipse of a gap A·x² + B·y² (A ≤ B) under load P, E* with
/// 1/E* = Σ(1 − ν²)/E (Johnson, Contact Mechanics, eqs. 3.63–3.64 and §4.2), e² = 1 − (b/a)²:
///
/// ```text
/// B/A = ((a/b)²·E(e) − K(e)) / (K(e) − E(e)),   a³ = 3P·(K − E) / (2π·E*·e²·A),
/// δ = b·K(e)·p₀/E*,   p₀ = 3P/(2π·a·b)
/// ```
///
/// (a along A). Returns (a, b, δ). K, E by the arithmetic-geometric mean. For a = b this is
/// Hertz's circle a³ = 3PR/(4E*), δ = a²/R (checked in the test).
fn hertz_ellipse(a_curv: f64, b_curv: f64, load_n: f64, e_star_pa: f64) -> (f64, f64, f64) {
    let ke = |e: f64| {
        let (mut a, mut g) = (1.0, (1.0 - e * e).sqrt());
        let (mut sum, mut p) = (0.5 * e * e, 0.5);
        for _ in 0..40 {
            let an = 0.5 * (a + g);
            let c = 0.5 * (a - g);
            g = (a * g).sqrt();
            a = an;
            p *= 2.0;
            sum += p * c * c;
        }
        let k = PI / (2.0 * a);
        (k, k * (1.0 - sum))
    };
    let ratio = |e: f64| {
        let (k, ee) = ke(e);
        (ee / (1.0 - e * e) - k) / (k - ee)
    };
    let (mut lo, mut hi) = (1e-9, 1.0 - 1e-15);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if ratio(mid) < b_curv / a_curv {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let e = 0.5 * (lo + hi);
    let (k, ee) = ke(e);
    let a = (3.0 * load_n * (k - ee) / (2.0 * PI * e_star_pa * e * e * a_curv)).cbrt();
    let b = a * (1.0 - e * e).sqrt();
    let p0 = 3.0 * load_n / (2.0 * PI * a * b);
    (a, b, b * k * p0 / e_star_pa)
}

/// A 10 µm lead crown on the pinion (gap C_β·(2z/b)² along the face: A = 4·C_β/b²) at the
/// single-pair position nearest the pitch point (of 4; ρ₁ = r₁ sin α + x, ρ₂ the rest of the
/// tangent length: B = 1/(2R*)), at 5 and 40 N·m:
/// the loaded contact's length along the face is Hertz's 2a (5.3 and 10.6 mm) to ± 1.5 axial
/// strips (the lattice counts whole strips of Δz = b/41), the approach is Hertz's δ to 10 % (the
/// half-space bodies interpolate a coarse flank grid; measured below), and the approach grows as
/// P^(2/3) (ratio 4 over the load ratio 8, to 5 %), not ∝ P as the uncrowned line contact's; the
/// crown lowers k_m at both loads.
#[test]
fn lead_crowning_shrinks_the_contact_to_the_hertz_ellipse() {
    // Hertz's circle as the ellipse's limit: a³ = 3PR/(4E*), δ = a²/R.
    let (a, b, d) = hertz_ellipse(50.0 * (1.0 - 1e-9), 50.0, 100.0, 1e11);
    let a_circle = (3.0_f64 * 100.0 * 0.01 / (4.0 * 1e11)).cbrt();
    assert!((a / a_circle - 1.0).abs() < 1e-6 && (b / a - 1.0).abs() < 1e-3);
    assert!((d / (a_circle * a_circle / 0.01) - 1.0).abs() < 1e-3);

    let cb = 1e-5;
    let crowned = spur(&format!("\n[modification.pinion]\ncrowning_m = {cb:e}\n"));
    let plain = spur("");
    let p = &crowned.pinion;
    let e_star = E_PA / (2.0 * (1.0 - NU * NU));
    let face = p.face_width_m;
    // The line of action's length between the base circles' tangent points: ρ₁ + ρ₂.
    let tangent_m =
        (p.pitch_radius_m() + crowned.gear.pitch_radius_m()) * p.pressure_angle_rad.sin();
    let mut approach = Vec::new();
    for torque in [5.0, 40.0] {
        // Four positions: phase 0.75 is the pitch point's (x = 0), a single pair; 41 strips make
        // the contact problems large, so no more positions than that.
        let settings = CycleSettings {
            positions: 4,
            pinion_torque_n_m: torque,
            axial_points: 41,
            ..CycleSettings::spur_defaults()
        };
        let plain_cycle = cycle(&plain, &settings);
        // The single-pair position nearest the pitch point.
        let (m, x) = plain_cycle
            .iter()
            .enumerate()
            .filter(|(_, r)| r.pairs_in_contact == 1)
            .map(|(m, r)| (m, tooth_contacts(&plain, r)[0].1))
            .min_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
            .unwrap();
        let n = &plain_cycle[m];
        let r = &cycle(&crowned, &settings)[m];
        assert_eq!(r.pairs_in_contact, 1);
        let rho1 = p.pitch_radius_m() * p.pressure_angle_rad.sin() + x;
        let rho2 = tangent_m - rho1;
        let r_star = rho1 * rho2 / (rho1 + rho2);
        let load = torque / p.base_radius_m();
        let (ha, _, hd) = hertz_ellipse(4.0 * cb / (face * face), 0.5 / r_star, load, e_star);
        let dz = face / settings.axial_points as f64;
        let mut strips: Vec<i64> = r
            .points
            .iter()
            .map(|q| (q.point_m.z / dz).round() as i64)
            .collect();
        strips.sort_unstable();
        strips.dedup();
        let length = strips.len() as f64 * dz;
        let delta = r.loaded_te_m - r.unloaded_te_m;
        eprintln!(
            "{torque} N·m at x = {:.2} mm: loaded length {:.2} mm (Hertz 2a {:.2} mm), approach {:.3} µm (Hertz {:.3} µm), k {:.4e} N/m (uncrowned {:.4e})",
            x * 1e3, length * 1e3, 2.0 * ha * 1e3, delta * 1e6, hd * 1e6, r.k_mesh_n_per_m, n.k_mesh_n_per_m
        );
        assert!(
            (length - 2.0 * ha).abs() <= 1.5 * dz,
            "length {length} vs 2a {}",
            2.0 * ha
        );
        assert!(
            (delta / hd - 1.0).abs() < 0.10,
            "approach {delta} vs Hertz {hd}"
        );
        assert!(r.k_mesh_n_per_m < n.k_mesh_n_per_m);
        approach.push(delta);
    }
    let ratio = approach[1] / approach[0];
    assert!(
        (ratio / 4.0 - 1.0).abs() < 0.05,
        "approach ratio {ratio} (Hertz 8^(2/3) = 4)"
    );
}
