// The progress of a time loop.
#include "anxfsi/core/step_progress.h"
#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <sstream>
#include <utility>

namespace anxfsi
{
namespace
{
double now()
{
  return std::chrono::duration<double>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}
} // namespace

std::string format_duration(double seconds)
{
  const long s = std::lround(std::max(seconds, 0.0));
  std::ostringstream out;
  out << std::setfill('0');
  if (s >= 3600)
    out << s / 3600 << "h" << std::setw(2) << (s % 3600) / 60 << "m";
  else if (s >= 60)
    out << s / 60 << "m" << std::setw(2) << s % 60 << "s";
  else
    out << s << "s";
  return out.str();
}

StepProgress::StepProgress(int last, Clock clock)
    : _last(last), _clock(clock ? std::move(clock) : Clock(now))
{
}

void StepProgress::start(int k)
{
  _step = k;
  _start = _clock();
}

double StepProgress::finish()
{
  const double seconds = _clock() - _start;
  if (_done == 0)
    _first = seconds;
  _elapsed += seconds;
  ++_done;
  return seconds;
}

std::string StepProgress::counter() const
{
  return "step " + std::to_string(_step) + "/" + std::to_string(_last);
}

std::string StepProgress::eta() const
{
  if (_step >= _last)
    return "done";
  if (_done == 0)
    return "ETA -";
  const double mean = _done == 1 ? _first : (_elapsed - _first) / (_done - 1);
  return "ETA " + format_duration(mean * (_last - _step));
}
} // namespace anxfsi
