// `anxfsi study --emit slurm`: one batch script per case and a script that
// submits the ones not complete yet.
#pragma once

#include "anxfsi/study/study_file.h"
#include <filesystem>
#include <vector>

namespace anxfsi::study
{
/// Write <study output>/slurm/<case>.sbatch for every case and
/// <study output>/slurm/submit_all.sh, and create the case folders (Slurm
/// writes each job's log there).
/// @param[in] anxfsi the anxfsi executable the jobs run
/// @return the paths written, the submit script last
std::vector<std::filesystem::path>
write_slurm_scripts(const Study& study, const std::filesystem::path& anxfsi);
} // namespace anxfsi::study
