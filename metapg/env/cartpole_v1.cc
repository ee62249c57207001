#include "metapg/env/cartpole_v1.h"

#include <limits>
#include <numbers>

namespace metapg {
namespace {

constexpr double kTau = 0.02;
constexpr double kXThreshold = 2.4;

}  // namespace

double CartpoleV1ThetaThreshold() { return 12 * 2 * std::numbers::pi / 360; }

CartpoleV1Dynamics CartpoleV1Task::FromParams(const EnvParams& params) {
  CartpoleV1Dynamics dynamics;
  dynamics.pole_half_length = params.at("pole_half_length");
  dynamics.cart_mass = params.at("cart_mass");
  return dynamics;
}

CartpoleV1State CartpoleV1Task::InitialState(Rng& rng) {
  CartpoleV1State state;
  state.x = rng.Uniform(-0.05, 0.05);
  state.x_dot = rng.Uniform(-0.05, 0.05);
  state.theta = rng.Uniform(-0.05, 0.05);
  state.theta_dot = rng.Uniform(-0.05, 0.05);
  return state;
}

ClassicTransition<CartpoleV1State> CartpoleV1Task::Step(const CartpoleV1State& s, int action,
                                                        const CartpoleV1Dynamics& d) {
  // the operations in CartPoleEnv.step's order, so that the doubles round as Gymnasium's do.
  const double total_mass = d.pole_mass + d.cart_mass;
  const double polemass_length = d.pole_mass * d.pole_half_length;
  const double force = action == 1 ? d.force : -d.force;
  const double costheta = std::cos(s.theta);
  const double sintheta = std::sin(s.theta);
  const double temp =
      (force + polemass_length * (s.theta_dot * s.theta_dot) * sintheta) / total_mass;
  const double thetaacc =
      (d.gravity * sintheta - costheta * temp) /
      (d.pole_half_length * (4.0 / 3.0 - d.pole_mass * (costheta * costheta) / total_mass));
  const double xacc = temp - polemass_length * thetaacc * costheta / total_mass;
  // kinematics_integrator = "euler": every value moves with the pre-step derivative.
  ClassicTransition<CartpoleV1State> t;
  t.next.x = s.x + kTau * s.x_dot;
  t.next.x_dot = s.x_dot + kTau * xacc;
  t.next.theta = s.theta + kTau * s.theta_dot;
  t.next.theta_dot = s.theta_dot + kTau * thetaacc;
  const double threshold = CartpoleV1ThetaThreshold();
  t.terminated = t.next.x < -kXThreshold || t.next.x > kXThreshold || t.next.theta < -threshold ||
                 t.next.theta > threshold;
  t.reward = 1.0;
  return t;
}

void CartpoleV1Task::Observe(const CartpoleV1State& state, float* obs) {
  obs[0] = static_cast<float>(state.x);
  obs[1] = static_cast<float>(state.x_dot);
  obs[2] = static_cast<float>(state.theta);
  obs[3] = static_cast<float>(state.theta_dot);
}

bool CartpoleV1Task::IsFinite(const CartpoleV1State& s) {
  return std::isfinite(s.x) && std::isfinite(s.x_dot) && std::isfinite(s.theta) &&
         std::isfinite(s.theta_dot);
}

void CartpoleV1Task::Break(CartpoleV1State& state) {
  state.theta = std::numeric_limits<double>::quiet_NaN();
}

EnvSpec CartpoleV1Spec() {
  EnvSpec spec;
  spec.name = "cartpole_v1";
  spec.description = "Gymnasium CartPole-v1: balance a pole, 2 actions, terminates, 500 steps";
  spec.obs_dim = 4;
  spec.action_dim = 1;
  spec.action_space = ActionSpace::kDiscrete;
  spec.num_actions = 2;
  spec.can_terminate = true;
  spec.episode_length = 500;
  spec.control_timestep = kTau;
  // +1 per step: 0 is the least an episode can sum to, 500 (the time limit) the most.
  spec.return_bounds = {.min = 0.0, .max = 500.0};
  spec.reward_range = {.min = 1.0, .max = 1.0};
  // the sweeps stay within [1/4, 4] of the defaults; the bounds only keep the physics finite.
  spec.params = {
      {.name = "pole_half_length",
       .default_value = 0.5,
       .min_value = 1e-3,
       .max_value = 1e2,
       .description = "half the pole's length (m), Gymnasium's `length`"},
      {.name = "cart_mass",
       .default_value = 1.0,
       .min_value = 1e-3,
       .max_value = 1e3,
       .description = "cart mass (kg), Gymnasium's `masscart`"},
  };
  return spec;
}

PerturbationFamily CartpoleV1Family() {
  // Gymnasium's value times 1/4, 1/2, 2/3, 1, 3/2, 2, 4 (why: docs/ENVIRONMENTS.md).
  return {.train = {{"pole_half_length", 0.5}, {"cart_mass", 1.0}},
          .sweeps = {{.name = "pole_half_length",
                      .param = "pole_half_length",
                      .values = LogSymmetricSweep(0.5, {1.5, 2.0, 4.0})},
                     {.name = "cart_mass",
                      .param = "cart_mass",
                      .values = LogSymmetricSweep(1.0, {1.5, 2.0, 4.0})}}};
}

std::unique_ptr<BatchedEnv> MakeCartpoleV1(const EnvSpec& spec,
                                           std::vector<EnvInstanceConfig> instances,
                                           int episode_length) {
  return std::make_unique<CartpoleV1Env>(spec, std::move(instances), episode_length);
}

}  // namespace metapg
