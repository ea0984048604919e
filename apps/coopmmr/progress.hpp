#pragma once
// Progress of a run on stderr: on a terminal one bar redrawn in place with
// an ETA; otherwise (a log, a pipe, CI) one plain line per horizon.

#include <chrono>
#include <string>

namespace coopmmr::app {

class Progress {
 public:
  /// `expected` horizons make 100 %; `terminal` chooses the bar.
  Progress(int expected, bool terminal);
  /// After horizon `k` (from 1) reached time t.
  void Update(int k, double t, double solve_time, int iterations, const std::string& status);
  /// Ends the bar's line (nothing for plain lines).
  void Finish();
  /// True when stderr is a terminal.
  static bool StderrIsTerminal();

 private:
  int expected_;
  bool terminal_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

/// "1 min 05 s", "12 s": durations as people read them.
std::string HumanDuration(double seconds);

}  // namespace coopmmr::app
