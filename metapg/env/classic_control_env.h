#pragma once

// A BatchedEnv over one of Gymnasium's classic-control tasks with discrete actions
// (CartPole-v1, Acrobot-v1, MountainCar-v0): a small state in double, observed in float. The
// task supplies its physics as static functions of a value type (see cartpole_v1.h for the
// shape); this class does the batching, the action and fault contract of batched_env.h and
// the termination bookkeeping, so each task file holds only its equations.

#include <cmath>
#include <vector>

#include "metapg/env/batched_env.h"

namespace metapg {

// What Task::Step returns: the state after one environment step, its reward and whether that
// state is terminal by the task's rule.
template <typename State>
struct ClassicTransition {
  State next;
  double reward = 0.0;
  bool terminated = false;
};

// Task provides: types State and Dynamics; static Dynamics FromParams(const EnvParams&);
// static State InitialState(Rng&); static ClassicTransition<State> Step(const State&, int
// action, const Dynamics&); static void Observe(const State&, float* obs); static bool
// IsFinite(const State&); static void Break(State&) (puts a NaN into the state).
template <typename Task>
class ClassicControlEnv final : public BatchedEnv {
 public:
  using State = typename Task::State;
  using Dynamics = typename Task::Dynamics;

  ClassicControlEnv(EnvSpec spec, std::vector<EnvInstanceConfig> instances, int episode_length)
      : BatchedEnv(std::move(spec), std::move(instances), episode_length) {
    dynamics_.reserve(num_instances());
    for (int i = 0; i < num_instances(); ++i) dynamics_.push_back(Task::FromParams(params(i)));
    states_.resize(num_instances());
  }

  void Reset(int instance, float* obs) override {
    states_[instance] = Task::InitialState(rng(instance));
    MarkReset(instance);
    Task::Observe(states_[instance], obs);
  }

  void Step(const float* actions, const StepOutput& out) override {
    CheckSteppable(out);
    const int num_actions = spec().num_actions;
    for (int i = 0; i < num_instances(); ++i) {
      uint8_t faults = kFaultNone;
      const int action = SanitizeDiscreteAction(actions[i], num_actions, faults);
      const ClassicTransition<State> t = Task::Step(states_[i], action, dynamics_[i]);
      states_[i] = t.next;
      Task::Observe(t.next, out.obs + static_cast<size_t>(i) * obs_dim());
      out.rewards[i] = static_cast<float>(t.reward);
      if (!Task::IsFinite(t.next) || !std::isfinite(t.reward)) faults |= kFaultNonFiniteState;
      out.faults[i] = faults;
      out.truncated[i] = CountStep(i);
      ReportTermination(i, t.terminated, out);
    }
  }

  void BreakStateForTest(int instance) override { Task::Break(states_[instance]); }

  const State& state(int instance) const { return states_.at(instance); }
  const Dynamics& dynamics(int instance) const { return dynamics_.at(instance); }
  // Test hook: puts an instance in a chosen state.
  void SetStateForTest(int instance, const State& state) { states_.at(instance) = state; }

 private:
  std::vector<Dynamics> dynamics_;
  std::vector<State> states_;
};

}  // namespace metapg
