#include "python/dataset_bindings.h"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <string>
#include <vector>

#include "dataset/batch_index.h"
#include "dataset/grasp_file.h"

namespace trigrasp::python {
namespace {

namespace py = pybind11;
namespace fs = std::filesystem;

// An (n, cols) float64 array filled by f(row, values).
template <typename F>
py::array_t<double> Rows(size_t n, size_t cols, F f) {
  py::array_t<double> a({n, cols});
  auto v = a.mutable_unchecked<2>();
  for (size_t i = 0; i < n; ++i) f(i, &v(i, 0));
  return a;
}

template <typename F>
py::array_t<double> Column(size_t n, F f) {
  py::array_t<double> a(n);
  auto v = a.mutable_unchecked<1>();
  for (size_t i = 0; i < n; ++i) v(i) = f(i);
  return a;
}

py::object Value(const dataset::AttributeValue& v) {
  return std::visit([](const auto& x) { return py::cast(x); }, v);
}

py::dict Dict(const dataset::Attributes& attrs) {
  py::dict d;
  for (const auto& [name, value] : attrs) d[py::str(name)] = Value(value);
  return d;
}

py::dict FileToPython(const dataset::GraspFile& f, const std::string& path) {
  const std::vector<dataset::GraspRecord>& g = f.grasps;
  const size_t n = g.size(), k = f.joint_names.size();
  py::dict d;
  d["path"] = path;
  d["object"] = f.object_source;
  d["object_name"] = f.object_name;
  d["object_scale"] = f.object_scale;
  d["object_center"] = std::vector<double>(f.object_center.data(), f.object_center.data() + 3);
  d["object_torque_scale"] = f.object_torque_scale;
  d["hand"] = f.hand;
  d["planner"] = f.planner;
  d["seed"] = f.seed;
  d["status"] = f.status;
  d["message"] = f.message;
  d["settings"] = Dict(f.settings);
  d["versions"] = Dict(f.versions);
  d["stats"] = Dict(f.stats);
  d["joint_names"] = f.joint_names;
  std::vector<std::string> types;
  for (const dataset::GraspRecord& r : g) types.push_back(r.type);
  d["type"] = types;
  d["position"] = Rows(n, 3, [&](size_t i, double* v) {
    for (int c = 0; c < 3; ++c) v[c] = g[i].p_OH[c];
  });
  d["quaternion"] = Rows(n, 4, [&](size_t i, double* v) {
    for (int c = 0; c < 4; ++c) v[c] = g[i].quaternion_wxyz[c];
  });
  d["joints"] = Rows(n, k, [&](size_t i, double* v) {
    for (size_t c = 0; c < k; ++c) v[c] = g[i].joints[static_cast<Eigen::Index>(c)];
  });
  py::array_t<bool> fc(n);
  for (size_t i = 0; i < n; ++i) fc.mutable_at(i) = g[i].force_closure;
  d["force_closure"] = fc;
  d["J"] = Column(n, [&](size_t i) { return g[i].J; });
  d["J_normalized"] = Column(n, [&](size_t i) { return g[i].J_normalized; });
  d["epsilon"] = Column(n, [&](size_t i) { return g[i].epsilon; });
  d["volume"] = Column(n, [&](size_t i) { return g[i].volume; });
  d["max_penetration_m"] = Column(n, [&](size_t i) { return g[i].max_penetration_m; });
  d["max_reach_error_m"] = Column(n, [&](size_t i) { return g[i].max_reach_error_m; });
  // Contacts and preform parameters: rows of all grasps, grasp i owning offset[i]..offset[i+1].
  std::vector<std::int64_t> coff{0}, poff{0};
  std::vector<std::string> fingers, links, pnames;
  std::vector<double> points, normals, pvalues;
  for (const dataset::GraspRecord& r : g) {
    for (const dataset::ContactRecord& c : r.contacts) {
      fingers.push_back(c.finger);
      links.push_back(c.link);
      points.insert(points.end(), c.p_OC.data(), c.p_OC.data() + 3);
      normals.insert(normals.end(), c.nhat_OC.data(), c.nhat_OC.data() + 3);
    }
    for (const auto& [name, value] : r.preform) {
      pnames.push_back(name);
      pvalues.push_back(value);
    }
    coff.push_back(static_cast<std::int64_t>(fingers.size()));
    poff.push_back(static_cast<std::int64_t>(pnames.size()));
  }
  const size_t m = fingers.size();
  d["contact_offset"] = py::array_t<std::int64_t>(coff.size(), coff.data());
  d["contact_finger"] = fingers;
  d["contact_link"] = links;
  d["contact_point"] = Rows(m, 3, [&](size_t i, double* v) {
    for (int c = 0; c < 3; ++c) v[c] = points[3 * i + c];
  });
  d["contact_normal"] = Rows(m, 3, [&](size_t i, double* v) {
    for (int c = 0; c < 3; ++c) v[c] = normals[3 * i + c];
  });
  d["preform_offset"] = py::array_t<std::int64_t>(poff.size(), poff.data());
  d["preform_name"] = pnames;
  d["preform_value"] = py::array_t<double>(pvalues.size(), pvalues.data());
  if (n > 0 && g.front().physics) {
    py::array_t<bool> held(n);
    std::vector<std::string> phase;
    for (size_t i = 0; i < n; ++i) {
      held.mutable_at(i) = g[i].physics->held;
      phase.push_back(g[i].physics->failed_phase);
    }
    d["held"] = held;
    d["failed_phase"] = phase;
    d["max_push_held_g"] = Column(n, [&](size_t i) { return g[i].physics->max_push_held_g; });
  }
  return d;
}

py::object LoadDataset(const std::string& path) {
  if (!fs::is_directory(path)) return FileToPython(dataset::ReadGraspFile(path), path);
  py::list out;
  for (const dataset::IndexRow& r : dataset::ReadIndex(path + "/index.csv")) {
    if (r.file.empty()) continue;
    const std::string file = (fs::path(path) / r.file).string();
    out.append(FileToPython(dataset::ReadGraspFile(file), file));
  }
  return out;
}

}  // namespace

void AddDatasetBindings(py::module_& m) {
  m.def("load_dataset", &LoadDataset, py::arg("path"),
        R"(Reads a grasp dataset written by `trigrasp batch` into numpy arrays.

path: one grasp file (.h5) -> a dict; a dataset folder -> a list of such dicts, one per file of
its index.csv (in index order; objects that failed have no file). Each dict holds, for N grasps
(best first), M contacts and P preform entries in all, K hand joints:
  object, object_name, object_scale (0: none given), object_center, object_torque_scale, hand, planner, seed,
  status, message, settings (dict), versions (dict), stats (dict), joint_names (K),
  type (N str), position (N,3) [m], quaternion (N,4) [w,x,y,z], joints (N,K) by joint_names,
  force_closure (N bool), J (N; inf when d = 0), J_normalized, epsilon, volume,
  max_penetration_m, max_reach_error_m (N),
  contact_offset (N+1 int64; grasp i has contacts contact_offset[i]:contact_offset[i+1]),
  contact_finger, contact_link (M str), contact_point, contact_normal (M,3; normals into the
  object), preform_offset (N+1), preform_name (P str), preform_value (P),
  and with --validate: held (N bool), failed_phase (N str, "" when held), max_push_held_g (N).
Everything is in the object's frame, SI units (the HDF5 layout: dataset/grasp_file.h).)");
}

}  // namespace trigrasp::python
