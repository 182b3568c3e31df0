//! The model parameter on the command line (`bifurcation --param`, `continue --param`,
//! `regime-map --x/--y`): the names of [`dynamics::ModelParam`], one enum for every command.

use clap::ValueEnum;
use dynamics::ModelParam;

/// A model parameter on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ParamArg {
    /// Pinion speed n_p, rpm.
    SpeedRpm,
    /// Pinion support stiffness k_py = k_pz, N/m.
    PinionSupportStiffness,
    /// Pinion torque T_p, N·m.
    #[value(name = "pinion-torque-n-m")]
    PinionTorqueNM,
    /// Mesh damping ratio ζ_m.
    MeshDampingRatio,
    /// Amplitude of the harmonic static transmission error e_a, m.
    StaticTeAmplitudeM,
    /// Half backlash b, m.
    HalfBacklashM,
}

impl ParamArg {
    /// The library's parameter.
    pub fn param(self) -> ModelParam {
        match self {
            ParamArg::SpeedRpm => ModelParam::SpeedRpm,
            ParamArg::PinionSupportStiffness => ModelParam::PinionSupportStiffness,
            ParamArg::PinionTorqueNM => ModelParam::PinionTorqueNm,
            ParamArg::MeshDampingRatio => ModelParam::MeshDampingRatio,
            ParamArg::StaticTeAmplitudeM => ModelParam::StaticTeAmplitudeM,
            ParamArg::HalfBacklashM => ModelParam::HalfBacklashM,
        }
    }
}
