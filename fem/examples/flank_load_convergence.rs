//! Mesh convergence of one spur body without contact: a uniform normal pressure over the whole
//! loaded flank of the centre tooth (the total force F_n = T/r_b), and its work-conjugate
//! approach δ = Σ_f (F_f/F_n)·ū_f (ū_f the facet's mean normal displacement). The load covers a
//! whole face of the body, so δ has a finite limit and a smooth problem converges at order 2 in
//! the element size; a slower order points at a singularity of the body itself (the tied bore's
//! edges, the fillet), not at the contact.
//!
//! `cargo run --release -p facegear-fem --example flank_load_convergence -- [config] [refine...]`

use faer::Par;
use fem::boundary::Constraints;
use fem::element::Formulation;
use fem::material::Material;
use fem::mesh::settings::MeshSettings;
use fem::mesh::spur::spur_body;
use fem::solve::{FactorizedBody, LoadPoint};
use geometry::Design;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("examples/spur-validation.toml");
    let refines: Vec<f64> = if args.len() > 2 {
        args[2..]
            .iter()
            .map(|s| s.parse())
            .collect::<Result<_, _>>()?
    } else {
        vec![1.0, 1.5, 2.0]
    };
    let text = std::fs::read_to_string(path)?;
    let Design::Spur(pair) = Design::from_toml_str(&text, path)? else {
        return Err("not a spur pair".into());
    };
    let base = MeshSettings::from_toml_str(&text)?;
    let material = Material::new(pair.material.youngs_modulus_pa, pair.material.poisson_ratio)?;
    let g = &pair.pinion;
    let force_n = 500.0 / g.base_radius_m();
    let mut rows: Vec<(f64, usize, f64)> = Vec::new();
    for &refine in &refines {
        let t0 = Instant::now();
        let settings = base.refined(refine);
        let body = spur_body(g, &settings, 0)?;
        let mut cons = Constraints::free(body.mesh.n_nodes());
        cons.hold_set(&body.mesh, "hub")?;
        let facets = body.mesh.facet_set("tooth0_left_flank")?.to_vec();
        let area: f64 = facets
            .iter()
            .map(|&f| body.mesh.facet_normal_area(f).1)
            .sum();
        let loads: Vec<(LoadPoint, f64)> = facets
            .iter()
            .map(|&f| {
                let (n, a) = body.mesh.facet_normal_area(f);
                (
                    LoadPoint::facet_uniform(&body.mesh, f, -n),
                    force_n * a / area,
                )
            })
            .collect();
        let fb = FactorizedBody::new(
            body.mesh.clone(),
            material,
            Formulation::Incompatible,
            &cons,
            Par::Seq,
        )?;
        let u = fb.displacement(&loads)?;
        let approach_m: f64 = loads
            .iter()
            .map(|(p, f)| {
                f / force_n
                    * p.weights
                        .iter()
                        .map(|&(node, w)| w * p.direction.dot(&u[node]))
                        .sum::<f64>()
            })
            .sum();
        let dofs = fb.stats.n_free_dofs;
        println!(
            "refine {refine}: {dofs} dofs, flank area {:.4e} m², approach {approach_m:.6e} m, compliance {:.6e} m/N ({:.1} s)",
            area,
            approach_m / force_n,
            t0.elapsed().as_secs_f64()
        );
        rows.push((refine, dofs, approach_m));
    }
    if rows.len() >= 3 {
        // Observed order from three refinements h, h/r1, h/r2 (solved by bisection on p).
        let (r1, r2) = (rows[1].0 / rows[0].0, rows[2].0 / rows[0].0);
        let (d1, d2) = (rows[1].2 - rows[0].2, rows[2].2 - rows[0].2);
        let ratio = d2 / d1;
        let f = |p: f64| (1.0 - r2.powf(-p)) / (1.0 - r1.powf(-p)) - ratio;
        let (mut lo, mut hi) = (0.05, 6.0);
        if f(lo) * f(hi) < 0.0 {
            for _ in 0..100 {
                let mid = 0.5 * (lo + hi);
                if f(lo) * f(mid) <= 0.0 {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            let p = 0.5 * (lo + hi);
            let limit = rows[0].2 + d1 / (1.0 - r1.powf(-p));
            println!(
                "observed order {p:.2}; extrapolated approach {limit:.6e} m ({:+.2} % from the first mesh)",
                100.0 * (limit / rows[0].2 - 1.0)
            );
        } else {
            println!("changes {d1:.3e}, {d2:.3e} m: no order fits (not monotone)");
        }
    }
    Ok(())
}
