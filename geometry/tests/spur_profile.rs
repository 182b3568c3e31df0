//! The spur tooth profile and the spur pair, checked against involute and rack-generation
//! identities and the ISO 6336 validation case.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use approx::assert_relative_eq;
use geometry::{Design, ProfileRegion, SpurGearDesign, SpurPair, ToothSide};
use nalgebra::{Point3, Vector2, Vector3};
use std::f64::consts::PI;

fn spur_case() -> SpurPair {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/spur-validation.toml"
    );
    match Design::from_file(std::path::Path::new(path)).expect("the bundled spur case is valid") {
        Design::Spur(p) => p,
        Design::FaceGear(_) => panic!("spur-validation.toml is a spur pair"),
    }
}

#[test]
fn radii_centre_distance_and_contact_ratio_of_the_iso_case() {
    let pair = spur_case();
    let (p, g) = (&pair.pinion, &pair.gear);
    // Exact decimal geometry: m = 4 mm, z = 25/40, h_a = 1.0 m, h_f = 1.25 m, x = 0.
    assert_relative_eq!(p.pitch_radius_m(), 0.050, max_relative = 1e-15);
    assert_relative_eq!(g.pitch_radius_m(), 0.080, max_relative = 1e-15);
    assert_relative_eq!(p.tip_radius_m(), 0.054, max_relative = 1e-15);
    assert_relative_eq!(p.root_radius_m(), 0.045, max_relative = 1e-15);
    assert_relative_eq!(
        p.base_radius_m(),
        0.050 * 20f64.to_radians().cos(),
        max_relative = 1e-15
    );
    // Standard centre distance; α_w = α to the inverse-involute's tolerance.
    assert_relative_eq!(
        pair.centre_distance_m().unwrap(),
        0.130,
        max_relative = 1e-12
    );
    // ISO 6336-1 gives ε_α = 1.663 (three decimals) for this pair (data/reference/iso6336_spur_validation.csv).
    let eps = pair.contact_ratio().unwrap();
    assert!((eps - 1.663).abs() < 5e-4, "contact ratio {eps}");
}

#[test]
fn involute_normals_are_tangent_to_the_base_circle() {
    let pair = spur_case();
    for gear in [&pair.pinion, &pair.gear] {
        let rb = gear.base_radius_m();
        let profile = gear.tooth_profile(40).unwrap();
        let mut count = 0;
        for q in profile
            .iter()
            .filter(|q| q.region == ProfileRegion::Involute)
        {
            // Distance from the centre to the normal line |p × n| equals r_b: rounding only.
            let d = (q.point_m.x * q.normal.y - q.point_m.y * q.normal.x).abs();
            assert_relative_eq!(d, rb, max_relative = 1e-13);
            count += 1;
        }
        assert!(count >= 2 * 39);
    }
}

#[test]
fn tooth_thickness_on_the_pitch_circle_is_half_the_circular_pitch() {
    let pair = spur_case();
    for gear in [&pair.pinion, &pair.gear] {
        let r = gear.pitch_radius_m();
        // Find the roll angle where the right flank crosses the pitch circle by bisection on
        // the generated point's radius (not on the closed form t = tan α).
        let (mut lo, mut hi) = (gear.form_roll_rad(), gear.tip_roll_rad());
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if gear.involute_point(ToothSide::Right, mid).0.norm() < r {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let p = gear.involute_point(ToothSide::Right, 0.5 * (lo + hi)).0;
        let q = gear.involute_point(ToothSide::Left, 0.5 * (lo + hi)).0;
        let arc = r * (p.x.atan2(p.y) - q.x.atan2(q.y));
        // πm/2 for no shift; bisection to 1e-16 rad leaves only rounding.
        assert_relative_eq!(arc, PI * gear.module_m / 2.0, max_relative = 1e-12);
    }
}

#[test]
fn base_pitch_is_pi_m_cos_alpha() {
    let pair = spur_case();
    let g = &pair.pinion;
    let step = 2.0 * PI / f64::from(g.teeth);
    let rot = |v: Vector2<f64>, a: f64| {
        Vector2::new(a.cos() * v.x - a.sin() * v.y, a.sin() * v.x + a.cos() * v.y)
    };
    for t in [g.form_roll_rad() + 0.05, 0.45, g.tip_roll_rad() - 0.02] {
        let (p, n) = g.involute_point(ToothSide::Right, t);
        // The neighbouring tooth's right flank (clockwise, toward +x): find where the normal
        // line through p meets it, by bisection on its roll angle.
        let cross = |t2: f64| {
            let q = rot(g.involute_point(ToothSide::Right, t2).0, -step);
            let d = q - p;
            d.x * n.y - d.y * n.x
        };
        let (mut lo, mut hi) = (0.0, 2.0);
        assert!(cross(lo) * cross(hi) < 0.0);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if cross(lo) * cross(mid) <= 0.0 {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        let q = rot(g.involute_point(ToothSide::Right, lo).0, -step);
        // Distance along the common normal = base pitch πm·cos α, to rounding.
        assert_relative_eq!(
            (q - p).norm(),
            PI * g.module_m * g.pressure_angle_rad.cos(),
            max_relative = 1e-10
        );
        assert_relative_eq!((q - p).norm(), g.base_pitch_m(), max_relative = 1e-10);
    }
}

#[test]
fn profile_is_continuous_ordered_and_its_normals_point_out() {
    let pair = spur_case();
    for gear in [&pair.pinion, &pair.gear] {
        let prof = gear.tooth_profile(30).unwrap();
        let first = prof.first().unwrap();
        let last = prof.last().unwrap();
        let half_pitch = PI / f64::from(gear.teeth);
        // Ends at the middles of the neighbouring spaces, on the root circle.
        assert_relative_eq!(
            first.point_m.x.atan2(first.point_m.y),
            -half_pitch,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            last.point_m.x.atan2(last.point_m.y),
            half_pitch,
            max_relative = 1e-12
        );
        assert_relative_eq!(
            first.point_m.norm(),
            gear.root_radius_m(),
            max_relative = 1e-12
        );
        // Region order on each side.
        let regions: Vec<ProfileRegion> = prof.iter().map(|q| q.region).collect();
        let mut order = regions.clone();
        order.dedup();
        use ProfileRegion::*;
        assert_eq!(
            order,
            vec![Root, Fillet, Involute, TopLand, Involute, Fillet, Root]
        );
        for w in prof.windows(3) {
            assert_relative_eq!(w[1].normal.norm(), 1.0, max_relative = 1e-13);
            // The walk is clockwise with material on the right: the outward normal is the chord
            // turned +90°. Away from the tip corner chord and normal agree to O(spacing).
            let chord = w[2].point_m - w[0].point_m;
            let left = Vector2::new(-chord.y, chord.x).normalize();
            let corner = w[1].region != w[0].region || w[1].region != w[2].region;
            let cos = left.dot(&w[1].normal);
            if corner {
                assert!(cos > 0.3, "normal at a junction points out (cos {cos})");
            } else {
                // 0.99: the chord spans two spacings of a smooth curve.
                assert!(
                    cos > 0.99,
                    "normal along a segment (cos {cos}) at {:?}",
                    w[1]
                );
            }
            // No gaps: consecutive points closer than a quarter module.
            assert!((w[1].point_m - w[0].point_m).norm() < 0.25 * gear.module_m);
        }
    }
}

#[test]
fn rack_fillet_meets_the_involute_tangentially() {
    // Two independent constructions (the rack's tip-circle envelope and the closed-form
    // involute with ψ_p = π/(2N)) must meet with equal positions and normals; a wrong tooth
    // thickness or rack placement would open a gap of order 1e-5 m.
    let pair = spur_case();
    for gear in [&pair.pinion, &pair.gear] {
        let a = gear.pressure_angle_rad;
        let (pf, nf, _) = gear.fillet_point(ToothSide::Right, PI / 2.0 - a);
        let (pi, ni) = gear.involute_point(ToothSide::Right, gear.form_roll_rad());
        assert!(
            (pf - pi).norm() < 1e-12 * gear.pitch_radius_m() * 10.0,
            "gap {}",
            (pf - pi).norm()
        );
        assert!((nf - ni).norm() < 1e-9, "normal jump {}", (nf - ni).norm());
        // And the rack's tip land generates the root circle.
        let (p0, n0, phi0) = gear.fillet_point(ToothSide::Right, 0.0);
        assert_relative_eq!(p0.norm(), gear.root_radius_m(), max_relative = 1e-14);
        assert_relative_eq!(n0.dot(&p0.normalize()), 1.0, max_relative = 1e-14);
        assert!(phi0 < PI / f64::from(gear.teeth));
        // Below the involute's base circle: the form radius lies above r_b.
        assert!(gear.form_radius_m() > gear.base_radius_m());
    }
}

#[test]
fn flanks_mirror_each_other() {
    let pair = spur_case();
    let prof = pair.gear.tooth_profile(25).unwrap();
    let n = prof.len();
    assert_eq!(n % 2, 1, "odd count: the tooth centre appears once");
    for i in 0..n {
        let (a, b) = (&prof[i], &prof[n - 1 - i]);
        assert!(
            (a.point_m.x + b.point_m.x).abs() < 1e-15 && (a.point_m.y - b.point_m.y).abs() < 1e-15
        );
        assert!((a.normal.x + b.normal.x).abs() < 1e-15 && (a.normal.y - b.normal.y).abs() < 1e-15);
        assert_eq!(a.region, b.region);
    }
}

/// Conjugate action of the posed pair: at every pinion angle each pinion flank point whose normal
/// passes through the pitch point lies on a gear flank, with opposite normals (zero backlash).
#[test]
fn posed_pair_touches_on_both_flanks_without_gap() {
    let pair = spur_case();
    let (p, g) = (&pair.pinion, &pair.gear);
    let a = pair.centre_distance_m().unwrap();
    let pitch_point = Point3::new(
        0.0,
        a * p.pitch_radius_m() / (p.pitch_radius_m() + g.pitch_radius_m()),
        0.0,
    );
    let n1 = f64::from(p.teeth);
    let n2 = f64::from(g.teeth);
    let mut checked = 0;
    for k in 0..8 {
        let phi1 = (k as f64 / 8.0 - 0.5) * 2.0 * PI / n1;
        let phi2 = phi1 * n1 / n2;
        let pp = pair.pinion_pose(phi1);
        let gp = pair.gear_pose(phi2).unwrap();
        for side in [ToothSide::Left, ToothSide::Right] {
            let world = |t: f64| {
                let (q, n) = p.involute_point(side, t);
                (
                    pp * Point3::new(q.x, q.y, 0.0),
                    pp * Vector3::new(n.x, n.y, 0.0),
                )
            };
            // Normal line through the pitch point: (I − P) × n = 0.
            let f = |t: f64| {
                let (q, n) = world(t);
                let d = pitch_point - q;
                d.x * n.y - d.y * n.x
            };
            let (mut lo, mut hi) = (p.form_roll_rad(), p.tip_roll_rad());
            if f(lo) * f(hi) > 0.0 {
                continue;
            }
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(lo) * f(mid) <= 0.0 {
                    hi = mid
                } else {
                    lo = mid
                }
            }
            let (q, n) = world(lo);
            // The gear's point there: nearest point over both gear flanks and nearby teeth.
            let local = gp.inverse() * q;
            let mut best = f64::INFINITY;
            let mut best_n = Vector3::zeros();
            for tooth in -2..=2 {
                let ang = 2.0 * PI * tooth as f64 / n2;
                let (s, c) = ang.sin_cos();
                let lq = Vector2::new(c * local.x + s * local.y, -s * local.x + c * local.y);
                for gside in [ToothSide::Left, ToothSide::Right] {
                    let (mut lo2, mut hi2) = (g.form_roll_rad() - 0.05, g.tip_roll_rad() + 0.05);
                    // Golden-section search of the distance.
                    let dist = |t: f64| (g.involute_point(gside, t).0 - lq).norm();
                    for _ in 0..200 {
                        let m1 = hi2 - 0.618_033_988_75 * (hi2 - lo2);
                        let m2 = lo2 + 0.618_033_988_75 * (hi2 - lo2);
                        if dist(m1) < dist(m2) {
                            hi2 = m2
                        } else {
                            lo2 = m1
                        }
                    }
                    let d = dist(lo2);
                    if d < best {
                        best = d;
                        let gn = g.involute_point(gside, lo2).1;
                        let gnr = Vector2::new(c * gn.x - s * gn.y, s * gn.x + c * gn.y);
                        best_n = gp * Vector3::new(gnr.x, gnr.y, 0.0);
                    }
                }
            }
            // 1e-10 m: bisection and golden section to 1e-12 in roll angle.
            assert!(best < 1e-10, "gap {best} m at phi1 {phi1} side {side:?}");
            assert_relative_eq!(best_n.dot(&n), -1.0, epsilon = 1e-8);
            checked += 1;
        }
    }
    assert!(checked >= 8, "checked {checked}");
}

#[test]
fn undercut_and_bad_keys_are_refused_with_the_key_and_range() {
    let base = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/spur-validation.toml"
    ))
    .unwrap();
    // 12 teeth at 20° with h_f = 1.25, ρ = 0.38 is undercut (the limit is 17.1 teeth).
    let bad = base.replacen("teeth = 25", "teeth = 12", 1);
    let err = Design::from_toml_str(&bad, "case.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("case.toml") && err.contains("pinion.teeth") && err.contains("17.097"),
        "{err}"
    );
    let bad = base.replace("pressure_angle_deg = 20.0", "pressure_angle_deg = 50.0");
    let err = Design::from_toml_str(&bad, "case.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("tooth.pressure_angle_deg") && err.contains("(0, 45)"),
        "{err}"
    );
    let bad = base.replace(
        "face_width_m = 0.020\naddendum",
        "face_width_mm = 20\naddendum",
    );
    let err = Design::from_toml_str(&bad, "case.toml")
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("case.toml") && err.contains("face_width_mm"),
        "{err}"
    );
    let bad = base.replacen(
        "rack_tip_radius_coefficient = 0.38",
        "rack_tip_radius_coefficient = 0.6",
        1,
    );
    let err = Design::from_toml_str(&bad, "case.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("pinion.rack_tip_radius_coefficient"), "{err}");
}

#[test]
fn full_round_rack_tip_gives_no_root_segment() {
    let pair = spur_case();
    let mut g: SpurGearDesign = pair.gear.clone();
    g.rack_tip_radius_coefficient = g.rack_tip_radius_max_coefficient();
    g.validate("gear").unwrap();
    let prof = g.tooth_profile(10).unwrap();
    let roots = prof
        .iter()
        .filter(|q| q.region == ProfileRegion::Root)
        .count();
    assert_eq!(roots, 0);
    // The fillet then ends at the space middle.
    let last = prof.last().unwrap();
    assert_relative_eq!(
        last.point_m.x.atan2(last.point_m.y),
        PI / f64::from(g.teeth),
        max_relative = 1e-12
    );
}

#[test]
fn involute_distance_is_zero_on_the_flank_and_grows_outside() {
    let pair = spur_case();
    let g = &pair.pinion;
    for side in [ToothSide::Left, ToothSide::Right] {
        for t in [0.2, 0.35, 0.5] {
            let (p, n) = g.involute_point(side, t);
            let Some((d, roll)) = g.involute_normal_distance(side, p) else {
                panic!("outside base")
            };
            // On the curve: exact up to round-off of r ~ 0.05 m: 1e-15 m.
            assert!(
                d.abs() < 1e-15 && (roll - t).abs() < 1e-12,
                "{side:?} t {t}: d {d}, roll {roll}"
            );
            // 10 µm along the outward normal: the distance is 10 µm (the normal line is the
            // involute's normal, exact).
            let (d2, roll2) = g
                .involute_normal_distance(side, p + n * 1e-5)
                .expect("outside base");
            assert!(
                (d2 - 1e-5).abs() < 1e-15 && (roll2 - t).abs() < 1e-10,
                "{d2} {roll2}"
            );
        }
    }
}
