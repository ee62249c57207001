#include "metapg/env/cartpole.h"

#include <cmath>
#include <numbers>

#include "metapg/core/check.h"
#include "metapg/env/assets.h"
#include "metapg/env/mjcf_edit.h"
#include "metapg/env/mujoco_env.h"
#include "metapg/env/tolerance.h"

namespace metapg {
namespace {

class CartpoleTask final : public MujocoTask {
 public:
  explicit CartpoleTask(bool swing_up) : swing_up_(swing_up) {}

  std::string ModelXml(const EnvParams& params) const override {
    return CartpoleModelXml(params.at("pole_length"));
  }

  void Bind(const mjModel* model) override {
    pole_ = mj_name2id(model, mjOBJ_BODY, "pole_1");
    const int slider = mj_name2id(model, mjOBJ_JOINT, "slider");
    const int hinge = mj_name2id(model, mjOBJ_JOINT, "hinge_1");
    METAPG_CHECK(pole_ >= 0 && slider >= 0 && hinge >= 0) << "cartpole model names";
    slider_qpos_ = model->jnt_qposadr[slider];
    hinge_qpos_ = model->jnt_qposadr[hinge];
    METAPG_CHECK(model->nv == 2 && model->nu == 1) << "cartpole has one pole";
  }

  int substeps() const override { return 1; }

  // dm_control cartpole Balance.initialize_episode (one pole: no extra hinges).
  void InitializeEpisode(const mjModel* model, mjData* data, Rng& rng) const override {
    if (swing_up_) {
      data->qpos[slider_qpos_] = 0.01 * rng.Normal();
      data->qpos[hinge_qpos_] = std::numbers::pi + 0.01 * rng.Normal();
    } else {
      data->qpos[slider_qpos_] = rng.Uniform(-0.1, 0.1);
      data->qpos[hinge_qpos_] = rng.Uniform(-0.034, 0.034);
    }
    for (int i = 0; i < model->nv; ++i) data->qvel[i] = 0.01 * rng.Normal();
  }

  void Observe(const mjModel* model, const mjData* data, float* obs) const override {
    const mjtNum* xmat = data->xmat + 9 * pole_;
    obs[0] = static_cast<float>(data->qpos[slider_qpos_]);
    obs[1] = static_cast<float>(xmat[8]);  // zz
    obs[2] = static_cast<float>(xmat[2]);  // xz
    obs[3] = static_cast<float>(data->qvel[0]);
    obs[4] = static_cast<float>(data->qvel[1]);
  }

  double Reward(const mjModel* model, const mjData* data) const override {
    return CartpoleReward(data->qpos[slider_qpos_], data->xmat[9 * pole_ + 8], data->ctrl[0],
                          data->qvel[1]);
  }

 private:
  bool swing_up_;
  int pole_ = -1;
  int slider_qpos_ = -1;
  int hinge_qpos_ = -1;
};

EnvSpec BaseSpec() {
  EnvSpec spec;
  spec.obs_dim = 5;
  spec.action_dim = 1;
  spec.episode_length = 1000;
  spec.control_timestep = 0.01;
  spec.return_bounds = {.min = 0.0, .max = 1000.0};
  spec.reward_range = {.min = 0.0, .max = 1.0};
  spec.params = {{.name = "pole_length",
                  .default_value = 1.0,
                  .min_value = 0.01,
                  .max_value = 10.0,
                  .description = "pole length L (m); the pole's mass is L/10 (RWRL)"}};
  return spec;
}

}  // namespace

std::string CartpoleModelXml(double pole_length) {
  std::string xml(EmbeddedAsset("cartpole.xml"));
  // realworldrl_suite cartpole.py: the default-class geom './default/default/geom'.
  SetMjcfAttribute(xml, "<default class=\"pole\">", "fromto",
                   "0 0 0 0 0 " + FormatExact(pole_length), /*child_tag=*/"geom");
  SetMjcfAttribute(xml, "<default class=\"pole\">", "mass", FormatExact(pole_length / 10),
                   /*child_tag=*/"geom");
  return xml;
}

double CartpoleReward(double cart_position, double pole_angle_cosine, double control,
                      double angular_velocity) {
  const double upright = (pole_angle_cosine + 1.0) / 2.0;
  const double centered = (1.0 + Tolerance(cart_position, {.margin = 2.0})) / 2.0;
  const double small_control =
      (4.0 + Tolerance(control,
                       {.margin = 1.0, .sigmoid = Sigmoid::kQuadratic, .value_at_margin = 0.0})) /
      5.0;
  const double small_velocity = (1.0 + Tolerance(angular_velocity, {.margin = 5.0})) / 2.0;
  return upright * small_control * small_velocity * centered;
}

EnvSpec CartpoleSwingupSpec() {
  EnvSpec spec = BaseSpec();
  spec.name = "cartpole_swingup";
  spec.description = "RWRL cartpole realworld_swingup (dm_control smooth reward)";
  return spec;
}

EnvSpec CartpoleBalanceSpec() {
  EnvSpec spec = BaseSpec();
  spec.name = "cartpole_balance";
  spec.description = "RWRL cartpole realworld_balance (dm_control smooth reward)";
  return spec;
}

PerturbationFamily CartpoleFamily() {
  return {.train = {{"pole_length", 1.0}},
          .sweeps = {{.name = "pole_length", .param = "pole_length", .values = Tenths(1, 30)}}};
}

std::unique_ptr<BatchedEnv> MakeCartpoleSwingup(const EnvSpec& spec,
                                                std::vector<EnvInstanceConfig> instances,
                                                int episode_length) {
  return std::make_unique<MujocoEnv>(spec, std::make_unique<CartpoleTask>(/*swing_up=*/true),
                                     std::move(instances), episode_length);
}

std::unique_ptr<BatchedEnv> MakeCartpoleBalance(const EnvSpec& spec,
                                                std::vector<EnvInstanceConfig> instances,
                                                int episode_length) {
  return std::make_unique<MujocoEnv>(spec, std::make_unique<CartpoleTask>(/*swing_up=*/false),
                                     std::move(instances), episode_length);
}

}  // namespace metapg
