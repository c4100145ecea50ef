// FlowQoiRecorder: WSS statistics and line probes.
#include "anxfsi/fluid/flow_qoi_recorder.h"
#include "anxfsi/fluid/point_probe.h"
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace anxfsi::fluid
{
void FlowQoiSettings::validate() const
{
  if (!(qoi_end > qoi_begin))
    throw std::runtime_error("QoI settings: qoi_end must exceed qoi_begin");
  if (probe_points < 2)
    throw std::runtime_error("QoI settings: probe_points must be >= 2");
}

FlowQoiRecorder::FlowQoiRecorder(const NavierStokes& fluid,
                                 const FlowQoiSettings& settings,
                                 const std::filesystem::path& folder,
                                 std::optional<double> resume_after)
    : _fluid(fluid), _settings(settings), _folder(folder)
{
  _settings.validate();
  if (!_settings.write_wss)
    return;
  _wss =
      std::make_shared<NavierStokes::Function>(fluid.vertex_velocity_space());
  _wss->name = "WSS";
  _wss_systole =
      std::make_shared<NavierStokes::Function>(fluid.vertex_velocity_space());
  _wss_systole->name = "WSS_systole";
  _statistics = std::make_unique<WallShearStressStatistics>(
      fluid.vertex_velocity_space(), fluid.pressure_space(),
      _settings.qoi_begin, _settings.qoi_end);
  const auto& mesh = *fluid.domain().mesh;
  _wall = std::make_unique<output::FieldSeries>(
      mesh.comm(), folder / "wall.xdmf", mesh, resume_after,
      std::vector<std::string>{"TAWSS", "OSI",
                               "RRT"}, // finish() writes them anew
      std::vector{_settings.aneurysm_region});
}

void FlowQoiRecorder::record(double t, double dt, bool snapshot)
{
  const auto& s = _settings;
  auto near = [&](double target) { return std::abs(t - target) < 0.5 * dt; };
  const bool in_window = t > s.qoi_begin && t - dt < s.qoi_end;
  snapshot = snapshot && s.wss_snapshots;
  if (_wall && (in_window || near(s.systole) || snapshot))
  {
    _fluid.compute_wall_shear_stress(*_wss);
    _statistics->accumulate(*_wss, t, dt);
    if (near(s.systole))
    {
      std::span<const PetscScalar> from = _wss->x()->array();
      std::copy(from.begin(), from.end(),
                _wss_systole->x()->mutable_array().begin());
      _wall->write(*_wss_systole, t);
    }
    if (snapshot)
      _wall->write(*_wss, t);
    _wall->flush();
  }
  for (double tp : s.probe_times)
    if (near(tp))
      write_probe(tp);
}

void FlowQoiRecorder::finish()
{
  if (_wall && _statistics->accumulated_time() > 0)
  {
    _wall->write(*_statistics->tawss(), _settings.qoi_end);
    _wall->write(*_statistics->osi(), _settings.qoi_end);
    _wall->write(*_statistics->rrt(), _settings.qoi_end);
  }
  if (_wall)
    _wall->close();
}

void FlowQoiRecorder::write_checkpoint(checkpoint::Writer& out,
                                       const std::string& prefix) const
{
  if (_statistics)
    _statistics->write_checkpoint(out, prefix);
}

void FlowQoiRecorder::read_checkpoint(const checkpoint::Reader& in,
                                      const std::string& prefix)
{
  if (_statistics)
    _statistics->read_checkpoint(in, prefix);
}

void FlowQoiRecorder::write_probe(double t) const
{
  const auto& s = _settings;
  std::vector<std::array<double, 3>> points;
  for (int i = 0; i < s.probe_points; ++i)
  {
    const double f = double(i) / (s.probe_points - 1);
    points.push_back(
        {s.probe_start[0] + f * (s.probe_end[0] - s.probe_start[0]),
         s.probe_start[1] + f * (s.probe_end[1] - s.probe_start[1]),
         s.probe_start[2] + f * (s.probe_end[2] - s.probe_start[2])});
  }
  // Located now: in an ALE run the cells have moved since the last probe.
  PointProbe probe(_fluid.domain().mesh, points);
  const std::vector<double> v = probe.evaluate(*_fluid.velocity());
  int rank = 0;
  MPI_Comm_rank(_fluid.domain().mesh->comm(), &rank);
  if (rank != 0)
    return;
  std::ostringstream name;
  name << "probe_t" << std::fixed << std::setprecision(3) << t << ".csv";
  std::ofstream out(_folder / name.str());
  out << "x,y,z,v_x,v_y,v_z\n" << std::setprecision(10);
  for (std::size_t i = 0; i < points.size(); ++i)
    out << points[i][0] << ',' << points[i][1] << ',' << points[i][2] << ','
        << v[3 * i] << ',' << v[3 * i + 1] << ',' << v[3 * i + 2] << '\n';
}
} // namespace anxfsi::fluid
