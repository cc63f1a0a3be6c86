#include "grids/shape/shape_case.hpp"

#include <cmath>
#include <sstream>

#include "core/errors.hpp"

namespace rmdo::grids::shape {

namespace {

Point point(const Config& cfg, const char* key) {
  const auto v = cfg.get<std::vector<double>>(key);
  return {v[0], v[1], v[2]};
}

}  // namespace

std::optional<ShapeSpec> read_shape_spec(const Config& cfg) {
  const auto type = cfg.get<std::string>("shape.type");
  if (type == "none") return std::nullopt;
  ShapeSpec s;
  s.kind = type == "ffd" ? ShapeKind::ffd : ShapeKind::section;
  s.patches = {cfg.get<std::string>("shape.patch")};
  s.section.origin = point(cfg, "shape.origin");
  s.section.span_direction = point(cfg, "shape.span_direction");
  s.section.chord_direction = point(cfg, "shape.chord_direction");
  s.section.stations = cfg.get<std::vector<double>>("shape.stations");
  s.section.n_bumps = static_cast<int>(cfg.get<std::int64_t>("shape.bumps"));
  s.section.bump_width = cfg.get<double>("shape.bump_width");
  s.section.twist = cfg.get<bool>("shape.twist");
  s.section.thickness = cfg.get<bool>("shape.thickness");
  s.section.camber = cfg.get<bool>("shape.camber");
  s.section.chord = cfg.get<bool>("shape.chord");
  s.section.sweep = cfg.get<bool>("shape.sweep");
  s.ffd.origin = point(cfg, "shape.ffd_origin");
  s.ffd.extent = point(cfg, "shape.ffd_extent");
  const auto deg = cfg.get<std::vector<double>>("shape.ffd_degree");
  for (int a = 0; a < 3; ++a) {
    RMDO_CHECK(deg[a] >= 0.0 && deg[a] == std::floor(deg[a]) && deg[a] <= 20.0, InputError,
               cfg.where("shape.ffd_degree") << ": [shape] ffd_degree must hold integers in [0, 20], got " << deg[a]);
    s.ffd.degree[a] = static_cast<int>(deg[a]);
  }
  const auto comp = cfg.get<std::string>("shape.ffd_components");
  s.ffd.components = {comp.find('x') != std::string::npos, comp.find('y') != std::string::npos,
                      comp.find('z') != std::string::npos};
  return s;
}

std::vector<int> requested_shape_variables(const Config& cfg, const ShapeParameterisation& shape) {
  const auto list = cfg.get<std::string>("shape.variables");
  std::vector<int> out;
  if (list == "all") {
    for (int v = 0; v < shape.n_variables(); ++v) out.push_back(v);
    return out;
  }
  std::stringstream in(list);
  std::string name;
  while (std::getline(in, name, ',')) {
    const auto b = name.find_first_not_of(" \t"), e = name.find_last_not_of(" \t");
    if (b == std::string::npos) continue;
    name = name.substr(b, e - b + 1);
    try {
      out.push_back(shape.index_of(name));
    } catch (const InputError& err) {
      RMDO_THROW(InputError, cfg.where("shape.variables") << ": " << err.what());
    }
  }
  RMDO_CHECK(!out.empty(), InputError, cfg.where("shape.variables") << ": [shape] variables names no variable");
  return out;
}

}  // namespace rmdo::grids::shape
