#pragma once
/// What a case file's [time], [motion] and unsteady [restart]/[output] keys ask of a dual-time
/// run, resolved once (docs/user-guide.md, "Unsteady runs"; the keys are declared in
/// core/config_sections.cpp). Times are the solver's t* = t a∞ / L_grid, angles radians.
#include <string>
#include <vector>

#include "core/config.hpp"
#include "flow/unsteady/grid_motion.hpp"
#include "grids/deformation/rotor_grid_motion.hpp"

namespace rmdo::flow {

/// [motion] type.
enum class MotionType {
  none,          ///< fixed grid
  rotation,      ///< rigid rotation of the whole grid about [motion] axis at the rotor rate
  rotor,         ///< rotation plus per-blade articulation, volume grid by linear elasticity
  pitch_plunge,  ///< rigid sinusoidal pitch and plunge of the whole grid (airfoils, wings)
  table,         ///< rigid tabulated history (angle and translation against time)
  coupled        ///< surface motion from the comprehensive analysis (coupling/ drives the steps)
};

/// The grid motion of a case, one member per type.
struct MotionSpec {
  MotionType type = MotionType::none;
  RigidMotion rotation;  ///< rotation and rotor: axis, hub and Ω* (signed by the sense)
  PitchPlungeMotion pitch_plunge;
  RigidHistory table;
  /// rotor: frame (hub, shaft, ψ = 0, sense), blade patches, articulation and the elasticity
  /// solver of the volume grid.
  grids::deformation::RotorFrame rotor_frame;
  std::vector<std::string> blade_patches;
  grids::deformation::BladeArticulation articulation;
  grids::deformation::DeformationSolverParams deformation;
  grids::deformation::RigidBladeRegion rigid_region;  ///< rotor: [motion] rigid_blade_region, _distance
};

/// Outputs and controls of an unsteady run besides DualTimeParams.
struct UnsteadyRunParams {
  int restart_every = 0;            ///< [restart] every: also write restart.h5 every K steps
  int vtk_every = 0;                ///< [output] vtk_every: VTK snapshot every K steps (0: final only)
  int window_first = 0;             ///< [time] window_first: first step of the averaging window
  int window_last = 0;              ///< [time] window_last (0: the last step of the run)
  bool subiteration_history = false;  ///< [time] subiteration_history: subiterations.csv
};

/// Short name of a motion type ("none", "rotation", "rotor", "pitch-plunge", "table", "coupled").
const char* motion_type_name(MotionType type);

/// Reads [motion] for a run of `time_steps` steps (InputError naming file and key for values
/// that cannot be honoured). `rotor_rate` is Ω* = tip_mach / radius when [rotor] tip_mach is
/// given (0 otherwise); `sense` ±1 from [rotor] rotation; `n_blades` from [rotor] n_blades.
MotionSpec read_motion_spec(const Config& config, double rotor_rate, double sense, int n_blades);
UnsteadyRunParams read_unsteady_run_params(const Config& config);

}  // namespace rmdo::flow
