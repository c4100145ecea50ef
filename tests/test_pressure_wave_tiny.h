// The coupled pressure wave (cases/pressure_wave_C.toml) on the tiny tube,
// run in-process for the stored-value tests of the coupling and of the
// wall's and the fluid's degrees.
#pragma once

#include "anxfsi/app/domain_source.h"
#include "anxfsi/app/run_case.h"
#include "anxfsi/fsi/fsi_run.h"
#include <string>
#include <vector>

namespace anxfsi::test
{
/// Runs the tiny pressure-wave tube with `overrides` (after the level, no
/// field output), writing to build/tests/<folder>_np<ranks>; the mesh is
/// cached per rank count, since the 1- and 2-rank tests may run at once.
inline std::vector<fsi::FsiStepRecord>
run_tiny_pressure_wave(std::vector<std::string> overrides,
                       const std::string& folder)
{
  int size;
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  const std::string ranks = "np" + std::to_string(size);
  overrides.insert(overrides.begin(),
                   {"mesh.level=tiny", "output.fields=[]",
                    "output.directory=\"" ANXFSI_BINARY_DIR "/tests/" + folder +
                        "_" + ranks + "\"",
                    "mesh.cache_dir=\"" ANXFSI_BINARY_DIR "/tests/mesh-cache-" +
                        ranks + "\""});
  config::Case c = config::parse_case(
      ANXFSI_SOURCE_DIR "/cases/pressure_wave_C.toml", overrides);
  Domain d = app::load_domain(MPI_COMM_WORLD, c);
  return app::run_coupled(d, c);
}
} // namespace anxfsi::test
