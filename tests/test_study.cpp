// ctest-libs: anxfsi_study
// Study files and the study runner: a grid expands into every combination
// with the overrides in order, bad study files fail at FILE:LINE:COL, the
// runner keeps `parallel` processes busy, reports exit codes, skips complete
// cases and reruns stale ones, Slurm scripts carry the case's command and
// continue from checkpoints, and -o moves the study.
// (tests/cli/study.sh runs real `anxfsi run` cases through `anxfsi study`.)
#include "anxfsi/app/run_case.h"
#include "anxfsi/core/errors.h"
#include "anxfsi/core/step_progress.h"
#include "anxfsi/core/table_reader.h"
#include "anxfsi/study/slurm_scripts.h"
#include "anxfsi/study/study_file.h"
#include "anxfsi/study/study_runner.h"
#include <algorithm>
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

using namespace anxfsi;
using namespace anxfsi::study;
namespace fs = std::filesystem;

namespace
{
const fs::path cases = fs::path(ANXFSI_SOURCE_DIR) / "cases";

/// A study file in a fresh folder (the study's output goes there too).
fs::path write_study(const std::string& name, const std::string& text)
{
  const fs::path dir = fs::path(ANXFSI_BINARY_DIR) / "tests" / "study" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "study.toml")
      << "[study]\noutput = \"" << (dir / "out").string() << "\"\n"
      << text;
  return dir / "study.toml";
}

std::string read(const fs::path& p)
{
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string error_of(const fs::path& study)
{
  try
  {
    read_study(study);
  }
  catch (const config::ConfigError& e)
  {
    return e.what();
  }
  return "(no error)";
}
} // namespace

TEST(StudyFile, GridExpandsEveryCombinationInOrder)
{
  const fs::path f =
      write_study("grid", "ranks = 2\nset = [\"time.t_end=0.1\"]\n"
                          "[[grid]]\nfiles = [\"" +
                              (cases / "R2.toml").string() + "\", \"" +
                              (cases / "R3.toml").string() +
                              "\"]\n"
                              "[grid.vary]\n"
                              "\"solid.youngs_modulus.aneurysm\""
                              " = [0.35e6, 1.38e6]\n"
                              "mesh.level = [\"coarse\", "
                              "\"medium\", \"fine\"]\n");
  const Study s = read_study(f, {"time.dt=0.01"});
  ASSERT_EQ(s.cases.size(), 12u);
  EXPECT_EQ(s.cases[0].name, "R2_aneurysm-350000_level-coarse");
  EXPECT_EQ(s.cases[1].name, "R2_aneurysm-350000_level-medium");
  EXPECT_EQ(s.cases[3].name, "R2_aneurysm-1380000_level-coarse");
  EXPECT_EQ(s.cases[6].name, "R3_aneurysm-350000_level-coarse");
  // Study-wide overrides first, then --set, then the grid's values.
  const std::vector<std::string> want{"time.t_end=0.1", "time.dt=0.01",
                                      "solid.youngs_modulus.aneurysm=350000",
                                      "mesh.level=\"medium\""};
  EXPECT_EQ(s.cases[1].overrides, want);
  EXPECT_EQ(s.cases[1].ranks, 2);
  EXPECT_EQ(s.cases[1].steps(), 10);
  EXPECT_EQ(s.cases[1].output, s.output / s.cases[1].name);
  // The effective configuration has the overrides applied.
  EXPECT_NE(s.cases[1].effective_toml.find("aneurysm = 350000"),
            std::string::npos)
      << s.cases[1].effective_toml;
  EXPECT_NE(s.cases[1].effective_toml.find("level = 'medium'"),
            std::string::npos);
}

TEST(StudyFile, CasesTakeNamesRanksAndOverrides)
{
  const fs::path f = write_study(
      "list", "[[case]]\nfile = \"" + (cases / "R2_rigid.toml").string() +
                  "\"\n[[case]]\nfile = \"" +
                  (cases / "R2_rigid.toml").string() +
                  "\"\nname = \"short\"\nranks = 3\nset = "
                  "[\"time.t_end=0.02\"]\n"
                  "[slurm]\npartition = \"cpu\"\ntime = \"02:00:00\"\n");
  const Study s = read_study(f);
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[0].name, "R2_rigid");
  EXPECT_EQ(s.cases[0].steps(), 360);
  EXPECT_EQ(s.cases[1].name, "short");
  EXPECT_EQ(s.cases[1].ranks, 3);
  EXPECT_EQ(s.cases[1].steps(), 4);
  EXPECT_EQ(s.slurm.partition, "cpu");
  const std::vector<std::string> mpirun = launcher_command(s, s.cases[1]);
  ASSERT_GE(mpirun.size(), 3u);
  EXPECT_EQ(mpirun.front(), "mpirun");
  EXPECT_EQ(mpirun.back(), "3");
  EXPECT_TRUE(launcher_command(s, s.cases[0]).empty()); // 1 rank: no mpirun
}

TEST(StudyFile, BadInputNamesFileLineAndKey)
{
  const std::string r2 = (cases / "R2_rigid.toml").string();
  auto study = [&](const std::string& name, const std::string& text)
  { return error_of(write_study(name, text)); };

  EXPECT_NE(study("unknown", "paralel = 2\n[[case]]\nfile = \"" + r2 + "\"\n")
                .find("study.toml:3:1: study.paralel: unknown key"),
            std::string::npos);
  EXPECT_NE(
      study("type", "parallel = \"two\"\n[[case]]\nfile = \"" + r2 + "\"\n")
          .find("study.toml:3:12: study.parallel: expected an integer"),
      std::string::npos);
  EXPECT_NE(study("ranks", "[[case]]\nfile = \"" + r2 + "\"\nranks = 0\n")
                .find("study.toml:5:9: case[0].ranks: must be >= 1"),
            std::string::npos);
  EXPECT_NE(study("missing", "[[case]]\nfile = \"nowhere.toml\"\n")
                .find("study.toml:4:8: case[0].file: case file"),
            std::string::npos);
  EXPECT_NE(study("twice", "[[case]]\nfile = \"" + r2 +
                               "\"\n[[case]]\nfile = \"" + r2 + "\"\n")
                .find("case[1].file: case name \"R2_rigid\" is used twice"),
            std::string::npos);
  EXPECT_NE(study("vary", "[[grid]]\nfiles = [\"" + r2 +
                              "\"]\n[grid.vary]\n\"time.dt\" = 0.1\n")
                .find("study.toml:6:13: time.dt: expected a non-empty array"),
            std::string::npos);
  // A bad override fails in the case's own terms, naming the study entry.
  const std::string bad = study("override", "[[case]]\nfile = \"" + r2 +
                                                "\"\nset = [\"time.dt=-1\"]\n");
  EXPECT_NE(bad.find("time.dt: must be > 0"), std::string::npos) << bad;
  EXPECT_NE(bad.find("study entry"), std::string::npos) << bad;
  EXPECT_NE(study("empty", "name = \"x\"\n").find("names no case"),
            std::string::npos);
}

/// The runner on stand-in commands (sh): each "case" records when it ran,
/// writes the files a run writes and exits with the code in its name.
TEST(StudyRunner, ParallelExitCodesAndResume)
{
  const fs::path f = write_study(
      "runner", "[[grid]]\nfiles = [\"" + (cases / "R2_rigid.toml").string() +
                    "\"]\n[grid.vary]\n\"time.t_end\" = [0.01, 0.02, 0.03, "
                    "0.04]\n");
  Study s = read_study(f);
  ASSERT_EQ(s.cases.size(), 4u);
  const fs::path timeline = f.parent_path() / "timeline.txt";
  auto command = [&](const StudyCase& c)
  {
    const int code = c.name.find("0.03") != std::string::npos ? 3 : 0;
    std::ostringstream sh;
    sh << "echo start $(date +%s.%N) >> " << timeline << "; sleep 0.4; "
       << "cat > effective_case.toml <<'EOF'\n"
       << c.effective_toml << "EOF\n"
       << "printf 't,Q_in\\n0.01,1\\n' > time_series.csv; echo end $(date "
          "+%s.%N) >> "
       << timeline << "; ";
    if (code == 0)
      sh << "touch " << app::completion_marker << "; exit 0";
    else
      sh << "echo 'anxfsi: error: stand-in failure'; exit " << code;
    const std::string dir = c.output.string();
    return std::vector<std::string>{"/bin/sh", "-c",
                                    "cd '" + dir + "' && " + sh.str()};
  };
  RunnerOptions options;
  options.parallel = 2;
  options.progress_interval = 0.1;
  options.command = command;
  std::ostringstream log;
  std::vector<CaseOutcome> o = run_study(s, options, log);
  using Status = CaseOutcome::Status;
  ASSERT_EQ(o.size(), 4u);
  EXPECT_EQ(o[0].status, Status::succeeded);
  EXPECT_EQ(o[2].status, Status::failed);
  EXPECT_EQ(o[2].exit_code, 3);
  EXPECT_EQ(o[2].message, "anxfsi: error: stand-in failure");
  EXPECT_EQ(o[3].exit_code, 0);
  EXPECT_NE(log.str().find("ETA"), std::string::npos) << log.str();

  // At most, and at some point exactly, two ran at the same time.
  std::ifstream in(timeline);
  std::vector<std::pair<double, int>> events;
  std::string what;
  double t;
  while (in >> what >> t)
    events.emplace_back(t, what == "start" ? 1 : -1);
  ASSERT_EQ(events.size(), 8u);
  std::sort(events.begin(), events.end());
  int now = 0, most = 0;
  for (auto& [time, delta] : events)
    most = std::max(most, now += delta);
  EXPECT_EQ(most, 2);

  std::ostringstream summary;
  print_summary(summary, s, o, 1.0);
  EXPECT_NE(summary.str().find("3 succeeded, 0 skipped (complete), 1 failed"),
            std::string::npos)
      << summary.str();

  // Resume: complete cases are skipped, the failed one reruns; a case whose
  // configuration changed since it completed is stale and reruns too.
  EXPECT_EQ(case_state(s.cases[0]), CaseState::complete);
  EXPECT_EQ(case_state(s.cases[2]), CaseState::incomplete);
  s.cases[1].effective_toml += "# changed\n";
  EXPECT_EQ(case_state(s.cases[1]), CaseState::stale);
  fs::remove(timeline);
  std::ostringstream again;
  o = run_study(s, options, again);
  EXPECT_EQ(o[0].status, Status::skipped);
  EXPECT_EQ(o[3].status, Status::skipped);
  EXPECT_EQ(o[1].status, Status::succeeded);
  EXPECT_EQ(o[2].status, Status::failed);
  EXPECT_NE(again.str().find("[rerun] " + s.cases[1].name + ": stale"),
            std::string::npos)
      << again.str();
  std::ifstream second(timeline);
  int starts = 0;
  while (second >> what >> t)
    starts += what == "start";
  EXPECT_EQ(starts, 2);
}

TEST(StudyRunner, ProgressReadsTheTimeSeries)
{
  const fs::path dir = fs::path(ANXFSI_BINARY_DIR) / "tests" / "study" / "t";
  fs::create_directories(dir);
  std::ofstream(dir / "time_series.csv")
      << "step,t,sub_iterations\n1,0.005,7\n2,0.01,6\n";
  EXPECT_DOUBLE_EQ(simulated_time(dir), 0.01);
  // The log is ahead when the CSV is still in the run's buffer.
  std::ofstream(dir / "run.log")
      << "time: dt 0.005 s to 1.8 s (360 steps)\nt = 0.0050 s  Newton 5\n"
         "t = 0.0100 s  Newton 4\nstep 3  t = 0.015 s  sub-iterations 4\n"
         "solid step 4 (t = 0.015 s, BDF2): Newton 0\n";
  EXPECT_DOUBLE_EQ(simulated_time(dir), 0.015);
  fs::remove(dir / "time_series.csv");
  EXPECT_DOUBLE_EQ(simulated_time(dir), 0.015);
  fs::remove(dir / "run.log");
  EXPECT_EQ(simulated_time(dir), -1);
  EXPECT_EQ(format_duration(45), "45s");
  EXPECT_EQ(format_duration(192), "3m12s");
  EXPECT_EQ(format_duration(3720), "1h02m");
}

TEST(StepProgress, TheFirstStepLeavesTheMeanOnceThereAreOthers)
{
  // Steps 11-13 of 20 (a restarted run): the first takes 1000 s (set-up,
  // or the job was paused), the next 4 s and 6 s.
  double clock = 0;
  StepProgress progress(20, [&clock] { return clock; });
  const double seconds[3] = {1000, 4, 6};
  std::vector<std::string> etas;
  for (int k = 11; k <= 13; ++k)
  {
    progress.start(k);
    clock += seconds[k - 11];
    EXPECT_DOUBLE_EQ(progress.finish(), seconds[k - 11]);
    etas.push_back(progress.eta());
  }
  EXPECT_EQ(progress.counter(), "step 13/20");
  // 9 steps left at 1000 s; then 8 at 4 s; then 7 at the mean 5 s.
  EXPECT_EQ(etas,
            (std::vector<std::string>{"ETA 2h30m", "ETA 32s", "ETA 35s"}));
  progress.start(20);
  clock += 5;
  progress.finish();
  EXPECT_EQ(progress.eta(), "done");
}

TEST(SlurmScripts, OneScriptPerCaseAReportJobAndASubmitScript)
{
  const fs::path f = write_study(
      "slurm", "[[case]]\nfile = \"" + (cases / "R2.toml").string() +
                   "\"\nranks = 8\nset = [\"time.t_end=0.1\"]\n"
                   "[slurm]\npartition = \"long\"\ntime = \"12:00:00\"\n"
                   "directives = [\"--mem-per-cpu=2G\"]\n"
                   "setup = [\"module load anxfsi\"]\n"
                   "python = \"python3\"\n");
  const Study s = read_study(f);
  const fs::path report_py =
      fs::path(ANXFSI_SOURCE_DIR) / "postprocess" / "report.py";
  const std::vector<fs::path> written =
      write_slurm_scripts(s, "/opt/anxfsi/bin/anxfsi", report_py);
  ASSERT_EQ(written.size(), 3u);
  const std::string job = read(written[0]);
  for (const std::string& want : std::vector<std::string>{
           "#SBATCH --ntasks=8\n", "#SBATCH --time=12:00:00\n",
           "#SBATCH --partition=long\n", "#SBATCH --mem-per-cpu=2G\n",
           "module load anxfsi\n",
           // Continues from a checkpoint only when there is one.
           "if compgen -G '" +
               (s.output / "R2" / "checkpoints" / "checkpoint_*.h5").string() +
               "' >/dev/null; then\n  restart=(--restart latest)\nfi\n",
           "'srun' '/opt/anxfsi/bin/anxfsi' 'run' '" +
               (cases / "R2.toml").string() + "' '-o' '" +
               (s.output / "R2").string() +
               "' '--set' 'time.t_end=0.1' \"${restart[@]}\" &\n",
           "/R2/run_complete' ]; then",
           // SIGUSR1 ahead of the limit, passed on to the run; the job
           // ends with the run's exit code (8 after a stop).
           "#SBATCH --signal=B:USR1@300\n",
           "trap 'echo \"anxfsi job: SIGUSR1, passed on to the run\"; kill "
           "-USR1 \"$run\" 2>/dev/null' USR1\n",
           "exit \"$code\"\n"})
    EXPECT_NE(job.find(want), std::string::npos) << want << " in\n" << job;
  EXPECT_TRUE(fs::is_directory(s.output / "R2")); // Slurm writes its log there

  EXPECT_EQ(written[1], s.output / "slurm" / "report.sbatch");
  const std::string report = read(written[1]);
  for (const std::string& want : std::vector<std::string>{
           "#SBATCH --ntasks=1\n", "#SBATCH --partition=long\n",
           "#SBATCH --kill-on-invalid-dep=yes\n", "module load anxfsi\n",
           "'python3' '" + report_py.string() + "' '" + s.output.string() +
               "' '-o' '" + (s.output / "report").string() + "'\n"})
    EXPECT_NE(report.find(want), std::string::npos) << want << " in\n"
                                                    << report;
  EXPECT_EQ(report.find("--mem-per-cpu"), std::string::npos); // cases' only

  const std::string submit = read(written[2]);
  for (const std::string& want : std::vector<std::string>{
           "] || submit \"$@\" '" + written[0].string() + "'",
           "after=(--dependency=afterok:",
           "sbatch --parsable \"${after[@]}\" '" + written[1].string() + "'"})
    EXPECT_NE(submit.find(want), std::string::npos) << want << " in\n"
                                                    << submit;

  // Without report.py (an installed anxfsi): no report job.
  const std::vector<fs::path> no_report =
      write_slurm_scripts(s, "/opt/anxfsi/bin/anxfsi", "/nowhere/report.py");
  ASSERT_EQ(no_report.size(), 2u);
  EXPECT_EQ(read(no_report[1]).find("report.sbatch"), std::string::npos);
}

TEST(SlurmScripts, RefusesCasesNamedLikeItsFolders)
{
  for (const std::string name : {"slurm", "report"})
  {
    const fs::path f =
        write_study("slurm_" + name, "[[case]]\nfile = \"" +
                                         (cases / "R2_rigid.toml").string() +
                                         "\"\nname = \"" + name + "\"\n");
    const Study s = read_study(f);
    EXPECT_THROW(
        write_slurm_scripts(s, "/opt/anxfsi/bin/anxfsi", "/nowhere/report.py"),
        InputError)
        << name;
  }
}

TEST(StudyFile, OutputMovesEveryCaseFolder)
{
  const fs::path f = write_study(
      "output", "[[case]]\nfile = \"" + (cases / "R2_rigid.toml").string() +
                    "\"\n[[case]]\nfile = \"" + (cases / "R2.toml").string() +
                    "\"\n");
  Study s = read_study(f);
  const fs::path elsewhere = f.parent_path() / "elsewhere";
  set_output(s, elsewhere);
  EXPECT_EQ(s.output, elsewhere);
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[0].output, elsewhere / "R2_rigid");
  EXPECT_EQ(s.cases[1].output, elsewhere / "R2");
}
