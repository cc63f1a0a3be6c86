#include "flow/unsteady/unsteady_driver.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <utility>
#include <sstream>

#include "core/atomic_file.hpp"
#include "core/errors.hpp"
#include "core/hdf5_file.hpp"
#include "core/history_csv.hpp"
#include "core/line_plot.hpp"
#include "core/progress_table.hpp"
#include "core/resources.hpp"
#include "flow/flow_outputs.hpp"
#include "flow/rotor_coefficients.hpp"
#include "grids/node_field_io.hpp"

namespace rmdo::flow {

namespace fs = std::filesystem;

void WindowAverages::add(int step, const std::map<std::string, double>& coefficients) {
  if (!contains(step)) return;
  ++n_steps;
  for (const auto& [name, value] : coefficients) sums[name] += value;
}

std::map<std::string, double> WindowAverages::averages() const {
  std::map<std::string, double> a;
  if (n_steps == 0) return a;
  for (const auto& [name, sum] : sums) a[name] = sum / n_steps;
  return a;
}

std::map<std::string, double> step_coefficients(const ForceResult& f) {
  return {{"CL", f.cl}, {"CD", f.cd}, {"CY", f.cy}, {"CM", f.cmy}, {"CMX", f.cmx}, {"CMZ", f.cmz}};
}

UnsteadyDriver::UnsteadyDriver(const FlowCase& flow_case, const Communicator& comm)
    : case_(flow_case), comm_(comm), grid_(distribute_flow_grid(flow_case, comm)) {
  setup();
}

UnsteadyDriver::UnsteadyDriver(const FlowCase& flow_case, DistributedFlowGrid grid, const Communicator& comm)
    : case_(flow_case), comm_(comm), grid_(std::move(grid)) {
  setup();
}

UnsteadyDriver::~UnsteadyDriver() = default;

void UnsteadyDriver::setup() {
  const MotionSpec& m = case_.motion_spec;
  DualTimeParams tp = case_.time;
  const auto& reference = grid_.dm.local.coords;
  switch (m.type) {
    case MotionType::none: break;
    case MotionType::coupled: tp.moving_grid = true; break;
    case MotionType::rotation: motion_ = rigid_grid_motion(m.rotation, reference); break;
    case MotionType::pitch_plunge: motion_ = pitch_plunge_grid_motion(m.pitch_plunge, reference); break;
    case MotionType::table: motion_ = rigid_history_grid_motion(m.table, reference); break;
    case MotionType::rotor: {
      rotor_ = std::make_unique<grids::deformation::RotorGridMotion>(comm_, grid_.dm, m.rotor_frame, m.blade_patches,
                                                                      std::vector<double>{}, m.deformation,
                                                                      m.rigid_region);
      const double omega = std::abs(m.rotation.omega);  // the sense is the frame's
      motion_ = [rotor = rotor_.get(), articulation = m.articulation, omega](double t,
                                                                              std::vector<grids::Point>& coords) {
        const auto report = rotor->coordinates(omega * t, articulation, coords);
        RMDO_CHECK(report.converged, AnalysisError,
                   "rotor grid motion: the elasticity solve at t* = "
                       << t << " did not converge (relative residual " << report.relative_residual() << " after "
                       << report.iterations << " GMRES iterations)");
      };
      break;
    }
  }
  solver_ = std::make_unique<DualTimeSolver>(grid_.geometry, grid_.dm.local, case_.residual, case_.solver, case_.forces,
                                             comm_, tp, motion_, ParallelContext{&comm_, &grid_.dm});
}

const StepRecord& UnsteadyDriver::advance() {
  last_ = solver_->step();
  return last_;
}

const StepRecord& UnsteadyDriver::advance(const std::vector<grids::Point>& new_coords) {
  last_ = solver_->step(new_coords);
  return last_;
}

const std::vector<double>& UnsteadyDriver::state() const { return std::as_const(*solver_).state(); }
std::vector<double>& UnsteadyDriver::state() { return solver_->state(); }
int UnsteadyDriver::step() const { return solver_->steps_done(); }
double UnsteadyDriver::time() const { return solver_->time(); }
double UnsteadyDriver::time_step() const { return solver_->params().time_step; }
const std::vector<grids::Point>& UnsteadyDriver::coordinates() const { return solver_->coordinates(); }
const grids::Mesh& UnsteadyDriver::current_mesh() const { return solver_->current_mesh(); }

namespace {

constexpr const char* time_group = "/time";
constexpr const char* solver_group = "/solver";
constexpr const char* window_group = "/window";

std::vector<double> flatten(const std::vector<grids::Point>& x) {
  std::vector<double> v(3 * x.size());
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int d = 0; d < 3; ++d) v[3 * i + static_cast<std::size_t>(d)] = x[i][d];
  return v;
}

std::vector<grids::Point> unflatten(const std::vector<double>& v) {
  std::vector<grids::Point> x(v.size() / 3);
  for (std::size_t i = 0; i < x.size(); ++i)
    for (int d = 0; d < 3; ++d) x[i][d] = v[3 * i + static_cast<std::size_t>(d)];
  return x;
}

}  // namespace

void UnsteadyDriver::write_restart(const fs::path& path, const std::string& case_hash,
                                   const WindowAverages& window) const {
  const TimeLevels l = solver_->time_levels();
  auto file = Hdf5File::create(comm_, path, {unsteady_restart_format, unsteady_restart_version, case_hash});
  for (int k = 0; k < l.n_levels; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const std::string s = std::to_string(k);
    grids::write_node_field(file, grid_.dm, "conservative_" + s, l.q[kk], n_eq);
    grids::write_node_field(file, grid_.dm, "dual_volume_" + s, l.v[kk], 1);
    grids::write_node_field(file, grid_.dm, "coordinates_" + s, flatten(l.x[kk]), 3);
  }
  file.create_group(time_group);
  file.write_attribute(time_group, "step", static_cast<std::int64_t>(l.step));
  file.write_attribute(time_group, "time", l.time);
  file.write_attribute(time_group, "levels", static_cast<std::int64_t>(l.n_levels));
  file.write_attribute(time_group, "time_step", solver_->params().time_step);
  file.write_attribute(time_group, "scheme", std::string(time_scheme_name(solver_->params().scheme)));
  file.create_group(solver_group);
  file.write_attribute(solver_group, "iteration", static_cast<std::int64_t>(l.progress.iteration));
  file.write_attribute(solver_group, "r0", l.progress.r0);
  file.write_attribute(solver_group, "cfl", l.progress.cfl);
  file.write_attribute(solver_group, "last_residual", l.progress.last_residual);
  file.write_attribute(solver_group, "newton", static_cast<std::int64_t>(l.progress.newton ? 1 : 0));
  file.create_group(window_group);
  file.write_attribute(window_group, "first", static_cast<std::int64_t>(window.first));
  file.write_attribute(window_group, "last", static_cast<std::int64_t>(window.last));
  file.write_attribute(window_group, "n_steps", static_cast<std::int64_t>(window.n_steps));
  std::string names;
  for (const auto& [name, sum] : window.sums) {
    names += (names.empty() ? "" : ",") + name;
    file.write_attribute(window_group, "sum_" + name, sum);
  }
  file.write_attribute(window_group, "names", names);
  file.commit();
}

WindowAverages UnsteadyDriver::read_restart(const fs::path& path) {
  StampCheck check;
  check.check_case_hash = false;  // continuing with changed settings (more steps) is legitimate
  auto file = Hdf5File::open_read(comm_, path, {unsteady_restart_format, unsteady_restart_version, ""}, check);
  TimeLevels l;
  l.step = static_cast<int>(file.read_int_attribute(time_group, "step"));
  l.time = file.read_double_attribute(time_group, "time");
  l.n_levels = static_cast<int>(file.read_int_attribute(time_group, "levels"));
  const double dt = file.read_double_attribute(time_group, "time_step");
  RMDO_CHECK(dt == solver_->params().time_step, InputError,
             path.string() << ": the restart was written with dt* = " << dt << ", the case has dt* = "
                           << solver_->params().time_step << " (the BDF levels need the same step)");
  RMDO_CHECK(l.n_levels >= 1 && l.n_levels <= 3, IoError,
             path.string() << ": /time levels = " << l.n_levels << ", expected 1 to 3");
  for (int k = 0; k < l.n_levels; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    const std::string s = std::to_string(k);
    l.q[kk] = grids::read_node_field(file, grid_.dm, "conservative_" + s, n_eq);
    l.v[kk] = grids::read_node_field(file, grid_.dm, "dual_volume_" + s, 1);
    l.x[kk] = unflatten(grids::read_node_field(file, grid_.dm, "coordinates_" + s, 3));
  }
  l.progress.iteration = static_cast<int>(file.read_int_attribute(solver_group, "iteration"));
  l.progress.r0 = file.read_double_attribute(solver_group, "r0");
  l.progress.cfl = file.read_double_attribute(solver_group, "cfl");
  l.progress.last_residual = file.read_double_attribute(solver_group, "last_residual");
  l.progress.newton = file.read_int_attribute(solver_group, "newton") != 0;
  WindowAverages w;
  w.first = static_cast<int>(file.read_int_attribute(window_group, "first"));
  w.last = static_cast<int>(file.read_int_attribute(window_group, "last"));
  w.n_steps = static_cast<int>(file.read_int_attribute(window_group, "n_steps"));
  std::stringstream names(file.read_string_attribute(window_group, "names"));
  for (std::string name; std::getline(names, name, ',');)
    if (!name.empty()) w.sums[name] = file.read_double_attribute(window_group, "sum_" + name);
  file.commit();
  solver_->set_time_levels(l);
  last_ = {};
  last_.step = l.step;
  last_.time = l.time;
  return w;
}

// ---------------------------------------------------------------------------------------------

namespace {

double log10_or_floor(double v) { return v > 0.0 ? std::log10(v) : -99.0; }

/// The motion column of the progress table and history: azimuth for rotating grids, pitch
/// angle for rigid pitching ones (none for a fixed or coupled grid).
struct MotionColumn {
  std::string name;
  std::function<double(double)> value;  // of t*
};

MotionColumn motion_column(const MotionSpec& m) {
  constexpr double deg = 180.0 / std::numbers::pi;
  switch (m.type) {
    case MotionType::rotation:
    case MotionType::rotor: {
      const double omega = std::abs(m.rotation.omega);
      return {"Psi[deg]", [omega](double t) { return std::fmod(omega * t * deg, 360.0); }};
    }
    case MotionType::pitch_plunge:
      return {"Pitch[deg]", [p = m.pitch_plunge](double t) { return pitch_plunge_pose(p, t).angle * deg; }};
    case MotionType::table:
      return {"Pitch[deg]", [h = m.table](double t) { return rigid_history_pose(h, t).angle * deg; }};
    default: return {};
  }
}

/// fields/step_NNNNNN/ snapshots and the fields.pvd series that lists them.
class VtkSeries {
 public:
  VtkSeries(fs::path dir, const Communicator& comm) : dir_(std::move(dir)), comm_(comm) {}
  void write(const UnsteadyDriver& d) {
    char name[32];
    std::snprintf(name, sizeof name, "step_%06d", d.step());
    const fs::path sub = dir_ / "fields" / name;
    if (comm_.is_root()) fs::create_directories(sub);
    comm_.barrier();
    const auto& rp = d.flow_case().residual;
    const fs::path file = write_volume_fields(sub, d.current_mesh(), d.state(), rp.gas, rp.freestream, comm_);
    entries_.emplace_back(d.time(), fs::relative(file, dir_).generic_string());
    if (!comm_.is_root()) return;
    std::ostringstream os;
    os.precision(17);
    os << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const auto& [t, f] : entries_) os << "    <DataSet timestep=\"" << t << "\" file=\"" << f << "\"/>\n";
    os << "  </Collection>\n</VTKFile>\n";
    write_file_atomic(dir_ / "fields.pvd", os.str());
  }

 private:
  fs::path dir_;
  const Communicator& comm_;
  std::vector<std::pair<double, std::string>> entries_;
};

/// Lift and moment loops of a rigidly pitching grid over the averaging window: loops.csv
/// (step, t*, α = free-stream α + pitch, CL, CD, CM) and lift_loop.png / moment_loop.png (CL
/// and CM against α, one closed curve per cycle). Rank 0 only.
struct LoopRecorder {
  std::vector<std::array<double, 6>> rows;
  void write(const fs::path& dir) const {
    if (rows.empty()) return;
    std::ostringstream os;
    os.precision(17);
    os << "step,time,alpha_deg,CL,CD,CM\n";
    for (const auto& r : rows) os << r[0] << "," << r[1] << "," << r[2] << "," << r[3] << "," << r[4] << "," << r[5] << "\n";
    write_file_atomic(dir / "loops.csv", os.str());
    PlotSeries lift, moment;
    for (const auto& r : rows) {
      lift.x.push_back(r[2]);
      lift.y.push_back(r[3]);
      moment.x.push_back(r[2]);
      moment.y.push_back(r[5]);
    }
    line_plot({lift}).write(dir / "lift_loop.png");
    line_plot({moment}).write(dir / "moment_loop.png");
  }
};

}  // namespace

std::string run_unsteady(UnsteadyDriver& d, const UnsteadyRunOptions& o, RunSummary& summary) {
  const Communicator& comm = d.comm();
  const FlowCase& c = d.flow_case();
  const UnsteadyRunParams& up = c.unsteady_run;
  const WallClock clock;
  const auto print = [&](const std::string& line) {
    if (comm.is_root() && o.print) o.print(line);
  };
  const MotionColumn mc = motion_column(c.motion_spec);
  std::vector<ProgressColumn> columns = {{"Step", 6, "d"}, {"Time", 12, ".5g"}};
  if (!mc.name.empty()) columns.push_back({mc.name, 10, ".4f"});
  for (const ProgressColumn& col : std::vector<ProgressColumn>{{"Sub", 5, "d"},
                                                                {"log10(R*_1)", 12, ".4f"},
                                                                {"log10(R*_n)", 12, ".4f"},
                                                                {"Drop", 7, ".3f"},
                                                                {"CL", 12, ".6f"},
                                                                {"CD", 12, ".6f"},
                                                                {"CM", 12, ".6f"}})
    columns.push_back(col);
  // A rotor case ([rotor] tip_mach) also reports its rotor coefficients every step (Eqs. R.2–R.6).
  if (c.rotor)
    for (const char* name : {"CT", "CQ", "FM", "CMX", "CMY"}) columns.push_back({name, 12, ".6g"});
  columns.push_back({"Wall[s]", 9, ".2f"});
  ProgressTable table(columns);
  // Rank 0 writes the histories; other ranks write (identical, all-reduced) rows to scratch
  // files of their own, removed at the end.
  const auto scratch = [&](const std::string& name) {
    return comm.is_root() ? o.output_dir / (name + ".csv")
                          : o.output_dir / ("." + name + ".rank" + std::to_string(comm.rank()) + ".csv");
  };
  HistoryCsv history(scratch("history"), table.names());
  std::unique_ptr<HistoryCsv> sub_history;
  if (up.subiteration_history) {
    sub_history = std::make_unique<HistoryCsv>(
        scratch("subiterations"),
        std::vector<std::string>{"Step", "SubIt", "log10(R*)", "CL", "CD", "CM", "CFL", "Wall[s]"});
    d.solver().set_subiteration_observer([&](int step, int it, const IterationRecord& r) {
      sub_history->append({static_cast<double>(step), static_cast<double>(it), log10_or_floor(r.residual_l2),
                           r.forces.cl, r.forces.cd, r.forces.cmy, r.cfl, clock.seconds()});
    });
  }
  WindowAverages window;
  window.first = std::max(1, up.window_first);
  window.last = up.window_last;
  if (!o.restart_read.empty()) {
    window = d.read_restart(o.restart_read);
    window.first = std::max(1, up.window_first);  // the case may move the window; the sums stay
    window.last = up.window_last;
    std::ostringstream os;
    os << "continuing from " << o.restart_read.string() << " at step " << d.step() << ", t* = " << d.time();
    print(os.str());
  }
  {
    std::ostringstream os;
    os << "unsteady: steps " << d.step() + 1 << ".." << c.time_steps << " of dt* = " << d.time_step() << " ("
       << time_scheme_name(c.time.scheme) << ", t* = t a_inf / L_grid), motion "
       << motion_type_name(c.motion_spec.type);
    print(os.str());
  }
  VtkSeries vtk(o.output_dir, comm);
  const bool pitching = c.motion_spec.type == MotionType::pitch_plunge || c.motion_spec.type == MotionType::table;
  LoopRecorder loops;
  const fs::path restart_path = o.output_dir / "restart.h5";
  std::string failure;
  bool restart_written = false;
  summary.status = RunStatus::converged;  // a fixed number of steps, all run
  summary.time_steps = d.step();
  try {
    while (d.step() < c.time_steps) {
      const StepRecord& r = d.advance();
      summary.time_steps = r.step;
      summary.iterations += r.subiterations;
      summary.residual.initial = r.residual_first;
      summary.residual.final = r.residual_last;
      auto coefficients = step_coefficients(r.forces);
      std::optional<RotorCoefficients> rotor;
      if (c.rotor) {
        rotor = rotor_coefficients(r.forces, c.forces, *c.rotor);
        // The rotor's C_mx, C_my (hub axes, rotor scale) replace the body-axes moments of the same name.
        for (const auto& [name, value] : rotor_summary_forces(*rotor)) coefficients[name] = value;
      }
      summary.forces = coefficients;
      window.add(r.step, coefficients);
      if (pitching && window.contains(r.step))
        loops.rows.push_back({static_cast<double>(r.step), r.time, c.residual.freestream.alpha_deg + mc.value(r.time),
                              r.forces.cl, r.forces.cd, r.forces.cmy});
      std::vector<double> row = {static_cast<double>(r.step), r.time};
      if (mc.value) row.push_back(mc.value(r.time));
      for (double v : {static_cast<double>(r.subiterations), log10_or_floor(r.residual_first),
                       log10_or_floor(r.residual_last), r.orders_dropped, r.forces.cl, r.forces.cd, r.forces.cmy})
        row.push_back(v);
      if (rotor)
        for (double v : {rotor->ct, rotor->cq, rotor->fm, rotor->cmx, rotor->cmy}) row.push_back(v);
      row.push_back(clock.seconds());
      for (const auto& line : table.next(row)) print(line);
      history.append(row);
      if (o.on_step) o.on_step(r);
      if (!std::isfinite(r.residual_last)) {
        summary.status = RunStatus::diverged;
        failure = "non-finite residual at step " + std::to_string(r.step);
        break;
      }
      if (o.vtk && up.vtk_every > 0 && r.step % up.vtk_every == 0) vtk.write(d);
      if (o.write_restart && up.restart_every > 0 && r.step % up.restart_every == 0 && r.step < c.time_steps) {
        d.write_restart(restart_path, o.case_hash, window);
        restart_written = true;
      }
    }
  } catch (const AnalysisError& e) {
    summary.status = RunStatus::diverged;
    failure = e.what();
  }
  if (summary.status != RunStatus::diverged) {
    if (o.write_restart) d.write_restart(restart_path, o.case_hash, window);
    if (o.vtk && (up.vtk_every == 0 || d.step() % up.vtk_every != 0)) vtk.write(d);
    if (comm.is_root()) loops.write(o.output_dir);
    summary.window.first = window.first;
    summary.window.last = window.last == 0 ? d.step() : std::min(window.last, d.step());
    summary.window.steps = window.n_steps;
    summary.window.averages = window.averages();
  } else {
    summary.forces.clear();
    if (restart_written) failure += "; the last good restart (" + restart_path.string() + ") is kept";
  }
  history.close();
  if (sub_history) sub_history->close();
  d.solver().set_subiteration_observer({});
  if (!comm.is_root()) {
    fs::remove(history.path());
    if (sub_history) fs::remove(sub_history->path());
  }
  return failure;
}

}  // namespace rmdo::flow
