#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fmt/format.h>

namespace coopmmr::app {

Progress::Progress(int expected, bool terminal)
    : expected_(std::max(1, expected)), terminal_(terminal), start_(std::chrono::steady_clock::now()) {}

bool Progress::StderrIsTerminal() { return ::isatty(STDERR_FILENO) == 1; }

std::string HumanDuration(double seconds) {
  const long s = std::lround(std::max(0.0, seconds));
  if (s < 60) return fmt::format("{} s", s);
  return fmt::format("{} min {:02} s", s / 60, s % 60);
}

void Progress::Update(int k, double t, double solve_time, int iterations, const std::string& status) {
  if (!terminal_) {
    fmt::print(stderr, "horizon {:>3} of ~{}: t = {:6.2f} s, solve {:.3f} s, {} iterations, {}\n", k, expected_, t,
               solve_time, iterations, status);
    return;
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double done = std::min(1.0, static_cast<double>(k) / expected_);
  // The reference's duration sets `expected`; a run that is late keeps the bar at 99 %.
  const double shown = k >= expected_ ? 0.99 : done;
  const int width = 30, filled = static_cast<int>(shown * width);
  const double eta = k >= expected_ ? 0.0 : elapsed / done * (1.0 - done);
  fmt::print(stderr, "\r[{}{}] {:3.0f}%  horizon {}/~{}  t = {:.1f} s  solve {:.3f} s {:<8}  elapsed {}  ETA {}   ",
             std::string(static_cast<std::size_t>(filled), '#'), std::string(static_cast<std::size_t>(width - filled), '.'),
             100 * shown, k, expected_, t, solve_time, status, HumanDuration(elapsed),
             k >= expected_ ? "soon" : HumanDuration(eta));
  std::fflush(stderr);
  drawn_ = true;
}

void Progress::Finish() {
  if (terminal_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace coopmmr::app
