#include "dataset/grasp_file.h"

#include <hdf5.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

#include "dataset/internal/atomic_file.h"
#include "dataset/internal/hdf5_io.h"

namespace trigrasp::dataset {
namespace {

using internal::Handle;
using internal::Reader;
using internal::Silence;
using internal::Writer;

std::string Index(const char* what, size_t i) {
  return std::string(what) + "[" + std::to_string(i) + "]";
}

std::string CheckAttributes(const Attributes& attrs, const char* where) {
  std::set<std::string> seen;
  for (const auto& [name, value] : attrs) {
    if (name.empty()) return std::string(where) + ": an attribute has an empty name";
    if (!seen.insert(name).second) return std::string(where) + ": duplicate name '" + name + "'";
    if (const double* d = std::get_if<double>(&value); d != nullptr && !std::isfinite(*d)) {
      return std::string(where) + "." + name + ": not finite";
    }
  }
  return "";
}

std::string CheckGrasp(const GraspRecord& g, size_t num_joints, bool physics, size_t i) {
  const std::string at = Index("grasps", i);
  if (g.type.empty()) return at + ".type: empty";
  if (!g.p_OH.allFinite()) return at + ".position: not finite";
  if (!g.quaternion_wxyz.allFinite() || std::abs(g.quaternion_wxyz.norm() - 1) > 1e-9 ||
      g.quaternion_wxyz[0] < 0) {
    return at + ".quaternion: not a unit quaternion with w >= 0";
  }
  if (static_cast<size_t>(g.joints.size()) != num_joints) {
    return at + ".joints: " + std::to_string(g.joints.size()) + " values for " +
           std::to_string(num_joints) + " joint_names";
  }
  if (!g.joints.allFinite()) return at + ".joints: not finite";
  for (size_t k = 0; k < g.preform.size(); ++k) {
    if (g.preform[k].first.empty()) return at + "." + Index("preform", k) + ": empty name";
    if (!std::isfinite(g.preform[k].second))
      return at + ".preform." + g.preform[k].first + ": not finite";
  }
  for (size_t k = 0; k < g.contacts.size(); ++k) {
    const ContactRecord& c = g.contacts[k];
    if (!c.p_OC.allFinite() || !c.nhat_OC.allFinite()) {
      return at + "." + Index("contacts", k) + ": not finite";
    }
  }
  // J may be +inf (d = 0, contract §3); NaN and -inf never.
  if (std::isnan(g.J) || g.J == -INFINITY) return at + ".quality.J: NaN or -inf";
  if (!std::isfinite(g.J_normalized) || !std::isfinite(g.epsilon) || !std::isfinite(g.volume)) {
    return at + ".quality: J_normalized, epsilon and volume must be finite";
  }
  if (!std::isfinite(g.max_penetration_m) || !std::isfinite(g.max_reach_error_m)) {
    return at + ": acceptance residuals must be finite";
  }
  if (g.physics.has_value() != physics) {
    return at + ".physics: every grasp of a file has a physics verdict, or none does";
  }
  if (g.physics && !std::isfinite(g.physics->max_push_held_g)) {
    return at + ".physics.max_push_held_g: not finite";
  }
  return "";
}

template <typename F>
std::vector<double> Rows(const std::vector<GraspRecord>& grasps, F f) {
  std::vector<double> out;
  out.reserve(grasps.size());
  for (const GraspRecord& g : grasps) out.push_back(f(g));
  return out;
}

template <typename F>
std::vector<std::uint8_t> BoolRows(const std::vector<GraspRecord>& grasps, F f) {
  std::vector<std::uint8_t> out;
  out.reserve(grasps.size());
  for (const GraspRecord& g : grasps) out.push_back(f(g) ? 1 : 0);
  return out;
}

void AppendVector(const Eigen::Vector3d& v, std::vector<double>* out) {
  out->insert(out->end(), v.data(), v.data() + 3);
}

void WriteGrasps(const Writer& w, hid_t root, const GraspFile& file) {
  const std::vector<GraspRecord>& gs = file.grasps;
  const hsize_t n = gs.size();
  const hsize_t k = file.joint_names.size();
  Handle grasps = w.Group(root, "grasps");
  hid_t g = grasps.get();
  std::vector<std::string> types;
  std::vector<double> position, quaternion, joints;
  for (const GraspRecord& r : gs) {
    types.push_back(r.type);
    AppendVector(r.p_OH, &position);
    quaternion.insert(quaternion.end(), r.quaternion_wxyz.data(), r.quaternion_wxyz.data() + 4);
    joints.insert(joints.end(), r.joints.data(), r.joints.data() + r.joints.size());
  }
  w.Strings(g, "type", types);
  w.Doubles(g, "position", position, {n, 3});
  w.Doubles(g, "quaternion", quaternion, {n, 4});
  w.Doubles(g, "joints", joints, {n, k});
  {
    Handle q = w.Group(g, "quality");
    w.Bools(q.get(), "force_closure",
            BoolRows(gs, [](const GraspRecord& r) { return r.force_closure; }));
    w.Doubles(q.get(), "J", Rows(gs, [](const GraspRecord& r) { return r.J; }), {n});
    w.Doubles(q.get(), "J_normalized",
              Rows(gs, [](const GraspRecord& r) { return r.J_normalized; }), {n});
    w.Doubles(q.get(), "epsilon", Rows(gs, [](const GraspRecord& r) { return r.epsilon; }), {n});
    w.Doubles(q.get(), "volume", Rows(gs, [](const GraspRecord& r) { return r.volume; }), {n});
  }
  w.Doubles(g, "max_penetration_m",
            Rows(gs, [](const GraspRecord& r) { return r.max_penetration_m; }), {n});
  w.Doubles(g, "max_reach_error_m",
            Rows(gs, [](const GraspRecord& r) { return r.max_reach_error_m; }), {n});
  {
    std::vector<std::int64_t> offset{0};
    std::vector<std::string> finger, link;
    std::vector<double> point, normal;
    for (const GraspRecord& r : gs) {
      for (const ContactRecord& c : r.contacts) {
        finger.push_back(c.finger);
        link.push_back(c.link);
        AppendVector(c.p_OC, &point);
        AppendVector(c.nhat_OC, &normal);
      }
      offset.push_back(static_cast<std::int64_t>(finger.size()));
    }
    Handle c = w.Group(g, "contacts");
    w.Int64s(c.get(), "offset", offset);
    w.Strings(c.get(), "finger", finger);
    w.Strings(c.get(), "link", link);
    w.Doubles(c.get(), "point", point, {finger.size(), 3});
    w.Doubles(c.get(), "normal", normal, {finger.size(), 3});
  }
  {
    std::vector<std::int64_t> offset{0};
    std::vector<std::string> names;
    std::vector<double> values;
    for (const GraspRecord& r : gs) {
      for (const auto& [name, value] : r.preform) {
        names.push_back(name);
        values.push_back(value);
      }
      offset.push_back(static_cast<std::int64_t>(names.size()));
    }
    Handle p = w.Group(g, "preform");
    w.Int64s(p.get(), "offset", offset);
    w.Strings(p.get(), "name", names);
    w.Doubles(p.get(), "value", values, {names.size()});
  }
  if (!gs.empty() && gs.front().physics) {
    Handle p = w.Group(g, "physics");
    w.Bools(p.get(), "held", BoolRows(gs, [](const GraspRecord& r) { return r.physics->held; }));
    std::vector<std::string> phase;
    for (const GraspRecord& r : gs) phase.push_back(r.physics->failed_phase);
    w.Strings(p.get(), "failed_phase", phase);
    w.Doubles(p.get(), "max_push_held_g",
              Rows(gs, [](const GraspRecord& r) { return r.physics->max_push_held_g; }), {n});
  }
}

void WriteContent(const Writer& w, hid_t root, const GraspFile& file) {
  using V = AttributeValue;
  w.Attribute(root, "format", V(std::string(kFormatName)));
  w.Attribute(root, "format_version", V(kFormatVersion));
  w.Attribute(root, "hand", V(file.hand));
  w.Attribute(root, "planner", V(file.planner));
  w.Uint64Attribute(root, "seed", file.seed);
  w.Attribute(root, "status", V(file.status));
  w.Attribute(root, "message", V(file.message));
  w.Attribute(root, "num_grasps", V(static_cast<std::int64_t>(file.grasps.size())));
  {
    Handle o = w.Group(root, "object");
    w.Attribute(o.get(), "source", V(file.object_source));
    w.Attribute(o.get(), "name", V(file.object_name));
    w.Attribute(o.get(), "scale", V(file.object_scale));
    w.Vector3Attribute(o.get(), "center", file.object_center);
    w.Attribute(o.get(), "torque_scale", V(file.object_torque_scale));
  }
  {
    Handle s = w.Group(root, "settings", /*track_order=*/true);
    w.AllAttributes(s.get(), file.settings);
  }
  {
    Handle v = w.Group(root, "versions", /*track_order=*/true);
    w.AllAttributes(v.get(), file.versions);
  }
  {
    Handle s = w.Group(root, "stats", /*track_order=*/true);
    w.AllAttributes(s.get(), file.stats);
  }
  w.Strings(root, "joint_names", file.joint_names);
  WriteGrasps(w, root, file);
}

// ---- reading ----

Eigen::Vector3d Row3(const std::vector<double>& v, size_t i) {
  return Eigen::Vector3d(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
}

std::vector<std::int64_t> ReadOffsets(const Reader& r, hid_t group, const char* where, long n,
                                      long rows) {
  std::vector<std::int64_t> off = r.Int64s(group, "offset", n + 1);
  if (off.front() != 0 || off.back() != rows) {
    r.Fail(std::string(where) + "/offset: must run from 0 to " + std::to_string(rows));
  }
  for (long i = 0; i < n; ++i) {
    if (off[i + 1] < off[i]) r.Fail(std::string(where) + "/offset: decreasing");
  }
  return off;
}

void ReadGrasps(const Reader& r, hid_t root, GraspFile* file) {
  Handle grasps = r.Group(root, "grasps");
  hid_t g = grasps.get();
  const long k = static_cast<long>(file->joint_names.size());
  std::vector<std::string> types = r.Strings(g, "type", -1);
  const long n = static_cast<long>(types.size());
  std::vector<long> d3{n, 3}, d4{n, 4}, dk{n, k}, d1{n};
  const std::vector<double> position = r.Doubles(g, "position", &d3);
  const std::vector<double> quaternion = r.Doubles(g, "quaternion", &d4);
  const std::vector<double> joints = r.Doubles(g, "joints", &dk);
  Handle q = r.Group(g, "quality");
  const std::vector<std::uint8_t> fc = r.Bools(q.get(), "force_closure", n);
  const std::vector<double> J = r.Doubles(q.get(), "J", &d1);
  const std::vector<double> Jn = r.Doubles(q.get(), "J_normalized", &d1);
  const std::vector<double> eps = r.Doubles(q.get(), "epsilon", &d1);
  const std::vector<double> vol = r.Doubles(q.get(), "volume", &d1);
  const std::vector<double> pen = r.Doubles(g, "max_penetration_m", &d1);
  const std::vector<double> reach = r.Doubles(g, "max_reach_error_m", &d1);

  Handle c = r.Group(g, "contacts");
  const std::vector<std::string> finger = r.Strings(c.get(), "finger", -1);
  const long m = static_cast<long>(finger.size());
  const std::vector<std::string> link = r.Strings(c.get(), "link", m);
  std::vector<long> dm3{m, 3};
  const std::vector<double> point = r.Doubles(c.get(), "point", &dm3);
  const std::vector<double> normal = r.Doubles(c.get(), "normal", &dm3);
  const std::vector<std::int64_t> coff = ReadOffsets(r, c.get(), "/grasps/contacts", n, m);

  Handle p = r.Group(g, "preform");
  const std::vector<std::string> pname = r.Strings(p.get(), "name", -1);
  const long np = static_cast<long>(pname.size());
  std::vector<long> dp{np};
  const std::vector<double> pvalue = r.Doubles(p.get(), "value", &dp);
  const std::vector<std::int64_t> poff = ReadOffsets(r, p.get(), "/grasps/preform", n, np);

  const bool physics = r.Exists(g, "physics");
  std::vector<std::uint8_t> held;
  std::vector<std::string> phase;
  std::vector<double> push;
  if (physics) {
    Handle ph = r.Group(g, "physics");
    held = r.Bools(ph.get(), "held", n);
    phase = r.Strings(ph.get(), "failed_phase", n);
    push = r.Doubles(ph.get(), "max_push_held_g", &d1);
  }

  file->grasps.resize(static_cast<size_t>(n));
  for (long i = 0; i < n; ++i) {
    GraspRecord& out = file->grasps[static_cast<size_t>(i)];
    out.type = types[i];
    out.p_OH = Row3(position, i);
    out.quaternion_wxyz = Eigen::Map<const Eigen::Vector4d>(&quaternion[4 * i]);
    out.joints = Eigen::Map<const Eigen::VectorXd>(joints.data() + i * k, k);
    for (std::int64_t j = coff[i]; j < coff[i + 1]; ++j) {
      out.contacts.push_back({finger[j], link[j], Row3(point, j), Row3(normal, j)});
    }
    for (std::int64_t j = poff[i]; j < poff[i + 1]; ++j)
      out.preform.emplace_back(pname[j], pvalue[j]);
    out.force_closure = fc[i] != 0;
    out.J = J[i];
    out.J_normalized = Jn[i];
    out.epsilon = eps[i];
    out.volume = vol[i];
    out.max_penetration_m = pen[i];
    out.max_reach_error_m = reach[i];
    if (physics) out.physics = PhysicsRecord{held[i] != 0, phase[i], push[i]};
  }
}

}  // namespace

bool ContactRecord::operator==(const ContactRecord& o) const {
  return finger == o.finger && link == o.link && p_OC == o.p_OC && nhat_OC == o.nhat_OC;
}

bool PhysicsRecord::operator==(const PhysicsRecord& o) const {
  return held == o.held && failed_phase == o.failed_phase && max_push_held_g == o.max_push_held_g;
}

bool GraspRecord::operator==(const GraspRecord& o) const {
  return type == o.type && preform == o.preform && p_OH == o.p_OH &&
         quaternion_wxyz == o.quaternion_wxyz && joints.size() == o.joints.size() &&
         joints == o.joints && contacts == o.contacts && force_closure == o.force_closure &&
         J == o.J && J_normalized == o.J_normalized && epsilon == o.epsilon && volume == o.volume &&
         max_penetration_m == o.max_penetration_m && max_reach_error_m == o.max_reach_error_m &&
         physics == o.physics;
}

bool GraspFile::operator==(const GraspFile& o) const {
  return object_source == o.object_source && object_name == o.object_name &&
         object_scale == o.object_scale && object_center == o.object_center &&
         object_torque_scale == o.object_torque_scale && hand == o.hand && planner == o.planner &&
         seed == o.seed && status == o.status && message == o.message && settings == o.settings &&
         versions == o.versions && stats == o.stats && joint_names == o.joint_names &&
         grasps == o.grasps;
}

std::string ValidateGraspFile(const GraspFile& file) {
  if (!file.object_center.allFinite()) return "object.center: not finite";
  if (!std::isfinite(file.object_scale) || file.object_scale < 0) {
    return "object.scale: must be >= 0 (0 = none given)";
  }
  if (!std::isfinite(file.object_torque_scale) || file.object_torque_scale <= 0) {
    return "object.torque_scale: must be > 0";
  }
  for (const auto& [attrs, where] :
       {std::pair{&file.settings, "settings"}, std::pair{&file.versions, "versions"},
        std::pair{&file.stats, "stats"}}) {
    if (std::string e = CheckAttributes(*attrs, where); !e.empty()) return e;
  }
  std::set<std::string> joints;
  for (const std::string& name : file.joint_names) {
    if (name.empty() || !joints.insert(name).second)
      return "joint_names: empty or repeated '" + name + "'";
  }
  const bool physics = !file.grasps.empty() && file.grasps.front().physics.has_value();
  for (size_t i = 0; i < file.grasps.size(); ++i) {
    if (std::string e = CheckGrasp(file.grasps[i], file.joint_names.size(), physics, i);
        !e.empty()) {
      return e;
    }
  }
  return "";
}

void WriteGraspFile(const std::string& path, const GraspFile& file) {
  if (const std::string error = ValidateGraspFile(file); !error.empty()) {
    throw std::invalid_argument("grasp file '" + path + "': " + error);
  }
  // A fresh temporary beside the target, so the rename is atomic (same filesystem);
  // H5F_ACC_EXCL skips leftovers of killed runs that had the same pid.
  std::string tmp;
  {
    Silence silence;
    Handle h;
    for (int attempt = 0; attempt < 100; ++attempt) {
      tmp = internal::TemporaryName(path);
      h = Handle(H5Fcreate(tmp.c_str(), H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT), H5Fclose);
      if (h.get() >= 0 || ::access(tmp.c_str(), F_OK) != 0) break;  // made, or not a name clash
    }
    if (h.get() < 0) {
      throw std::runtime_error("cannot write '" + path + "': " + internal::LastHdf5Error());
    }
    try {
      Writer w(path, h.get());
      WriteContent(w, h.get(), file);
    } catch (...) {
      h.Reset();
      ::unlink(tmp.c_str());
      throw;
    }
    if (!h.Reset()) {
      const std::string reason = internal::LastHdf5Error();
      ::unlink(tmp.c_str());
      throw std::runtime_error("cannot write '" + path + "': closing: " + reason);
    }
  }
  internal::CommitTemporary(tmp, path);
}

GraspFile ReadGraspFile(const std::string& path) {
  Silence silence;
  if (::access(path.c_str(), R_OK) != 0) {
    throw std::invalid_argument("cannot read grasp file '" + path + "': " + std::strerror(errno));
  }
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    throw std::invalid_argument("'" + path + "' is not an HDF5 file");
  }
  Handle h(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  Reader r(path, h.get());
  if (h.get() < 0) r.Fail("cannot open");
  hid_t root = h.get();
  const std::string format = r.StringAttribute(root, "format");
  if (format != kFormatName) r.Fail("format '" + format + "', expected '" + kFormatName + "'");
  const std::int64_t version = r.Int64Attribute(root, "format_version");
  if (version != kFormatVersion) {
    r.Fail("format_version " + std::to_string(version) + ", this reader knows " +
           std::to_string(kFormatVersion));
  }
  GraspFile file;
  file.hand = r.StringAttribute(root, "hand");
  file.planner = r.StringAttribute(root, "planner");
  file.seed = r.Uint64Attribute(root, "seed");
  file.status = r.StringAttribute(root, "status");
  file.message = r.StringAttribute(root, "message");
  {
    Handle o = r.Group(root, "object");
    file.object_source = r.StringAttribute(o.get(), "source");
    file.object_name = r.StringAttribute(o.get(), "name");
    file.object_scale = r.DoubleAttribute(o.get(), "scale");
    file.object_center = r.Vector3Attribute(o.get(), "center");
    file.object_torque_scale = r.DoubleAttribute(o.get(), "torque_scale");
  }
  file.settings = r.AllAttributes(r.Group(root, "settings").get(), "/settings");
  file.versions = r.AllAttributes(r.Group(root, "versions").get(), "/versions");
  file.stats = r.AllAttributes(r.Group(root, "stats").get(), "/stats");
  file.joint_names = r.Strings(root, "joint_names", -1);
  ReadGrasps(r, root, &file);
  const std::int64_t count = r.Int64Attribute(root, "num_grasps");
  if (count != static_cast<std::int64_t>(file.grasps.size())) {
    r.Fail("num_grasps " + std::to_string(count) + " but " + std::to_string(file.grasps.size()) +
           " rows in /grasps");
  }
  return file;
}

}  // namespace trigrasp::dataset
