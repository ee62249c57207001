#include "metapg/env/cartpole_v1.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "metapg/core/error.h"
#include "metapg/env/registry.h"

namespace metapg {
namespace {

// An implementation of CartPoleEnv.step written in the test from Gymnasium's equations
// (cartpole.py at 3f0476a8cc), on a plain array [x, x_dot, theta, theta_dot].
using Vec4 = std::array<double, 4>;
struct Reference {
  double half_length = 0.5;
  double cart_mass = 1.0;
  // returns whether the new state is terminal.
  bool Step(Vec4& s, int action) const {
    const double g = 9.8, pole_mass = 0.1, tau = 0.02;
    const double m = pole_mass + cart_mass, ml = pole_mass * half_length;
    const double f = action == 1 ? 10.0 : -10.0;
    const double c = std::cos(s[2]), sn = std::sin(s[2]);
    const double tmp = (f + ml * (s[3] * s[3]) * sn) / m;
    const double theta_acc =
        (g * sn - c * tmp) / (half_length * (4.0 / 3.0 - pole_mass * (c * c) / m));
    const double x_acc = tmp - ml * theta_acc * c / m;
    const Vec4 derivative = {s[1], x_acc, s[3], theta_acc};
    for (int k = 0; k < 4; ++k) s[k] += tau * derivative[k];
    const double limit = 12.0 * 2.0 * std::numbers::pi / 360.0;
    return std::abs(s[0]) > 2.4 || std::abs(s[2]) > limit;
  }
};

// Printed by metapg/env/gymnasium_reference.py from Gymnasium's own CartPoleEnv: the actions
// of a linear feedback policy from [0.03, -0.02, 0.04, 0.01], 500 steps without termination.
const char kBalancedActions[] =
    "1010101010101010101010110100110100101100110010110010110010110011001011001011001011001100"
    "1011001011001011001100101011001100101100101100101100110010101100110010101100110010110010"
    "1100101011001100101100101100101100110010101100101100110010101100110010101100101100110010"
    "1011001011001100101011001011001011001010110010110010110011001010110010101100101100101100"
    "1011001011001011001010110011001010101100110010101100101011001100101010110011001010110010"
    "101100101100101011001100101010110010110010110010101100101011";
const Vec4 kBalancedStart = {0.03, -0.02, 0.04, 0.01};
// The same with length = 1.0 (pole_half_length) and masscart = 2.0 (cart_mass).
const char kPerturbedActions[] =
    "1101010110100110011001010101011001010101010101010101010101010101010101010101010101010100"
    "1010101010101010110010101010101011001010101011001010101100101010101100101010101100101010"
    "1010110010101011001010101100101010101011001010101011001010101011001010101011001010101010"
    "1100101010101011001010101010110010101010110010101010101011001010101010110010101010101011"
    "0010101010101010110010101010101011001010101010101011001010101010101100101010101010101100"
    "101010101010101011001010101010101010110010101010101010110010";

// Every 50th transition of those two episodes, from Gymnasium's own state: numpy's cos/sin
// differ from the C library's in the last bits, and CartPole is unstable, so after 500 steps
// open-loop the end states differ; one step from the same state agrees to rounding.
struct GymTransition {
  Vec4 state;
  int action;
  Vec4 next;
};
const GymTransition kBalancedTransitions[] = {
    {{0.029999999999999999, -0.02, 0.040000000000000001, 0.01},
     1,
     {0.029599999999999998, 0.17452614664163979, 0.0402, -0.26979895545814281}},
    {{0.15431168361727429, -0.030945332616112126, -0.0044147046389340985, 0.25144810514223415},
     1,
     {0.15369277696495204, 0.16423938044469835, 0.00061425746391058442, -0.042624030344978303}},
    {{0.29114557349209874, -0.030911125592462563, -0.0041132652964183626, 0.2506927144511969},
     1,
     {0.29052735098024951, 0.164269321378885, 0.00090058899260557577, -0.043284775910079398}},
    {{0.42030638133864884, 0.35949728366302958, 0.0049881536980199131, -0.33831739535561711},
     0,
     {0.42749632701190943, 0.16430470858287949, -0.0017781942090924294, -0.044065664161182239}},
    {{0.55739975268917075, -0.030714642808170267, -0.00043516093964678093, 0.24635334796474645},
     1,
     {0.55678545983300731, 0.16441352078579755, 0.0044919060196481481, -0.046466807025584145}},
    {{0.68674236938486999, 0.35969617472583604, 0.0046549962087628089, -0.34270475046699456},
     0,
     {0.69393629287938674, 0.16450830786485574, -0.0021990988005770821, -0.048557558369906606}},
    {{0.82405806087611078, -0.030304585326482836, -0.0056730444622614604, 0.23731377516171714},
     1,
     {0.82345196916958108, 0.16489795253300676, -0.00092676895902711696, -0.057153186049830884}},
    {{0.94593093034946252, 0.35981328521149936, 0.0037306284029618841, -0.34528646617533393},
     0,
     {0.95312719605369245, 0.16463846450153968, -0.003175100920544795, -0.051429470173803227}},
    {{1.0756723944340263, -0.030015167931792514, 2.1479752865285551e-05, 0.23092156105767264},
     1,
     {1.0750720910753904, 0.16510647634750886, 0.0046399109740187386, -0.061754590246418606}},
    {{1.1978300070279606, 0.36017316345749628, 0.0031431409645987299, -0.35322486893059118},
     0,
     {1.2050334702971106, 0.16500665897209632, -0.0039213564140130937, -0.059552476365739959}},
};
const GymTransition kPerturbedTransitions[] = {
    {{0.029999999999999999, -0.02, 0.040000000000000001, 0.01},
     1,
     {0.029599999999999998, 0.078469543186527171, 0.0402, -0.057914651415691569}},
    {{0.17049105659554714, 0.17306452924678639, -0.00030711755545927491, -0.044329946310444818},
     0,
     {0.17395234718048286, 0.074301326342776794, -0.0011937164816681713, 0.029697306094320974}},
    {{0.27118964436778364, -0.022403822468927345, -0.0049575415790054107, 0.060490765034811683},
     1,
     {0.27074156791840509, 0.076397489268647437, -0.0037477262783091768, -0.014338063799173323}},
    {{0.31432674444831865, -0.021905931157627886, -0.00082968660897405353, 0.050030388856615746},
     1,
     {0.31388862582516608, 0.076865519279240416, 0.0001709211681582615, -0.024170137391458943}},
    {{0.35761948039862257, -0.021891535958864727, 2.8557031453906121e-05, 0.049727939854129544},
     1,
     {0.35718164967944527, 0.07687368890376868, 0.001023115828536497, -0.02434178087901856}},
    {{0.40094358607413061, -0.021837990691770337, 0.00022780116281997335, 0.04860307876566948},
     1,
     {0.40050682626029521, 0.076925788081012025, 0.0011998627381333629, -0.025436266621327905}},
    {{0.44431814696938965, -0.021794003578460314, -0.00063290017045817865, 0.047679042420723072},
     1,
     {0.44388226689782045, 0.076976020019179553, 0.00032068067795628285, -0.02649149676001103}},
    {{0.48379184007669385, -0.021728734382238851, 0.00042424856777920474, 0.046307865126027734},
     1,
     {0.48335726538904905, 0.077033618226719419, 0.0013504058702997594, -0.027701528127126646}},
    {{0.52331955307235456, -0.0216906902261218, 0.00034656503405833521, 0.045508648593934178},
     1,
     {0.52288573926783211, 0.077072226336961716, 0.0012567380059370188, -0.028512589321085677}},
    {{0.56287198914970138, -0.021636234533700491, -0.00025049104966009953, 0.044364675799671904},
     1,
     {0.56243926445902737, 0.07713101522799766, 0.0006368024663333386, -0.029747581381556656}},
};

struct Buffers {
  explicit Buffers(int n)
      : obs(4 * n), rewards(n), actions(n), faults(n), truncated(n), terminated(n) {}
  StepOutput out() {
    return {obs.data(), rewards.data(), faults.data(), truncated.data(), terminated.data()};
  }
  std::vector<float> obs, rewards, actions;
  std::vector<uint8_t> faults, truncated, terminated;
};

CartpoleV1State ToState(const Vec4& s) {
  return {.x = s[0], .x_dot = s[1], .theta = s[2], .theta_dot = s[3]};
}

// Replays `actions` from `start` on the env and on Reference, checking every step; returns
// the env's last state.
CartpoleV1State Replay(const std::string& actions, const Vec4& start, const EnvParams& params) {
  auto env = MakeBatchedEnv("cartpole_v1", {Seeded(1, params)});
  auto& cartpole = dynamic_cast<CartpoleV1Env&>(*env);
  Buffers b(1);
  env->ResetAll(b.obs.data());
  cartpole.SetStateForTest(0, ToState(start));
  const Reference ref{.half_length = params.at("pole_half_length"),
                      .cart_mass = params.at("cart_mass")};
  Vec4 s = start;
  for (size_t t = 0; t < actions.size(); ++t) {
    const int a = actions[t] - '0';
    const bool terminal = ref.Step(s, a);
    b.actions[0] = static_cast<float>(a);
    env->Step(b.actions.data(), b.out());
    const CartpoleV1State& e = cartpole.state(0);
    EXPECT_NEAR(e.x, s[0], 1e-12) << "step " << t + 1;
    EXPECT_NEAR(e.x_dot, s[1], 1e-12) << "step " << t + 1;
    EXPECT_NEAR(e.theta, s[2], 1e-12) << "step " << t + 1;
    EXPECT_NEAR(e.theta_dot, s[3], 1e-12) << "step " << t + 1;
    for (int k = 0; k < 4; ++k) EXPECT_EQ(b.obs[k], static_cast<float>(s[k])) << "step " << t + 1;
    EXPECT_EQ(b.rewards[0], 1.0f);
    EXPECT_EQ(b.terminated[0], terminal ? 1 : 0) << "step " << t + 1;
    EXPECT_EQ(b.faults[0], kFaultNone);
    if (terminal) break;
  }
  return cartpole.state(0);
}

const EnvParams kDefaults = {{"pole_half_length", 0.5}, {"cart_mass", 1.0}};

void ExpectState(const CartpoleV1State& got, const Vec4& want, double tol) {
  EXPECT_NEAR(got.x, want[0], tol);
  EXPECT_NEAR(got.x_dot, want[1], tol);
  EXPECT_NEAR(got.theta, want[2], tol);
  EXPECT_NEAR(got.theta_dot, want[3], tol);
}

// One env step from each of `transitions`' states equals Gymnasium's next state.
void ExpectGymnasiumTransitions(const GymTransition* transitions, size_t count,
                                const EnvParams& params) {
  auto env =
      MakeBatchedEnv("cartpole_v1", std::vector<EnvInstanceConfig>(count, Seeded(1, params)));
  auto& cartpole = dynamic_cast<CartpoleV1Env&>(*env);
  Buffers b(static_cast<int>(count));
  env->ResetAll(b.obs.data());
  for (size_t i = 0; i < count; ++i) {
    cartpole.SetStateForTest(i, ToState(transitions[i].state));
    b.actions[i] = static_cast<float>(transitions[i].action);
  }
  env->Step(b.actions.data(), b.out());
  for (size_t i = 0; i < count; ++i) {
    SCOPED_TRACE("transition " + std::to_string(i));
    ExpectState(cartpole.state(i), transitions[i].next, 1e-14);
    EXPECT_EQ(b.terminated[i], 0);
  }
}

TEST(CartpoleV1Test, StepsMatchGymnasiumsTransitions) {
  ExpectGymnasiumTransitions(kBalancedTransitions, std::size(kBalancedTransitions), kDefaults);
  // pole_half_length and cart_mass act as Gymnasium's `length` and `masscart` do.
  ExpectGymnasiumTransitions(kPerturbedTransitions, std::size(kPerturbedTransitions),
                             {{"pole_half_length", 1.0}, {"cart_mass", 2.0}});
}

TEST(CartpoleV1Test, FullEpisodesWithFixedActionsMatchTheReference) {
  ASSERT_EQ(sizeof(kBalancedActions) - 1, 500u);
  ASSERT_EQ(sizeof(kPerturbedActions) - 1, 500u);
  // Replay checks all 500 steps (or up to the reference's termination) to 1e-12.
  Replay(kBalancedActions, kBalancedStart, kDefaults);
  Replay(kPerturbedActions, kBalancedStart, {{"pole_half_length", 1.0}, {"cart_mass", 2.0}});
  std::string cycle;
  for (int t = 0; t < 500; ++t) cycle += static_cast<char>('0' + (t / 3) % 2);
  for (const std::string& actions : {std::string(500, '0'), cycle}) {
    Replay(actions, kBalancedStart, kDefaults);
    Replay(actions, {0.0, 0.5, -0.1, 0.3}, {{"pole_half_length", 2.0}, {"cart_mass", 0.25}});
  }
}

TEST(CartpoleV1Test, EachParameterChangesTheDynamics) {
  for (const auto& [name, value] : std::vector<std::pair<std::string, double>>{
           {"pole_half_length", 0.25}, {"cart_mass", 4.0}}) {
    EnvParams params = kDefaults;
    params[name] = value;
    auto env = MakeBatchedEnv("cartpole_v1", {Seeded(5, kDefaults), Seeded(5, params)});
    Buffers b(2);
    env->ResetAll(b.obs.data());
    ASSERT_EQ(b.obs[2], b.obs[6]);  // same seed, same start
    b.actions = {1.0f, 1.0f};
    env->Step(b.actions.data(), b.out());
    // theta_dot; x_dot hardly moves with the half-length, whose effect on the pole's
    // angular acceleration its own factor in x_acc cancels.
    EXPECT_GT(std::abs(b.obs[3] - b.obs[7]), 0.01) << name;
  }
}

TEST(CartpoleV1Test, ConstantPushTerminatesExactlyWhereTheReferenceDoes) {
  // action 1 throughout: Gymnasium's CartPoleEnv terminates on the 10th step from this state
  // (gymnasium_reference.py, "constant push"); the reference must agree, and so must the env.
  Vec4 s = kBalancedStart;
  int steps = 1;
  while (!Reference{}.Step(s, 1)) ++steps;
  EXPECT_EQ(steps, 10);
  auto env = MakeBatchedEnv("cartpole_v1", {Seeded(1)});
  auto& cartpole = dynamic_cast<CartpoleV1Env&>(*env);
  Buffers b(1);
  env->ResetAll(b.obs.data());
  cartpole.SetStateForTest(0, ToState(kBalancedStart));
  b.actions[0] = 1.0f;
  double ret = 0.0;
  for (int t = 1; t <= steps; ++t) {
    env->Step(b.actions.data(), b.out());
    ret += b.rewards[0];
    ASSERT_EQ(b.terminated[0], t == steps ? 1 : 0) << "step " << t;
    EXPECT_EQ(b.truncated[0], 0);
  }
  EXPECT_EQ(ret, steps);  // the terminal step is rewarded too
  ExpectState(cartpole.state(0),
              {0.20137547740018918, 1.9321252821647144, -0.21707963708354802, -2.9897421954852232},
              1e-9);
  EXPECT_GT(std::abs(b.obs[2]), CartpoleV1ThetaThreshold());
  EXPECT_THROW(env->Step(b.actions.data(), b.out()), InternalError);
}

TEST(CartpoleV1Test, TerminationThresholdsAreStrict) {
  // one Euler step moves x by 0.02 x_dot and theta by 0.02 theta_dot, so these starts land
  // just inside or just outside |x| = 2.4 and |theta| = 12 degrees.
  const double th = CartpoleV1ThetaThreshold();
  struct Case {
    Vec4 start;
    bool terminal;
  };
  const Case cases[] = {
      {{2.39, 0.4, 0, 0}, false},
      {{2.39, 0.6, 0, 0}, true},
      {{-2.39, -0.4, 0, 0}, false},
      {{-2.39, -0.6, 0, 0}, true},
      {{0, 0, th - 0.001, 0.04}, false},
      {{0, 0, th - 0.001, 0.06}, true},
      {{0, 0, -th + 0.001, -0.06}, true},
      {{2.5, -10.0, 0, 0}, false},  // back inside: the rule reads the new state only
      {{2.4, 0, 0, 0}, false},      // exactly on the bounds: not beyond them
      {{0, 0, th, 0}, false},
  };
  std::vector<EnvInstanceConfig> instances(std::size(cases), Seeded(1));
  auto env = MakeBatchedEnv("cartpole_v1", instances);
  auto& cartpole = dynamic_cast<CartpoleV1Env&>(*env);
  Buffers b(env->num_instances());
  env->ResetAll(b.obs.data());
  for (size_t i = 0; i < std::size(cases); ++i)
    cartpole.SetStateForTest(i, ToState(cases[i].start));
  env->Step(b.actions.data(), b.out());
  for (size_t i = 0; i < std::size(cases); ++i) {
    Vec4 s = cases[i].start;
    EXPECT_EQ(Reference{}.Step(s, 0), cases[i].terminal) << "case " << i;
    EXPECT_EQ(b.terminated[i], cases[i].terminal ? 1 : 0) << "case " << i;
  }
}

TEST(CartpoleV1Test, BalancedEpisodeTruncatesAtFiveHundredWithoutTerminating) {
  auto env = MakeBatchedEnv("cartpole_v1", {Seeded(1)});
  auto& cartpole = dynamic_cast<CartpoleV1Env&>(*env);
  Buffers b(1);
  env->ResetAll(b.obs.data());
  cartpole.SetStateForTest(0, ToState(kBalancedStart));
  double ret = 0.0;
  for (int t = 1; t <= 500; ++t) {
    b.actions[0] = static_cast<float>(kBalancedActions[t - 1] - '0');
    env->Step(b.actions.data(), b.out());
    ret += b.rewards[0];
    ASSERT_EQ(b.terminated[0], 0) << "step " << t;
    ASSERT_EQ(b.truncated[0], t == 500 ? 1 : 0) << "step " << t;
  }
  EXPECT_EQ(ret, env->spec().return_bounds.max);
  EXPECT_THROW(env->Step(b.actions.data(), b.out()), InternalError);
}

TEST(CartpoleV1Test, ResetsAreUniformWithinFiveHundredthsAndDeterministicPerSeed) {
  auto env = MakeBatchedEnv("cartpole_v1", {Seeded(7), Seeded(7), Seeded(8)});
  Buffers b(3);
  Vec4 lo = {1, 1, 1, 1}, hi = {-1, -1, -1, -1};
  for (int episode = 0; episode < 2000; ++episode) {
    env->ResetAll(b.obs.data());
    for (int k = 0; k < 4; ++k) {
      ASSERT_EQ(b.obs[k], b.obs[4 + k]);  // same seed, same stream
      lo[k] = std::min<double>(lo[k], b.obs[k]);
      hi[k] = std::max<double>(hi[k], b.obs[k]);
    }
  }
  EXPECT_NE(std::vector<float>(b.obs.begin(), b.obs.begin() + 4),
            std::vector<float>(b.obs.begin() + 8, b.obs.end()));
  for (int k = 0; k < 4; ++k) {
    EXPECT_GE(lo[k], -0.05f) << k;
    EXPECT_LE(hi[k], 0.05f) << k;
    EXPECT_LT(lo[k], -0.049) << k;  // the whole range is used
    EXPECT_GT(hi[k], 0.049) << k;
  }
}

}  // namespace
}  // namespace metapg
