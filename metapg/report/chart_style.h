#pragma once

// What every chart of the report shares: the Vega-Lite schema, the title, the size and the
// fonts (large enough to read in a screenshot).

#include <nlohmann/json.hpp>
#include <string>

namespace metapg {

// A Vega-Lite v5 spec with `title`, the plot `width` × `height` in pixels and the report's
// fonts; the caller adds data, marks and encodings.
nlohmann::json ChartBase(const std::string& title, int width = 400, int height = 260);

// A quantitative x or y encoding of a fitness field ("f_perf", ...) whose scale need not
// start at zero (scores cluster far from it).
nlohmann::json FitnessAxis(const std::string& field, const std::string& title);
// The Pareto charts' two axes: "f_perf (stability-adjusted performance)" and the like.
nlohmann::json PerfAxis();
nlohmann::json GenAxis();

// A colour or shape encoding of the rows' "kind" (front, warm start, ...): `domain` mapped to
// `range` in order, no legend title.
nlohmann::json KindScale(const nlohmann::json& domain, const nlohmann::json& range);

}  // namespace metapg
