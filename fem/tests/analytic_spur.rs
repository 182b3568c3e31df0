//! Tests of the potential-energy spur model (`fem::reference::analytic::spur`): Tian's closed integrals, the
//! validation case's cycle, convergence in the stations and the plane-strain modulus.

use fem::reference::analytic::tooth_beam::{BeamLoad, Elastic, ToothBeam};

use approx::assert_relative_eq;
use fem::reference::analytic::spur::*;

use crate::example_designs::spur_validation_pair as validation_pair;

/// Tian's (2004) closed integrals over the involute angle α from −α₁ to α₂ (r_b cancels):
/// the tooth of the module doc without its root segment must give the same numbers. This
/// checks the geometry (stations, load angle, lever arm) against the published form.
#[test]
fn involute_cantilever_matches_tians_integrals() {
    let pair = validation_pair();
    let g = &pair.pinion;
    let rb = g.base_radius_m();
    let a2 = g.half_thickness_angle_base_rad();
    let el = Elastic {
        youngs_modulus_pa: 206e9,
        poisson_ratio: 0.3,
        width_m: 0.02,
    };
    // Beam from the base circle only (Tian's cantilever).
    let tooth = SpurTooth::new(g, 0.5).expect("tooth");
    let skip = 1; // the first station is the root, the second the base circle
    let beam = ToothBeam {
        x_m: tooth.beam().x_m[skip..].to_vec(),
        half_thickness_m: tooth.beam().half_thickness_m[skip..].to_vec(),
    };
    let t = 0.5; // roll angle of the contact point
    let (xc, hc) = involute_station(rb, a2, t);
    let a1 = t - a2;
    let c = beam.compliance(
        &BeamLoad {
            x_contact_m: xc,
            half_thickness_contact_m: hc,
            load_angle_rad: a1,
        },
        &el,
    );
    // Tian's integrands, composite Simpson with 20000 panels.
    let n = 20000;
    let (lo, hi) = (-a1, a2);
    let f = |al: f64| {
        let den = al.sin() + (a2 - al) * al.cos();
        let num_b = 1.0 + a1.cos() * ((a2 - al) * al.sin() - al.cos());
        (
            3.0 * num_b * num_b * (a2 - al) * al.cos()
                / (2.0 * el.youngs_modulus_pa * el.width_m * den.powi(3)),
            1.2 * (1.0 + 0.3) * (a2 - al) * al.cos() * a1.cos().powi(2)
                / (el.youngs_modulus_pa * el.width_m * den),
            (a2 - al) * al.cos() * a1.sin().powi(2)
                / (2.0 * el.youngs_modulus_pa * el.width_m * den),
        )
    };
    let hstep = (hi - lo) / n as f64;
    let (mut sb, mut ss, mut sa) = (0.0, 0.0, 0.0);
    for i in 0..=n {
        let w = if i == 0 || i == n {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let (b, s, a) = f(lo + i as f64 * hstep);
        sb += w * b;
        ss += w * s;
        sa += w * a;
    }
    let (tb, ts, ta) = (sb * hstep / 3.0, ss * hstep / 3.0, sa * hstep / 3.0);
    // 400 stations with h linear between them: 1e-4 relative (measured ~1e-6 .. 1e-5).
    assert_relative_eq!(c.bending_m_per_n, tb, max_relative = 1e-4);
    assert_relative_eq!(c.shear_m_per_n, ts, max_relative = 1e-4);
    assert_relative_eq!(c.axial_m_per_n, ta, max_relative = 1e-4);
}

/// The validation case: ε_α = 1.6625 (the geometry's), two-pair zone 66 % of the cycle,
/// k_m two-level with the double-contact level above the single one, and the pitch-point
/// pair stiffness within the range of published potential-energy values for steel spur
/// gears of this size (a band, not a fit: 1.5e8 .. 3.5e8 N/m for b = 20 mm).
#[test]
fn validation_case_cycle_structure() {
    let pair = validation_pair();
    let opts = SpurOptions {
        positions: 400,
        pinion_torque_n_m: 500.0,
        ..SpurOptions::default()
    };
    let m = spur_mesh_stiffness(&pair, &opts).expect("stiffness");
    assert_relative_eq!(
        m.contact_ratio,
        pair.contact_ratio().expect("eps"),
        max_relative = 1e-12
    );
    let double = m.pairs_in_contact.iter().filter(|&&n| n == 2).count() as f64 / 400.0;
    // Sampling resolution 1/400.
    assert!(
        (double - (m.contact_ratio - 1.0)).abs() <= 1.0 / 400.0 + 1e-12,
        "double share {double}"
    );
    let kmin = m
        .k_mesh_n_per_m
        .iter()
        .cloned()
        .fold(f64::INFINITY, f64::min);
    let kmax = m.k_mesh_n_per_m.iter().cloned().fold(0.0, f64::max);
    assert!(kmax > 1.4 * kmin, "two-level curve: {kmin:e} .. {kmax:e}");
    let kp = m.pitch_point_pair_stiffness_n_per_m;
    eprintln!(
        "spur validation (analytic): mean {:.4e}, min {kmin:.4e}, max {kmax:.4e}, pitch pair {kp:.4e} N/m, terms {:?}",
        m.mean_n_per_m, m.pitch_point_terms
    );
    assert!(
        kp > 1.5e8 && kp < 3.5e8,
        "pitch-point pair stiffness {kp:e}"
    );
    for s in &m.load_share {
        assert_relative_eq!(s.iter().sum::<f64>(), 1.0, max_relative = 1e-12);
    }
}

/// Convergence of the involute sampling: the mean stiffness with the default stations is
/// within 1e-5 of a model with twice the stations.
#[test]
fn mean_is_converged_in_the_stations() {
    let pair = validation_pair();
    let model = SpurMeshModel::new(&pair, &SpurOptions::default()).expect("model");
    let coarse = model.mesh_stiffness(100, 0.0).mean_n_per_m;
    // Refined: rebuild the beams with every station split (linear h is refined by
    // inserting the exact involute midpoints).
    let mut fine = model.clone();
    let [fine_pinion, fine_gear] = fine.teeth_mut();
    for (tooth, g) in [(fine_pinion, &pair.pinion), (fine_gear, &pair.gear)] {
        let rb = g.base_radius_m();
        let psi = g.half_thickness_angle_base_rad();
        let t_tip = g.tip_roll_rad();
        let mut x = vec![tooth.beam().x_m[0]];
        let mut h = vec![tooth.beam().half_thickness_m[0]];
        let n = 2 * INVOLUTE_STATIONS;
        for i in 0..=n {
            let (xi, hi) = involute_station(rb, psi, t_tip * i as f64 / n as f64);
            x.push(xi);
            h.push(hi);
        }
        *tooth.beam_mut() = ToothBeam {
            x_m: x,
            half_thickness_m: h,
        };
    }
    let refined = fine.mesh_stiffness(100, 0.0).mean_n_per_m;
    assert_relative_eq!(coarse, refined, max_relative = 1e-5);
}

/// Plane strain scales the beam terms by exactly (1 − ν²) and leaves Hertz and the
/// foundation alone (the sources' formulas use E); the mean k_m rises accordingly.
#[test]
fn plane_strain_scales_only_the_beam_terms() {
    let pair = validation_pair();
    let stress = SpurMeshModel::new(&pair, &SpurOptions::default()).expect("model");
    let strain = SpurMeshModel::new(
        &pair,
        &SpurOptions {
            beam_modulus: BeamModulus::PlaneStrain,
            ..SpurOptions::default()
        },
    )
    .expect("model");
    let s = 3.0e-3;
    let (a, b) = (stress.pair_compliance(s), strain.pair_compliance(s));
    assert_relative_eq!(
        b.pinion.total_m_per_n(),
        0.91 * a.pinion.total_m_per_n(),
        max_relative = 1e-12
    );
    assert_relative_eq!(
        b.gear.bending_m_per_n,
        0.91 * a.gear.bending_m_per_n,
        max_relative = 1e-12
    );
    assert_eq!(a.hertz_m_per_n, b.hertz_m_per_n);
    assert_eq!(a.pinion_fillet_m_per_n, b.pinion_fillet_m_per_n);
    let (ma, mb) = (
        stress.mesh_stiffness(200, 0.0).mean_n_per_m,
        strain.mesh_stiffness(200, 0.0).mean_n_per_m,
    );
    eprintln!("spur validation mean k_m: plane stress {ma:.4e}, plane strain {mb:.4e} N/m");
    assert!(mb > ma);
}
