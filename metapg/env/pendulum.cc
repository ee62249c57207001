#include "metapg/env/pendulum.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace metapg {
namespace {

constexpr double kMaxSpeed = 8.0;
constexpr double kMaxTorque = 2.0;
constexpr double kDt = 0.05;

void Observe(const PendulumState& state, float* obs) {
  obs[0] = static_cast<float>(std::cos(state.theta));
  obs[1] = static_cast<float>(std::sin(state.theta));
  obs[2] = static_cast<float>(state.theta_dot);
}

EnvSpec BaseSpec() {
  EnvSpec spec;
  spec.obs_dim = 3;
  spec.action_dim = 1;
  spec.control_timestep = kDt;
  spec.return_bounds = {.min = -2000.0, .max = 0.0};
  // the worst cost: pi^2 + 0.1 * 8^2 + 0.001 * 2^2.
  spec.reward_range = {.min = -(std::numbers::pi * std::numbers::pi + 6.4 + 0.004), .max = 0.0};
  // the sweep reaches 10 in both; the bounds only keep the dynamics finite.
  spec.params = {
      {.name = "mass",
       .default_value = 1.0,
       .min_value = 1e-3,
       .max_value = 1e3,
       .description = "pendulum mass (kg); enters only the torque term 3/(m l^2)"},
      {.name = "length",
       .default_value = 1.0,
       .min_value = 1e-3,
       .max_value = 1e3,
       .description = "pendulum length (m); enters 3g/(2l) and 3/(m l^2)"},
  };
  return spec;
}

}  // namespace

double AngleNormalize(double x) {
  const double period = 2.0 * std::numbers::pi;
  double r = std::fmod(x + std::numbers::pi, period);
  // python's % gives a result with the sign of the divisor.
  if (r != 0.0 && r < 0.0) r += period;
  return r - std::numbers::pi;
}

PendulumTransition PendulumStep(const PendulumState& state, double torque,
                                const PendulumDynamics& dynamics) {
  const double u = std::clamp(torque, -kMaxTorque, kMaxTorque);
  const double th = state.theta;
  const double thdot = state.theta_dot;
  const double cost =
      AngleNormalize(th) * AngleNormalize(th) + 0.1 * thdot * thdot + 0.001 * (u * u);
  const double g = dynamics.gravity;
  const double m = dynamics.mass;
  const double l = dynamics.length;
  double new_thdot = thdot + (3.0 * g / (2.0 * l) * std::sin(th) + 3.0 / (m * l * l) * u) * kDt;
  new_thdot = std::clamp(new_thdot, -kMaxSpeed, kMaxSpeed);
  const double new_th = th + new_thdot * kDt;
  return {.next = {.theta = new_th, .theta_dot = new_thdot}, .reward = -cost};
}

PendulumEnv::PendulumEnv(EnvSpec spec, std::vector<EnvInstanceConfig> instances, int episode_length)
    : BatchedEnv(std::move(spec), std::move(instances), episode_length) {
  dynamics_.resize(num_instances());
  states_.resize(num_instances());
  for (int i = 0; i < num_instances(); ++i) {
    dynamics_[i].mass = params(i).at("mass");
    dynamics_[i].length = params(i).at("length");
  }
}

void PendulumEnv::Reset(int instance, float* obs) {
  // PendulumEnv.reset: np_random.uniform(low=-high, high=high), high = [pi, 1], in order.
  Rng& r = rng(instance);
  states_[instance].theta = r.Uniform(-std::numbers::pi, std::numbers::pi);
  states_[instance].theta_dot = r.Uniform(-1.0, 1.0);
  MarkReset(instance);
  Observe(states_[instance], obs);
}

void PendulumEnv::Step(const float* actions, const StepOutput& out) {
  CheckSteppable(out);
  for (int i = 0; i < num_instances(); ++i) {
    uint8_t faults = kFaultNone;
    const double torque = kMaxTorque * SanitizeAction(actions[i], faults);
    const PendulumTransition t = PendulumStep(states_[i], torque, dynamics_[i]);
    states_[i] = t.next;
    float* obs = out.obs + static_cast<size_t>(i) * 3;
    Observe(t.next, obs);
    out.rewards[i] = static_cast<float>(t.reward);
    if (!std::isfinite(t.next.theta) || !std::isfinite(t.next.theta_dot) ||
        !std::isfinite(t.reward)) {
      faults |= kFaultNonFiniteState;
    }
    out.faults[i] = faults;
    out.truncated[i] = CountStep(i);
    ReportTermination(i, false, out);
  }
}

void PendulumEnv::BreakStateForTest(int instance) {
  states_[instance].theta = std::numeric_limits<double>::quiet_NaN();
}

EnvSpec PendulumSpec() {
  EnvSpec spec = BaseSpec();
  spec.name = "pendulum";
  spec.description = "Gymnasium Pendulum-v1 dynamics, 2000-step episodes (paper Table 2)";
  spec.episode_length = 2000;
  return spec;
}

EnvSpec PendulumV1Spec() {
  EnvSpec spec = BaseSpec();
  spec.name = "pendulum_v1";
  spec.description = "Gymnasium Pendulum-v1 with its 200-step TimeLimit";
  spec.episode_length = 200;
  return spec;
}

PerturbationFamily PendulumFamily() {
  const std::vector<double> values = {.1, .2, .4, .5, .75, 1, 1.5, 2, 3, 5, 7.5, 10};
  return {.train = {{"mass", 1.0}, {"length", 1.0}},
          .sweeps = {{.name = "mass", .param = "mass", .values = values},
                     {.name = "length", .param = "length", .values = values}}};
}

std::unique_ptr<BatchedEnv> MakePendulum(const EnvSpec& spec,
                                         std::vector<EnvInstanceConfig> instances,
                                         int episode_length) {
  return std::make_unique<PendulumEnv>(spec, std::move(instances), episode_length);
}

}  // namespace metapg
