// One parameterised suite over every registered law (STYLE 8): the contract of ControlLaw.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "wmr/control/registry.hpp"
#include "wmr/trajectory/trajectory.hpp"

namespace wmr::control {
namespace {

class EveryLaw : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { law_ = make_law(GetParam()); }

  /// A start on the reference: for tracking, the eight at t = 5 s; for posture, a goal at
  /// (0.5, −0.2, 0.3) with the robot somewhere else.
  LawInput input() const {
    LawInput in;
    in.t = 0.0;
    in.dt = 0.05;
    if (law_->kind() == LawKind::kTracking) {
      in.reference = trajectory::paper_eight().sample(5.0);
      in.pose = in.reference.pose;
      in.velocity = in.reference.feedforward;
    } else {
      in.reference = goal_reference({0.5, -0.2, 0.3});
      in.pose = {-0.5, -1.0, 0.1};
    }
    return in;
  }
  LawStart start(const LawInput& in) const { return {in.pose, in.reference, std::nullopt}; }

  std::unique_ptr<ControlLaw> law_;
};

TEST_P(EveryLaw, NameAndKindMatchTheRegistry) {
  const auto& d = find_law(GetParam());
  EXPECT_EQ(law_->name(), d.name);
  EXPECT_EQ(law_->kind(), d.kind);
  EXPECT_FALSE(d.params().empty()) << "every law has parameters with paper defaults";
}

TEST_P(EveryLaw, StepBeforeResetIsRefusedWithZeroCommand) {
  const LawOutput out = law_->step(input());
  EXPECT_EQ(out.status, LawStatus::kNotReset);
  EXPECT_EQ(out.command, Twist2{});
}

TEST_P(EveryLaw, ZeroErrorGivesPureFeedforward) {
  LawInput in = input();
  if (law_->kind() == LawKind::kPosture) in.pose = in.reference.pose;  // at the goal
  law_->reset(start(in));
  const LawOutput out = law_->step(in);
  ASSERT_EQ(out.status, LawStatus::kOk);
  EXPECT_NEAR(out.command.v, in.reference.feedforward.v, 1e-9);
  EXPECT_NEAR(out.command.omega, in.reference.feedforward.omega, 1e-9);
}

TEST_P(EveryLaw, OutputsAreFiniteAlongARun) {
  LawInput in = input();
  law_->reset(start(in));
  for (int k = 0; k < 200; ++k) {
    in.t = k * in.dt;
    in.pose.x += 0.003;  // an arbitrary drift: the law must stay finite
    in.pose.theta += 0.01;
    const LawOutput out = law_->step(in);
    ASSERT_TRUE(is_finite(out.command)) << "step " << k;
    ASSERT_TRUE(std::isfinite(out.internals.xi));
    for (double e : out.internals.error) ASSERT_TRUE(std::isfinite(e));
  }
}

TEST_P(EveryLaw, NonFiniteInputGivesErrorStatusAndZeroCommand) {
  const double bad[] = {std::numeric_limits<double>::quiet_NaN(),
                        std::numeric_limits<double>::infinity()};
  for (double b : bad) {
    LawInput in = input();
    law_->reset(start(in));
    for (int field = 0; field < 5; ++field) {
      LawInput x = in;
      switch (field) {
        case 0:
          x.pose.x = b;
          break;
        case 1:
          x.pose.theta = b;
          break;
        case 2:
          x.reference.pose.y = b;
          break;
        case 3:
          x.reference.feedforward.v = b;
          break;
        case 4:
          x.dt = b;
          break;
      }
      const LawOutput out = law_->step(x);
      EXPECT_EQ(out.status, LawStatus::kInvalidInput) << "field " << field;
      EXPECT_EQ(out.command, Twist2{}) << "field " << field;
    }
  }
}

TEST_P(EveryLaw, ResetTwiceIsHarmless) {
  const LawInput in = input();
  law_->reset(start(in));
  const LawOutput once = law_->step(in);
  law_->reset(start(in));
  law_->reset(start(in));
  const LawOutput twice = law_->step(in);
  EXPECT_EQ(once.command, twice.command);
  EXPECT_EQ(once.status, twice.status);
}

TEST_P(EveryLaw, NaNGainIsRejectedByName) {
  const auto specs = find_law(GetParam()).params();
  ASSERT_FALSE(specs.empty());
  ParamMap bad{{specs.front().name, std::numeric_limits<double>::quiet_NaN()}};
  try {
    (void)make_law(GetParam(), bad);
    FAIL() << "NaN accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(specs.front().name), std::string::npos) << e.what();
  }
}

TEST_P(EveryLaw, UnknownParameterIsRejectedListingTheKnownOnes) {
  try {
    (void)make_law(GetParam(), {{"no_such_gain", 1.0}});
    FAIL() << "unknown parameter accepted";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("no_such_gain"), std::string::npos) << msg;
    EXPECT_NE(msg.find(find_law(GetParam()).params().front().name), std::string::npos) << msg;
  }
}

std::vector<std::string> law_names() {
  std::vector<std::string> names;
  for (const auto& d : registered_laws()) names.emplace_back(d.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryLaw, ::testing::ValuesIn(law_names()),
                         [](const auto& p) { return p.param; });

TEST(Registry, UnknownLawNamesTheAvailableOnes) {
  try {
    (void)make_law("pid");
    FAIL();
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("'pid'"), std::string::npos);
    EXPECT_NE(msg.find("nonlinear"), std::string::npos);
  }
}

TEST_P(EveryLaw, AfterLostReportsTheStateAdvancesOverTheTimeThatElapsed) {
  // Step k, two reports lost, step k + 3: the law must see the previous command held 3 periods,
  // exactly as if that step had planned a hold of 3 periods (ξ, x_d advance over 150 ms).
  LawInput first = input();
  first.t = 1.0;  // sin t != 0: the smooth law's x_d moves
  LawInput later = first;
  later.t = first.t + 3.0 * first.dt;
  later.pose.x += 0.01;
  auto lost = make_law(GetParam());
  lost->reset(start(first));
  (void)lost->step(first);
  LawInput told = later;
  told.elapsed_s = 3.0 * first.dt;
  const LawOutput a = lost->step(told);
  auto planned = make_law(GetParam());
  planned->reset(start(first));
  LawInput long_hold = first;
  long_hold.dt = 3.0 * first.dt;
  (void)planned->step(long_hold);
  const LawOutput b = planned->step(later);
  ASSERT_EQ(a.status, LawStatus::kOk);
  EXPECT_EQ(a.command, b.command);
  EXPECT_EQ(a.internals.xi, b.internals.xi);
  EXPECT_EQ(a.internals.error, b.internals.error);
}

TEST_P(EveryLaw, ElapsedTimeNotAboveZeroOrNotFiniteIsInvalidInput) {
  for (const double bad : {0.0, -0.05, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    LawInput in = input();
    law_->reset(start(in));
    in.elapsed_s = bad;
    const LawOutput out = law_->step(in);
    EXPECT_EQ(out.status, LawStatus::kInvalidInput) << bad;
    EXPECT_EQ(out.command, Twist2{}) << bad;
  }
}

}  // namespace
}  // namespace wmr::control
