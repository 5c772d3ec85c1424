// The process-wide thread limit (include/hot/core/threads.hpp): set, read back, from the environment, refused
// when malformed; and a parallel computation that gives the same bits on 1 and 2 threads.
#include <gtest/gtest.h>

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "hot/core/energy.hpp"
#include "hot/core/error.hpp"
#include "hot/core/threads.hpp"
#include "test_meshes.hpp"

namespace {

// The most threads seen working at once in a parallel loop.
int concurrency_seen() {
  std::atomic<int> now{0}, most{0};
  tbb::parallel_for(0, 64, [&](int) {
    const int k = ++now;
    int m = most.load();
    while (k > m && !most.compare_exchange_weak(m, k)) {
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    --now;
  });
  return most.load();
}

TEST(Threads, SetReadBackAndHonoured) {
  hot::set_threads(1);
  EXPECT_EQ(hot::threads(), 1);
  EXPECT_EQ(concurrency_seen(), 1);
  hot::set_threads(2);
  EXPECT_EQ(hot::threads(), 2);
  hot::set_threads(0);
  EXPECT_EQ(hot::threads(), tbb::this_task_arena::max_concurrency());
  EXPECT_THROW(hot::set_threads(-1), hot::OptionError);
}

TEST(Threads, FromTheEnvironment) {
  setenv("HOT_THREADS", "1", 1);
  EXPECT_EQ(hot::threads_from_environment(), 1);
  setenv("HOT_THREADS", "two", 1);
  try {
    hot::threads_from_environment();
    ADD_FAILURE() << "HOT_THREADS=two accepted";
  } catch (const hot::OptionError& e) {
    EXPECT_NE(std::string(e.what()).find("HOT_THREADS"), std::string::npos) << e.what();
  }
  unsetenv("HOT_THREADS");
  hot::set_threads(0);
  EXPECT_EQ(hot::threads_from_environment(), tbb::this_task_arena::max_concurrency());
}

TEST(Threads, TheEnergyDoesNotDependOnTheThreadCount) {
  const hot::Mesh mesh = hot_test::perturbed_grid_3d(14, 0.2, 0.01, 3);
  hot::EnergyOptions o;
  o.grad_positions = o.grad_weights = true;
  hot::set_threads(1);
  const hot::EnergyResult one = hot::hot22_energy(mesh, hot::StarMix::single(3), o);
  hot::set_threads(2);
  const hot::EnergyResult two = hot::hot22_energy(mesh, hot::StarMix::single(3), o);
  hot::set_threads(0);
  EXPECT_EQ(one.energy, two.energy);
  EXPECT_EQ(one.grad_positions, two.grad_positions);
  EXPECT_EQ(one.grad_weights, two.grad_weights);
}

}  // namespace
