// Python bindings of trigrasp (contract §8): objects, hands, grasp quality, planning and the
// viewer page. Results convert to the contract's JSON with to_dict() / to_json(), through the
// same converters as the CLI (json/*_json.h), so both print the same bytes.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "json/output.h"
#include "json/plan_json.h"
#include "json/quality_json.h"
#include "json/viewer_page.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/hand_data.h"
#include "kinematics/hand_model.h"
#include "meshes/object_model.h"
#include "planning/plan_request.h"
#include "planning/planner.h"
#include "python/dataset_bindings.h"
#include "quality/grasp_quality.h"
#include "taxonomy/grasp_type.h"

namespace py = pybind11;

namespace trigrasp::python {
namespace {

using nlohmann::json;
using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

// JSON -> Python objects through the json module, so numbers and nulls read back exactly as
// a Python program reading the CLI's output would see them.
py::object ToPython(const json& j) {
  return py::module_::import("json").attr("loads")(trigrasp::json::Dump(j));
}

json FromPython(const py::handle& obj) {
  std::string text = py::module_::import("json").attr("dumps")(obj).cast<std::string>();
  return json::parse(text);
}

Eigen::Matrix4d Matrix(const Eigen::Isometry3d& X) { return X.matrix(); }

// ---- quality ----

/// A GraspQuality with its contract JSON.
struct Quality {
  quality::GraspQuality q;
  json j;
};

Quality EvaluateQuality(const Points& points, const Points& normals, double friction,
                        int cone_edges, const std::string& contact_model, double torsional_friction,
                        std::optional<Eigen::Vector3d> center, std::optional<double> torque_scale) {
  if (points.rows() != normals.rows()) {
    throw std::invalid_argument("normals: " + std::to_string(normals.rows()) +
                                " rows, but points has " + std::to_string(points.rows()));
  }
  trigrasp::json::QualityRequest request;
  for (Eigen::Index i = 0; i < points.rows(); ++i) {
    quality::Contact c;
    c.p_OC = points.row(i).transpose();
    c.nhat_OC = normals.row(i).transpose();
    request.contacts.push_back(c);
  }
  request.options.friction = friction;
  request.options.cone_edges = cone_edges;
  auto model = quality::ParseContactModel(contact_model);
  if (!model) {
    throw std::invalid_argument("contact_model: unknown \"" + contact_model +
                                "\" (frictionless, point_with_friction, soft_finger)");
  }
  request.options.model = *model;
  request.options.torsional_friction = torsional_friction;
  if (center) request.frame.center = *center;
  request.frame.torque_scale =
      torque_scale ? *torque_scale
                   : quality::DefaultTorqueScale(request.contacts, request.frame.center);
  Quality out;
  out.q = quality::EvaluateGraspQuality(request.contacts, request.options, request.frame);
  out.j = trigrasp::json::QualityToJson(out.q);
  return out;
}

// ---- hands ----

Eigen::VectorXd DofsFrom(const kinematics::HandModel& hand, const py::object& joints) {
  if (py::isinstance<py::dict>(joints)) {
    Eigen::VectorXd values = Eigen::VectorXd::Zero(hand.num_joints());
    for (auto item : joints.cast<py::dict>()) {
      std::string name = item.first.cast<std::string>();
      int j = hand.JointIndex(name);
      if (j < 0) {
        throw std::invalid_argument("joints: hand '" + hand.name() + "' has no joint '" + name +
                                    "'");
      }
      values[j] = item.second.cast<double>();
    }
    Eigen::VectorXd q;
    std::string error;
    if (!hand.DofsFromJointValues(values, &q, &error, 1e-6)) {
      throw std::invalid_argument("joints: " + error);
    }
    return q;
  }
  Eigen::VectorXd q = joints.cast<Eigen::VectorXd>();
  if (q.size() != hand.num_dofs()) {
    throw std::invalid_argument("q: expected " + std::to_string(hand.num_dofs()) + " values, got " +
                                std::to_string(q.size()));
  }
  return q;
}

py::dict LinkPoses(const kinematics::HandModel& hand, const py::object& joints,
                   const Eigen::Matrix4d& X_OH_matrix) {
  Eigen::VectorXd q = DofsFrom(hand, joints);
  kinematics::HandData data(hand);
  kinematics::ForwardKinematics(hand, q, &data, kinematics::FkLevel::kPoses);
  Eigen::Isometry3d X_OH(X_OH_matrix);
  py::dict out;
  for (int i = 0; i < hand.num_links(); ++i) {
    out[py::str(hand.link(i).name)] = Matrix(X_OH * data.X_HL[i]);
  }
  return out;
}

py::dict JointValues(const kinematics::HandModel& hand, const Eigen::VectorXd& q) {
  Eigen::VectorXd v = hand.JointValues(q);
  py::dict out;
  for (int j = 0; j < hand.num_joints(); ++j) out[py::str(hand.joint_names()[j])] = v[j];
  return out;
}

// ---- planning ----

/// A plan: the library result, the contract §7 JSON, and the object and hand it refers to.
struct Plan {
  Plan(meshes::ObjectModel o, kinematics::HandModel h) : object(std::move(o)), hand(std::move(h)) {}
  meshes::ObjectModel object;
  kinematics::HandModel hand;
  planning::PlanResult result;
  json j;
};

/// Grasp `index` of a Plan's grasp set (0: the best, `grasp`), viewed through it (keeps the
/// Plan alive).
struct Grasp {
  std::shared_ptr<const Plan> plan;
  size_t index = 0;
  const planning::PlannedGrasp& g() const {
    return index == 0 ? *plan->result.grasp : plan->result.grasps[index];
  }
  const json& j() const { return index == 0 ? plan->j["grasp"] : plan->j["grasps"][index]; }
};

meshes::ObjectModel ObjectFrom(const py::object& o) {
  if (py::isinstance<meshes::ObjectModel>(o)) return o.cast<meshes::ObjectModel>();
  return meshes::LoadObject(o.cast<std::string>());
}

// None, "name", "a,b" or ["a", "b"] -> grasp types; the field named as this module names it.
std::vector<taxonomy::GraspType> GraspTypesFrom(const py::object& o) {
  if (o.is_none()) return {};
  std::string names;
  if (py::isinstance<py::str>(o)) {
    names = o.cast<std::string>();
  } else {
    for (const std::string& name : o.cast<std::vector<std::string>>()) {
      names += (names.empty() ? "" : ",") + name;
    }
  }
  try {
    return taxonomy::ParseGraspTypeList(names);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("grasp_type: ") + e.what());
  }
}

// `trigrasp plan` from Python: the same request, planner options and JSON writer.
std::shared_ptr<const Plan> RunPlan(const py::object& object_arg, const py::object& hand_arg,
                                    const std::string& planner, const py::object& grasp_type,
                                    double friction, int cone_edges, double time_limit_ms,
                                    long max_evaluations, std::uint64_t seed, bool table,
                                    int trials, int rounds, double perturbation, double j_threshold,
                                    const py::object& num_grasps, const std::string& stages) {
  planning::PlannerOptions options;
  options.planner = planning::PlannerKindFromName(planner);
  options.random.trials_per_type = trials;
  options.random.max_rounds = rounds;
  options.random.perturbation = perturbation;
  options.random.j_threshold = j_threshold;
  options.optimize.stages = planning::ParseStages(stages);
  const std::vector<taxonomy::GraspType> types = GraspTypesFrom(grasp_type);
  // The time limit covers the whole call: loading and fitting count against it.
  using Clock = std::chrono::steady_clock;
  const Clock::time_point start = Clock::now();
  auto ms_since = [](Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
  };
  meshes::ObjectModel object = ObjectFrom(object_arg);
  // Built now, as `trigrasp plan` does, so that they count as loading and the planner's share of
  // a time limit holds only work that checks the clock.
  object.ray_caster();
  object.distance_field();
  std::string hand_name;
  std::optional<kinematics::HandModel> hand;
  if (py::isinstance<kinematics::HandModel>(hand_arg)) {
    hand.emplace(hand_arg.cast<kinematics::HandModel>());
    hand_name = hand->name();
  } else {
    hand_name = hand_arg.cast<std::string>();
    hand.emplace(kinematics::LoadHand(hand_name));
  }
  auto plan = std::make_shared<Plan>(std::move(object), std::move(*hand));
  const double load_ms = ms_since(start);
  planning::PlanRequest request = planning::MakePlanRequest(plan->object, plan->hand, types);
  const double fit_ms = ms_since(start) - load_ms;
  request.quality.friction = friction;
  request.quality.cone_edges = cone_edges;
  request.acceptance.table = table;
  request.budget.time_limit_ms = time_limit_ms;
  request.budget.max_evaluations = max_evaluations;
  request.seed = seed;
  if (!num_grasps.is_none()) request.num_grasps = num_grasps.cast<int>();
  request.budget.spent_ms = load_ms + fit_ms;
  {
    py::gil_scoped_release release;  // planning is pure C++; let other Python threads run
    plan->result = planning::Plan(request, options);
  }
  plan->result.stats.load_ms = load_ms;
  plan->result.stats.fit_ms = fit_ms;
  plan->j = trigrasp::json::PlanToJson(request, options, plan->result, hand_name,
                                       /*grasp_set=*/!num_grasps.is_none());
  return plan;
}

Points ContactRows(const planning::PlannedGrasp& g, bool normals) {
  Points out(static_cast<Eigen::Index>(g.contacts.size()), 3);
  for (size_t i = 0; i < g.contacts.size(); ++i) {
    out.row(static_cast<Eigen::Index>(i)) =
        (normals ? g.contacts[i].nhat_OC : g.contacts[i].p_OC).transpose();
  }
  return out;
}

std::string ObjectRepr(const meshes::ObjectModel& o) {
  return "<trigrasp.Object '" + o.source() + "': " + std::to_string(o.mesh().num_vertices()) +
         " vertices, " + std::to_string(o.mesh().num_triangles()) + " triangles>";
}

}  // namespace
}  // namespace trigrasp::python

PYBIND11_MODULE(trigrasp, m) {
  using namespace trigrasp;
  using namespace trigrasp::python;
  m.doc() =
      "trigrasp: grasp planning for three-fingered hands (BarrettHand-like).\n\n"
      "Everything is in SI units in the object's own frame; contact normals point into the\n"
      "object; quaternions are [w, x, y, z]. Results have to_dict() (the CLI's JSON as Python\n"
      "objects) and to_json() (the CLI's exact text).";

  // Quality.
  py::class_<Quality>(m, "GraspQuality", "Quality of one grasp (contract §3, §5).")
      .def_property_readonly("force_closure", [](const Quality& q) { return q.q.force_closure; })
      .def_property_readonly(
          "J", [](const Quality& q) { return q.q.J; },
          "(s - d) / d; math.inf when d <= 1e-12 (JSON null)")
      .def_property_readonly("J_normalized", [](const Quality& q) { return q.q.J_normalized; })
      .def_property_readonly("epsilon", [](const Quality& q) { return q.q.epsilon; })
      .def_property_readonly("volume", [](const Quality& q) { return q.q.volume; })
      .def_property_readonly("s", [](const Quality& q) { return q.q.s; })
      .def_property_readonly("d", [](const Quality& q) { return q.q.d; })
      .def("to_dict", [](const Quality& q) { return ToPython(q.j); })
      .def("to_json", [](const Quality& q) { return trigrasp::json::Dump(q.j); })
      .def("__repr__", [](const Quality& q) {
        return "<trigrasp.GraspQuality force_closure=" +
               std::string(q.q.force_closure ? "True" : "False") + " J=" + std::to_string(q.q.J) +
               " epsilon=" + std::to_string(q.q.epsilon) + ">";
      });

  m.def("quality", &EvaluateQuality, py::arg("points"), py::arg("normals"),
        py::arg("friction") = 0.5, py::arg("cone_edges") = 8,
        py::arg("contact_model") = "point_with_friction", py::arg("torsional_friction") = 0.0,
        py::arg("center") = py::none(), py::arg("torque_scale") = py::none(),
        "Force closure, J, epsilon and volume of contacts given as (n, 3) arrays of points and\n"
        "inward unit normals (the `trigrasp quality` command). Defaults: center = origin,\n"
        "torque_scale = max |p_i - center|. Raises ValueError on bad input.");

  // Objects.
  py::class_<meshes::ObjectModel>(m, "Object", "An object to grasp (mesh file or primitive).")
      .def_property_readonly("source", &meshes::ObjectModel::source)
      .def_property_readonly(
          "vertices",
          [](const meshes::ObjectModel& o) { return Points(o.mesh().vertices.transpose()); },
          "(V, 3) float64 vertex positions [m]")
      .def_property_readonly(
          "triangles",
          [](const meshes::ObjectModel& o) {
            return Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>(
                o.mesh().triangles.transpose());
          },
          "(T, 3) int32 vertex indices, counter-clockwise seen from outside")
      .def_property_readonly("center", &meshes::ObjectModel::center, "reference point c [m]")
      .def_property_readonly("torque_scale", &meshes::ObjectModel::torque_scale, "rho [m]")
      .def_property_readonly(
          "bounds",
          [](const meshes::ObjectModel& o) {
            Eigen::Matrix<double, 2, 3, Eigen::RowMajor> b;
            b.row(0) = o.bounds().min().transpose();
            b.row(1) = o.bounds().max().transpose();
            return b;
          },
          "(2, 3): [min, max] corners of the axis-aligned bounds [m]")
      .def_property_readonly("volume", &meshes::ObjectModel::volume)
      .def_property_readonly("watertight",
                             [](const meshes::ObjectModel& o) { return o.report().watertight; })
      .def(
          "cast_ray",
          [](const meshes::ObjectModel& o, const Eigen::Vector3d& origin,
             const Eigen::Vector3d& direction, double t_max) -> py::object {
            auto hit = o.CastRay(origin, direction, t_max);
            if (!hit) return py::none();
            py::dict d;
            d["t"] = hit->t;
            d["point"] = hit->p_OH;
            d["normal"] = hit->smooth_normal;
            d["face_normal"] = hit->face_normal;
            d["triangle"] = hit->triangle;
            return std::move(d);
          },
          py::arg("origin"), py::arg("direction"),
          py::arg("t_max") = std::numeric_limits<double>::infinity(),
          "First hit of the ray (dict with t, point, outward normal, ...) or None.")
      .def(
          "signed_distance",
          [](const meshes::ObjectModel& o, const Points& points) {
            Eigen::VectorXd d(points.rows());
            for (Eigen::Index i = 0; i < points.rows(); ++i) {
              d[i] = o.SignedDistance(points.row(i).transpose()).distance;
            }
            return d;
          },
          py::arg("points"), "Signed distances (< 0 inside) of (n, 3) points [m].")
      .def("__repr__", &ObjectRepr);

  m.def(
      "load_object",
      [](const std::string& source, double scale) {
        meshes::MeshLoadOptions options;
        options.scale = scale;
        return meshes::LoadObject(source, options);
      },
      py::arg("source"), py::arg("scale") = 0.0,
      "Loads a mesh file (OBJ, STL, PLY), a primitive spec ('box:0.06,0.04,0.2', 'sphere:0.035',\n"
      "'cylinder:r,h', 'cone:rb,rt,h') or a bundled YCB name. scale: 0 = metres with a unit\n"
      "check, else a factor (0.001 for millimetres).");

  // Hands.
  py::class_<kinematics::HandModel>(m, "Hand", "A three-fingered hand (URDF + description).")
      .def_property_readonly("name", &kinematics::HandModel::name)
      .def_property_readonly("num_dofs", &kinematics::HandModel::num_dofs)
      .def_property_readonly("num_joints", &kinematics::HandModel::num_joints)
      .def_property_readonly("joint_names", &kinematics::HandModel::joint_names,
                             "every movable URDF joint, mimic ones included")
      .def_property_readonly("dof_names", &kinematics::HandModel::dof_names,
                             "the joint defining each independent variable q_i")
      .def_property_readonly("q_lower", &kinematics::HandModel::q_lower)
      .def_property_readonly("q_upper", &kinematics::HandModel::q_upper)
      .def_property_readonly("link_names",
                             [](const kinematics::HandModel& h) {
                               std::vector<std::string> names;
                               for (const auto& l : h.links()) names.push_back(l.name);
                               return names;
                             })
      .def_property_readonly("root_link", &kinematics::HandModel::root_link_name)
      .def_property_readonly("finger_names",
                             [](const kinematics::HandModel& h) {
                               std::vector<std::string> names;
                               for (const auto& f : h.fingers()) names.push_back(f.name);
                               return names;
                             })
      .def_property_readonly(
          "thumb", [](const kinematics::HandModel& h) { return h.fingers()[h.thumb()].name; },
          "name of the finger opposing the other two")
      .def_property_readonly("pad_names",
                             [](const kinematics::HandModel& h) {
                               std::vector<std::string> names;
                               for (const auto& p : h.pads()) names.push_back(p.name);
                               return names;
                             })
      .def_property_readonly("warnings", &kinematics::HandModel::warnings,
                             "what the loader had to assume (e.g. q = 0 outside a limit)")
      .def("joint_values", &JointValues, py::arg("q"),
           "{joint name: value} of every movable joint for independent variables q.")
      .def("fk", &LinkPoses, py::arg("joints"), py::arg("wrist_pose") = Eigen::Matrix4d::Identity(),
           "{link name: 4x4 pose} for q (array of num_dofs) or {joint name: value} (joints not\n"
           "given are 0), in the frame of wrist_pose (4x4 pose of the hand root link).")
      .def("__repr__", [](const kinematics::HandModel& h) {
        return "<trigrasp.Hand '" + h.name() + "': " + std::to_string(h.num_dofs()) + " dofs, " +
               std::to_string(h.num_joints()) + " joints>";
      });

  m.def("load_hand", &kinematics::LoadHand, py::arg("name_or_path") = "barrett8",
        "Loads a bundled hand ('barrett8', 'bh282', 'bh280', 'sdh', 'kg3') or a hand description\n"
        "JSON.");
  m.def("bundled_hands", &kinematics::BundledHandNames);

  // Planning.
  py::class_<Grasp>(m, "Grasp", "A planned grasp (contract §7 `grasp`), object frame.")
      .def_property_readonly("type",
                             [](const Grasp& g) { return g.j()["type"].get<std::string>(); })
      .def_property_readonly("preform", [](const Grasp& g) { return ToPython(g.j()["preform"]); })
      .def_property_readonly(
          "wrist_pose", [](const Grasp& g) { return Matrix(g.g().X_OH); },
          "4x4 pose of the hand root link in the object frame")
      .def_property_readonly(
          "q", [](const Grasp& g) { return Eigen::VectorXd(g.g().q); },
          "independent joint variables (Hand.dof_names order)")
      .def_property_readonly(
          "joints", [](const Grasp& g) { return ToPython(g.j()["joints"]); },
          "{joint name: value} of every URDF joint, mimic ones included")
      .def_property_readonly("contact_points",
                             [](const Grasp& g) { return ContactRows(g.g(), false); })
      .def_property_readonly(
          "contact_normals", [](const Grasp& g) { return ContactRows(g.g(), true); },
          "(n, 3) unit normals pointing into the object")
      .def_property_readonly("fingers",
                             [](const Grasp& g) {
                               std::vector<std::string> f;
                               for (const auto& c : g.g().contacts) f.push_back(c.finger);
                               return f;
                             })
      .def_property_readonly("links",
                             [](const Grasp& g) {
                               std::vector<std::string> l;
                               for (const auto& c : g.g().contacts) l.push_back(c.link);
                               return l;
                             })
      .def_property_readonly(
          "quality",
          [](const Grasp& g) {
            return Quality{g.g().quality, trigrasp::json::QualityToJson(g.g().quality)};
          })
      .def_property_readonly("max_penetration_m",
                             [](const Grasp& g) { return g.g().max_penetration_m; })
      .def_property_readonly("max_reach_error_m",
                             [](const Grasp& g) { return g.g().max_reach_error_m; })
      .def_property_readonly("max_self_penetration_m",
                             [](const Grasp& g) { return g.g().max_self_penetration_m; })
      .def("to_dict", [](const Grasp& g) { return ToPython(g.j()); });

  py::class_<Plan, std::shared_ptr<Plan>>(m, "Plan", "Result of trigrasp.plan (contract §7).")
      .def_property_readonly("status",
                             [](const Plan& p) { return p.j["status"].get<std::string>(); })
      .def_property_readonly("message", [](const Plan& p) { return p.result.message; })
      .def_property_readonly(
          "success",
          [](const Plan& p) { return p.result.status == planning::PlanStatus::kSuccess; })
      .def_property_readonly("grasp",
                             [](const std::shared_ptr<Plan>& p) -> py::object {
                               if (!p->result.grasp) return py::none();
                               return py::cast(Grasp{p});
                             })
      .def_property_readonly(
          "grasps",
          [](const std::shared_ptr<Plan>& p) {
            py::list out;
            for (size_t i = 0; i < p->result.grasps.size(); ++i) out.append(Grasp{p, i});
            return out;
          },
          "the grasp set, best first (num_grasps of them at most; [grasp] without num_grasps)")
      .def_property_readonly("stats", [](const Plan& p) { return ToPython(p.j["stats"]); })
      .def_property_readonly("object", [](const Plan& p) { return p.object; })
      .def_property_readonly("hand", [](const Plan& p) { return p.hand; })
      .def("to_dict", [](const Plan& p) { return ToPython(p.j); })
      .def(
          "to_json", [](const Plan& p) { return trigrasp::json::Dump(p.j); },
          "the exact text `trigrasp plan` prints (without its final newline)")
      .def(
          "write_page",
          [](const Plan& p, const std::string& path) {
            trigrasp::json::WriteGraspPage(path, p.j, p.object, &p.hand);
          },
          py::arg("path"), "Writes the self-contained HTML viewer page of this plan.")
      .def("__repr__", [](const Plan& p) {
        return "<trigrasp.Plan status=" + p.j["status"].get<std::string>() + ">";
      });

  m.def(
      "plan",
      [](const py::object& object, const py::object& hand, const std::string& planner,
         const py::object& grasp_type, double friction, int cone_edges, double time_limit_ms,
         long max_evaluations, std::uint64_t seed, bool table, int trials, int rounds,
         double perturbation, double j_threshold, const py::object& num_grasps,
         const std::string& stages) {
        return std::const_pointer_cast<Plan>(RunPlan(
            object, hand, planner, grasp_type, friction, cone_edges, time_limit_ms, max_evaluations,
            seed, table, trials, rounds, perturbation, j_threshold, num_grasps, stages));
      },
      py::arg("object"), py::arg("hand") = "barrett8", py::arg("planner") = "optimize",
      py::arg("grasp_type") = py::none(), py::arg("friction") = 0.5, py::arg("cone_edges") = 8,
      py::arg("time_limit_ms") = 0.0, py::arg("max_evaluations") = 0, py::arg("seed") = 1,
      py::arg("table") = false, py::arg("trials") = 20, py::arg("rounds") = 10,
      py::arg("perturbation") = 0.05, py::arg("j_threshold") = 0.1,
      py::arg("num_grasps") = py::none(), py::arg("stages") = "nlopt,ipopt",
      "The best grasp of an object (`trigrasp plan`, same options and JSON). object: an Object\n"
      "or a source string; hand: a Hand or a name/path; grasp_type: None (all the taxonomy\n"
      "allows), a name, a comma list or a list of names. trials/rounds/perturbation/j_threshold\n"
      "configure planner='random'; stages (\"nlopt,ipopt\", \"nlopt\", \"ipopt\" or \"none\")\n"
      "the optimiser's local improvers. time_limit_ms covers the whole call (loading the object\n"
      "and hand given as strings, fitting, planning; stats has load_ms, fit_ms, plan_ms);\n"
      "0 for time_limit_ms / max_evaluations = the planner default / no limit. num_grasps=K: the\n"
      "K best diverse grasps (Plan.grasps, best first; `trigrasp plan --num-grasps K`).");

  AddDatasetBindings(m);

  // Viewer page.
  m.def(
      "write_page",
      [](const py::object& plan, const std::string& path) {
        trigrasp::json::WriteGraspPage(path, FromPython(plan));
      },
      py::arg("plan"), py::arg("path"),
      "Writes the self-contained HTML viewer page for a plan dict (contract §7) to path.");
  m.attr("__version__") = "0.1.0";
}
