#pragma once
// Wall and CPU time of the stages of a run (OptimizeResult::stages, JobResult::stages). Private to hot::optimize.
#include <chrono>
#include <ctime>
#include <string>
#include <vector>

#include "hot/optimize/optimize.hpp"

namespace hot::detail {

// The time since the last lap (or the clock's construction), recorded as a stage.
class StageClock {
 public:
  StageTime lap(std::string name) {
    const std::chrono::steady_clock::time_point wall = std::chrono::steady_clock::now();
    const std::clock_t cpu = std::clock();
    StageTime t{std::move(name), std::chrono::duration<double>(wall - wall_).count(),
                double(cpu - cpu_) / CLOCKS_PER_SEC};
    wall_ = wall, cpu_ = cpu;
    return t;
  }
  void lap(std::vector<StageTime>& stages, std::string name) { stages.push_back(lap(std::move(name))); }

 private:
  std::chrono::steady_clock::time_point wall_ = std::chrono::steady_clock::now();
  std::clock_t cpu_ = std::clock();
};

}  // namespace hot::detail
