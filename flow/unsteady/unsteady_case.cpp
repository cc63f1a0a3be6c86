#include "flow/unsteady/unsteady_case.hpp"

#include <fstream>
#include <numbers>
#include <sstream>

#include "core/errors.hpp"

namespace rmdo::flow {

namespace {

constexpr double deg = std::numbers::pi / 180.0;

grids::Point point(const Config& cfg, const std::string& key) {
  const auto v = cfg.get<std::vector<double>>(key);
  return {v.at(0), v.at(1), v.at(2)};
}

bool nonzero(const grids::Point& p) { return p[0] * p[0] + p[1] * p[1] + p[2] * p[2] > 0.0; }

/// Rows of numbers of a CSV file with a header line of `n_columns` names; InputError naming
/// file and line for anything else.
std::vector<std::vector<double>> read_numeric_csv(const std::filesystem::path& path, std::size_t n_columns,
                                                  const std::string& where) {
  std::ifstream in(path);
  RMDO_CHECK(in.good(), InputError, where << ": cannot open " << path.string());
  std::vector<std::vector<double>> rows;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    if (number == 1 || line.empty() || line[0] == '#') continue;  // header
    std::vector<double> row;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) {
      try {
        std::size_t used = 0;
        row.push_back(std::stod(cell, &used));
      } catch (const std::exception&) {
        RMDO_THROW(InputError, path.string() << ":" << number << ": '" << cell << "' is not a number (" << where
                                             << ")");
      }
    }
    RMDO_CHECK(row.size() == n_columns, InputError,
               path.string() << ":" << number << ": " << row.size() << " columns, expected " << n_columns << " ("
                             << where << ")");
    rows.push_back(std::move(row));
  }
  RMDO_CHECK(rows.size() >= 2, InputError, path.string() << ": needs at least 2 data rows (" << where << ")");
  for (std::size_t k = 1; k < rows.size(); ++k)
    RMDO_CHECK(rows[k][0] > rows[k - 1][0], InputError,
               path.string() << ": the first column must increase (data row " << k + 1 << ": " << rows[k][0]
                             << " after " << rows[k - 1][0] << ")");
  return rows;
}

grids::deformation::BladeAngle harmonics(const Config& cfg, const std::string& key) {
  grids::deformation::BladeAngle a;
  if (!cfg.has(key)) return a;
  for (double v : cfg.get<std::vector<double>>(key)) a.harmonics.push_back(v * deg);
  return a;
}

}  // namespace

const char* motion_type_name(MotionType t) {
  switch (t) {
    case MotionType::none: return "none";
    case MotionType::rotation: return "rotation";
    case MotionType::rotor: return "rotor";
    case MotionType::pitch_plunge: return "pitch-plunge";
    case MotionType::table: return "table";
    case MotionType::coupled: return "coupled";
  }
  return "none";
}

MotionSpec read_motion_spec(const Config& cfg, double rotor_rate, double sense, int n_blades) {
  MotionSpec m;
  const auto type = cfg.get<std::string>("motion.type");
  const grids::Point axis = point(cfg, "motion.axis");
  const grids::Point centre = point(cfg, "motion.center");
  RMDO_CHECK(nonzero(axis), InputError, cfg.where("motion.axis") << ": [motion] axis must not be the zero vector");
  if (type == "none") return m;
  if (type == "coupled") {
    m.type = MotionType::coupled;
    return m;
  }
  if (type == "rotation" || type == "rotor") {
    RMDO_CHECK(cfg.get<double>("motion.omega_rad_s") == 0.0, InputError,
               cfg.where("motion.omega_rad_s")
                   << ": [motion] omega_rad_s cannot be converted to the solver's non-dimensional rate (the case has "
                      "no dimensional grid unit); leave it out and give [rotor] tip_mach and radius");
    RMDO_CHECK(rotor_rate > 0.0, InputError,
               cfg.where("motion.type") << ": [motion] type = '" << type
                                        << "' needs [rotor] tip_mach (with [rotor] radius in grid units) to be made "
                                           "non-dimensional: Omega* = tip_mach / radius");
    m.type = type == "rotation" ? MotionType::rotation : MotionType::rotor;
    m.rotation.axis_direction = axis;
    m.rotation.axis_origin = centre;
    m.rotation.omega = sense * rotor_rate;
    if (m.type == MotionType::rotation) return m;
    auto& f = m.rotor_frame;
    f.hub = centre;
    f.shaft = axis;
    f.psi_zero = point(cfg, "motion.psi_zero");
    f.sense = sense;
    const auto prefix = cfg.get<std::string>("motion.blade_patch_prefix");
    for (int b = 1; b <= n_blades; ++b) m.blade_patches.push_back(prefix + std::to_string(b));
    auto& a = m.articulation;
    a.flap_hinge = cfg.get<double>("motion.flap_hinge");
    a.lag_hinge = cfg.get<double>("motion.lag_hinge");
    if (cfg.has("motion.blade_table")) {
      for (const char* k : {"motion.pitch_deg", "motion.flap_deg", "motion.lag_deg"})
        RMDO_CHECK(!cfg.has(k), InputError,
                   cfg.where(k) << ": give the blade angles either as harmonics or in [motion] blade_table, not both");
      const auto rows = read_numeric_csv(cfg.input_path("motion.blade_table"), 4,
                                         "[motion] blade_table: psi_deg,pitch_deg,flap_deg,lag_deg");
      for (const auto& r : rows) {
        RMDO_CHECK(r[0] >= rows.front()[0] && r[0] < rows.front()[0] + 360.0, InputError,
                   cfg.where("motion.blade_table") << ": [motion] blade_table azimuths must lie within one period ("
                                                   << r[0] << ")");
        for (auto* angle : {&a.pitch, &a.flap, &a.lag}) angle->table_psi.push_back(r[0] * deg);
        a.pitch.table_value.push_back(r[1] * deg);
        a.flap.table_value.push_back(r[2] * deg);
        a.lag.table_value.push_back(r[3] * deg);
      }
    } else {
      a.pitch = harmonics(cfg, "motion.pitch_deg");
      a.flap = harmonics(cfg, "motion.flap_deg");
      a.lag = harmonics(cfg, "motion.lag_deg");
    }
    auto& d = m.deformation;
    d.elasticity.stiffness = grids::deformation::parse_stiffness_model(cfg.get<std::string>("motion.stiffness"));
    d.gmres.relative_tolerance = cfg.get<double>("motion.deformation_tolerance");
    m.rigid_region.enabled = cfg.get<bool>("motion.rigid_blade_region");
    m.rigid_region.inner = cfg.get<double>("motion.rigid_blade_distance");
    return m;
  }
  if (type == "pitch-plunge") {
    m.type = MotionType::pitch_plunge;
    auto& p = m.pitch_plunge;
    p.center = centre;
    p.axis = axis;
    p.mean_angle = cfg.get<double>("motion.pitch_mean_deg") * deg;
    p.amplitude = cfg.get<double>("motion.pitch_amplitude_deg") * deg;
    // k = ω c / (2 U∞) with U∞ = M∞ a∞ and c = [reference] length (grid units): ω* = 2 k M∞ / c.
    const double mach = cfg.get<double>("freestream.mach");
    const double k = cfg.get<double>("motion.reduced_frequency");
    RMDO_CHECK(k > 0.0 && mach > 0.0, InputError,
               cfg.where("motion.reduced_frequency")
                   << ": [motion] type = 'pitch-plunge' needs reduced_frequency > 0 and [freestream] mach > 0 (got k = "
                   << k << ", M = " << mach << ")");
    p.omega = 2.0 * k * mach / cfg.get<double>("reference.length");
    p.plunge_amplitude = cfg.get<double>("motion.plunge_amplitude");
    p.plunge_phase = cfg.get<double>("motion.plunge_phase_deg") * deg;
    p.plunge_direction = point(cfg, "motion.plunge_direction");
    return m;
  }
  RMDO_CHECK(type == "table", InputError,
             cfg.where("motion.type") << ": [motion] type = '" << type
                                      << "' is not available for unsteady runs ([time] steps > 0)");
  m.type = MotionType::table;
  RMDO_CHECK(cfg.has("motion.table_file"), InputError,
             cfg.where("motion.type") << ": [motion] type = 'table' needs [motion] table_file "
                                         "(CSV: time,angle_deg,dx,dy,dz)");
  m.table.center = centre;
  m.table.axis = axis;
  for (const auto& r : read_numeric_csv(cfg.input_path("motion.table_file"), 5,
                                        "[motion] table_file: time,angle_deg,dx,dy,dz")) {
    m.table.time.push_back(r[0]);
    m.table.angle.push_back(r[1] * deg);
    m.table.translation.push_back({r[2], r[3], r[4]});
  }
  return m;
}

UnsteadyRunParams read_unsteady_run_params(const Config& cfg) {
  UnsteadyRunParams p;
  p.restart_every = static_cast<int>(cfg.get<std::int64_t>("restart.every"));
  p.vtk_every = static_cast<int>(cfg.get<std::int64_t>("output.vtk_every"));
  p.window_first = static_cast<int>(cfg.get<std::int64_t>("time.window_first"));
  p.window_last = static_cast<int>(cfg.get<std::int64_t>("time.window_last"));
  p.subiteration_history = cfg.get<bool>("time.subiteration_history");
  RMDO_CHECK(p.window_last == 0 || p.window_last >= p.window_first, InputError,
             cfg.where("time.window_last") << ": [time] window_last = " << p.window_last
                                           << " is before window_first = " << p.window_first);
  return p;
}

}  // namespace rmdo::flow
