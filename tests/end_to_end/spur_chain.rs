//! Test 1: the spur validation pair, FE compliance on a coarse mesh through the stiffness job,
//! a dynamics run on its table and the sweep store of the same run.

use super::*;

/// Test 1. The spur validation pair on a coarse FE mesh, 8 positions, through the table's CSV
/// text into the dynamics.
///
/// Measured: pinion 12150 and gear 18225 free dofs, FE compliance 0.5-0.7 s, all 8 positions
/// with residuals < 1e-8; mean k_m 4.088e8 N/m (+4.8 % on ISO c_γα·b = 3.899e8 N/m); at
/// 2000 rpm P1, no contact loss, λ̄ = 76.32 µm against F_s/k̄ + b = 76.03 µm (+0.37 %, the
/// Cauchy–Schwarz bound 0.29 µm); 1.4-1.8 s in all.
#[test]
fn spur_fe_chain_on_a_coarse_mesh() {
    let started = Instant::now();
    let path = example("spur-validation.toml");
    let text = read(&path);
    let Design::Spur(pair) = (match Design::from_toml_str(&text, &path.display().to_string()) {
        Ok(d) => d,
        Err(e) => panic!("{e}"),
    }) else {
        panic!("{} is not a spur pair", path.display())
    };
    // The example's own [fem] section replaced by a deliberately coarse one (about half the
    // default counts everywhere; five fine teeth so that every pinion tooth that comes within
    // the gap window over the cycle is in the compliance grid).
    let Some(cut) = text.find("[fem]") else {
        panic!("{} has no [fem] section", path.display())
    };
    let coarse = format!(
        "{}[fem]\nmodel = \"whole\"\nbore_radius_ratio = 0.5\nfine_teeth = 5\n\
         face_width_elements = 4\nrim_elements = 3\ntooth_half_width_elements = 2\n\
         flank_elements = 4\nfillet_elements = 2\nlower_fillet_elements = 1\n\
         root_land_elements = 1\ncoarse_ratio = 0.5\npositions = 8\n",
        &text[..cut]
    );
    let mesh = match MeshSettings::from_toml_str(&coarse) {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(mesh.flank_elements, 4, "the coarse keys were read");
    let torque_n_m = 500.0; // [operating] pinion_torque_n_m of the example
                            // The library's stiffness job, as `facegear stiffness --method fe` runs it.
    let request = StiffnessRequest {
        design: Design::Spur(pair.clone()),
        mesh,
        positions: 8,
        floats_m: Vec::new(),
        torques_n_m: vec![torque_n_m],
        method: StiffnessMethod::Fe,
        meta: table::TableMeta {
            source: Some("facegear end_to_end test".to_string()),
            design_file: Some(path.display().to_string()),
            ..table::TableMeta::new(table::TableMethod::Fe)
        },
        keep_bodies: false,
        lte_peak_to_peak: fem::lte_extrema::ExtremaSettings::default(),
    };
    let run = match run_stiffness(&request, &NoProgress) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let Some(stats) = run.stats else {
        panic!("the FE job returned no FE sizes")
    };
    let [case] = run.cases.as_slice() else {
        panic!("{} cases for one torque", run.cases.len())
    };
    let res = &case.positions;
    let fe_s = started.elapsed().as_secs_f64();
    eprintln!(
        "coarse FE: pinion {} dofs, gear {} dofs, compliance {:.1} s, FE total {fe_s:.1} s",
        stats.pinion.n_free_dofs, stats.gear.n_free_dofs, stats.compliance_s
    );
    assert_eq!(res.len(), 8);
    let rb1 = pair.pinion.base_radius_m();
    for r in res {
        let total_n: f64 = r.tooth_force_n.iter().map(|t| t.1).sum();
        eprintln!(
            "  phase {:.3}: k_m {:.4e} N/m, pairs {}, ΣF {:.2} N, residual {:.1e}",
            r.mesh_phase,
            r.k_mesh_n_per_m,
            r.pairs_in_contact,
            total_n,
            r.residuals.max()
        );
        // Equilibrium Σ a_i p_i = T_p, penetration, complementarity, sign: evaluated from
        // scratch with the full matrix after the solve; an exact active-set solution satisfies
        // them to round-off of a dense solve (κ(C) ~ 1e6 here), far inside 1e-8.
        assert!(
            r.residuals.max() < 1e-8,
            "position {}: {:?}",
            r.position,
            r.residuals
        );
        // The forces carry the torque: Σ p_i = T_p / r_b1 up to the lever arms of the points,
        // which differ from r_b1 by < 1e-3 on the flanks near the line of action and by up to
        // 1 % at a tip edge (contact off the line of action, along the mating flank's normal).
        assert_relative_eq!(total_n, torque_n_m / rb1, max_relative = 1e-2);
        assert!(r.k_mesh_n_per_m.is_finite() && r.k_mesh_n_per_m > 0.0);
    }

    // The table, through its CSV text: the same numbers (shortest round-trip decimals) and the
    // same metadata (the job's: the method's, the design's, the mesh sizes and the units).
    let table = &case.table;
    assert_eq!(table.meta.pinion_torque_n_m, Some(torque_n_m));
    assert_eq!(table.meta.positions, Some(8));
    assert_eq!(table.meta.float_offset_m, Some(0.0));
    assert_eq!(
        table.meta.design_file.as_deref(),
        Some(path.display().to_string().as_str())
    );
    let csv = table.to_csv_string();
    let back = match StiffnessTable::from_csv_str(&csv, "end_to_end spur table") {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(back.meta, table.meta, "metadata intact");
    assert_eq!(back.mesh_phase, table.mesh_phase);
    assert_eq!(back.k_mesh_n_per_m, table.k_mesh_n_per_m);
    assert_eq!(back.static_te_m, table.static_te_m);
    assert_eq!(back.extra_columns, table.extra_columns);
    assert_eq!(back.meta.pinion_torque_n_m, Some(500.0));

    // Against ISO 6336-1 Method B c_γα·b of this pair.
    let iso = match Iso6336Pair::from_spur_pair(&pair).and_then(|p| p.stiffness()) {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let k_mean = back.mean_k_mesh_n_per_m();
    let rel = k_mean / iso.mesh_stiffness_n_per_m - 1.0;
    eprintln!(
        "mean k_m {k_mean:.4e} N/m, ISO c_γα·b {:.4e} N/m ({:+.1} %)",
        iso.mesh_stiffness_n_per_m,
        100.0 * rel
    );
    // The band: the 20 % between the FE and ISO's empirical Method B, which fem's
    // `fe_spur_cycle_against_iso` meets at −2.3 % on the case's own mesh (20 positions). About
    // half the library's default counts (C3D8I bricks stay accurate in bending at two elements
    // through the tooth's half thickness) and sampling 8 positions moves the mean by a few per
    // cent; measured here: +4.8 % (4.088e8 against 3.899e8 N/m).
    assert!(
        rel.abs() <= 0.20,
        "mean k_m {k_mean:.4e} vs ISO {:.4e}: {:+.1} %",
        iso.mesh_stiffness_n_per_m,
        100.0 * rel
    );

    // Dynamics on that table: the seed example's [dynamics] support stiffnesses, damping and
    // backlash, with the spur pair's own radii, pressure angle, torque and solid-disc masses.
    let (_, seed_text) = seed_drive();
    let seed = match DynamicsSections::from_toml_str(&seed_text, "seed-helicopter.toml") {
        Ok(s) => match DynamicsParams::new(
            &MeshGeometry {
                pinion_teeth: pair.pinion.teeth,
                pinion_pitch_radius_m: pair.pinion.pitch_radius_m(),
                mesh_angle_rad: pair.pinion.pressure_angle_rad,
            },
            &s.operating,
            &s.dynamics,
            pair.gear.pitch_radius_m(),
            "seed-helicopter.toml",
        ) {
            Ok(p) => p,
            Err(e) => panic!("{e}"),
        },
        Err(e) => panic!("{e}"),
    };
    let disc = |r: f64| {
        let m =
            pair.material.density_kg_m3 * std::f64::consts::PI * r * r * pair.pinion.face_width_m;
        (m, 0.5 * m * r * r)
    };
    let (rp, rg) = (pair.pinion.pitch_radius_m(), pair.gear.pitch_radius_m());
    let ((mp, ip), (mg, ig)) = (disc(rp), disc(rg));
    // 2000 rpm: f_m = 833 Hz, below a fifth of the mesh mode (√(k̄/m_e)/2π ≈ 4.7 kHz with
    // m_e = 1/(R_p²/I_p + R_g²/I_g) ≈ 0.44 kg): away from the primary and the first
    // superharmonic resonances, where the pair stays in contact.
    let params = DynamicsParams {
        pinion_teeth: pair.pinion.teeth,
        pinion_speed_rpm: 2000.0,
        pinion_torque_n_m: torque_n_m,
        pinion_mass_kg: mp,
        gear_mass_kg: mg,
        pinion_inertia_kg_m2: ip,
        gear_inertia_kg_m2: ig,
        pinion_pitch_radius_m: rp,
        gear_mean_contact_radius_m: rg,
        mesh_angle_rad: pair.pinion.pressure_angle_rad,
        ..seed
    };
    let model = match Model::new(&params, &back, "end_to_end spur table") {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    // The model carries the table's stiffness (trapezoidal mean of the periodic interpolant).
    assert_relative_eq!(model.k_mean_n_per_m, k_mean, max_relative = 1e-12);
    let settings = run_settings();
    let (run, class) = labelled_run_from_rest(&model, params.pinion_speed_rpm);
    let st = run.statistics;
    let (lam_bar, predicted, bound, f_mean) = static_deflection_check(&model, &run);
    eprintln!(
        "dynamics {} rpm: {} (recurrence {:.2e} vs tol {:.2e}), λ̄ {:.4e} m, F_s/k̄ + b {:.4e} m \
         ({:+.3} %), Cauchy–Schwarz bound {:.2e} m, ⟨F⟩ {:.1} N vs F_s {:.1} N, contact loss {}",
        params.pinion_speed_rpm,
        class.motion,
        class.recurrence_distance_m,
        class.tolerance_m,
        lam_bar,
        predicted,
        100.0 * (lam_bar / predicted - 1.0),
        bound,
        f_mean,
        model.static_mesh_force_n(),
        st.contact_loss_fraction
    );
    // The derivation needs drive contact throughout (F = k(λ − b) + c λ').
    assert_eq!(st.contact_loss_fraction, 0.0);
    assert_eq!(st.back_contact_fraction, 0.0);
    // ⟨F⟩ = F_s: the mean acceleration of a bounded steady state vanishes. The mean is taken
    // over S = 128 uniform samples per period of a periodic signal with kinks (k_m(φ) is
    // piecewise linear between the table's 8 nodes), for which the rectangle rule is O(h²):
    // (1/S)² = 6e-5, so 1e-4 relative (measured 1.2e-5).
    assert_relative_eq!(
        f_mean,
        model.static_mesh_force_n(),
        max_relative = SAMPLED_MEAN_REL
    );
    // λ̄ − b − F_s/k̄ = −cov(k, λ)/k̄, bounded by σ_k σ_λ/k̄ (Cauchy–Schwarz), plus the same
    // sampling tolerance on ⟨F⟩ carried through 1/k̄.
    let slack = SAMPLED_MEAN_REL * model.static_mesh_force_n() / model.k_mean_n_per_m;
    assert!(
        (lam_bar - predicted).abs() <= bound + slack,
        "λ̄ {lam_bar:.6e} vs {predicted:.6e} (bound {bound:.3e} + {slack:.1e})"
    );
    // And the statistics the run reports are those of the same samples.
    assert_relative_eq!(st.lambda_mean_m, lam_bar, max_relative = 1e-9);

    // A definite class, checked independently of the classifier.
    let Motion::Periodic(n) = class.motion else {
        panic!(
            "expected a periodic response below resonance, got {}",
            class.motion
        )
    };
    assert_eq!(
        n, 1,
        "sub-resonant, in contact: the response has the mesh period"
    );
    let (d, p2p) = waveform_recurrence(&run, n as usize, settings.steps_per_period);
    eprintln!("P{n} waveform recurrence {d:.2e} m over a peak-to-peak {p2p:.2e} m");
    // The whole waveform repeats after n T_m to the classifier's tolerance (1e-3 of the set's
    // size in the (λ, λ'/ω_m) plane), here applied to λ alone.
    assert!(
        d <= class.tolerance_m,
        "recurrence {d:e} > tol {:e}",
        class.tolerance_m
    );
    // A P1 orbit has a zero-measure Poincaré set: every recorded point within tol of the first.
    let pts = run.poincare.plane_points(model.mesh_frequency_hz);
    let spread = pts
        .iter()
        .map(|p| ((p[0] - pts[0][0]).powi(2) + (p[1] - pts[0][1]).powi(2)).sqrt())
        .fold(0.0, f64::max);
    assert!(spread <= class.tolerance_m, "Poincaré spread {spread:e}");
    // Damped, periodically forced and in contact: a stable orbit (negative exponent).
    if let Some(l) = run.lyapunov {
        assert!(l.per_period < 0.0, "λ₁T = {}", l.per_period);
    }
    sweep_store_of_the_same_run(&params, &back, &model, &settings, &run, &class);
    let wall = started.elapsed().as_secs_f64();
    eprintln!("test 1 wall time {wall:.1} s");
}

/// The jobs `bifurcation` and `dynamics` run, called as library functions on the same table:
/// a one-value sweep (`dynamics::run_sweep`) at the run's speed is the same labelled run (its
/// statistics to the bit), its row goes through the sweep store's text and back unchanged
/// (`dynamics::sweep_store`), the run's `summary.json` record (`RunSummary::of_run`) says the
/// same, and where the table carries the FE stress columns the sweep's dynamic stresses are
/// those of the run's force record ([`dynamics::CycleStresses`]).
fn sweep_store_of_the_same_run(
    params: &DynamicsParams,
    table: &StiffnessTable,
    model: &Model,
    settings: &IntegratorSettings,
    run: &RunOutput,
    class: &dynamics::Regime,
) {
    use dynamics::sweep_store::{regime_row, SweepData, BIFURCATION, FINAL_STATES, REGIMES};
    let spec = dynamics::SweepSpec {
        param: dynamics::ModelParam::SpeedRpm,
        from: params.pinion_speed_rpm,
        to: params.pinion_speed_rpm,
        steps: 1,
        continuation: false,
        shard: None,
        starts: 1,
    };
    let sweep_settings = IntegratorSettings {
        record_timeseries: false,
        ..settings.clone()
    };
    let points = std::sync::Mutex::new(Vec::new());
    let ran = dynamics::run_sweep(
        params,
        table,
        "end_to_end spur table",
        &spec,
        &sweep_settings,
        &RegimeSettings::default(),
        &std::collections::BTreeMap::new(),
        |p| points.lock().expect("lock").push(p),
    )
    .unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(ran, 1);
    let points = points.into_inner().expect("points");
    assert_eq!(points.len(), 1);
    let row = regime_row(&points[0]);
    assert_eq!(row.motion, class.motion.to_string());
    assert_eq!(row.lambda_rms_m, Some(run.statistics.lambda_rms_m));
    assert_eq!(row.max_mesh_force_n, Some(run.statistics.max_mesh_force_n));
    assert_eq!(row.dynamic_factor, run.statistics.dynamic_factor);
    // The store's text and back: the same rows.
    let mut data = SweepData {
        bifurcation: points[0]
            .poincare_lambda_m
            .iter()
            .map(|l| (points[0].value, 0, *l))
            .collect(),
        regimes: vec![row.clone()],
        final_states: points[0]
            .final_state
            .map(|s| (points[0].value, 0, s))
            .into_iter()
            .collect(),
    };
    let files = data.sorted_files().unwrap_or_else(|e| panic!("{e}"));
    let text = |name: &'static str| {
        files
            .iter()
            .find(|f| f.0 == name)
            .map(|f| (name, f.1.clone()))
    };
    let (back, ignored) =
        SweepData::from_texts(text(REGIMES), text(BIFURCATION), text(FINAL_STATES))
            .unwrap_or_else(|e| panic!("{e}"));
    assert!(ignored.is_empty());
    assert_eq!(back.regimes, vec![row.clone()]);
    assert_eq!(back.bifurcation, data.bifurcation);
    // The run's summary record.
    let ts = run
        .timeseries
        .as_ref()
        .expect("the run kept its time series");
    let dt = model.mesh_period_s() / class.steps_per_period as f64;
    let spectrum = dynamics::amplitude_spectrum(&ts.lambda_m, dt, model.mesh_frequency_hz);
    let summary = dynamics::output::RunSummary::of_run(
        model,
        settings,
        RegimeSettings::default().max_transient_periods,
        &dynamics::RegimeRun {
            output: run.clone(),
            regime: class.clone(),
        },
        points[0].floquet.as_ref(),
        &spectrum,
        0.0,
    );
    assert_eq!(summary.motion, row.motion);
    assert_eq!(
        summary
            .floquet_check
            .as_ref()
            .map(|f| f.status.name().to_string()),
        row.floquet_check
    );
    assert_eq!(Some(summary.max_mesh_force_n), row.max_mesh_force_n);
    // The dynamic stresses of the sweep are the run's force record times the table's.
    let stresses =
        dynamics::CycleStresses::from_table(table, "spur table").unwrap_or_else(|e| panic!("{e}"));
    match stresses {
        Some(s) => {
            let d = s.dynamic_max(&ts.t_s, &ts.mesh_force_n, model.mesh_frequency_hz);
            assert_eq!(points[0].dynamic_stress, Some(d));
            eprintln!(
                "dynamic stresses at {} rpm: root {:?} / {:?} Pa, contact {:?} Pa",
                params.pinion_speed_rpm,
                d.root_stress_pinion_pa,
                d.root_stress_gear_pa,
                d.contact_pressure_pa
            );
        }
        None => assert_eq!(points[0].dynamic_stress, None),
    }
}
