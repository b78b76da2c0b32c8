#include "benchmarks/planner/scan_scaling.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "kinematics/hand_model.h"
#include "meshes/internal/mesh_index.h"
#include "meshes/object_model.h"
#include "meshes/primitive_fit.h"

#ifndef TRIGRASP_CLI_PATH
#error "TRIGRASP_CLI_PATH (the trigrasp executable) must be defined by the build"
#endif

extern char** environ;

namespace trigrasp::benchmarks {

meshes::TriangleMesh GeodesicEllipsoid(int f, const Eigen::Vector3d& semi_axes) {
  if (f < 1) throw std::invalid_argument("GeodesicEllipsoid: frequency must be >= 1");
  const double t = 0.5 * (1 + std::sqrt(5.0));
  const Eigen::Vector3d corner[12] = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                      {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                      {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  const int faces[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},
                            {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},
                            {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},
                            {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1}};
  // Vertex ids: the 12 corners, then f - 1 points per icosahedron edge (from its lower corner),
  // then (f - 1)(f - 2) / 2 interior points per face.
  std::map<std::pair<int, int>, int> edge_id;
  for (const auto& face : faces) {
    for (int k = 0; k < 3; ++k) {
      const int a = face[k], b = face[(k + 1) % 3];
      edge_id.emplace(std::make_pair(std::min(a, b), std::max(a, b)), 0);
    }
  }
  int next = 0;
  for (auto& [edge, id] : edge_id) id = next++;
  const int edge_base = 12, face_base = edge_base + 30 * (f - 1);
  const int per_face = (f - 1) * (f - 2) / 2;
  meshes::TriangleMesh m;
  m.vertices.resize(3, face_base + 20 * per_face);
  m.triangles.resize(3, 20 * f * f);
  auto place = [&](int id, const Eigen::Vector3d& p) {
    m.vertices.col(id) = p.normalized().cwiseProduct(semi_axes);
  };
  for (int c = 0; c < 12; ++c) place(c, corner[c]);
  for (const auto& [edge, id] : edge_id) {
    for (int k = 1; k < f; ++k) {
      place(edge_base + id * (f - 1) + k - 1,
            (corner[edge.first] * (f - k) + corner[edge.second] * k) / f);
    }
  }
  auto on_edge = [&](int a, int b, int k) {  // point k / f of the way from corner a to b
    if (k == 0) return a;
    if (k == f) return b;
    const int id = edge_id.at({std::min(a, b), std::max(a, b)});
    return edge_base + id * (f - 1) + (a < b ? k : f - k) - 1;
  };
  int tri = 0;
  for (int fi = 0; fi < 20; ++fi) {
    const int A = faces[fi][0], B = faces[fi][1], C = faces[fi][2];
    // Grid point (i, j): barycentric weights (f - i - j, i, j) of (A, B, C).
    auto id = [&](int i, int j) {
      if (j == 0) return on_edge(A, B, i);
      if (i == 0) return on_edge(A, C, j);
      if (i + j == f) return on_edge(B, C, j);
      // Interior: row j = 1 .. f - 2, i = 1 .. f - 1 - j.
      const int before = (j - 1) * (f - 2) - (j - 1) * (j - 2) / 2;
      return face_base + fi * per_face + before + i - 1;
    };
    for (int j = 1; j + 1 < f; ++j) {
      for (int i = 1; i + j < f; ++i) {
        place(id(i, j), (corner[A] * (f - i - j) + corner[B] * i + corner[C] * j) / f);
      }
    }
    for (int j = 0; j < f; ++j) {
      for (int i = 0; i + j < f; ++i) {
        m.triangles.col(tri++) = Eigen::Vector3i(id(i, j), id(i + 1, j), id(i, j + 1));
        if (i + j + 1 < f) {
          m.triangles.col(tri++) = Eigen::Vector3i(id(i + 1, j), id(i + 1, j + 1), id(i, j + 1));
        }
      }
    }
  }
  return m;
}

namespace {

using Clock = std::chrono::steady_clock;

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void WriteObj(const meshes::TriangleMesh& m, const std::string& path) {
  std::FILE* out = std::fopen(path.c_str(), "w");
  if (out == nullptr) throw std::runtime_error("cannot write " + path);
  for (int i = 0; i < m.num_vertices(); ++i) {
    std::fprintf(out, "v %.17g %.17g %.17g\n", m.vertices(0, i), m.vertices(1, i),
                 m.vertices(2, i));
  }
  for (int t = 0; t < m.num_triangles(); ++t) {
    std::fprintf(out, "f %d %d %d\n", m.triangles(0, t) + 1, m.triangles(1, t) + 1,
                 m.triangles(2, t) + 1);
  }
  if (std::fclose(out) != 0) throw std::runtime_error("cannot write " + path);
}

// Resident set size of this process (MB), from /proc/self/statm.
double ResidentMb() {
  std::ifstream in("/proc/self/statm");
  long pages = 0, resident = 0;
  in >> pages >> resident;
  return resident * (sysconf(_SC_PAGESIZE) / 1048576.0);
}

std::string Shell(const std::string& command) {
  std::string out;
  if (std::FILE* p = popen(command.c_str(), "r")) {
    std::array<char, 512> buf;
    while (std::fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
    pclose(p);
  }
  while (!out.empty() && (out.back() == '\n' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string LoadAverage() {
  std::ifstream in("/proc/loadavg");
  double a = 0, b = 0, c = 0;
  in >> a >> b >> c;
  char s[64];
  std::snprintf(s, sizeof s, "%.2f %.2f %.2f", a, b, c);
  return s;
}

// One run of a child process: exit code, wall time, peak RSS (wait4), its stdout.
struct ProcessRun {
  int exit_code = -1;
  double wall_s = 0;
  double peak_mb = 0;
  std::string out;
};

ProcessRun Run(const std::vector<std::string>& args, const std::string& scratch) {
  const std::string out_path = scratch + "/stdout.txt";
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  ProcessRun r;
  const auto start = Clock::now();
  pid_t pid = 0;
  if (posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ) != 0) {
    posix_spawn_file_actions_destroy(&actions);
    throw std::runtime_error("cannot run " + args[0]);
  }
  int status = 0;
  struct rusage usage {};
  wait4(pid, &status, 0, &usage);
  r.wall_s = MsSince(start) / 1000;
  posix_spawn_file_actions_destroy(&actions);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.peak_mb = usage.ru_maxrss / 1024.0;
  std::ifstream in(out_path);
  std::ostringstream ss;
  ss << in.rdbuf();
  r.out = ss.str();
  return r;
}

// In-process stage times (medians) of one mesh file, measured in a forked child so that its peak
// memory is the mesh's own.
struct Stages {
  double read_ms = 0, analysis_ms = 0, object_ms = 0, fit_ms = 0;
  double object_mb = 0;  // resident growth while the ObjectModel is built (it then holds the mesh)
  double peak_mb = 0;
  long triangles = 0, vertices = 0;
  std::string fitted;
};

Stages MeasureStages(const std::string& path, int repetitions) {
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    std::vector<double> read, analysis, object, fit, object_mb;
    Stages s;
    try {
      for (int rep = 0; rep < repetitions; ++rep) {
        auto t = Clock::now();
        meshes::TriangleMesh mesh = meshes::LoadMesh(path);
        read.push_back(MsSince(t));
        t = Clock::now();
        // As LoadObject does: the analysis keeps its edge groups and triangle tree for the
        // query structures.
        auto index = std::make_unique<meshes::internal::MeshIndex>();
        meshes::MeshLoadReport report = meshes::internal::AnalyzeMesh(mesh, index.get());
        analysis.push_back(MsSince(t));
        s.triangles = mesh.num_triangles();
        s.vertices = mesh.num_vertices();
        const double before = ResidentMb();
        t = Clock::now();
        const meshes::ObjectModel o = meshes::internal::ObjectFromAnalysedMesh(
            std::move(mesh), path, std::move(report), std::move(index));
        o.distance_field();  // builds the query structures (on first use) as planning does
        object.push_back(MsSince(t));
        object_mb.push_back(ResidentMb() - before);
        t = Clock::now();
        const meshes::FitResult r = meshes::FitPrimitive(o);
        fit.push_back(MsSince(t));
        s.fitted = meshes::PrimitiveName(r.best.shape);
      }
    } catch (const std::exception& e) {
      s.fitted = std::string("error: ") + e.what();
    }
    struct rusage usage {};
    getrusage(RUSAGE_SELF, &usage);
    const std::string line =
        std::to_string(Median(read)) + " " + std::to_string(Median(analysis)) + " " +
        std::to_string(Median(object)) + " " + std::to_string(Median(fit)) + " " +
        std::to_string(Median(object_mb)) + " " + std::to_string(usage.ru_maxrss / 1024.0) + " " +
        std::to_string(s.triangles) + " " + std::to_string(s.vertices) + " " + s.fitted + "\n";
    const ssize_t ignored = write(fd[1], line.data(), line.size());
    (void)ignored;
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  std::string text;
  char buf[512];
  for (ssize_t n; (n = read(fd[0], buf, sizeof buf)) > 0;) text.append(buf, n);
  close(fd[0]);
  waitpid(pid, nullptr, 0);
  Stages s;
  std::istringstream in(text);
  in >> s.read_ms >> s.analysis_ms >> s.object_ms >> s.fit_ms >> s.object_mb >> s.peak_mb >>
      s.triangles >> s.vertices;
  std::getline(in >> std::ws, s.fitted);
  return s;
}

// Whole-process `trigrasp info` and `trigrasp plan` (medians of wall time, largest peak RSS).
struct Whole {
  double info_s = 0, info_mb = 0, plan_s = 0, plan_mb = 0, plan_ms = 0;
  std::string status;
};

Whole MeasureCli(const std::string& cli, const std::string& object, int repetitions,
                 const std::string& scratch) {
  std::vector<double> info_s, plan_s, plan_ms;
  Whole w;
  for (int rep = 0; rep < repetitions; ++rep) {
    const ProcessRun info = Run({cli, "info", object}, scratch);
    if (info.exit_code != 0) throw std::runtime_error("trigrasp info " + object + " failed");
    info_s.push_back(info.wall_s);
    w.info_mb = std::max(w.info_mb, info.peak_mb);
    const ProcessRun plan = Run({cli, "plan", object, "--seed", "1", "--quiet"}, scratch);
    if (plan.exit_code != 0 && plan.exit_code != 1) {
      throw std::runtime_error("trigrasp plan " + object + " failed");
    }
    plan_s.push_back(plan.wall_s);
    w.plan_mb = std::max(w.plan_mb, plan.peak_mb);
    const nlohmann::json j = nlohmann::json::parse(plan.out);
    plan_ms.push_back(j.at("stats").at("plan_ms").get<double>());
    w.status = j.value("status", "");
  }
  w.info_s = Median(info_s);
  w.plan_s = Median(plan_s);
  w.plan_ms = Median(plan_ms);
  return w;
}

std::string Fmt(const char* format, double v) {
  char s[64];
  std::snprintf(s, sizeof s, format, v);
  return s;
}

struct Options {
  std::string out = std::string(TRIGRASP_SOURCE_DIR) + "/benchmarks/results/scaling/scans.md";
  std::vector<int> frequencies = {29, 71, 128, 256, 362};
  int repetitions = 3;
  std::string cli = TRIGRASP_CLI_PATH;
  std::string work = "/tmp/trigrasp-scan-scaling";
  bool ycb = true;
  Eigen::Vector3d semi_axes = Eigen::Vector3d(0.05, 0.04, 0.03);
};

constexpr const char* kHelp =
    R"(scaling_benchmark --scans [--out FILE] [--frequencies 29,71,128,256,362] [--repetitions 3]
                           [--trigrasp PATH] [--work DIR] [--no-ycb]
Writes closed geodesic ellipsoids (semi-axes 5 x 4 x 3 cm; frequency f gives 20 f^2 triangles:
29 -> 16,820, 71 -> 100,820, 128 -> 327,680, 256 -> 1,310,720, 362 -> 2,620,880) as OBJ files
into DIR, times reading, analysis, ObjectModel construction and fitting in-process (medians, one
forked child per mesh), and runs `trigrasp info` and `trigrasp plan --seed 1` on each (median wall
time, largest peak RSS); then the same whole-process plan on the 24 bundled YCB scans. Writes
Markdown to FILE (default benchmarks/results/scaling/scans.md) with the command, commit and machine.
)";

Options ParseOptions(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    if (a == "--out") {
      o.out = value();
    } else if (a == "--frequencies") {
      o.frequencies.clear();
      std::istringstream in(value());
      for (std::string f; std::getline(in, f, ',');) {
        if (!f.empty()) o.frequencies.push_back(std::stoi(f));
      }
    } else if (a == "--repetitions") {
      o.repetitions = std::max(1, std::stoi(value()));
    } else if (a == "--trigrasp") {
      o.cli = value();
    } else if (a == "--work") {
      o.work = value();
    } else if (a == "--no-ycb") {
      o.ycb = false;
    } else {
      throw std::invalid_argument("unknown option " + a + "\n" + kHelp);
    }
  }
  return o;
}

std::string Machine() {
  struct utsname u {};
  uname(&u);
  std::string cpu = Shell("grep -m1 'model name' /proc/cpuinfo | cut -d: -f2");
  return std::string(u.sysname) + " " + u.release + " " + u.machine + ", " +
         std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " cores," + cpu;
}

}  // namespace

int RunScanScaling(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--help") {
      std::fputs(kHelp, stdout);
      return 0;
    }
  }
  const Options o = ParseOptions(argc, argv);
  std::filesystem::create_directories(o.work);
  std::ostringstream command;
  command << "scaling_benchmark";
  for (int i = 0; i < argc; ++i) command << ' ' << argv[i];
  const std::string load_start = LoadAverage();
  const std::time_t now = std::time(nullptr);
  char date[64];
  std::strftime(date, sizeof date, "%Y-%m-%d %H:%M UTC", std::gmtime(&now));
  const std::string src = TRIGRASP_SOURCE_DIR;
  std::string commit = Shell("git -C '" + src + "' rev-parse --short HEAD");
  if (!Shell("git -C '" + src + "' status --porcelain --untracked-files=no").empty()) {
    commit += " (with uncommitted changes)";
  }

  std::ostringstream md;
  md << "# Scaling with mesh size: full-resolution scans\n\n"
     << "Written by `" << command.str() << "` on " << date << ", commit " << commit
     << ".\nMachine: " << Machine() << "; load average " << load_start
     << " at the start (1, 5, 15 min).\n\n"
     << "Closed geodesic ellipsoids, semi-axes " << o.semi_axes.x() << " x " << o.semi_axes.y()
     << " x " << o.semi_axes.z() << " m (OBJ, 17 significant digits). In-process medians of "
     << o.repetitions
     << " runs in one forked child per mesh: read = `LoadMesh` without analysis; analysis = "
        "`AnalyzeMesh` (edges, shells, self-intersections; its edge groups and triangle tree "
        "are kept for the query structures, as `LoadObject` does); object = the `ObjectModel` "
        "and its first query (frame, ray caster, distance field); fit = `FitPrimitive`; object MB "
        "= resident growth during both. Whole process: `trigrasp info FILE` and `trigrasp plan "
        "FILE --seed 1`, "
        "median wall time and largest peak RSS (`wait4`) of "
     << o.repetitions << " runs; planning = the plan's `stats.plan_ms` (median).\n\n"
     << "| triangles | vertices | read ms | analysis ms | object ms | fit ms | object MB (B/tri) "
        "| `info` s | `info` peak MB | `plan` s | `plan` peak MB (B/tri) | planning ms | status |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const int f : o.frequencies) {
    const std::string path = o.work + "/ellipsoid_f" + std::to_string(f) + ".obj";
    WriteObj(GeodesicEllipsoid(f, o.semi_axes), path);
    const Stages s = MeasureStages(path, o.repetitions);
    const Whole w = MeasureCli(o.cli, path, o.repetitions, o.work);
    const double tri = static_cast<double>(s.triangles);
    md << "| " << s.triangles << " | " << s.vertices << " | " << Fmt("%.0f", s.read_ms) << " | "
       << Fmt("%.0f", s.analysis_ms) << " | " << Fmt("%.0f", s.object_ms) << " | "
       << Fmt("%.0f", s.fit_ms) << " | " << Fmt("%.0f", s.object_mb) << " ("
       << Fmt("%.0f", s.object_mb * 1048576 / tri) << ") | " << Fmt("%.2f", w.info_s) << " | "
       << Fmt("%.0f", w.info_mb) << " | " << Fmt("%.2f", w.plan_s) << " | "
       << Fmt("%.0f", w.plan_mb) << " (" << Fmt("%.0f", w.plan_mb * 1048576 / tri) << ") | "
       << Fmt("%.0f", w.plan_ms) << " | " << w.status << " (" << s.fitted << ") |\n";
    std::fprintf(stderr, "scans: %ld triangles done\n", s.triangles);
    std::filesystem::remove(path);
  }

  if (o.ycb) {
    // Start-up and hand loading, the fixed part of every plan.
    std::vector<double> start_s, hand_ms;
    for (int rep = 0; rep < o.repetitions; ++rep) {
      start_s.push_back(Run({o.cli, "--help"}, o.work).wall_s);
      const auto t = Clock::now();
      const kinematics::HandModel hand = kinematics::LoadHand("barrett8");
      hand_ms.push_back(MsSince(t));
    }
    md << "\nBundled YCB scans (16,384 triangles each): whole-process `trigrasp plan NAME --seed "
          "1` (median wall time of "
       << o.repetitions
       << " runs, its planning `stats.plan_ms`) and the in-process read (with analysis, as "
          "`LoadObject` does), object and fit medians. Fixed part of every run: process start "
          "(`trigrasp --help`) "
       << Fmt("%.3f", Median(start_s)) << " s, `LoadHand(\"barrett8\")` "
       << Fmt("%.1f", Median(hand_ms)) << " ms (in-process).\n\n"
       << "| object | `plan` s | planning ms | read + analysis ms | object ms | fit ms | status |\n"
       << "|---|---|---|---|---|---|---|\n";
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(meshes::BundledYcbFolder())) {
      if (e.path().extension() == ".obj") names.push_back(e.path().stem().string());
    }
    std::sort(names.begin(), names.end());
    std::vector<double> walls;
    for (const std::string& name : names) {
      const std::string path = meshes::BundledYcbFolder() + "/" + name + ".obj";
      const Stages s = MeasureStages(path, o.repetitions);
      std::vector<double> plan_s, plan_ms;
      std::string status;
      for (int rep = 0; rep < o.repetitions; ++rep) {
        const ProcessRun r = Run({o.cli, "plan", path, "--seed", "1", "--quiet"}, o.work);
        plan_s.push_back(r.wall_s);
        const nlohmann::json j = nlohmann::json::parse(r.out);
        plan_ms.push_back(j.at("stats").at("plan_ms").get<double>());
        status = j.value("status", "");
      }
      walls.push_back(Median(plan_s));
      md << "| " << name << " | " << Fmt("%.3f", Median(plan_s)) << " | "
         << Fmt("%.0f", Median(plan_ms)) << " | " << Fmt("%.1f", s.read_ms + s.analysis_ms) << " | "
         << Fmt("%.1f", s.object_ms) << " | " << Fmt("%.1f", s.fit_ms) << " | " << status << " |\n";
    }
    md << "\nMedian over the " << walls.size() << " scans of the median wall time: **"
       << Fmt("%.3f", Median(walls)) << " s**.\n";
  }
  md << "\nLoad average at the end: " << LoadAverage() << ".\n";
  std::filesystem::create_directories(std::filesystem::path(o.out).parent_path());
  std::ofstream(o.out) << md.str();
  std::fprintf(stderr, "scans: wrote %s\n", o.out.c_str());
  return 0;
}

}  // namespace trigrasp::benchmarks
