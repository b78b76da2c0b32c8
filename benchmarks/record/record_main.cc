// main() of the Google Benchmark binaries: the usual flags, plus --record=FILE.md, which also
// writes the results as a Markdown table headed by how they were made (record.h). With
// repetitions only the aggregates (mean, median, stddev, cv) are recorded.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "benchmarks/record/record.h"

namespace {

// The console output as usual, and every run kept for the record.
class RecordingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    runs_.insert(runs_.end(), runs.begin(), runs.end());
  }
  const std::vector<Run>& runs() const { return runs_; }

 private:
  std::vector<Run> runs_;
};

std::string Table(const std::vector<benchmark::BenchmarkReporter::Run>& runs) {
  bool aggregates = false;
  for (const auto& r : runs) aggregates = aggregates || r.run_type == r.RT_Aggregate;
  std::ostringstream s;
  s << "| benchmark | wall time | CPU time | iterations | counters |\n|---|---|---|---|---|\n";
  for (const auto& r : runs) {
    if (aggregates && r.run_type != r.RT_Aggregate) continue;
    if (r.error_occurred) {
      s << "| " << r.benchmark_name() << " | error | | | |\n";
      continue;
    }
    const char* unit = benchmark::GetTimeUnitString(r.time_unit);
    char wall[64], cpu[64];
    if (r.aggregate_unit == benchmark::kPercentage) {
      // The coefficient of variation is a ratio held unscaled in the accumulated times.
      std::snprintf(wall, sizeof(wall), "%.3g %%", 100 * r.real_accumulated_time);
      std::snprintf(cpu, sizeof(cpu), "%.3g %%", 100 * r.cpu_accumulated_time);
    } else {
      std::snprintf(wall, sizeof(wall), "%.4g %s", r.GetAdjustedRealTime(), unit);
      std::snprintf(cpu, sizeof(cpu), "%.4g %s", r.GetAdjustedCPUTime(), unit);
    }
    s << "| " << r.benchmark_name() << " | " << wall << " | " << cpu << " | " << r.iterations
      << " | ";
    bool first = true;
    for (const auto& [name, counter] : r.counters) {
      char value[64];
      std::snprintf(value, sizeof(value), "%.4g", counter.value);
      s << (first ? "" : ", ") << name << " = " << value;
      first = false;
    }
    s << " |\n";
  }
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<char*> args(argv, argv + argc);
  std::string record;
  for (auto it = args.begin() + 1; it != args.end();) {
    if (std::strncmp(*it, "--record=", 9) == 0) {
      record = *it + 9;
      it = args.erase(it);
    } else {
      ++it;
    }
  }
  const std::string header = trigrasp::benchmarks::RecordHeader(
      std::string(argv[0]).substr(std::string(argv[0]).find_last_of('/') + 1), argc, argv);
  int n = static_cast<int>(args.size());
  benchmark::Initialize(&n, args.data());
  if (benchmark::ReportUnrecognizedArguments(n, args.data())) return 1;
  RecordingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  if (!record.empty()) {
    try {
      trigrasp::benchmarks::WriteRecord(record, header + Table(reporter.runs()));
    } catch (const std::exception& e) {
      std::cerr << e.what() << '\n';
      return 1;
    }
  }
  return 0;
}
