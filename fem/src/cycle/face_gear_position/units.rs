//! The units of a pair at one position of the face-gear cycle (the parent module's doc): the
//! axial strips with their smallest unloaded gap over the active profile and the face gear's
//! top-edge points, the weights that place a unit on the compliance grids, and the candidate
//! points the contact solves with.

use super::*;

impl Frame<'_> {
    /// Every unit of pair k: its strips (smallest gap over the active profile, scan + Brent) and
    /// its top-edge points on the pinion's active flank.
    pub(super) fn pair_units(&self, k: i32, z_star: f64) -> Result<Vec<Unit>, FemError> {
        let drive = self.inp.drive;
        let face_b = drive.pinion.face_width_m;
        let eligible = self.in_grids(k);
        let mut units = Vec::new();
        let j_lo = ((-0.5 * face_b - z_star) / self.dz).ceil() as i64;
        let j_hi = ((0.5 * face_b - z_star) / self.dz).floor() as i64;
        for jz in j_lo..=j_hi {
            let z = z_star + jz as f64 * self.dz;
            let mut f = |t: f64| {
                Ok::<f64, FemError>(self.root_at(k, z, t).map_or(f64::INFINITY, |r| r.gap_m))
            };
            // 16 intervals, then Brent to 1e-8 of the roll range (crate::minimum).
            let Some(min) = scan_minimum(&mut f, self.tf, self.ta, 16, 1e-8)? else {
                continue;
            };
            let t_min = min.x;
            let Some(root) = self.root_at(k, z, t_min) else {
                continue;
            };
            units.push(Unit {
                pair: k,
                gap_m: root.gap_m,
                rate_m_per_rad: root.gap_rate_m_per_rad,
                kind: UnitKind::Strip {
                    axial_m: z,
                    roll_rad: t_min,
                },
                eligible,
            });
        }
        let eps = EDGE_RATE_STEP_RAD;
        for &(radius, edge_s2) in self.inp.edges.points {
            // The edge's gap to the modified pinion flank (super::modified_gaps).
            let shaper_removal = edge_shaper_removal_m(drive, self.side, radius);
            let edge = |ph1: f64| {
                let (ph1, ph2) = self.errored(k, ph1);
                drive
                    .face_top_edge_gap_at(self.side, -k, k, ph1, ph2, edge_s2)
                    .filter(|e| e.gap_m.is_finite())
                    .map(|e| modified_edge_gap(drive, e, shaper_removal))
            };
            let Some(e) = edge(self.phi1) else {
                continue;
            };
            let (t1, z1) = (e.pinion_roll_rad, e.pinion_axial_m);
            if t1 < self.tf || t1 > self.ta || z1.abs() > 0.5 * face_b {
                continue;
            }
            let (Some(hp), Some(hm)) = (edge(self.phi1 + eps), edge(self.phi1 - eps)) else {
                continue;
            };
            units.push(Unit {
                pair: k,
                gap_m: e.gap_m,
                // dg/dφ₁ by central difference (its negative is the closing rate for σ = +1).
                rate_m_per_rad: (hp.gap_m - hm.gap_m) / (2.0 * eps),
                kind: UnitKind::Edge {
                    radius_m: radius,
                    edge: e,
                },
                eligible,
            });
        }
        Ok(units)
    }

    /// Pair k's weights on both bodies' grids: pinion point (roll t, axial z), face point (R, z₂).
    #[allow(clippy::type_complexity)]
    fn grid_weights(
        &self,
        k: i32,
        t: f64,
        z: f64,
        r2: f64,
        z2: f64,
    ) -> Result<(Vec<(usize, f64)>, Vec<(usize, f64)>), FemError> {
        let missing = |body: &str, teeth: &[i32]| {
            self.bad(format!(
                "{body} tooth {k} is not in the compliance grid {teeth:?}"
            ))
        };
        let pin_w = self
            .inp
            .pinion
            .weights(k, t, z)
            .ok_or_else(|| missing("pinion", &self.inp.pinion.teeth))?;
        let face_w = self
            .inp
            .face
            .weights(k, r2, z2)
            .ok_or_else(|| missing("face", &self.inp.face.teeth))?;
        Ok((pin_w, face_w))
    }

    /// The candidate points of a unit: a strip's `profile_points` points evenly in arc length
    /// s = r_b t²/2 over ± the profile window about its minimum (clipped at the form point; the
    /// pinion tip s_tip when the window reaches it; a foot on the face gear's top edge is left to
    /// the edge units), or the edge point itself. `row` numbers the strip's lattice row, `sigma`
    /// the loaded sense (a = −σ·∂h/∂φ₁).
    pub(super) fn unit_candidates(
        &self,
        u: &Unit,
        row: usize,
        sigma: f64,
    ) -> Result<Vec<Candidate>, FemError> {
        let drive = self.inp.drive;
        let settings = self.inp.settings;
        let (r_in, r_out) = (
            drive.face_gear.inner_radius_m,
            drive.face_gear.outer_radius_m,
        );
        let z_top = drive.top_land_z_m();
        let rb1 = self.rb1;
        let k = u.pair;
        // One near-field group per pair's flank strips, one per pair's edge points.
        let flank_group = 2 * (k + 1000) as usize;
        let mut out = Vec::new();
        match u.kind {
            UnitKind::Strip {
                axial_m: z,
                roll_rad,
            } => {
                let (s_form, s_tip) =
                    (0.5 * rb1 * self.tf * self.tf, 0.5 * rb1 * self.ta * self.ta);
                let (w, du) = (self.window_half_m, self.du);
                let s_min = 0.5 * rb1 * roll_rad * roll_rad;
                let s0 = s_min - w;
                let mut svals: Vec<(f64, Option<i64>)> = (0..settings.profile_points)
                    .map(|i| (s0 + i as f64 * du, Some(i as i64)))
                    .filter(|&(s, _)| s >= s_form && s < s_tip - 0.25 * du)
                    .collect();
                if s_min + w >= s_tip - 0.25 * du {
                    svals.push((s_tip, None));
                }
                for &(s, lattice_index) in &svals {
                    let t = (2.0 * s / rb1).sqrt();
                    let Some(root) = self.root_at(k, z, t) else {
                        continue;
                    };
                    let h = root.gap_m;
                    let (p, nrm) = drive.pinion_point_f(
                        self.side,
                        self.phi1 + self.pitch1 * f64::from(k),
                        z,
                        t,
                    );
                    // The face-gear point the nominal gap lands on (where the candidate sits on
                    // the face gear's grid): the modification's part taken off.
                    let q = p + nrm * (h - nominal_offset_m(drive, z, t, &root));
                    let (r2, z2) = (q.xy().norm(), q.z);
                    if r2 < r_in || r2 > r_out || z2 > z_top - EDGE_TOLERANCE_M {
                        continue;
                    }
                    let (pin_w, face_w) = self.grid_weights(k, t, z, r2, z2)?;
                    out.push(Candidate {
                        gap_m: h,
                        approach_m_per_rad: -sigma * root.gap_rate_m_per_rad,
                        grid: CandidateOnGrids {
                            pinion_weights: pin_w,
                            gear_weights: face_w,
                            group: flank_group,
                            local_m: [s, z],
                            patch_m: [du, self.dz],
                            profile_row: lattice_index.map(|i| (row, i)),
                        },
                        point_m: Point3::from(p),
                        pinion_tooth: k,
                        face_radius_m: Some(r2),
                    });
                }
            }
            UnitKind::Edge { radius_m, edge } => {
                let (t1, z1) = (edge.pinion_roll_rad, edge.pinion_axial_m);
                let (pin_w, face_w) =
                    self.grid_weights(k, t1, z1, radius_m, edge.edge_point_m.z)?;
                out.push(Candidate {
                    gap_m: u.gap_m,
                    approach_m_per_rad: -sigma * u.rate_m_per_rad,
                    grid: CandidateOnGrids {
                        pinion_weights: pin_w,
                        gear_weights: face_w,
                        group: flank_group + 1,
                        local_m: [0.5 * rb1 * t1 * t1, z1],
                        patch_m: [self.du, self.inp.edges.spacing_m],
                        profile_row: None,
                    },
                    point_m: Point3::from(edge.edge_point_m),
                    pinion_tooth: k,
                    face_radius_m: Some(radius_m),
                });
            }
        }
        Ok(out)
    }
}
