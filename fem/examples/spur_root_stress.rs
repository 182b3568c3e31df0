//! Root stress and contact pressure of the spur validation case over the mesh cycle against
//! ISO 6336-3 (σ_F0) and ISO 6336-2 (σ_H0): `cargo run --release -p facegear-fem --example
//! spur_root_stress -- [config] [positions] [refine]`.

use fem::cycle::spur::spur_mesh_cycle;
use fem::cycle::CycleSettings;
use fem::mesh::settings::MeshSettings;
use fem::reference::iso6336_strength::nominal_stresses;
use fem::stress::cycle::CycleStress;
use geometry::Design;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("examples/spur-validation.toml");
    let positions: usize = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(20);
    let refine: f64 = args.get(3).map(|s| s.parse()).transpose()?.unwrap_or(1.0);
    let text = std::fs::read_to_string(path)?;
    let Design::Spur(pair) = Design::from_toml_str(&text, path)? else {
        return Err("not a spur pair".into());
    };
    let mesh = MeshSettings::from_toml_str(&text)?.refined(refine);
    let t0 = Instant::now();
    let bodies = fem::fe_bodies::spur_fe_bodies(&pair, &mesh, [1, 1])?;
    let t1 = Instant::now();
    let settings = CycleSettings {
        positions,
        pinion_torque_n_m: 500.0,
        ..CycleSettings::spur_defaults()
    };
    let res = spur_mesh_cycle(
        &pair,
        &bodies.pinion_flank,
        &bodies.gear_flank,
        pair.material.youngs_modulus_pa,
        pair.material.poisson_ratio,
        &settings,
    )?;
    let t2 = Instant::now();
    let cs = CycleStress::new(&bodies.pinion, &bodies.gear)?;
    let st = cs.positions(&bodies.pinion, &bodies.gear, &res)?;
    let t3 = Instant::now();
    let iso = nominal_stresses(&pair, settings.pinion_torque_n_m)?;
    println!("phase  pairs  W (N)   sigma_p (MPa) comp_p  sigma_g comp_g  pmax (MPa) tooth_p tooth_g  shares");
    for (r, s) in res.iter().zip(&st) {
        println!(
            "{:.3}  {}  {:8.1}  {:7.1} {:7.1}  {:7.1} {:7.1}  {:7.0}  {} {}  {:?}",
            r.mesh_phase,
            r.pairs_in_contact,
            s.normal_force_n,
            s.pinion.tension_pa * 1e-6,
            s.pinion.compression_pa * 1e-6,
            s.gear.tension_pa * 1e-6,
            s.gear.compression_pa * 1e-6,
            r.max_pressure_pa * 1e-6,
            s.pinion.tension_at.1,
            s.gear.tension_at.1,
            r.tooth_force_n
                .iter()
                .map(|t| (t.0, t.1.round()))
                .collect::<Vec<_>>()
        );
    }
    let maxp = st.iter().map(|s| s.pinion.tension_pa).fold(0.0, f64::max);
    let maxg = st.iter().map(|s| s.gear.tension_pa).fold(0.0, f64::max);
    println!("ISO 6336-3: {:#?}", iso.root);
    println!(
        "sigma_F0 pinion {:.1} MPa, gear {:.1} MPa; FE max pinion {:.1} ({:+.1} %), gear {:.1} ({:+.1} %)",
        iso.root_stress_pa[0] * 1e-6,
        iso.root_stress_pa[1] * 1e-6,
        maxp * 1e-6,
        100.0 * (maxp / iso.root_stress_pa[0] - 1.0),
        maxg * 1e-6,
        100.0 * (maxg / iso.root_stress_pa[1] - 1.0)
    );
    println!(
        "sigma_H0 {:.1} MPa (Z_H {:.4} Z_E {:.1} Z_eps {:.4} Z_B {:.4})",
        iso.contact_stress_pa * 1e-6,
        iso.zone_factor,
        iso.elasticity_factor_sqrt_pa * 1e-3,
        iso.contact_ratio_factor,
        iso.single_pair_factor
    );
    println!(
        "fillet nodes {} + {}; compliance {:.2} s, cycle {:.2} s, stresses {:.2} s",
        cs.pinion.n_nodes(),
        cs.gear.n_nodes(),
        (t1 - t0).as_secs_f64(),
        (t2 - t1).as_secs_f64(),
        (t3 - t2).as_secs_f64()
    );
    Ok(())
}
