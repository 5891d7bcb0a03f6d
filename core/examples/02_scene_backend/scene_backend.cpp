// A simulation-style backend whose world comes from a scene file (assets/scenes format), read with the
// SDK's scene reader haptel::scene, the one the runtime's ground truth and the shipped Bullet backend use:
// a third-party simulation sees the same table, objects, start pose and target, and refuses a bad file
// with the same file:line: field: message.
//
// The arm is kinematic (the commanded joint velocities are integrated) and the objects never move: where
// configure() builds the world, a real simulation would hand each object of the scene to its engine.
#include <array>
#include <cstdio>
#include <string>

#include "haptel/scene/scene.hpp"
#include "haptel/sdk/plugin.hpp"

namespace {
constexpr haptel_param_spec kParams[] = {
    {"period_s", HAPTEL_PARAM_NUMBER, "s", "0.008", "control period"},
    {"scene", HAPTEL_PARAM_STRING, "", "", "scene file; overrides the trial's `scene:` (\"\" = use it)"},
};

class SceneBackend final : public haptel::sdk::Backend {
 public:
  SceneBackend(const haptel::sdk::Host& host, const haptel::sdk::Params& p)
      : host_(host), period_s_(p.number("period_s")), scene_param_(p.string("scene")) {}
  static std::span<const haptel_param_spec> params() { return kParams; }

  haptel_status configure(haptel_backend_info& info) override {
    const std::string file = scene_param_.empty() ? host_.scene_path() : host_.find_file("scene", scene_param_);
    try {
      scene_ = file.empty() ? haptel::scene::empty_scene() : haptel::scene::load_scene(file);
    } catch (const haptel::scene::SceneError& e) {
      return fail(HAPTEL_E_CONFIG, e.what());  // already names the file, the line and the field
    }
    if (scene_.q0) q_ = *scene_.q0;
    target_ = scene_.target.empty() ? nullptr : scene_.find(scene_.target);
    char line[200];
    std::snprintf(line, sizeof line, "scene '%s': %zu objects, %zu scripted forces, target '%s', table top at %.3f m",
                  scene_.name.c_str(), scene_.objects.size(), scene_.forces.size(), scene_.target.c_str(),
                  scene_.table_top_z());
    host_.info(line);
    info.n_joints = 6;
    info.period_ns = static_cast<int64_t>(period_s_ * 1e9);
    info.clock = HAPTEL_CLOCK_STEPPED;
    return HAPTEL_OK;
  }

  haptel_status activate() override {
    active_ = true;
    return HAPTEL_OK;
  }

  haptel_status read_state(haptel_robot_state& s) override {
    s.n_joints = 6;
    for (std::size_t i = 0; i < 6; ++i) {
      q_[i] += qd_[i] * period_s_;
      s.q[i] = q_[i];
      s.qd[i] = qd_[i];
    }
    return HAPTEL_OK;
  }

  haptel_status write_command(const haptel_robot_command& c) override {
    if (!active_) return fail(HAPTEL_E_STATE, "not active");
    for (std::size_t i = 0; i < 6; ++i) qd_[i] = c.mode == HAPTEL_CMD_JOINT_VELOCITY ? c.qd[i] : 0.0;
    return HAPTEL_OK;
  }

  void stop() noexcept override { qd_.fill(0.0); }

  // The scene's target where the file puts it: nothing here ever picks it up.
  haptel_status task_state(haptel_task_state& out) override {
    out.has_task = target_ != nullptr;
    if (target_ == nullptr) return HAPTEL_OK;
    out.object_held = 0;
    out.object_height_m = target_->bottom_z(target_->T_B_O) - scene_.table_top_z();
    const Eigen::Vector3d p_B = target_->T_B_O.translation();
    for (int k = 0; k < 3; ++k) out.object_p_B[k] = p_B[k];
    return HAPTEL_OK;
  }

 private:
  haptel::sdk::Host host_;
  double period_s_;
  std::string scene_param_;
  haptel::scene::Scene scene_;
  const haptel::scene::SceneObject* target_ = nullptr;  // into scene_.objects
  bool active_ = false;
  std::array<double, 6> q_{}, qd_{};
};
}  // namespace

HAPTEL_EXPORT_BACKEND(SceneBackend, "scene_backend", "0.1.0")
