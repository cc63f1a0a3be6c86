#pragma once
/// The translation of a case file into the flow solver's parameter structs: every `[grid]`,
/// `[freestream]`, `[equations]`, `[solver]`, `[reference]` key the flow solver honours is read
/// here and nowhere else, so a new physics key is one line in load_flow_case. A key whose value
/// this solver cannot honour is an InputError that names where it was given.
#include <filesystem>
#include <optional>

#include "core/config.hpp"
#include "core/config_sections.hpp"
#include "flow/boundary_specs.hpp"
#include "flow/forces.hpp"
#include "flow/residual.hpp"
#include "flow/rotating_frame.hpp"
#include "flow/rotor_coefficients.hpp"
#include "flow/steady_driver.hpp"
#include "flow/steady_solver.hpp"
#include "flow/unsteady/dual_time_solver.hpp"
#include "flow/unsteady/grid_motion.hpp"
#include "flow/unsteady/unsteady_case.hpp"
#include "grids/io/read_mesh.hpp"
#include "grids/mesh.hpp"

namespace rmdo::flow {

/// What a case file asks of the flow solver, resolved once.
struct FlowCase {
  std::filesystem::path grid_file;     ///< resolved against the case file's directory
  grids::io::ReadOptions grid_read;    ///< format (when not `auto`)
  double grid_scale = 1.0;             ///< applied to the coordinates after reading
  /// [grid] two_dimensional: solve a one-layer extrusion on its 2-D points (flow/two_dimensional.hpp).
  bool two_dimensional = false;
  /// [grid] renumber = "rcm": read_flow_grid renumbers the nodes in reverse Cuthill–McKee order
  /// (grids/reorder.hpp) before anything is built on them.
  bool renumber_rcm = false;
  ResidualParams residual;
  SolverParams solver;
  ForceParams forces;
  /// [equations] rans-sa / rans-sa-neg: the SA model and its loosely coupled solver ([turbulence]).
  std::optional<SaParams> turbulence;
  SaSolverParams turbulence_solver;
  /// [[boundary.patch]] overrides; read_flow_grid applies their codes, build_case_geometry
  /// (flow/boundary_specs.hpp) their values.
  std::vector<BoundarySpec> boundaries;
  std::filesystem::path output_dir;    ///< [output] dir (the command line may override it)
  /// [restart] read (resolved) and every; `write` is left empty here: the command names the
  /// file in its run directory when [restart] write is true.
  RestartParams restart;
  bool write_restart = true;
  BackoffParams backoff;               ///< [solver] cfl_backoff_*
  OutputParams output;                 ///< [output]: VTK, [[output.probe]]
  /// [time] steps > 0: a dual-time run of this many physical steps in all (a restart's steps
  /// included) with `time` (Δt in the non-dimensional time t* = t a∞ / L_grid, converted here
  /// from step_nondimensional or step_deg) and, for [motion] type = rotation or rotor, `motion`
  /// (Ω in rad per unit t*).
  int time_steps = 0;
  DualTimeParams time;
  /// The rigid rotation of [motion] type = rotation or rotor (the rotor's azimuth rate).
  std::optional<RigidMotion> motion;
  /// [motion] in full (flow/unsteady/unsteady_case.hpp) and the unsteady outputs.
  MotionSpec motion_spec;
  UnsteadyRunParams unsteady_run;
  /// [rotor] tip_mach given: the reference of the rotor coefficients C_T, C_Q, ... (radius,
  /// n_blades, chord, rotation from [rotor]; hub and shaft from [motion] center and axis; ψ = 0
  /// along the grid's +x). With [freestream] mach = 0 it also sets forces.reference_mach = tip_mach.
  std::optional<RotorReference> rotor;
  /// [motion] type = "rotating-frame" (steady runs): the frame turning at Ω* = ±tip_mach/radius
  /// about [motion] axis through [motion] center (flow/rotating_frame_solver.hpp).
  std::optional<RotatingFrame> rotating_frame;
  /// [rotor] periodic = true: the grid is a periodic sector (one blade of n_blades, patches
  /// periodic_low/periodic_high), solved as copy 0 of the full rotor (grids/periodic_sector.hpp).
  bool periodic_sector = false;
};

/// Reads a validated config (built from case_schema()). Throws InputError for values the
/// solver cannot honour (equations, limiter, a time step that cannot be made non-dimensional, ...), naming file and key.
FlowCase load_flow_case(const Config& config);

/// Reads the case's grid and applies [grid] scale and the [[boundary.patch]] codes. Not
/// collective (call on one rank).
grids::Mesh read_flow_grid(const FlowCase& flow_case);

}  // namespace rmdo::flow
