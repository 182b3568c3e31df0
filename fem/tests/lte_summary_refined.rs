//! `lte_summary.csv`'s peak-to-peak loaded TE is the refined one (`fem::job::lte_summary`): on
//! the spur validation pair with a tip relief (a kink in e(φ) where the relieved tip stops
//! touching, between positions), through the stiffness job over two torques, the refined p-p is
//! at least the sampled one and equals the p-p of a dense-position cycle within the bound it
//! states.
//!
//! Reduced case, for CI time: the FE bodies on the coarse mesh of the end-to-end spur chain
//! (about half the example's counts, five fine teeth), 16 positions per mesh cycle; the dense
//! cycle has 256 positions (16·2⁴), the grid of a refinement of 4 halvings, so every position
//! such a refinement solves is one of the dense cycle's; it is run at the design load only
//! (the 512 solves of two dense cycles took 130 s of the test's 163 s at load average 12–16;
//! with one, the test took 28.4 s at load average 15–17).
//!
//! Measured (this version): at 250 N·m the 16 positions give 7.2710 µm, refined 8.1818 µm
//! (bound 12.1 nm, 4 levels, 31 extra solves); at 500 N·m 10.1159 µm, refined 11.6675 µm
//! (bound 8.0 nm, 7 levels, 56 extra solves), the 4-level refinement 11.5899 µm (bound 165 nm)
//! and the dense cycle 11.5899 µm: the dense p-p is the 4-level one (it holds its positions),
//! and the job's refined p-p lies 78 nm above it, within the 4-level bound.

#![allow(clippy::unwrap_used)] // tests: a failed unwrap is a failed test

use fem::cycle::CycleSettings;
use fem::job::lte_summary::lte_summary_row;
use fem::job::stiffness::{run_stiffness, FeBodies, StiffnessMethod, StiffnessRequest};
use fem::loaded_te::lte_summary_csv;
use fem::lte_extrema::ExtremaSettings;
use fem::mesh::settings::MeshSettings;
use fem::progress::NoProgress;
use fem::relief_map::ReliefCase;
use geometry::Design;

/// The validation pair with a linear tip relief of 37.4 µm from d = 98.57 mm (the valley of the
/// README's spur relief map, whose sampled p-p missed the kink by 1.5 µm), and the coarse mesh.
fn case() -> (Design, MeshSettings) {
    let text = include_str!("../../examples/spur-validation.toml");
    let cut = text.find("[fem]").unwrap();
    let design = format!(
        "{}\n[modification.pinion]\ntip_relief_m = 37.4e-6\ntip_relief_start_diameter_m = 98.57e-3\n",
        &text[..cut]
    );
    let coarse = format!(
        "{}[fem]\nmodel = \"whole\"\nbore_radius_ratio = 0.5\nfine_teeth = 5\n\
         face_width_elements = 4\nrim_elements = 3\ntooth_half_width_elements = 2\n\
         flank_elements = 4\nfillet_elements = 2\nlower_fillet_elements = 1\n\
         root_land_elements = 1\ncoarse_ratio = 0.5\npositions = 16\n",
        &text[..cut]
    );
    (
        Design::from_toml_str(&design, "spur-relieved.toml").unwrap(),
        MeshSettings::from_toml_str(&coarse).unwrap(),
    )
}

fn peak_to_peak(v: impl Iterator<Item = f64>) -> f64 {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    hi - lo
}

#[test]
fn the_summary_reports_the_refined_peak_to_peak_within_its_bound_of_a_dense_cycle() {
    let t0 = std::time::Instant::now();
    let (design, mesh) = case();
    let Design::Spur(pair) = &design else {
        panic!("a spur pair")
    };
    let torques = [250.0, 500.0];
    let request = StiffnessRequest {
        design: design.clone(),
        mesh,
        positions: 16,
        floats_m: Vec::new(),
        torques_n_m: torques.to_vec(),
        method: StiffnessMethod::Fe,
        meta: table::TableMeta::new(table::TableMethod::Fe),
        keep_bodies: true,
        lte_peak_to_peak: fem::lte_extrema::ExtremaSettings::default(),
    };
    let run = run_stiffness(&request, &NoProgress).unwrap();
    let Some(FeBodies::Spur(bodies)) = &run.bodies else {
        panic!("the spur bodies were kept")
    };
    assert_eq!(run.lte.len(), 2);
    assert_eq!(run.lte_peak_to_peak, ExtremaSettings::default());
    let csv = lte_summary_csv(&run.lte, &run.lte_peak_to_peak, "spur-relieved");
    let data: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
    let header: Vec<&str> = data[0].split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    eprintln!("job: {:.1} s", t0.elapsed().as_secs_f64());
    for ((row, case), line) in run.lte.iter().zip(&run.cases).zip(&data[1..]) {
        let torque = case.torque_n_m;
        let pp = row.peak_to_peak;
        // The sampled value is the cycle's own p-p over its 16 positions.
        let sampled = peak_to_peak(case.positions.iter().map(|r| r.loaded_te_m));
        assert_eq!(pp.sampled_peak_to_peak_m, sampled);
        assert_eq!(row.row.loaded_te_peak_to_peak_m, sampled);
        // The refined extremes include the sampled ones: never below.
        assert!(pp.peak_to_peak_m >= sampled, "{pp:?}");
        assert!(pp.converged && pp.error_bound_m <= 20e-9, "{pp:?}");
        // The 16 positions miss the kink by 0.9 µm at 250 N·m and 1.55 µm at 500 N·m.
        assert!(pp.peak_to_peak_m - sampled > 0.5e-6, "{pp:?}");
        let f: Vec<&str> = line.split(',').collect();
        let num = |name: &str| f[col(name)].parse::<f64>().unwrap();
        // The csv row holds the refined value, its bound and flag, and the sampled one.
        assert_eq!(num("pinion_torque_n_m"), torque);
        assert!((num("peak_to_peak_loaded_te_m") / pp.peak_to_peak_m - 1.0).abs() < 1e-6);
        assert!((num("sampled_peak_to_peak_loaded_te_m") / sampled - 1.0).abs() < 1e-6);
        assert!((num("pp_error_bound_m") - pp.error_bound_m).abs() <= 1e-6 * pp.error_bound_m);
        assert_eq!(f[col("pp_converged")], "1");
        if torque != 500.0 {
            eprintln!(
                "{torque} N·m: sampled {:.4} µm, refined {:.4} µm (bound {:.2} nm, {} levels, {} extra solves)",
                sampled * 1e6,
                pp.peak_to_peak_m * 1e6,
                pp.error_bound_m * 1e9,
                pp.levels,
                pp.extra_solves
            );
            continue;
        }

        // A refinement of 4 halvings solves positions of the 256-position cycle only.
        let four = ExtremaSettings {
            tolerance_m: 20e-9,
            max_levels: 4,
        };
        let r4 = lte_summary_row(
            run.bodies.as_ref().unwrap(),
            &design,
            0.0,
            torque,
            16,
            &case.positions,
            &four,
        )
        .unwrap()
        .peak_to_peak;
        let dense_case = ReliefCase::Spur {
            pair,
            pinion: &bodies.pinion_flank,
            gear: &bodies.gear_flank,
            settings: CycleSettings {
                positions: 256,
                pinion_torque_n_m: torque,
                ..CycleSettings::spur_defaults()
            },
        };
        let dense_cycle = dense_case.cycle(pair.pinion_modification, torque).unwrap();
        assert_eq!(dense_cycle.len(), 256);
        let dense = peak_to_peak(dense_cycle.iter().map(|r| r.loaded_te_m));
        eprintln!(
            "{torque} N·m: sampled {:.4} µm, refined {:.4} µm (bound {:.2} nm, {} levels, {} extra solves), 4 levels {:.4} µm (bound {:.2} nm), dense 256 positions {:.4} µm",
            sampled * 1e6,
            pp.peak_to_peak_m * 1e6,
            pp.error_bound_m * 1e9,
            pp.levels,
            pp.extra_solves,
            r4.peak_to_peak_m * 1e6,
            r4.error_bound_m * 1e9,
            dense * 1e6
        );
        // Every position of the 4-level refinement is a dense one, solved alike (1e-15 for the
        // rounding of a different batch), so the dense p-p is at least its p-p; the bound it
        // states holds: the dense p-p, below the true one, exceeds it by at most the bound.
        let round = 1e-15 * dense;
        assert!(dense >= r4.peak_to_peak_m - round, "{dense} {r4:?}");
        assert!(
            dense - r4.peak_to_peak_m <= r4.error_bound_m + round,
            "{dense} {r4:?}"
        );
        // The job's refined p-p (10 levels): the dense p-p lies within the job's bound above it
        // (dense ≤ true ≤ refined + bound) and at most the 4-level bound below it (refined ≤
        // true ≤ r4 + bound₄ ≤ dense + bound₄).
        assert!(dense - pp.peak_to_peak_m <= pp.error_bound_m + round);
        assert!(pp.peak_to_peak_m - dense <= r4.error_bound_m + round);
    }
    eprintln!("total {:.1} s", t0.elapsed().as_secs_f64());
}
