#include "metapg/tensor/cpu_isa.h"

#include <dnnl.h>

#include <array>
#include <utility>

#include "metapg/core/error.h"

namespace metapg {
namespace {

constexpr std::array<std::pair<std::string_view, dnnl_cpu_isa_t>, 9> kIsas = {{
    {"sse41", dnnl_cpu_isa_sse41},
    {"avx", dnnl_cpu_isa_avx},
    {"avx2", dnnl_cpu_isa_avx2},
    {"avx2_vnni", dnnl_cpu_isa_avx2_vnni},
    {"avx512_core", dnnl_cpu_isa_avx512_core},
    {"avx512_core_vnni", dnnl_cpu_isa_avx512_core_vnni},
    {"avx512_core_bf16", dnnl_cpu_isa_avx512_core_bf16},
    {"avx512_core_amx", dnnl_cpu_isa_avx512_core_amx},
    {"all", dnnl_cpu_isa_all},
}};

dnnl_cpu_isa_t IsaByName(std::string_view name) {
  for (const auto& [known, isa] : kIsas) {
    if (known == name) return isa;
  }
  std::string list;
  for (const auto& [known, isa] : kIsas) list += (list.empty() ? "" : ", ") + std::string(known);
  throw InputError("unknown CPU ISA '" + std::string(name) + "' (expected one of " + list + ")");
}

}  // namespace

void CheckCpuIsaName(std::string_view name) { IsaByName(name); }

void PinMaxCpuIsa(std::string_view name) {
  const dnnl_cpu_isa_t isa = IsaByName(name);
  if (isa == dnnl_cpu_isa_all) return;
  const dnnl_status_t status = dnnl_set_max_cpu_isa(isa);
  if (status != dnnl_success) {
    throw InternalError("oneDNN refused to cap its ISA at " + std::string(name) + " (status " +
                        std::to_string(static_cast<int>(status)) +
                        "): products ran before the cap was set");
  }
}

std::string EffectiveCpuIsa() {
  const dnnl_cpu_isa_t effective = dnnl_get_effective_cpu_isa();
  for (const auto& [known, isa] : kIsas) {
    if (isa == effective) return std::string(known);
  }
  return "isa_" + std::to_string(static_cast<int>(effective));
}

std::string OneDnnVersion() {
  const dnnl_version_t* v = dnnl_version();
  return std::to_string(v->major) + "." + std::to_string(v->minor) + "." + std::to_string(v->patch);
}

}  // namespace metapg
