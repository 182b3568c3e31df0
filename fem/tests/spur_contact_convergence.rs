//! Mesh convergence of the spur case's mean mesh stiffness with the contact's coarse patch grid
//! held fixed in physical size (issue 12, item 2).
//!
//! The contact compliance is the FE compliance of uniform loads on coarse flank patches,
//! interpolated, plus Love's half-space near field with the coarse patches' own half-space part
//! subtracted ([`fem::contact::FlankCompliance`]). When each patch is one FE facet (the grid
//! `[1, 1]` that `facegear stiffness` uses), the patch shrinks with the elements: the FE never
//! resolves the load of its own patch, and the subtracted half-space part assumes it does, so
//! the error moves with the grid and the mean converges at an observed order of about 0.5
//! (README, mesh convergence). Here the grid is the same physical one at every refinement
//! (`MeshSettings::refined` keeps `contact_profile_patches` at the unrefined flank count): a
//! patch is 1, 2, 3 facets at ×1, ×2, ×3, and what is refined is the FE alone.
//!
//! Reduced case (so that ×3 runs in CI): the spur validation case's pair, load and in-plane
//! counts (`examples/spur-validation.toml`), whole bodies, one element across the face width and
//! one contact strip (a spur pair without lead modification carries a uniform line load, and
//! refining across the face changes the case's mean by only −0.2 % at ×2), refined in the plane
//! only. With the facet grid it changes by −1.61 % at ×2 (the full case: −1.54 %) at an observed
//! order of 0.48 (the full case: 0.6), so it has the full case's behaviour.

use fem::cycle::spur::spur_mesh_cycle;
use fem::cycle::table::cycle_table;
use fem::cycle::CycleSettings;
use fem::fe_bodies::spur_fe_compliance;
use fem::mesh::settings::MeshSettings;
use geometry::Design;

/// Mean k_m [N/m] of the reduced case at in-plane refinement `refine` with the patch grid of the
/// unrefined mesh ([`MeshSettings::refined`] holds it: `refine` facets per patch along the
/// profile).
fn mean_k_mesh(text: &str, path: &str, refine: usize) -> f64 {
    let Design::Spur(pair) = Design::from_toml_str(text, path).expect("spur case") else {
        panic!("{path} is not a spur pair");
    };
    let mut base = MeshSettings::from_toml_str(text).expect("[fem]");
    base.face_width_elements = 1;
    // `refined` keeps the unrefined mesh's patch grid (contact_profile_patches = its
    // flank_elements): `refine` facets per patch along the profile.
    let mut mesh = base.refined(refine as f64);
    mesh.face_width_elements = 1;
    assert_eq!(mesh.contact_patch_group().expect("divides"), [refine, 1]);
    let (pc, gc, _) = spur_fe_compliance(&pair, &mesh, [1, 1]).expect("compliance");
    let settings = CycleSettings {
        positions: 20,
        pinion_torque_n_m: 500.0,
        axial_points: 1,
        ..CycleSettings::spur_defaults()
    };
    let res = spur_mesh_cycle(
        &pair,
        &pc,
        &gc,
        pair.material.youngs_modulus_pa,
        pair.material.poisson_ratio,
        &settings,
    )
    .expect("mesh cycle");
    cycle_table(&res, table::TableMeta::default())
        .expect("table")
        .mean_k_mesh_n_per_m()
}

/// The observed order p of three values at element sizes h, h/r1, h/r2 (r2 > r1 > 1), from
/// (k1 − k2)/(k1 − k3) = (1 − r1^−p)/(1 − r2^−p), solved by bisection on [0.05, 6]; `None` when
/// no order in that range fits (changes not monotone).
fn observed_order(k: [f64; 3], r1: f64, r2: f64) -> Option<f64> {
    let ratio = (k[1] - k[0]) / (k[2] - k[0]);
    let f = |p: f64| (1.0 - r1.powf(-p)) / (1.0 - r2.powf(-p)) - ratio;
    let (mut lo, mut hi) = (0.05, 6.0);
    if !ratio.is_finite() || f(lo) * f(hi) > 0.0 {
        return None;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if f(lo) * f(mid) <= 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

#[test]
fn observed_order_checks_a_known_sequence() {
    // k = 1 + h² at h = 1, 1/2, 1/3 is order 2 exactly: the bisection finds it to 1e-9.
    let k = [2.0, 1.25, 1.0 + 1.0 / 9.0];
    let p = observed_order(k, 2.0, 3.0).expect("monotone");
    assert!((p - 2.0).abs() < 1e-9, "p = {p}");
    assert!(observed_order([1.0, 1.1, 0.9], 2.0, 3.0).is_none());
}

/// Measured (2-core machine under load): k_m 3.7357e8, 3.6705e8, 3.6563e8 N/m at ×1, ×2, ×3,
/// observed order 1.72, Richardson limit 3.6422e8 N/m; 40–65 s wall.
#[test]
fn spur_mean_k_mesh_converges_at_order_above_one_and_a_half_on_a_fixed_patch_grid() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../examples/spur-validation.toml"
    );
    let text = std::fs::read_to_string(path).expect("examples/spur-validation.toml");
    let k = [1, 2, 3].map(|r| mean_k_mesh(&text, path, r));
    for v in k {
        assert!(v.is_finite() && v > 0.0, "k_m = {v}");
    }
    // Softer with every refinement (the FE is stiff from above).
    assert!(k[0] > k[1] && k[1] > k[2], "not monotone: {k:?}");
    let p = observed_order(k, 2.0, 3.0).expect("an order fits");
    // Richardson: k∞ = k3 + (k3 − k2)/((h2/h3)^p − 1), h2/h3 = 3/2.
    let limit = k[2] + (k[2] - k[1]) / (1.5f64.powf(p) - 1.0);
    eprintln!(
        "k_m {:.4e} {:.4e} {:.4e} N/m, observed order {p:.2}, limit {limit:.4e} N/m ({:+.2} % from ×1)",
        k[0],
        k[1],
        k[2],
        100.0 * (limit / k[0] - 1.0)
    );
    // The requirement; a smooth FE problem gives 2 (the incompatible-mode bricks), the
    // measured 1.72 is the uniform patch load's pressure jump at the patch edges.
    assert!(p >= 1.5, "observed order {p:.2} < 1.5 ({k:?})");
    assert!(
        p <= 3.0,
        "observed order {p:.2} above what the elements can give"
    );
    // The finest mesh (3 × the case's in-plane counts) lies within 1 % of the limit (measured
    // 0.37 %): the remaining error of the FE part, stated for the README's table.
    assert!(
        limit < k[2] && (k[2] - limit) / limit < 0.01,
        "limit {limit:.4e}"
    );
}
