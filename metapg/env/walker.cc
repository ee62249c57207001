#include "metapg/env/walker.h"

#include "metapg/core/check.h"
#include "metapg/env/assets.h"
#include "metapg/env/joint_randomizer.h"
#include "metapg/env/mjcf_edit.h"
#include "metapg/env/mujoco_env.h"
#include "metapg/env/tolerance.h"

namespace metapg {
namespace {

constexpr double kStandHeight = 1.2;
constexpr double kWalkSpeed = 1.0;
constexpr int kBodies = 7;

class WalkerTask final : public MujocoTask {
 public:
  explicit WalkerTask(double move_speed) : move_speed_(move_speed) {}

  std::string ModelXml(const EnvParams& params) const override {
    return WalkerModelXml(params.at("thigh_length"));
  }

  void Bind(const mjModel* model) override {
    torso_ = mj_name2id(model, mjOBJ_BODY, "torso");
    const int sensor = mj_name2id(model, mjOBJ_SENSOR, "torso_subtreelinvel");
    METAPG_CHECK(torso_ == 1 && sensor >= 0) << "walker model names";
    METAPG_CHECK(model->nbody == kBodies + 1 && model->nv == 9 && model->nu == 6)
        << "walker model layout";
    velocity_sensor_ = model->sensor_adr[sensor];
  }

  int substeps() const override { return 10; }

  // dm_control walker PlanarWalker.initialize_episode.
  void InitializeEpisode(const mjModel* model, mjData* data, Rng& rng) const override {
    RandomizeLimitedAndRotationalJoints(model, data, rng);
  }

  void Observe(const mjModel* model, const mjData* data, float* obs) const override {
    // orientations: xmat[1:, ['xx', 'xz']] of every body but the world.
    for (int b = 0; b < kBodies; ++b) {
      const mjtNum* xmat = data->xmat + 9 * (b + 1);
      obs[2 * b] = static_cast<float>(xmat[0]);
      obs[2 * b + 1] = static_cast<float>(xmat[2]);
    }
    obs[2 * kBodies] = static_cast<float>(data->xpos[3 * torso_ + 2]);
    for (int i = 0; i < model->nv; ++i)
      obs[2 * kBodies + 1 + i] = static_cast<float>(data->qvel[i]);
  }

  double Reward(const mjModel* model, const mjData* data) const override {
    return WalkerReward(data->xpos[3 * torso_ + 2], data->xmat[9 * torso_ + 8],
                        data->sensordata[velocity_sensor_], move_speed_);
  }

 private:
  double move_speed_;
  int torso_ = -1;
  int velocity_sensor_ = -1;
};

EnvSpec BaseSpec() {
  EnvSpec spec;
  spec.obs_dim = 24;
  spec.action_dim = 6;
  spec.episode_length = 1000;
  spec.control_timestep = 0.025;
  spec.return_bounds = {.min = 0.0, .max = 1000.0};
  spec.reward_range = {.min = 0.0, .max = 1.0};
  spec.params = {{.name = "thigh_length",
                  .default_value = 0.225,
                  .min_value = 0.01,
                  .max_value = 2.0,
                  .description = "thigh half-length L (m); leg body at -(0.25 + 2L) (RWRL)"}};
  return spec;
}

}  // namespace

std::string WalkerModelXml(double thigh_length) {
  std::string xml(EmbeddedAsset("walker.xml"));
  const std::string l = FormatExact(thigh_length);
  const std::string leg = FormatExact(0.25 + 2 * thigh_length);
  // realworldrl_suite walker.py: './worldbody/body/body/geom' and './worldbody/body/body/body'.
  for (const char* side : {"right", "left"}) {
    const std::string thigh = std::string("<geom name=\"") + side + "_thigh\"";
    SetMjcfAttribute(xml, thigh, "pos", "0 0 -" + l);
    SetMjcfAttribute(xml, thigh, "size", "0.05 " + l);
    SetMjcfAttribute(xml, std::string("<body name=\"") + side + "_leg\"", "pos", "0 0 -" + leg);
  }
  return xml;
}

double WalkerReward(double torso_height, double torso_upright, double horizontal_velocity,
                    double move_speed) {
  const double standing = Tolerance(
      torso_height, {.lower = kStandHeight, .upper = kInfinity, .margin = kStandHeight / 2});
  const double upright = (1.0 + torso_upright) / 2.0;
  const double stand_reward = (3.0 * standing + upright) / 4.0;
  if (move_speed == 0.0) return stand_reward;
  const double move_reward = Tolerance(horizontal_velocity, {.lower = move_speed,
                                                             .upper = kInfinity,
                                                             .margin = move_speed / 2,
                                                             .sigmoid = Sigmoid::kLinear,
                                                             .value_at_margin = 0.5});
  return stand_reward * (5.0 * move_reward + 1.0) / 6.0;
}

EnvSpec WalkerWalkSpec() {
  EnvSpec spec = BaseSpec();
  spec.name = "walker_walk";
  spec.description = "RWRL walker realworld_walk (dm_control reward, speed 1)";
  return spec;
}

EnvSpec WalkerStandSpec() {
  EnvSpec spec = BaseSpec();
  spec.name = "walker_stand";
  spec.description = "RWRL walker realworld_stand (dm_control reward)";
  return spec;
}

PerturbationFamily WalkerFamily() {
  return {.train = {{"thigh_length", 0.225}},
          .sweeps = {
              {.name = "thigh_length",
               .param = "thigh_length",
               .values = {.1, .125, .15, .175, .2, .225, .25, .3, .35, .4, .45, .5, .55, .6, .7}}}};
}

std::unique_ptr<BatchedEnv> MakeWalkerWalk(const EnvSpec& spec,
                                           std::vector<EnvInstanceConfig> instances,
                                           int episode_length) {
  return std::make_unique<MujocoEnv>(spec, std::make_unique<WalkerTask>(kWalkSpeed),
                                     std::move(instances), episode_length);
}

std::unique_ptr<BatchedEnv> MakeWalkerStand(const EnvSpec& spec,
                                            std::vector<EnvInstanceConfig> instances,
                                            int episode_length) {
  return std::make_unique<MujocoEnv>(spec, std::make_unique<WalkerTask>(/*move_speed=*/0.0),
                                     std::move(instances), episode_length);
}

}  // namespace metapg
