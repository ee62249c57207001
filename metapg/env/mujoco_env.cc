#include "metapg/env/mujoco_env.h"

#include <cmath>
#include <limits>

#include "metapg/core/check.h"

namespace metapg {

void PhysicsStep(const mjModel* model, mjData* data, int substeps) {
  if (model->opt.integrator != mjINT_RK4) {
    // mj_step1 has already run for this state (at reset, or at the end of the last step).
    mj_step2(model, data);
    for (int k = 1; k < substeps; ++k) mj_step(model, data);
  } else {
    for (int k = 0; k < substeps; ++k) mj_step(model, data);
  }
  mj_step1(model, data);
}

uint8_t SimulationFaults(const mjModel* model, const mjData* data) {
  uint8_t faults = kFaultNone;
  if (data->warning[mjWARN_BADQPOS].number > 0) faults |= kFaultBadQpos;
  if (data->warning[mjWARN_BADQVEL].number > 0) faults |= kFaultBadQvel;
  if (data->warning[mjWARN_BADQACC].number > 0) faults |= kFaultBadQacc;
  if (data->warning[mjWARN_INERTIA].number > 0 || data->warning[mjWARN_CONTACTFULL].number > 0 ||
      data->warning[mjWARN_CNSTRFULL].number > 0 || data->warning[mjWARN_BADCTRL].number > 0) {
    faults |= kFaultSimWarning;
  }
  bool finite = true;
  for (int i = 0; i < model->nq; ++i) finite &= std::isfinite(data->qpos[i]);
  for (int i = 0; i < model->nv; ++i) finite &= std::isfinite(data->qvel[i]);
  for (int i = 0; i < model->na; ++i) finite &= std::isfinite(data->act[i]);
  if (!finite) faults |= kFaultNonFiniteState;
  return faults;
}

MujocoEnv::MujocoEnv(EnvSpec spec, std::unique_ptr<MujocoTask> task,
                     std::vector<EnvInstanceConfig> instances, int episode_length)
    : BatchedEnv(std::move(spec), std::move(instances), episode_length), task_(std::move(task)) {
  std::vector<const EnvParams*> model_params;
  for (int i = 0; i < num_instances(); ++i) {
    int found = -1;
    for (size_t m = 0; m < model_params.size(); ++m) {
      if (*model_params[m] == params(i)) found = static_cast<int>(m);
    }
    if (found < 0) {
      models_.push_back(CompileModel(task_->ModelXml(params(i)), this->spec().name));
      model_params.push_back(&params(i));
      found = static_cast<int>(models_.size()) - 1;
      if (found == 0) task_->Bind(models_[0].get());
    }
    instance_model_.push_back(models_[found].get());
    data_.push_back(MakeData(models_[found].get()));
  }
  const mjModel* first = models_[0].get();
  METAPG_CHECK(first->nu == action_dim()) << this->spec().name << ": model has " << first->nu
                                          << " actuators, spec says " << action_dim();
  for (int j = 0; j < first->nu; ++j) {
    METAPG_CHECK(first->actuator_ctrllimited[j]) << "actuator " << j << " has no ctrlrange";
    const double lo = first->actuator_ctrlrange[2 * j];
    const double hi = first->actuator_ctrlrange[2 * j + 1];
    ctrl_offset_.push_back(0.5 * (hi + lo));
    ctrl_scale_.push_back(0.5 * (hi - lo));
  }
}

void MujocoEnv::Reset(int instance, float* obs) {
  const mjModel* model = instance_model_[instance];
  mjData* data = data_[instance].get();
  // dm_control's Physics.reset_context: reset, let the task set the state, then mj_forward.
  mj_resetData(model, data);
  task_->InitializeEpisode(model, data, rng(instance));
  mj_forward(model, data);
  MarkReset(instance);
  task_->Observe(model, data, obs);
}

void MujocoEnv::Step(const float* actions, const StepOutput& out) {
  const int nu = action_dim();
  const int od = obs_dim();
  const int substeps = task_->substeps();
  CheckSteppable(out);
  for (int i = 0; i < num_instances(); ++i) {
    const mjModel* model = instance_model_[i];
    mjData* data = data_[i].get();
    uint8_t faults = kFaultNone;
    const float* action = actions + static_cast<size_t>(i) * nu;
    for (int j = 0; j < nu; ++j) {
      data->ctrl[j] = ctrl_offset_[j] + ctrl_scale_[j] * SanitizeAction(action[j], faults);
    }
    // counters are zeroed every step, so any count after it belongs to this step.
    for (mjWarningStat& warning : data->warning) warning.number = 0;
    PhysicsStep(model, data, substeps);
    faults |= SimulationFaults(model, data);
    float* obs = out.obs + static_cast<size_t>(i) * od;
    task_->Observe(model, data, obs);
    const double reward = task_->Reward(model, data);
    bool finite = std::isfinite(reward);
    for (int k = 0; k < od; ++k) finite &= std::isfinite(obs[k]);
    if (!finite) faults |= kFaultNonFiniteState;
    out.rewards[i] = static_cast<float>(reward);
    out.faults[i] = faults;
    out.truncated[i] = CountStep(i);
    ReportTermination(i, false, out);
  }
}

void MujocoEnv::BreakStateForTest(int instance) {
  data_[instance]->qvel[0] = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace metapg
