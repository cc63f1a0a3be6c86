// The coupling case reading shared by `rotormdo couple --mode loose|tight` (apps/couple_case.hpp).
#include "apps/couple_case.hpp"

#include <cmath>
#include <numbers>

#include "core/config_parse.hpp"
#include "core/config_sections.hpp"
#include "core/errors.hpp"
#include "structdyn/rotor_case.hpp"

namespace rmdo::apps {

namespace {

namespace fs = std::filesystem;

fs::path required_path(const Config& cfg, const std::string& key, const std::string& case_file) {
  RMDO_CHECK(cfg.has(key), InputError,
             case_file << ": [" << key.substr(0, key.find('.')) << "] " << key.substr(key.find('.') + 1)
                       << " is required by `rotormdo couple` (" << key << ")");
  return cfg.input_path(key);
}

}  // namespace

CouplingCase read_coupling_case(const std::string& case_file, const std::vector<std::string>& overrides,
                                const std::string& output) {
  namespace sd = structdyn;
  constexpr double deg = std::numbers::pi / 180.0;
  CouplingCase c(load_config(case_file, case_schema(), overrides));
  const Config& cfg = c.cfg;
  c.flow = flow::load_flow_case(cfg);
  RMDO_CHECK(!c.flow.two_dimensional, InputError,
             cfg.where("grid.two_dimensional") << ": rotormdo couple runs on 3-D grids: set [grid] two_dimensional = false");
  c.dir = output.empty() ? c.flow.output_dir : fs::path(output);

  c.structure = required_path(cfg, "coupling.structure", case_file);
  const fs::path geometry_file = required_path(cfg, "coupling.rotor_geometry", case_file);
  RMDO_CHECK(cfg.has("rotor.tip_mach"), InputError,
             case_file << ": [rotor] tip_mach is required by `rotormdo couple` (the rotor's speed)");
  RMDO_CHECK(cfg.get<std::string>("rotor.rotation") == "ccw", InputError,
             case_file << ": [rotor] rotation = \"cw\": the CA blade frame needs a ccw rotor");
  c.spec = grids::rotor::read_rotor_spec(geometry_file);
  c.rotor_ref.radius = cfg.get<double>("rotor.radius");  // hub at the origin, shaft +z: the rotor grid's convention
  c.rotor_ref.tip_mach = cfg.get<double>("rotor.tip_mach");
  c.rotor_ref.n_blades = cfg.get<int>("rotor.n_blades");
  c.rotor_ref.chord = cfg.get_optional<double>("rotor.chord").value_or(0.0);
  c.sigma = c.rotor_ref.solidity();
  const double radius = c.rotor_ref.radius;
  RMDO_CHECK(std::abs(c.spec.blade.radius - radius) <= 1e-9 * radius &&
                 c.spec.blade.n_blades == c.rotor_ref.n_blades,
             InputError,
             case_file << ": [rotor] radius " << radius << " and n_blades " << c.rotor_ref.n_blades << " differ from "
                       << geometry_file.string() << " (" << c.spec.blade.radius << ", " << c.spec.blade.n_blades
                       << ")");
  c.unit = cfg.get<double>("coupling.grid_unit_m");
  c.density = cfg.get<double>("coupling.density");
  c.speed_of_sound = cfg.get<double>("coupling.speed_of_sound");
  // Read whatever [motion] type is (the coupled grids have none, coupled or rotor): the schema
  // refuses a negative distance naming the key.
  c.rigid_region.enabled = cfg.get<bool>("motion.rigid_blade_region");
  c.rigid_region.inner = cfg.get<double>("motion.rigid_blade_distance");
  c.deformation.elasticity.stiffness =
      grids::deformation::parse_stiffness_model(cfg.get<std::string>("motion.stiffness"));
  c.deformation.gmres.relative_tolerance = cfg.get<double>("motion.deformation_tolerance");
  const auto spacing = cfg.get<std::string>("coupling.airstation_spacing") == "cosine"
                           ? grids::rotor::StripSpacing::cosine
                           : grids::rotor::StripSpacing::uniform;
  c.rows = grids::rotor::export_airstations(c.spec.blade, cfg.get<int>("coupling.airstations"), spacing);

  // Flight condition: hover, or the edgewise free stream of forward flight (see the header).
  const auto& fs_params = c.flow.residual.freestream;
  RMDO_CHECK(fs_params.mach >= 0.0 && std::abs(fs_params.beta_deg) == 0.0, InputError,
             case_file << ": [freestream] beta_deg = " << fs_params.beta_deg
                       << ": a rotor case takes its free stream in the x-z plane of the shaft frame (beta_deg = 0)");
  c.advance_ratio = fs_params.mach * std::cos(fs_params.alpha_deg * deg) / c.rotor_ref.tip_mach;
  c.shaft_angle = -fs_params.alpha_deg * deg;

  // The CA: its case, with the flight condition and airstations of the coupling case.
  std::vector<std::string> ca_overrides;
  for (const auto& r : cfg.records("coupling.ca_set"))
    ca_overrides.push_back(r.get<std::string>("key") + "=" + r.get<std::string>("value"));
  c.ca_case = sd::read_beam_case(c.structure, ca_overrides);
  c.rotor = sd::rotor_from_case(c.ca_case, c.structure.string());
  RMDO_CHECK(c.rotor.n_blades == c.rotor_ref.n_blades, InputError,
             c.structure.string() << ": " << c.rotor.n_blades << " blades, the grid has " << c.rotor_ref.n_blades);
  RMDO_CHECK(std::abs(c.rotor.aero.radius - radius * c.unit) <= 1e-3 * radius * c.unit, InputError,
             c.structure.string() << ": [aero] radius " << c.rotor.aero.radius << " m differs from [rotor] radius x "
                                  << "[coupling] grid_unit_m = " << radius * c.unit << " m");
  c.rotor.flight.density = c.density;
  c.rotor.flight.speed_of_sound = c.speed_of_sound;
  c.rotor.flight.advance_ratio = c.advance_ratio;
  c.rotor.flight.shaft_angle = c.shaft_angle;
  c.rotor.omega = c.rotor_ref.tip_mach * c.speed_of_sound / (radius * c.unit);
  c.rotor.aero = coupling::ca_airstations(c.rows, radius, 1.0 / c.unit, c.rotor.aero.airfoils);
  // The CA blade gets the grid blade's twist (Eq. C.17): its lifting line then sees the blade
  // the CFD sees, and its section frames are the slicing frames (coupling/README.md).
  coupling::set_grid_pretwist(c.rotor.blade, c.spec.blade, 1.0 / c.unit);
  c.map = coupling::CaGridMap{1.0 / c.unit, c.spec.blade.collective_deg * deg, c.rotor_ref.n_blades};
  return c;
}

}  // namespace rmdo::apps
