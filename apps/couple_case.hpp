#pragma once
/// The case reading that `rotormdo couple --mode loose` (apps/cmd_couple.cpp) and `--mode tight`
/// (apps/cmd_couple_tight.cpp) share: the flow case, the rotor geometry the grid came from, the
/// airstation table, the CA case with the coupling's flight condition and airstations, and the
/// CA ↔ grid map. Every consistency check between the three files is made here, once, before
/// anything runs (InputError naming the file and key: exit 2).
///
/// Flight condition. [freestream] mach = 0 is hover. A free stream (mach > 0, alpha_deg) is
/// forward flight, edgewise in the rotor grid's shaft frame (hub at the origin, shaft +z, ψ = 0
/// along +x, the free stream from −x): μ = M∞ cos α / M_tip, and the CA's shaft angle is the
/// tilt of the shaft, α_s = −alpha_deg (forward tilt positive, structdyn/rotor.hpp): in the
/// flow's convention u∞ = M∞ (cos α, 0, sin α), so alpha_deg < 0 (C8534: −7.31°) sends the free
/// stream down through a disk tilted forward, λ_f = μ tan α_s > 0, as in FUN3D's input.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "core/config.hpp"
#include "coupling/ca_blade_map.hpp"
#include "flow/flow_case.hpp"
#include "flow/rotor_coefficients.hpp"
#include "grids/deformation/rotor_grid_motion.hpp"
#include "grids/rotor/airstation_table.hpp"
#include "grids/rotor/rotor_spec.hpp"
#include "structdyn/beam_case.hpp"
#include "structdyn/rotor.hpp"

namespace rmdo::apps {

struct CouplingCase {
  explicit CouplingCase(Config config) : cfg(std::move(config)) {}

  Config cfg;
  flow::FlowCase flow;
  std::filesystem::path dir;                      ///< run directory (--output or [output] dir)
  std::filesystem::path structure;                ///< [coupling] structure (the CA case)
  grids::rotor::RotorGridSpec spec;                  ///< [coupling] rotor_geometry
  std::vector<grids::rotor::AirstationRow> rows;  ///< the airstations shared by CFD and CA
  flow::RotorReference rotor_ref;                 ///< radius, tip Mach, blades, chord (grid units), hub at 0, shaft +z
  double unit = 0.3048;                           ///< metres per grid unit
  double density = 1.2255;                        ///< ρ∞ [kg/m³]
  double speed_of_sound = 340.46;                 ///< a∞ [m/s]
  double sigma = 0.0;                             ///< solidity (0 without [rotor] chord)
  double advance_ratio = 0.0;                     ///< μ (0 in hover)
  double shaft_angle = 0.0;                       ///< α_s of the CA [rad]
  structdyn::BeamCase ca_case;
  structdyn::RotorDefinition rotor;               ///< the CA rotor with the coupling's flight condition and airstations
  coupling::CaGridMap map;
  /// [motion] rigid_blade_region, rigid_blade_distance: the rigid blade regions T_r of every
  /// RotorGridMotion the coupling builds (off by default: elasticity alone).
  grids::deformation::RigidBladeRegion rigid_region;
  /// [motion] stiffness, deformation_tolerance: the elasticity of every RotorGridMotion the
  /// coupling builds (HoverCfd, RotorTightCfd, ForwardCfd), read for every [motion] type.
  grids::deformation::DeformationSolverParams deformation;

  bool hover() const { return advance_ratio == 0.0; }
};

/// Reads and checks the case (load_config with case_schema(), then the checks above).
CouplingCase read_coupling_case(const std::string& case_file, const std::vector<std::string>& overrides,
                                const std::string& output);

}  // namespace rmdo::apps
