// `anxfsi study --emit slurm`: one batch script per case, a report job and
// a script that submits the cases not complete yet, then the report.
#pragma once

#include "anxfsi/study/study_file.h"
#include <filesystem>
#include <vector>

namespace anxfsi::study
{
/// Write <study output>/slurm/<case>.sbatch for every case,
/// <study output>/slurm/report.sbatch (postprocess/report.py into
/// <study output>/report) when `report_script` exists, and
/// <study output>/slurm/submit_all.sh, and create the case folders (Slurm
/// writes each job's log there). A case job continues from the newest
/// checkpoint in its folder when there is one, so a job cut by its time
/// limit and submitted again finishes the run. It asks Slurm for SIGUSR1
/// 300 s before its limit (#SBATCH --signal=B:USR1@300) and passes it on to
/// the run, which stops after its step with a checkpoint (exit code 8).
/// @param[in] anxfsi the anxfsi executable the jobs run
/// @param[in] report_script postprocess/report.py of this build
/// @return the paths written: the case scripts in study order, the report
/// job's script if written, the submit script last
/// @throws InputError for a case named "slurm" or "report" (the folders of
/// the scripts and of the report)
std::vector<std::filesystem::path>
write_slurm_scripts(const Study& study, const std::filesystem::path& anxfsi,
                    const std::filesystem::path& report_script);
} // namespace anxfsi::study
