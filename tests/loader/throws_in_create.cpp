// A backend whose constructor throws a non-config exception: create() must return E_INTERNAL, not crash.
#include <stdexcept>

#include "haptel/sdk/plugin.hpp"

namespace {
class ThrowingBackend final : public haptel::sdk::Backend {
 public:
  ThrowingBackend(const haptel::sdk::Host&, const haptel::sdk::Params&) {
    throw std::logic_error("bug in constructor");
  }
  static std::span<const haptel_param_spec> params() { return {}; }
  haptel_status configure(haptel_backend_info&) override { return HAPTEL_OK; }
  haptel_status activate() override { return HAPTEL_OK; }
  haptel_status read_state(haptel_robot_state&) override { return HAPTEL_OK; }
  haptel_status write_command(const haptel_robot_command&) override { return HAPTEL_OK; }
  void stop() noexcept override {}
};
}  // namespace

HAPTEL_EXPORT_BACKEND(ThrowingBackend, "throws_in_create", "1.0.0")
