#include "metapg/tensor/precision.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace metapg {
namespace {

// oneDNN 2.6.3's implementation strings for a bf16 matmul on the three CPU classes metapg has
// run on, and under ONEDNN_MAX_CPU_ISA caps (read with ONEDNN_VERBOSE / impl_info_str).
constexpr const char* kAmxXeon = "brg:avx512_core_amx_bf16";  // Sapphire Rapids
constexpr const char* kZen5 = "brg:avx512_core_bf16";         // also a Xeon capped there
constexpr const char* kSkylakeSp = "gemm:jit";                // also Zen 5 at AVX512_CORE
constexpr const char* kNoBf16 = "none";                       // any CPU capped at AVX2

bool Refused(Precision p, const char* kernel) { return !PrecisionRefusal(p, kernel, "").empty(); }

TEST(PrecisionRuleTest, ClassifiesTheKernelsOfTheThreeCpuClasses) {
  EXPECT_EQ(ClassifyBf16Kernel(kAmxXeon), Bf16KernelClass::kMatrixEngine);
  EXPECT_EQ(ClassifyBf16Kernel(kZen5), Bf16KernelClass::kNativeDotProduct);
  EXPECT_EQ(ClassifyBf16Kernel(kSkylakeSp), Bf16KernelClass::kEmulated);
  EXPECT_EQ(ClassifyBf16Kernel("ref:any"), Bf16KernelClass::kEmulated);
  // a brgemm kernel for plain AVX-512 (no bf16 dot product) is emulation too
  EXPECT_EQ(ClassifyBf16Kernel("brg:avx512_core"), Bf16KernelClass::kEmulated);
  EXPECT_EQ(ClassifyBf16Kernel(kNoBf16), Bf16KernelClass::kNone);
  EXPECT_EQ(ClassifyBf16Kernel(""), Bf16KernelClass::kNone);
}

TEST(PrecisionRuleTest, Bf16RunsOnNativeKernelsOnly) {
  EXPECT_FALSE(Refused(Precision::kBf16, kAmxXeon));
  EXPECT_FALSE(Refused(Precision::kBf16, kZen5));
  EXPECT_TRUE(Refused(Precision::kBf16, kSkylakeSp));
  EXPECT_TRUE(Refused(Precision::kBf16, "ref:any"));
  EXPECT_TRUE(Refused(Precision::kBf16, kNoBf16));
}

TEST(PrecisionRuleTest, Bf16x3RunsOnlyWhereItIsFasterThanF32) {
  EXPECT_FALSE(Refused(Precision::kBf16x3, kAmxXeon));
  EXPECT_TRUE(Refused(Precision::kBf16x3, kZen5));
  EXPECT_TRUE(Refused(Precision::kBf16x3, kSkylakeSp));
  EXPECT_TRUE(Refused(Precision::kBf16x3, kNoBf16));
  for (const char* kernel : {kAmxXeon, kZen5, kSkylakeSp, kNoBf16}) {
    EXPECT_EQ(PrecisionRefusal(Precision::kF32, kernel, "AVX2"), "") << kernel;
  }
}

TEST(PrecisionRuleTest, TheRefusalNamesTheKernelTheMissingFeatureAndTheChoice) {
  const std::string x3 = PrecisionRefusal(Precision::kBf16x3, kZen5, "");
  EXPECT_NE(x3.find("'brg:avx512_core_bf16'"), std::string::npos) << x3;
  EXPECT_NE(x3.find("amx_bf16"), std::string::npos) << x3;
  // where bf16 runs, the refusal of bf16x3 offers it
  EXPECT_NE(x3.find("set engine.precision = \"bf16\""), std::string::npos) << x3;
  EXPECT_NE(x3.find("--set engine.precision=bf16"), std::string::npos) << x3;

  const std::string emulated = PrecisionRefusal(Precision::kBf16, kSkylakeSp, "AVX512_CORE");
  EXPECT_NE(emulated.find("'gemm:jit'"), std::string::npos) << emulated;
  EXPECT_NE(emulated.find("avx512_bf16"), std::string::npos) << emulated;
  EXPECT_NE(emulated.find("ONEDNN_MAX_CPU_ISA=AVX512_CORE"), std::string::npos) << emulated;
  EXPECT_NE(emulated.find("--set engine.precision=f32"), std::string::npos) << emulated;

  const std::string none = PrecisionRefusal(Precision::kBf16, kNoBf16, "");
  EXPECT_NE(none.find("no bf16 matmul"), std::string::npos) << none;
  EXPECT_EQ(none.find("ONEDNN_MAX_CPU_ISA"), std::string::npos) << none;
  for (const std::string& line : {x3, emulated, none}) {
    EXPECT_EQ(line.find('\n'), std::string::npos) << line;
  }
}

// The rule applied to this process: what /proc/cpuinfo promises must be what the rule grants
// (a test of the whole chain, kernel query included, on whatever CPU runs it).
TEST(PrecisionRuleTest, ThisMachinesCpuFeaturesDecideAsTheRuleSays) {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::stringstream text;
  text << cpuinfo.rdbuf();
  const std::string flags = " " + text.str() + " ";
  auto has = [&](const char* flag) {
    return flags.find(std::string(" ") + flag + " ") != std::string::npos ||
           flags.find(std::string(" ") + flag + "\n") != std::string::npos;
  };
  if (std::getenv("ONEDNN_MAX_CPU_ISA") != nullptr) GTEST_SKIP() << "ISA capped by the caller";
  const Bf16KernelClass here = ClassifyBf16Kernel(Bf16MatmulKernelHere());
  if (has("avx512_bf16") || has("amx_bf16")) {
    // AMX kernels need the tile permission the kernel may deny; AVX512_BF16 is then used
    EXPECT_TRUE(here == Bf16KernelClass::kMatrixEngine ||
                here == Bf16KernelClass::kNativeDotProduct)
        << Bf16MatmulKernelHere();
    EXPECT_EQ(PrecisionUnsupportedReason(Precision::kBf16), "");
  } else {
    EXPECT_NE(here, Bf16KernelClass::kMatrixEngine) << Bf16MatmulKernelHere();
    EXPECT_NE(here, Bf16KernelClass::kNativeDotProduct) << Bf16MatmulKernelHere();
    EXPECT_NE(PrecisionUnsupportedReason(Precision::kBf16), "");
  }
  if (!has("amx_bf16")) {
    EXPECT_NE(PrecisionUnsupportedReason(Precision::kBf16x3), "");
  }
}

}  // namespace
}  // namespace metapg
