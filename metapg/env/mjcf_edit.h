#pragma once

// Editing MJCF text the way RWRL edits the dm_control XML with lxml before rebuilding a
// perturbed model (realworld_env.Base, each domain's update_physics). Our own asset files
// are the only input, so a small exact-match edit suffices: no general XML parser.

#include <string>
#include <string_view>

namespace metapg {

// In the first element whose start tag begins with `element` (e.g. `<geom name="thigh"`,
// or `<default class="pole">` followed by `child_tag` "geom" to reach its first <geom>),
// sets `attribute` to `value`. Throws InternalError when the element or attribute is absent.
void SetMjcfAttribute(std::string& xml, std::string_view element, std::string_view attribute,
                      std::string_view value, std::string_view child_tag = "");

// A double written so that it parses back to the same double ("%.17g").
std::string FormatExact(double value);

}  // namespace metapg
