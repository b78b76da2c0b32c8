#pragma once
// Shared by the planning benchmarks: the object sets, statistics, and the header every results
// file starts with (command, commit, machine, load).

#include <string>
#include <vector>

#include "meshes/object_model.h"

namespace trigrasp::benchmarks {

struct ObjectCase {
  std::string source;  // spec, procedural name or mesh path
  std::string name;    // short name for tables
  std::string klass;   // box, sphere, cylinder, cone, procedural, ycb
};

/// The objects the planners are developed on: 3 boxes, 3 spheres, 3 cylinders, 2 cones, the cup,
/// the flask and the 24 bundled YCB scans.
std::vector<ObjectCase> TrainingObjects();

/// meshes::LoadObject(source) with its ray caster and distance field built, as `trigrasp plan`
/// does before it plans: a plan's times then hold planning only, whichever plan runs first.
meshes::ObjectModel LoadObjectForPlanning(const std::string& source);

/// Median / percentile (p in [0, 1], linear interpolation) ignoring NaN; NaN when empty.
double Median(std::vector<double> v);
double Percentile(std::vector<double> v, double p);

/// x with `precision` significant digits; "" for NaN, "inf" / "-inf".
std::string Num(double x, int precision = 4);

/// Markdown lines: the command (argv), the commit of the source tree, the machine (CPU model,
/// cores), the UTC start time and the load average now.
std::string RunHeader(int argc, char** argv);

/// "load average a b c" from /proc/loadavg ("" when unreadable).
std::string LoadAverage();

}  // namespace trigrasp::benchmarks
