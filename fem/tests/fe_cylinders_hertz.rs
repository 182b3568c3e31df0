//! Hertz with the FE compliance of the colleague's hexahedra: the convergence of the contact
//! compliance with the contact element size (the "mesh fine enough" option, measured).

use approx::assert_relative_eq;

use fem::contact::cylinders::{fe_hertz_cylinders, CylinderCase};
use fem::element::Formulation;

fn case(h_over_b: f64) -> CylinderCase {
    CylinderCase {
        radius_1_m: 0.020,
        radius_2_m: 0.030,
        youngs_modulus_pa: 206e9,
        poisson_ratio: 0.3,
        load_per_length_n_per_m: 5.0e5,
        element_over_half_width: h_over_b,
        formulation: Formulation::Incompatible,
    }
}

/// Refine h₀/b = 0.7, 0.35, 0.175, 0.0875 (not commensurate with b, so that the facet grid does
/// not land on the Hertz edge by construction): the peak-pressure error must fall and end within
/// the 5 %, the half-width within 5 % (the edge estimate's resolution is ±h₀/2 = 4.4 %).
#[test]
fn fe_cylinders_converge_to_hertz() {
    let mut rows = Vec::new();
    for h in [0.7, 0.35, 0.175, 0.0875] {
        let r = match fe_hertz_cylinders(&case(h)) {
            Ok(r) => r,
            Err(e) => panic!("h0/b = {h}: {e}"),
        };
        // Every solve: equilibrium and complementarity to the 1e-8.
        assert!(r.residual < 1e-8, "residual {}", r.residual);
        let eb = r.half_width_m / r.hertz.half_width_m() - 1.0;
        let em = r.half_width_moment_m / r.hertz.half_width_m() - 1.0;
        let ep = r.peak_pressure_pa / r.hertz.peak_pressure_pa() - 1.0;
        eprintln!(
            "h0/b = {h:6.3}: dofs {:?}, b = {:.4} mm (Hertz {:.4}, {:+.2} %), moment b {:+.2} %, p0 = {:.1} MPa (Hertz {:.1}, {:+.2} %)",
            r.free_dofs,
            r.half_width_m * 1e3,
            r.hertz.half_width_m() * 1e3,
            100.0 * eb,
            100.0 * em,
            r.peak_pressure_pa * 1e-6,
            r.hertz.peak_pressure_pa() * 1e-6,
            100.0 * ep
        );
        rows.push((h, eb, ep, em));
    }
    let (_, eb, ep, em) = rows[rows.len() - 1];
    // The 5 % at the finest mesh (h₀ = b/8).
    assert!(
        eb.abs() < 0.05 && ep.abs() < 0.05,
        "finest: half-width {eb:+.4}, peak {ep:+.4}"
    );
    // The moment half-width integrates the whole profile: 2 % at b/11.
    assert!(em.abs() < 0.02, "finest: moment half-width {em:+.4}");
    // Convergence: the moment half-width error falls at every refinement (the peak pressure
    // samples p at facet centres, so its error is not monotone: −0.02 % at b/2.9 is luck).
    for w in rows.windows(2) {
        assert!(
            w[1].3.abs() < w[0].3.abs(),
            "moment half-width error does not fall: {rows:?}"
        );
    }
    assert!(
        rows[3].2.abs() < rows[0].2.abs(),
        "peak error does not fall: {rows:?}"
    );
    assert_relative_eq!(1.0 + ep, 1.0, max_relative = 0.05);
}
