// Long runs in one process, full size: N consecutive optimisations of a study (the paper's by
// default) and K speed sweeps over a grid, printing resident memory and heap in use along
// the way and their growth per run after warm-up. The suite's cheap version is
// tests/test_long_run.cpp; this is the one to run under valgrind or heaptrack:
//   bench_long_run [--study FILE] [--solves N] [--sweeps K] [--speeds FROM:TO:STEP] [--jobs J]
//                  [--samples S] [--max-evaluations E] [--prepare-every P] [--warm-up W]
// Defaults: the paper study, 500 solves, 1 sweep of 0.02:0.8:0.02 (40 speeds) on 2 threads.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "long_run.hpp"

namespace {

void print(const char* what, const std::vector<gs::test::MemorySample>& m, int warm) {
  if (m.empty()) return;
  warm = std::min<int>(warm, static_cast<int>(m.size()) - 1);
  const auto& a = m[static_cast<size_t>(warm)];
  const auto& b = m.back();
  long peak = 0;
  for (const auto& s : m) peak = std::max(peak, s.resident_bytes);
  const double n =
      std::max<double>(1.0, static_cast<double>(m.size() - 1 - static_cast<size_t>(warm)));
  std::printf(
      "%s: %zu runs; after run %d RSS %.2f MiB heap %.1f KiB; after the last RSS %.2f MiB heap "
      "%.1f KiB; "
      "largest RSS %.2f MiB; growth per run after warm-up %+.1f B RSS, %+.1f B heap\n",
      what, m.size(), warm + 1, a.resident_bytes / 1048576.0, a.heap_bytes / 1024.0,
      b.resident_bytes / 1048576.0, b.heap_bytes / 1024.0, peak / 1048576.0,
      (b.resident_bytes - a.resident_bytes) / n, (b.heap_bytes - a.heap_bytes) / n);
}

}  // namespace

int main(int argc, char** argv) {
  std::string study_path = GAITSTUDIO_PAPER_STUDY, speeds = "0.02:0.8:0.02";
  int solves = 500, sweeps = 1, jobs = 2, samples = 0, max_evaluations = 0, prepare_every = 0,
      warm = 10;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::cerr << a << " needs a value\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--study")
      study_path = value();
    else if (a == "--solves")
      solves = std::stoi(value());
    else if (a == "--sweeps")
      sweeps = std::stoi(value());
    else if (a == "--speeds")
      speeds = value();
    else if (a == "--jobs")
      jobs = std::stoi(value());
    else if (a == "--samples")
      samples = std::stoi(value());
    else if (a == "--max-evaluations")
      max_evaluations = std::stoi(value());
    else if (a == "--prepare-every")
      prepare_every = std::stoi(value());
    else if (a == "--warm-up")
      warm = std::stoi(value());
    else {
      std::cerr << "unknown option " << a << "\n";
      return 2;
    }
  }
  gs::Study study = gs::loadStudyFile(study_path);
  if (samples > 0) study.problem.timing.samples = samples;
  if (max_evaluations > 0) study.solver.max_evaluations = max_evaluations;
  std::filesystem::path folder = std::filesystem::path(study_path).parent_path();
  if (folder.empty()) folder = std::filesystem::current_path();
  const std::string dir = folder.string();
  const gs::test::MemorySample start = gs::test::sampleMemory();
  std::printf("start: RSS %.2f MiB heap %.1f KiB\n", start.resident_bytes / 1048576.0,
              start.heap_bytes / 1024.0);
  if (solves > 0) {
    const auto m = gs::test::consecutiveSolves(study, dir, solves, prepare_every);
    print("consecutive solves", m, warm - 1);
  }
  if (sweeps > 0) {
    const auto prepared = gs::PreparedStudy::prepare(study, dir);
    gs::SweepSettings s;
    s.speeds_mps = gs::parseSpeedRange(speeds);
    s.jobs = jobs;
    std::vector<int> counts;
    const auto m = gs::test::repeatedSweeps(*prepared, s, sweeps, &counts);
    std::printf("sweeps of %zu speeds on %d threads, solves:", s.speeds_mps.size(), jobs);
    for (int c : counts) std::printf(" %d", c);
    std::printf("\n");
    print("sweeps", m, 0);
  }
  const gs::test::MemorySample end = gs::test::sampleMemory();
  std::printf("end: RSS %.2f MiB heap %.1f KiB\n", end.resident_bytes / 1048576.0,
              end.heap_bytes / 1024.0);
  return 0;
}
