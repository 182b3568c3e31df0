//! The spur validation case by FE contact: `cargo run --release -p facegear-fem --example
//! spur_stiffness -- [config] [refine] [group_roll] [group_z] [positions] [profile_points]
//! [axial_points] [raw|near] [options]` (`raw`: no near-field correction; options, comma
//! separated: `keep-face`, the refinement leaves `face_width_elements` as the config has it, an
//! in-plane refinement; `facet-grid`, one patch per facet of the refined mesh, the grid refined
//! with the mesh as before it was held).
//!
//! `refine` multiplies every element count and keeps the flank compliance's patch grid (that
//! of the unrefined mesh, or the config's `contact_profile_patches`, `contact_face_patches`);
//! `group_roll`, `group_z` group that grid's patches further (1 1: as they are).

use fem::cycle::spur::spur_mesh_cycle;
use fem::cycle::table::cycle_table;
use fem::cycle::CycleSettings;
use fem::fe_bodies::spur_fe_compliance;
use fem::mesh::settings::MeshSettings;
use geometry::Design;
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().collect();
    let path = args
        .get(1)
        .map(String::as_str)
        .unwrap_or("examples/spur-validation.toml");
    let refine: f64 = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(1.0);
    let gr: usize = args.get(3).map(|s| s.parse()).transpose()?.unwrap_or(1);
    let gz: usize = args.get(4).map(|s| s.parse()).transpose()?.unwrap_or(1);
    let positions: usize = args.get(5).map(|s| s.parse()).transpose()?.unwrap_or(20);
    let defaults = CycleSettings::spur_defaults();
    let profile_points: usize = args
        .get(6)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(defaults.profile_points);
    let axial_points: usize = args
        .get(7)
        .map(|s| s.parse())
        .transpose()?
        .unwrap_or(defaults.axial_points);
    let near_field = args.get(8).map(|s| s != "raw").unwrap_or(true);
    let text = std::fs::read_to_string(path)?;
    let Design::Spur(pair) = Design::from_toml_str(&text, path)? else {
        return Err("not a spur pair".into());
    };
    let base = MeshSettings::from_toml_str(&text)?;
    let mut mesh = base.refined(refine);
    let options: Vec<&str> = args
        .get(9)
        .map(|s| s.split(',').collect())
        .unwrap_or_default();
    for o in &options {
        match *o {
            "keep-face" => mesh.face_width_elements = base.face_width_elements,
            "facet-grid" => {
                mesh.contact_profile_patches = 0;
                mesh.contact_face_patches = 0;
            }
            other => return Err(format!("unknown option {other:?}: keep-face, facet-grid").into()),
        }
    }
    let t0 = Instant::now();
    let (pc, gc, stats) = spur_fe_compliance(&pair, &mesh, [gr, gz])?;
    let t1 = Instant::now();
    let settings = CycleSettings {
        positions,
        profile_points,
        axial_points,
        near_field_correction: near_field,
        ..defaults
    };
    let res = spur_mesh_cycle(
        &pair,
        &pc,
        &gc,
        pair.material.youngs_modulus_pa,
        pair.material.poisson_ratio,
        &settings,
    )?;
    let t2 = Instant::now();
    for r in &res {
        println!(
            "phase {:.3}: k {:.4e} N/m, TE {:.3} um, pairs {}, pmax {:.0} MPa, forces {:?}, n {}, it {}, res {:.1e}",
            r.mesh_phase, r.k_mesh_n_per_m, r.loaded_te_m * 1e6, r.pairs_in_contact, r.max_pressure_pa * 1e-6,
            r.tooth_force_n.iter().map(|t| (t.0, t.1.round())).collect::<Vec<_>>(), r.candidates, r.iterations, r.residuals.max()
        );
    }
    let table = cycle_table(&res, table::TableMeta::default())?;
    let single = res
        .iter()
        .filter(|r| r.pairs_in_contact == 1)
        .map(|r| r.k_mesh_n_per_m)
        .collect::<Vec<_>>();
    println!(
        "mean k_m {:.4e} N/m, single-pair mean {:.4e} N/m ({} positions), dofs {} + {}, patches {:?}, compliance {:.2} s, contact {:.2} s",
        table.mean_k_mesh_n_per_m(),
        single.iter().sum::<f64>() / single.len().max(1) as f64,
        single.len(),
        stats.pinion.n_free_dofs,
        stats.gear.n_free_dofs,
        stats.patches,
        (t1 - t0).as_secs_f64(),
        (t2 - t1).as_secs_f64()
    );
    Ok(())
}
