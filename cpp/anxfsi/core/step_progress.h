// The progress of a time loop, for its one line per step: "step k/N", the
// wall time of the step and the time left.
#pragma once

#include <functional>
#include <string>

namespace anxfsi
{
/// "42s", "3m07s", "1h05m": a duration for a progress line.
std::string format_duration(double seconds);

/// Counts the steps of a run up to the last (a restarted run starts past
/// step 1) and estimates the time left from the mean wall time of the steps
/// this process has done: a coupled run's steps differ (systole costs more
/// sub-iterations), so a mean over many of them is the steadier guess. The
/// first step of the process is left out of the mean once there are others:
/// it carries the one-time set-up (first factorisations, IQN-ILS without
/// history), or a pause of the job, and made the ETA of a long run hours
/// too high for dozens of steps.
class StepProgress
{
public:
  /// Seconds since some fixed instant.
  using Clock = std::function<double()>;

  /// @param[in] last the last step of the run
  /// @param[in] clock the wall clock (default: std::chrono::steady_clock)
  explicit StepProgress(int last, Clock clock = {});

  /// Starts timing step k.
  void start(int k);

  /// Ends the step started last; returns its wall time [s].
  double finish();

  /// "step k/N" of the step started last.
  std::string counter() const;

  /// "ETA 3m07s" after the step finished last ("done" after the last).
  std::string eta() const;

private:
  int _last, _step = 0, _done = 0;
  Clock _clock;
  double _start = 0, _first = 0, _elapsed = 0;
};
} // namespace anxfsi
