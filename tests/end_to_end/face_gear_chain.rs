//! Test 2: the seed face-gear drive, standard and floated, analytic sliced stiffness against the
//! geometry's TCA, then dynamics on the floated table.

use super::*;

/// Test 2. The seed face-gear drive, standard (float 0) and floated (the configured 0.1 mm):
/// where the load sits against the geometry's TCA, then dynamics on the floated table at the
/// configured 6000 rpm.
#[test]
fn face_gear_chain_standard_and_floated() {
    let started = Instant::now();
    let (drive, text) = seed_drive();
    let float_m = drive.misalignment.float_offset_m;
    assert_eq!(float_m, 1.0e-4, "the example's float");
    let sections = match DynamicsSections::from_toml_str(&text, "seed-helicopter.toml") {
        Ok(s) => s,
        Err(e) => panic!("{e}"),
    };
    let torque = sections.operating.pinion_torque_n_m;
    let positions = 16;
    let standard = face_stiffness(&drive, 0.0, torque, positions);
    let floated = face_stiffness(&drive, float_m, torque, positions);

    // The geometry's unloaded TCA on the loaded (right) flank, aligned and floated.
    let tca = |float: f64| {
        let mut d = drive.clone();
        d.misalignment.float_offset_m = float;
        match d.tca(ToothSide::Right, 8, 1, 17) {
            Ok(t) => t,
            Err(e) => panic!("TCA at float {float:e}: {e}"),
        }
    };
    let (tca0, tca1) = (tca(0.0), tca(float_m));
    let pitch_l = drive.face_pitch_radius_m();
    // L = m N2 / 2 = 2.5 mm · 160 / 2 = 0.2 m.
    assert_relative_eq!(pitch_l, 0.2, max_relative = 1e-12);
    let floated_u = pitch_l * (1.0 + float_m / drive.shaper_pinion_axis_distance_m());
    let lc0 = mean(&standard.load_centre_radius_m);
    let lc1 = mean(&floated.load_centre_radius_m);
    eprintln!(
        "face gear: standard k̄ {:.4e} N/m, floated k̄ {:.4e} N/m; load centre {lc0:.5} → {lc1:.5} m; \
         TCA u_s {:.5} → {:.5} m, TCA radius {:.5} → {:.5} m (closed form {floated_u:.5} m); slice {:.2e} m",
        standard.mean_n_per_m,
        floated.mean_n_per_m,
        tca0.path_summary.u_s_mean_m,
        tca1.path_summary.u_s_mean_m,
        tca0.path_summary.radius_mean_m,
        tca1.path_summary.radius_mean_m,
        standard.slice_width_m
    );
    // The aligned TCA touches at u_s = L (the closed form of geometry::tca, exact for Δγ = 0;
    // Newton converged to its residual, 1e-9 relative is far above it).
    assert_relative_eq!(tca0.path_summary.u_s_mean_m, pitch_l, max_relative = 1e-9);
    assert_relative_eq!(tca1.path_summary.u_s_mean_m, floated_u, max_relative = 1e-9);
    // At the configured load the loaded band is most of the face (W ≈ 30 mm of 32 mm), and the
    // load centre sits outward of the unloaded contact point (the zero gap), which is the first
    // point to load: both lie inside the band, so they are at most W + w apart (w: the band's
    // edges are slice centres).
    let w = standard.slice_width_m;
    let (band0, band1) = (
        mean(&standard.loaded_width_m),
        mean(&floated.loaded_width_m),
    );
    let (r0, r1) = (
        tca0.path_summary.radius_mean_m,
        tca1.path_summary.radius_mean_m,
    );
    eprintln!("loaded band width at {torque} N·m: standard {band0:.4e} m, floated {band1:.4e} m");
    assert!((lc0 - r0).abs() <= band0 + w, "standard {lc0} vs TCA {r0}");
    assert!((lc1 - r1).abs() <= band1 + w, "floated {lc1} vs TCA {r1}");
    // The float moves the load outward, toward the TCA's floated contact radius.
    assert!(r1 > r0);
    assert!(lc1 > lc0, "the float moves the load outward");
    assert!(
        (lc1 - r1).abs() < (lc0 - r1).abs(),
        "closer to the floated contact than the standard load centre was"
    );
    // The load centre IS the TCA contact radius in the light-load limit. Its offset from the zero
    // gap comes from the gap's asymmetry across the face (the odd terms of g(u) about the
    // contact point) and grows like W²; as the torque falls the band shrinks onto the contact
    // point. Measured (float 0 / 0.1 mm): offsets 1.97 / 0.68 mm at 400 N·m (W = 30 mm), then
    // (8 positions) 0.53 / 0.33 at 100, 0.18 / 0.11 at 25, 0.06 / 0.01 at 6.25, 0.02 / 0.05 mm
    // at 1 N·m (W = 4-5 mm).
    let light = |float: f64, t: f64| {
        let m = face_stiffness(&drive, float, t, 8);
        (mean(&m.load_centre_radius_m), mean(&m.loaded_width_m))
    };
    for (float, r_tca, lc_full) in [(0.0, r0, lc0), (float_m, r1, lc1)] {
        let mut previous = (lc_full - r_tca).abs();
        for t in [100.0, 25.0, 6.25] {
            let (lc, band) = light(float, t);
            let off = (lc - r_tca).abs();
            eprintln!("float {float:e} m, {t} N·m: load centre {lc:.5} m, offset {off:.2e} m, band {band:.2e} m");
            // The offset falls with the load (measured: by 1.6-10× per 4× less torque).
            assert!(
                off < previous,
                "offset {off} at {t} N·m not below {previous}"
            );
            previous = off;
        }
        let (lc, band) = light(float, 1.0);
        eprintln!("float {float:e} m, 1 N·m: load centre {lc:.5} m vs TCA {r_tca:.5} m, band {band:.2e} m");
        // At 1 N·m (band 4-5 slices) the load centre is on the TCA radius to half a slice, the
        // resolution of a slice-centre mean.
        assert!(
            (lc - r_tca).abs() < 0.5 * w,
            "light-load centre {lc} vs TCA {r_tca}"
        );
        assert!(
            band < 0.2 * drive.pinion.face_width_m,
            "the band has shrunk: {band}"
        );
    }

    // The floated table through its CSV text into the dynamics at the configured speed.
    let meta = table::TableMeta {
        source: Some("facegear end_to_end test".to_string()),
        design_file: Some("examples/seed-helicopter.toml".to_string()),
        pinion_torque_n_m: Some(torque),
        ..table::TableMeta::default()
    };
    let table = match floated.to_table(meta) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let back = match StiffnessTable::from_csv_str(&table.to_csv_string(), "floated table") {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    assert_eq!(back.meta, table.meta);
    assert_eq!(back.meta.method, table::TableMethod::Analytic);
    assert_eq!(back.k_mesh_n_per_m, table.k_mesh_n_per_m);
    assert_eq!(back.meta.float_offset_m, Some(1e-4));
    // N_p, R_p and γ from the design, R_g from the floated table's load centre (issue 10).
    let rg = match gear_radius(&back, "floated table", &sections.dynamics, "seed") {
        Ok((r, _)) => r,
        Err(e) => panic!("{e}"),
    };
    assert_relative_eq!(rg, lc1, max_relative = 1e-12);

    // The float study of the stiffness job at the two floats (fem::job::float_study, what
    // `facegear stiffness --float-mm 0,0.1` writes): the job's analytic tables are this test's
    // (the same options), so its rows are the column means above; the positions are uniform,
    // so the phase-weighted means are the plain means (1e-12: rounding of the sums).
    let job = match run_stiffness(
        &StiffnessRequest {
            design: Design::FaceGear(drive.clone()),
            mesh: MeshSettings::default(),
            positions,
            floats_m: vec![0.0, float_m],
            torques_n_m: vec![torque],
            method: StiffnessMethod::Analytic,
            meta: table::TableMeta::default(),
            keep_bodies: false,
            lte_peak_to_peak: fem::lte_extrema::ExtremaSettings::default(),
        },
        &NoProgress,
    ) {
        Ok(r) => r,
        Err(e) => panic!("{e}"),
    };
    let Some(study) = float_study(&job) else {
        panic!("two floats and no float study")
    };
    assert_eq!(study.len(), 2, "one row per float");
    let mut study_centres = Vec::new();
    for (row, m, f) in [(&study[0], &standard, 0.0), (&study[1], &floated, float_m)] {
        assert_eq!(row.float_offset_m, f);
        assert_relative_eq!(row.mean_n_per_m, m.mean_n_per_m, max_relative = 1e-12);
        let Some((centre, lo, hi)) = row.load_centre_radius_m else {
            panic!("the analytic table has its load centres")
        };
        assert_relative_eq!(centre, mean(&m.load_centre_radius_m), max_relative = 1e-12);
        assert!(lo <= centre && centre <= hi, "{lo} ≤ {centre} ≤ {hi}");
        study_centres.push(centre);
    }
    eprintln!(
        "float study: mean k_m {:.4e} → {:.4e} N/m, mean load centre {:.5} → {:.5} m",
        study[0].mean_n_per_m, study[1].mean_n_per_m, study_centres[0], study_centres[1]
    );
    assert!(
        study_centres[1] > study_centres[0],
        "the study shows the float moving the load outward"
    );
    let params = match DynamicsParams::new(
        &MeshGeometry {
            pinion_teeth: drive.pinion.teeth,
            pinion_pitch_radius_m: drive.pinion.pitch_radius_m(),
            mesh_angle_rad: drive.pinion.pressure_angle_rad,
        },
        &sections.operating,
        &sections.dynamics,
        rg,
        "seed-helicopter.toml",
    ) {
        Ok(p) => p,
        Err(e) => panic!("{e}"),
    };
    let model = match Model::new(&params, &back, "floated table") {
        Ok(m) => m,
        Err(e) => panic!("{e}"),
    };
    // 25 teeth at 6000 rpm: f_m = 2500 Hz exactly.
    assert_relative_eq!(model.mesh_frequency_hz, 2500.0, max_relative = 1e-12);
    let settings = run_settings();
    let (run, class) = labelled_run_from_rest(&model, params.pinion_speed_rpm);
    let st = run.statistics;
    eprintln!(
        "floated dynamics 6000 rpm: {} (recurrence {:.2e}, tol {:.2e}, λ₁T {:?}), λ̄ {:.4e} m, \
         λ rms {:.4e} m, contact loss {:.3}, back contact {:.3}, dynamic factor {:?}",
        class.motion,
        class.recurrence_distance_m,
        class.tolerance_m,
        run.lyapunov.map(|l| l.per_period),
        st.lambda_mean_m,
        st.lambda_rms_m,
        st.contact_loss_fraction,
        st.back_contact_fraction,
        st.dynamic_factor
    );
    match class.motion {
        Motion::Periodic(n) => {
            let (d, p2p) = waveform_recurrence(&run, n as usize, settings.steps_per_period);
            eprintln!("P{n} waveform recurrence {d:.2e} m over a peak-to-peak {p2p:.2e} m");
            // As in test 1: the whole waveform repeats after n T_m to the classifier's tolerance.
            assert!(
                d <= class.tolerance_m,
                "recurrence {d:e} > tol {:e}",
                class.tolerance_m
            );
            // And not after fewer periods (the classifier reports the smallest n).
            for m in 1..n as usize {
                let (dm, _) = waveform_recurrence(&run, m, settings.steps_per_period);
                assert!(dm > class.tolerance_m, "also periodic with period {m}");
            }
            if st.contact_loss_fraction == 0.0 && st.back_contact_fraction == 0.0 {
                let (lam_bar, predicted, bound, f_mean) = static_deflection_check(&model, &run);
                eprintln!("λ̄ {lam_bar:.4e} m vs F_s/k̄ + b {predicted:.4e} m (bound {bound:.2e})");
                // As in test 1 (the same derivation and sampling tolerance).
                assert_relative_eq!(
                    f_mean,
                    model.static_mesh_force_n(),
                    max_relative = SAMPLED_MEAN_REL
                );
                let slack = SAMPLED_MEAN_REL * model.static_mesh_force_n() / model.k_mean_n_per_m;
                assert!((lam_bar - predicted).abs() <= bound + slack);
            }
        }
        Motion::QuasiPeriodic | Motion::Chaotic => {
            // Independent check: no period up to 32 in the waveform, and the exponent's sign.
            for m in 1..=32usize {
                let (dm, _) = waveform_recurrence(&run, m, settings.steps_per_period);
                assert!(dm > class.tolerance_m, "periodic with period {m}");
            }
            let Some(l) = run.lyapunov else {
                panic!("no exponent")
            };
            if class.motion == Motion::Chaotic {
                assert!(l.per_period > 0.02);
            } else {
                assert!(l.per_period.abs() <= 0.02);
            }
        }
        other => panic!("no definite class at the configured speed: {other}"),
    }

    // The speed × float map of `facegear run` at the configured speed, one cell per table
    // (dynamics::run_map: each cell run from rest and its label checked), counted by the run
    // report's dynamics::class_counts: the floated cell is the run above by the map's own
    // path, so it has the run's class, and each of the two cells is counted once.
    let meta0 = table::TableMeta {
        float_offset_m: Some(0.0),
        ..table::TableMeta::default()
    };
    let standard_table = match standard.to_table(meta0) {
        Ok(t) => t,
        Err(e) => panic!("{e}"),
    };
    let rg0 = match gear_radius(
        &standard_table,
        "standard table",
        &sections.dynamics,
        "seed",
    ) {
        Ok((r, _)) => r,
        Err(e) => panic!("{e}"),
    };
    let tables = [
        MapTable {
            y: 0.0,
            table: &standard_table,
            source: "standard table",
            gear_mean_contact_radius_m: rg0,
        },
        MapTable {
            y: float_m,
            table: &back,
            source: "floated table",
            gear_mean_contact_radius_m: rg,
        },
    ];
    let spec = MapSpec {
        x_param: ModelParam::SpeedRpm,
        x: MapAxis {
            from: params.pinion_speed_rpm,
            to: params.pinion_speed_rpm,
            steps: 1,
        },
        y: MapY::Tables(&tables),
        shard: None,
    };
    let cells = Mutex::new(BTreeMap::new());
    let map_settings = IntegratorSettings {
        record_timeseries: false,
        ..settings
    };
    if let Err(e) = run_map(
        &params,
        &spec,
        &map_settings,
        &RegimeSettings::default(),
        &BTreeSet::new(),
        |cell: MapCell| {
            if let Ok(mut c) = cells.lock() {
                c.insert(cell.index, cell);
            }
        },
    ) {
        panic!("{e}");
    }
    let cells = match cells.into_inner() {
        Ok(c) => c,
        Err(e) => panic!("{e}"),
    };
    let counts = class_counts(&cells);
    eprintln!("speed × float map at the configured speed: {counts:?}");
    assert_eq!(counts.iter().map(|c| c.cells).sum::<usize>(), 2);
    // Cell c = i_y·n_x + i_x: the floated table is the second y value.
    assert_eq!(cells.get(&1).map(|c| c.motion), Some(class.motion));
    assert!(counts.iter().any(|c| c.class == class.motion.to_string()));
    eprintln!("test 2 wall time {:.1} s", started.elapsed().as_secs_f64());
}
