#pragma once

// A blend curve (paper §4.4): what `metapg blend A B --out DIR` wrote, read back for the
// report, which draws it over the run's validated Pareto set. The numbers come from
// DIR/curve.csv; DIR/blend.json, when present, names A and B and the run whose settings and
// validation seeds scored the blends.

#include <string>
#include <vector>

#include "metapg/search/evolution.h"

namespace metapg {

struct BlendCurvePoint {
  std::string weight;        // of A, as written ("0.25")
  std::string hash;          // the blend graph's functional hash
  double perf = 0, gen = 0;  // stability-adjusted over the seeds
  double perf_mean = 0, perf_std = 0, gen_mean = 0, gen_std = 0;
  int seeds = 0;
};

struct BlendCurve {
  std::string dir;
  std::string a, b;                     // as given to `metapg blend` ("" when blend.json is absent)
  std::string run;                      // the run A or B named, "" for graph files on a preset
  std::string config_hash;              // that run's config hash, "" when none
  std::vector<std::string> overrides;   // --set KEY=VALUE and seeds=... given to the blend
  std::vector<BlendCurvePoint> points;  // in the order written (the --weights order)
};

// The column header `metapg blend` writes first in curve.csv.
extern const char kBlendCurveHeader[];

// Reads DIR/curve.csv and, if present, DIR/blend.json. Throws InputError naming the file, the
// line and the field on anything malformed, or when DIR holds no curve.csv.
BlendCurve ReadBlendCurve(const std::string& dir);

// Where (perf, gen) lies against the validated front (the entries with on_front): "beyond"
// when it dominates a member, "behind" when a member dominates it, else "on".
std::string PlaceAgainstFront(double perf, double gen, const std::vector<ParetoEntry>& front);
// The same for a blend point: one whose functional hash is a front member's is that member
// ("on"), whatever digits curve.csv kept of its scores.
std::string PlaceAgainstFront(const BlendCurvePoint& point, const std::vector<ParetoEntry>& front);

}  // namespace metapg
