//! The lane RK4 against the scalar one: eight different models stepped together give each
//! model's scalar trajectory and statistics to the bit, with contact loss and back-side impacts
//! in some lanes and not in others (the contact branch chosen per lane).

use dynamics::integrate::rk4::GearRk4;
use dynamics::integrate::rk4_lanes::{LaneStatistics, Rk4Lanes, LANES};
use dynamics::{Model, State, NSTATE};

use crate::common::{model, seed_params, synthetic_table};

/// Eight models: speeds 3000–12 000 rpm, pinion supports 5e8–2e9 N/m, and a harmonic static TE
/// of up to 60 µm, so that some lanes lose contact and hit the back flanks.
fn lane_models() -> Vec<Model> {
    let table = synthetic_table();
    (0..LANES)
        .map(|l| {
            let mut p = seed_params();
            p.pinion_speed_rpm = 3000.0 + 1285.7 * l as f64;
            p.pinion_support_stiffness_y_n_per_m = 5e8 + 2.1e8 * l as f64;
            p.pinion_support_stiffness_z_n_per_m = 5e8 + 2.1e8 * l as f64;
            p.static_te_amplitude_m = 8.5e-6 * l as f64;
            model(&p, &table)
        })
        .collect()
}

/// One scalar step's start statistics, summed as the accumulator does.
#[derive(Debug, Default, PartialEq)]
struct Sums {
    sum: f64,
    sum2: f64,
    loss: u64,
    back: u64,
    max_f: f64,
    lam: [f64; 2],
    rate: [f64; 2],
}

#[test]
fn eight_lanes_equal_eight_scalar_runs_to_the_bit() {
    let models = lane_models();
    let steps = 128;
    let periods = 60;
    let recorded_from = 40;
    let start: Vec<State> = models
        .iter()
        .map(|m| m.static_equilibrium().expect("loaded"))
        .collect();
    let mut lanes = Rk4Lanes::new(&models[0], steps, &start[0]);
    for (l, m) in models.iter().enumerate() {
        assert!(lanes.set_lane(l, m, steps, &start[l]));
    }
    // Another step count is refused, and changes nothing.
    assert!(!lanes.set_lane(0, &models[0], 2 * steps, &[1.0; NSTATE]));
    let mut stats = LaneStatistics::new();
    for period in 0..periods {
        if period == recorded_from {
            (0..LANES).for_each(|l| stats.reset_lane(l));
        }
        lanes.period(&mut stats);
    }
    let mut contact_loss_lanes = 0;
    let mut back_lanes = 0;
    for (l, m) in models.iter().enumerate() {
        let rk = GearRk4::new(m, steps);
        let mut x = start[l];
        let mut s = Sums {
            max_f: f64::NEG_INFINITY,
            lam: [f64::INFINITY, f64::NEG_INFINITY],
            rate: [f64::INFINITY, f64::NEG_INFINITY],
            ..Sums::default()
        };
        for period in 0..periods {
            for i in 0..rk.steps_per_period() {
                let st = rk.step(&mut x, i);
                if period >= recorded_from {
                    let (v, r) = (st.lambda_m, st.lambda_rate_m_per_s);
                    s.lam = [s.lam[0].min(v), s.lam[1].max(v)];
                    s.rate = [s.rate[0].min(r), s.rate[1].max(r)];
                    s.sum += v;
                    s.sum2 += v * v;
                    s.loss += u64::from(v.abs() <= m.half_backlash_m);
                    s.back += u64::from(v < -m.half_backlash_m);
                    s.max_f = s.max_f.max(st.mesh_force_n);
                }
            }
        }
        let xl = lanes.state(l);
        for n in 0..NSTATE {
            assert_eq!(
                xl[n].to_bits(),
                x[n].to_bits(),
                "lane {l} state {n}: {} against the scalar {}",
                xl[n],
                x[n]
            );
        }
        let got = Sums {
            sum: stats.sum[l],
            sum2: stats.sum2[l],
            loss: stats.loss[l] as u64,
            back: stats.back[l] as u64,
            max_f: stats.max_f[l],
            lam: [stats.lam_min[l], stats.lam_max[l]],
            rate: [stats.rate_min[l], stats.rate_max[l]],
        };
        assert_eq!(got, s, "lane {l}'s statistics");
        contact_loss_lanes += usize::from(s.loss > 0);
        back_lanes += usize::from(s.back > 0);
    }
    // The comparison covers all three contact branches.
    assert!(
        contact_loss_lanes >= 2,
        "{contact_loss_lanes} lanes lost contact"
    );
    assert!(back_lanes >= 1, "{back_lanes} lanes hit the back flanks");
    assert!(contact_loss_lanes < LANES, "every lane lost contact");
}
