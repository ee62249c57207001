#pragma once

// The stepping loop shared by the MuJoCo environments (RWRL Cartpole and Walker). A task
// supplies the model text for a parameter set, the initial-state distribution, the
// observation and the reward, as dm_control's suite tasks do; this class owns the models and
// the per-instance mjData, maps actions to the actuators and reports faults.
//
// Instances with equal parameters share one compiled mjModel (mj_step never writes to it);
// every instance has its own mjData and random stream.

#include <memory>
#include <string>
#include <vector>

#include "metapg/env/batched_env.h"
#include "metapg/env/mujoco_model.h"

namespace metapg {

class MujocoTask {
 public:
  virtual ~MujocoTask() = default;
  // MJCF text of the model for one (resolved) parameter set.
  virtual std::string ModelXml(const EnvParams& params) const = 0;
  // Looks up the ids the task reads; called once with the first compiled model (every
  // parameter set gives the same bodies, joints and sensors in the same order).
  virtual void Bind(const mjModel* model) = 0;
  // physics steps per environment step (dm_control's n_sub_steps).
  virtual int substeps() const = 0;
  // Sets qpos/qvel after mj_resetData, as the task's initialize_episode does.
  virtual void InitializeEpisode(const mjModel* model, mjData* data, Rng& rng) const = 0;
  // Reads obs_dim floats from a state whose kinematics and sensors are up to date.
  virtual void Observe(const mjModel* model, const mjData* data, float* obs) const = 0;
  virtual double Reward(const mjModel* model, const mjData* data) const = 0;
};

class MujocoEnv final : public BatchedEnv {
 public:
  MujocoEnv(EnvSpec spec, std::unique_ptr<MujocoTask> task,
            std::vector<EnvInstanceConfig> instances, int episode_length);

  void Reset(int instance, float* obs) override;
  void Step(const float* actions, const StepOutput& out) override;
  void BreakStateForTest(int instance) override;

  const mjModel* model(int instance) const { return instance_model_[instance]; }
  const mjData* data(int instance) const { return data_[instance].get(); }
  // Test hook: direct access to an instance's simulation state.
  mjData* mutable_data_for_test(int instance) { return data_[instance].get(); }
  int num_models() const { return static_cast<int>(models_.size()); }

 private:
  std::unique_ptr<MujocoTask> task_;
  std::vector<MjModelPtr> models_;
  std::vector<const mjModel*> instance_model_;
  std::vector<MjDataPtr> data_;
  // per actuator: ctrl = offset + scale * action maps [-1, 1] onto ctrlrange.
  std::vector<double> ctrl_offset_;
  std::vector<double> ctrl_scale_;
};

// One dm_control environment step of `substeps` physics steps, as dm_control's
// Physics.step does it with legacy_step (engine.py, _step_with_up_to_date_position_
// velocity_locations): the state ends with positions, velocities and sensors in sync, so
// observations read xpos/xmat/sensordata of the new state.
void PhysicsStep(const mjModel* model, mjData* data, int substeps);

// Faults found in `data` after a step: MuJoCo's warning counters (which the caller zeroes
// before the step) and non-finite qpos/qvel/act.
uint8_t SimulationFaults(const mjModel* model, const mjData* data);

}  // namespace metapg
