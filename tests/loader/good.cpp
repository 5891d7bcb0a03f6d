// A well-formed backend fixture built with the SDK. Its read_state throws on request, to show the SDK's
// exception firewall turning that into HAPTEL_E_INTERNAL with the message.
#include <stdexcept>

#include "haptel/sdk/plugin.hpp"

namespace {
constexpr haptel_param_spec kParams[] = {
    {"gain", HAPTEL_PARAM_NUMBER, "1/s", "2.5", "an example number"},
    {"name", HAPTEL_PARAM_STRING, "", nullptr, "a required string"},
    {"throw_in_read", HAPTEL_PARAM_BOOL, "", "false", "read_state throws std::runtime_error"},
    {"fail_activate", HAPTEL_PARAM_BOOL, "", "false", "activate fails with a reason"},
};

class GoodBackend final : public haptel::sdk::Backend {
 public:
  GoodBackend(const haptel::sdk::Host&, const haptel::sdk::Params& p)
      : gain_(p.number("gain")),
        throw_(p.boolean("throw_in_read")),
        fail_activate_(p.has("fail_activate") && p.boolean("fail_activate")) {}
  static std::span<const haptel_param_spec> params() { return kParams; }
  haptel_status configure(haptel_backend_info& info) override {
    info.n_joints = 6;
    info.period_ns = 8000000;
    info.clock = HAPTEL_CLOCK_STEPPED;
    return HAPTEL_OK;
  }
  haptel_status activate() override {
    return fail_activate_ ? fail(HAPTEL_E_IO, "the arm's brakes did not release") : HAPTEL_OK;
  }
  haptel_status read_state(haptel_robot_state& s) override {
    if (throw_) throw std::runtime_error("boom from read_state");
    s.n_joints = 6;
    s.q[0] = gain_;
    return HAPTEL_OK;
  }
  haptel_status write_command(const haptel_robot_command&) override { return HAPTEL_OK; }
  void stop() noexcept override {}

 private:
  double gain_;
  bool throw_;
  bool fail_activate_;
};
}  // namespace

HAPTEL_EXPORT_BACKEND(GoodBackend, "good_backend", "2.3.4")
