// kernel_isa: every compiled variant of the hex8 kernels this CPU runs gives the baseline's
// element (energy, force, tangent) to rounding, for both elements and laws, with a fibre
// stress; the choice follows ELASTOSLIDE_ISA's rules; the variants share the core's layout.
#include <gtest/gtest.h>

#include "elastoslide/element/hex8_kernel.hpp"
#include "elastoslide/element/kernel_isa.hpp"
#include "elastoslide/error.hpp"
#include "distorted_element.hpp"

using namespace elastoslide;

namespace {

template <class Law>
ElementResult evaluate(const ElastoslideHex8Kernels& kernels, bool stabilized, const Law& law,
                       const hex8::Geometry& geo, const Mat83& u, const FibreStress* fibre) {
  ElementResult r;
  const ElementOutput out(r, true);
  const bool ok = stabilized
                      ? stabilized_element(law, law.with_constants(stabilization_constants(law.constants())),
                                           stabilization_parameter(geo, law.constants().poisson), geo, u, out, fibre,
                                           kernels)
                      : plain_element(law, geo, u, out, fibre, kernels);
  EXPECT_TRUE(ok);
  return r;
}

template <class Law>
void expect_same_as_baseline(const ElastoslideHex8Kernels& variant, const Law& law) {
  const Mat83 x = elastoslide::testing::distorted_element();
  const hex8::Geometry geo = hex8::geometry(x);
  const Mat83 u = elastoslide::testing::finite_displacement(x);
  const FibreStress fibre = {1e5, -2e5, 3e5, 0, 4e5, -1e5, 2e5, 5e4};
  const ElastoslideHex8Kernels& baseline = hex8_kernels("baseline");
  for (bool stabilized : {false, true})
    for (const FibreStress* f : {static_cast<const FibreStress*>(nullptr), &fibre}) {
      const ElementResult a = evaluate(baseline, stabilized, law, geo, u, f);
      const ElementResult b = evaluate(variant, stabilized, law, geo, u, f);
      SCOPED_TRACE(std::string(variant.isa) + (stabilized ? " stabilized" : " plain") + (f ? " with fibre" : ""));
      // Different instructions (FMA contraction, vector widths) round differently: 1e-12.
      EXPECT_NEAR(b.energy, a.energy, 1e-12 * std::abs(a.energy));
      EXPECT_LE((b.force - a.force).norm(), 1e-12 * a.force.norm());
      EXPECT_LE((b.tangent - a.tangent).norm(), 1e-12 * a.tangent.norm());
      EXPECT_GT(a.tangent.norm(), 0.0);
    }
}

}  // namespace

TEST(KernelIsa, EveryRunnableVariantMatchesTheBaseline) {
  const ElasticConstants k(1.7e8, 0.48, 1.7e3);
  int compared = 0;
  for (const std::string& isa : compiled_kernel_isas()) {
    if (!cpu_supports_isa(isa)) continue;
    expect_same_as_baseline(hex8_kernels(isa), StVenantKirchhoff(k));
    expect_same_as_baseline(hex8_kernels(isa), NeoHookean(k));
    ++compared;
  }
  EXPECT_GE(compared, 1);  // the baseline at least
}

TEST(KernelIsa, BaselineIsTheFirstCompiledAndRunsHere) {
  const std::vector<std::string> isas = compiled_kernel_isas();
  ASSERT_FALSE(isas.empty());
  EXPECT_EQ(std::string(hex8_kernels("baseline").isa), isas.front());
  EXPECT_TRUE(cpu_supports_isa(isas.front()));
}

TEST(KernelIsa, ActiveIsTheWidestSupportedUnlessForced) {
  std::string widest;
  for (const std::string& isa : compiled_kernel_isas())
    if (cpu_supports_isa(isa)) widest = isa;
  const char* forced = std::getenv("ELASTOSLIDE_ISA");
  const std::string expected = forced && *forced ? std::string(hex8_kernels(forced).isa) : widest;
  EXPECT_EQ(std::string(active_hex8_kernels().isa), expected);
}

TEST(KernelIsa, UnknownOrUnrunnableIsaIsANamedError) {
  try {
    hex8_kernels("pentium-mmx");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'pentium-mmx' is not compiled in"), std::string::npos) << e.what();
  }
  for (const std::string& isa : compiled_kernel_isas()) {
    if (!cpu_supports_isa(isa)) {
      EXPECT_THROW(hex8_kernels(isa), InputError) << isa;
    }
  }
}
