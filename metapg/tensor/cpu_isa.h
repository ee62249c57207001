#pragma once

// Which of the CPU's instruction sets oneDNN's products use. On a cluster of mixed CPUs the
// kernels differ by ISA, and so may the last bits of a result: each evaluation records the
// ISA it ran on, and the `engine.isa` setting caps it (ONEDNN_MAX_CPU_ISA's semantics) so
// that every machine computes with the same kernels.

#include <string>
#include <string_view>

namespace metapg {

// The names ONEDNN_MAX_CPU_ISA takes, lowercase: "sse41", "avx", "avx2", "avx2_vnni",
// "avx512_core", "avx512_core_vnni", "avx512_core_bf16", "avx512_core_amx", and "all" (no
// cap). Another name is an InputError listing these.
void CheckCpuIsaName(std::string_view name);
// Caps oneDNN at `name` for this process; must run before the first product. A name the
// CPU cannot reach is fine (oneDNN uses the best the CPU has below it); "all" changes
// nothing. An unknown name is an InputError; a cap oneDNN refuses (products already ran) is
// an InternalError.
void PinMaxCpuIsa(std::string_view name);
// The ISA oneDNN uses in this process, by the names above ("avx2", ...).
std::string EffectiveCpuIsa();
// "2.7.3".
std::string OneDnnVersion();

}  // namespace metapg
