// The loop of a solid-only run and its output.
#include "anxfsi/solid/solid_run.h"
#include "anxfsi/core/parameter_error.h"
#include "anxfsi/core/step_progress.h"
#include "anxfsi/core/table_reader.h"
#include "anxfsi/solid/dome_volume.h"
#include "anxfsi/solid/hyperelasticity.h"
#include "anxfsi/solid/wall_quantities.h"
#include <cmath>
#include <dolfinx/io/XDMFFile.h>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <stdexcept>

namespace anxfsi::solid
{
namespace
{
[[noreturn]] void reject(const std::string& name, const std::string& rule)
{
  throw std::runtime_error("solid run setting " + name + ": " + rule);
}
} // namespace

SolidAnalysis SolidAnalysis::read(config::TableReader& r)
{
  SolidAnalysis a;
  a.analysis = r.choice("analysis", a.analysis, {"dynamic", "quasi_static"});
  a.load_steps = r.integer("load_steps", a.load_steps);
  r.check(a);
  return a;
}

void SolidAnalysis::validate() const
{
  const ParameterChecks check("solid");
  check.require(analysis == "quasi_static" || analysis == "dynamic", "analysis",
                "must be \"quasi_static\" or \"dynamic\", not \"" + analysis +
                    "\"");
  check.at_least("load_steps", load_steps, 1);
}

void SolidRunSettings::validate() const
{
  solid.validate();
  SolidAnalysis::validate();
  if (analysis == "dynamic" && !(dt > 0 && t_end >= dt))
    reject("dt/t_end", "need 0 < dt <= t_end");
  if (!std::isfinite(pressure))
    reject("pressure", "must be finite");
  if (pressure_ramp_time < 0)
    reject("pressure_ramp_time", "must be >= 0");
  for (int axis : symmetry_planes)
    if (axis < 0 || axis > 2)
      reject("symmetry_planes", "axes are 0, 1 or 2");
  if (output_interval < 0)
    reject("output_interval", "must be >= 0");
}

SolidRun::SolidRun(const TaggedMesh& mesh, const SolidRunSettings& settings)
    : _mesh(mesh), _settings(settings)
{
  _settings.validate();
}

std::vector<SolidRunRecord> SolidRun::run()
{
  MPI_Comm comm = _mesh.mesh->comm();
  int rank = 0;
  MPI_Comm_rank(comm, &rank);
  const bool dynamic = _settings.analysis == "dynamic";
  SolidParameters parameters = _settings.solid;
  parameters.quasi_static = !dynamic;
  Hyperelasticity wall(_mesh, parameters);
  for (int axis : _settings.symmetry_planes)
    wall.add_symmetry_plane(axis);
  WallQuantities quantities(wall);
  const DomeVolume dome(_mesh, wall.vertex_space());

  const std::filesystem::path& out = _settings.output_directory;
  if (rank == 0)
    std::filesystem::create_directories(out);
  MPI_Barrier(comm);
  std::vector<std::shared_ptr<const dolfinx::fem::Function<double>>> fields;
  // The wall at its vertices: XDMF shows fields of the mesh's degree.
  if (_settings.write_displacement)
    fields.push_back(wall.vertex_displacement());
  if (_settings.write_velocity)
    fields.push_back(wall.vertex_velocity());
  std::unique_ptr<dolfinx::io::XDMFFile> xdmf;
  auto write_fields = [&](double t)
  {
    for (auto& f : fields)
      xdmf->write_function(*f, t);
  };
  if (_settings.output_interval > 0 && !fields.empty())
  {
    xdmf = std::make_unique<dolfinx::io::XDMFFile>(
        comm, out / "displacement.xdmf", "w");
    xdmf->write_mesh(*_mesh.mesh);
    write_fields(0.0);
  }
  std::ofstream csv;
  if (rank == 0)
  {
    csv.open(out / "history.csv");
    csv << (dynamic ? "step,time_s" : "step,load_factor")
        << ",pressure_Pa,newton_iterations,max_displacement_m,"
           "lumen_volume_m3,seconds,dome_volume_m3\n";
    // Row 0: the unloaded reference, so volume changes need no other file.
  }
  {
    const double reference_volume = quantities.lumen_volume();
    if (rank == 0)
      csv << 0 << "," << 0 << "," << 0 << "," << 0 << "," << 0 << ","
          << std::setprecision(10) << reference_volume << "," << 0 << ","
          << dome.reference_volume() << std::endl;
  }

  std::vector<SolidRunRecord> history;
  const int steps =
      dynamic ? static_cast<int>(std::lround(_settings.t_end / _settings.dt))
              : _settings.load_steps;
  StepProgress progress(steps);
  for (int n = 1; n <= steps; ++n)
  {
    SolidRunRecord record;
    record.step = n;
    progress.start(n);
    if (dynamic)
    {
      record.time = n * _settings.dt;
      const double ramp =
          _settings.pressure_ramp_time > 0
              ? std::min(1.0, record.time / _settings.pressure_ramp_time)
              : 1.0;
      record.pressure = ramp * _settings.pressure;
      wall.set_pressure(record.pressure);
      record.newton_iterations =
          wall.step(record.time - _settings.dt, _settings.dt).iterations;
    }
    else
    {
      record.time = double(n) / steps;
      record.pressure = record.time * _settings.pressure;
      wall.set_pressure(_settings.pressure);
      record.newton_iterations = wall.solve_static(record.time).iterations;
    }
    record.seconds = progress.finish();
    record.max_displacement = quantities.max_displacement();
    record.lumen_volume = quantities.lumen_volume();
    record.dome_volume = dome.volume(*wall.vertex_displacement());
    history.push_back(record);
    if (rank == 0)
      std::cout << std::setprecision(4) << progress.counter()
                << (dynamic ? "  t = " : "  load ") << record.time
                << (dynamic ? " s" : "") << "  p " << record.pressure
                << " Pa  Newton " << record.newton_iterations << "  max |u| "
                << record.max_displacement * 1e3 << " mm  ";
    // A wall without an aneurysm patch (the tube) has no dome.
    if (rank == 0 && !dome.empty())
      std::cout << "dV_dome "
                << 100 * (record.dome_volume / dome.reference_volume() - 1)
                << " %  ";
    if (rank == 0)
      std::cout << std::setprecision(3) << record.seconds << " s  "
                << progress.eta() << std::endl;
    if (rank == 0)
      csv << record.step << "," << std::setprecision(10) << record.time << ","
          << record.pressure << "," << record.newton_iterations << ","
          << record.max_displacement << "," << record.lumen_volume << ","
          << record.seconds << "," << record.dome_volume << std::endl;
    if (xdmf && (n % _settings.output_interval == 0 || n == steps))
      write_fields(record.time);
  }
  if (xdmf)
    xdmf->close();
  return history;
}
} // namespace anxfsi::solid
