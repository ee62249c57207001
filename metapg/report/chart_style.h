#pragma once

// What every chart of the report shares: the Vega-Lite schema, the title, the size and the
// fonts (large enough to read in a screenshot).

#include <nlohmann/json.hpp>
#include <string>

namespace metapg {

// A Vega-Lite v5 spec with `title`, the plot `width` × `height` in pixels and the report's
// fonts; the caller adds data, marks and encodings.
nlohmann::json ChartBase(const std::string& title, int width = 400, int height = 260);

}  // namespace metapg
