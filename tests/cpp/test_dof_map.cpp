// Tests for assembly/dof_map: numbering of free equations, expand/restrict, validation.

#include <gtest/gtest.h>

#include <string>

#include "elastoslide/assembly/dof_map.hpp"
#include "elastoslide/error.hpp"
#include "input_error_message.hpp"

namespace es = elastoslide;
using elastoslide::testing::input_error_message;

TEST(DofMap, Unconstrained) {
  const es::DofMap map(4);
  EXPECT_EQ(map.num_nodes(), 4);
  EXPECT_EQ(map.num_dofs(), 12);
  EXPECT_EQ(map.num_free(), 12);
  EXPECT_EQ(map.num_constrained(), 0);
  for (es::Index d = 0; d < 12; ++d) {
    EXPECT_EQ(map.equation(d), d);
    EXPECT_EQ(map.free_to_global()[d], d);
  }
}

TEST(DofMap, NodeComponentConstraints) {
  // Node 1 fully clamped, node 3 u_Y = 0; a repeated entry counts once.
  const es::DofMap map(4, {{1, 0}, {1, 1}, {1, 2}, {3, 1}, {3, 1}});
  ASSERT_EQ(map.num_free(), 8);
  ASSERT_EQ(map.num_constrained(), 4);
  const std::vector<es::Index> expected_free{0, 1, 2, 6, 7, 8, 9, 11};
  EXPECT_EQ(map.free_to_global(), expected_free);
  EXPECT_EQ(map.constrained_dofs(), (std::vector<es::Index>{3, 4, 5, 10}));
  for (es::Index eq = 0; eq < map.num_free(); ++eq) EXPECT_EQ(map.equation(expected_free[eq]), eq);
  EXPECT_EQ(map.equation(1, 2), es::DofMap::constrained);
  EXPECT_EQ(map.equation(3, 1), -1);
  EXPECT_EQ(map.equation(3, 2), 7);
  EXPECT_TRUE(map.is_constrained(10));
  EXPECT_FALSE(map.is_constrained(11));
  EXPECT_EQ(map.global_to_free().size(), 12u);
}

TEST(DofMap, FromGlobalDofsMatchesPairs) {
  const es::DofMap a(4, {{1, 0}, {1, 1}, {1, 2}, {3, 1}});
  const es::DofMap b = es::DofMap::from_global_dofs(4, {10, 5, 4, 3});
  EXPECT_EQ(a.global_to_free(), b.global_to_free());
  EXPECT_EQ(a.free_to_global(), b.free_to_global());
}

TEST(DofMap, NodeComponentsHelper) {
  const auto pairs = es::node_components({2, 5}, {0, 2});
  ASSERT_EQ(pairs.size(), 4u);
  EXPECT_EQ(pairs[0], es::NodeComponent(2, 0));
  EXPECT_EQ(pairs[3], es::NodeComponent(5, 2));
  const es::DofMap map(6, es::node_components({0, 1, 2, 3, 4, 5}, {1}));
  EXPECT_EQ(map.num_free(), 12);
  EXPECT_EQ(map.equation(5, 2), 11);
}

TEST(DofMap, ExpandRestrictRoundTrip) {
  const es::DofMap map(3, {{0, 1}, {2, 0}});
  es::VecX free(7);
  free << 1, 2, 3, 4, 5, 6, 7;
  const es::VecX full = map.expand(free);
  ASSERT_EQ(full.size(), 9);
  es::VecX expected(9);
  expected << 1, 0, 2, 3, 4, 5, 0, 6, 7;
  EXPECT_EQ((full - expected).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((map.restrict(full) - free).cwiseAbs().maxCoeff(), 0.0);

  // Out-parameter forms reuse storage of the right size.
  es::VecX out(9);
  const double* storage = out.data();
  map.expand(free, out);
  EXPECT_EQ(out.data(), storage);
  EXPECT_EQ((out - expected).cwiseAbs().maxCoeff(), 0.0);
  es::VecX back;
  map.restrict(expected * 2, back);
  EXPECT_EQ((back - 2 * free).cwiseAbs().maxCoeff(), 0.0);
}

TEST(DofMap, Validation) {
  std::string m = input_error_message([] { es::DofMap(3, {{0, 0}, {3, 1}}); });
  EXPECT_NE(m.find("constraint 1"), std::string::npos) << m;
  EXPECT_NE(m.find("node 3"), std::string::npos) << m;
  m = input_error_message([] { es::DofMap(3, {{1, 3}}); });
  EXPECT_NE(m.find("component 3"), std::string::npos) << m;
  m = input_error_message([] { es::DofMap(3, {{-1, 0}}); });
  EXPECT_NE(m.find("node -1"), std::string::npos) << m;
  m = input_error_message([] { es::DofMap::from_global_dofs(3, {9}); });
  EXPECT_NE(m.find("out of range [0, 9)"), std::string::npos) << m;
  EXPECT_THROW(es::DofMap(-1), es::InputError);

  const es::DofMap map(2, {{0, 0}});
  EXPECT_THROW(map.expand(es::VecX::Zero(6)), es::InputError);
  EXPECT_THROW(map.restrict(es::VecX::Zero(5)), es::InputError);
}
