//! Assembly and sparse Cholesky factorization of the spur validation case's pinion body (whole
//! gear, default `[fem]` density), and a block of 64 compliance right-hand sides.
//!
//! `cargo bench -p facegear-fem --features bench --bench pinion_factor`

use criterion::{criterion_group, criterion_main, Criterion};
use fem::boundary::Constraints;
use fem::element::Formulation;
use fem::material::Material;
use fem::mesh::settings::MeshSettings;
use fem::mesh::spur::spur_body;
use fem::solve::{FactorizedBody, LoadPoint, Par};
use geometry::Design;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let text = include_str!("../../examples/spur-validation.toml");
    let Ok(Design::Spur(pair)) = Design::from_toml_str(text, "spur-validation.toml") else {
        panic!("spur-validation.toml is a spur pair");
    };
    let body = spur_body(&pair.pinion, &MeshSettings::default(), 0).expect("meshes");
    let mut cons = Constraints::free(body.mesh.n_nodes());
    cons.hold_set(&body.mesh, "hub").expect("hub");
    let mut g = c.benchmark_group("spur pinion body");
    g.sample_size(10);
    g.bench_function("assemble + factorize", |b| {
        b.iter(|| {
            let fb = FactorizedBody::new(
                body.mesh.clone(),
                Material::steel(),
                Formulation::Incompatible,
                &cons,
                Par::Seq,
            )
            .expect("factorizes");
            black_box(fb.stats.nnz_l)
        })
    });
    let fb = FactorizedBody::new(
        body.mesh.clone(),
        Material::steel(),
        Formulation::Incompatible,
        &cons,
        Par::Seq,
    )
    .expect("factorizes");
    let points: Vec<LoadPoint> = fb
        .mesh
        .facet_set("tooth0_left_flank")
        .expect("flank")
        .iter()
        .take(64)
        .map(|&f| {
            let (n, _) = fb.mesh.facet_normal_area(f);
            LoadPoint::facet_uniform(&fb.mesh, f, -n)
        })
        .collect();
    g.bench_function("compliance, 64 points", |b| {
        b.iter(|| black_box(fb.compliance(&points).expect("solves")[(0, 0)]))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
