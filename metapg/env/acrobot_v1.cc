#include "metapg/env/acrobot_v1.h"

#include <algorithm>
#include <array>
#include <limits>
#include <numbers>

namespace metapg {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 0.2;
constexpr double kMaxVel1 = 4 * kPi;
constexpr double kMaxVel2 = 9 * kPi;
constexpr double kTorques[3] = {-1.0, 0.0, 1.0};

// [theta1, theta2, theta1_dot, theta2_dot, torque]: the torque rides along as a state value
// with zero derivative, as in AcrobotEnv.step.
using Augmented = std::array<double, 5>;

// AcrobotEnv._dsdt with book_or_nips = "book", the operations in its order.
Augmented Derivative(const Augmented& y, const AcrobotV1Dynamics& d) {
  const double m1 = d.link_mass_1, m2 = d.link_mass_2, l1 = d.link_length_1;
  const double lc1 = d.link_com_1, lc2 = d.link_com_2, i1 = d.link_moi, i2 = d.link_moi;
  const double g = d.gravity;
  const double a = y[4];
  const double theta1 = y[0], theta2 = y[1], dtheta1 = y[2], dtheta2 = y[3];
  const double d1 =
      m1 * (lc1 * lc1) + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * std::cos(theta2)) + i1 + i2;
  const double d2 = m2 * (lc2 * lc2 + l1 * lc2 * std::cos(theta2)) + i2;
  const double phi2 = m2 * lc2 * g * std::cos(theta1 + theta2 - kPi / 2.0);
  const double phi1 = -m2 * l1 * lc2 * (dtheta2 * dtheta2) * std::sin(theta2) -
                      2 * m2 * l1 * lc2 * dtheta2 * dtheta1 * std::sin(theta2) +
                      (m1 * lc1 + m2 * l1) * g * std::cos(theta1 - kPi / 2) + phi2;
  const double ddtheta2 =
      (a + d2 / d1 * phi1 - m2 * l1 * lc2 * (dtheta1 * dtheta1) * std::sin(theta2) - phi2) /
      (m2 * (lc2 * lc2) + i2 - (d2 * d2) / d1);
  const double ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
  return {dtheta1, dtheta2, ddtheta1, ddtheta2, 0.0};
}

Augmented Axpy(const Augmented& y, double h, const Augmented& k) {
  Augmented out;
  for (size_t j = 0; j < out.size(); ++j) out[j] = y[j] + h * k[j];
  return out;
}

// wrap() of acrobot.py: whole turns added or taken until x is in [low, high]. A non-finite
// value is left alone (the loops would never end on an infinity).
double Wrap(double x, double low, double high) {
  if (!std::isfinite(x)) return x;
  const double diff = high - low;
  while (x > high) x = x - diff;
  while (x < low) x = x + diff;
  return x;
}

}  // namespace

AcrobotV1Dynamics AcrobotV1Task::FromParams(const EnvParams& params) {
  AcrobotV1Dynamics dynamics;
  dynamics.link_length_1 = params.at("link_length_1");
  dynamics.link_com_1 = 0.5 * params.at("link_length_1");
  dynamics.link_com_2 = 0.5 * params.at("link_length_2");
  dynamics.link_mass_1 = params.at("link_mass_1");
  dynamics.link_mass_2 = params.at("link_mass_2");
  return dynamics;
}

AcrobotV1State AcrobotV1Task::InitialState(Rng& rng) {
  auto draw = [&rng] { return static_cast<double>(static_cast<float>(rng.Uniform(-0.1, 0.1))); };
  AcrobotV1State state;
  state.theta1 = draw();
  state.theta2 = draw();
  state.theta1_dot = draw();
  state.theta2_dot = draw();
  return state;
}

ClassicTransition<AcrobotV1State> AcrobotV1Task::Step(const AcrobotV1State& s, int action,
                                                      const AcrobotV1Dynamics& d) {
  const Augmented y0 = {s.theta1, s.theta2, s.theta1_dot, s.theta2_dot, kTorques[action]};
  // rk4(derivs, y0, [0, dt]) of acrobot.py: one classical Runge-Kutta step.
  const double dt = kDt - 0.0;
  const double dt2 = dt / 2.0;
  const Augmented k1 = Derivative(y0, d);
  const Augmented k2 = Derivative(Axpy(y0, dt2, k1), d);
  const Augmented k3 = Derivative(Axpy(y0, dt2, k2), d);
  const Augmented k4 = Derivative(Axpy(y0, dt, k3), d);
  Augmented y1;
  for (size_t j = 0; j < y1.size(); ++j) {
    y1[j] = y0[j] + dt / 6.0 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  ClassicTransition<AcrobotV1State> t;
  t.next.theta1 = Wrap(y1[0], -kPi, kPi);
  t.next.theta2 = Wrap(y1[1], -kPi, kPi);
  // bound() of acrobot.py: min(max(x, low), high).
  t.next.theta1_dot = std::min(std::max(y1[2], -kMaxVel1), kMaxVel1);
  t.next.theta2_dot = std::min(std::max(y1[3], -kMaxVel2), kMaxVel2);
  t.terminated = -std::cos(t.next.theta1) - std::cos(t.next.theta2 + t.next.theta1) > 1.0;
  t.reward = t.terminated ? 0.0 : -1.0;
  return t;
}

void AcrobotV1Task::Observe(const AcrobotV1State& state, float* obs) {
  obs[0] = static_cast<float>(std::cos(state.theta1));
  obs[1] = static_cast<float>(std::sin(state.theta1));
  obs[2] = static_cast<float>(std::cos(state.theta2));
  obs[3] = static_cast<float>(std::sin(state.theta2));
  obs[4] = static_cast<float>(state.theta1_dot);
  obs[5] = static_cast<float>(state.theta2_dot);
}

bool AcrobotV1Task::IsFinite(const AcrobotV1State& s) {
  return std::isfinite(s.theta1) && std::isfinite(s.theta2) && std::isfinite(s.theta1_dot) &&
         std::isfinite(s.theta2_dot);
}

void AcrobotV1Task::Break(AcrobotV1State& state) {
  state.theta1_dot = std::numeric_limits<double>::quiet_NaN();
}

EnvSpec AcrobotV1Spec() {
  EnvSpec spec;
  spec.name = "acrobot_v1";
  spec.description = "Gymnasium Acrobot-v1: swing the tip up, 3 actions, terminates, 500 steps";
  spec.obs_dim = 6;
  spec.action_dim = 1;
  spec.action_space = ActionSpace::kDiscrete;
  spec.num_actions = 3;
  spec.can_terminate = true;
  spec.episode_length = 500;
  spec.control_timestep = kDt;
  // -1 per step: -500 never reaches the line; 0 bounds every return from above
  // (docs/ENVIRONMENTS.md says why not a tighter bound).
  spec.return_bounds = {.min = -500.0, .max = 0.0};
  spec.reward_range = {.min = -1.0, .max = 0.0};
  // the sweeps stay within [1/4, 4] of the defaults; the bounds only keep the physics finite.
  auto param = [](const char* name, const char* description) {
    return ParamSpec{.name = name,
                     .default_value = 1.0,
                     .min_value = 1e-2,
                     .max_value = 1e2,
                     .description = description};
  };
  spec.params = {
      param("link_length_1", "length of link 1 (m); its centre of mass is at its middle"),
      param("link_length_2",
            "length of link 2 (m); moves its centre of mass (Gymnasium's only draws it)"),
      param("link_mass_1", "mass of link 1 (kg)"),
      param("link_mass_2", "mass of link 2 (kg)"),
  };
  return spec;
}

PerturbationFamily AcrobotV1Family() {
  PerturbationFamily family;
  for (const char* name : {"link_length_1", "link_length_2", "link_mass_1", "link_mass_2"}) {
    family.train[name] = 1.0;
    // Gymnasium's value times 1/4, 1/2, 2/3, 1, 3/2, 2, 4 (why: docs/ENVIRONMENTS.md).
    family.sweeps.push_back(
        {.name = name, .param = name, .values = LogSymmetricSweep(1.0, {1.5, 2.0, 4.0})});
  }
  return family;
}

std::unique_ptr<BatchedEnv> MakeAcrobotV1(const EnvSpec& spec,
                                          std::vector<EnvInstanceConfig> instances,
                                          int episode_length) {
  return std::make_unique<AcrobotV1Env>(spec, std::move(instances), episode_length);
}

}  // namespace metapg
