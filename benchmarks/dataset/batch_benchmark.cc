// batch_benchmark: throughput and memory of `trigrasp batch` (dataset::RunBatch) on the 24
// bundled YCB scans with barrett8 and the random planner: accepted diverse grasps per second
// with K = 64 on 1 and 2 threads, how it scales with K, with --validate (MuJoCo replay + push
// ladder), the peak memory per worker, and a 1,000-object manifest (the scans repeated) whose
// resident memory must stay flat. Writes the results as Markdown (default
// benchmarks/results/batch.md) with the command, commit and machine.
//   batch_benchmark [--out FILE] [--work DIR] [--quick]

#include <sys/resource.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "dataset/batch.h"
#include "dataset/manifest.h"
#include "dataset/versions.h"
#include "json/output.h"
#include "meshes/object_model.h"

namespace trigrasp::benchmarks {
namespace {

namespace fs = std::filesystem;

double RssMb() {
  std::ifstream statm("/proc/self/statm");
  long pages = 0, resident = 0;
  statm >> pages >> resident;
  return resident * static_cast<double>(::sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

double CpuSeconds() {
  rusage u{};
  ::getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

// Samples the resident set every 20 ms while it lives; peak() is the largest seen.
class RssSampler {
 public:
  RssSampler()
      : thread_([this] {
          while (!stop_) {
            const double r = RssMb();
            double p = peak_.load();
            while (r > p && !peak_.compare_exchange_weak(p, r)) {
            }
            std::this_thread::sleep_for(std::chrono::milliseconds(20));
          }
        }) {}
  ~RssSampler() {
    stop_ = true;
    thread_.join();
  }
  double peak() const { return std::max(peak_.load(), RssMb()); }

 private:
  std::atomic<bool> stop_{false};
  std::atomic<double> peak_{0};
  std::thread thread_;
};

struct Run {
  std::string label;
  int objects = 0, threads = 0, k = 0;
  long grasps = 0;
  double wall_s = 0, cpu_s = 0, peak_mb = 0;
  int failures = 0;
};

Run Measure(const std::string& label, const std::vector<dataset::ObjectEntry>& objects,
            dataset::BatchOptions o, const std::string& work) {
  o.out_dir = work + "/" + label;
  fs::remove_all(o.out_dir);
  Run r;
  r.label = label;
  r.threads = o.threads;
  r.k = o.num_grasps;
  const double cpu0 = CpuSeconds();
  RssSampler rss;
  const dataset::BatchSummary s = dataset::RunBatch(objects, o);
  r.peak_mb = rss.peak();
  r.cpu_s = CpuSeconds() - cpu0;
  r.wall_s = s.elapsed_s;
  r.objects = s.objects;
  r.grasps = s.grasps_written;
  r.failures = s.failures;
  std::fprintf(
      stderr,
      "batch_benchmark: %-22s %4ld grasps in %7.2f s (%6.1f/s), cpu %7.2f s, peak %6.1f MB\n",
      label.c_str(), r.grasps, r.wall_s, r.grasps / r.wall_s, r.cpu_s, r.peak_mb);
  fs::remove_all(o.out_dir);
  return r;
}

std::string Fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), f, v);
  return buf;
}

std::string Machine() {
  std::ifstream cpu("/proc/cpuinfo");
  std::string line, model = "unknown CPU";
  while (std::getline(cpu, line)) {
    if (line.rfind("model name", 0) == 0) {
      model = line.substr(line.find(':') + 2);
      break;
    }
  }
  return std::to_string(std::thread::hardware_concurrency()) + " CPUs (" + model + ")";
}

std::string Load() {
  double l[3] = {0, 0, 0};
  if (::getloadavg(l, 3) < 0) return "unknown";
  return Fmt("%.2f", l[0]) + " / " + Fmt("%.2f", l[1]) + " / " + Fmt("%.2f", l[2]);
}

std::string Row(const Run& r) {
  return "| " + r.label + " | " + std::to_string(r.threads) + " | " + std::to_string(r.k) + " | " +
         std::to_string(r.objects) + " | " + std::to_string(r.grasps) + " | " +
         Fmt("%.1f", r.wall_s) + " | **" + Fmt("%.1f", r.grasps / r.wall_s) + "** | " +
         Fmt("%.1f", r.cpu_s) + " | " + Fmt("%.0f", r.peak_mb) + " |\n";
}

}  // namespace
}  // namespace trigrasp::benchmarks

int main(int argc, char** argv) {
  using namespace trigrasp;
  using namespace trigrasp::benchmarks;
  CLI::App app{"Throughput and memory of trigrasp batch (24 YCB scans, barrett8)"};
  std::string out = std::string(TRIGRASP_SOURCE_DIR) + "/benchmarks/results/batch.md";
  std::string work = (fs::temp_directory_path() / "trigrasp_batch_benchmark").string();
  bool quick = false;
  int manifest_size = 1000;
  app.add_option("--out", out, "Markdown results file")->capture_default_str();
  app.add_option("--work", work, "Scratch folder for the datasets")->capture_default_str();
  app.add_option("--manifest-size", manifest_size, "Objects of the long manifest")
      ->capture_default_str();
  app.add_flag("--quick", quick, "6 scans, short runs (a smoke run; results not representative)");
  CLI11_PARSE(app, argc, argv);
  std::string command;
  for (int i = 0; i < argc; ++i) command += (i ? " " : "") + std::string(argv[i]);

  std::vector<dataset::ObjectEntry> scans = dataset::ExpandObjects({meshes::BundledYcbFolder()});
  if (quick) scans.resize(6);
  if (quick) manifest_size = 60;
  const std::string load_before = Load();

  dataset::BatchOptions base;
  base.hands = {"barrett8"};
  base.planner.planner = planning::PlannerKind::kRandom;
  base.seed = 1;
  fs::create_directories(work);

  // Throughput at K = 64 on both cores and on one; then K.
  std::vector<Run> runs;
  for (int threads : {2, 1}) {
    dataset::BatchOptions o = base;
    o.num_grasps = 64;
    o.threads = threads;
    runs.push_back(Measure("K64_threads" + std::to_string(threads), scans, o, work));
  }
  for (int k : {1, 16}) {
    dataset::BatchOptions o = base;
    o.num_grasps = k;
    o.threads = 2;
    runs.push_back(Measure("K" + std::to_string(k) + "_threads2", scans, o, work));
  }
  // With --validate: every grasp replayed (protocol at 1 g, then the push ladder).
  const size_t nv = std::min<size_t>(scans.size(), quick ? 2 : 6);
  std::vector<dataset::ObjectEntry> vscans(scans.begin(), scans.begin() + nv);
  Run validated, rested;
  {
    dataset::BatchOptions o = base;
    o.num_grasps = quick ? 4 : 16;
    o.threads = 2;
    o.validate = true;
    validated = Measure("validate_K" + std::to_string(o.num_grasps) + "_threads2", vscans, o, work);
    o.rest_stop = true;
    rested =
        Measure("validate_rest_K" + std::to_string(o.num_grasps) + "_threads2", vscans, o, work);
  }

  // The long manifest: the scans repeated; resident memory after every 10 % of it.
  std::vector<dataset::ObjectEntry> many;
  for (int i = 0; i < manifest_size; ++i) {
    dataset::ObjectEntry e = scans[static_cast<size_t>(i) % scans.size()];
    e.index = i;
    many.push_back(e);
  }
  std::vector<std::pair<int, double>> rss_trace;
  std::mutex trace_mutex;
  Run long_run;
  {
    dataset::BatchOptions o = base;
    o.num_grasps = 1;
    o.threads = 2;
    o.out_dir = work + "/manifest";
    fs::remove_all(o.out_dir);
    const double cpu0 = CpuSeconds();
    RssSampler rss;
    const int step = std::max(1, manifest_size / 10);
    const dataset::BatchSummary s =
        dataset::RunBatch(many, o, [&](const dataset::BatchProgress& p) {
          if (p.objects_done % step == 0 || p.objects_done == p.objects_total) {
            std::lock_guard<std::mutex> lock(trace_mutex);
            rss_trace.emplace_back(p.objects_done, RssMb());
          }
        });
    long_run.label = "manifest_" + std::to_string(manifest_size);
    long_run.threads = 2;
    long_run.k = 1;
    long_run.objects = s.objects;
    long_run.grasps = s.grasps_written;
    long_run.wall_s = s.elapsed_s;
    long_run.cpu_s = CpuSeconds() - cpu0;
    long_run.peak_mb = rss.peak();
    fs::remove_all(o.out_dir);
  }

  // Report.
  const dataset::Attributes versions = dataset::BuildVersions();
  std::string commit = "unknown";
  for (const auto& [name, value] : versions) {
    if (name == "git_commit") commit = std::get<std::string>(value);
  }
  std::ostringstream md;
  md << "# Batch throughput (`batch_benchmark`)\n\n"
     << "Command: `" << command << "`  \nCommit: " << commit << "  \nMachine: " << Machine()
     << "; load average (1/5/15 min) " << load_before << " before, " << Load() << " after"
     << (quick ? "  \n**--quick run: not representative**" : "") << "\n\n"
     << scans.size() << " bundled YCB scans, barrett8, random planner, seed 1, default budgets "
     << "(max_rounds x K rounds); grasps/s = accepted, diverse grasps written per second of wall "
     << "time, object loading, fitting and file writing included.\n\n"
     << "| run | threads | K | objects | grasps | wall s | grasps/s | CPU s | peak RSS MB |\n"
     << "|---|---|---|---|---|---|---|---|---|\n";
  for (const Run& r : runs) md << Row(r);
  md << Row(validated) << Row(rested) << Row(long_run);
  const Run& two = runs[0];
  const Run& one = runs[1];
  md << "\nScaling 1 -> 2 threads at K = 64: "
     << Fmt("%.2f", (two.grasps / two.wall_s) / (one.grasps / one.wall_s))
     << "x. Peak memory: " << Fmt("%.0f", one.peak_mb) << " MB with one worker, "
     << Fmt("%.0f", two.peak_mb) << " MB with two (about " << Fmt("%.0f", two.peak_mb - one.peak_mb)
     << " MB per extra worker).\n\n"
     << "`" << validated.label << "`: the first " << nv << " scans, every grasp replayed in MuJoCo "
     << "(the 1 g protocol, then the push ladder 0.5-8 g by bisection); `" << rested.label
     << "`: the same with the rest stop (`--rest-stop`).\n\n"
     << "Resident memory during `" << long_run.label << "` (" << manifest_size
     << " objects: the scans repeated, K = 1, 2 threads), after N objects:\n\n| N | RSS MB "
        "|\n|---|---|\n";
  std::sort(rss_trace.begin(), rss_trace.end());
  for (const auto& [n, mb] : rss_trace) md << "| " << n << " | " << Fmt("%.0f", mb) << " |\n";
  json::WriteFileAtomically(out, md.str());
  std::cout << md.str();
  std::fprintf(stderr, "batch_benchmark: wrote %s\n", out.c_str());
  return 0;
}
