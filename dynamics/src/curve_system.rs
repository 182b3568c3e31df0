//! The extended system of a codimension-1 curve ([`crate::curve_continuation`]): the
//! normalization of the unknowns, the model at (x, y), the evaluation of F, ψ and their
//! Jacobian (module doc of [`crate::curve_continuation`]), and Newton's corrector.

use nalgebra::{SMatrix, SVector};
use rayon::prelude::*;

use crate::continuation::refined_extrema;
use crate::curve_conditions::{neimark_sacker_psi, Border, CurveCondition};
use crate::curve_continuation::{ContinuedPoint, CurvePlane, CurveSettings};
use crate::error::{DynamicsError, Result};
use crate::floquet::{max_abs, multipliers};
use crate::model::Model;
use crate::relative_coordinates::{RelMatrix, RelState, RelativeCoordinates, NREL};
use crate::variational::PoincareMap;

/// Unknowns of the curve system: 10 relative coordinates, x and y.
pub(crate) const NZ: usize = NREL + 2;
pub(crate) type ZVector = SVector<f64, NZ>;
pub(crate) type ZMatrix = SMatrix<f64, NZ, NZ>;

/// One evaluation of the curve system at z.
pub(crate) struct Evaluation {
    pub(crate) f: SVector<f64, NREL>,
    pub(crate) psi: f64,
    pub(crate) jac: ZMatrix,
    pub(crate) phi: RelMatrix,
}

/// The curve system of one seed.
pub(crate) struct CurveSystem<'a> {
    pub(crate) plane: CurvePlane<'a>,
    pub(crate) condition: CurveCondition,
    pub(crate) period: usize,
    pub(crate) coords: RelativeCoordinates,
    pub(crate) u_scale: f64,
    pub(crate) x_scale: f64,
    pub(crate) y_scale: f64,
    pub(crate) settings: CurveSettings,
}

impl CurveSystem<'_> {
    pub(crate) fn xy_of(&self, z: &ZVector) -> (f64, f64) {
        (z[NREL] * self.x_scale, z[NREL + 1] * self.y_scale)
    }

    pub(crate) fn u_of(&self, z: &ZVector) -> RelState {
        RelState::from_fn(|i, _| z[i] * self.u_scale / self.coords.weight(i))
    }

    pub(crate) fn z_of(&self, u: &RelState, x: f64, y: f64) -> ZVector {
        ZVector::from_fn(|i, _| match i {
            i if i < NREL => u[i] * self.coords.weight(i) / self.u_scale,
            NREL => x / self.x_scale,
            _ => y / self.y_scale,
        })
    }

    /// The model at (x, y), or `None` where either leaves its parameter's range.
    pub(crate) fn model_at(&self, x: f64, y: f64) -> Result<Option<Model>> {
        let p = &self.plane;
        let built = p
            .x_param
            .apply(p.params, x, p.source)
            .and_then(|q| p.y_param.apply(&q, y, p.source))
            .and_then(|q| Model::new(&q, p.table, p.source));
        match built {
            Ok(m) => Ok(Some(m)),
            Err(DynamicsError::ConfigOutOfRange { .. }) => Ok(None),
            Err(e) => Err(e),
        }
    }

    pub(crate) fn map_at(&self, u: &RelState, x: f64, y: f64) -> Result<Option<RelState>> {
        match self.model_at(x, y)? {
            Some(m) => Ok(Some(
                PoincareMap::new(&m, self.settings.map).map(u, self.period)?,
            )),
            None => Ok(None),
        }
    }

    /// ψ at z (`border` for fold and period doubling); `None` outside the parameters' range
    /// or where the bordered matrix is singular.
    pub(crate) fn psi_at(&self, z: &ZVector, border: Option<&Border>) -> Result<Option<f64>> {
        let (x, y) = self.xy_of(z);
        let Some(model) = self.model_at(x, y)? else {
            return Ok(None);
        };
        let map = PoincareMap::new(&model, self.settings.map);
        let u = self.u_of(z);
        if self.condition.needs_monodromy() {
            let (_, phi) = map.map_with_jacobian(&u, self.period)?;
            Ok(self.psi_of_phi(&phi, border))
        } else {
            self.grazing_psi(&model, &map, &u).map(Some)
        }
    }

    pub(crate) fn psi_of_phi(&self, phi: &RelMatrix, border: Option<&Border>) -> Option<f64> {
        let weighted = self.coords.weighted(phi);
        if self.condition.is_bordered() {
            border?.g(&self.condition.shifted(&weighted))
        } else {
            neimark_sacker_psi(&multipliers(&weighted)?)
        }
    }

    pub(crate) fn grazing_psi(
        &self,
        model: &Model,
        map: &PoincareMap,
        u: &RelState,
    ) -> Result<f64> {
        let samples = map.sample(
            &self.coords.embed(u),
            self.period,
            self.settings.samples_per_period,
        )?;
        let (lo, hi) = refined_extrema(&samples);
        Ok(self.condition.grazing_test(lo, hi, model.half_backlash_m))
    }

    /// The difference step of a parameter: 10⁻⁵ max(|p|, box width).
    pub(crate) fn param_h(p: f64, width: f64) -> f64 {
        1e-5 * p.abs().max(width)
    }

    /// F, ψ and the first 11 rows of the Jacobian at z; `None` where the model leaves its
    /// range or a difference point does.
    pub(crate) fn evaluate(
        &self,
        z: &ZVector,
        border: Option<&Border>,
    ) -> Result<Option<Evaluation>> {
        let (x, y) = self.xy_of(z);
        let Some(model) = self.model_at(x, y)? else {
            return Ok(None);
        };
        let map = PoincareMap::new(&model, self.settings.map);
        let u = self.u_of(z);
        let (hx, hy) = (
            Self::param_h(x, self.x_scale),
            Self::param_h(y, self.y_scale),
        );
        let hz = self.settings.gradient_step;
        // Everything at once: Φ at z, the four parameter maps, the 24 displaced ψ.
        let shifts: [(f64, f64); 4] = [(hx, 0.0), (-hx, 0.0), (0.0, hy), (0.0, -hy)];
        let ((base, maps), psis) = rayon::join(
            || {
                rayon::join(
                    || map.map_with_jacobian(&u, self.period),
                    || {
                        shifts
                            .par_iter()
                            .map(|&(dx, dy)| self.map_at(&u, x + dx, y + dy))
                            .collect::<Vec<_>>()
                    },
                )
            },
            || {
                (0..2 * NZ)
                    .into_par_iter()
                    .map(|k| {
                        let mut zk = *z;
                        zk[k / 2] += if k % 2 == 0 { hz } else { -hz };
                        self.psi_at(&zk, border)
                    })
                    .collect::<Vec<_>>()
            },
        );
        let (pu, phi) = base?;
        let mut m = Vec::with_capacity(4);
        for r in maps {
            match r? {
                Some(v) => m.push(v),
                None => return Ok(None),
            }
        }
        // The ψ displacements carry their own errors: the first is returned.
        let psis: Vec<Option<f64>> = psis.into_iter().collect::<Result<_>>()?;
        let mut grad = ZVector::zeros();
        for k in 0..NZ {
            let (Some(p), Some(q)) = (psis[2 * k], psis[2 * k + 1]) else {
                return Ok(None);
            };
            grad[k] = (p - q) / (2.0 * hz);
        }
        let psi = if self.condition.needs_monodromy() {
            match self.psi_of_phi(&phi, border) {
                Some(v) => v,
                None => return Ok(None),
            }
        } else {
            self.grazing_psi(&model, &map, &u)?
        };
        let d = |i: usize| self.coords.weight(i) / self.u_scale;
        let f = SVector::<f64, NREL>::from_fn(|i, _| (pu[i] - u[i]) * d(i));
        let mut jac = ZMatrix::zeros();
        for i in 0..NREL {
            for j in 0..NREL {
                let a = phi[(i, j)] - if i == j { 1.0 } else { 0.0 };
                jac[(i, j)] = a * d(i) / d(j);
            }
            jac[(i, NREL)] = (m[0][i] - m[1][i]) / (2.0 * hx) * d(i) * self.x_scale;
            jac[(i, NREL + 1)] = (m[2][i] - m[3][i]) / (2.0 * hy) * d(i) * self.y_scale;
        }
        jac.set_row(NREL, &grad.transpose());
        Ok(Some(Evaluation { f, psi, jac, phi }))
    }

    /// Newton on (F, ψ, cᵀz − target) = 0 from `guess`, the tangent oriented along
    /// `orient`; `None` if it does not converge.
    pub(crate) fn correct(
        &self,
        guess: &ZVector,
        c: &ZVector,
        target: f64,
        orient: &ZVector,
        border: Option<&Border>,
    ) -> Result<Option<ContinuedPoint>> {
        let mut z = *guess;
        for it in 0..=self.settings.max_corrector_iterations {
            let ev = match self.evaluate(&z, border) {
                Ok(Some(ev)) => ev,
                Ok(None) => return Ok(None),
                Err(
                    e @ (DynamicsError::NonFiniteState { .. }
                    | DynamicsError::StepSizeTooSmall { .. }),
                ) => {
                    if it == 0 {
                        return Err(e);
                    }
                    return Ok(None);
                }
                Err(e) => return Err(e),
            };
            let rel = ev.f.norm() / z.rows(0, NREL).norm();
            let g_c = c.dot(&z) - target;
            if !(rel.is_finite() && ev.psi.is_finite()) {
                return Ok(None);
            }
            if rel <= self.settings.tolerance
                && ev.psi.abs() <= self.settings.test_tolerance
                && g_c.abs() <= 1e-12
            {
                return self.finish(&z, &ev, orient, rel).map(Some);
            }
            if it == self.settings.max_corrector_iterations {
                break;
            }
            let mut rhs = ZVector::zeros();
            rhs.rows_mut(0, NREL).copy_from(&(-ev.f));
            rhs[NREL] = -ev.psi;
            rhs[NREL + 1] = -g_c;
            let mut jac = ev.jac;
            jac.set_row(NREL + 1, &c.transpose());
            let Some(dz) = jac.lu().solve(&rhs) else {
                return Ok(None);
            };
            z += dz;
        }
        Ok(None)
    }

    pub(crate) fn finish(
        &self,
        z: &ZVector,
        ev: &Evaluation,
        orient: &ZVector,
        residual: f64,
    ) -> Result<ContinuedPoint> {
        let (x, y) = self.xy_of(z);
        let mut a = ev.jac;
        a.set_row(NREL + 1, &orient.transpose());
        let mut e = ZVector::zeros();
        e[NREL + 1] = 1.0;
        let t = a
            .lu()
            .solve(&e)
            .ok_or_else(|| self.lost(x, y, "the extended Jacobian is singular"))?;
        let weighted = self.coords.weighted(&ev.phi);
        let mu = multipliers(&weighted)
            .ok_or_else(|| self.lost(x, y, "the Schur iteration on Φ did not converge"))?;
        let border = if self.condition.is_bordered() {
            Border::of(&self.condition.shifted(&weighted))
        } else {
            None
        };
        Ok(ContinuedPoint {
            x,
            y,
            state: self.coords.embed(&self.u_of(z)),
            test_residual: ev.psi,
            newton_residual: residual,
            max_abs_multiplier: max_abs(&mu),
            multipliers: mu,
            z: *z,
            tangent: t / t.norm(),
            border,
        })
    }

    pub(crate) fn lost(&self, x: f64, y: f64, what: &str) -> DynamicsError {
        DynamicsError::CurveNotConverged {
            condition: self.condition.detail(),
            period: self.period,
            x_param: self.plane.x_param.name(),
            x,
            y_param: self.plane.y_param.name(),
            y,
            what: what.into(),
        }
    }
}
